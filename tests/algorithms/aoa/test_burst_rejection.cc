#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "leash/aoa/azel_music.h"
#include "leash/aoa/covariance.h"
#include "leash/aoa/music_estimator.h"
#include "leash/aoa/snapshots.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "synth.h"

namespace leash::aoa {
namespace {

double burstErrorDeg(double a, double b) { return std::abs(rad2deg(wrapToPi(a - b))); }

// The paper's array (8 slots of 1024 samples, 64 settle, 8 sub-blocks of 120) with a beacon 40 dB above
// the noise and a white burst `power_db` above the beacon from 100 deg on cycle samples [begin, end).
test::SynthConfig burstConfig(double bearing_rad, int begin, int end, double power_db = 20) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 40;
  c.paths = {test::Path{test::sourceAt(bearing_rad), {1.0, 0.0}}};
  c.interferer.enabled = true;
  c.interferer.p_A_source = test::sourceAt(deg2rad(100.0));
  c.interferer.power_db = power_db;
  c.interferer.on_begin = begin;
  c.interferer.on_end = end;
  return c;
}

// Sub-block j of slot s holds samples [s 1024 + 64 + 120 j, + 120): is any of them in [begin, end)?
bool inBurst(int slot, int j, int begin, int end) {
  const int n0 = slot * 1024 + 64 + 120 * j;
  return n0 < end && n0 + 120 > begin;
}

// The front end's mask of one cycle with the given rejection.
int maskOf(const test::SynthConfig& c, const BurstRejection& b, Eigen::MatrixXd& clean) {
  const SnapshotLayout layout(c.geometry, c.schedule, 8);
  Rng rng(7, "burst_mask");
  const AoaCycle cyc = test::synthesize(c, rng);
  Eigen::MatrixXcd y(8, 8), z(8, 8);
  Eigen::MatrixXd p(8, 8);
  clean.resize(8, 8);
  std::vector<double> scratch;
  toneSnapshotsRejectingBursts(cyc, layout, c.tone_offset_hz / c.sample_rate_hz, true, b, y, z, p, clean, scratch);
  return flagBurstSubBlocks(z, p, b, clean, scratch);
}

TEST(BurstRejection, TheDetectorFlagsExactlyTheSubBlocksABurstTouches) {
  // From sub-block 3 of slot 2 (sample 2548) through slot 3 to sub-block 1 of slot 4 (sample 4395).
  const int begin = 2 * 1024 + 500, end = 4 * 1024 + 300;
  const test::SynthConfig c = burstConfig(deg2rad(-30.0), begin, end);
  BurstRejection b;
  b.min_clean_subblocks = 1;
  b.max_left_out_elements = 1;  // slot 3 has no clean sub-block: left out whole, so the mask is the burst
  Eigen::MatrixXd clean;
  EXPECT_EQ(maskOf(c, b, clean), 5 + 8 + 2);
  for (int e = 0; e < 8; ++e)
    for (int j = 0; j < 8; ++j) EXPECT_EQ(clean(e, j), inBurst(e, j, begin, end) ? 0.0 : 1.0) << e << ", " << j;

  // The default: an element inside the burst keeps all its sub-blocks; the partial slots lose theirs.
  maskOf(c, BurstRejection{}, clean);
  EXPECT_EQ(clean.row(3).sum(), 8.0);
  EXPECT_EQ(clean.row(2).sum(), 3.0);
  EXPECT_EQ(clean.row(4).sum(), 6.0);
  EXPECT_EQ(clean.sum(), 64.0 - 7.0);

  // More elements inside bursts than may be left out: they keep all their sub-blocks.
  b.max_left_out_elements = 0;
  maskOf(c, b, clean);
  EXPECT_EQ(clean.row(3).sum(), 8.0);

  // Without a burst nothing is flagged.
  test::SynthConfig quiet = c;
  quiet.interferer.enabled = false;
  EXPECT_EQ(maskOf(quiet, BurstRejection{}, clean), 0);
  EXPECT_EQ(clean.sum(), 64.0);
}

TEST(BurstRejection, KeepsThePaperMethodOnTheBeaconWhereWithoutItTheBurstPullsItOff) {
  // A burst inside slot 2 (sub-blocks 3-6): the slot keeps 4 clean sub-blocks.
  const double az = deg2rad(-30.0);
  const test::SynthConfig c = burstConfig(az, 2 * 1024 + 500, 2 * 1024 + 900, 30);
  MusicParams on, off;
  on.burst_rejection = true;
  MusicEstimator est_on(on, test::setupOf(c)), est_off(off, test::setupOf(c));
  double max_on = 0, mean_off = 0;
  for (int i = 0; i < 10; ++i) {
    Rng rng(200 + i, "burst");
    const AoaCycle cyc = test::synthesize(c, rng, i);
    max_on = std::max(max_on, burstErrorDeg(est_on.estimate(cyc).bearing_rad, az));
    EXPECT_EQ(est_on.lastLeftOutSubBlocks(), 4);
    mean_off += burstErrorDeg(est_off.estimate(cyc).bearing_rad, az) / 10;
  }
  EXPECT_LT(max_on, 0.5);
  EXPECT_GT(mean_off, 10.0);  // measured: 0.02 deg at most with rejection, 51 deg on average without
}

TEST(BurstRejection, AzelMusicWithoutTheElementsInsideABurst) {
  // A burst over the whole of slots 3 and 4 and part of 5: with up to two elements left out, azel_music
  // runs on the other six; keeping them (burst_max_left_out_elements 0, the default) or no rejection
  // (burst_rejection off, the default) lets the burst pull it off.
  const double az = deg2rad(-30.0);
  const test::SynthConfig c = burstConfig(az, 3 * 1024, 5 * 1024 + 500, 30);
  AzelMusicParams drop, keep, off;
  drop.burst_rejection = keep.burst_rejection = true;
  drop.burst_max_left_out_elements = 2;
  AzelMusicEstimator est_drop(drop, test::setupOf(c)), est_keep(keep, test::setupOf(c)), est_off(off, test::setupOf(c));
  double max_drop = 0, mean_keep = 0, mean_off = 0;
  for (int i = 0; i < 10; ++i) {
    Rng rng(300 + i, "burst");
    const AoaCycle cyc = test::synthesize(c, rng, i);
    const Estimate e = est_drop.estimate(cyc);
    max_drop = std::max(max_drop, burstErrorDeg(e.bearing_rad, az));
    EXPECT_GT(e.candidates[0].quality, 0.99);  // the kept array's fit, not diluted by the left-out elements
    mean_keep += burstErrorDeg(est_keep.estimate(cyc).bearing_rad, az) / 10;
    mean_off += burstErrorDeg(est_off.estimate(cyc).bearing_rad, az) / 10;
  }
  EXPECT_LT(max_drop, 0.5);  // measured: 0.007 deg at most; keeping them 24 deg, no rejection 20 deg on average
  EXPECT_GT(mean_keep, 5.0);
  EXPECT_GT(mean_off, 5.0);
}

TEST(BurstRejection, WithNothingFlaggedTheEstimateIsBitForBitTheOneWithout) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 20;
  c.paths = {test::Path{test::sourceAt(deg2rad(40.0)), {1.0, 0.0}}};
  MusicParams m_on;
  m_on.burst_rejection = true;
  AzelMusicParams a_off;
  a_off.burst_rejection = false;
  MusicEstimator music_on(m_on, test::setupOf(c)), music_off(MusicParams{}, test::setupOf(c));
  AzelMusicEstimator azel_on(AzelMusicParams{}, test::setupOf(c)), azel_off(a_off, test::setupOf(c));
  for (int i = 0; i < 5; ++i) {
    Rng rng(400 + i, "burst_same");
    const AoaCycle cyc = test::synthesize(c, rng, i);
    EXPECT_EQ(music_on.estimate(cyc).bearing_rad, music_off.estimate(cyc).bearing_rad);
    EXPECT_EQ(music_on.lastLeftOutSubBlocks(), 0);
    const Estimate a = azel_on.estimate(cyc), b = azel_off.estimate(cyc);
    EXPECT_EQ(a.bearing_rad, b.bearing_rad);
    EXPECT_EQ(a.elevation_rad, b.elevation_rad);
    EXPECT_EQ(a.candidates[0].quality, b.candidates[0].quality);
  }
}

TEST(BurstRejection, MaskedCorrelationAveragesCleanPairsAndZeroesLeftOutElements) {
  Eigen::MatrixXcd y(3, 4);
  y << 1, 2, 3, 4,  //
      std::complex<double>(0, 1), 1, 100, 1,  //
      5, 5, 5, 5;
  Eigen::MatrixXd clean = Eigen::MatrixXd::Ones(3, 4);
  Eigen::MatrixXcd c(3, 3), ref(3, 3);
  maskedCorrelation(y, clean, 1, c);
  cyclicCorrelation(y, 1, ref);
  EXPECT_LT((c - ref).norm(), 1e-12);
  clean(1, 2) = 0;  // the 100
  maskedCorrelation(y, clean, 1, c);
  // Entry (0, 1): pairs j = 0, 1, 2 of y_0[j] conj(y_1[j + 1]); j = 1 pairs with the left-out y_1[2].
  EXPECT_LT(std::abs(c(0, 1) - (1.0 * 1.0 + 3.0 * 1.0) / 2.0), 1e-12);
  clean.row(2).setZero();
  maskedCorrelation(y, clean, 1, c);
  EXPECT_EQ(c.row(2).norm(), 0.0);
  EXPECT_EQ(c.col(2).norm(), 0.0);
  maskedCorrelation(y, clean, 0, c);  // lag 0: the sample covariance of the clean snapshots
  EXPECT_LT(std::abs(c(1, 1) - 1.0), 1e-12);
}

std::string musicError(const MusicParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

std::string azelError(const AzelMusicParams& p) {
  try {
    AzelMusicEstimator est(p, test::setupOf(test::paperConfig()));
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(BurstRejection, BadParametersNameTheField) {
  MusicParams p;
  p.burst_rejection = true;
  EXPECT_EQ(musicError(p), "");
  p.front_end = FrontEnd::kProduct;
  p.burst_min_clean_subblocks = 9;
  EXPECT_EQ(musicError(p), "");  // the product front end ignores burst rejection
  p = MusicParams();
  p.burst_threshold_db = 0.5;
  EXPECT_EQ(musicError(p), "burst_threshold_db: expected a number in [1, 60], got 0.5");
  p = MusicParams();
  p.burst_min_clean_subblocks = 0;
  EXPECT_EQ(musicError(p), "burst_min_clean_subblocks: expected an integer >= 1, got 0");
  p.burst_rejection = true;
  p.burst_min_clean_subblocks = 9;
  EXPECT_EQ(musicError(p), "burst_min_clean_subblocks: expected an integer <= snapshots_per_slot = 8, got 9");
  p = MusicParams();
  p.burst_max_left_out_elements = -1;
  EXPECT_EQ(musicError(p), "burst_max_left_out_elements: expected an integer >= 0, got -1");
  AzelMusicParams a;
  a.burst_rejection = true;
  a.burst_max_left_out_elements = 7;
  EXPECT_EQ(azelError(a),
            "burst_max_left_out_elements: expected an integer < 7 (the ring elements - num_sources), got 7");
  a.burst_max_left_out_elements = 6;
  EXPECT_EQ(azelError(a), "");
  a.num_sources = 2;
  EXPECT_EQ(azelError(a),
            "burst_max_left_out_elements: expected an integer < 6 (the ring elements - num_sources), got 6");
  a.burst_rejection = false;
  EXPECT_EQ(azelError(a), "");
}

}  // namespace
}  // namespace leash::aoa
