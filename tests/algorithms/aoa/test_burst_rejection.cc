#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "leash/aoa/covariance.h"
#include "leash/aoa/snapshots.h"
#include "leash/core/angles.h"
#include "synth.h"

namespace leash::aoa {
namespace {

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

}  // namespace
}  // namespace leash::aoa
