#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "leash/aoa/estimator.h"
#include "leash/aoa/music_estimator.h"
#include "leash/core/angles.h"
#include "alloc_counter.h"
#include "synth.h"

namespace leash::aoa {
namespace {

MusicParams baselineParams() {
  MusicParams p;
  p.front_end = FrontEnd::kProduct;
  p.correlation = Correlation::kSample;
  p.smoothing = Smoothing::kNone;
  return p;
}

double absErrDeg(const Estimate& e, double truth_rad) { return std::abs(rad2deg(angleDiff(e.bearing_rad, truth_rad))); }

struct BiasStats {
  double max_deg = 0, mean_deg = 0;
};

// Noise-free error of `p` over every integer bearing, through the whole estimate() pipeline.
BiasStats noiseFreeErrors(const MusicParams& p) {
  test::SynthConfig c = test::paperConfig();
  c.slot_phase_jitter_rad = 0.8;
  MusicEstimator est(p, test::setupOf(c));
  BiasStats s;
  for (int deg = 0; deg < 360; ++deg) {
    c.paths = {test::Path{test::sourceAt(deg2rad(deg)), {1.0, 0.0}}};
    Rng rng(1, "noise_free");
    const Estimate e = est.estimate(test::synthesize(c, rng));
    EXPECT_TRUE(e.valid);
    EXPECT_GE(e.bearing_rad, -kPi);
    EXPECT_LT(e.bearing_rad, kPi);
    const double err = absErrDeg(e, deg2rad(deg));
    s.max_deg = std::max(s.max_deg, err);
    s.mean_deg += err / 360;
  }
  return s;
}

TEST(MusicEstimator, NoiseFreeEveryIntegerBearingPaperAndBaseline) {
  // Documented in estimator.h: with bias correction (default) and for element-space MUSIC the
  // noise-free error is below 1e-4 deg (the refinement tolerance is 6e-6 deg): no mirror, no 180 deg flip.
  const BiasStats paper = noiseFreeErrors(MusicParams{});
  EXPECT_LT(paper.max_deg, 1e-4);
  const BiasStats baseline = noiseFreeErrors(baselineParams());
  EXPECT_LT(baseline.max_deg, 1e-4);
}

TEST(MusicEstimator, PhaseModeAliasingBiasWithoutCorrectionIsTheDocumentedOne) {
  // reference/aoa.md: ~0.9 deg mean, 1.4 deg max for M = 3, noise-free; estimator.h documents
  // 1.387 / 0.882 deg (1.370 / 0.873 deg whitened).
  MusicParams p;
  p.bias_correction = false;
  const BiasStats raw = noiseFreeErrors(p);
  EXPECT_NEAR(raw.max_deg, 1.387, 0.01);
  EXPECT_NEAR(raw.mean_deg, 0.882, 0.01);
  p.whiten = true;
  const BiasStats white = noiseFreeErrors(p);
  EXPECT_NEAR(white.max_deg, 1.370, 0.01);
  EXPECT_NEAR(white.mean_deg, 0.873, 0.01);
  p.bias_correction = true;
  EXPECT_LT(noiseFreeErrors(p).max_deg, 1e-4);
  // The bias repeats every 360 / N = 45 deg on the ideal ring.
  MusicEstimator est(MusicParams{}, test::setupOf(test::paperConfig()));
  ASSERT_NE(est.biasTable(), nullptr);
  for (double deg = 0; deg < 45; deg += 3.7)
    EXPECT_NEAR(est.biasTable()->biasAt(deg2rad(deg)), est.biasTable()->biasAt(deg2rad(deg + 45 * 3)), 1e-7);  // refinement tolerance
  EXPECT_NEAR(rad2deg(est.biasTable()->maxAbsBias()), 1.387, 0.01);
}

TEST(MusicEstimator, RefinesFarBelowACoarseGrid) {
  MusicParams p;
  p.grid_step_deg = 5.0;
  test::SynthConfig c = test::paperConfig();
  MusicEstimator est(p, test::setupOf(c));
  EXPECT_EQ(est.spectrumGridRad().size(), 72u);
  for (double deg : {-179.3, -33.3, 0.4, 91.7, 178.9}) {
    c.paths = {test::Path{test::sourceAt(deg2rad(deg)), {1.0, 0.0}}};
    Rng rng(2, "coarse");
    const Estimate e = est.estimate(test::synthesize(c, rng));
    EXPECT_LT(absErrDeg(e, deg2rad(deg)), 1e-3) << deg;
    // The spectrum's grid maximum is the grid point next to the truth.
    const auto& s = est.lastSpectrumDb();
    const int i = static_cast<int>(std::max_element(s.begin(), s.end()) - s.begin());
    EXPECT_LE(std::abs(rad2deg(angleDiff(est.spectrumGridRad()[i], deg2rad(deg)))), 2.5 + 1e-9);
    EXPECT_GE(e.peak_db, s[i] - 1e-9);
    EXPECT_NEAR(e.tone_offset_hz, c.tone_offset_hz, 1.0);
  }
}

// RMSE of `p` at a per-sample, per-channel SNR over random bearings; the CRB of the configuration
// is 1 / (T N (k r)^2 SNR_snap) with T = snapshots_per_slot and SNR_snap the per-snapshot SNR.
double rmseDeg(const MusicParams& p, double snr_db, int trials) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = snr_db;
  c.slot_phase_jitter_rad = 0.5;
  MusicEstimator est(p, test::setupOf(c));
  Rng rng(7, "crb");
  double s2 = 0;
  for (int t = 0; t < trials; ++t) {
    const double b = rng.uniform(-kPi, kPi);
    c.paths = {test::Path{test::sourceAt(b), {1.0, 0.0}}};
    Rng r = rng.child(std::to_string(t));
    const Estimate e = est.estimate(test::synthesize(c, r));
    s2 += std::pow(angleDiff(e.bearing_rad, b), 2);
  }
  return rad2deg(std::sqrt(s2 / trials));
}

double crbDeg(double snap_snr, int t) {
  const test::SynthConfig c = test::paperConfig();
  const double kr = kTwoPi * c.geometry.ringRadius() * c.carrier_hz / kSpeedOfLight;
  return rad2deg(std::sqrt(1.0 / (t * 8 * kr * kr * snap_snr)));
}

TEST(MusicEstimator, ElementSpaceMusicRmseIsNearTheCrb) {
  const int b = (1024 - 64) / 8;  // samples per sub-block
  for (double snr_db : {0.0, 10.0}) {
    const double snr = std::pow(10.0, snr_db / 10.0);
    // Product front end: SNR_snap = B SNR^2 / (2 SNR + 1).
    const double crb_product = crbDeg(b * snr * snr / (2 * snr + 1), 8);
    const double r_product = rmseDeg(baselineParams(), snr_db, 400);
    EXPECT_GT(r_product / crb_product, 0.8) << snr_db;
    EXPECT_LT(r_product / crb_product, 1.25) << snr_db;
    // Tone front end with one reference value per sub-block: SNR_snap = (B SNR)^2 / (2 B SNR + 1).
    MusicParams tone = baselineParams();
    tone.front_end = FrontEnd::kTone;
    tone.tone_slot_reference = false;
    const double crb_tone = crbDeg(b * b * snr * snr / (2 * b * snr + 1), 8);
    const double r_tone = rmseDeg(tone, snr_db, 400);
    EXPECT_GT(r_tone / crb_tone, 0.8) << snr_db;
    EXPECT_LT(r_tone / crb_tone, 1.25) << snr_db;
  }
}

TEST(MusicEstimator, PaperMethodPaysForSmoothingInFreeSpace) {
  // reference/aoa.md: elsewhere than in strong multipath plain MUSIC is more accurate; the beamspace
  // amplifies the noise of modes +-1 (|J_1(k r)| = 0.105). Measured: ~1.0 deg vs ~0.27 deg at 0 dB per sample.
  const double r_paper = rmseDeg(MusicParams{}, 0.0, 200);
  const double r_plain = rmseDeg(baselineParams(), 0.0, 200);
  EXPECT_GT(r_paper, 2.0 * r_plain);
  EXPECT_LT(r_paper, 1.5);
}

struct ErrorSummary {
  double rms_deg = 0, p95_deg = 0, outlier_rate = 0;
};

ErrorSummary summarize(std::vector<double> abs_err_deg) {
  ErrorSummary s;
  std::sort(abs_err_deg.begin(), abs_err_deg.end());
  for (double e : abs_err_deg) {
    s.rms_deg += e * e;
    if (e > 30) s.outlier_rate += 1;
  }
  s.rms_deg = std::sqrt(s.rms_deg / abs_err_deg.size());
  s.outlier_rate /= abs_err_deg.size();
  s.p95_deg = abs_err_deg[static_cast<std::size_t>(0.95 * abs_err_deg.size())];
  return s;
}

// A wall 0.3 m from the array (the plane y = -0.3 m), beacon 2-5 m away on the array's side, image
// source with the reflection coefficient times the spreading ratio d_direct / d_image; 15 dB SNR.
std::vector<ErrorSummary> wallErrors(double reflection, const std::vector<MusicParams>& variants) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 15;
  std::vector<std::unique_ptr<MusicEstimator>> est;
  for (const auto& p : variants) est.push_back(std::make_unique<MusicEstimator>(p, test::setupOf(c)));
  std::vector<std::vector<double>> errs(variants.size());
  Rng rng(11, "wall");
  for (int t = 0; t < 300; ++t) {
    const double b = deg2rad(rng.uniform(0, 180));
    const Eigen::Vector3d src = test::sourceAt(b, rng.uniform(2, 5));
    Eigen::Vector3d img = src;
    img.y() = 2 * -0.3 - src.y();
    c.paths = {test::Path{src, {1.0, 0.0}}, test::Path{img, {reflection * src.norm() / img.norm(), 0.0}}};
    Rng r = rng.child(std::to_string(t));
    const AoaCycle cyc = test::synthesize(c, r);
    for (std::size_t v = 0; v < variants.size(); ++v) errs[v].push_back(absErrDeg(est[v]->estimate(cyc), b));
  }
  std::vector<ErrorSummary> out;
  for (auto& e : errs) out.push_back(summarize(e));
  return out;
}

TEST(MusicEstimator, ForwardBackwardSmoothingBeatsPlainMusicOnAStrongCoherentReflection) {
  // reference/aoa.md, wall 0.3 m, reflection 0.8: plain MUSIC 36 deg std / 139 deg p95 (6 % outliers),
  // phase-mode FB smoothing 8.3 / 18.5 deg. Measured here: plain 37.9 rms / 137.8 p95 / 7.3 %,
  // paper 8.8 rms / 18.2 p95 / 0 %.
  const auto s = wallErrors(0.8, {baselineParams(), MusicParams{}});
  const ErrorSummary& plain = s[0];
  const ErrorSummary& paper = s[1];
  EXPECT_GT(plain.outlier_rate, 0.03);
  EXPECT_GT(plain.p95_deg, 90);
  EXPECT_LT(paper.outlier_rate, 0.01);
  EXPECT_LT(paper.p95_deg, 25);
  EXPECT_LT(paper.rms_deg, 0.5 * plain.rms_deg);
  // With a weaker reflection (0.6) plain MUSIC is the more accurate one. reference/aoa.md: plain
  // 2.6 std / 5.2 p95, FB 6.3 / 13.3 deg; measured here: plain 3.1 rms / 6.8 p95, paper 5.6 / 11.1.
  const auto w = wallErrors(0.6, {baselineParams(), MusicParams{}});
  EXPECT_LT(w[0].p95_deg, w[1].p95_deg);
}

TEST(MusicEstimator, ToneFrontEndRejectsAWidebandInterfererTheProductFrontEndDoesNot) {
  // reference/aoa.md, interferer 40-140 deg away, 10 switching cycles: product 79 / 88 deg,
  // tone 0.05 / 0.15 deg mean abs error at 0 / +10 dB interferer vs beacon power.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 10;
  MusicParams tone_element = baselineParams();
  tone_element.front_end = FrontEnd::kTone;
  tone_element.correlation = Correlation::kCyclic;
  const std::vector<MusicParams> variants{baselineParams(), tone_element, MusicParams{}};
  std::vector<std::unique_ptr<MusicEstimator>> est;
  for (const auto& p : variants) est.push_back(std::make_unique<MusicEstimator>(p, test::setupOf(c)));
  for (double inr_db : {0.0, 10.0}) {
    std::vector<double> sum(variants.size(), 0.0);
    Rng rng(5, "interferer");
    const int trials = 30;
    for (int t = 0; t < trials; ++t) {
      const double b = rng.uniform(-kPi, kPi);
      const double sep = deg2rad(rng.uniform(40, 140)) * (rng.bernoulli(0.5) ? 1 : -1);
      c.paths = {test::Path{test::sourceAt(b, 3.0), {1.0, 0.0}}};
      c.interferer.enabled = true;
      c.interferer.power_db = inr_db;
      c.interferer.p_A_source = test::sourceAt(b + sep, 4.0);
      std::vector<Eigen::MatrixXcd> acc(variants.size(), Eigen::MatrixXcd::Zero(8, 8));
      Eigen::MatrixXcd one;
      Rng r = rng.child(std::to_string(t));
      for (int k = 0; k < 10; ++k) {
        Rng rk = r.child(std::to_string(k));
        const AoaCycle cyc = test::synthesize(c, rk, k);
        for (std::size_t v = 0; v < variants.size(); ++v) {
          est[v]->correlationOf(cyc, one);
          acc[v] += one;
        }
      }
      for (std::size_t v = 0; v < variants.size(); ++v) sum[v] += absErrDeg(est[v]->estimateFromCorrelation(acc[v]), b);
    }
    EXPECT_GT(sum[0] / trials, 30.0) << "product front end, INR " << inr_db;
    EXPECT_LT(sum[1] / trials, 0.3) << "tone front end (element space), INR " << inr_db;
    EXPECT_LT(sum[2] / trials, inr_db > 5 ? 1.0 : 0.5) << "paper method, INR " << inr_db;
  }
}

TEST(MusicEstimator, WrongSizesThrowAndSilenceIsInvalid) {
  const test::SynthConfig c = test::paperConfig();
  MusicEstimator est(MusicParams{}, test::setupOf(c));
  AoaCycle cyc;
  cyc.ch0.assign(8192, {});
  cyc.ch1.assign(8191, {});
  EXPECT_THROW(est.estimate(cyc), std::invalid_argument);
  cyc.ch1.assign(8192, {});
  EXPECT_FALSE(est.estimate(cyc).valid);
  MusicEstimator plain(baselineParams(), test::setupOf(c));
  EXPECT_FALSE(plain.estimate(cyc).valid);
  EXPECT_THROW(est.estimateFromCorrelation(Eigen::MatrixXcd::Identity(3, 3)), std::invalid_argument);
}

TEST(MusicEstimator, PaperEstimateDoesNotAllocate) {
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 5;
  Rng rng(8, "alloc");
  const AoaCycle cyc = test::synthesize(c, rng);
  MusicEstimator est(MusicParams{}, test::setupOf(c));
  est.estimate(cyc);
  const long before = test::allocationCount();
  const Estimate e = est.estimate(cyc);
  const long after = test::allocationCount();
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(after - before, 0);
  // The counter does see allocations.
  const long c0 = test::allocationCount();
  auto v = std::make_unique<std::vector<double>>(16);
  EXPECT_GE(test::allocationCount() - c0, 2);
}

}  // namespace
}  // namespace leash::aoa
