#include <gtest/gtest.h>

#include <cmath>

#include "leash/aoa/covariance.h"
#include "leash/aoa/music.h"
#include "leash/aoa/snapshots.h"
#include "leash/aoa/tone.h"
#include "leash/core/angles.h"
#include "synth.h"

namespace leash::aoa {
namespace {

std::string layoutError(const TdmSchedule& s) {
  try {
    SnapshotLayout l(test::paperConfig().geometry, s, 8);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SnapshotLayout, SplitsTheUsablePartOfEachSlot) {
  TdmSchedule s;
  s.sequence = {3, 4, 5, 6, 7, 0, 1, 2};
  const SnapshotLayout l(test::paperConfig().geometry, s, 8);
  EXPECT_EQ(l.ringElements(), 8);
  EXPECT_EQ(l.subBlockSamples(), (1024 - 64) / 8);
  EXPECT_EQ(l.blockStart(0, 0), 5 * 1024 + 64);  // element 0 is switched in during slot 5
  EXPECT_EQ(l.blockStart(3, 2), 0 * 1024 + 64 + 2 * 120);
}

TEST(SnapshotLayout, RejectsSchedulesThatDoNotSwitchEveryRingElementOnce) {
  TdmSchedule s;
  s.sequence = {0, 1, 2, 3, 4, 5, 6, 6};
  EXPECT_EQ(layoutError(s), "sequence: element 6 appears in more than one slot");
  s.sequence = {0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(layoutError(s), "sequence: ring element 7 is never switched in");
  s.sequence = {0, 1, 2, 3, 4, 5, 6, 8};
  EXPECT_EQ(layoutError(s), "sequence: slot 7 switches the reference element 8");
  s.sequence = {0, 1, 2, 3, 4, 5, 6, 9};
  EXPECT_EQ(layoutError(s), "sequence: element 9 does not exist (9 elements)");
  s = TdmSchedule();
  s.reference_element = 7;
  EXPECT_EQ(layoutError(s), "schedule: reference_element 7 differs from the geometry's 8");
  s = TdmSchedule();
  s.slot_samples = 70;
  EXPECT_EQ(layoutError(s), "snapshots_per_slot: 8 sub-blocks do not fit in the 6 usable samples of a slot");
}

TEST(SnapshotLayout, CheckCycleNamesTheSizes) {
  const test::SynthConfig c = test::paperConfig();
  const SnapshotLayout l(c.geometry, c.schedule, 8);
  AoaCycle cyc;
  cyc.ch0.resize(8192);
  cyc.ch1.resize(100);
  try {
    checkCycle(cyc, l);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "AoaCycle: expected 8192 samples per channel, got ch0 8192, ch1 100");
  }
}

// Noise-free: both front ends deliver the element-space manifold times one common complex scalar,
// whatever the LO phase and the per-slot common phase jitter (the reference removes both), and
// the switch transient in the settle samples does not leak in.
TEST(FrontEnds, NoiseFreeSnapshotsAreTheManifoldTimesACommonScalar) {
  test::SynthConfig c = test::paperConfig();
  c.slot_phase_jitter_rad = 1.0;
  c.lo_phase_rad = 2.1;
  const double bearing = deg2rad(-117.0);
  c.paths = {test::Path{test::sourceAt(bearing), {0.5, 0.2}}};
  Rng rng(3, "front_end");
  const AoaCycle cyc = test::synthesize(c, rng);
  const SnapshotLayout l(c.geometry, c.schedule, 8);
  const UcaManifold uca(c.geometry, c.carrier_hz);
  Eigen::VectorXcd a(8);
  uca.steering(bearing, a);
  Eigen::MatrixXcd y(8, 8), zr(8, 8);
  ToneOffsetEstimator tone(8192);
  const double f = tone.estimateCyclesPerSample(cyc.ch1, 0.0, 0.5);
  for (int variant = 0; variant < 3; ++variant) {
    if (variant == 0) productSnapshots(cyc, l, y);
    if (variant == 1) toneSnapshots(cyc, l, f, false, y, zr);
    if (variant == 2) toneSnapshots(cyc, l, f, true, y, zr);
    const std::complex<double> s = y(0, 0) / a(0);
    EXPECT_NEAR(std::abs(s), 0.29, 0.01) << variant;  // |gain|^2 (sinc loss of the tone error ~0)
    double worst = 0;
    for (int e = 0; e < 8; ++e)
      for (int j = 0; j < 8; ++j) worst = std::max(worst, std::abs(y(e, j) - s * a(e)));
    EXPECT_LT(worst, 1e-4) << variant;  // the plane-wave manifold vs the exact sphere at 1 km: ~1e-4 rad
  }
}

TEST(ToneOffsetEstimator, FindsTheToneWellBelowOneBinInNoiseAndRespectsTheBand) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 0;
  ToneOffsetEstimator tone(8192);
  EXPECT_EQ(tone.fftSize(), 8192);
  const double bin_hz = c.sample_rate_hz / 8192;
  Rng rng(9, "tone");
  for (double offset_hz : {-301.7e3, -12.3e3, 0.0, 55.55e3, 123.4e3, 420.0e3}) {
    c.tone_offset_hz = offset_hz;
    Rng r = rng.child(std::to_string(offset_hz));
    const AoaCycle cyc = test::synthesize(c, r);
    const double f = tone.estimateCyclesPerSample(cyc.ch1, 0.0, 0.5) * c.sample_rate_hz;
    EXPECT_NEAR(f, offset_hz, 0.05 * bin_hz) << offset_hz;
  }
  // A band that excludes the tone finds something else; an empty band finds nothing.
  c.tone_offset_hz = 100e3;
  Rng r = rng.child("band");
  const AoaCycle cyc = test::synthesize(c, r);
  EXPECT_GT(std::abs(tone.estimateCyclesPerSample(cyc.ch1, 0.2, 0.5)), 0.2 - 1.0 / 8192);
  EXPECT_TRUE(std::isnan(tone.estimateCyclesPerSample(cyc.ch1, 0.6, 0.7)));
  EXPECT_THROW(tone.estimateCyclesPerSample(std::vector<std::complex<float>>(10), 0, 0.5), std::invalid_argument);
}

TEST(Correlations, SampleIsHermitianAndCyclicHasNoNoiseFloor) {
  // Noise only (no beacon): R has the noise power on its diagonal, the lag-1 cyclic correlation
  // averages zero-mean products and is ~1 / sqrt(T) smaller.
  Rng rng(4, "corr");
  const int n = 8, t = 400;
  Eigen::MatrixXcd y(n, t);
  for (int j = 0; j < t; ++j)
    for (int e = 0; e < n; ++e) y(e, j) = rng.complexNormal(1.0);
  Eigen::MatrixXcd r(n, n), c(n, n);
  sampleCovariance(y, r);
  cyclicCorrelation(y, 1, c);
  EXPECT_LT((r - r.adjoint()).norm(), 1e-12);
  EXPECT_NEAR(r.diagonal().real().mean(), 1.0, 0.05);
  EXPECT_LT(c.diagonal().cwiseAbs().maxCoeff(), 5.0 / std::sqrt(t));
  // With a constant beacon term both keep s s^H.
  Eigen::VectorXcd s(n);
  for (int e = 0; e < n; ++e) s(e) = std::polar(3.0, 0.4 * e);
  y.colwise() += s;
  sampleCovariance(y, r);
  cyclicCorrelation(y, 1, c);
  const Eigen::MatrixXcd ss = s * s.adjoint();
  EXPECT_LT((c - ss).norm() / ss.norm(), 0.05);
  EXPECT_GT((r - ss).diagonal().real().mean(), 0.8);  // the noise floor only R carries
  // Not enough snapshots for the lag: zero.
  cyclicCorrelation(y.leftCols(1), 1, c);
  EXPECT_EQ(c.norm(), 0.0);
}

}  // namespace
}  // namespace leash::aoa
