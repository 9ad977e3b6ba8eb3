// The clearance guard (navigation/clearance_guard.h): its projection against the closed-form solution,
// and its condition against the footprint's clearance rate by finite differences (footprint_contact.h).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/navigation/clearance_guard.h"
#include "leash/navigation/footprint_contact.h"

namespace leash::navigation {
namespace {

const FootprintInfo kGuardFootprint{0.93, 0.53, 0.7};

TEST(GuardCommand, ReturnsTheCommandWhenEveryConditionHolds) {
  const ClearanceGuardParams p;
  const Eigen::Vector3d u0(0.4, -0.1, 0.2);
  const std::vector<GuardCondition> met{{Eigen::Vector3d(1, 0, 0), 0.5}, {Eigen::Vector3d(0, -1, 0.5), 0.3}};
  EXPECT_EQ(guardCommand(p, u0, met), u0);
  EXPECT_EQ(guardCommand(p, u0, {}), u0);
}

TEST(GuardCommand, ProjectsOntoOneConditionInTheWeightedNorm) {
  // min (u - u0)^T W (u - u0) s.t. a^T u <= c has u = u0 - W^-1 a (a^T u0 - c) / (a^T W^-1 a).
  ClearanceGuardParams p;
  p.yaw_weight_m = 0.5;
  const Eigen::Vector3d u0(0.8, 0.3, -0.4);
  const GuardCondition g{Eigen::Vector3d(1.0, 0.5, 0.2), 0.1};
  const Eigen::Vector3d w_inv(1.0, 1.0, 4.0);
  const Eigen::Vector3d expected =
      u0 - w_inv.cwiseProduct(g.a) * (g.a.dot(u0) - g.c) / g.a.cwiseProduct(w_inv).dot(g.a);
  const Eigen::Vector3d u = guardCommand(p, u0, {g});
  EXPECT_NEAR((u - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.a.dot(u), g.c, 1e-12);
  // A larger yaw weight moves the change from the turn to the translation.
  p.yaw_weight_m = 2.0;
  const Eigen::Vector3d stiff = guardCommand(p, u0, {g});
  EXPECT_LT(std::abs(stiff.z() - u0.z()), std::abs(u.z() - u0.z()));
  EXPECT_NEAR(g.a.dot(stiff), g.c, 1e-12);
}

TEST(GuardCommand, TwoOrthogonalConditionsClipEachComponent) {
  const ClearanceGuardParams p;
  const Eigen::Vector3d u0(1.0, 1.0, 0.3);
  const std::vector<GuardCondition> box{{Eigen::Vector3d(1, 0, 0), 0.2}, {Eigen::Vector3d(0, 1, 0), -0.1}};
  const Eigen::Vector3d u = guardCommand(p, u0, box);
  EXPECT_NEAR(u.x(), 0.2, 1e-9);
  EXPECT_NEAR(u.y(), -0.1, 1e-9);
  EXPECT_NEAR(u.z(), 0.3, 1e-9);
}

TEST(GuardCommand, CoupledConditionsReachTheirCornerWithinTheSweeps) {
  // Two conditions at 60 deg: the optimum is their intersection, which cyclic projections approach
  // geometrically; the default sweeps get there to well under a micrometre per second.
  const ClearanceGuardParams p;
  const Eigen::Vector3d u0(1.0, 0.0, 0.0);
  const Eigen::Vector3d a1(1.0, 0.0, 0.0), a2(0.5, std::sqrt(0.75), 0.0);
  const Eigen::Vector3d u = guardCommand(p, u0, {{a1, 0.0}, {a2, -0.2}});
  EXPECT_NEAR(u.x(), 0.0, 1e-7);
  EXPECT_NEAR(u.y(), -0.2 / std::sqrt(0.75), 1e-7);
  EXPECT_NEAR(u.z(), 0.0, 1e-12);
}

TEST(GuardCommand, SaysWhetherItMetEveryCondition) {
  const ClearanceGuardParams p;
  bool met = false;
  guardCommand(p, {1.0, 0.0, 0.0}, {{Eigen::Vector3d(1, 0, 0), 0.2}}, &met);
  EXPECT_TRUE(met);
  // v_x <= -0.1 and v_x >= 0.1 cannot both hold (a person walking into the base's front with a wall
  // just behind it).
  guardCommand(p, {0.0, 0.0, 0.0}, {{Eigen::Vector3d(1, 0, 0), -0.1}, {Eigen::Vector3d(-1, 0, 0), -0.1}}, &met);
  EXPECT_FALSE(met);
  met = false;
  EXPECT_EQ(guardCommand(p, {0.1, 0.0, 0.0}, {}, &met), Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_TRUE(met);
}

TEST(GuardCondition, IsMinusTheFootprintsClearanceRate) {
  // a^T u = -d/dt d for a static box: moving the pose by u dt changes the clearance by -(a^T u) dt, the
  // turn included (the nearest point's lever arm). And c = v_max(d) for a static box.
  const ClearanceGuardParams p;
  Rng rng(7, "test/navigation/clearance_guard");
  const Eigen::Vector3d half(0.05, 0.05, 0.05);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2 X{rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-3.0, 3.0)};
    const Eigen::Vector3d box(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.35);
    const FootprintContact c = footprintContact(kGuardFootprint, X, box, half);
    if (c.overlap || c.distance_m < 0.02) continue;
    const Eigen::Vector2d n = (c.p_O_robot - c.p_O_box).head<2>() / c.distance_m;
    const Eigen::Vector2d b = c.p_O_robot.head<2>() - Eigen::Vector2d(X.x, X.y);
    const GuardCondition g = guardCondition(p, c.distance_m, n, b, Eigen::Vector2d::Zero());
    EXPECT_NEAR(g.c, allowedClosingSpeed(p, c.distance_m), 1e-12);
    const Eigen::Vector3d u(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const double dt = 1e-6;
    const Pose2 moved{X.x + u.x() * dt, X.y + u.y() * dt, X.yaw + u.z() * dt};
    const double rate = (footprintContact(kGuardFootprint, moved, box, half).distance_m - c.distance_m) / dt;
    EXPECT_NEAR(g.a.dot(u), -rate, 1e-4) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(GuardCondition, TheAllowedClosingSpeedStopsTheBaseWithinTheClearance) {
  // v t + v^2 / (2 a) = d - margin at v = v_max(d); t = 0.25 s, a = 0.5 m/s^2 by default.
  ClearanceGuardParams p;
  for (const double d : {0.01, 0.1, 0.3, 1.3}) {
    const double v = allowedClosingSpeed(p, d);
    EXPECT_NEAR(v * 0.25 + v * v / 1.0, d, 1e-12) << d;
  }
  EXPECT_NEAR(allowedClosingSpeed(p, 1.3), 1.0, 0.03);  // within_m's default: the top speed
  EXPECT_EQ(allowedClosingSpeed(p, 0.0), 0.0);
  p.margin_m = 0.1;
  EXPECT_EQ(allowedClosingSpeed(p, 0.1), 0.0);
  EXPECT_NEAR(allowedClosingSpeed(p, 0.05), -0.2, 1e-12);  // below the margin: back away, (d - m) / t
}

TEST(GuardCondition, AnObstacleMovingAwayAllowsAFasterApproach) {
  // Base at rest, box 0.2 m ahead (n = -x from box to footprint): the closing speed allowed is
  // v_max(0.2), plus the box's own speed away from the base.
  const ClearanceGuardParams p;
  const Eigen::Vector2d n(-1.0, 0.0), b(0.465, 0.0);
  const double v_max = allowedClosingSpeed(p, 0.2);
  const GuardCondition still = guardCondition(p, 0.2, n, b, Eigen::Vector2d::Zero());
  const GuardCondition away = guardCondition(p, 0.2, n, b, Eigen::Vector2d(0.5, 0.0));
  EXPECT_NEAR(still.c, v_max, 1e-12);
  EXPECT_NEAR(away.c, v_max + 0.5, 1e-12);
  const Eigen::Vector3d u = guardCommand(p, {1.0, 0.0, 0.0}, {still});
  EXPECT_NEAR(u.x(), v_max, 1e-12);
  EXPECT_NEAR(u.z(), 0.0, 1e-12);  // the nearest point on the axis: no lever arm
}

TEST(ClearanceGuardParams, DefaultsAndBadValuesNameTheField) {
  ClearanceGuardParams p;
  EXPECT_FALSE(p.enabled);
  EXPECT_NO_THROW(p.validate());
  auto message = [](const ClearanceGuardParams& bad) {
    try {
      bad.validate();
    } catch (const ParamError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ClearanceGuardParams bad = p;
  bad.reaction_s = 0.0;
  EXPECT_EQ(message(bad), "reaction_s: expected a number in (0, 10], got 0");
  bad = p;
  bad.brake_mps2 = 0.0;
  EXPECT_EQ(message(bad), "brake_mps2: expected a number in (0, 100], got 0");
  bad = p;
  bad.yaw_weight_m = -1.0;
  EXPECT_EQ(message(bad), "yaw_weight_m: expected a number in (0, 100], got -1");
  bad = p;
  bad.max_sweeps = 0;
  EXPECT_EQ(message(bad), "max_sweeps: expected an integer in [1, 100000], got 0");
}

}  // namespace
}  // namespace leash::navigation
