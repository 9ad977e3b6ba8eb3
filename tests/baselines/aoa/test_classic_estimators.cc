#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "leash/aoa/estimator.h"
#include "leash/aoa/music_estimator.h"
#include "leash/baselines/aoa/classic_estimators.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "synth.h"

namespace leash::baselines::aoa {
namespace {

using leash::aoa::Correlation;
using leash::aoa::Estimate;
using leash::aoa::FrontEnd;
using leash::aoa::Smoothing;
namespace test = leash::aoa::test;

std::unique_ptr<leash::aoa::Estimator> make(const std::string& type) {
  const leash::aoa::SensorSetup setup = test::setupOf(test::paperConfig());
  if (type == "plain_music") return makePlainMusic({}, setup);
  if (type == "bartlett") return makeBartlett({}, setup);
  return makeMvdr({}, setup);
}

double absErrDeg(const Estimate& e, double truth_rad) { return std::abs(rad2deg(angleDiff(e.bearing_rad, truth_rad))); }

TEST(ClassicEstimators, NameAndSnapshotsPerSlot) {
  for (const std::string n : {"plain_music", "bartlett", "mvdr"}) {
    EXPECT_EQ(make(n)->name(), n);
    EXPECT_EQ(make(n)->snapshotsPerSlot(), 8);
  }
}

TEST(PlainMusic, IsTheMusicPipelineWithTheProductFrontEndAndNoSmoothing) {
  const auto plain = make("plain_music");
  leash::aoa::MusicParams base;
  base.front_end = FrontEnd::kProduct;
  base.correlation = Correlation::kSample;
  base.smoothing = Smoothing::kNone;
  leash::aoa::MusicEstimator reference(base, test::setupOf(test::paperConfig()));
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 0;
  c.paths = {test::Path{test::sourceAt(deg2rad(77)), {1, 0}}};
  Rng rng(21, "plain");
  const AoaCycle cyc = test::synthesize(c, rng);
  const Estimate a = plain->estimate(cyc), b = reference.estimate(cyc);
  EXPECT_EQ(a.bearing_rad, b.bearing_rad);
  EXPECT_EQ(a.peak_db, b.peak_db);
  EXPECT_EQ(a.tone_offset_hz, 0.0);
  // Params are validated.
  const leash::aoa::SensorSetup setup = test::setupOf(test::paperConfig());
  PlainMusicParams bad;
  bad.snapshots_per_slot = 0;
  EXPECT_THROW(makePlainMusic(bad, setup), ParamError);
  BartlettParams bad_bartlett;
  bad_bartlett.grid_step_deg = 0;
  EXPECT_THROW(makeBartlett(bad_bartlett, setup), ParamError);
}

TEST(ClassicEstimators, BartlettAndPlainMusicAgreeOnARankOneCovariance) {
  // Coherent paths (the direct path and its reflections share the beacon's tone) make the noise-free
  // covariance rank one, R = b b^H with b = sum_i g_i a(phi_i): Bartlett's a^H R a = |a^H b|^2 and
  // one-source MUSIC's 1 / (|a|^2 - |a^H b|^2 / |b|^2) peak at the same phi for the UCA's constant |a|.
  // This is why the two feed the follow kind nearly the same bearings (its SNR is high).
  test::SynthConfig c = test::paperConfig();
  c.paths = {test::Path{test::sourceAt(deg2rad(40)), {1, 0}}, test::Path{test::sourceAt(deg2rad(95)), {0.6, 0.3}},
             test::Path{test::sourceAt(deg2rad(-150)), {-0.4, 0.2}}};
  Rng rng(5, "rank-one");
  const AoaCycle coherent = test::synthesize(c, rng);
  const auto plain = make("plain_music"), bartlett = make("bartlett");
  const double agree_deg = rad2deg(angleDiff(plain->estimate(coherent).bearing_rad, bartlett->estimate(coherent).bearing_rad));
  EXPECT_LT(std::abs(agree_deg), 1e-4);
  // Noise (finite SNR, 8 snapshots per element) adds a full-rank sample covariance: they part.
  c.snr_db = 0;
  Rng rng2(5, "rank-full");
  const AoaCycle noisy = test::synthesize(c, rng2);
  const double part_deg = rad2deg(angleDiff(plain->estimate(noisy).bearing_rad, bartlett->estimate(noisy).bearing_rad));
  EXPECT_GT(std::abs(part_deg), 1e-3);
}

TEST(ClassicEstimators, NoiseFreeEveryIntegerBearing) {
  test::SynthConfig c = test::paperConfig();
  c.slot_phase_jitter_rad = 0.8;
  for (const std::string type : {"plain_music", "bartlett", "mvdr"}) {
    const auto est = make(type);
    double worst = 0;
    for (int deg = 0; deg < 360; ++deg) {
      c.paths = {test::Path{test::sourceAt(deg2rad(deg)), {1.0, 0.0}}};
      Rng rng(1, "noise_free");
      const Estimate e = est->estimate(test::synthesize(c, rng));
      ASSERT_TRUE(e.valid);
      EXPECT_GE(e.bearing_rad, -kPi);
      EXPECT_LT(e.bearing_rad, kPi);
      worst = std::max(worst, absErrDeg(e, deg2rad(deg)));
    }
    EXPECT_LT(worst, 1e-3) << type;
  }
}

TEST(ClassicEstimators, PeakLevelsMatchTheirClosedForms) {
  // Noise-free unit beacon: R = P a a^H with P = 1 (|y_e| = 1), ||a||^2 = N = 8. Bartlett's peak is
  // a^H R a / N = P N; MVDR's, a^H a / a^H (R + d I)^-1 a with d = 1e-3 trace(R) / N = 1e-3 P, is P N + d.
  test::SynthConfig c = test::paperConfig();
  c.paths = {test::Path{test::sourceAt(deg2rad(-140)), {1.0, 0.0}}};
  Rng rng(2, "peaks");
  const AoaCycle cyc = test::synthesize(c, rng);
  EXPECT_NEAR(make("bartlett")->estimate(cyc).peak_db, 10 * std::log10(8.0), 1e-4);
  EXPECT_NEAR(make("mvdr")->estimate(cyc).peak_db, 10 * std::log10(8.0 + 1e-3), 1e-3);
  // Bartlett's spectrum is the beam pattern |a(phi)^H a(phi0)|^2 / N: at least 3 dB down (its
  // highest sidelobe on this ring is -4.3 dB) everywhere more than 90 deg from the peak.
  const auto bartlett = make("bartlett");
  bartlett->estimate(cyc);
  const auto& s = bartlett->lastSpectrumDb();
  const auto grid = bartlett->spectrumGridRad();
  ASSERT_EQ(s.size(), grid.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::abs(angleDiff(grid[i], deg2rad(-140))) > deg2rad(90)) {
      EXPECT_LT(s[i], 10 * std::log10(8.0) - 3);
    }
}

TEST(ClassicEstimators, SingleSourceRmseIsNearTheCrb) {
  // One source in white noise: Bartlett's peak is the ML estimate, MVDR and MUSIC are asymptotically
  // efficient; all near the product-front-end CRB 1 / (T N (k r)^2 SNR_snap),
  // SNR_snap = B SNR^2 / (2 SNR + 1), at 10 dB per sample.
  test::SynthConfig c = test::paperConfig();
  c.snr_db = 10;
  const double snr = 10, b = 120;
  const double kr = kTwoPi * c.geometry.ringRadius() * c.carrier_hz / kSpeedOfLight;
  const double crb_deg = rad2deg(std::sqrt(1.0 / (8 * 8 * kr * kr * b * snr * snr / (2 * snr + 1))));
  for (const std::string type : {"plain_music", "bartlett", "mvdr"}) {
    const auto est = make(type);
    Rng rng(7, "crb");
    double s2 = 0;
    const int trials = 300;
    for (int t = 0; t < trials; ++t) {
      const double bearing = rng.uniform(-kPi, kPi);
      c.paths = {test::Path{test::sourceAt(bearing), {1.0, 0.0}}};
      Rng r = rng.child(std::to_string(t));
      s2 += std::pow(angleDiff(est->estimate(test::synthesize(c, r)).bearing_rad, bearing), 2);
    }
    const double ratio = rad2deg(std::sqrt(s2 / trials)) / crb_deg;
    EXPECT_GT(ratio, 0.8) << type;
    EXPECT_LT(ratio, 1.3) << type;
  }
}

TEST(ClassicEstimators, WrongSizesThrowAndSilenceIsInvalid) {
  for (const std::string type : {"bartlett", "mvdr"}) {
    const auto est = make(type);
    AoaCycle cyc;
    cyc.ch0.assign(8192, {});
    cyc.ch1.assign(4096, {});
    EXPECT_THROW(est->estimate(cyc), std::invalid_argument) << type;
    cyc.ch1.assign(8192, {});
    EXPECT_FALSE(est->estimate(cyc).valid) << type;
  }
}

}  // namespace
}  // namespace leash::baselines::aoa
