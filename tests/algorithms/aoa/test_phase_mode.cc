#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "leash/aoa/estimator.h"
#include "leash/aoa/music.h"
#include "leash/aoa/music_estimator.h"
#include "leash/aoa/phase_mode.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "synth.h"

namespace leash::aoa {
namespace {

const test::SynthConfig kPaper = test::paperConfig();

std::string transformError(const ArrayGeometry& g, double carrier_hz, int num_modes) {
  try {
    PhaseModeTransform t(g, carrier_hz, num_modes, 0.05);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(PhaseModeTransform, BesselGainsOfThePaperArrayMatchTheReference) {
  const PhaseModeTransform t(kPaper.geometry, kPaper.carrier_hz, 3, 0.05);
  EXPECT_NEAR(t.kr(), 4.105, 2e-3);
  EXPECT_EQ(t.size(), 7);
  const double expected[] = {0.388, 0.105, 0.337, 0.433};  // |J_0..J_3(k r)|, reference/aoa.md
  for (int m = 0; m <= 3; ++m) {
    EXPECT_NEAR(std::abs(t.bessel()(3 + m)), expected[m], 2e-3) << m;
    EXPECT_DOUBLE_EQ(t.bessel()(3 - m), (m % 2 ? -1 : 1) * t.bessel()(3 + m)) << m;
  }
  // T T^H = diag(1 / (N |J_m|^2)) for the ideal ring: condition number (J_3 / J_1)^2 = 17.
  const Eigen::MatrixXcd q = t.matrix() * t.matrix().adjoint();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(q);
  EXPECT_NEAR(es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff(), 17.0, 0.3);
  EXPECT_LT((q - Eigen::MatrixXcd(q.diagonal().asDiagonal())).norm(), 1e-12);
}

TEST(PhaseModeTransform, MapsTheUcaManifoldToTheVirtualUlaUpToAliasing) {
  const PhaseModeTransform t(kPaper.geometry, kPaper.carrier_hz, 3, 0.05);
  const UcaManifold uca(kPaper.geometry, kPaper.carrier_hz);
  Eigen::VectorXcd a(8);
  const int n = 8;
  for (double deg = 0; deg < 360; deg += 7.5) {
    const double phi = deg2rad(deg);
    uca.steering(phi, a);
    const Eigen::VectorXcd ta = t.matrix() * a;
    for (int i = 0; i < 7; ++i) {
      const int m = i - 3;
      // Jacobi-Anger: the residual is the aliased modes q = m + p N, p != 0, scaled by J_q / J_m.
      double alias = 0;
      for (int p = -3; p <= 3; ++p)
        if (p != 0) alias += std::abs(std::cyl_bessel_j(std::abs(m + p * n), t.kr()) / t.bessel()(i));
      EXPECT_LE(std::abs(ta(i) - std::polar(1.0, m * phi)), alias + 1e-12) << "m " << m << " deg " << deg;
    }
  }
}

TEST(PhaseModeTransform, RejectsMoreModesThanElements) {
  EXPECT_EQ(transformError(kPaper.geometry, kPaper.carrier_hz, 4),
            "num_modes: 2 * num_modes + 1 = 9 modes exceed the 8 ring elements (num_modes = 4)");
}

TEST(PhaseModeTransform, RejectsModesAboveKr) {
  // 16 elements on a ring with k r = 2.5: 7 modes fit, but mode 3 > k r is not excited.
  const double r = 2.5 / (kTwoPi * kPaper.carrier_hz / kSpeedOfLight);
  EXPECT_EQ(transformError(ArrayGeometry::uniformCircular(16, r), kPaper.carrier_hz, 3),
            "num_modes: num_modes = 3 exceeds k r = 2.5 (modes above k r are not excited)");
}

TEST(PhaseModeTransform, RejectsACarrierThatPutsJ1OnItsZero) {
  // 6 % below 2.4 GHz k r = 3.86, next to the first zero of J_1 (3.8317).
  EXPECT_EQ(transformError(kPaper.geometry, 0.94 * kPaper.carrier_hz, 3),
            "num_modes: |J_1(k r)| = 0.01072 at k r = 3.858 is below min_bessel_magnitude = 0.05 (a Bessel "
            "zero: mode 1 would amplify noise 93.32x)");
  // ... and the estimator built on that setup reports the same error.
  SensorSetup setup = test::setupOf(kPaper);
  setup.carrier_frequency_hz *= 0.94;
  try {
    MusicEstimator est(MusicParams{}, setup);
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "num_modes");
  }
  // The element-space baseline has no such constraint.
  MusicParams plain;
  plain.smoothing = Smoothing::kNone;
  EXPECT_NO_THROW(MusicEstimator(plain, setup));
  // The nominal carrier is accepted.
  EXPECT_EQ(transformError(kPaper.geometry, kPaper.carrier_hz, 3), "");
}

TEST(PhaseModeTransform, EstimatorRejectsTooFewModesAndTooManySources) {
  const SensorSetup setup = test::setupOf(kPaper);
  MusicParams p;
  p.num_modes = 1;
  try {
    MusicEstimator est(p, setup);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(),
                 "num_modes: phase_mode_fb needs num_modes >= 2 (three sub-arrays of 2 num_modes - 1 modes), got 1");
  }
  p = MusicParams();
  p.num_sources = 5;
  try {
    MusicEstimator est(p, setup);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(),
                 "num_sources: expected num_sources < 5 (the smoothed sub-array size 2 num_modes - 1), got 5");
  }
}

TEST(ForwardBackwardSmoothing, KeepsAVandermondeOuterProductRankOne) {
  // B = v v^H with v_m = exp(j m phi), m = -3..3: every sub-array sees the same 5-mode Vandermonde
  // vector up to a phase, so the smoothed matrix is v5 v5^H exactly.
  const double phi = 0.9;
  Eigen::VectorXcd v(7), v5(5);
  ulaSteering(phi, v);
  ulaSteering(phi, v5);
  const Eigen::MatrixXcd b = v * v.adjoint();
  Eigen::MatrixXcd out(5, 5);
  forwardBackwardSmooth(b, 5, out);
  EXPECT_LT((out - v5 * v5.adjoint()).norm(), 1e-12);
}

TEST(ForwardBackwardSmoothing, DecorrelatesTwoCoherentSources) {
  // Two fully coherent virtual-ULA sources: rank 1 before smoothing, rank 2 after.
  Eigen::VectorXcd v1(7), v2(7);
  ulaSteering(0.5, v1);
  ulaSteering(2.0, v2);
  const Eigen::VectorXcd x = v1 + std::complex<double>(0.3, 0.8) * v2;
  const Eigen::MatrixXcd b = x * x.adjoint();
  Eigen::MatrixXcd out(5, 5);
  forwardBackwardSmooth(b, 5, out);
  EXPECT_LT((out - out.adjoint()).norm(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(out);
  const Eigen::VectorXd ev = es.eigenvalues();
  EXPECT_GT(ev(3), 1e-3 * ev(4));  // second source resolved
  EXPECT_LT(ev(2), 1e-12 * ev(4));  // nothing else
}

}  // namespace
}  // namespace leash::aoa
