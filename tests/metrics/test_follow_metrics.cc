// FollowStatistics against hand-computed episodes: a leader walking along +x with the robot behind it.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "expect_error.h"
#include "leash/core/angles.h"
#include "leash/metrics/follow_metrics.h"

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
}

}  // namespace
}  // namespace leash::metrics
