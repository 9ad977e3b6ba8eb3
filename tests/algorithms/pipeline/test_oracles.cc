// The oracle components: the scripted path drive (oracle_path), the true leader (oracle_leader) and the
// follower of the true leader's set point (oracle_follower).
#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/pipeline/oracles.h"

namespace leash::pipeline {
namespace {

// A path that returns near its start: the drive visits every corner in order and stops at the last,
// instead of stopping the first time it passes near the goal.
TEST(PathDrive, FollowsALoopPathToItsEnd) {
  OraclePathParams p;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{6, 0}, {6, 3}, {0, 3}, {0.5, 0.2}}) {
    PathPointParams w;
    w.x_m = x;
    w.y_m = y;
    p.waypoints.push_back(w);
  }
  p.speed_mps = 0.8;
  p.validate();
  PathDrive drive(p);
  Pose2 X_WR;  // an ideal holonomic base that executes the command exactly
  const double dt = 0.01;
  std::vector<double> closest(p.waypoints.size(), 1e9);
  double t = 0;
  for (; t < 60 && !drive.finished(); t += dt) {
    const VelocityCommand c = drive.command(X_WR, static_cast<TimeNs>(t * 1e9));
    const double cs = std::cos(X_WR.yaw), sn = std::sin(X_WR.yaw);
    X_WR.x += (cs * c.vx_mps - sn * c.vy_mps) * dt;
    X_WR.y += (sn * c.vx_mps + cs * c.vy_mps) * dt;
    X_WR.yaw += c.yaw_rate_radps * dt;
    for (std::size_t i = 0; i < closest.size(); ++i)
      closest[i] = std::min(closest[i], std::hypot(X_WR.x - p.waypoints[i].x_m, X_WR.y - p.waypoints[i].y_m));
  }
  ASSERT_TRUE(drive.finished());
  EXPECT_LT(std::hypot(X_WR.x - 0.5, X_WR.y - 0.2), p.goal_tolerance_m);
  for (std::size_t i = 0; i + 1 < closest.size(); ++i) EXPECT_LT(closest[i], p.lookahead_m) << "corner " << i;
  // 6 + 3 + 6 + 2.84 m of path at 0.8 m/s = 22.3 s, less the corners pure pursuit cuts, plus the
  // slow-down over the last metre.
  EXPECT_GT(t, 20.0);
  EXPECT_LT(t, 25.0);
  EXPECT_NEAR(std::remainder(X_WR.yaw - std::atan2(-2.8, 0.5), 2 * M_PI), 0.0, 0.3);  // facing along the last leg
}

GroundTruth leaderAt(TimeNs t, double x, double y, double vx, const Pose2& X_WR) {
  GroundTruth g;
  g.t_ns = t;
  g.X_WR = X_WR;
  PersonTruth p;
  p.id = 1;
  p.is_leader = true;
  p.p_W = {x, y};
  p.v_W = {vx, 0.0};
  g.people.push_back(p);
  g.leader_id = 1;
  return g;
}

SensorFrame messagesAt(TimeNs t, const Pose2& X_OR) {
  SensorFrame f;
  f.t_ns = t;
  Odometry odo;
  odo.X_OR = X_OR;
  f.odometry.push_back(odo);
  return f;
}

// The true leader relative to the true base, put into O with the odometry pose: a drifted odometry
// moves the estimate with it, so the relative geometry the planner sees is exact.
TEST(OracleLeader, TheTrueRelativePositionThroughTheOdometry) {
  OracleLeaderTracker oracle(OracleLeaderParams{}, 1);
  EXPECT_FALSE(oracle.update(messagesAt(0, Pose2{})).has_position);  // no truth yet: searching
  const Pose2 X_WR{1.0, 2.0, kPi / 2};  // facing +y
  oracle.setTruth(leaderAt(0, 1.0, 4.0, 0.5, X_WR));  // 2 m ahead, walking +x_W = to the robot's right
  const Pose2 X_OR{10.0, 0.0, 0.0};  // the odometry thinks it is elsewhere, facing +x_O
  const tracking::LeaderEstimate e = oracle.update(messagesAt(0, X_OR));
  EXPECT_EQ(e.state, tracking::TrackState::kLocked);
  EXPECT_NEAR(e.p_OL.x(), 12.0, 1e-12);
  EXPECT_NEAR(e.p_OL.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.v_OL.x(), 0.0, 1e-12);
  EXPECT_NEAR(e.v_OL.y(), -0.5, 1e-12);
}

TEST(OracleLeader, LatencyShowsTheLeaderAsItWasAndNoiseIsSeeded) {
  OracleLeaderParams p;
  p.latency_s = 0.1;
  OracleLeaderTracker late(p, 1);
  for (int k = 0; k <= 30; ++k) late.setTruth(leaderAt(k * 10'000'000LL, 0.01 * k, 0.0, 1.0, Pose2{}));
  const tracking::LeaderEstimate e = late.update(messagesAt(300'000'000, Pose2{}));
  EXPECT_NEAR(e.p_OL.x(), 0.2, 1e-12);  // the truth of 200 ms
  OracleLeaderParams noisy;
  noisy.position_noise_std_m = 0.1;
  OracleLeaderTracker a(noisy, 9), b(noisy, 9), c(noisy, 10);
  for (auto* o : {&a, &b, &c}) o->setTruth(leaderAt(0, 3.0, 0.0, 0.0, Pose2{}));
  const auto ea = a.update(messagesAt(0, Pose2{})), eb = b.update(messagesAt(0, Pose2{})), ec = c.update(messagesAt(0, Pose2{}));
  EXPECT_EQ(ea.p_OL, eb.p_OL);
  EXPECT_NE(ea.p_OL, ec.p_OL);
  EXPECT_NE(ea.p_OL.x(), 3.0);
  EXPECT_NEAR(ea.P(0, 0), 0.01, 1e-15);
  p.latency_s = -1;
  EXPECT_THROW(OracleLeaderTracker(p, 1), ParamError);
}

TEST(OraclePath, CommandsFromTheTruthItGets) {
  OraclePathParams p;
  PathPointParams w;
  w.x_m = 5;
  p.waypoints = {w};
  OraclePathPlanner planner(p);
  const tracking::LeaderEstimate leader;
  const navigation::FollowGoal goal;
  const SensorFrame none;
  const navigation::PlannerInput in{0, Pose2{}, VelocityCommand{}, goal, leader, none};
  EXPECT_EQ(planner.plan(in).vx_mps, 0.0);  // no truth yet
  GroundTruth g;
  planner.setTruth(g);
  EXPECT_NEAR(planner.plan(in).vx_mps, 0.6, 1e-12);  // cruise speed towards +x
  OraclePathParams empty;
  EXPECT_THROW(OraclePathPlanner{empty}, ParamError);
}

// The set point 1.5 m behind the true leader, approached at gain x distance up to max_speed_mps, in the
// body frame, the body turned towards the leader; the base's limits clamp the command.
TEST(OracleFollower, DrivesToTheTrueLeadersSetPoint) {
  BaseLimits limits;
  limits.max_vx_mps = 2.0;
  limits.max_vy_mps = 1.0;
  limits.max_yaw_rate_radps = 1.5;
  OracleFollowerParams p;
  p.start_s = 1.0;
  OracleFollowerPlanner planner(p, limits);
  const tracking::LeaderEstimate estimate;  // what the tracker says does not matter
  const navigation::FollowGoal goal;
  const SensorFrame none;
  const auto at = [&](TimeNs t) { return navigation::PlannerInput{t, Pose2{}, VelocityCommand{}, goal, estimate, none}; };
  const TimeNs t = 2'000'000'000;
  EXPECT_EQ(planner.plan(at(t)).vx_mps, 0.0);  // no truth yet
  // The leader 3 m ahead walking +x at 1 m/s: the set point (1.5, 0) is 1.5 m ahead, 2.25 m/s capped at 1.
  planner.setTruth(leaderAt(0, 3.0, 0.0, 1.0, Pose2{}));
  EXPECT_EQ(planner.plan(at(500'000'000)).vx_mps, 0.0);  // before start_s
  VelocityCommand c = planner.plan(at(t));
  EXPECT_NEAR(c.vx_mps, 1.0, 1e-12);
  EXPECT_NEAR(c.vy_mps, 0.0, 1e-12);
  EXPECT_NEAR(c.yaw_rate_radps, 0.0, 1e-12);
  // 0.5 m behind the set point: 0.75 m/s.
  planner.setTruth(leaderAt(0, 3.0, 0.0, 1.0, Pose2{1.0, 0.0, 0.0}));
  EXPECT_NEAR(planner.plan(at(t)).vx_mps, 0.75, 1e-12);
  // Facing +y: the motion towards +x_W is to the body's right, and the turn towards the leader (-90 deg,
  // 2 x -pi/2 rad/s) is clamped to the yaw-rate limit.
  planner.setTruth(leaderAt(0, 3.0, 0.0, 1.0, Pose2{0.0, 0.0, kPi / 2}));
  c = planner.plan(at(t));
  EXPECT_NEAR(c.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(c.vy_mps, -1.0, 1e-12);
  EXPECT_NEAR(c.yaw_rate_radps, -1.5, 1e-12);
  planner.setTruth(GroundTruth{});  // no leader: stand
  EXPECT_EQ(planner.plan(at(t)).vx_mps, 0.0);
  p.max_speed_mps = 0;
  EXPECT_THROW(OracleFollowerPlanner(p, limits), ParamError);
}

// Mode trail: along the leader's own path, 1.5 m behind it along that path; standing until it walked that far.
TEST(OracleFollower, TrailModeWalksTheLeadersPath) {
  BaseLimits limits;
  limits.max_vx_mps = limits.max_vy_mps = 3.0;
  limits.max_yaw_rate_radps = 10.0;
  OracleFollowerParams p;
  p.mode = OracleFollowerParams::Mode::kTrail;
  p.max_speed_mps = 5.0;  // no cap: the command shows the law
  p.yaw_gain_per_s = 0.0;
  OracleFollowerPlanner planner(p, limits);
  const tracking::LeaderEstimate estimate;
  const navigation::FollowGoal goal;
  const SensorFrame none;
  const navigation::PlannerInput in{0, Pose2{}, VelocityCommand{}, goal, estimate, none};
  // The leader walks from (3, 0) to (4, 0): 1 m of path, not enough.
  Pose2 robot{2.0, -1.0, 0.0};
  for (int i = 0; i <= 10; ++i) planner.setTruth(leaderAt(0, 3.0 + 0.1 * i, 0.0, 0.5, robot));
  EXPECT_EQ(planner.plan(in).vx_mps, 0.0);
  EXPECT_EQ(planner.plan(in).vy_mps, 0.0);
  // It turns left up to (4, 1): 2 m of path. The base heads for the path's start (3, 0), not across the
  // corner, at 1.5 / s x (sqrt(2) to (3, 0) + 2 m along the path - 1.5 m).
  for (int i = 1; i <= 10; ++i) planner.setTruth(leaderAt(0, 4.0, 0.1 * i, 0.5, robot));
  VelocityCommand c = planner.plan(in);
  const double speed = 1.5 * (std::sqrt(2.0) + 2.0 - 1.5);
  EXPECT_NEAR(c.vx_mps, speed / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(c.vy_mps, speed / std::sqrt(2.0), 1e-9);
  // On the path at (3.2, 0.1): the points within 0.5 m are reached; the next, (3.7, 0), is 1.3 m from
  // the leader along the path, closer than 1.5 m: stand.
  robot = {3.2, 0.1, 0.0};
  planner.setTruth(leaderAt(0, 4.0, 1.0, 0.0, robot));
  c = planner.plan(in);
  EXPECT_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.vy_mps, 0.0);
}

}  // namespace
}  // namespace leash::pipeline
