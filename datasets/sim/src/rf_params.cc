#include "leash/sim/rf_params.h"

#include <cmath>
#include <numeric>
#include <string>

#include "leash/core/aoa_sensor.h"
#include "leash/core/angles.h"

namespace leash::sim {

using params::formatNumber;

const params::Choices<RfNoiseMode>& rfNoiseModeChoices() {
  static const params::Choices<RfNoiseMode> choices{{RfNoiseMode::kSnr, "snr"},
                                                    {RfNoiseMode::kLinkBudget, "link_budget"}};
  return choices;
}

void RfReceiverParams::validate() const {
  params::checkFields(*this);
  if (settle_samples >= slot_samples)
    throw ParamError("settle_samples", "expected an integer < slot_samples (" + std::to_string(slot_samples) +
                                           "), got " + std::to_string(settle_samples));
  if (switch_jitter_std_samples > slot_samples / 16.0)
    throw ParamError("switch_jitter_std_samples", "expected a number <= slot_samples / 16 (" +
                                                      formatNumber(slot_samples / 16.0) + "), got " +
                                                      formatNumber(switch_jitter_std_samples));
}

void RfScattererParams::validate() const {
  params::checkFields(*this);
  if (min_distance_m > max_distance_m)
    throw ParamError("min_distance_m", "expected a number <= max_distance_m (" + formatNumber(max_distance_m) +
                                           "), got " + formatNumber(min_distance_m));
  if (min_height_m > max_height_m)
    throw ParamError("min_height_m", "expected a number <= max_height_m (" + formatNumber(max_height_m) +
                                         "), got " + formatNumber(min_height_m));
}

double RfScenarioParams::wavelengthM() const { return kSpeedOfLight / beacon.frequency_hz; }

double RfScenarioParams::ringRadiusM() const {
  return ArrayGeometry::ucaRadiusForSpacing(array.ring_elements, ringSpacingM());
}

double RfScenarioParams::ringSpacingM() const { return array.spacing_wavelengths * wavelengthM(); }

void RfScenarioParams::validate() const {
  params::checkFields(*this);
  const double r = ringRadiusM();
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (!(walls[i].distance_m > r))
      throw ParamError("walls[" + std::to_string(i) + "].distance_m",
                       "expected a number > the ring radius (" + formatNumber(std::round(r * 1e4) / 1e4) + " m), got " +
                           formatNumber(walls[i].distance_m));
  if (std::gcd(receiver.switch_stride, array.ring_elements) != 1)
    throw ParamError("receiver.switch_stride", "expected an integer sharing no factor with ring_elements (" +
                                                   std::to_string(array.ring_elements) + "), got " +
                                                   std::to_string(receiver.switch_stride));
  const double nyquist = receiver.sample_rate_hz / 2.0;
  const double tone = beacon.tone_offset_hz + receiver.cfo_hz;
  if (!(std::abs(tone) < nyquist))
    throw ParamError("beacon.tone_offset_hz", "expected |tone_offset_hz + receiver.cfo_hz| < sample_rate_hz / 2 (" +
                                                  formatNumber(nyquist) + "), got " + formatNumber(tone));
  if (interferer.enabled && !(std::abs(interferer.center_offset_hz) <= nyquist))
    throw ParamError("interferer.center_offset_hz", "expected a number in [-sample_rate_hz / 2, sample_rate_hz / 2] (" +
                                                        formatNumber(nyquist) + " Hz), got " +
                                                        formatNumber(interferer.center_offset_hz));
}

RfScenarioParams RfScenarioParams::ideal() {
  RfScenarioParams p;
  p.receiver.switch_jitter_std_samples = 0.0;
  p.receiver.switch_transient_samples = 0.0;
  p.receiver.phase_noise_linewidth_hz = 0.0;
  p.receiver.cfo_hz = 0.0;
  p.receiver.cfo_std_hz = 0.0;
  p.noise.mode = RfNoiseMode::kSnr;
  p.ground.enabled = false;
  p.walls.clear();
  p.scatterers.count = 0;
  p.hardware.gain_error_std_db = 0.0;
  p.hardware.phase_error_std_deg = 0.0;
  p.hardware.position_error_std_m = 0.0;
  p.hardware.coupling_db = kRfCouplingOffDb;
  p.hardware.reference_coupling_db = kRfCouplingOffDb;
  p.interferer.enabled = false;
  return p;
}

}  // namespace leash::sim
