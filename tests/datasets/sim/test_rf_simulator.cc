#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "leash/core/angles.h"
#include "leash/sim/rf_simulator.h"

namespace leash::sim {
namespace {

using cd = std::complex<double>;

constexpr std::uint64_t kSeed = 20240611;

RfScenarioParams idealWithSnr(double snr_db) {
  RfScenarioParams p = RfScenarioParams::ideal();
  p.noise.snr_db = snr_db;
  return p;
}

// Mean of ch0 * conj(ch1) over the usable samples of `slot`.
cd slotProduct(const AoaCycle& c, const TdmSchedule& s, int slot) {
  cd sum = 0.0;
  for (int n = slot * s.slot_samples + s.settle_samples; n < (slot + 1) * s.slot_samples; ++n)
    sum += cd(c.ch0[n]) * std::conj(cd(c.ch1[n]));
  return sum / static_cast<double>(s.usableSamples());
}

double wavenumber(const RfScenarioParams& p) { return kTwoPi / p.wavelengthM(); }

TimeNs cycleDurationNs(const RfSimulator& sim) {
  return secondsToNs(sim.schedule().cycleSamples() / sim.params().receiver.sample_rate_hz);
}

bool bitIdentical(const AoaCycle& a, const AoaCycle& b) {
  return a.ch0.size() == b.ch0.size() && a.ch1.size() == b.ch1.size() &&
         std::memcmp(a.ch0.data(), b.ch0.data(), a.ch0.size() * sizeof(a.ch0[0])) == 0 &&
         std::memcmp(a.ch1.data(), b.ch1.data(), a.ch1.size() * sizeof(a.ch1[0])) == 0;
}

// --- frames and geometry ---------------------------------------------------------------------

TEST(RfSimulator, FramesAndSchedule) {
  RfScenarioParams p = RfScenarioParams::ideal();
  p.array.yaw_offset_deg = 30.0;
  p.beacon.height_m = 1.1;
  RfSimulator sim(p, kSeed);
  for (double b_deg = -180; b_deg < 180; b_deg += 20) {
    const Eigen::Vector3d p_AB = sim.beaconPosition(deg2rad(b_deg));
    EXPECT_NEAR(std::atan2(p_AB.y(), p_AB.x()), sim.trueBearingInArrayFrame(deg2rad(b_deg)), 1e-12);
    EXPECT_NEAR(angleDiff(sim.trueBearingInArrayFrame(deg2rad(b_deg)), deg2rad(b_deg - 30.0)), 0.0, 1e-12);
    EXPECT_NEAR(p_AB.head<2>().norm(), 3.0, 1e-12);
    EXPECT_NEAR(p_AB.z(), 1.1 - 0.7, 1e-12);
  }
  const TdmSchedule s = sim.schedule();
  EXPECT_EQ(s.sequence, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(s.reference_element, 8);
  EXPECT_EQ(s.cycleSamples(), 8192);
  const ArrayGeometry& g = sim.nominalGeometry();
  ASSERT_EQ(g.p_AE.size(), 9u);
  EXPECT_NEAR(g.ringRadius(), p.ringRadiusM(), 1e-12);
  EXPECT_NEAR((g.p_AE[1] - g.p_AE[0]).norm(), p.wavelengthM() / 2, 1e-12);
  EXPECT_DOUBLE_EQ(sim.carrierFrequencyHz(), 2.44e9 - 50e3);
}

// --- free space -------------------------------------------------------------------------------

TEST(RfSimulator, FreeSpaceProductPhaseIsSphericalWaveDifference) {
  const RfScenarioParams p = idealWithSnr(20.0);
  RfSimulator sim(p, kSeed);
  const TdmSchedule s = sim.schedule();
  const double k = wavenumber(p);
  const double snr = std::pow(10.0, 2.0);
  TimeNs t = 0;
  for (double b_deg = 0; b_deg < 360; b_deg += 15) {
    const Eigen::Vector3d p_AB = sim.beaconPosition(deg2rad(b_deg));
    const AoaCycle c = sim.simulateCycle(p_AB, t);
    t += cycleDurationNs(sim);
    const double d_ref = p_AB.norm();
    for (int slot = 0; slot < 8; ++slot) {
      const double d_n = (p_AB - sim.trueGeometry().p_AE[slot]).norm();
      const cd y = slotProduct(c, s, slot);
      EXPECT_NEAR(angleDiff(std::arg(y), k * (d_ref - d_n)), 0.0, 0.02) << b_deg << " deg, slot " << slot;
      EXPECT_NEAR(std::abs(y) / (snr * d_ref / d_n), 1.0, 0.02) << b_deg << " deg, slot " << slot;
    }
  }
}

TEST(RfSimulator, FarFieldProductPhaseIsSteeringVector) {
  // Documented sign convention: arg(ch0 conj(ch1)) = +k r cos(el) cos(phi - gamma_n).
  for (double height : {0.7, 0.7 + 400.0}) {
    RfScenarioParams p = idealWithSnr(20.0);
    p.beacon.distance_m = 1000.0;
    p.beacon.height_m = height;
    RfSimulator sim(p, kSeed);
    const TdmSchedule s = sim.schedule();
    const double kr = wavenumber(p) * p.ringRadiusM();
    for (double b_deg = 0; b_deg < 360; b_deg += 10) {
      const Eigen::Vector3d p_AB = sim.beaconPosition(deg2rad(b_deg));
      const double el = std::atan2(p_AB.z(), p_AB.head<2>().norm());
      const AoaCycle c = sim.simulateCycleNoiseFree(p_AB);
      for (int n = 0; n < 8; ++n) {
        const double expected = kr * std::cos(el) * std::cos(deg2rad(b_deg) - kTwoPi * n / 8);
        EXPECT_NEAR(angleDiff(std::arg(slotProduct(c, s, n)), expected), 0.0, 5e-4) << b_deg << " " << n;
      }
    }
  }
}

TEST(RfSimulator, InterleavedSwitchingPutsEachElementInItsSlot) {
  // switch_stride 3: slot k carries ring element 3k mod 8, so slot k's product phase is that element's
  // steering phase, and the schedule says so (the estimators map slots to elements through it).
  RfScenarioParams p = idealWithSnr(20.0);
  p.beacon.distance_m = 1000.0;
  p.receiver.switch_stride = 3;
  RfSimulator sim(p, kSeed);
  const TdmSchedule s = sim.schedule();
  ASSERT_EQ(s.sequence, (std::vector<int>{0, 3, 6, 1, 4, 7, 2, 5}));
  const double kr = wavenumber(p) * p.ringRadiusM();
  for (double b_deg = 0; b_deg < 360; b_deg += 30) {
    const Eigen::Vector3d p_AB = sim.beaconPosition(deg2rad(b_deg));
    const AoaCycle c = sim.simulateCycleNoiseFree(p_AB);
    for (int slot = 0; slot < 8; ++slot) {
      const int e = s.sequence[static_cast<std::size_t>(slot)];
      const double expected = kr * std::cos(deg2rad(b_deg) - kTwoPi * e / 8);
      EXPECT_NEAR(angleDiff(std::arg(slotProduct(c, s, slot)), expected), 0.0, 5e-4) << b_deg << " " << slot;
    }
  }
}

TEST(RfSimulator, SwitchStrideFiveVisitsEveryElementOnce) {
  RfScenarioParams p = RfScenarioParams::ideal();
  p.receiver.switch_stride = 5;
  EXPECT_EQ(RfSimulator(p, kSeed).schedule().sequence, (std::vector<int>{0, 5, 2, 7, 4, 1, 6, 3}));
}

TEST(RfSimulator, MeasuredReferenceSnrMatches) {
  for (double snr_db : {0.0, 12.0, 25.0}) {
    const RfScenarioParams p = idealWithSnr(snr_db);
    RfSimulator sim(p, kSeed);
    const Eigen::Vector3d p_AB = sim.beaconPosition(0.7);
    const double omega = kTwoPi * sim.toneFrequencyHz() / p.receiver.sample_rate_hz;
    double signal = 0.0, noise = 0.0, noise0 = 0.0;
    const int cycles = 20;
    for (int i = 0; i < cycles; ++i) {
      const TimeNs t = i * cycleDurationNs(sim);
      const AoaCycle c = sim.simulateCycle(p_AB, t);
      const double theta0 = kTwoPi * sim.toneFrequencyHz() * nsToSeconds(t);
      const int total = static_cast<int>(c.ch1.size());
      // Least-squares amplitude of the known tone, then the residual is the noise.
      cd a = 0.0;
      for (int n = 0; n < total; ++n) a += cd(c.ch1[n]) * std::polar(1.0, -(theta0 + omega * n));
      a /= total;
      signal += std::norm(a);
      for (int n = 0; n < total; ++n) noise += std::norm(cd(c.ch1[n]) - a * std::polar(1.0, theta0 + omega * n));
      // The switched channel's noise has the same level.
      const std::vector<cd> h = sim.channelGains(p_AB);
      for (int n = 0; n < total; ++n)
        noise0 += std::norm(cd(c.ch0[n]) - h[n / 1024] * std::polar(1.0, theta0 + omega * n));
    }
    const int samples = cycles * 8192;
    noise /= samples;
    noise0 /= samples;
    EXPECT_NEAR(10.0 * std::log10((signal / cycles) / noise), snr_db, 0.2);
    EXPECT_NEAR(noise, 1.0, 0.02);
    EXPECT_NEAR(noise0, 1.0, 0.02);
    EXPECT_DOUBLE_EQ(sim.directPathSnrDb(p_AB), snr_db);
  }
}

TEST(RfSimulator, LinkBudgetIsFriis) {
  RfScenarioParams p = RfScenarioParams::ideal();
  p.noise.mode = RfNoiseMode::kLinkBudget;
  p.noise.noise_figure_db = 0.0;
  p.noise.cable_loss_db = 0.0;
  p.noise.temperature_k = 290.0;
  p.beacon.tx_power_dbm = 0.0;
  p.beacon.antenna_gain_dbi = 0.0;
  p.array.antenna_gain_dbi = 0.0;
  RfSimulator sim(p, kSeed);
  // By hand: FSPL(3 m, 2.44 GHz) = 20 log10(4 pi 3 / 0.122866) = 49.738 dB; kTB(290 K, 1 MHz) =
  // -113.975 dBm; SNR = 0 - 49.738 + 113.975 = 64.237 dB.
  const Eigen::Vector3d p_AB(3.0, 0.0, 0.0);
  EXPECT_NEAR(sim.directPathSnrDb(p_AB), 64.237, 0.001);
  EXPECT_NEAR(sim.directPathSnrDb(2.0 * p_AB), 64.237 - 6.0206, 0.001);
  // The samples carry it: |ch1|^2 of the noise-free cycle = SNR (noise E|n|^2 = 1), and 1/d^2 law.
  for (double d : {3.0, 6.0}) {
    const AoaCycle c = sim.simulateCycleNoiseFree(Eigen::Vector3d(d, 0.0, 0.0));
    EXPECT_NEAR(10.0 * std::log10(std::norm(cd(c.ch1[100]))), sim.directPathSnrDb(Eigen::Vector3d(d, 0, 0)), 1e-4);
  }
  p.noise.noise_figure_db = 6.0;
  p.noise.cable_loss_db = 1.0;
  p.array.antenna_gain_dbi = 2.0;
  EXPECT_NEAR(RfSimulator(p, kSeed).directPathSnrDb(p_AB), 64.237 - 6.0 - 1.0 + 2.0, 0.001);
}

// --- multipath --------------------------------------------------------------------------------

TEST(RfSimulator, GroundReflectionFollowsTwoRayModel) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.ground.enabled = true;
  p.ground.reflection_magnitude = 0.5;
  p.ground.reflection_phase_deg = 180.0;
  const double k = wavenumber(p);
  const cd gamma = std::polar(0.5, kPi);
  double lo = 1e9, hi = 0.0;
  for (double h_b = 0.2; h_b <= 2.0 + 1e-9; h_b += 0.05) {
    p.beacon.height_m = h_b;
    RfSimulator sim(p, kSeed);
    const Eigen::Vector3d p_AB = sim.beaconPosition(0.3);
    const double d1 = std::hypot(3.0, h_b - 0.7);
    const double d2 = std::hypot(3.0, h_b + 0.7);
    const double expected =
        10.0 * d1 * std::abs(std::polar(1.0 / d1, -k * d1) + gamma * std::polar(1.0 / d2, -k * d2));
    const AoaCycle c = sim.simulateCycleNoiseFree(p_AB);
    const double measured = std::abs(cd(c.ch1[500]));
    EXPECT_NEAR(measured / expected, 1.0, 1e-4) << "beacon height " << h_b;
    lo = std::min(lo, measured / 10.0);
    hi = std::max(hi, measured / 10.0);
    const std::vector<RfPath> paths = sim.propagationPaths(p_AB, 8);
    ASSERT_EQ(paths.size(), 2u);
    EXPECT_EQ(paths[1].kind, RfPathKind::kGround);
    EXPECT_NEAR(paths[1].length_m, d2, 1e-12);
  }
  EXPECT_GT(hi / lo, 1.5);  // the ground really makes the amplitude fade with height
}

TEST(RfSimulator, WallProducesImageSourcePath) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.array.yaw_offset_deg = 30.0;  // walls live in the robot frame, so the paths must not change
  RfWallParams wall;
  wall.distance_m = 1.2;
  wall.azimuth_deg = 90.0;
  wall.reflection_magnitude = 0.6;
  wall.reflection_phase_deg = 180.0;
  wall.transmission_loss_db = 10.0;
  p.walls.push_back(wall);
  RfSimulator sim(p, kSeed);
  // Beacon 3 m ahead: its image behind the wall y = 1.2 is at (3, 2.4) in the robot frame.
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.0);
  const std::vector<RfPath> paths = sim.propagationPaths(p_AB, 8);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].kind, RfPathKind::kDirect);
  EXPECT_NEAR(paths[0].length_m, 3.0, 1e-12);
  EXPECT_EQ(paths[1].kind, RfPathKind::kWall);
  EXPECT_EQ(paths[1].wall, 0);
  EXPECT_NEAR(paths[1].length_m, std::hypot(3.0, 2.4), 1e-12);
  EXPECT_NEAR(std::abs(paths[1].coefficient - std::polar(0.6, kPi)), 0.0, 1e-12);
  // ... and the samples carry the two-path sum.
  const double k = wavenumber(p);
  const double d2 = std::hypot(3.0, 2.4);
  const double expected = 10.0 * 3.0 * std::abs(std::polar(1.0 / 3.0, -k * 3.0) + std::polar(0.6 / d2, kPi - k * d2));
  EXPECT_NEAR(std::abs(cd(sim.simulateCycleNoiseFree(p_AB).ch1[10])) / expected, 1.0, 1e-4);
  // Beacon behind the wall: the direct path loses 10 dB and there is no reflection off that wall.
  const Eigen::Vector3d p_behind = sim.beaconPosition(kPi / 2);
  const std::vector<RfPath> through = sim.propagationPaths(p_behind, 8);
  ASSERT_EQ(through.size(), 1u);
  EXPECT_NEAR(std::abs(through[0].coefficient), std::pow(10.0, -0.5), 1e-12);
}

TEST(RfSimulator, SecondOrderImagesInACorridor) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.ground.enabled = true;
  p.ground.reflection_magnitude = 0.3;
  RfWallParams left, right;
  left.distance_m = 1.0;
  left.azimuth_deg = 90.0;
  right.distance_m = 1.0;
  right.azimuth_deg = -90.0;
  p.walls = {left, right};
  RfSimulator sim(p, kSeed);
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.0);  // (3, 0) in the robot frame, in the array plane
  int wall_wall = 0, wall_ground = 0;
  for (const RfPath& path : sim.propagationPaths(p_AB, 8)) {
    if (path.kind == RfPathKind::kWallWall) {
      ++wall_wall;
      EXPECT_NEAR(path.length_m, 5.0, 1e-12);  // image (3, +-4)
      EXPECT_NEAR(std::abs(path.coefficient), 0.36, 1e-12);
    }
    if (path.kind == RfPathKind::kWallGround) {
      ++wall_ground;
      EXPECT_NEAR(path.length_m, std::sqrt(9.0 + 4.0 + 1.96), 1e-12);  // image (3, +-2, -1.4 below the array)
    }
  }
  EXPECT_EQ(wall_wall, 2);
  EXPECT_EQ(wall_ground, 2);
  p.second_order_reflections = false;
  EXPECT_EQ(RfSimulator(p, kSeed).propagationPaths(p_AB, 8).size(), 4u);  // direct, ground, two walls
}

TEST(RfSimulator, ScatterersCarryTheConfiguredPower) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.scatterers.count = 20;
  p.scatterers.power_db = -10.0;
  RfSimulator sim(p, kSeed);
  const Eigen::Vector3d p_AB = sim.beaconPosition(1.0);
  ASSERT_EQ(sim.scattererPositions().size(), 20u);
  for (const Eigen::Vector3d& p_AS : sim.scattererPositions()) {
    EXPECT_GE(p_AS.head<2>().norm(), 1.0);
    EXPECT_LE(p_AS.head<2>().norm(), 8.0);
    EXPECT_GE(p_AS.z() + 0.7, 0.0);
    EXPECT_LE(p_AS.z() + 0.7, 2.5);
  }
  // Incoherent power sum at the array centre relative to the direct path (1 / d^2).
  double power = 0.0;
  for (const RfPath& path : sim.propagationPaths(p_AB, 8))
    if (path.kind == RfPathKind::kScatterer) power += std::norm(path.coefficient) / (path.length_m * path.length_m);
  EXPECT_NEAR(power * p_AB.squaredNorm(), 0.1, 1e-9);
  RfSimulator other(p, kSeed + 1);
  EXPECT_GT((other.scattererPositions()[0] - sim.scattererPositions()[0]).norm(), 1e-3);
}

// --- phase noise, CFO --------------------------------------------------------------------------

TEST(RfSimulator, PhaseNoiseAndCfoCancelInTheProductOnly) {
  RfScenarioParams p = idealWithSnr(60.0);
  p.receiver.phase_noise_linewidth_hz = 2000.0;
  p.receiver.cfo_hz = 3000.0;
  p.receiver.cfo_std_hz = 500.0;
  RfSimulator sim(p, kSeed);
  const TdmSchedule s = sim.schedule();
  const Eigen::Vector3d p_AB = sim.beaconPosition(2.0);
  const AoaCycle clean = sim.simulateCycleNoiseFree(p_AB);
  const TimeNs t = secondsToNs(0.37);
  const AoaCycle noisy = sim.simulateCycle(p_AB, t);
  for (int slot = 0; slot < 8; ++slot)
    EXPECT_NEAR(angleDiff(std::arg(slotProduct(noisy, s, slot)), std::arg(slotProduct(clean, s, slot))), 0.0, 0.01);
  // ch1 alone: the phase relative to the true tone (CFO draw included) wanders (phase noise).
  const double omega = kTwoPi * sim.toneFrequencyHz() / p.receiver.sample_rate_hz;
  const double theta0 = kTwoPi * sim.toneFrequencyHz() * nsToSeconds(t);
  auto residualSpread = [&](const AoaCycle& c, double th0) {
    double lo = 1e9, hi = -1e9, unwrapped = 0.0, prev = 0.0;
    for (int n = 0; n < static_cast<int>(c.ch1.size()); ++n) {
      const double ph = std::arg(cd(c.ch1[n]) * std::polar(1.0, -(th0 + omega * n)));
      unwrapped = n == 0 ? ph : unwrapped + angleDiff(ph, prev);
      prev = ph;
      lo = std::min(lo, unwrapped);
      hi = std::max(hi, unwrapped);
    }
    return hi - lo;
  };
  EXPECT_GT(residualSpread(noisy, theta0), 1.0);
  EXPECT_NE(sim.toneFrequencyHz(), 53000.0);
  EXPECT_NEAR(sim.toneFrequencyHz(), 53000.0, 5 * 500.0);
  // Without phase noise the residual phase is flat.
  p.receiver.phase_noise_linewidth_hz = 0.0;
  RfSimulator quiet(p, kSeed);
  EXPECT_LT(residualSpread(quiet.simulateCycle(p_AB, t), theta0), 0.01);
}

// --- hardware ---------------------------------------------------------------------------------

TEST(RfSimulator, HardwareDrawsArePerSeed) {
  const RfScenarioParams p;  // defaults carry hardware errors
  RfSimulator a(p, 5), b(p, 5), c(p, 6);
  const Eigen::Vector3d p_AB = a.beaconPosition(0.4);
  double max_pos_diff = 0.0, rms = 0.0;
  for (int e = 0; e < 9; ++e) {
    EXPECT_EQ(a.trueGeometry().p_AE[e], b.trueGeometry().p_AE[e]);
    max_pos_diff = std::max(max_pos_diff, (a.trueGeometry().p_AE[e] - c.trueGeometry().p_AE[e]).norm());
    rms += (a.trueGeometry().p_AE[e] - a.nominalGeometry().p_AE[e]).squaredNorm();
  }
  rms = std::sqrt(rms / 27.0);
  EXPECT_GT(max_pos_diff, 1e-4);
  EXPECT_GT(rms, 0.5e-3);
  EXPECT_LT(rms, 1.6e-3);
  EXPECT_EQ(a.channelGains(p_AB), b.channelGains(p_AB));
  EXPECT_NE(a.channelGains(p_AB), c.channelGains(p_AB));
  EXPECT_EQ(a.toneFrequencyHz(), b.toneFrequencyHz());
  EXPECT_NE(a.toneFrequencyHz(), c.toneFrequencyHz());
}

TEST(RfSimulator, PropagationUsesTheTrueElementPositions) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.hardware.position_error_std_m = 0.005;
  RfSimulator sim(p, kSeed);
  const TdmSchedule s = sim.schedule();
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.8);
  const AoaCycle c = sim.simulateCycleNoiseFree(p_AB);
  const double k = wavenumber(p);
  const auto& truth = sim.trueGeometry().p_AE;
  const auto& nominal = sim.nominalGeometry().p_AE;
  double worst_nominal = 0.0;
  for (int n = 0; n < 8; ++n) {
    const double measured = std::arg(slotProduct(c, s, n));
    EXPECT_NEAR(angleDiff(measured, k * ((p_AB - truth[8]).norm() - (p_AB - truth[n]).norm())), 0.0, 1e-4);
    worst_nominal = std::max(
        worst_nominal, std::abs(angleDiff(measured, k * ((p_AB - nominal[8]).norm() - (p_AB - nominal[n]).norm()))));
  }
  EXPECT_GT(worst_nominal, 0.05);  // 5 mm errors are ~0.26 rad of phase: the estimator's model is wrong
}

TEST(RfSimulator, ZeroErrorsGiveTheNominalArray) {
  const RfScenarioParams p = idealWithSnr(20.0);
  RfSimulator sim(p, 99);
  for (int e = 0; e < 9; ++e) EXPECT_EQ(sim.trueGeometry().p_AE[e], sim.nominalGeometry().p_AE[e]);
  const Eigen::Vector3d p_AB = sim.beaconPosition(-2.5);
  const std::vector<cd> h = sim.channelGains(p_AB);
  const double k = wavenumber(p);
  for (int e = 0; e < 9; ++e) {
    const double d = (p_AB - sim.nominalGeometry().p_AE[e]).norm();
    EXPECT_NEAR(std::abs(h[e] - 10.0 * p_AB.norm() * std::polar(1.0 / d, -k * d)), 0.0, 1e-9);
  }
}

TEST(RfSimulator, MutualCouplingMatrix) {
  RfScenarioParams p = idealWithSnr(20.0);
  RfSimulator plain(p, kSeed);
  p.hardware.coupling_db = -10.0;
  p.hardware.coupling_phase_deg = 45.0;
  p.hardware.reference_coupling_db = -15.0;
  p.hardware.reference_coupling_phase_deg = -30.0;
  RfSimulator coupled(p, kSeed);
  const Eigen::Vector3d p_AB = plain.beaconPosition(0.9);
  const std::vector<cd> h0 = plain.channelGains(p_AB), h = coupled.channelGains(p_AB);
  const cd c = std::polar(std::pow(10.0, -0.5), deg2rad(45.0));
  const cd c_ref = std::polar(std::pow(10.0, -0.75), deg2rad(-30.0));
  cd centre = h0[8];
  for (int n = 0; n < 8; ++n) {
    EXPECT_NEAR(std::abs(h[n] - (h0[n] + c * (h0[(n + 1) % 8] + h0[(n + 7) % 8]) + c_ref * h0[8])), 0.0, 1e-9);
    centre += c_ref * h0[n];
  }
  EXPECT_NEAR(std::abs(h[8] - centre), 0.0, 1e-9);
}

// --- switching --------------------------------------------------------------------------------

TEST(RfSimulator, SwitchTransientSettlesExponentially) {
  RfScenarioParams p = idealWithSnr(20.0);
  p.receiver.switch_transient_samples = 3.0;
  RfSimulator sim(p, kSeed);
  const Eigen::Vector3d p_AB = sim.beaconPosition(1.3);
  const std::vector<cd> h = sim.channelGains(p_AB);
  const AoaCycle c = sim.simulateCycleNoiseFree(p_AB);
  const double omega = kTwoPi * 50e3 / 1e6;
  for (int k = 0; k < 8; ++k) {
    const cd h_new = h[k], h_old = h[(k + 7) % 8];
    for (int m = 0; m < 12; ++m) {
      const int n = k * 1024 + m;
      const cd expected = (h_new + (h_old - h_new) * std::exp(-m / 3.0)) * std::polar(1.0, omega * n);
      EXPECT_NEAR(std::abs(cd(c.ch0[n]) - expected) / std::abs(h_new), 0.0, 1e-5) << k << " " << m;
    }
  }
}

TEST(RfSimulator, SwitchInstantJitters) {
  RfScenarioParams p = idealWithSnr(60.0);
  p.receiver.switch_jitter_std_samples = 4.0;
  p.receiver.settle_samples = 32;
  RfSimulator sim(p, kSeed);
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.2);
  const std::vector<cd> h = sim.channelGains(p_AB);
  std::vector<double> offsets;
  for (int i = 0; i < 40; ++i) {
    const AoaCycle c = sim.simulateCycle(p_AB, i * cycleDurationNs(sim));
    for (int k = 1; k < 8; ++k) {
      // First sample of the window around the nominal switch whose ratio ch0 / ch1 is the new element's.
      const cd r_new = h[k] / h[8], r_old = h[k - 1] / h[8];
      ASSERT_GT(std::abs(r_new - r_old), 0.3);
      int first = 99;
      for (int m = -20; m <= 20 && first == 99; ++m) {
        const cd r = cd(c.ch0[k * 1024 + m]) / cd(c.ch1[k * 1024 + m]);
        if (std::abs(r - r_new) < std::abs(r - r_old)) first = m;
      }
      offsets.push_back(first);
      EXPECT_LE(std::abs(first), 17);
    }
  }
  double mean = 0.0, var = 0.0;
  for (double o : offsets) mean += o;
  mean /= offsets.size();
  for (double o : offsets) var += (o - mean) * (o - mean);
  const double sd = std::sqrt(var / offsets.size());
  EXPECT_NEAR(mean, 0.5, 1.0);  // first integer sample at or after the instant: +0.5 on average
  EXPECT_GT(sd, 3.0);
  EXPECT_LT(sd, 5.0);
}

// --- interferer -------------------------------------------------------------------------------

TEST(RfSimulator, InterfererPowerDutyCycleAndSteering) {
  RfScenarioParams p = idealWithSnr(-100.0);  // beacon negligible: only noise and the interferer
  p.interferer.enabled = true;
  p.interferer.inr_db = 20.0;
  p.interferer.duty_cycle = 0.3;
  p.interferer.burst_duration_s = 2e-3;
  p.interferer.azimuth_deg = 120.0;
  RfSimulator sim(p, kSeed);
  const TdmSchedule s = sim.schedule();
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.0);
  const double k = wavenumber(p);
  const Eigen::Vector3d p_AI = sim.interfererPosition();
  double on_power = 0.0, off_power = 0.0;
  long on = 0, off = 0, blocks = 0, active_blocks = 0, slots_checked = 0;
  for (int i = 0; i < 60; ++i) {
    const TimeNs t = i * cycleDurationNs(sim);
    const AoaCycle c = sim.simulateCycle(p_AB, t);
    for (int n = 0; n < 8192; ++n) {
      const bool active = sim.interfererActive(t + secondsToNs(n * 1e-6));
      (active ? on_power : off_power) += std::norm(cd(c.ch1[n]));
      ++(active ? on : off);
    }
    for (int b = 0; b < 8192; b += 64) {  // the duty cycle, from the data alone
      double pw = 0.0;
      for (int n = b; n < b + 64; ++n) pw += std::norm(cd(c.ch1[n]));
      ++blocks;
      if (pw / 64 > 10.0) ++active_blocks;
    }
    for (int slot = 0; slot < 8; ++slot) {  // slots entirely inside a burst: the interferer's steering
      bool all_on = true;
      for (int n = slot * 1024 + s.settle_samples; n < (slot + 1) * 1024 && all_on; n += 16)
        all_on = sim.interfererActive(t + secondsToNs(n * 1e-6));
      if (!all_on) continue;
      ++slots_checked;
      const double expected = k * (p_AI.norm() - (p_AI - sim.trueGeometry().p_AE[slot]).norm());
      EXPECT_NEAR(angleDiff(std::arg(slotProduct(c, s, slot)), expected), 0.0, 0.1);
    }
  }
  EXPECT_NEAR(10.0 * std::log10(on_power / on - 1.0), 20.0, 0.2);
  EXPECT_NEAR(off_power / off, 1.0, 0.02);
  EXPECT_NEAR(static_cast<double>(active_blocks) / blocks, 0.3, 0.02);
  EXPECT_NEAR(static_cast<double>(on) / (on + off), 0.3, 0.02);
  EXPECT_GT(slots_checked, 10);
}

TEST(RfSimulator, InterfererIsBandLimited) {
  RfScenarioParams p = idealWithSnr(-100.0);
  p.noise.snr_db = -100.0;
  p.interferer.enabled = true;
  p.interferer.inr_db = 40.0;  // noise 40 dB below: the spectrum is the interferer's
  p.interferer.duty_cycle = 1.0;
  p.interferer.bandwidth_hz = 0.4e6;
  p.interferer.center_offset_hz = 200e3;
  RfSimulator sim(p, kSeed);
  const AoaCycle c = sim.simulateCycle(sim.beaconPosition(0.0), 0);
  // Averaged periodogram of ch1 over 32 windows of 256 samples.
  const int w = 256;
  std::vector<double> psd(w, 0.0);
  for (int start = 0; start + w <= 8192; start += w)
    for (int f = 0; f < w; ++f) {
      cd sum = 0.0;
      for (int n = 0; n < w; ++n) sum += cd(c.ch1[start + n]) * std::polar(1.0, -kTwoPi * f * n / w);
      psd[f] += std::norm(sum);
    }
  double inside = 0.0, total = 0.0;
  for (int f = 0; f < w; ++f) {
    const double freq = (f < w / 2 ? f : f - w) / static_cast<double>(w);  // cycles/sample
    total += psd[f];
    if (freq >= 0.0 && freq <= 0.4) inside += psd[f];  // 0.2 +- 0.2 of the sample rate
  }
  EXPECT_GT(inside / total, 0.95);
}

// --- determinism ------------------------------------------------------------------------------

TEST(RfSimulator, SameSeedIsBitIdentical) {
  const RfScenarioParams p;  // defaults: everything on
  RfScenarioParams q = p;
  q.interferer.enabled = true;
  for (const RfScenarioParams& params : {p, q}) {
    RfSimulator a(params, 42), b(params, 42), c(params, 43);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p_AB = a.beaconPosition(0.5 * i);
      const TimeNs t = i * secondsToNs(0.2);
      const AoaCycle ca = a.simulateCycle(p_AB, t), cb = b.simulateCycle(p_AB, t), cc = c.simulateCycle(p_AB, t);
      EXPECT_TRUE(bitIdentical(ca, cb));
      EXPECT_FALSE(bitIdentical(ca, cc));
    }
  }
}

TEST(RfSimulator, StreamsAreIndependent) {
  RfScenarioParams p;
  p.interferer.duty_cycle = 0.5;
  RfScenarioParams with = p;
  with.interferer.enabled = true;
  RfScenarioParams jittery = p;
  jittery.receiver.switch_jitter_std_samples = 3.0;
  RfSimulator a(p, 7), b(with, 7), c(jittery, 7);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_AB = a.beaconPosition(1.0);
    const TimeNs t = i * cycleDurationNs(a);
    const AoaCycle ca = a.simulateCycle(p_AB, t), cb = b.simulateCycle(p_AB, t), cc = c.simulateCycle(p_AB, t);
    // The interferer's stream does not touch noise, phase noise or jitter: outside its bursts the
    // samples are bit-identical; the jitter does not touch the reference channel at all.
    long compared = 0;
    for (int n = 0; n < 8192; ++n) {
      if (b.interfererActive(t + secondsToNs(n * 1e-6))) continue;
      ++compared;
      EXPECT_EQ(ca.ch0[n], cb.ch0[n]);
      EXPECT_EQ(ca.ch1[n], cb.ch1[n]);
    }
    EXPECT_EQ(std::memcmp(ca.ch1.data(), cc.ch1.data(), 8192 * sizeof(ca.ch1[0])), 0);
    EXPECT_GT(compared, 100);
    EXPECT_NE(ca.ch0, cc.ch0);
  }
}

TEST(RfSimulator, RejectsBeaconOnAnElement) {
  RfSimulator sim(RfScenarioParams::ideal(), kSeed);
  try {
    sim.simulateCycle(Eigen::Vector3d::Zero(), 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "RfSimulator: beacon position is within 1 mm of element 8");
  }
  EXPECT_THROW(sim.propagationPaths(sim.beaconPosition(0.0), 9), std::out_of_range);
}

}  // namespace
}  // namespace leash::sim
