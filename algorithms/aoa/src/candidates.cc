#include "leash/aoa/candidates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::aoa {
namespace {

const CandidatesParams& validated(const CandidatesParams& p) {
  p.validate();
  return p;
}

// |a - b| on the circle [rad].
double angularDistance(double a, double b) { return std::abs(wrapToPi(a - b)); }

}  // namespace

const params::Choices<CandidateSelector>& candidateSelectorChoices() {
  static const params::Choices<CandidateSelector> c{{CandidateSelector::kSpectrumSupport, "spectrum_support"},
                                                    {CandidateSelector::kAzelFirst, "azel_first"}};
  return c;
}

MusicParams CandidatesParams::paperMusicDefaults() {
  MusicParams m;
  m.bias_correction = false;
  return m;
}

void CandidatesParams::validate() const {
  params::checkFields(*this);
  if (!(range_min_m < range_max_m))
    throw ParamError("range_max_m", "expected a number > range_min_m = " + params::formatNumber(range_min_m) +
                                        ", got " + params::formatNumber(range_max_m));
}

CandidatesEstimator::CandidatesEstimator(const CandidatesParams& params, const SensorSetup& setup)
    : params_(validated(params)), azel_(params.azel_music, setup), paper_(params.music, setup, "candidates/music") {}

double CandidatesEstimator::wallWeight(double bearing_rad) const {
  double hit = std::numeric_limits<double>::infinity();  // nearest known wall along the ray
  for (const KnownWall& w : params_.walls) hit = std::min(hit, w.rayDistance(bearing_rad));
  for (const KnownWall& w : extra_walls_) hit = std::min(hit, w.rayDistance(bearing_rad));
  const bool hinted = hint_min_m_ < hint_max_m_;
  const double lo = hinted ? hint_min_m_ : params_.range_min_m, hi = hinted ? hint_max_m_ : params_.range_max_m;
  const double f = std::clamp((std::min(hit, hi) - lo) / (hi - lo), 0.0, 1.0);
  return params_.behind_wall_weight + (1.0 - params_.behind_wall_weight) * f;
}

Estimate CandidatesEstimator::estimate(const AoaCycle& cycle) {
  const Estimate ea = azel_.estimate(cycle);
  const Estimate ep = paper_.estimate(cycle);
  if (!ea.valid && !ep.valid) return Estimate{};

  // Merge into at most 2 * kMaxBearingCandidates directions, each with its score.
  struct Direction {
    BearingCandidate c;
    double score = 0.0;
    double fraction = 0.0;   // F(d), spectrum_support
    double wall = 1.0;       // wallWeight of its bearing
    int order = 0;           // position in the merged list
    bool paper_first = false;  // the paper's first candidate
    bool from_azel = false;
    int near_of = -1;          // a paper candidate listed beside the direction it is within merge_deg of
  };
  std::array<Direction, 2 * kMaxBearingCandidates> dirs{};
  int n = 0;
  const double merge = deg2rad(params_.merge_deg), near_keep = deg2rad(params_.near_keep_deg);
  // Adds c unless an earlier direction is within merge_deg; returns the index of the direction it is.
  // A paper candidate within merge_deg of a direction but at least near_keep_deg from every direction
  // is listed too (near_of: that direction), and the direction it is stays the returned one.
  auto add = [&](const BearingCandidate& c, bool from_azel) {
    int same = -1;
    double nearest = kPi;
    for (int i = 0; i < n; ++i) {
      const double d = angularDistance(dirs[i].c.bearing_rad, c.bearing_rad);
      if (d < merge && same < 0) same = i;
      nearest = std::min(nearest, d);
    }
    if (same >= 0 && (from_azel || nearest < near_keep)) return same;
    dirs[n].c = c;
    dirs[n].order = n;
    dirs[n].from_azel = from_azel;
    dirs[n].near_of = same;
    ++n;
    return same >= 0 ? same : n - 1;
  };
  if (ea.valid)
    for (int i = 0; i < ea.num_candidates; ++i) add(ea.candidates[i], true);
  if (ep.valid)
    for (int i = 0; i < ep.num_candidates; ++i) {
      const int k = add(ep.candidates[i], false);
      if (i == 0) dirs[k].paper_first = true;
    }

  // The paper's first opposite azel_music's first: the ring's own front-back near-ambiguity.
  const bool antipodal = ea.valid && ep.valid &&
                         angularDistance(ep.bearing_rad, ea.bearing_rad + kPi) < deg2rad(params_.antipodal_deg);
  for (int i = 0; i < n; ++i) {
    const double w = wallWeight(dirs[i].c.bearing_rad);
    dirs[i].wall = w;
    if (params_.selector == CandidateSelector::kSpectrumSupport) {
      double f = 0.0;
      if (dirs[i].from_azel) {
        f = dirs[i].c.quality;
      } else if (ea.valid) {
        double el = 0.0;
        f = azel_.bestFractionAt(dirs[i].c.bearing_rad, el);
        dirs[i].c.elevation_rad = el;
      }
      dirs[i].fraction = f;
      if (dirs[i].paper_first && !antipodal) f /= params_.paper_support_ratio;
      dirs[i].score = w * f;
    } else {
      dirs[i].score = w * std::pow(0.5, dirs[i].order);
    }
    // A near direction ranks below the one it is near (its parent has a lower index, scored already).
    if (dirs[i].near_of >= 0) dirs[i].score = std::min(dirs[i].score, dirs[dirs[i].near_of].score * (1.0 - 1e-9));
  }
  // Past a reflection: azel_music's first (order 0) behind a known wall, the paper's first less so.
  if (params_.selector == CandidateSelector::kSpectrumSupport && params_.paper_past_reflection && ea.valid &&
      dirs[0].from_azel && dirs[0].wall < 1.0) {
    for (int i = 1; i < n; ++i)
      if (dirs[i].paper_first && dirs[i].wall > dirs[0].wall) {
        double top = 0.0;
        for (int j = 0; j < n; ++j) top = std::max(top, dirs[j].score);
        dirs[i].score = std::max(top * (1.0 + 1e-9), std::numeric_limits<double>::min());
      }
  }
  // Stable insertion sort by decreasing score (std::stable_sort may allocate; n <= 16).
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && dirs[j].score > dirs[j - 1].score; --j) std::swap(dirs[j], dirs[j - 1]);
  // Each estimator's own first stays in the list: the last kept slot goes to one that was cut.
  const int keep = std::min(n, params_.max_candidates);
  for (int i = keep; i < n && keep >= 2; ++i)
    if (dirs[i].paper_first || (dirs[i].from_azel && dirs[i].order == 0)) {
      bool last_is_first = dirs[keep - 1].paper_first || (dirs[keep - 1].from_azel && dirs[keep - 1].order == 0);
      if (!last_is_first) std::swap(dirs[keep - 1], dirs[i]);
    }

  Estimate e;
  e.valid = true;
  e.tone_offset_hz = ea.valid ? ea.tone_offset_hz : ep.tone_offset_hz;
  e.num_candidates = keep;
  const double best = dirs[0].score;
  for (int i = 0; i < e.num_candidates; ++i) {
    BearingCandidate c = dirs[i].c;
    c.quality = params_.selector == CandidateSelector::kSpectrumSupport ? dirs[i].fraction : c.quality;
    c.relative_power = best > 0 ? dirs[i].score / best : (i == 0 ? 1.0 : 0.0);
    e.candidates[i] = c;
  }
  e.bearing_rad = e.candidates[0].bearing_rad;
  e.elevation_rad = e.candidates[0].elevation_rad;
  // The pseudo-spectrum at the first direction, 1 / (1 - F) (the azel_first selector: its source's).
  const double f0 = e.candidates[0].quality;
  e.peak_db = f0 > 0 && f0 < 1 ? -10.0 * std::log10(1.0 - f0) : 0.0;
  return e;
}

}  // namespace leash::aoa
