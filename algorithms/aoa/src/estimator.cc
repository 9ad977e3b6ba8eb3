#include "leash/aoa/estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "leash/aoa/music_estimator.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::aoa {

const params::Choices<FrontEnd>& frontEndChoices() {
  static const params::Choices<FrontEnd> c{{FrontEnd::kProduct, "product"}, {FrontEnd::kTone, "tone"}};
  return c;
}
const params::Choices<Correlation>& correlationChoices() {
  static const params::Choices<Correlation> c{{Correlation::kSample, "sample"}, {Correlation::kCyclic, "cyclic"}};
  return c;
}
const params::Choices<Smoothing>& smoothingChoices() {
  static const params::Choices<Smoothing> c{{Smoothing::kNone, "none"}, {Smoothing::kPhaseModeFb, "phase_mode_fb"}};
  return c;
}

void validateFrontEndFields(Correlation correlation, int snapshots_per_slot, int cyclic_lag, double tone_search_min_hz,
                            double tone_search_max_hz) {
  if (!(tone_search_min_hz < tone_search_max_hz))
    throw ParamError("tone_search_max_hz", "expected a number > tone_search_min_hz = " +
                                               params::formatNumber(tone_search_min_hz) + ", got " +
                                               params::formatNumber(tone_search_max_hz));
  if (correlation == Correlation::kCyclic && snapshots_per_slot <= cyclic_lag)
    throw ParamError("snapshots_per_slot", "correlation cyclic needs snapshots_per_slot > cyclic_lag = " +
                                               std::to_string(cyclic_lag) + ", got " +
                                               std::to_string(snapshots_per_slot));
}

void validateBurstFields(FrontEnd front_end, bool burst_rejection, int burst_min_clean_subblocks,
                         int snapshots_per_slot) {
  if (!burst_rejection || front_end != FrontEnd::kTone) return;  // the product front end ignores it
  if (burst_min_clean_subblocks > snapshots_per_slot)
    throw ParamError("burst_min_clean_subblocks", "expected an integer <= snapshots_per_slot = " +
                                                      std::to_string(snapshots_per_slot) + ", got " +
                                                      std::to_string(burst_min_clean_subblocks));
}

void MusicParams::validate() const {
  params::checkFields(*this);
  validateFrontEndFields(correlation, snapshots_per_slot, cyclic_lag, tone_search_min_hz, tone_search_max_hz);
  validateBurstFields(front_end, burst_rejection, burst_min_clean_subblocks, snapshots_per_slot);
}

Estimator::~Estimator() = default;

void Estimator::setKnownWalls(const std::vector<KnownWall>& /*walls*/) {}

void Estimator::setRangeHint(double /*min_m*/, double /*max_m*/) {}

double KnownWall::rayDistance(double bearing_rad) const {
  const double az = deg2rad(azimuth_deg);
  const double un = std::cos(bearing_rad - az);  // ray direction . normal
  if (un <= 1e-12) return std::numeric_limits<double>::infinity();
  const double t = distance_m / un;
  if (half_length_m > 0) {
    const double along = t * std::sin(bearing_rad - az);  // hit point . tangent
    if (std::abs(along - offset_m) > half_length_m) return std::numeric_limits<double>::infinity();
  }
  return t;
}

void sortCandidatesAfterFirst(Estimate& e) {
  const int n = std::min(e.num_candidates, kMaxBearingCandidates);
  for (int i = 2; i < n; ++i) {
    const BearingCandidate c = e.candidates[i];
    int j = i;
    for (; j > 1 && e.candidates[j - 1].relative_power < c.relative_power; --j) e.candidates[j] = e.candidates[j - 1];
    e.candidates[j] = c;
  }
}

SensorSetup setupOf(const AoaSensorInfo& info) {
  SensorSetup s;
  s.geometry = info.geometry;
  s.schedule = info.schedule;
  s.carrier_frequency_hz = info.carrier_frequency_hz;
  return s;
}

}  // namespace leash::aoa
