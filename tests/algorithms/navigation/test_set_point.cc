// The paper's follow set-point: distance and angle from the leader's heading, sensible when the leader
// stands, and the command clamp.
#include <cmath>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/set_point.h"

namespace leash::navigation {
namespace {

tracking::LeaderEstimate leader(TimeNs t, double x, double y, double vx, double vy) {
  tracking::LeaderEstimate e;
  e.t_ns = t;
  e.has_position = true;
  e.state = tracking::TrackState::kLocked;
  e.p_OL = {x, y};
  e.v_OL = {vx, vy};
  return e;
}

TEST(FollowSetPoint, BehindAndBesideAMovingLeader) {
  FollowSetPointParams p;
  p.heading_time_constant_s = 0;
  FollowSetPoint behind(p);
  const FollowGoal g = behind.goal(leader(0, 5.0, 1.0, 1.0, 0.0), Pose2{});
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.p_OG.x(), 3.5, 1e-12);
  EXPECT_NEAR(g.p_OG.y(), 1.0, 1e-12);
  EXPECT_NEAR(g.yaw_OG, 0.0, 1e-12);  // facing the leader
  EXPECT_TRUE(g.leader_moving);
  EXPECT_EQ(behind.geometry().distance_m, 1.5);
  p.angle_deg = 90;  // on the leader's left
  FollowSetPoint left(p);
  const FollowGoal l = left.goal(leader(0, 5.0, 1.0, 0.0, 1.0), Pose2{});  // walking +y: left is -x
  EXPECT_NEAR(l.p_OG.x(), 3.5, 1e-12);
  EXPECT_NEAR(l.p_OG.y(), 1.0, 1e-12);
  EXPECT_NEAR(l.yaw_OG, 0.0, 1e-12);
}

TEST(FollowSetPoint, AStandingLeaderKeepsItsHeadingAndBeforeMovingFacesTheRobot) {
  FollowSetPoint s(FollowSetPointParams{});
  // Never moved: the heading is from the robot (at the origin) to the leader, so "behind" is on the
  // robot's side.
  FollowGoal g = s.goal(leader(0, 0.0, 4.0, 0.0, 0.0), Pose2{});
  EXPECT_NEAR(g.p_OG.x(), 0.0, 1e-12);
  EXPECT_NEAR(g.p_OG.y(), 2.5, 1e-12);
  EXPECT_FALSE(g.leader_moving);
  // Walks +x, then stops: the heading stays +x.
  s.goal(leader(100'000'000, 0.0, 4.0, 1.0, 0.0), Pose2{});
  g = s.goal(leader(200'000'000, 1.0, 4.0, 0.0, 0.0), Pose2{3.0, 0.0, 0.0});
  EXPECT_NEAR(g.heading_OL, 0.0, 1e-12);
  EXPECT_NEAR(g.p_OG.x(), -0.5, 1e-12);
}

TEST(FollowSetPoint, TheHeadingIsLowPassed) {
  FollowSetPointParams p;
  p.heading_time_constant_s = 0.5;
  FollowSetPoint s(p);
  s.goal(leader(0, 0, 0, 1.0, 0.0), Pose2{});
  const FollowGoal g = s.goal(leader(500'000'000, 0, 0, 0.0, 1.0), Pose2{});  // turned 90 deg, one time constant later
  EXPECT_NEAR(g.heading_OL, (1.0 - std::exp(-1.0)) * kPi / 2, 1e-12);
}

TEST(FollowSetPoint, NoPositionNoGoalAndBadParams) {
  FollowSetPoint s(FollowSetPointParams{});
  EXPECT_FALSE(s.goal(tracking::LeaderEstimate{}, Pose2{}).valid);
  FollowSetPointParams bad;
  bad.distance_m = 0.1;
  EXPECT_THROW(FollowSetPoint{bad}, ParamError);
}

TEST(ClampToLimits, EachComponent) {
  BaseLimits l;
  l.max_vx_mps = 1.0;
  l.max_vy_mps = 0.0;
  l.max_yaw_rate_radps = 0.5;
  const VelocityCommand c = clampToLimits({-3.0, 0.2, 0.7}, l);
  EXPECT_EQ(c.vx_mps, -1.0);
  EXPECT_EQ(c.vy_mps, 0.0);
  EXPECT_EQ(c.yaw_rate_radps, 0.5);
}

}  // namespace
}  // namespace leash::navigation
