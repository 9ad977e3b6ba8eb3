#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "expect_error.h"

#include "leash/core/angles.h"
#include "leash/core/aoa_sensor.h"
#include "leash/core/rng.h"
#include "leash/metrics/aoa_metrics.h"

namespace leash::metrics {
namespace {

constexpr int kN = 8;
constexpr double kKr = 4.105;  // reference/aoa.md: r = 0.0817 m at 2.4 GHz

double dbToLin(double db) { return std::pow(10.0, db / 10.0); }
double sqrtDeg(double rad2) { return rad2deg(std::sqrt(rad2)); }

using test_util::expectInvalidArgument;

TEST(Crb, ArrayConstantIs134p8) {
  // 1 / (T SNR CRB_det) = N (k r)^2 = 134.8 for the paper's array.
  const double crb = crbDeterministicRad2(kN, kKr, 1.0, 1.0);
  EXPECT_NEAR(1.0 / crb, 134.8, 0.05);
}

// reference/aoa.md's table, T = 100, N = 8: its sqrt(CRB) column is the stochastic bound
// (the deterministic one gives 0.49 deg at 0 dB, not 0.52).
TEST(Crb, StochasticBoundReproducesTheReferenceTable) {
  const double T = 100;
  EXPECT_NEAR(sqrtDeg(crbStochasticRad2(kN, kKr, T, dbToLin(20))), 0.049, 0.0005);
  EXPECT_NEAR(sqrtDeg(crbStochasticRad2(kN, kKr, T, dbToLin(10))), 0.157, 0.0005);
  EXPECT_NEAR(sqrtDeg(crbStochasticRad2(kN, kKr, T, dbToLin(0))), 0.52, 0.005);
  EXPECT_NEAR(sqrtDeg(crbStochasticRad2(kN, kKr, T, dbToLin(-5))), 1.04, 0.005);
  EXPECT_NEAR(sqrtDeg(crbStochasticRad2(kN, kKr, T, dbToLin(-10))), 2.3, 0.05);
}

TEST(Crb, DeterministicBoundValuesAndRelationToStochastic) {
  const double T = 100;
  EXPECT_NEAR(sqrtDeg(crbDeterministicRad2(kN, kKr, T, dbToLin(20))), 0.049, 0.0005);
  EXPECT_NEAR(sqrtDeg(crbDeterministicRad2(kN, kKr, T, dbToLin(10))), 0.156, 0.0005);
  EXPECT_NEAR(sqrtDeg(crbDeterministicRad2(kN, kKr, T, dbToLin(0))), 0.4935, 0.0005);
  EXPECT_NEAR(sqrtDeg(crbDeterministicRad2(kN, kKr, T, dbToLin(-10))), 1.561, 0.0005);
  for (double snr_db : {-10.0, 0.0, 10.0, 20.0}) {
    const double snr = dbToLin(snr_db);
    EXPECT_NEAR(crbStochasticRad2(kN, kKr, T, snr) / crbDeterministicRad2(kN, kKr, T, snr), 1.0 + 1.0 / (kN * snr),
                1e-12);
  }
  // CRB scales as 1 / T and 1 / SNR.
  EXPECT_NEAR(crbDeterministicRad2(kN, kKr, 400, 2.0) * 8.0, crbDeterministicRad2(kN, kKr, 100, 1.0), 1e-18);
}

// The closed form rests on ||da/dphi||^2 = N (kr)^2 / 2 and a^H da/dphi = 0 at every azimuth; check
// against the Fisher information computed numerically from the steering vector (deterministic model:
// CRB = 1 / (2 T SNR d^H P_a^perp d)), including a 5-element array.
TEST(Crb, ClosedFormMatchesNumericalFisherInformationAtEveryAzimuth) {
  for (int n : {5, 8}) {
    for (double phi_deg = 0; phi_deg < 360; phi_deg += 7.3) {
      const double phi = deg2rad(phi_deg);
      std::vector<std::complex<double>> a(n), d(n);
      for (int i = 0; i < n; ++i) {
        const double g = kTwoPi * i / n;
        a[i] = std::polar(1.0, kKr * std::cos(phi - g));
        d[i] = std::complex<double>(0.0, -kKr * std::sin(phi - g)) * a[i];
      }
      std::complex<double> ad = 0;
      double dd = 0;
      for (int i = 0; i < n; ++i) {
        ad += std::conj(a[i]) * d[i];
        dd += std::norm(d[i]);
      }
      const double dpd = dd - std::norm(ad) / n;  // d^H (I - a a^H / N) d
      const double T = 50, snr = 3.0;
      EXPECT_NEAR(1.0 / (2.0 * T * snr * dpd), crbDeterministicRad2(n, kKr, T, snr), 1e-12)
          << "N = " << n << ", phi = " << phi_deg;
    }
  }
}

// Independent check of the bound's constant: for one source the deterministic maximum-likelihood
// estimate is the peak of a^H R a (the beamformer), whose large-T variance is CRB_sto (Stoica and
// Nehorai 1989). Simulate it on the ideal UCA with a CW source of random phase per snapshot.
double mlBearing(const std::vector<std::vector<std::complex<double>>>& x, int n) {
  std::vector<std::complex<double>> r(static_cast<std::size_t>(n * n), 0.0);  // sum of x x^H
  for (const auto& snap : x) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) r[i * n + k] += snap[i] * std::conj(snap[k]);
    }
  }
  const auto power = [&](double phi) {  // a^H R a
    std::vector<std::complex<double>> a(n);
    for (int i = 0; i < n; ++i) a[i] = std::polar(1.0, kKr * std::cos(phi - kTwoPi * i / n));
    std::complex<double> p = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) p += std::conj(a[i]) * r[i * n + k] * a[k];
    }
    return p.real();
  };
  const int grid = 180;  // 2 deg; the main lobe is tens of degrees wide
  double best = 0, best_p = -1;
  for (int k = 0; k < grid; ++k) {
    const double phi = kTwoPi * k / grid;
    const double p = power(phi);
    if (p > best_p) best_p = p, best = phi;
  }
  double lo = best - kTwoPi / grid, hi = best + kTwoPi / grid;  // golden-section refinement
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double pc = power(c), pd = power(d);
  while (hi - lo > 1e-10) {
    if (pc > pd) {
      hi = d, d = c, pd = pc, c = hi - g * (hi - lo), pc = power(c);
    } else {
      lo = c, c = d, pc = pd, d = lo + g * (hi - lo), pd = power(d);
    }
  }
  return 0.5 * (lo + hi);
}

TEST(Crb, MaximumLikelihoodVarianceReachesTheBound) {
  Rng rng(7, "metrics/crb_ml");
  const int T = 100, trials = 400;
  for (double snr_db : {0.0, 10.0}) {
    const double snr = dbToLin(snr_db);
    double sum_sq = 0;
    for (int trial = 0; trial < trials; ++trial) {
      const double phi = rng.uniform(0, kTwoPi);
      std::vector<std::vector<std::complex<double>>> x(T, std::vector<std::complex<double>>(kN));
      for (auto& snap : x) {
        const std::complex<double> s = std::polar(std::sqrt(snr), rng.uniform(0, kTwoPi));
        for (int i = 0; i < kN; ++i) {
          snap[i] = s * std::polar(1.0, kKr * std::cos(phi - kTwoPi * i / kN)) + rng.complexNormal(1.0);
        }
      }
      const double e = angleDiff(mlBearing(x, kN), phi);
      sum_sq += e * e;
    }
    const double mse = sum_sq / trials;
    // 400 trials: the variance estimate has a relative std of sqrt(2 / 400) = 7 %.
    EXPECT_NEAR(mse / crbStochasticRad2(kN, kKr, T, snr), 1.0, 0.25) << snr_db << " dB";
    EXPECT_GT(mse / crbDeterministicRad2(kN, kKr, T, snr), 0.75) << snr_db << " dB";
  }
}

TEST(Crb, RejectsBadArguments) {
  expectInvalidArgument([] { crbDeterministicRad2(2, kKr, 10, 1); },
                        "crbDeterministicRad2: ring_elements must be >= 3, got 2");
  expectInvalidArgument([] { crbStochasticRad2(8, 0.0, 10, 1); }, "crbStochasticRad2: kr must be > 0, got 0");
  expectInvalidArgument([] { crbStochasticRad2(8, kKr, 0, 1); }, "crbStochasticRad2: snapshots must be > 0, got 0");
  expectInvalidArgument([] { crbDeterministicRad2(8, kKr, 10, -1); },
                        "crbDeterministicRad2: snapshot_snr_lin must be > 0, got -1");
}

TEST(ProductSnapshotSnr, FormulaAndLimits) {
  EXPECT_DOUBLE_EQ(productSnapshotSnr(1.0, 3), 1.0);  // 3 * 1 / 3
  // High SNR: -> B s / 2 (relative deviation 1 / (2 s + 1)).
  EXPECT_NEAR(productSnapshotSnr(1e4, 10) / (10 * 1e4 / 2), 1.0, 1e-4);
  // Low SNR: -> B s^2 (relative deviation 2 s).
  EXPECT_NEAR(productSnapshotSnr(1e-4, 10) / (10 * 1e-8), 1.0, 3e-4);
  EXPECT_LT(productSnapshotSnr(1e-4, 10), 10 * 1e-8);
  expectInvalidArgument([] { productSnapshotSnr(0.0, 1); }, "productSnapshotSnr: per_sample_snr_lin must be > 0, got 0");
  expectInvalidArgument([] { productSnapshotSnr(1.0, 0); }, "productSnapshotSnr: block_samples must be >= 1, got 0");
}

// Simulate y = (1/B) sum (a_b + n_A)(c_b + n_B)^* with a CW tone on both channels and compare the
// measured SNR |a c^*|^2 / E|y - a c^*|^2 with B s^2 / (2 s + 1).
TEST(ProductSnapshotSnr, MonteCarloMatchesFormula) {
  Rng rng(20261213, "metrics/product_snr");
  const struct {
    double s;
    int block;
  } cases[] = {{0.1, 16}, {1.0, 8}, {10.0, 4}, {3.0, 1}, {0.5, 64}};
  const int trials = 20000;
  for (const auto& c : cases) {
    const double amp = std::sqrt(c.s);
    const double phase_a = rng.uniform(0, kTwoPi), phase_c = rng.uniform(0, kTwoPi);
    const double tone = 0.37;  // rad per sample, common to both channels
    const std::complex<double> product = std::polar(amp, phase_a) * std::conj(std::polar(amp, phase_c));
    double noise_power = 0.0;
    std::complex<double> mean_y = 0.0;
    for (int t = 0; t < trials; ++t) {
      std::complex<double> y = 0.0;
      for (int b = 0; b < c.block; ++b) {
        const double theta = tone * (t * c.block + b);
        const std::complex<double> xa = std::polar(amp, phase_a + theta) + rng.complexNormal(1.0);
        const std::complex<double> xb = std::polar(amp, phase_c + theta) + rng.complexNormal(1.0);
        y += xa * std::conj(xb);
      }
      y /= static_cast<double>(c.block);
      mean_y += y;
      noise_power += std::norm(y - product);
    }
    mean_y /= static_cast<double>(trials);
    noise_power /= trials;
    const double measured = std::norm(product) / noise_power;
    const double expected = productSnapshotSnr(c.s, c.block);
    EXPECT_NEAR(measured / expected, 1.0, 0.04) << "s = " << c.s << ", B = " << c.block;
    // The product is an unbiased estimate of a c^*: the mean is within a few noise std / sqrt(trials).
    EXPECT_LT(std::abs(mean_y - product), 4.0 * std::sqrt(noise_power / trials)) << "s = " << c.s;
  }
}

TEST(SwitchedArrayCrb, PaperArray) {
  // r = 0.0817 m, 2.4 GHz, 0 dB per sample, 960 usable samples per slot in 4 sub-blocks of 240,
  // 10 cycles per estimate: T = 40 snapshots of raw-data SNR 240 * 1 / 2 = 120 (20.8 dB).
  const AoaBound b = switchedArrayCrb(8, 0.0817, 2.4e9, 0.0, 960, 4, 10);
  EXPECT_DOUBLE_EQ(b.snapshots, 40.0);
  EXPECT_NEAR(b.snapshot_snr_db, 10.0 * std::log10(120.0), 1e-12);
  const double kr = kTwoPi * 0.0817 * 2.4e9 / kSpeedOfLight;
  EXPECT_NEAR(kr, 4.105, 0.01);
  EXPECT_NEAR(b.crb_rad2, 2.0 / (8.0 * kr * kr * 9600.0 * 1.0), 1e-18);  // L = 10 cycles x 960 samples
  EXPECT_NEAR(crbDeg(b), rad2deg(std::sqrt(b.crb_rad2)), 1e-15);
  // Samples that do not fill a whole sub-block are unused.
  const AoaBound r = switchedArrayCrb(8, 0.0817, 2.4e9, 0.0, 963, 4, 10);
  EXPECT_DOUBLE_EQ(r.crb_rad2, b.crb_rad2);
  // The bound depends on T B (all product samples of the estimate) only: splitting a slot into more,
  // shorter sub-blocks changes T and the per-snapshot SNR but not the bound.
  const AoaBound one_block = switchedArrayCrb(8, 0.0817, 2.4e9, 30.0, 960, 1, 10);
  const AoaBound many = switchedArrayCrb(8, 0.0817, 2.4e9, 30.0, 960, 96, 10);
  EXPECT_NEAR(one_block.crb_rad2 / many.crb_rad2, 1.0, 1e-12);
  EXPECT_GT(one_block.snapshot_snr_db, many.snapshot_snr_db);

  const auto named = toNamedValues(b);
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named[0].first, "aoa_crb_deg");
  EXPECT_EQ(named[1].first, "aoa_snapshots");
  EXPECT_EQ(named[2].first, "aoa_snapshot_snr_db");

  AoaErrorSummary s;
  s.rmse_deg = 2.0 * crbDeg(b);
  const auto all = toNamedValues(s, b);
  EXPECT_EQ(all.back().first, "aoa_rmse_over_crb");
  EXPECT_NEAR(all.back().second, 2.0, 1e-12);
}

TEST(SwitchedArrayCrb, RawSnapshotSnrBoundsTheProduct) {
  // The raw-data SNR B s / 2 is never below the product's B s^2 / (2 s + 1), and equal at high SNR.
  for (double s : {0.01, 0.1, 1.0, 10.0, 1e4}) {
    EXPECT_GE(rawSnapshotSnr(s, 64), productSnapshotSnr(s, 64)) << s;
  }
  EXPECT_NEAR(rawSnapshotSnr(1e4, 64) / productSnapshotSnr(1e4, 64), 1.0, 1e-4);
  expectInvalidArgument([] { rawSnapshotSnr(0.0, 4); }, "rawSnapshotSnr: per_sample_snr_lin must be > 0, got 0");
  expectInvalidArgument([] { rawSnapshotSnr(1.0, 0); }, "rawSnapshotSnr: block_samples must be >= 1, got 0");
}

TEST(SwitchedArrayCrb, RejectsBadArguments) {
  expectInvalidArgument([] { switchedArrayCrb(8, 0.0817, 2.4e9, 0.0, 960, 0, 10); },
                        "switchedArrayCrb: snapshots_per_slot must be in [1, usable_samples_per_slot = 960], got 0");
  expectInvalidArgument([] { switchedArrayCrb(8, 0.0817, 2.4e9, 0.0, 960, 961, 10); },
                        "switchedArrayCrb: snapshots_per_slot must be in [1, usable_samples_per_slot = 960], got 961");
  expectInvalidArgument([] { switchedArrayCrb(8, -1.0, 2.4e9, 0.0, 960, 4, 10); },
                        "switchedArrayCrb: radius_m must be > 0, got -1");
  expectInvalidArgument([] { switchedArrayCrb(8, 0.0817, 2.4e9, 0.0, 960, 4, 0); },
                        "switchedArrayCrb: cycles_per_estimate must be >= 1, got 0");
  expectInvalidArgument([] { switchedArrayCrb(2, 0.0817, 2.4e9, 0.0, 960, 4, 1); },
                        "crbDeterministicRad2: ring_elements must be >= 3, got 2");
}

}  // namespace
}  // namespace leash::metrics
