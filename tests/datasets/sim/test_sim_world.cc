// Tests of the simulated world, the ray caster, the LiDAR and the depth cameras against analytic
// geometry (fixed seeds, exact hit sets, noise statistics, exact error messages).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/pose.h"
#include "leash/core/rng.h"
#include "leash/experiments/params_io.h"
#include "leash/sim/depth_camera.h"
#include "leash/sim/lidar.h"
#include "leash/sim/ray_caster.h"
#include "leash/sim/world.h"

#include "../../../datasets/sim/src/gaussian_fill.h"

namespace leash::sim {
namespace {

constexpr std::uint64_t kSeed = 20240917;

BoxParams box(int id, double x, double y, double sx, double sy, double sz, double yaw_deg = 0.0,
              SemanticClass cls = SemanticClass::kWall) {
  return BoxParams::standing(id, cls, x, y, sx, sy, sz, yaw_deg);
}

CylinderParams cylinder(int id, double x, double y, double r, double h, SemanticClass cls = SemanticClass::kFurniture) {
  return CylinderParams::standing(id, cls, x, y, r, h);
}

Body person(int id, double x, double y, BodyShape shape = BodyShape::kCapsule, double r = 0.25, double h = 1.75) {
  return Body::standing(id, x, y, shape, r, h);
}

LidarParams exactLidar() {
  LidarParams p;
  p.range_noise_std_m = 0.0;
  return p;
}

template <class F>
std::string paramErrorOf(F&& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

template <class F>
std::string invalidArgumentOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------- poses

TEST(Pose, RollPitchYawConventionAndInverse) {
  const Pose3 X = Pose3::fromXyzRpy(1, 2, 3, 0, deg2rad(30), 0);
  const Eigen::Vector3d x_axis = X.rotate(Eigen::Vector3d::UnitX());
  EXPECT_NEAR(x_axis.z(), -0.5, 1e-12);  // positive pitch looks down
  const Pose3 Y = Pose3::fromXyzRpy(-0.3, 0.2, 0.1, 0.4, -0.2, 2.5);
  const Pose3 I = (X * Y) * (X * Y).inverse();
  EXPECT_LT((I.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(I.p.norm(), 1e-12);
  const Eigen::Vector3d p_B(0.7, -1.1, 0.4);
  EXPECT_LT(((X * Y) * p_B - X * (Y * p_B)).norm(), 1e-12);
  const Pose3 Z = Pose3::fromXyzRpy(0, 0, 0, 0, 0, deg2rad(90));
  EXPECT_LT((Z.rotate(Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Pose, Pose2ComposesLikePose3) {
  const Pose2 a{1.0, -2.0, 0.7}, b{0.3, 0.4, -2.9};
  const Pose2 ab = a * b;
  const Pose3 ab3 = a.toPose3() * b.toPose3();
  EXPECT_NEAR(ab.x, ab3.p.x(), 1e-12);
  EXPECT_NEAR(ab.y, ab3.p.y(), 1e-12);
  EXPECT_NEAR(std::cos(ab.yaw), ab3.R(0, 0), 1e-12);
  const Pose2 e = a * a.inverse();
  EXPECT_NEAR(e.x, 0, 1e-12);
  EXPECT_NEAR(e.y, 0, 1e-12);
  EXPECT_NEAR(e.yaw, 0, 1e-12);
  const Eigen::Vector2d p = a * Eigen::Vector2d(1, 0);
  EXPECT_NEAR(p.x(), 1 + std::cos(0.7), 1e-12);
}

// ---------------------------------------------------------------- ray caster primitives

TEST(RayCaster, GroundPlane) {
  World world(SceneGeometryParams{});
  RayCaster caster(world);
  const double el = deg2rad(-20);
  Ray ray{{3, 4, 1.5}, {std::cos(el), 0, std::sin(el)}};
  const RayHit h = caster.castRay(ray, 100);
  EXPECT_EQ(h.id, kGroundId);
  EXPECT_EQ(h.semantic_class, SemanticClass::kGround);
  EXPECT_NEAR(h.range_m, 1.5 / std::sin(deg2rad(20)), 1e-12);
  ray.direction_W = Eigen::Vector3d(0, 1, 0);
  EXPECT_FALSE(caster.castRay(ray, 100).hit());
  EXPECT_TRUE(std::isinf(caster.castRay(ray, 100).range_m));
}

TEST(RayCaster, YawedBoxFacesAndCorners) {
  SceneGeometryParams g;
  g.ground = false;
  g.boxes.push_back(box(7, 5, 0, 2, 1, 2, 30, SemanticClass::kObstacle));
  World world(g);
  RayCaster caster(world);
  // Along the box's own x axis from its centre outwards: the face at half size 1 m.
  const double yaw = deg2rad(30);
  const Eigen::Vector3d c(5, 0, 1), ax(std::cos(yaw), std::sin(yaw), 0);
  RayHit h = caster.castRay(Ray{c + 4.0 * ax, -ax}, 100);
  EXPECT_EQ(h.id, 7);
  EXPECT_EQ(h.semantic_class, SemanticClass::kObstacle);
  EXPECT_NEAR(h.range_m, 3.0, 1e-12);
  // From above onto the top face (z = 2).
  h = caster.castRay(Ray{{5.2, 0.1, 10}, {0, 0, -1}}, 100);
  EXPECT_NEAR(h.range_m, 8.0, 1e-12);
  // Just outside the yawed footprint: a point 1.01 m along the box's y axis misses.
  const Eigen::Vector3d ay(-std::sin(yaw), std::cos(yaw), 0);
  h = caster.castRay(Ray{c + 0.51 * ay + Eigen::Vector3d(0, 0, 5), {0, 0, -1}}, 100);
  EXPECT_FALSE(h.hit());
  h = caster.castRay(Ray{c + 0.49 * ay + Eigen::Vector3d(0, 0, 5), {0, 0, -1}}, 100);
  EXPECT_NEAR(h.range_m, 4.0, 1e-12);
}

TEST(RayCaster, CylinderSideAndCaps) {
  SceneGeometryParams g;
  g.ground = false;
  CylinderParams c = cylinder(3, 2, 1, 0.5, 1.0);
  c.z_min_m = 0.5;  // spans z in [0.5, 1.5]
  g.cylinders.push_back(c);
  World world(g);
  RayCaster caster(world);
  // Side, horizontal, offset 0.3 from the axis: chord entry at 2 - sqrt(0.25 - 0.09) = 1.6 m from x = 0.
  RayHit h = caster.castRay(Ray{{0, 1.3, 1.0}, {1, 0, 0}}, 100);
  EXPECT_EQ(h.id, 3);
  EXPECT_NEAR(h.range_m, 2.0 - std::sqrt(0.25 - 0.09), 1e-12);
  // Top cap from above, bottom cap from below.
  EXPECT_NEAR(caster.castRay(Ray{{2.1, 1.1, 4}, {0, 0, -1}}, 100).range_m, 2.5, 1e-12);
  EXPECT_NEAR(caster.castRay(Ray{{2.1, 1.1, -1}, {0, 0, 1}}, 100).range_m, 1.5, 1e-12);
  // Above the top: misses.
  EXPECT_FALSE(caster.castRay(Ray{{0, 1, 1.6}, {1, 0, 0}}, 100).hit());
  // Slanted through the top cap: enters the cap at z = 1.5.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, -1).normalized();
  h = caster.castRay(Ray{{1.0, 1.0, 2.5}, d}, 100);  // reaches z = 1.5 at x = 2 (inside the disk)
  EXPECT_NEAR(h.range_m, std::sqrt(2.0), 1e-12);
}

TEST(RayCaster, CapsuleAndCylinderBodies) {
  SceneGeometryParams g;
  g.ground = false;
  World world(g);
  world.addBody(person(11, 3, 0));
  const int cyl = world.addBody(person(12, 0, 3, BodyShape::kCylinder, 0.2, 1.8));
  RayCaster caster(world);
  // Capsule side at mid height.
  RayHit h = caster.castRay(Ray{{0, 0, 1.0}, {1, 0, 0}}, 100);
  EXPECT_EQ(h.id, 11);
  EXPECT_EQ(h.semantic_class, SemanticClass::kPerson);
  EXPECT_NEAR(h.range_m, 2.75, 1e-12);
  // Capsule top: hemisphere of radius 0.25 centred at z = 1.5, from straight above at 0.1 off axis.
  h = caster.castRay(Ray{{3.1, 0, 5}, {0, 0, -1}}, 100);
  EXPECT_NEAR(h.range_m, 5 - (1.5 + std::sqrt(0.0625 - 0.01)), 1e-12);
  // Near the capsule's "shoulder" a cylinder would be hit but the capsule is not.
  EXPECT_FALSE(caster.castRay(Ray{{0, 0.24, 1.74}, {1, 0, 0}}, 100).hit());
  // Cylinder body: flat top at 1.8.
  EXPECT_NEAR(caster.castRay(Ray{{0.15, 3, 3}, {0, 0, -1}}, 100).range_m, 1.2, 1e-12);
  // Moving a body moves its hits (the dynamic BVH is rebuilt per call).
  world.setBodyPosition(cyl, {0, 5});
  EXPECT_NEAR(caster.castRay(Ray{{0, 0, 1}, {0, 1, 0}}, 100).range_m, 4.8, 1e-12);
}

TEST(RayCaster, MaxRangeIsInclusive) {
  SceneGeometryParams g;
  g.ground = false;
  g.boxes.push_back(box(1, 10.5, 0, 1, 4, 4));
  World world(g);
  RayCaster caster(world);
  const Ray ray{{0, 0, 1}, {1, 0, 0}};
  EXPECT_NEAR(caster.castRay(ray, 10.0).range_m, 10.0, 1e-12);
  EXPECT_FALSE(caster.castRay(ray, 9.999).hit());
}

// The BVH must give exactly what testing every object gives: compare with one single-object world per
// object on random rays through a cluttered random scene.
TEST(RayCaster, BvhMatchesBruteForce) {
  Rng rng(kSeed, "test/scene");
  SceneGeometryParams g;
  int id = 1;
  for (int i = 0; i < 40; ++i) {
    g.boxes.push_back(box(id++, rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(0.05, 2),
                          rng.uniform(0.05, 2), rng.uniform(0.3, 3), rng.uniform(-180, 180)));
    g.cylinders.push_back(cylinder(id++, rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(0.01, 0.5),
                                   rng.uniform(0.3, 2)));
  }
  World world(g);
  std::vector<Body> bodies;
  for (int i = 0; i < 12; ++i) {
    bodies.push_back(person(id++, rng.uniform(-10, 10), rng.uniform(-10, 10),
                            i % 2 ? BodyShape::kCapsule : BodyShape::kCylinder));
    world.addBody(bodies.back());
  }
  RayCaster caster(world);
  EXPECT_GT(caster.staticNodeCount(), 1u);

  std::vector<std::unique_ptr<World>> singles;
  for (const BoxParams& b : g.boxes) {
    SceneGeometryParams s;
    s.ground = false;
    s.boxes.push_back(b);
    singles.push_back(std::make_unique<World>(s));
  }
  for (const CylinderParams& c : g.cylinders) {
    SceneGeometryParams s;
    s.ground = false;
    s.cylinders.push_back(c);
    singles.push_back(std::make_unique<World>(s));
  }
  for (const Body& b : bodies) {
    SceneGeometryParams s;
    s.ground = false;
    singles.push_back(std::make_unique<World>(s));
    singles.back()->addBody(b);
  }
  std::vector<std::unique_ptr<RayCaster>> single_casters;
  for (const auto& w : singles) single_casters.push_back(std::make_unique<RayCaster>(*w));

  std::vector<Ray> rays(3000);
  for (Ray& r : rays) {
    r.origin_W = Eigen::Vector3d(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(0.05, 3));
    Eigen::Vector3d d(rng.normal(), rng.normal(), 0.3 * rng.normal());
    r.direction_W = d.normalized();
  }
  std::vector<RayHit> hits(rays.size());
  caster.cast(rays.data(), rays.size(), 50.0, hits.data());
  int object_hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    int best_id = kNoHitId;
    if (rays[i].direction_W.z() < 0) {
      best = -rays[i].origin_W.z() / rays[i].direction_W.z();
      best_id = kGroundId;
      if (best > 50.0) best = std::numeric_limits<double>::infinity(), best_id = kNoHitId;
    }
    for (auto& sc : single_casters) {
      const RayHit h = sc->castRay(rays[i], 50.0);
      if (h.hit() && h.range_m < best) best = h.range_m, best_id = h.id;
    }
    EXPECT_EQ(hits[i].id, best_id) << "ray " << i;
    if (best_id != kNoHitId) {
      EXPECT_NEAR(hits[i].range_m, best, 1e-9) << "ray " << i;
    }
    object_hits += best_id > 0;
  }
  EXPECT_GT(object_hits, 300);  // the comparison exercised the objects, not only the ground
}

// castFrom (large batches use per-origin azimuth bins) must agree with the BVH path ray by ray,
// also for origins inside an object's footprint (under a table) and with people close by.
TEST(RayCaster, BinnedBatchMatchesSingleRays) {
  Rng rng(kSeed, "test/binned");
  SceneGeometryParams g;
  int id = 1;
  for (int i = 0; i < 30; ++i) {
    g.boxes.push_back(box(id++, rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(0.05, 3), rng.uniform(0.05, 3),
                          rng.uniform(0.3, 3), rng.uniform(-180, 180)));
    g.boxes.back().z_min_m = i % 3 == 0 ? 0.75 + 0.01 * i : 0.0;  // table tops (distinct heights: no tied faces)
    g.cylinders.push_back(cylinder(id++, rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(0.01, 0.4),
                                   rng.uniform(0.3, 2)));
  }
  World world(g);
  for (int i = 0; i < 10; ++i) world.addBody(person(id++, rng.uniform(-6, 6), rng.uniform(-6, 6)));
  RayCaster caster(world);
  int object_hits = 0, trials_run = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d o(rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(0.05, 0.7));
    // A sensor inside an object sees its exit faces, where coincident faces make the id a tie: skip.
    bool inside = false;
    for (const Box& b : world.boxes()) {
      const Eigen::Vector3d q = o - b.center_W;
      const double lx = b.cos_yaw * q.x() + b.sin_yaw * q.y(), ly = -b.sin_yaw * q.x() + b.cos_yaw * q.y();
      inside |= std::abs(lx) <= b.half_size.x() && std::abs(ly) <= b.half_size.y() && std::abs(q.z()) <= b.half_size.z();
    }
    for (const Cylinder& c : world.cylinders())
      inside |= (o.head<2>() - c.p_W).norm() <= c.radius_m && o.z() <= c.z_max_m;
    for (const Body& b : world.bodies()) inside |= (o.head<2>() - b.p_W).norm() <= b.radius_m;
    if (inside) continue;
    ++trials_run;
    std::vector<Eigen::Vector3d> dirs(2000);
    for (auto& d : dirs) d = Eigen::Vector3d(rng.normal(), rng.normal(), 0.4 * rng.normal()).normalized();
    dirs[0] = Eigen::Vector3d(0, 0, 1);   // vertical rays have no azimuth bin
    dirs[1] = Eigen::Vector3d(1, 0, 0);   // axis-aligned rays hit bin boundaries
    dirs[2] = Eigen::Vector3d(0, -1, 0);
    // A detector-like grid, row by row over a few degrees of azimuth: each row crosses bins and each bin
    // holds more rays than one group.
    const double az0 = rng.uniform(-kPi, kPi);
    for (int row = 0; row < 150; ++row)
      for (int col = 0; col < 12; ++col) {
        const double az = az0 + 0.0012 * col, el = -0.5 + 0.006 * row;
        dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      }
    std::vector<RayHit> hits(dirs.size());
    caster.castFrom(o, dirs.data(), dirs.size(), 30.0, hits.data());
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const RayHit single = caster.castRay(Ray{o, dirs[i]}, 30.0);
      ASSERT_EQ(hits[i].id, single.id) << "trial " << trial << " ray " << i << " ranges " << hits[i].range_m << " "
                                       << single.range_m << " o " << o.transpose() << " d " << dirs[i].transpose();
      if (single.hit()) {
        ASSERT_EQ(hits[i].range_m, single.range_m);
      }
      object_hits += single.id > 0;
    }
  }
  EXPECT_GT(trials_run, 20);
  EXPECT_GT(object_hits, 10000);
}

// castPinhole must give castFrom's hits bit for bit (same id, class and range bits), whatever the camera
// pose and intrinsics: objects beside, behind, straddling the camera plane, right in front of the lens,
// around the camera, and straight-down rays (which both send to the BVH).
TEST(RayCaster, PinholeMatchesCastFromBitForBit) {
  Rng rng(kSeed, "test/pinhole");
  SceneGeometryParams g;
  int id = 1;
  for (int i = 0; i < 20; ++i) {
    g.boxes.push_back(box(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.05, 3), rng.uniform(0.05, 3),
                          rng.uniform(0.3, 3), i % 2 == 0 ? 0.0 : rng.uniform(-180, 180)));
    g.boxes.back().z_min_m = i % 4 == 1 ? 0.7 + 0.01 * i : 0.0;  // floating table tops
    g.cylinders.push_back(cylinder(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.01, 0.4),
                                   rng.uniform(0.3, 2)));
  }
  // Walls around the scene: long boxes that reach behind every camera.
  g.boxes.push_back(box(id++, 0, 6.1, 12.4, 0.2, 2.5));
  g.boxes.push_back(box(id++, 0, -6.1, 12.4, 0.2, 2.5));
  g.boxes.push_back(box(id++, 6.1, 0, 0.2, 12.4, 2.5));
  g.boxes.push_back(box(id++, -6.1, 0, 0.2, 12.4, 2.5));
  World world(g);
  for (int i = 0; i < 10; ++i)
    world.addBody(person(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), i % 3 == 0 ? BodyShape::kCylinder : BodyShape::kCapsule));
  RayCaster caster(world);
  int object_hits = 0, near_objects = 0, vertical_rays = 0;
  for (int trial = 0; trial < 120; ++trial) {
    CameraIntrinsics K;
    K.width = static_cast<int>(rng.uniformInt(12, 72));
    K.height = static_cast<int>(rng.uniformInt(10, 56));
    K.fx = rng.uniform(8, 80);
    K.fy = trial % 5 == 0 ? K.fx : rng.uniform(8, 80);
    K.cx = (K.width - 1) / 2.0 + rng.uniform(-8, 8);
    K.cy = (K.height - 1) / 2.0 + rng.uniform(-8, 8);
    Eigen::Vector3d o(rng.uniform(-5.5, 5.5), rng.uniform(-5.5, 5.5), rng.uniform(0.05, 2.8));
    if (trial % 6 == 3) {  // a lens 1 cm to 5 cm off a body's side, at its mid height
      const Body& b = world.bodies()[static_cast<std::size_t>(trial % world.bodies().size())];
      const double a = rng.uniform(-kPi, kPi), gap = rng.uniform(0.01, 0.05);
      o = Eigen::Vector3d(b.p_W.x() + (b.radius_m + gap) * std::cos(a), b.p_W.y() + (b.radius_m + gap) * std::sin(a),
                          0.5 * b.height_m);
      ++near_objects;
    }
    const double yaw = rng.uniform(-kPi, kPi), roll = trial % 4 == 0 ? rng.uniform(-0.5, 0.5) : 0.0;
    const double pitch = trial % 10 == 7 ? (trial % 20 == 7 ? kPi / 2 : -kPi / 2) : rng.uniform(-1.2, 1.2);
    // Camera body frame K (x forward, y left, z up; positive pitch looks down) to the optical frame C.
    Pose3 X_KC;
    X_KC.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Pose3 X_WC = Pose3::fromXyzRpy(o.x(), o.y(), o.z(), roll, pitch, yaw) * X_KC;
    if (trial % 10 == 7) {  // the optical axis exactly along -z or +z: centre pixels cast straight down/up
      K.cx = std::clamp(std::floor(K.cx), 0.0, K.width - 1.0);
      K.cy = std::clamp(std::floor(K.cy), 0.0, K.height - 1.0);
      X_WC.R.col(2) = Eigen::Vector3d(0, 0, pitch > 0 ? -1.0 : 1.0);
      X_WC.R.col(0) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
      const Eigen::Vector3d z = X_WC.R.col(2), x = X_WC.R.col(0);
      X_WC.R.col(1) = Eigen::Vector3d(z.y() * x.z() - z.z() * x.y(), z.z() * x.x() - z.x() * x.z(),
                                      z.x() * x.y() - z.y() * x.x());  // z cross x
    }
    const PinholeRays rays(K);
    const std::size_t n = rays.size();
    ASSERT_EQ(n, static_cast<std::size_t>(K.width * K.height));
    std::vector<Eigen::Vector3d> dirs_W(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d ray = K.pixelRay(static_cast<double>(i % static_cast<std::size_t>(K.width)),
                                             static_cast<double>(i / static_cast<std::size_t>(K.width)));
      const Eigen::Vector3d d_C(rays.x()[i], rays.y()[i], rays.z()[i]);
      ASSERT_EQ(d_C, ray / ray.norm());
      dirs_W[i].noalias() = X_WC.R * d_C;
      vertical_rays += dirs_W[i].x() * dirs_W[i].x() + dirs_W[i].y() * dirs_W[i].y() < 1e-12;
    }
    const double max_range = trial % 3 == 0 ? 4.0 : 30.0;
    std::vector<RayHit> pinhole(n), binned(n);
    std::vector<double> range_m(n, -1.0);
    std::vector<std::int32_t> ids(n, -7);
    caster.castPinhole(X_WC, rays, max_range, pinhole.data());
    caster.castPinhole(X_WC, rays, max_range, range_m.data(), ids.data());
    caster.castFrom(X_WC.p, dirs_W.data(), n, max_range, binned.data());
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(pinhole[i].id, binned[i].id) << "trial " << trial << " pixel " << i;
      ASSERT_EQ(pinhole[i].semantic_class, binned[i].semantic_class) << "trial " << trial << " pixel " << i;
      ASSERT_EQ(std::memcmp(&pinhole[i].range_m, &binned[i].range_m, sizeof(double)), 0)
          << "trial " << trial << " pixel " << i << ": " << pinhole[i].range_m << " vs " << binned[i].range_m;
      // The range-and-id overload (what DepthCamera uses): the same id and range bits.
      ASSERT_EQ(ids[i], binned[i].id) << "trial " << trial << " pixel " << i;
      ASSERT_EQ(std::memcmp(&range_m[i], &binned[i].range_m, sizeof(double)), 0)
          << "trial " << trial << " pixel " << i << ": " << range_m[i] << " vs " << binned[i].range_m;
      object_hits += pinhole[i].id > 0;
    }
  }
  EXPECT_GT(object_hits, 30000);
  EXPECT_GT(near_objects, 10);
  EXPECT_GT(vertical_rays, 5);
}

// castRings must give castFrom's hits bit for bit for any LiDAR pattern and mount: level and tilted
// sensors, rings up to the spin axis (+-90 deg), sensors beside, under and inside objects.
TEST(RayCaster, RingsMatchCastFromBitForBit) {
  Rng rng(kSeed, "test/rings");
  SceneGeometryParams g;
  int id = 1;
  for (int i = 0; i < 20; ++i) {
    g.boxes.push_back(box(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.05, 3), rng.uniform(0.05, 3),
                          rng.uniform(0.3, 3), i % 2 == 0 ? 0.0 : rng.uniform(-180, 180)));
    g.boxes.back().z_min_m = i % 4 == 1 ? 0.7 + 0.01 * i : 0.0;  // floating table tops
    g.cylinders.push_back(cylinder(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.01, 0.4),
                                   rng.uniform(0.3, 2)));
  }
  g.boxes.push_back(box(id++, 0, 6.1, 12.4, 0.2, 2.5));
  g.boxes.push_back(box(id++, 0, -6.1, 12.4, 0.2, 2.5));
  g.boxes.push_back(box(id++, 6.1, 0, 0.2, 12.4, 2.5));
  g.boxes.push_back(box(id++, -6.1, 0, 0.2, 12.4, 2.5));
  World world(g);
  for (int i = 0; i < 10; ++i)
    world.addBody(person(id++, rng.uniform(-5, 5), rng.uniform(-5, 5), i % 3 == 0 ? BodyShape::kCylinder : BodyShape::kCapsule));
  RayCaster caster(world);
  int object_hits = 0, vertical_rays = 0;
  for (int trial = 0; trial < 60; ++trial) {
    LidarDescription m;
    m.num_rings = static_cast<int>(rng.uniformInt(1, 24));
    m.min_elevation_deg = trial % 5 == 2 ? -90.0 : rng.uniform(-60, 10);
    m.max_elevation_deg = trial % 5 == 3 ? 90.0 : rng.uniform(std::max(m.min_elevation_deg, -10.0), 60);
    if (m.num_rings == 1) m.max_elevation_deg = m.min_elevation_deg;
    m.azimuth_step_deg = 360.0 / static_cast<double>(rng.uniformInt(20, 900));
    Eigen::Vector3d o(rng.uniform(-5.5, 5.5), rng.uniform(-5.5, 5.5), rng.uniform(0.05, 2.8));
    if (trial % 6 == 1) {  // 1 cm to 5 cm off a body's side
      const Body& b = world.bodies()[static_cast<std::size_t>(trial % world.bodies().size())];
      const double a = rng.uniform(-kPi, kPi), gap = rng.uniform(0.01, 0.05);
      o = Eigen::Vector3d(b.p_W.x() + (b.radius_m + gap) * std::cos(a), b.p_W.y() + (b.radius_m + gap) * std::sin(a),
                          rng.uniform(0.1, 1.6));
    }
    const bool level = trial % 3 != 0;
    const Pose3 X_WL = Pose3::fromXyzRpy(o.x(), o.y(), o.z(), level ? 0.0 : rng.uniform(-0.6, 0.6),
                                         level ? 0.0 : rng.uniform(-0.6, 0.6), rng.uniform(-kPi, kPi));
    const LidarRays rays(m);
    const int rings = m.num_rings, steps = m.azimuthSteps();
    ASSERT_EQ(rays.steps(), steps);
    const std::size_t n = static_cast<std::size_t>(rings) * static_cast<std::size_t>(steps);
    std::vector<Eigen::Vector3d> dirs_W(n);
    for (int a = 0; a < steps; ++a)
      for (int r = 0; r < rings; ++r) {
        const double az = m.azimuthRad(a), el = m.ringElevationRad(r);
        const std::size_t i = static_cast<std::size_t>(a * rings + r);
        const Eigen::Vector3d d_L(rays.x(a, r), rays.y(a, r), rays.z(r));
        ASSERT_EQ(d_L, Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)));
        dirs_W[i].noalias() = X_WL.R * d_L;
        vertical_rays += dirs_W[i].x() * dirs_W[i].x() + dirs_W[i].y() * dirs_W[i].y() < 1e-12;
      }
    const double max_range = trial % 4 == 0 ? 3.0 : 100.0;
    std::vector<RayHit> ringed(n), binned(n);
    caster.castRings(X_WL, rays, max_range, ringed.data());
    caster.castFrom(X_WL.p, dirs_W.data(), n, max_range, binned.data());
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(ringed[i].id, binned[i].id) << "trial " << trial << " firing " << i;
      ASSERT_EQ(ringed[i].semantic_class, binned[i].semantic_class) << "trial " << trial << " firing " << i;
      ASSERT_EQ(std::memcmp(&ringed[i].range_m, &binned[i].range_m, sizeof(double)), 0)
          << "trial " << trial << " firing " << i << ": " << ringed[i].range_m << " vs " << binned[i].range_m;
      object_hits += ringed[i].id > 0;
    }
  }
  EXPECT_GT(object_hits, 30000);
  EXPECT_GT(vertical_rays, 5);
}

// ---------------------------------------------------------------- LiDAR

TEST(Lidar, Vlp16Pattern) {
  const Lidar lidar(exactLidar(), kSeed);
  const LidarDescription& m = lidar.description();
  EXPECT_EQ(m.azimuthSteps(), 1800);
  EXPECT_NEAR(rad2deg(m.ringElevationRad(0)), -15, 1e-12);
  EXPECT_NEAR(rad2deg(m.ringElevationRad(1)), -13, 1e-12);
  EXPECT_NEAR(rad2deg(m.ringElevationRad(15)), 15, 1e-12);
  EXPECT_NEAR(rad2deg(m.azimuthRad(1)), 0.2, 1e-12);
  World world(SceneGeometryParams{});
  RayCaster caster(world);
  Lidar l(exactLidar(), kSeed);
  LidarScan scan;
  l.scan(caster, Pose3::identity(), 123, scan);
  EXPECT_EQ(scan.points.size(), 28800u);
  EXPECT_EQ(scan.t_ns, 123);
  EXPECT_EQ(scan.num_rings, 16);
  EXPECT_EQ(scan.azimuth_steps, 1800);
}

// Open ground: ring r with elevation el < 0 hits the ground at range h / sin(-el) from the mount
// height h, at every azimuth; rings at el >= 0 see nothing.
TEST(Lidar, GroundRangesPerRing) {
  World world(SceneGeometryParams{});
  RayCaster caster(world);
  LidarParams p = exactLidar();
  p.mount.z_m = 0.55;
  Lidar lidar(p, kSeed);
  LidarScan scan;
  const Pose3 X_WR = Pose2{4.0, -3.0, 1.1}.toPose3();
  lidar.scan(caster, X_WR, 0, scan);
  for (const LidarPoint& pt : scan.points) {
    const double el = deg2rad(-15.0 + 2.0 * pt.ring);
    if (el < 0) {
      ASSERT_TRUE(pt.valid) << "ring " << pt.ring;
      EXPECT_EQ(pt.hit_id, kGroundId);
      EXPECT_NEAR(pt.range_m, 0.55 / std::sin(-el), 1e-5);
      EXPECT_NEAR(pt.z, -0.55, 1e-5);  // the point lies on the ground, in frame L
    } else {
      EXPECT_FALSE(pt.valid);
      EXPECT_EQ(pt.hit_id, kNoHitId);
      EXPECT_EQ(pt.range_m, 0.0f);
    }
  }
}

// A wall (box face) at x = 5 in front of the sensor: range = 5 / (cos el cos az) where the ray meets
// the face inside its extent and before the ground.
TEST(Lidar, BoxFaceRanges) {
  SceneGeometryParams g;
  g.ground = false;
  g.boxes.push_back(box(5, 5.1, 0, 0.2, 6, 3));  // face at x = 5, y in [-3, 3], z in [0, 3]
  World world(g);
  RayCaster caster(world);
  Lidar lidar(exactLidar(), kSeed);  // at z = 0.6
  LidarScan scan;
  lidar.scan(caster, Pose3::identity(), 0, scan);
  int checked = 0;
  for (const LidarPoint& pt : scan.points) {
    const double el = lidar.description().ringElevationRad(pt.ring), az = pt.azimuth_rad;
    const double t = std::cos(az) > 0 ? 5.0 / (std::cos(el) * std::cos(az)) : -1;
    const double y = t * std::cos(el) * std::sin(az), z = 0.6 + t * std::sin(el);
    const bool must_hit = t > 0 && std::abs(y) < 3 - 1e-6 && z > 1e-6 && z < 3 - 1e-6;
    const bool must_miss = t < 0 || std::abs(y) > 3 + 1e-3 || z < -1e-3 || z > 3 + 1e-3;
    if (must_hit) {
      ASSERT_TRUE(pt.valid);
      EXPECT_EQ(pt.hit_id, 5);
      EXPECT_NEAR(pt.range_m, t, 1e-5);
      EXPECT_NEAR(pt.x, 5.0, 1e-5);
      ++checked;
    } else if (must_miss && pt.valid) {
      // Rays past the face's edges may still hit the box's sides; they must lie on the box.
      EXPECT_GE(pt.x, 5.0 - 1e-4);
      EXPECT_LE(pt.x, 5.2 + 1e-4);
    }
  }
  EXPECT_GT(checked, 1000);
}

// A pillar of radius 0.5 m at 4 m: horizontal chord s = d cos D - sqrt(r^2 - d^2 sin^2 D), range s / cos el.
TEST(Lidar, CylinderRanges) {
  SceneGeometryParams g;
  g.ground = false;
  g.cylinders.push_back(cylinder(9, 4 * std::cos(0.3), 4 * std::sin(0.3), 0.5, 5.0, SemanticClass::kObstacle));
  World world(g);
  RayCaster caster(world);
  Lidar lidar(exactLidar(), kSeed);
  LidarScan scan;
  lidar.scan(caster, Pose3::identity(), 0, scan);
  int hits = 0;
  for (const LidarPoint& pt : scan.points) {
    const double el = lidar.description().ringElevationRad(pt.ring);
    const double off = 4.0 * std::sin(pt.azimuth_rad - 0.3);
    const double along = 4.0 * std::cos(pt.azimuth_rad - 0.3);
    if (along > 0 && std::abs(off) < 0.5 - 1e-6) {
      const double s = along - std::sqrt(0.25 - off * off);
      const double z = 0.6 + s * std::tan(el);
      if (z > 1e-6 && z < 5 - 1e-6) {
        ASSERT_TRUE(pt.valid);
        EXPECT_EQ(pt.hit_id, 9);
        EXPECT_NEAR(pt.range_m, s / std::cos(el), 1e-5);
        ++hits;
        continue;
      }
    }
    if (along > 0 && std::abs(off) > 0.5 + 1e-6) {
      EXPECT_FALSE(pt.valid);
    }
  }
  EXPECT_GT(hits, 16 * 50);
}

// A 2 cm chair leg (r = 1 cm, 0.45 m tall) at 3 m: compute in the test which (ring, azimuth) firings
// must hit it (horizontal offset below r, hit height inside [0, 0.45], ground not reached first)
// and check that exactly those, and no other firings, report its id.
TEST(Lidar, ThinChairLegIsHitByExactlyTheGeometricFirings) {
  const double r = 0.01, leg_h = 0.45, dist = 3.0, mount_h = 0.6;
  for (double leg_az_deg : {0.1, 37.05, -123.37}) {
    const double leg_az = deg2rad(leg_az_deg);
    const Pose3 X_WR = Pose2{1.5, -0.5, 0.4}.toPose3();  // robot anywhere; the leg placed relative to L
    LidarParams p = exactLidar();
    p.mount.z_m = mount_h;
    const Eigen::Vector3d p_W = X_WR * (p.mount.toPose3() * Eigen::Vector3d(dist * std::cos(leg_az),
                                                                              dist * std::sin(leg_az), 0.0));
    SceneGeometryParams g;
    g.cylinders.push_back(cylinder(42, p_W.x(), p_W.y(), r, leg_h));
    World world(g);
    RayCaster caster(world);
    Lidar lidar(p, kSeed);
    LidarScan scan;
    lidar.scan(caster, X_WR, 0, scan);

    std::set<std::pair<int, int>> expected, got;
    double closest_margin = 1.0;
    for (int a = 0; a < scan.azimuth_steps; ++a) {
      const double delta = lidar.description().azimuthRad(a) - leg_az;
      const double off = dist * std::sin(delta), along = dist * std::cos(delta);
      closest_margin = std::min(closest_margin, std::abs(std::abs(off) - r));
      if (along <= 0 || std::abs(off) >= r) continue;
      const double s = along - std::sqrt(r * r - off * off);  // horizontal distance to the leg surface
      for (int ring = 0; ring < 16; ++ring) {
        const double el = lidar.description().ringElevationRad(ring);
        const double z = mount_h + s * std::tan(el);
        if (z >= 0.0 && z <= leg_h) expected.insert({ring, a});
      }
    }
    for (int a = 0; a < scan.azimuth_steps; ++a)
      for (int ring = 0; ring < 16; ++ring) {
        const LidarPoint& pt = scan.points[static_cast<std::size_t>(a * 16 + ring)];
        if (pt.hit_id == 42) got.insert({ring, a});
      }
    ASSERT_GT(closest_margin, 1e-6) << "a firing grazes the leg; the expected set would be ambiguous";
    // Rings -11..-3 deg reach the leg before the ground and below its top; 1 or 2 azimuth columns.
    EXPECT_GE(expected.size(), 5u);
    EXPECT_LE(expected.size(), 10u);
    EXPECT_EQ(got, expected) << "leg at " << leg_az_deg << " deg";
  }
}

TEST(Lidar, PersonOccludesWall) {
  SceneGeometryParams g;
  g.boxes.push_back(box(2, 6.1, 0, 0.2, 20, 3));  // wall face at x = 6
  World world(g);
  world.addBody(person(100, 2.0, 0.0));
  RayCaster caster(world);
  Lidar lidar(exactLidar(), kSeed);
  LidarScan scan;
  lidar.scan(caster, Pose3::identity(), 0, scan);
  const int ring = 7;  // -1 deg: horizontal-ish, meets the capsule side
  const double el = deg2rad(-1.0);
  int person_hits = 0, wall_hits = 0;
  for (int a = 0; a < scan.azimuth_steps; ++a) {
    const LidarPoint& pt = scan.points[static_cast<std::size_t>(a * 16 + ring)];
    const double az = pt.azimuth_rad;
    const double off = 2.0 * std::sin(az), along = 2.0 * std::cos(az);
    if (along > 0 && std::abs(off) < 0.25 - 1e-6) {
      const double s = along - std::sqrt(0.0625 - off * off);
      EXPECT_EQ(pt.hit_id, 100);
      EXPECT_NEAR(pt.range_m, s / std::cos(el), 1e-5);
      ++person_hits;
    } else if (std::cos(az) > 0 && std::abs(off) > 0.25 + 1e-6 && std::abs(6.0 * std::tan(az)) < 9.0) {
      EXPECT_EQ(pt.hit_id, 2);
      EXPECT_NEAR(pt.range_m, 6.0 / (std::cos(el) * std::cos(az)), 1e-5);
      ++wall_hits;
    }
  }
  // The person (0.5 m wide at 2 m) blocks 2 asin(0.125) = 14.4 deg = 71-72 firings of the ring.
  EXPECT_GE(person_hits, 71);
  EXPECT_LE(person_hits, 73);
  EXPECT_GT(wall_hits, 300);
}

TEST(Lidar, MaxAndMinRange) {
  SceneGeometryParams g;
  g.ground = false;
  g.boxes.push_back(box(1, 99.6, 0, 1, 2, 3));    // face at x = 99.1, on the +x axis
  g.boxes.push_back(box(2, -100.6, 0, 1, 2, 3));  // face at x = -100.1, behind
  g.boxes.push_back(box(3, 0, 0.3, 0.2, 0.2, 3));  // 0.2 m beside the sensor: closer than min range
  World world(g);
  RayCaster caster(world);
  Lidar lidar(exactLidar(), kSeed);
  LidarScan scan;
  lidar.scan(caster, Pose3::identity(), 0, scan);
  const int ring = 8;  // +1 deg
  const auto at = [&](int a) { return scan.points[static_cast<std::size_t>(a * 16 + ring)]; };
  EXPECT_TRUE(at(0).valid);
  EXPECT_NEAR(at(0).range_m, 99.1 / std::cos(deg2rad(1.0)), 1e-4);
  EXPECT_FALSE(at(900).valid);  // azimuth 180 deg: 100.1 m > 100 m
  EXPECT_EQ(at(900).hit_id, kNoHitId);
  EXPECT_FALSE(at(450).valid);  // azimuth 90 deg: the box at 0.2 m is inside min_range_m = 0.4
}

TEST(Lidar, NoiseStatisticsAndDeterminism) {
  World world(SceneGeometryParams{});
  RayCaster caster(world);
  LidarParams p;  // 3 cm noise
  Lidar lidar(p, kSeed);
  LidarScan scan;
  lidar.scan(caster, Pose3::identity(), 0, scan);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const LidarPoint& pt : scan.points) {
    if (!pt.valid) continue;
    const double el = lidar.description().ringElevationRad(pt.ring);
    const double e = pt.range_m - 0.6 / std::sin(-el);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_EQ(n, 8 * 1800);
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4 * 0.03 / std::sqrt(n));
  EXPECT_NEAR(std, 0.03, 0.03 * 4 / std::sqrt(2.0 * n));
  // Same seed: the same scan; another seed: a different one.
  Lidar same(p, kSeed), other(p, kSeed + 1);
  LidarScan s2, s3;
  same.scan(caster, Pose3::identity(), 0, s2);
  other.scan(caster, Pose3::identity(), 0, s3);
  int equal = 0, differ = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    equal += scan.points[i].range_m == s2.points[i].range_m;
    differ += scan.points[i].valid && scan.points[i].range_m != s3.points[i].range_m;
  }
  EXPECT_EQ(equal, static_cast<int>(scan.points.size()));
  EXPECT_GT(differ, n - 10);
}

// ---------------------------------------------------------------- depth cameras

DepthCameraParams levelCamera(double height_m) {
  DepthCameraParams p;
  p.mount = PoseParams{};
  p.mount.z_m = height_m;
  p.depth_noise_per_m = 0.0;
  return p;
}

// A level camera at height h sees the ground in row v (below the principal point) at depth h fy / (v - cy).
TEST(DepthCamera, GroundDepthPerRow) {
  World world(SceneGeometryParams{});
  RayCaster caster(world);
  DepthCameraParams p = levelCamera(0.5);
  p.max_range_m = 10.0;
  DepthCamera cam(p, kSeed);
  DepthImage img;
  std::vector<std::int32_t> ids;
  cam.render(caster, Pose2{1, 1, 0.3}.toPose3(), 7, img, &ids);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 120);
  EXPECT_EQ(img.t_ns, 7);
  const CameraIntrinsics& K = p.intrinsics;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const float d = img.depth_m[static_cast<std::size_t>(v * K.width + u)];
      const double z = v > K.cy ? 0.5 * K.fy / (v - K.cy) : -1.0;
      if (z > 0 && z <= 10.0 - 1e-6) {
        EXPECT_NEAR(d, z, 2e-6 * z) << u << "," << v;
        EXPECT_EQ(ids[static_cast<std::size_t>(v * K.width + u)], kGroundId);
      } else if (z < 0 || z > 10.0 + 1e-6) {
        EXPECT_EQ(d, 0.0f) << u << "," << v;  // sky and beyond max range: invalid = 0
        EXPECT_EQ(ids[static_cast<std::size_t>(v * K.width + u)], kNoHitId);
      }
    }
}

// A wall perpendicular to the optical axis has the same depth in every pixel (depth is z, not range).
TEST(DepthCamera, FrontoParallelWallAndMaxRange) {
  for (double d : {2.5, 5.999, 6.001}) {
    SceneGeometryParams g;
    g.ground = false;
    g.boxes.push_back(box(4, d + 0.1, 0, 0.2, 30, 30));
    g.boxes.back().z_min_m = -15;  // fills the whole field of view
    World world(g);
    RayCaster caster(world);
    DepthCamera cam(levelCamera(1.0), kSeed);
    DepthImage img;
    cam.render(caster, Pose3::identity(), 0, img);
    for (float z : img.depth_m) {
      if (d < 6.0)
        ASSERT_NEAR(z, d, 1e-5);
      else
        ASSERT_EQ(z, 0.0f);
    }
  }
}

// A pillar: per-pixel depth from the circle-ray quadratic, computed here independently.
TEST(DepthCamera, CylinderDepths) {
  SceneGeometryParams g;
  g.ground = false;
  g.cylinders.push_back(cylinder(6, 3.0, 0.4, 0.6, 4.0, SemanticClass::kObstacle));
  World world(g);
  RayCaster caster(world);
  DepthCamera cam(levelCamera(1.0), kSeed);
  DepthImage img;
  cam.render(caster, Pose3::identity(), 0, img);
  const CameraIntrinsics& K = cam.params().intrinsics;
  int hits = 0;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      // Optical frame: x right, y down, z forward -> world: x = z_C, y = -x_C, z = 1 - y_C.
      const Eigen::Vector3d c = K.pixelRay(u, v);
      const double dx = c.z(), dy = -c.x(), dz = -c.y();
      const double a = dx * dx + dy * dy, b = -2 * (3.0 * dx + 0.4 * dy), cc = 9.0 + 0.16 - 0.36;
      const double disc = b * b - 4 * a * cc;
      const float got = img.depth_m[static_cast<std::size_t>(v * K.width + u)];
      if (disc > 1e-9) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);  // in units of the z = 1 pixel ray: t = depth
        const double z_world = 1.0 + t * dz;
        if (z_world > 1e-6 && z_world < 4.0 - 1e-6) {
          EXPECT_NEAR(got, t, 1e-5 * t);
          ++hits;
        }
      } else if (disc < -1e-9) {
        EXPECT_EQ(got, 0.0f);
      }
    }
  EXPECT_GT(hits, 1000);
}

TEST(DepthCamera, PersonOccludesWall) {
  SceneGeometryParams g;
  g.ground = false;
  g.boxes.push_back(box(4, 5.1, 0, 0.2, 30, 30));
  World world(g);
  world.addBody(person(50, 2.0, 0.0, BodyShape::kCylinder, 0.3, 1.8));
  RayCaster caster(world);
  DepthCamera cam(levelCamera(1.0), kSeed);
  DepthImage img;
  std::vector<std::int32_t> ids;
  cam.render(caster, Pose3::identity(), 0, img, &ids);
  const CameraIntrinsics& K = cam.params().intrinsics;
  // The row just below the axis is nearly horizontal: a pixel sees the person if its ray passes the
  // person's axis (2 m ahead) closer than the radius, else the wall at depth 5 m.
  const int v = 60;
  int person_pixels = 0;
  for (int u = 0; u < K.width; ++u) {
    const Eigen::Vector3d c = K.pixelRay(u, v);
    const double miss_distance = 2.0 * std::abs(c.x()) / std::sqrt(1.0 + c.x() * c.x());
    const std::size_t i = static_cast<std::size_t>(v * K.width + u);
    if (miss_distance < 0.3 - 1e-3) {
      EXPECT_EQ(ids[i], 50) << u;
      const double n = std::sqrt(1.0 + c.x() * c.x());  // length of the pixel ray (c.y ~ 0.006 ignored)
      EXPECT_NEAR(img.depth_m[i], (2.0 / n - std::sqrt(0.09 - miss_distance * miss_distance)) / n, 1e-3) << u;
      ++person_pixels;
    } else if (miss_distance > 0.3 + 1e-3) {
      EXPECT_EQ(ids[i], 4) << u;
      EXPECT_NEAR(img.depth_m[i], 5.0, 1e-5);
    }
  }
  EXPECT_GT(person_pixels, 20);
}

TEST(DepthCamera, NoiseGrowsWithDepthSquared) {
  for (double d : {1.5, 4.0}) {
    SceneGeometryParams g;
    g.ground = false;
    g.boxes.push_back(box(4, d + 0.1, 0, 0.2, 30, 30));
    g.boxes.back().z_min_m = -15;  // fills the whole field of view
    World world(g);
    RayCaster caster(world);
    DepthCameraParams p = levelCamera(1.0);
    p.depth_noise_per_m = 0.0014;
    DepthCamera cam(p, kSeed);
    DepthImage img;
    cam.render(caster, Pose3::identity(), 0, img);
    double sum = 0, sum2 = 0;
    for (float z : img.depth_m) {
      sum += z - d;
      sum2 += (z - d) * (z - d);
    }
    const double n = static_cast<double>(img.depth_m.size());
    const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
    const double sigma = 0.0014 * d * d;
    EXPECT_LT(std::abs(mean), 4 * sigma / std::sqrt(n));
    EXPECT_NEAR(std, sigma, sigma * (4 / std::sqrt(2 * n) + 1e-4));  // + float rounding of the output
  }
}

// The four default cameras in a square room each see their own wall, at the depth the mount predicts.
TEST(DepthCamera, FourCameraRigSeesFourWalls) {
  const double D = 3.0;  // inner faces at +-3 m
  SceneGeometryParams g;
  g.boxes.push_back(box(1, D + 0.1, 0, 0.2, 8, 3));   // front
  g.boxes.push_back(box(2, 0, D + 0.1, 8, 0.2, 3));   // left
  g.boxes.push_back(box(3, 0, -D - 0.1, 8, 0.2, 3));  // right
  g.boxes.push_back(box(4, -D - 0.1, 0, 0.2, 8, 3));  // back
  World world(g);
  RayCaster caster(world);
  DepthCameraRigParams rig;
  for (CameraPlacement pl : {CameraPlacement::kFront, CameraPlacement::kLeft, CameraPlacement::kRight,
                             CameraPlacement::kBack})
    rig.at(pl).depth_noise_per_m = 0.0;
  std::vector<DepthCamera> cams = makeDepthCameraRig(rig, kSeed);
  ASSERT_EQ(cams.size(), 4u);
  const Eigen::Vector3d normals[4] = {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {-1, 0, 0}};
  for (int k = 0; k < 4; ++k) {
    DepthImage img;
    std::vector<std::int32_t> ids;
    cams[static_cast<std::size_t>(k)].render(caster, Pose3::identity(), 0, img, &ids);
    const Pose3& X_RC = cams[static_cast<std::size_t>(k)].X_RC();
    const CameraIntrinsics& K = cams[static_cast<std::size_t>(k)].params().intrinsics;
    const int u = 80, v = 50;  // a pixel slightly above the axis: the wall, not the ground
    const Eigen::Vector3d d_R = X_RC.rotate(K.pixelRay(u, v));
    const double t = (D - normals[k].dot(X_RC.p)) / normals[k].dot(d_R);  // depth (pixel ray has z_C = 1)
    const std::size_t i = static_cast<std::size_t>(v * K.width + u);
    EXPECT_EQ(ids[i], k + 1) << "camera " << k;
    EXPECT_NEAR(img.depth_m[i], t, 1e-5) << "camera " << k;
    // Pitched 10 deg down: the bottom row sees the ground.
    EXPECT_EQ(ids[static_cast<std::size_t>(119 * K.width + u)], kGroundId) << "camera " << k;
  }
}

// The rig's cameras share one set of pixel rays per intrinsics; each renders what a camera of its own
// (same seed and stream) renders, noise included, and a camera given rays of other intrinsics throws.
TEST(DepthCamera, RigCamerasShareRaysAndRenderAsStandaloneCameras) {
  SceneGeometryParams g;
  g.boxes.push_back(box(1, 4, 0, 0.2, 8, 3));
  g.boxes.push_back(box(2, 0, 4, 8, 0.2, 3));
  g.cylinders.push_back(cylinder(3, 1.5, -1.0, 0.2, 1.5));
  World world(g);
  world.addBody(person(10, -2.0, 0.5));
  RayCaster caster(world);
  DepthCameraRigParams rig;
  rig.back.intrinsics.width = 64;  // a camera of other intrinsics gets rays of its own
  rig.back.intrinsics.cx = 31.5;
  std::vector<DepthCamera> cams = makeDepthCameraRig(rig, kSeed);
  const Pose3 X_WR = Pose2{0.2, -0.1, 0.3}.toPose3();
  const char* names[4] = {"front", "left", "right", "back"};
  for (std::size_t k = 0; k < 4; ++k) {
    DepthCamera alone(cams[k].params(), kSeed, std::string("sensors/depth/") + names[k]);
    DepthImage a, b;
    std::vector<std::int32_t> ids_a, ids_b;
    cams[k].render(caster, X_WR, 0, a, &ids_a);
    alone.render(caster, X_WR, 0, b, &ids_b);
    ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
    EXPECT_EQ(std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)), 0) << names[k];
    EXPECT_EQ(ids_a, ids_b) << names[k];
  }
  const DepthCameraParams front = rig.front;
  EXPECT_EQ(invalidArgumentOf([&] {
              DepthCamera(front, kSeed, "x", std::make_shared<const PinholeRays>(rig.back.intrinsics));
            }),
            "DepthCamera: the shared pixel rays must be PinholeRays of the camera's intrinsics");
  EXPECT_EQ(invalidArgumentOf([&] { DepthCamera(front, kSeed, "x", nullptr); }),
            "DepthCamera: the shared pixel rays must be PinholeRays of the camera's intrinsics");
}

// render's pixels, bit for bit, from castFrom's hit along each pixel ray: true depth z = range * z_C of
// the unit ray; valid iff something is hit and min_range_m <= z <= max_range_m; a valid pixel is
// float(max(z + k z^2 n, 0)) with n the pixel's standard normal of the camera's stream (ziggurat, one per
// pixel, row-major), an invalid one 0 with id kNoHitId. A strong k makes some noisy depths negative; bodies
// right in front of the lens give depths below min_range_m, the open side no hit, walls beyond max range.
TEST(DepthCamera, RenderFollowsThePixelContractBitForBit) {
  Rng rng(kSeed, "test/depth_contract");
  SceneGeometryParams g;
  int id = 1;
  for (int i = 0; i < 12; ++i) {
    g.boxes.push_back(box(id++, rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(0.05, 2), rng.uniform(0.05, 2),
                          rng.uniform(0.3, 2.5), rng.uniform(-180, 180)));
    g.cylinders.push_back(cylinder(id++, rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(0.02, 0.4),
                                   rng.uniform(0.3, 2)));
  }
  g.boxes.push_back(box(id++, 0, 9.1, 18.4, 0.2, 2.5));  // walls on three sides only
  g.boxes.push_back(box(id++, 9.1, 0, 0.2, 18.4, 2.5));
  g.boxes.push_back(box(id++, -9.1, 0, 0.2, 18.4, 2.5));
  World world(g);
  for (int i = 0; i < 8; ++i)
    world.addBody(person(id++, rng.uniform(-7, 7), rng.uniform(-7, 7), i % 3 == 0 ? BodyShape::kCylinder : BodyShape::kCapsule));
  world.addBody(person(id++, 0.55, 0.0));  // 0.1 m in front of a lens at the origin looking along +x
  RayCaster caster(world);
  int valid = 0, clamped = 0, too_close = 0, no_hit = 0, too_far = 0;
  for (int trial = 0; trial < 24; ++trial) {
    DepthCameraParams p;
    p.mount = PoseParams{};
    p.mount.z_m = rng.uniform(0.3, 1.5);
    p.mount.pitch_deg = rng.uniform(-20, 30);
    p.depth_noise_per_m = trial % 4 == 0 ? 0.0 : rng.uniform(0.05, 0.6);
    p.min_range_m = rng.uniform(0.0, 0.5);
    p.max_range_m = rng.uniform(2.0, 12.0);
    if (trial % 3 == 1) {  // small images take castPinhole's per-ray path
      p.intrinsics.width = 16;
      p.intrinsics.height = 12;
      p.intrinsics.fx = p.intrinsics.fy = 14.0;
      p.intrinsics.cx = 7.5;
      p.intrinsics.cy = 5.5;
    }
    const std::string stream = "sensors/depth/" + std::to_string(trial);
    DepthCamera cam(p, kSeed, stream);
    const Pose3 X_WR = trial == 0 ? Pose3::identity()
                                  : Pose2{rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-kPi, kPi)}.toPose3();
    DepthImage img;
    std::vector<std::int32_t> ids;
    Rng noise(kSeed, stream);
    for (int frame = 0; frame < 2; ++frame) {  // the second frame draws the stream's next normals
      cam.render(caster, X_WR, frame, img, &ids);
      const PinholeRays rays(p.intrinsics);
      const std::size_t n = rays.size();
      ASSERT_EQ(img.depth_m.size(), n);
      ASSERT_EQ(ids.size(), n);
      const Pose3 X_WC = X_WR * cam.X_RC();
      std::vector<Eigen::Vector3d> dirs_W(n);
      for (std::size_t i = 0; i < n; ++i)
        dirs_W[i].noalias() = X_WC.R * Eigen::Vector3d(rays.x()[i], rays.y()[i], rays.z()[i]);
      std::vector<RayHit> hits(n);
      caster.castFrom(X_WC.p, dirs_W.data(), n, 1e3, hits.data());
      std::vector<double> normals(n, 0.0);
      const double k = p.depth_noise_per_m;
      if (k > 0.0) internal::fillStandardNormalZiggurat(noise, normals.data(), n);
      for (std::size_t i = 0; i < n; ++i) {
        const double z = hits[i].range_m * rays.z()[i];
        const bool ok = hits[i].id != kNoHitId && z >= p.min_range_m && z <= p.max_range_m;
        const double noisy = z + k * z * z * normals[i];
        const float want = ok ? static_cast<float>(noisy > 0.0 ? noisy : 0.0) : 0.0f;
        ASSERT_EQ(std::memcmp(&img.depth_m[i], &want, sizeof(float)), 0)
            << "trial " << trial << " frame " << frame << " pixel " << i << ": " << img.depth_m[i] << " vs " << want;
        ASSERT_EQ(ids[i], ok ? hits[i].id : kNoHitId) << "trial " << trial << " frame " << frame << " pixel " << i;
        valid += ok;
        clamped += ok && !(noisy > 0.0);
        too_close += hits[i].id != kNoHitId && z < p.min_range_m;
        no_hit += hits[i].id == kNoHitId;
        too_far += hits[i].id != kNoHitId && z > p.max_range_m;
      }
    }
  }
  EXPECT_GT(valid, 100000);
  EXPECT_GT(clamped, 10);
  EXPECT_GT(too_close, 10);
  EXPECT_GT(no_hit, 1000);
  EXPECT_GT(too_far, 1000);
}

// ---------------------------------------------------------------- parameters

// The scene geometry and the sensors read from YAML through their `visit` (the experiment layer's reader).
TEST(SimWorldParams, ReadFromYaml) {
  const YAML::Node doc = YAML::Load(R"(
geometry:
  ground: true
  boxes:
    - {id: 1, semantic_class: wall, x_m: 3.1, y_m: 0, size_x_m: 0.2, size_y_m: 6, size_z_m: 2.5}
    - {id: 2, semantic_class: furniture, x_m: -1, y_m: 2, size_x_m: 1.2, size_y_m: 0.8, size_z_m: 0.75, yaw_deg: 30}
  cylinders:
    - {id: 3, x_m: 2, y_m: 0.5, radius_m: 0.0125, height_m: 0.45}
lidar:
  range_noise_std_m: 0.0
  mount: {z_m: 0.55, yaw_deg: 90}
  model: {max_range_m: 50}
depth_cameras:
  front: {depth_noise_per_m: 0.002, intrinsics: {width: 320, height: 240, fx: 176, fy: 176, cx: 159.5, cy: 119.5}}
)");
  const experiments::Origins origins("scene.yaml");
  SceneGeometryParams g;
  experiments::readParams(doc["geometry"], "geometry", origins, g);
  ASSERT_EQ(g.boxes.size(), 2u);
  EXPECT_EQ(g.boxes[1].semantic_class, SemanticClass::kFurniture);
  EXPECT_EQ(g.boxes[1].yaw_deg, 30);
  ASSERT_EQ(g.cylinders.size(), 1u);
  EXPECT_EQ(g.cylinders[0].semantic_class, SemanticClass::kFurniture);  // the default
  LidarParams l;
  experiments::readParams(doc["lidar"], "lidar", origins, l);
  EXPECT_EQ(l.mount.z_m, 0.55);
  EXPECT_EQ(l.model.max_range_m, 50);
  EXPECT_EQ(l.model.num_rings, 16);
  DepthCameraRigParams rig;
  experiments::readParams(doc["depth_cameras"], "depth_cameras", origins, rig);
  EXPECT_EQ(rig.front.intrinsics.width, 320);
  EXPECT_EQ(rig.back.intrinsics.width, 160);
  EXPECT_EQ(rig.back.mount.yaw_deg, 180);  // untouched cameras keep their default mounts

  // The world built from it. The sensor is mounted looking left (yaw 90 deg) and the robot faces
  // world -y (yaw -90 deg), so the sensor's +x looks along world +x, at the wall face 3 m away.
  World world(g);
  RayCaster caster(world);
  Lidar lidar(l, kSeed);
  LidarScan scan;
  lidar.scan(caster, Pose2{0, 0, -kPi / 2}.toPose3(), 0, scan);
  const LidarPoint& ahead = scan.points[8];  // azimuth 0, ring 8 (+1 deg)
  EXPECT_EQ(ahead.hit_id, 1);
  EXPECT_NEAR(ahead.range_m, 3.0 / std::cos(deg2rad(1.0)), 1e-5);

  const YAML::Node bad = YAML::Load("boxes:\n  - {id: 1, semantic_class: human}\n");
  SceneGeometryParams b;
  try {
    experiments::readParams(bad, "geometry", origins, b);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "scene.yaml: geometry.boxes[0].semantic_class: expected one of "
              "none|ground|wall|obstacle|furniture|person, got 'human'");
  }
}


TEST(SimWorldParams, Errors) {
  LidarParams l;
  l.model.min_elevation_deg = 20;
  EXPECT_EQ(paramErrorOf([&] { Lidar x(l, 1); }), "model.min_elevation_deg: expected a number < max_elevation_deg (15), got 20");
  l = LidarParams{};
  l.model.min_range_m = 100;
  EXPECT_EQ(paramErrorOf([&] { Lidar x(l, 1); }), "model.min_range_m: expected a number < max_range_m (100), got 100");
  l = LidarParams{};
  l.model.azimuth_step_deg = 0.7;
  EXPECT_EQ(paramErrorOf([&] { Lidar x(l, 1); }),
            "model.azimuth_step_deg: expected a step that divides 360 deg into an integer number of firings, got 0.7");
  l = LidarParams{};
  l.range_noise_std_m = -0.01;
  EXPECT_EQ(paramErrorOf([&] { l.validate(); }), "range_noise_std_m: expected a number in [0, 10], got -0.01");
  l = LidarParams{};
  l.model.num_rings = 0;
  EXPECT_EQ(paramErrorOf([&] { l.validate(); }), "model.num_rings: expected an integer in [1, 256], got 0");

  DepthCameraParams d;
  d.min_range_m = 7;
  EXPECT_EQ(paramErrorOf([&] { DepthCamera c(d, 1); }), "min_range_m: expected a number < max_range_m (6), got 7");
  DepthCameraRigParams rig;
  rig.left.intrinsics.fx = 0;
  EXPECT_EQ(paramErrorOf([&] { makeDepthCameraRig(rig, 1); }), "left.intrinsics.fx: expected a number > 0, got 0");
  EXPECT_EQ(paramErrorOf([&] { rig.validate(); }), "left.intrinsics.fx: expected a number > 0, got 0");

  SceneGeometryParams g;
  g.boxes.push_back(box(3, 0, 0, 1, 1, 1));
  g.cylinders.push_back(cylinder(3, 1, 1, 0.1, 1));
  EXPECT_EQ(paramErrorOf([&] { World w(g); }),
            "cylinders[0].id: expected an id not used by another object, got 3 (also boxes[0])");
  g.cylinders[0].id = 4;
  g.cylinders[0].radius_m = 0;
  EXPECT_EQ(paramErrorOf([&] { World w(g); }), "cylinders[0].radius_m: expected a number > 0, got 0");
  g.cylinders[0].radius_m = 0.01;
  g.boxes[0].semantic_class = SemanticClass::kPerson;
  EXPECT_EQ(paramErrorOf([&] { World w(g); }),
            "boxes[0].semantic_class: expected a static class (wall|obstacle|furniture), got person");
  g.boxes[0].semantic_class = SemanticClass::kWall;
  g.boxes[0].size_y_m = -1;
  EXPECT_EQ(paramErrorOf([&] { World w(g); }), "boxes[0].size_y_m: expected a number > 0, got -1");
  g.boxes[0].size_y_m = 1;
  g.boxes[0].id = 0;
  EXPECT_EQ(paramErrorOf([&] { World w(g); }), "boxes[0].id: expected an integer >= 1, got 0");
  g.boxes[0].id = 3;

  World w(g);
  EXPECT_EQ(invalidArgumentOf([&] { w.addBody(person(3, 0, 0)); }), "World::addBody: body 3: id already used");
  EXPECT_EQ(invalidArgumentOf([&] { w.addBody(person(0, 0, 0)); }), "World::addBody: expected an id >= 1, got 0");
  EXPECT_EQ(invalidArgumentOf([&] { w.addBody(person(8, 0, 0, BodyShape::kCapsule, 0.3, 0.5)); }),
            "World::addBody: body 8: expected a capsule height_m >= 2 radius_m (0.6), got 0.5");
  EXPECT_EQ(invalidArgumentOf([&] { w.addBody(person(8, 0, 0, BodyShape::kCylinder, 0.0, 0.5)); }),
            "World::addBody: body 8: expected radius_m > 0, got 0");
  EXPECT_THROW(w.setBodyPosition(0, {1, 1}), std::out_of_range);
  EXPECT_EQ(w.classOf(3), SemanticClass::kWall);
  EXPECT_EQ(w.classOf(kGroundId), SemanticClass::kGround);
  EXPECT_EQ(w.classOf(99), SemanticClass::kNone);
}

}  // namespace
}  // namespace leash::sim
