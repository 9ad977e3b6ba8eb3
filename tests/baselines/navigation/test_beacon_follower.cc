// The beacon-only follower: turn to the leader, hold the set distance along the line, never sideways,
// within the base's limits, nothing without a goal.
#include <cmath>

#include <gtest/gtest.h>

#include "leash/baselines/navigation/beacon_follower.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::baselines::navigation {
namespace {

VelocityCommand planFor(BeaconFollower& f, const Pose2& X_OR, double leader_x, double leader_y) {
  leash::navigation::FollowGoal goal;
  goal.valid = true;
  goal.p_OL = {leader_x, leader_y};
  goal.distance_m = 1.5;
  const leash::tracking::LeaderEstimate leader;
  const SensorFrame none;
  return f.plan({0, X_OR, VelocityCommand{}, goal, leader, none});
}

BaseLimits limits() {
  BaseLimits l;
  l.max_vx_mps = 1.0;
  l.max_vy_mps = 0.5;
  l.max_yaw_rate_radps = 1.0;
  return l;
}

TEST(BeaconFollower, HoldsTheDistanceAlongTheLineToTheLeader) {
  BeaconFollower f(BeaconFollowerParams{}, limits());
  VelocityCommand c = planFor(f, Pose2{}, 2.0, 0.0);  // 0.5 m too far, straight ahead
  EXPECT_NEAR(c.vx_mps, 0.5, 1e-12);
  EXPECT_EQ(c.vy_mps, 0.0);
  EXPECT_NEAR(c.yaw_rate_radps, 0.0, 1e-12);
  c = planFor(f, Pose2{}, 5.0, 0.0);  // clamped to the limit
  EXPECT_EQ(c.vx_mps, 1.0);
  c = planFor(f, Pose2{}, 1.0, 0.0);  // too close: back away
  EXPECT_NEAR(c.vx_mps, -0.5, 1e-12);
  c = planFor(f, Pose2{1.0, 1.0, kPi / 2}, 1.0, 3.0);  // 2 m ahead in the robot's frame
  EXPECT_NEAR(c.vx_mps, 0.5, 1e-12);
  EXPECT_NEAR(c.yaw_rate_radps, 0.0, 1e-12);
}

TEST(BeaconFollower, TurnsTowardsTheLeaderAndOnlyTurnsWhenFarOff) {
  BeaconFollower f(BeaconFollowerParams{}, limits());
  VelocityCommand c = planFor(f, Pose2{}, 2.0 * std::cos(0.3), 2.0 * std::sin(0.3));  // 0.3 rad to the left
  EXPECT_NEAR(c.yaw_rate_radps, 0.6, 1e-12);
  EXPECT_NEAR(c.vx_mps, 0.5 * std::cos(0.3), 1e-12);
  c = planFor(f, Pose2{}, 0.0, -3.0);  // 90 deg to the right: turn in place
  EXPECT_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.yaw_rate_radps, -1.0);
  leash::navigation::FollowGoal none;
  const leash::tracking::LeaderEstimate leader;
  const SensorFrame frame;
  c = f.plan({0, Pose2{}, VelocityCommand{}, none, leader, frame});
  EXPECT_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.yaw_rate_radps, 0.0);
  BeaconFollowerParams bad;
  bad.turn_first_deg = 200;
  EXPECT_THROW(BeaconFollower(bad, limits()), ParamError);
}

}  // namespace
}  // namespace leash::baselines::navigation
