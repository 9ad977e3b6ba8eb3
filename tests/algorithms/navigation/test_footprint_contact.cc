// Footprint-to-box closest points (navigation/footprint_contact.h) against FCL's distances
// (sim::CollisionWorld) and by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/rng.h"
#include "leash/navigation/footprint_contact.h"
#include "leash/sim/collision.h"
#include "leash/sim/world.h"

namespace leash::navigation {
namespace {

const FootprintInfo kAnymal{0.93, 0.53, 0.7};

TEST(FootprintContact, ByHand) {
  // A 0.2 m cube 1 m ahead of the nose (the nose at x = 0.465).
  FootprintContact c = footprintContact(kAnymal, Pose2{}, {1.565, 0.0, 0.3}, Eigen::Vector3d::Constant(0.1));
  EXPECT_FALSE(c.overlap);
  EXPECT_NEAR(c.distance_m, 1.0, 1e-12);
  EXPECT_NEAR(c.p_O_robot.x(), 0.465, 1e-12);
  EXPECT_NEAR(c.p_O_box.x(), 1.465, 1e-12);
  EXPECT_NEAR(c.p_O_robot.z(), 0.3, 1e-12);
  // Turned by 90 deg the same cube faces the side: 1.565 - 0.265 - 0.1.
  c = footprintContact(kAnymal, Pose2{0, 0, kPi / 2}, {1.565, 0.0, 0.3}, Eigen::Vector3d::Constant(0.1));
  EXPECT_NEAR(c.distance_m, 1.2, 1e-12);
  // Above the footprint: the vertical gap only.
  c = footprintContact(kAnymal, Pose2{}, {0.1, 0.0, 1.0}, Eigen::Vector3d::Constant(0.1));
  EXPECT_FALSE(c.overlap);
  EXPECT_NEAR(c.distance_m, 0.2, 1e-12);
  EXPECT_NEAR(c.p_O_robot.z(), 0.7, 1e-12);
  EXPECT_NEAR(c.p_O_box.z(), 0.9, 1e-12);
  EXPECT_NEAR(c.p_O_robot.x(), c.p_O_box.x(), 1e-12);
  // Inside: overlap, the centres.
  c = footprintContact(kAnymal, Pose2{1, 2, 0.3}, {1.2, 2.0, 0.3}, Eigen::Vector3d::Constant(0.05));
  EXPECT_TRUE(c.overlap);
  EXPECT_EQ(c.distance_m, 0.0);
  EXPECT_NEAR(c.p_O_robot.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.p_O_box.x(), 1.2, 1e-12);
  // Crossing like a plus sign: no corner of either inside the other, still an overlap.
  c = footprintContact(kAnymal, Pose2{}, {0.0, 0.0, 0.3}, Eigen::Vector3d(0.1, 2.0, 0.1));
  EXPECT_TRUE(c.overlap);
  // A point robot.
  c = footprintContact(FootprintInfo{}, Pose2{0, 0, 0.7}, {3.0, 4.0, 0.0}, Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.distance_m, 5.0, 1e-12);
}

TEST(FootprintContact, AgreesWithFcl) {
  Rng rng(7, "test/navigation/footprint_contact");
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3d half(rng.uniform(0.01, 0.6), rng.uniform(0.01, 0.6), rng.uniform(0.01, 0.6));
    const Eigen::Vector3d centre(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-0.3, 1.5));
    if (centre.z() - half.z() < -0.5) continue;
    sim::SceneGeometryParams g;
    g.ground = false;
    sim::BoxParams b = sim::BoxParams::standing(1, sim::SemanticClass::kObstacle, centre.x(), centre.y(), 2 * half.x(),
                                                2 * half.y(), 2 * half.z());
    b.z_min_m = centre.z() - half.z();
    g.boxes.push_back(b);
    const sim::World world(g);
    sim::CollisionWorld fcl(world, kAnymal);
    const Pose2 X_OR{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-kPi, kPi)};
    const sim::Clearance truth = fcl.query(X_OR);
    const FootprintContact c = footprintContact(kAnymal, X_OR, centre, half);
    SCOPED_TRACE(trial);
    if (truth.collision_static) {
      EXPECT_TRUE(c.overlap || c.distance_m < 1e-9);
      ++overlapping;
      continue;
    }
    ++separated;
    EXPECT_FALSE(c.overlap);
    EXPECT_NEAR(c.distance_m, truth.static_m, 1e-9);
    EXPECT_NEAR((c.p_O_robot - c.p_O_box).norm(), c.distance_m, 1e-12);
    // The points lie on their boxes.
    const Eigen::Vector2d rel = c.p_O_robot.head<2>() - Eigen::Vector2d(X_OR.x, X_OR.y);
    const double x = std::cos(X_OR.yaw) * rel.x() + std::sin(X_OR.yaw) * rel.y();
    const double y = -std::sin(X_OR.yaw) * rel.x() + std::cos(X_OR.yaw) * rel.y();
    EXPECT_LE(std::abs(x), 0.465 + 1e-12);
    EXPECT_LE(std::abs(y), 0.265 + 1e-12);
    EXPECT_GE(c.p_O_robot.z(), -1e-12);
    EXPECT_LE(c.p_O_robot.z(), 0.7 + 1e-12);
    EXPECT_LE(((c.p_O_box - centre).cwiseAbs() - half).maxCoeff(), 1e-12);
  }
  EXPECT_GT(separated, 150);
  EXPECT_GT(overlapping, 20);
}

}  // namespace
}  // namespace leash::navigation
