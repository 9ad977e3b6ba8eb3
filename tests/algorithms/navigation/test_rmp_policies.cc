// The four navigation policies (navigation/rmp_policies.h): the reference formulas at hand-checked
// states and the multi-resolution tuning rule.
#include <cmath>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/navigation/rmp_policies.h"

namespace leash::navigation {
namespace {

TEST(GoalPolicy, PullsAtAlphaFromAfarAndBalancesAtAlphaOverBeta) {
  const GoalPolicyParams p;
  Rmp<2> r = goalPolicy(p, {0, 0}, {0, 0}, {10, 0});
  EXPECT_NEAR(r.f.x(), p.alpha * 10 / softNorm(10, p.c), 1e-12);
  EXPECT_NEAR(r.f.y(), 0.0, 1e-12);
  EXPECT_EQ(r.A, p.a * Eigen::Matrix2d::Identity());
  r = goalPolicy(p, {0, 0}, {p.alpha / p.beta * 10 / softNorm(10, p.c), 0}, {10, 0});  // terminal speed
  EXPECT_NEAR(r.f.norm(), 0.0, 1e-12);
  // Within 1 m the pull scales with the distance: alpha |e| s(e).
  r = goalPolicy(p, {1, 1}, {0, 0}, {1, 1.5});
  EXPECT_NEAR(r.f.y(), p.alpha * 0.5 * 0.5 / softNorm(0.5, p.c), 1e-12);
  EXPECT_EQ(goalPolicy(p, {1, 1}, {0, 0}, {1, 1}).f, Eigen::Vector2d::Zero());
}

TEST(YawPolicy, TurnsTowardsTheTargetOnlyWhileMoving) {
  const YawPolicyParams p;
  EXPECT_EQ(yawPolicy(p, 0.0, 0.0, 0.0, 1.0).f(0), 0.0);  // standing: no pull
  const double e = 1.0;
  EXPECT_NEAR(yawPolicy(p, 0.0, 0.0, 0.5, 1.0).f(0), p.alpha * 0.5 * e / softNorm(e, p.c), 1e-12);
  EXPECT_NEAR(yawPolicy(p, 0.0, 0.0, 3.0, 1.0).f(0), p.alpha * 1.0 * e / softNorm(e, p.c), 1e-12);  // capped at 1 m/s
  EXPECT_NEAR(yawPolicy(p, 0.0, 0.4, 0.0, 0.0).f(0), -p.beta * 0.4, 1e-12);
  // The error is wrapped: from 3 rad to -3 rad is +0.28 rad, not -6 rad.
  EXPECT_GT(yawPolicy(p, 3.0, 0.0, 1.0, -3.0).f(0), 0.0);
  EXPECT_EQ(yawPolicy(p, 0.0, 0.0, 1.0, 0.0).A(0, 0), p.a);
  // Targets: the bearing of the goal, or its yaw; on the goal, the base's own yaw.
  EXPECT_NEAR(yawTarget(p, Pose2{1, 1, 0.3}, {1, 3}, -2.0), kPi / 2, 1e-12);
  EXPECT_NEAR(yawTarget(p, Pose2{1, 1, 0.3}, {1, 1}, -2.0), 0.3, 1e-12);
  YawPolicyParams goal_yaw;
  goal_yaw.target = YawTarget::kGoalYaw;
  EXPECT_EQ(yawTarget(goal_yaw, Pose2{1, 1, 0.3}, {1, 3}, -2.0), -2.0);
}

TEST(ObstaclePolicy, RepelsAlongTheNormalAndDampsOnlyTheApproach) {
  const ObstacleTuning t;  // waverider's defaults
  const Eigen::Vector3d n(1, 0, 0);  // the obstacle is at -x
  Rmp<3> r = obstaclePolicy(t, 0.5, n, Eigen::Vector3d::Zero());
  EXPECT_NEAR(r.f.x(), t.eta_rep * std::exp(-0.5 / t.nu_rep), 1e-12);
  EXPECT_NEAR(r.f.tail<2>().norm(), 0.0, 1e-15);
  const double w = (1 - 0.5 / t.r) * (1 - 0.5 / t.r);
  const double s = r.f.x() / softNorm(r.f.x(), t.c);
  EXPECT_NEAR(r.A(0, 0), w * s * s, 1e-12);
  EXPECT_NEAR(r.A.norm(), r.A(0, 0), 1e-15);  // rank 1 along n
  // Approaching at 0.8 m/s (and sliding sideways): the damping pushes back along n only.
  r = obstaclePolicy(t, 0.5, n, Eigen::Vector3d(-0.8, 0.3, 0));
  const double damp = t.eta_damp / (0.5 / t.nu_damp + 1e-6) * 0.8 * 0.8;
  EXPECT_NEAR(r.f.x(), t.eta_rep * std::exp(-0.5 / t.nu_rep) + damp, 1e-9);
  EXPECT_NEAR(r.f.y(), 0.0, 1e-12);
  // Moving away: no damping.
  r = obstaclePolicy(t, 0.5, n, Eigen::Vector3d(0.8, 0, 0));
  EXPECT_NEAR(r.f.x(), t.eta_rep * std::exp(-0.5 / t.nu_rep), 1e-12);
  // Beyond r: nothing; in contact: the distance floor.
  r = obstaclePolicy(t, t.r + 0.01, n, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(r.A, Eigen::Matrix3d::Zero());
  EXPECT_EQ(r.f, Eigen::Vector3d::Zero());
  r = obstaclePolicy(t, 0.0, n, Eigen::Vector3d::Zero());
  EXPECT_NEAR(r.f.x(), t.eta_rep * std::exp(-1e-4 / t.nu_rep), 1e-12);
}

TEST(StaticObstaclePolicy, TuningFollowsTheCellsLevel) {
  EXPECT_NEAR(multiResolutionRange(0), 0.75, 1e-12);
  EXPECT_NEAR(multiResolutionRange(1), 1.192, 1e-3);
  EXPECT_NEAR(multiResolutionRange(2), 1.830, 1e-3);
  EXPECT_NEAR(multiResolutionRange(3), 2.75, 1e-12);
  EXPECT_NEAR(multiResolutionRange(6), 8.75, 1e-12);
  const StaticObstaclePolicyParams p;
  ObstacleTuning t = p.tuningFor(0.1);
  EXPECT_NEAR(t.r, 1.125, 1e-12);
  EXPECT_NEAR(t.nu_rep, 0.5625, 1e-12);
  EXPECT_NEAR(t.nu_damp, 0.3375, 1e-12);
  EXPECT_EQ(t.eta_rep, 30.0);
  EXPECT_EQ(t.eta_damp, 340.0);
  EXPECT_EQ(t.c, 0.1);
  t = p.tuningFor(0.8);  // h = 3
  EXPECT_NEAR(t.r, 1.5 * 2.75, 1e-12);
  EXPECT_NEAR(p.tuningFor(0.05).r, 1.125, 1e-12);  // finer than the finest level counts as it
}

}  // namespace
}  // namespace leash::navigation
