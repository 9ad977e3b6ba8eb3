#pragma once
/// @file candidates.h
/// The combined estimator (`type: candidates`, beyond the paper): azimuth-elevation MUSIC and the
/// paper's smoothed MUSIC on the same cycle, their candidates merged into one list, and a selector
/// that decides which direction comes first.
///
/// Why two: each fails where the other holds (reference/aoa.md; issue 12's measurements). The
/// paper's phase-mode transform loses modes +-1 when the beacon is 10-30 deg above the array plane
/// and then locks about 180 deg off; element-space MUSIC (azel_music) keeps the elevated beacon but
/// follows a strong coherent path (a scatterer near the array, a wall) that the paper's
/// forward-backward smoothing decorrelates.
///
/// Merge: every azel_music candidate, then every candidate of the paper's method farther than
/// `merge_deg` from all of them (one within merge_deg is the same direction: it is not scored on its
/// own and lends that direction its paper-first boost). A paper candidate within merge_deg of a
/// direction but at least `near_keep_deg` from every listed one is still listed, ranked right below
/// that direction's score (it is never first and changes no other score): where a coherent path pulls
/// the two estimators a few degrees apart (ground image plus a scatterer in the beam), the truth is
/// often within 10 deg of the paper's bearing only.
///
/// Score of a merged direction: F(d), the largest signal fraction of azel_music's subspace at its
/// azimuth over the elevation band (AzelMusicEstimator::bestFractionAt; for azel_music's own candidates
/// their quality), in [0, 1]. Selector `spectrum_support` divides the paper's first candidate's score
/// by `paper_support_ratio`: the paper's choice comes first whenever azel_music's own spectrum supports
/// it to at least that share of its peak. Where the paper's smoothing has decorrelated a strong
/// coherent path, azel_music's spectrum still shows the true direction nearly as high as the path it
/// followed (measured: 0.7-0.9 of its peak); where elevation has broken the paper's phase modes, the
/// paper's direction is one azel_music hardly supports (0.1-0.3). Except when the paper's first is
/// within `antipodal_deg` of the opposite of azel_music's first: near the elevation where J_1(k r cos e)
/// vanishes, the odd phase modes are weak on the ring itself, a(az + 180 deg) is close to a(az), and
/// azel_music's spectrum supports the paper's 180-degree flip too; there the paper's first gets no
/// boost. Selector `azel_first` keeps
/// azel_music's order, then the paper's extra candidates, for comparison.
///
/// Known walls (the map of reflectors): a direction whose ray meets a known wall before the beacon
/// could be there is a reflection. Its score is multiplied by
///   behind_wall_weight + (1 - behind_wall_weight) * f,
/// f = the share of the plausible range [range_min_m, range_max_m] (or the caller's setRangeHint window)
/// along the ray in front of the
/// nearest wall it meets (1: meets none there). Walls are infinite vertical planes in frame A, given in
/// the params (`walls`) or per cycle by the caller (setKnownWalls: the follow pipeline's LiDAR walls;
/// the aoa kind's scenario walls).
///
/// Past a reflection (`paper_past_reflection`, spectrum_support): when the map puts azel_music's first
/// direction behind a known wall (its wall weight < 1) and the paper's first direction has a higher wall
/// weight, the paper's first comes first whatever the scores. azel_music's first behind a wall means it
/// follows that wall's coherent image, and with two coherent paths in its single-source subspace its
/// spectrum is no guide to the other directions either (measured, aoa_paper metal_wall: its next peak
/// in the open is a spurious one 50-130 deg off while the paper's is within 10 deg); the paper's
/// forward-backward smoothing is what decorrelates the image.
///
/// Candidates come out in decreasing score (the first max_candidates, where each estimator's own
/// first candidate is kept: it replaces the last otherwise); quality = F(d) (spectrum_support; azel_first: the source
/// estimator's quality), relative_power = score / the best score.
/// The first is the estimate; its elevation is azel_music's where the direction came from it.

#include <string>
#include <vector>

#include "leash/aoa/azel_music.h"
#include "leash/aoa/estimator.h"
#include "leash/aoa/music_estimator.h"
#include "leash/core/params.h"

namespace leash::aoa {

/// How the first candidate is chosen.
enum class CandidateSelector {
  kSpectrumSupport,  ///< highest F(d), the paper's first boosted by 1 / paper_support_ratio (times the wall weight)
  kAzelFirst,        ///< azel_music's order, then the paper's extra candidates (times the wall weight)
};
/// YAML spellings: spectrum_support, azel_first.
const params::Choices<CandidateSelector>& candidateSelectorChoices();

/// `estimator: {type: candidates, candidates: {...}}`.
struct CandidatesParams {
  AzelMusicParams azel_music;
  MusicParams music = paperMusicDefaults();
  CandidateSelector selector = CandidateSelector::kSpectrumSupport;
  double merge_deg = 10.0;
  double near_keep_deg = 3.0;
  double paper_support_ratio = 0.75;
  double antipodal_deg = 20.0;
  bool paper_past_reflection = true;
  std::vector<KnownWall> walls;
  double behind_wall_weight = 0.2;
  double range_min_m = 0.5;
  double range_max_m = 8.0;
  int max_candidates = 4;

  /// The paper's method as `music` runs it here: MusicParams' defaults without the bias table (the
  /// aoa specs' `paper` variant), 3 candidates (burst_rejection off, as in azel_music).
  static MusicParams paperMusicDefaults();

  template <class V>
  void visit(V& v) {
    v.field("azel_music", azel_music, "the azimuth-elevation MUSIC estimator (its own fields)");
    v.field("music", music, "the paper's smoothed MUSIC (its own fields; default: bias_correction false)");
    v.choice("selector", selector, candidateSelectorChoices(),
             "how the first candidate is chosen: spectrum_support (azel_music's spectrum at each direction, the "
             "paper's choice first when that spectrum supports it to paper_support_ratio of its peak) or azel_first "
             "(azel_music's order)");
    v.field("merge_deg", merge_deg,
            "a paper candidate within this of an azel_music candidate is the same direction [deg]",
            params::inRange(0.1, 90));
    v.field("near_keep_deg", near_keep_deg,
            "a paper candidate within merge_deg of a direction but at least this far from every listed one is "
            "listed too, right below that direction (never first); >= merge_deg: never [deg]",
            params::inRange(0, 90));
    v.field("paper_support_ratio", paper_support_ratio,
            "spectrum_support: the paper's first candidate comes first when azel_music's spectrum there reaches this "
            "share of its own peak",
            params::inHalfOpenRange(0, 1));
    v.field("antipodal_deg", antipodal_deg,
            "spectrum_support: no boost for the paper's first candidate within this of the opposite of azel_music's "
            "first (the ring's front-back near-ambiguity at elevation) [deg]",
            params::inRange(0, 90));
    v.field("paper_past_reflection", paper_past_reflection,
            "spectrum_support: when azel_music's first direction lies behind a known wall (wall weight < 1) and the "
            "paper's first less so, the paper's first comes first (azel_music then follows the wall's coherent image)");
    v.field("walls", walls, "known walls in frame A (added to those the caller passes per cycle)");
    v.field("behind_wall_weight", behind_wall_weight,
            "score factor of a direction whose whole plausible range lies behind a known wall",
            params::inRange(0, 1));
    v.field("range_min_m", range_min_m, "nearest the beacon is assumed to be (for the wall test) [m]",
            params::greaterThan(0));
    v.field("range_max_m", range_max_m, "farthest the beacon is assumed to be (for the wall test) [m]",
            params::greaterThan(0));
    v.field("max_candidates", max_candidates, "merged candidates reported per estimate, best first",
            params::inRange(1, kMaxBearingCandidates));
  }
  /// Field bounds (nested estimators included), then range_min_m < range_max_m. Throws ParamError.
  void validate() const;
};

/// The combined estimator (see the file comment). Not thread-safe; estimate() does not allocate once
/// the known walls' count has been seen.
class CandidatesEstimator : public Estimator {
 public:
  /// Validates `params` and builds both estimators for `setup` (ParamError / std::invalid_argument as
  /// theirs).
  CandidatesEstimator(const CandidatesParams& params, const SensorSetup& setup);

  Estimate estimate(const AoaCycle& cycle) override;
  /// azel_music's azimuth spectrum of the last cycle [dB].
  const std::vector<double>& lastSpectrumDb() const override { return azel_.lastSpectrumDb(); }
  std::vector<double> spectrumGridRad() const override { return azel_.spectrumGridRad(); }
  std::string name() const override { return "candidates"; }
  int snapshotsPerSlot() const override { return azel_.snapshotsPerSlot(); }

  /// Walls seen by the caller (frame A), used with params.walls from the next estimate() on until
  /// replaced.
  void setKnownWalls(const std::vector<KnownWall>& walls) override { extra_walls_ = walls; }
  bool usesKnownWalls() const override { return true; }
  /// The plausible range of the wall test becomes [min_m, max_m] (instead of range_min_m..range_max_m)
  /// until replaced; min_m >= max_m goes back to the params'.
  void setRangeHint(double min_m, double max_m) override {
    hint_min_m_ = min_m;
    hint_max_m_ = max_m;
  }
  /// The weight a direction gets from the known walls (params and setKnownWalls), in
  /// [behind_wall_weight, 1]; see the file comment.
  double wallWeight(double bearing_rad) const;

 private:
  CandidatesParams params_;
  AzelMusicEstimator azel_;
  MusicEstimator paper_;
  std::vector<KnownWall> extra_walls_;
  double hint_min_m_ = 0.0, hint_max_m_ = 0.0;
};

}  // namespace leash::aoa
