// Bearing candidates (estimator.h) and azimuth-elevation MUSIC (azel_music.h) against analytic cases.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "leash/aoa/azel_music.h"
#include "leash/aoa/candidates.h"
#include "leash/aoa/estimator.h"
#include "leash/aoa/music.h"
#include "leash/aoa/music_estimator.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "alloc_counter.h"
#include "synth.h"

namespace leash::aoa {
namespace {

// A far-field source at azimuth az and elevation el above the array plane.
Eigen::Vector3d sourceAtAzEl(double az_rad, double el_rad, double distance_m = 1e4) {
  return {distance_m * std::cos(el_rad) * std::cos(az_rad), distance_m * std::cos(el_rad) * std::sin(az_rad),
          distance_m * std::sin(el_rad)};
}

double errDeg(double a_rad, double b_rad) { return std::abs(rad2deg(angleDiff(a_rad, b_rad))); }

template <class P>
std::string validateError(const P& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(StrongestSeparatedPeaks, GlobalMaximumFirstThenSeparatedLocalMaximaAcrossTheWrap) {
  // 36 bins of 10 deg: maxima at 3 (value 9), 5 (8: 2 bins from 3), 20 (7), 35 (6: 4 bins from 3 across
  // the wrap) and a plateau 10-11 whose first bin counts (s[i] > s[i - 1] and s[i] >= s[i + 1]).
  std::vector<double> s(36, 0.0);
  s[3] = 9;
  s[5] = 8;
  s[20] = 7;
  s[35] = 6;
  s[10] = 2;
  s[11] = 2;
  int out[8];
  ASSERT_EQ(strongestSeparatedPeaks(s, 3, 8, out), 4);
  EXPECT_EQ(out[0], 3);
  EXPECT_EQ(out[1], 20);
  EXPECT_EQ(out[2], 35);
  EXPECT_EQ(out[3], 10);
  // A separation of 5 bins drops 35 (4 bins from 3 across the wrap); the count is capped by max_peaks.
  ASSERT_EQ(strongestSeparatedPeaks(s, 5, 8, out), 3);
  EXPECT_EQ(out[2], 10);
  EXPECT_EQ(strongestSeparatedPeaks(s, 1, 2, out), 2);
  EXPECT_EQ(out[1], 5);
  EXPECT_EQ(strongestSeparatedPeaks({}, 1, 2, out), 0);
}

TEST(Candidates, OneSourceGivesTheEstimateFirstWithFullQuality) {
  test::SynthConfig c = test::paperConfig();
  c.paths = {test::Path{test::sourceAt(deg2rad(-63.0)), {1.0, 0.0}}};
  Rng rng(3, "one_source");
  const AoaCycle cyc = test::synthesize(c, rng);
  for (const MusicParams& p : {MusicParams{}, [] {
                                 MusicParams b;
                                 b.front_end = FrontEnd::kProduct;
                                 b.correlation = Correlation::kSample;
                                 b.smoothing = Smoothing::kNone;
                                 return b;
                               }()}) {
    MusicEstimator est(p, test::setupOf(c));
    const Estimate e = est.estimate(cyc);
    ASSERT_TRUE(e.valid);
    ASSERT_GE(e.num_candidates, 1);
    EXPECT_LE(e.num_candidates, p.max_candidates);
    EXPECT_EQ(e.candidates[0].bearing_rad, e.bearing_rad);
    EXPECT_EQ(e.candidates[0].relative_power, 1.0);
    // Element space matches the manifold exactly; the phase-mode beamspace keeps its aliasing residual.
    const bool element_space = p.smoothing == Smoothing::kNone;
    EXPECT_GT(e.candidates[0].quality, element_space ? 1.0 - 1e-6 : 0.99);
    EXPECT_TRUE(std::isnan(e.elevation_rad));
    for (int k = 1; k < e.num_candidates; ++k) {
      EXPECT_LT(e.candidates[k].relative_power, 0.01);  // sidelobes of a noise-free single source
      EXPECT_LE(e.candidates[k].relative_power, e.candidates[k - 1].relative_power);
      EXPECT_GE(errDeg(e.candidates[k].bearing_rad, e.bearing_rad), p.candidate_separation_deg - 1.0);
    }
  }
}

TEST(Candidates, TwoSourcesGiveTwoCandidatesStrongestFirst) {
  // Two far-field paths 130 deg apart, the second at 0.6 of the first's amplitude, 20 dB: element-space
  // MUSIC and azel_music put the first candidate on the stronger and the second near the weaker, with
  // less power. A CW beacon's paths are coherent, so with K = 1 the spectrum is the beam pattern of the
  // rank-one mixture and the stronger path's sidelobe pulls the weaker peak (5.7 deg here): 8 deg.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 20;
  const double a1 = deg2rad(20.0), a2 = deg2rad(150.0);
  c.paths = {test::Path{test::sourceAt(a1), {1.0, 0.0}}, test::Path{test::sourceAt(a2), {0.0, 0.6}}};
  Rng rng(4, "two_sources");
  const AoaCycle cyc = test::synthesize(c, rng);
  MusicParams plain;
  plain.front_end = FrontEnd::kProduct;
  plain.correlation = Correlation::kSample;
  plain.smoothing = Smoothing::kNone;
  MusicEstimator music(plain, test::setupOf(c));
  AzelMusicEstimator azel(AzelMusicParams{}, test::setupOf(c));
  for (Estimator* est : {static_cast<Estimator*>(&music), static_cast<Estimator*>(&azel)}) {
    SCOPED_TRACE(est->name());
    const Estimate e = est->estimate(cyc);
    ASSERT_TRUE(e.valid);
    ASSERT_GE(e.num_candidates, 2);
    EXPECT_LT(errDeg(e.candidates[0].bearing_rad, a1), 3.0);
    EXPECT_LT(errDeg(e.candidates[1].bearing_rad, a2), 8.0);
    EXPECT_LT(e.candidates[1].relative_power, 1.0);
    EXPECT_GT(e.candidates[1].quality, 0.0);
    EXPECT_LE(e.candidates[1].quality, e.candidates[0].quality);
  }
}

TEST(AzelMusic, NoiseFreePlaneWaveGivesItsAzimuthAndElevation) {
  test::SynthConfig c = test::paperConfig();
  c.slot_phase_jitter_rad = 0.8;
  AzelMusicEstimator est(AzelMusicParams{}, test::setupOf(c));
  const double cases[][2] = {{37.0, 0.0}, {-120.0, 5.0}, {0.0, 12.5}, {91.3, 21.0}, {-179.0, 25.0}, {200.0, 30.0},
                             {64.0, 38.0}};
  for (const auto& [az_deg, el_deg] : cases) {
    SCOPED_TRACE(std::to_string(az_deg) + " / " + std::to_string(el_deg));
    c.paths = {test::Path{sourceAtAzEl(deg2rad(az_deg), deg2rad(el_deg)), {1.0, 0.0}}};
    Rng rng(5, "azel_noise_free");
    const Estimate e = est.estimate(test::synthesize(c, rng));
    ASSERT_TRUE(e.valid);
    EXPECT_LT(errDeg(e.bearing_rad, deg2rad(az_deg)), 1e-3);
    // Near the plane the elevation is flat to first order (cos el): a looser but still tight bound.
    EXPECT_NEAR(rad2deg(e.elevation_rad), el_deg, el_deg < 1 ? 0.5 : 0.01);
    EXPECT_EQ(e.candidates[0].elevation_rad, e.elevation_rad);
    EXPECT_GT(e.candidates[0].quality, 1.0 - 1e-6);
  }
}

TEST(AzelMusic, BelowThePlaneReportsTheMagnitude) {
  // A planar ring sees -el as +el (the manifold depends on cos el only).
  test::SynthConfig c = test::paperConfig();
  c.paths = {test::Path{sourceAtAzEl(deg2rad(45.0), deg2rad(-18.0)), {1.0, 0.0}}};
  Rng rng(6, "azel_below");
  AzelMusicEstimator est(AzelMusicParams{}, test::setupOf(c));
  const Estimate e = est.estimate(test::synthesize(c, rng));
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(rad2deg(e.elevation_rad), 18.0, 0.01);
  EXPECT_LT(errDeg(e.bearing_rad, deg2rad(45.0)), 1e-3);
}

TEST(AzelMusic, KeepsTheAzimuthWhereThePhaseModeMethodFlips) {
  // reference/aoa.md: at 30 deg elevation the phase-mode method is about 180 deg off on a clean path
  // (the mode +-1 sign flip); azel_music is not.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 10;
  const double az = deg2rad(-75.0);
  c.paths = {test::Path{sourceAtAzEl(az, deg2rad(30.0)), {1.0, 0.0}}};
  Rng rng(7, "azel_flip");
  const AoaCycle cyc = test::synthesize(c, rng);
  MusicEstimator paper(MusicParams{}, test::setupOf(c));
  AzelMusicEstimator azel(AzelMusicParams{}, test::setupOf(c));
  EXPECT_GT(errDeg(paper.estimate(cyc).bearing_rad, az), 90.0);
  const Estimate e = azel.estimate(cyc);
  EXPECT_LT(errDeg(e.bearing_rad, az), 1.0);
  EXPECT_NEAR(rad2deg(e.elevation_rad), 30.0, 2.0);
}

TEST(AzelMusic, ToneFrontEndRejectsAWidebandInterferer) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 10;
  const double az = deg2rad(10.0);
  c.paths = {test::Path{sourceAtAzEl(az, deg2rad(12.0)), {1.0, 0.0}}};
  c.interferer.enabled = true;
  c.interferer.p_A_source = test::sourceAt(deg2rad(110.0));
  c.interferer.power_db = 10;
  AzelMusicParams product;
  product.front_end = FrontEnd::kProduct;
  product.correlation = Correlation::kSample;
  AzelMusicEstimator tone(AzelMusicParams{}, test::setupOf(c)), prod(product, test::setupOf(c));
  double tone_err = 0, prod_err = 0;
  for (int i = 0; i < 10; ++i) {
    Rng rng(100 + i, "azel_interferer");
    const AoaCycle cyc = test::synthesize(c, rng, i);
    tone_err += errDeg(tone.estimate(cyc).bearing_rad, az) / 10;
    prod_err += errDeg(prod.estimate(cyc).bearing_rad, az) / 10;
  }
  EXPECT_LT(tone_err, 1.0);
  EXPECT_GT(prod_err, 20.0);
}

TEST(AzelMusic, EstimateDoesNotAllocateAndSilenceIsInvalid) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 5;
  Rng rng(9, "azel_alloc");
  const AoaCycle cyc = test::synthesize(c, rng);
  AzelMusicEstimator est(AzelMusicParams{}, test::setupOf(c));
  est.estimate(cyc);
  const long before = test::allocationCount();
  const Estimate e = est.estimate(cyc);
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(static_cast<int>(est.lastSpectrumDb().size()), 180);
  EXPECT_EQ(static_cast<int>(est.elevationGridRad().size()), 21);
  AoaCycle zero;
  zero.sample_rate_hz = cyc.sample_rate_hz;
  zero.ch0.assign(cyc.ch0.size(), {});
  zero.ch1.assign(cyc.ch1.size(), {});
  EXPECT_FALSE(est.estimate(zero).valid);
  EXPECT_THROW(est.estimateFromCorrelation(Eigen::MatrixXcd::Identity(3, 3)), std::invalid_argument);
}

TEST(CandidatesEstimator, ElevatedBeaconKeepsAzelMusicsBearingAndListsThePapersFlip) {
  // 30 deg above the plane the paper's method is ~180 deg off (previous test); azel_music's spectrum
  // hardly supports that direction, so the combined estimate is azel_music's and the flip is a later
  // candidate.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 10;
  const double az = deg2rad(-75.0);
  c.paths = {test::Path{sourceAtAzEl(az, deg2rad(30.0)), {1.0, 0.0}}};
  Rng rng(7, "azel_flip");
  const AoaCycle cyc = test::synthesize(c, rng);
  MusicEstimator paper(CandidatesParams::paperMusicDefaults(), test::setupOf(c));
  const double paper_bearing = paper.estimate(cyc).bearing_rad;
  ASSERT_GT(errDeg(paper_bearing, az), 90.0);
  CandidatesEstimator est(CandidatesParams{}, test::setupOf(c));
  const Estimate e = est.estimate(cyc);
  ASSERT_TRUE(e.valid);
  EXPECT_LT(errDeg(e.bearing_rad, az), 1.0);
  EXPECT_NEAR(rad2deg(e.elevation_rad), 30.0, 2.0);
  bool listed = false;
  for (int i = 1; i < e.num_candidates; ++i) listed |= errDeg(e.candidates[i].bearing_rad, paper_bearing) < 10.0;
  EXPECT_TRUE(listed);
  for (int i = 0; i < e.num_candidates; ++i) {
    EXPECT_GE(e.candidates[i].quality, 0.0);
    EXPECT_LE(e.candidates[i].quality, 1.0);
    EXPECT_LE(e.candidates[i].relative_power, 1.0);
    for (int j = 0; j < i; ++j)
      EXPECT_GE(errDeg(e.candidates[i].bearing_rad, e.candidates[j].bearing_rad), CandidatesParams{}.near_keep_deg);
  }
  EXPECT_EQ(e.candidates[0].relative_power, 1.0);
}

TEST(CandidatesEstimator, ListsThePapersBearingAFewDegreesFromAzelMusicsWithoutChangingTheFirst) {
  // Direct path at 0 deg, its ground image (29 deg below the plane, -0.26) and a coherent scatterer at
  // 35 deg (0.5, +90 deg): the two estimators are pulled 3-10 deg apart, less than merge_deg. The
  // open-space sites of aoa_paper.yaml where azel_music is 11-12 deg off and the paper's method within
  // 10 deg are of this kind: its bearing has to stay a candidate.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 40;
  const double el_g = deg2rad(-29.0);
  c.paths = {test::Path{test::sourceAt(0.0), {1.0, 0.0}},
             test::Path{Eigen::Vector3d(1e3 * std::cos(el_g), 0.0, 1e3 * std::sin(el_g)), {-0.26, 0.0}},
             test::Path{test::sourceAt(deg2rad(35.0)), std::polar(0.5, deg2rad(90.0))}};
  Rng rng(3, "near");
  const AoaCycle cyc = test::synthesize(c, rng);
  const CandidatesParams p;
  AzelMusicEstimator azel(p.azel_music, test::setupOf(c));
  MusicEstimator paper(p.music, test::setupOf(c));
  const double azel_bearing = azel.estimate(cyc).bearing_rad, paper_bearing = paper.estimate(cyc).bearing_rad;
  ASSERT_GT(errDeg(azel_bearing, paper_bearing), p.near_keep_deg);
  ASSERT_LT(errDeg(azel_bearing, paper_bearing), p.merge_deg);

  CandidatesEstimator est(p, test::setupOf(c));
  const Estimate e = est.estimate(cyc);
  ASSERT_TRUE(e.valid);
  int listed = -1;
  for (int i = 0; i < e.num_candidates; ++i)
    if (errDeg(e.candidates[i].bearing_rad, paper_bearing) < 1e-6) listed = i;
  EXPECT_GE(listed, 1);
  // The first is what merging the two gives (near_keep_deg >= merge_deg: never listed apart).
  CandidatesParams merged = p;
  merged.near_keep_deg = p.merge_deg;
  CandidatesEstimator est_merged(merged, test::setupOf(c));
  const Estimate em = est_merged.estimate(cyc);
  EXPECT_EQ(e.bearing_rad, em.bearing_rad);
  for (int i = 0; i < em.num_candidates; ++i) EXPECT_GT(errDeg(em.candidates[i].bearing_rad, paper_bearing), 1e-6);
}

TEST(CandidatesEstimator, WallWeightIsTheShareOfThePlausibleRangeInFrontOfTheWall) {
  CandidatesParams p;  // range 0.5 .. 8 m, behind_wall_weight 0.2
  p.walls = {KnownWall{1.0, 90.0}};
  CandidatesEstimator est(p, test::setupOf(test::paperConfig()));
  EXPECT_DOUBLE_EQ(est.wallWeight(deg2rad(-90.0)), 1.0);                                 // away from the wall
  EXPECT_NEAR(est.wallWeight(deg2rad(90.0)), 0.2 + 0.8 * (1.0 - 0.5) / 7.5, 1e-12);     // meets it at 1 m
  EXPECT_NEAR(est.wallWeight(deg2rad(30.0)), 0.2 + 0.8 * (2.0 - 0.5) / 7.5, 1e-12);     // at 2 m
  // A wall the caller passes counts with the params' walls; the nearer one decides.
  est.setKnownWalls({KnownWall{0.3, 0.0}});
  EXPECT_DOUBLE_EQ(est.wallWeight(deg2rad(0.0)), 0.2);  // meets it at 0.3 m < range_min_m
  EXPECT_NEAR(est.wallWeight(deg2rad(90.0)), 0.2 + 0.8 * (1.0 - 0.5) / 7.5, 1e-12);
  est.setKnownWalls({});
  EXPECT_DOUBLE_EQ(est.wallWeight(deg2rad(0.0)), 1.0);
  // The caller's range window replaces range_min_m .. range_max_m: a beacon within 3 m in front of a
  // wall 2 m away along the ray is mostly not behind it.
  est.setRangeHint(0.5, 3.0);
  EXPECT_NEAR(est.wallWeight(deg2rad(90.0)), 0.2 + 0.8 * (1.0 - 0.5) / 2.5, 1e-12);
  EXPECT_NEAR(est.wallWeight(deg2rad(30.0)), 0.2 + 0.8 * (2.0 - 0.5) / 2.5, 1e-12);
  est.setRangeHint(0.0, 0.0);
  EXPECT_NEAR(est.wallWeight(deg2rad(30.0)), 0.2 + 0.8 * (2.0 - 0.5) / 7.5, 1e-12);
}

TEST(CandidatesEstimator, AKnownWallPutsTheDirectPathBeforeItsStrongerLookingReflection) {
  // Beacon at -60 deg, 2 m, its direct path attenuated (a body in the way: gain 0.4); a metal wall
  // 0.3 m to the left gives an image source mirrored across y = 0.3 m with gain 0.95, which both
  // spectra prefer. The image lies behind the known wall.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 20;
  const Eigen::Vector3d beacon(2.0 * std::cos(deg2rad(-60.0)), 2.0 * std::sin(deg2rad(-60.0)), 0.0);
  const Eigen::Vector3d image(beacon.x(), 0.6 - beacon.y(), 0.0);
  c.paths = {test::Path{beacon, {0.4, 0.0}}, test::Path{image, {-0.95, 0.0}}};
  CandidatesParams p;
  p.walls = {KnownWall{0.3, 90.0}};
  CandidatesEstimator est(p, test::setupOf(c));
  for (int i = 0; i < 5; ++i) {
    Rng rng(40 + i, "wall");
    const Estimate e = est.estimate(test::synthesize(c, rng, i));
    ASSERT_TRUE(e.valid);
    EXPECT_LT(errDeg(e.bearing_rad, deg2rad(-60.0)), 15.0) << "cycle " << i;
    EXPECT_LT(std::sin(e.bearing_rad), 0.0);  // on the open side
  }
}

// A metal wall 1 m to the left images the beacon (at -150 deg, 2.5 m) with |reflection| 0.95, and a
// scatterer 3 m away at -40 deg adds a third coherent path. azel_music's first is the image (behind
// the known wall), its next peak the scatterer; the paper's smoothing stays near the beacon. Past the
// reflection the paper's first comes first; without paper_past_reflection the wall weight alone moves
// the estimate to azel_music's peak in the open, the scatterer, 110 deg off. (Cycles 1-5: in cycle 0
// of this synthesis the paper's own first is on the image too.)
TEST(CandidatesEstimator, PastAReflectionThePapersFirstComesFirst) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 20;
  const double b = deg2rad(-150.0);
  const Eigen::Vector3d beacon(2.5 * std::cos(b), 2.5 * std::sin(b), 0.0);
  const Eigen::Vector3d image(beacon.x(), 2.0 - beacon.y(), 0.0);
  const Eigen::Vector3d scatterer(3.0 * std::cos(deg2rad(-40.0)), 3.0 * std::sin(deg2rad(-40.0)), 0.0);
  c.paths = {test::Path{beacon, {1.0, 0.0}}, test::Path{image, {-0.95, 0.0}}, test::Path{scatterer, {0.0, 0.7}}};
  CandidatesParams on;
  on.walls = {KnownWall{1.0, 90.0}};
  CandidatesParams off = on;
  off.paper_past_reflection = false;
  CandidatesEstimator est_on(on, test::setupOf(c)), est_off(off, test::setupOf(c));
  AzelMusicEstimator azel(AzelMusicParams{}, test::setupOf(c));
  MusicEstimator paper(CandidatesParams::paperMusicDefaults(), test::setupOf(c));
  for (int i = 1; i <= 5; ++i) {
    Rng rng(7 + i, "past_reflection");
    const AoaCycle cyc = test::synthesize(c, rng, i);
    const Estimate a = azel.estimate(cyc), ep = paper.estimate(cyc), e_on = est_on.estimate(cyc),
                   e_off = est_off.estimate(cyc);
    ASSERT_TRUE(a.valid && ep.valid && e_on.valid && e_off.valid);
    EXPECT_LT(errDeg(ep.bearing_rad, b), 15.0) << "cycle " << i;
    EXPECT_GT(std::sin(a.bearing_rad), 0.0) << "cycle " << i;  // azel_music's first: the image, behind the wall
    EXPECT_LT(errDeg(e_on.bearing_rad, b), 15.0) << "cycle " << i;
    EXPECT_GT(errDeg(e_off.bearing_rad, b), 90.0) << "cycle " << i;
  }
}

TEST(CandidatesEstimator, EstimateDoesNotAllocate) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 5;
  Rng rng(9, "cand_alloc");
  const AoaCycle cyc = test::synthesize(c, rng);
  CandidatesEstimator est(CandidatesParams{}, test::setupOf(c));
  est.setKnownWalls({KnownWall{2.0, 45.0}});
  est.estimate(cyc);
  const long before = test::allocationCount();
  const Estimate e = est.estimate(cyc);
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_TRUE(e.valid);
  EXPECT_LE(e.num_candidates, CandidatesParams{}.max_candidates);
}

TEST(CandidatesParams, Messages) {
  CandidatesParams p;
  EXPECT_EQ(validateError(p), "");
  p.range_max_m = 0.5;
  EXPECT_EQ(validateError(p), "range_max_m: expected a number > range_min_m = 0.5, got 0.5");
  p = CandidatesParams();
  p.azel_music.max_candidates = 0;
  EXPECT_EQ(validateError(p), "azel_music.max_candidates: expected an integer in [1, 8], got 0");
  p = CandidatesParams();
  p.walls = {KnownWall{0.0, 90.0}};
  EXPECT_EQ(validateError(p), "walls[0].distance_m: expected a number > 0, got 0");
  p = CandidatesParams();
  p.paper_support_ratio = 0;
  EXPECT_EQ(validateError(p), "paper_support_ratio: expected a number in (0, 1], got 0");
}

TEST(AzelMusicParams, Messages) {
  AzelMusicParams p;
  EXPECT_EQ(validateError(p), "");
  p.elevation_min_deg = 20;
  p.elevation_max_deg = 10;
  EXPECT_EQ(validateError(p), "elevation_max_deg: expected a number > elevation_min_deg = 20, got 10");
  p = AzelMusicParams();
  p.max_candidates = 9;
  EXPECT_EQ(validateError(p), "max_candidates: expected an integer in [1, 8], got 9");
  p = AzelMusicParams();
  p.snapshots_per_slot = 1;
  EXPECT_EQ(validateError(p), "snapshots_per_slot: correlation cyclic needs snapshots_per_slot > cyclic_lag = 1, got 1");
  p = AzelMusicParams();
  p.num_sources = 8;
  try {
    AzelMusicEstimator est(p, test::setupOf(test::paperConfig()));
    ADD_FAILURE() << "expected a ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "num_sources: expected num_sources < 8 (the ring elements), got 8");
  }
  MusicParams m;
  m.candidate_separation_deg = 0.5;
  EXPECT_EQ(validateError(m), "candidate_separation_deg: expected a number in [1, 180], got 0.5");
}

}  // namespace
}  // namespace leash::aoa
