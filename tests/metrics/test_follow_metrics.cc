// FollowStatistics against hand-computed episodes: a leader walking along +x with the robot behind it.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "expect_error.h"
#include "leash/core/angles.h"
#include "leash/core/rng.h"
#include "leash/core/time.h"
#include "leash/metrics/follow_metrics.h"
#include "leash/sim/collision.h"
#include "leash/sim/world.h"

namespace leash::metrics {
namespace {

using test_util::expectInvalidArgument;

constexpr double kStepS = 0.01;

// The state at step k: the leader at (x_leader, 0) moving with vx_leader, the robot at (x_robot, y_robot).
GroundTruth state(int k, double x_leader, double vx_leader, double x_robot, double y_robot = 0.0) {
  GroundTruth g;
  g.t_ns = static_cast<TimeNs>((k + 1) * 10'000'000LL);
  g.X_WR = {x_robot, y_robot, 0.0};
  PersonTruth leader;
  leader.id = 1;
  leader.is_leader = true;
  leader.p_W = {x_leader, 0.0};
  leader.v_W = {vx_leader, 0.0};
  g.people.push_back(leader);
  g.leader_id = 1;
  g.p_W_beacon = {x_leader, 0.0, 0.0};
  return g;
}

std::map<std::string, double> asMap(const FollowStatistics& s, int collisions = 0) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.toNamedValues(collisions)) m[k] = v;
  return m;
}

TEST(FollowStatistics, RightBehindAtTheSetDistanceIsPerfect) {
  FollowStatistics s(SensorSuite{}, 10, FollowScoring{});
  for (int k = 0; k < 100; ++k) s.addStep(state(k, 2.0 + 0.01 * k, 1.0, 0.5 + 0.01 * k), kStepS);
  const auto m = asMap(s);
  EXPECT_NEAR(m.at("follow_distance_error_mean_m"), 0.0, 1e-12);
  EXPECT_NEAR(m.at("follow_bearing_error_mean_deg"), 0.0, 1e-9);
  EXPECT_EQ(m.at("leader_out_of_range_time_s"), 0.0);
  EXPECT_NEAR(m.at("follow_goal_distance_final_m"), 0.0, 1e-12);
  EXPECT_EQ(m.at("success"), 1.0);
  EXPECT_EQ(asMap(s, 1).at("success"), 0.0);  // a collision fails the run
  EXPECT_EQ(m.count("aoa_in_gate_rate"), 0u);  // no cycle: absent
}

TEST(FollowStatistics, BesideInsteadOfBehindAndTooFar) {
  FollowScoring scoring;
  scoring.out_of_range_m = 5.0;
  FollowStatistics s(SensorSuite{}, 10, scoring);
  // 50 steps 2 m to the leader's left (90 deg off the set angle of 180, 0.5 m too far), then 50 steps 6 m
  // behind (4.5 m too far, out of range for 0.5 s).
  for (int k = 0; k < 50; ++k) s.addStep(state(k, 0.01 * k, 1.0, 0.01 * k, 2.0), kStepS);
  for (int k = 50; k < 100; ++k) s.addStep(state(k, 0.01 * k, 1.0, 0.01 * k - 6.0), kStepS);
  const auto m = asMap(s);
  EXPECT_NEAR(m.at("follow_distance_error_mean_m"), (0.5 + 4.5) / 2, 1e-9);
  EXPECT_NEAR(m.at("follow_bearing_error_mean_deg"), 45.0, 1e-9);
  EXPECT_NEAR(m.at("leader_out_of_range_time_s"), 0.5, 1e-9);
  EXPECT_NEAR(m.at("follow_goal_distance_final_m"), 4.5, 1e-9);
  EXPECT_EQ(m.at("success"), 0.0);  // 4.5 m from the set point > 3 m
}

TEST(FollowStatistics, AStandingLeaderKeepsItsHeadingAndBeforeMovingFacesTheRobot) {
  FollowStatistics s(SensorSuite{}, 10, FollowScoring{});
  // The leader never moved; the robot 1.5 m in front of it (+x): the heading is from the robot to the
  // leader (-x), so the set point "behind" is where the robot is.
  s.addStep(state(0, 0.0, 0.0, 1.5), kStepS);
  EXPECT_NEAR(asMap(s).at("follow_bearing_error_mean_deg"), 0.0, 1e-9);
  // It walks +x, then stops: the heading stays +x and the robot in front is 180 deg off.
  FollowStatistics t(SensorSuite{}, 10, FollowScoring{});
  t.addStep(state(0, 0.0, 1.0, -1.5), kStepS);
  t.addStep(state(1, 0.0, 0.0, 1.5), kStepS);
  EXPECT_NEAR(asMap(t).at("follow_bearing_error_mean_deg"), 90.0, 1e-9);  // (0 + 180) / 2
}

TEST(FollowStatistics, BearingsAreScoredInTheArrayFrameAtTheirCaptureTime) {
  SensorSuite suite;
  suite.aoa.X_RA = Pose3::fromXyzRpy(0.2, 0.0, 0.7, 0.0, 0.0, deg2rad(90));  // array turned 90 deg left
  FollowStatistics s(suite, 10, FollowScoring{});
  for (int k = 0; k < 5; ++k) s.addStep(state(k, 5.2, 0.0, 0.0), kStepS);  // beacon 5 m ahead of the array
  const TimeNs t2 = state(2, 0, 0, 0).t_ns;
  ASSERT_TRUE(beaconBearingA(state(2, 5.2, 0.0, 0.0), suite.aoa.X_RA));
  EXPECT_NEAR(*beaconBearingA(state(2, 5.2, 0.0, 0.0), suite.aoa.X_RA), deg2rad(-90), 1e-12);  // ahead = -90 deg in A
  s.addBearing(t2, true, deg2rad(-85));      // 5 deg: in the gate
  s.addBearing(t2, true, deg2rad(-60));      // 30 deg: out
  s.addBearing(t2, false, 0.0);              // invalid: counts against the gate, not in the errors
  s.addBearing(t2 + 1, true, deg2rad(-90));  // no state at that time: counted, not scored
  const auto m = asMap(s);
  EXPECT_EQ(m.at("aoa_estimates"), 4.0);
  EXPECT_NEAR(m.at("aoa_in_gate_rate"), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.at("aoa_abs_error_median_deg"), 17.5, 1e-9);
  EXPECT_NEAR(m.at("aoa_abs_error_p95_deg"), 5 + 0.95 * 25, 1e-9);
}

TEST(FollowStatistics, RejectsBadScoring) {
  FollowScoring bad;
  bad.success_radius_m = 0;
  expectInvalidArgument([&] { FollowStatistics s(SensorSuite{}, 10, bad); },
                        "FollowStatistics: success_radius_m must be > 0");
  bad = FollowScoring{};
  bad.intimate_distance_m = -1;
  expectInvalidArgument([&] { FollowStatistics s(SensorSuite{}, 10, bad); },
                        "FollowStatistics: intimate_distance_m must be > 0");
  bad = FollowScoring{};
  bad.stuck_speed_mps = 0;
  expectInvalidArgument([&] { FollowStatistics s(SensorSuite{}, 10, bad); },
                        "FollowStatistics: stuck_speed_mps must be > 0");
  bad = FollowScoring{};
  bad.stuck_distance_m = std::nan("");
  expectInvalidArgument([&] { FollowStatistics s(SensorSuite{}, 10, bad); },
                        "FollowStatistics: stuck_distance_m must be > 0");
  bad = FollowScoring{};
  bad.jerk_period_s = 0;
  expectInvalidArgument([&] { FollowStatistics s(SensorSuite{}, 10, bad); },
                        "FollowStatistics: jerk_period_s must be > 0");
}

SensorSuite anymal() {
  SensorSuite suite;
  suite.footprint = {0.93, 0.53, 0.7};
  return suite;
}

PersonTruth bystander(int id, double x, double y) {
  PersonTruth p;
  p.id = id;
  p.p_W = {x, y};
  p.radius_m = 0.25;
  p.height_m = 1.75;
  return p;
}

TEST(FollowStatistics, IntimateTimeCountsBystandersWithinTheDistanceNotTheLeader) {
  FollowStatistics s(anymal(), 10, FollowScoring{});
  for (int k = 0; k < 100; ++k) {
    GroundTruth g = state(k, 0.465 + 0.25 + 0.1, 0.0, 0.0);  // the leader 0.1 m ahead of the nose: not counted
    // A bystander beside the robot: 0.40 m from the footprint's side for 30 steps, then 0.50 m.
    g.people.push_back(bystander(2, 0.0, 0.265 + 0.25 + (k < 30 ? 0.40 : 0.50)));
    s.addStep(g, kStepS);
  }
  EXPECT_NEAR(asMap(s).at("intimate_time_s"), 0.30, 1e-12);
  FollowStatistics none(anymal(), 10, FollowScoring{});
  none.addStep(state(0, 3.0, 0.0, 0.0), kStepS);
  EXPECT_EQ(asMap(none).at("intimate_time_s"), 0.0);
  EXPECT_EQ(asMap(FollowStatistics(anymal(), 10, FollowScoring{})).count("intimate_time_s"), 0u);  // no step
}

TEST(FollowStatistics, FootprintToPersonIsTheSurfaceGap) {
  const FootprintInfo fp{0.93, 0.53, 0.7};
  EXPECT_NEAR(footprintToPersonM(fp, Pose2{}, bystander(1, 2.0, 0.0)), 2.0 - 0.465 - 0.25, 1e-12);
  EXPECT_NEAR(footprintToPersonM(fp, Pose2{0, 0, kPi / 2}, bystander(1, 2.0, 0.0)), 2.0 - 0.265 - 0.25, 1e-12);
  EXPECT_NEAR(footprintToPersonM(fp, Pose2{}, bystander(1, 1.465, 1.265)), std::sqrt(2.0) - 0.25, 1e-12);  // corner
  EXPECT_EQ(footprintToPersonM(fp, Pose2{}, bystander(1, 0.6, 0.0)), 0.0);  // overlap
}

TEST(FollowStatistics, FootprintToPersonAgreesWithFcl) {
  const FootprintInfo fp{0.93, 0.53, 0.7};
  Rng rng(11, "test/metrics/footprint_to_person");
  for (const sim::BodyShape shape : {sim::BodyShape::kCylinder, sim::BodyShape::kCapsule}) {
    sim::SceneGeometryParams g;
    g.ground = false;
    sim::World world(g);
    world.addBody(sim::Body::standing(1, 0.0, 0.0, shape, 0.25, 1.75));
    sim::CollisionWorld fcl(world, fp);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector2d p(rng.uniform(-2, 2), rng.uniform(-2, 2));
      world.setBodyPosition(0, p);
      const Pose2 X_WR{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-kPi, kPi)};
      const double truth = fcl.query(X_WR).people_m;
      EXPECT_NEAR(footprintToPersonM(fp, X_WR, bystander(1, p.x(), p.y())), truth, 1e-9) << trial;
    }
  }
}

TEST(FollowStatistics, StuckTimeCountsSlowStepsAwayFromTheSetPoint) {
  FollowStatistics s(SensorSuite{}, 10, FollowScoring{});
  // The leader stands at x = 3 (heading +x from its first step); the set point is x = 1.5.
  int k = 0;
  auto step = [&](double x_robot, double vx) {
    GroundTruth g = state(k, 3.0, k == 0 ? 1.0 : 0.0, x_robot);
    g.v_R.vx_mps = vx;
    s.addStep(g, kStepS);
    ++k;
  };
  for (int i = 0; i < 20; ++i) step(0.0, 0.0);   // 1.5 m away, standing: stuck
  for (int i = 0; i < 10; ++i) step(0.0, 0.04);  // creeping: stuck
  for (int i = 0; i < 10; ++i) step(0.0, 0.06);  // moving: not stuck
  for (int i = 0; i < 10; ++i) step(1.2, 0.0);   // 0.3 m from the set point: not stuck
  EXPECT_NEAR(asMap(s).at("stuck_time_s"), 0.30, 1e-12);
}

TEST(FollowStatistics, JerkRmsOfAConstantJerkAndItsSamplePeriod) {
  // Constant jerk j along a direction 0.7 rad from x, the robot yawed by 0.3 rad: v = j t^2 / 2.
  const double j = 0.8;
  FollowStatistics s(SensorSuite{}, 10, FollowScoring{});
  for (int k = 0; k < 300; ++k) {
    GroundTruth g = state(k, 5.0, 0.0, 0.0);
    g.X_WR.yaw = 0.3;
    const double t = nsToSeconds(g.t_ns), v = 0.5 * j * t * t;
    g.v_R.vx_mps = v * std::cos(0.4);  // 0.7 - 0.3 in the body frame
    g.v_R.vy_mps = v * std::sin(0.4);
    s.addStep(g, kStepS);
  }
  EXPECT_NEAR(asMap(s).at("jerk_rms"), j, 1e-9);
  // A velocity ramp at 1 m/s^2 for 1 s, then constant: the same value at a 10 ms and a 5 ms step,
  // since the velocity is sampled every 0.1 s; one kink among the 28 jerks of 30 samples.
  auto ramp = [](double step_s) {
    FollowStatistics r(SensorSuite{}, 10, FollowScoring{});
    const int steps = static_cast<int>(std::lround(3.0 / step_s));
    for (int k = 0; k < steps; ++k) {
      GroundTruth g = state(0, 5.0, 0.0, 0.0);
      g.t_ns = secondsToNs(step_s * k);
      g.v_R.vx_mps = std::min(1.0, step_s * k);
      r.addStep(g, step_s);
    }
    return asMap(r).at("jerk_rms");
  };
  EXPECT_NEAR(ramp(0.01), std::sqrt(100.0 / 28.0), 1e-9);  // one jerk of (0 - 1) / 0.1 s
  EXPECT_NEAR(ramp(0.005), ramp(0.01), 1e-9);
  FollowStatistics still(SensorSuite{}, 10, FollowScoring{});
  for (int k = 0; k < 5; ++k) still.addStep(state(k, 5.0, 0.0, 0.0), kStepS);
  EXPECT_EQ(asMap(still).count("jerk_rms"), 0u);  // 5 steps of 10 ms: one sample only
}

}  // namespace
}  // namespace leash::metrics
