// The oracle components: the scripted path drive (oracle_path) and the true leader (oracle_leader).
#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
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

}  // namespace
}  // namespace leash::pipeline
