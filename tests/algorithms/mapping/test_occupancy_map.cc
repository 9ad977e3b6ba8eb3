#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/rng.h"
#include "leash/mapping/occupancy_map.h"
#include "synthetic_scene.h"

namespace leash::mapping {
namespace {

using testing::cameraPose;
using testing::defaultCamera;
using testing::render;
using testing::Scene;
using testing::SceneBox;
using testing::SceneCylinder;


Eigen::Vector3d leafCentre(const OccupancyMap& map, const Eigen::Vector3i& i) {
  return (i.cast<double>().array() + 0.5) * map.params().resolution_m;
}

/// Distance from p to the nearest point of the cube (centre c, edge e).
double nearest(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double e) {
  return ((p - c).cwiseAbs().array() - 0.5 * e).max(0.0).matrix().norm();
}

bool cellContains(const ObstacleCell& cell, const Eigen::Vector3d& p) {
  return ((p - cell.center).cwiseAbs().array() <= 0.5 * cell.size_m + 1e-9).all();
}

/// A wall facing a camera at the origin that looks along +x, its front face at x = 3.05 m.
Scene wallScene() {
  Scene s;
  s.boxes.push_back({{3.05, -8, -8}, {3.3, 8, 8}});
  return s;
}

TEST(OccupancyMap, PlaneFreeInFrontOccupiedAtTheSurfaceUnknownBehind) {
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0}, 0.0);
  map.integrate(render(wallScene(), cam, X_MC), cam, X_MC);
  const double res = map.params().resolution_m, margin = map.params().surface_margin_m;
  // Along the optical axis: free up to the wall, occupied in the leaf of the surface, unknown behind.
  for (double x = 0.45; x < 2.9; x += res) EXPECT_LT(map.logOdds({x, 0.01, 0.01}), 0.0) << "x = " << x;
  EXPECT_NEAR(map.logOdds({3.07, 0.01, 0.01}), map.params().log_odds_hit, 1e-3);
  for (double x = 3.15; x < 6.0; x += res) EXPECT_EQ(map.logOdds({x, 0.01, 0.01}), 0.0) << "x = " << x;

  // Every leaf against the analytic geometry.
  const double half_fov_x = std::atan(79.5 / 88.0), half_fov_y = std::atan(59.5 / 88.0);
  int free = 0, occupied = 0;
  map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
    const Eigen::Vector3d c = leafCentre(map, i);
    const double x_lo = c.x() - 0.5 * res, x_hi = c.x() + 0.5 * res;
    if (l < 0) {
      ++free;
      EXPECT_LT(x_hi, 3.05 - margin) << "a free leaf reaches the wall: " << i.transpose();
    } else if (l > 0) {
      ++occupied;
      EXPECT_TRUE(x_lo <= 3.05 && x_hi >= 3.05) << "an occupied leaf off the surface: " << i.transpose();
    }
    // A leaf clear of the surface whose parent (its 2 x 2 x 2 leaves, 0.2 m) lies wholly in view must
    // be free (leaves in parents that reach out of the image are left to other images).
    const Eigen::Vector3d parent = ((i.cast<double>() / 2).array().floor() + 0.5) * 2 * res;
    const double h = res;  // the parent's half edge
    const bool in_view = std::atan2(std::abs(parent.y()) + h, parent.x() - h) < half_fov_x &&
                         std::atan2(std::abs(parent.z()) + h, parent.x() - h) < half_fov_y;
    if (in_view && parent.x() - h > 0.0 && x_hi < 3.05 - margin) {
      EXPECT_LT(l, 0.0) << "not freed: " << i.transpose();
    }
  });
  EXPECT_GT(free, 10000);
  EXPECT_GT(occupied, 500);
}

TEST(OccupancyMap, BoxInteriorIsNeverFreedAndItsVisibleFaceIsOccupied) {
  Scene scene = wallScene();
  const SceneBox box{{1.52, -0.37, -0.28}, {1.88, 0.23, 0.47}};
  scene.boxes.push_back(box);
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  for (const double y : {-0.3, 0.0, 0.3}) {
    const Pose3 X_MC = cameraPose({0, y, 0}, 0.0);
    map.integrate(render(scene, cam, X_MC), cam, X_MC);
  }
  const double res = map.params().resolution_m;
  map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
    const Eigen::Vector3d c = leafCentre(map, i);
    if (l < 0) { EXPECT_GT(scene.distance(c), 0.5 * res) << "free leaf in or on a solid: " << i.transpose(); }
    if (l > 0) { EXPECT_LT(scene.distance(c), std::sqrt(3.0) * res) << "occupied leaf off every surface"; }
  });
  // The front face x = 1.52: every leaf it passes through is occupied.
  for (double y = -0.35; y < box.max.y(); y += res)
    for (double z = -0.25; z < box.max.z(); z += res) EXPECT_TRUE(map.isOccupied({1.55, y, z})) << y << " " << z;
  // Behind the face, inside the box: never observed.
  EXPECT_EQ(map.logOdds({1.75, -0.1, 0.1}), 0.0);
}

TEST(OccupancyMap, RepeatedMissesSaturateAtTheLowerClamp) {
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0}, 0.0);
  const DepthImage image = render(wallScene(), cam, X_MC);
  for (int k = 0; k < 10; ++k) map.integrate(image, cam, X_MC);
  EXPECT_DOUBLE_EQ(map.logOdds({1.05, 0.01, 0.01}), map.params().log_odds_min);
  EXPECT_DOUBLE_EQ(map.logOdds({3.07, 0.01, 0.01}), map.params().log_odds_max);
  EXPECT_TRUE(map.summary(0, map.leafIndex({1.05, 0.01, 0.01})).saturated_free);
  EXPECT_TRUE(map.summary(2, map.leafIndex({1.05, 0.01, 0.01}) / 4).saturated_free);
}

TEST(OccupancyMap, InvalidAndOutOfRangePixelsTellNothing) {
  OccupancyMap map;
  CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0}, 0.0);
  DepthImage image = render(wallScene(), cam, X_MC);
  for (float& d : image.depth_m) d = 0.0f;
  map.integrate(image, cam, X_MC);
  EXPECT_EQ(map.blockCount(), 0u);
  image = render(wallScene(), cam, X_MC);
  cam.max_range_m = 2.0;  // the wall at 3.05 m is beyond the camera's range
  map.integrate(image, cam, X_MC);
  EXPECT_EQ(map.blockCount(), 0u);
}

TEST(OccupancyMap, ImageOfTheWrongSizeIsRejected) {
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  DepthImage image;
  image.width = 80;
  image.height = 60;
  image.depth_m.assign(80 * 60, 1.0f);
  try {
    map.integrate(image, cam, Pose3::identity());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OccupancyMap::integrate: depth image of 80 x 60 pixels, camera 'test' has 160 x 120");
  }
  image.width = 160;
  image.height = 120;
  try {
    map.integrate(image, cam, Pose3::identity());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OccupancyMap::integrate: depth image of 160 x 120 pixels holds 4800 values");
  }
}

TEST(OccupancyMap, PosesOutsideTheMapAreHandled) {
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  const DepthImage image = render(wallScene(), cam, cameraPose({0, 0, 0}, 0.0));
  // Returns beyond the map's extent (2^20 blocks of 1.6 m) are dropped, in bounded time.
  map.integrate(image, cam, cameraPose({1e9, -1e9, 1e9}, 0.3));
  map.integrate(image, cam, cameraPose({1.6777e6, 0, 0}, 0.0));
  EXPECT_LT(map.blockCount(), 100u);
  Pose3 nan_pose = cameraPose({0, 0, 0}, 0.0);
  nan_pose.p.x() = std::nan("");
  try {
    map.integrate(image, cam, nan_pose);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OccupancyMap::integrate: the camera pose X_MC is not finite");
  }
  CameraInfo bad = cam;
  bad.intrinsics.fx = 0.0;
  EXPECT_THROW(map.integrate(image, bad, cameraPose({0, 0, 0}, 0.0)), ParamError);
}

/// A furnished scene seen by a camera rig at random poses, with noise (fixed seed).
OccupancyMap randomMap(const MapParams& params, std::uint64_t seed, int poses) {
  Scene scene;
  scene.ground = true;
  scene.boxes.push_back({{4, -4, 0}, {4.2, 4, 2.5}});
  scene.boxes.push_back({{-4.2, -4, 0}, {-4, 4, 2.5}});
  scene.boxes.push_back({{-4, 4, 0}, {4, 4.2, 2.5}});
  scene.boxes.push_back({{1.0, 1.0, 0}, {1.6, 1.4, 0.8}});
  scene.boxes.push_back({{-2.0, -2.5, 0}, {-1.2, -1.9, 1.2}});
  for (const double dx : {-0.2, 0.2})
    for (const double dy : {-0.2, 0.2}) scene.cylinders.push_back({{-1.5 + dx, 1.5 + dy}, 0.0125, 0.0, 0.45});
  OccupancyMap map(params);
  const CameraInfo cam = defaultCamera();
  Rng rng(seed, "test/map/poses");
  for (int k = 0; k < poses; ++k) {
    const Eigen::Vector3d p(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5), 0.45);
    if (scene.inside(p)) continue;
    const double yaw = rng.uniform(-kPi, kPi);
    for (int c = 0; c < 4; ++c) {
      const Pose3 X_MC = cameraPose(p, yaw + c * kPi / 2, 0.17);
      map.integrate(render(scene, cam, X_MC, 0.0014, seed * 1000 + static_cast<std::uint64_t>(4 * k + c)), cam, X_MC);
    }
  }
  return map;
}

std::uint64_t packIndex(const Eigen::Vector3i& n) {
  const auto u = [](int a) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(a) + (1 << 20)); };
  return (u(n.x()) << 42) | (u(n.y()) << 21) | u(n.z());
}

Eigen::Vector3i unpackIndex(std::uint64_t k) {
  const auto s = [](std::uint64_t a) { return static_cast<int>(static_cast<std::int64_t>(a & ((1u << 21) - 1)) - (1 << 20)); };
  return {s(k >> 42), s(k >> 21), s(k)};
}

Eigen::Vector3i floorDiv(const Eigen::Vector3i& i, int h) {
  return {i.x() >> h, i.y() >> h, i.z() >> h};  // arithmetic shift = floor division
}

/// What the leaves below one node say.
struct Expected {
  bool any_occupied = false;
  bool any_obstacle = false;
  int saturated = 0;
};

void expectSummariesMatchLeaves(const OccupancyMap& map) {
  const MapParams& p = map.params();
  const int top = std::max(p.block_height, p.query_max_height);
  const double cut = p.ground_height_m + p.ground_clearance_m;
  std::vector<std::unordered_map<std::uint64_t, Expected>> expected(static_cast<std::size_t>(top) + 1);
  map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
    const bool occ = l > p.occupied_threshold_log_odds;
    const bool obs = occ && leafCentre(map, i).z() >= cut;
    const bool sat = l <= p.log_odds_min;
    for (int h = 0; h <= top; ++h) {
      Expected& e = expected[static_cast<std::size_t>(h)][packIndex(floorDiv(i, h))];
      e.any_occupied |= occ;
      e.any_obstacle |= obs;
      e.saturated += sat;
    }
  });
  int checked = 0;
  for (int h = 0; h <= top; ++h)
    for (const auto& [k, s] : expected[static_cast<std::size_t>(h)]) {
      const Eigen::Vector3i n = unpackIndex(k);
      const NodeSummary got = map.summary(h, n);
      // Leaves of unallocated blocks are unknown, so a node is saturated only if all 8^h leaves are.
      const bool sat = s.saturated == (1 << (3 * h));
      ASSERT_EQ(got.any_occupied, s.any_occupied) << "height " << h << " node " << n.transpose();
      ASSERT_EQ(got.any_obstacle, s.any_obstacle) << "height " << h << " node " << n.transpose();
      ASSERT_EQ(got.saturated_free, sat) << "height " << h << " node " << n.transpose();
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  // A node far from everything is unobserved.
  const NodeSummary none = map.summary(top, {1000, 1000, 1000});
  EXPECT_FALSE(none.any_occupied || none.any_obstacle || none.saturated_free);
}

TEST(OccupancyMap, SummariesAgreeWithTheLeavesAtEveryHeight) {
  expectSummariesMatchLeaves(randomMap(MapParams{}, 3, 12));
  MapParams small_blocks;
  small_blocks.block_height = 2;
  small_blocks.query_max_height = 5;
  expectSummariesMatchLeaves(randomMap(small_blocks, 4, 12));
  MapParams fine;
  fine.resolution_m = 0.05;
  fine.block_height = 5;
  fine.query_max_height = 3;
  expectSummariesMatchLeaves(randomMap(fine, 5, 2));
}

TEST(OccupancyMap, SummaryRejectsHeightsOutsideTheTree) {
  const OccupancyMap map;
  EXPECT_THROW(map.summary(-1, {0, 0, 0}), std::out_of_range);
  try {
    map.summary(7, {0, 0, 0});
    FAIL() << "no throw";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "OccupancyMap::summary: height 7 outside [0, 6]");
  }
}

void expectQueryCoversEveryObstacleLeaf(const OccupancyMap& map, const Eigen::Vector3d& p) {
  const MapParams& params = map.params();
  const std::vector<ObstacleCell> cells = map.obstacleCells(p);
  ASSERT_FALSE(cells.empty());
  // Each returned cell obeys the R(h) rule and holds an obstacle.
  for (const ObstacleCell& c : cells) {
    const int h = static_cast<int>(std::lround(std::log2(c.size_m / params.resolution_m)));
    ASSERT_LE(h, params.query_max_height);
    if (h > 0) { EXPECT_GT((c.center - p).norm(), map.radiusForHeight(h)); }
    if (h < params.query_max_height) {
      // Its parent was examined, so the parent's centre is within R(h + 1).
      const Eigen::Vector3d parent =
          ((c.center / (2 * c.size_m)).array().floor() + 0.5) * (2 * c.size_m);
      EXPECT_LE((parent - p).norm(), map.radiusForHeight(h + 1));
    }
    EXPECT_LE(nearest(p, c.center, c.size_m), params.query_radius_m);
    const Eigen::Vector3i index = ((c.center / c.size_m).array() - 0.5).round().cast<int>();
    EXPECT_TRUE(map.summary(h, index).any_obstacle);
  }
  // Every obstacle leaf within the radius lies in exactly one returned cell.
  const double cut = params.ground_height_m + params.ground_clearance_m;
  int leaves = 0;
  map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
    const Eigen::Vector3d c = leafCentre(map, i);
    if (!(l > params.occupied_threshold_log_odds) || c.z() < cut) return;
    if (nearest(p, c, params.resolution_m) > params.query_radius_m) return;
    ++leaves;
    const auto n = std::count_if(cells.begin(), cells.end(), [&](const ObstacleCell& cell) {
      return cellContains(cell, c);
    });
    EXPECT_EQ(n, 1) << "leaf " << i.transpose();
  });
  EXPECT_GT(leaves, 100);
  EXPECT_LT(cells.size(), static_cast<std::size_t>(leaves));
}

TEST(OccupancyMap, MultiResolutionCellsCoverEveryObstacleLeaf) {
  const OccupancyMap map = randomMap(MapParams{}, 6, 16);
  expectQueryCoversEveryObstacleLeaf(map, {0.1, -0.3, 0.45});
  expectQueryCoversEveryObstacleLeaf(map, {-2.5, 2.0, 0.45});
  MapParams p;
  p.block_height = 2;
  p.query_radius_m = 4.0;
  expectQueryCoversEveryObstacleLeaf(randomMap(p, 7, 16), {0.5, 0.5, 0.45});
  p.block_height = 5;
  p.query_max_height = 3;
  expectQueryCoversEveryObstacleLeaf(randomMap(p, 8, 16), {0.5, 0.5, 0.45});
}

TEST(OccupancyMap, CellsGetFewerAndCoarserWithDistance) {
  // One wall seen head-on; the query point backs away from it.
  Scene scene;
  scene.boxes.push_back({{10.05, -6, -0.5}, {10.3, 6, 2.5}});
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  for (const double x : {4.5, 5.5, 6.5, 7.5, 8.5})
    for (const double y : {-3.0, 0.0, 3.0}) {
      const Pose3 X_MC = cameraPose({x, y, 1.0}, 0.0);
      map.integrate(render(scene, cam, X_MC), cam, X_MC);
    }
  std::size_t previous = static_cast<std::size_t>(-1);
  double previous_mean_size = 0.0;
  for (const double d : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    const std::vector<ObstacleCell> cells = map.obstacleCells({10.05 - d, 0.0, 1.0});
    double size = 0.0;
    for (const ObstacleCell& c : cells) size += c.size_m;
    const double mean_size = size / static_cast<double>(cells.size());
    EXPECT_LT(cells.size(), previous) << "distance " << d;
    EXPECT_GT(mean_size, previous_mean_size) << "distance " << d;
    previous = cells.size();
    previous_mean_size = mean_size;
  }
  // The flat query at 0.5 m returns every leaf within 3 m, the hierarchy only those within about 1.2 m.
  const Eigen::Vector3d near(9.55, 0.0, 1.0);
  EXPECT_GT(map.flatObstacleCells(near).size(), 2 * map.obstacleCells(near).size());
}

// The leaves whose centre is nearer than the radius, as waverider's lowest-level filter (regression, issue
// 10: the query took every leaf whose nearest point was within it, a shell up to half a leaf's diagonal
// wider, and so gave the flat ablation more cells than the reference's).
TEST(OccupancyMap, FlatQueryReturnsEveryObstacleLeafWithinItsRadius) {
  const OccupancyMap map = randomMap(MapParams{}, 9, 12);
  const Eigen::Vector3d p(0.2, 0.1, 0.45);
  const std::vector<ObstacleCell> cells = map.flatObstacleCells(p);
  const MapParams& params = map.params();
  std::size_t expected = 0, in_shell = 0;
  map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
    const Eigen::Vector3d c = leafCentre(map, i);
    if (!(l > params.occupied_threshold_log_odds && c.z() >= params.ground_clearance_m)) return;
    if ((c - p).norm() < params.flat_query_radius_m)
      ++expected;
    else if (nearest(p, c, params.resolution_m) <= params.flat_query_radius_m)
      ++in_shell;
  });
  EXPECT_GT(in_shell, 0u);  // the map has leaves the old rule took
  EXPECT_EQ(cells.size(), expected);
  for (const ObstacleCell& c : cells) EXPECT_LT((c.center - p).norm(), params.flat_query_radius_m);
  for (const ObstacleCell& c : cells) {
    EXPECT_DOUBLE_EQ(c.size_m, params.resolution_m);
    EXPECT_TRUE(map.isOccupied(c.center));
  }
  EXPECT_GT(expected, 50u);
}

TEST(OccupancyMap, GroundIsMappedButNeverAnObstacle) {
  Scene scene;
  scene.ground = true;
  scene.boxes.push_back({{2.03, -0.3, 0.0}, {2.4, 0.3, 0.5}});
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0.45}, 0.0, 0.3);
  map.integrate(render(scene, cam, X_MC), cam, X_MC);
  EXPECT_TRUE(map.isOccupied({1.05, 0.05, -0.01}) || map.isOccupied({1.05, 0.05, 0.01}));
  const std::vector<ObstacleCell> cells = map.flatObstacleCells({0, 0, 0.45});
  ASSERT_FALSE(cells.empty());
  for (const ObstacleCell& c : cells) {
    EXPECT_GE(c.center.z(), map.params().ground_clearance_m);
    EXPECT_NEAR(c.center.x(), 2.05, 0.06);  // only the box's front face
  }
}

TEST(OccupancyMap, PixelsInsideExclusionBoxesAreRemoved) {
  Scene scene = wallScene();
  const SceneCylinder person{{1.8, 0.1}, 0.25, -1.0, 0.75};
  scene.cylinders.push_back(person);
  const CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0}, 0.0);
  const DepthImage image = render(scene, cam, X_MC);
  const auto personCells = [&](const OccupancyMap& map) {
    int n = 0;
    map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
      const Eigen::Vector3d c = leafCentre(map, i);
      if (l > 0 && (c.head<2>() - person.axis).norm() < person.radius_m + 0.15) ++n;
    });
    return n;
  };
  OccupancyMap with_person;
  with_person.integrate(image, cam, X_MC);
  EXPECT_GT(personCells(with_person), 20);  // the control: without removal the person is mapped
  OccupancyMap without;
  const Box3 box{{1.45, -0.25, -1.1}, {2.15, 0.45, 0.85}};
  without.integrate(image, cam, X_MC, {box});
  EXPECT_EQ(personCells(without), 0);
  EXPECT_TRUE(without.isOccupied({3.07, 1.0, 0.0}));  // the wall beside the person stays
  // The person's pixels free nothing either: the space just in front of them is not cleared.
  EXPECT_LT(with_person.logOdds({1.25, 0.1, 0.0}), 0.0);
  EXPECT_EQ(without.logOdds({1.25, 0.1, 0.0}), 0.0);
}

TEST(OccupancyMap, ThinChairLegStaysInTheMap) {
  // A 2.5 cm leg 1.5-4.5 m in front of a 160 x 120 camera (pixels 1.7-5.1 cm apart there, so from
  // afar the leg falls between pixel rays in many images) that walks sideways and turns; a wall
  // 1.25 m behind the leg is what the rays that miss it see.
  Scene scene;
  scene.ground = true;
  scene.boxes.push_back({{1.3, -6, 0}, {1.5, 6, 2.5}});
  const SceneCylinder leg{{0.05, 0.05}, 0.0125, 0.0, 0.45};
  scene.cylinders.push_back(leg);
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  Rng rng(11, "test/leg/poses");
  int k = 0;
  for (const double distance : {1.5, 2.0, 3.0, 3.5, 4.0, 4.5})
    for (int i = 0; i < 6; ++i, ++k) {
      const Eigen::Vector3d p(-distance, rng.uniform(-0.3, 0.3), 0.45);
      const Pose3 X_MC = cameraPose(p, rng.uniform(-0.2, 0.2), 0.17);
      map.integrate(render(scene, cam, X_MC, 0.0014, 100 + static_cast<std::uint64_t>(k)), cam, X_MC);
    }
  for (const double z : {0.15, 0.25, 0.35}) EXPECT_TRUE(map.isOccupied({0.05, 0.05, z})) << "z = " << z;
  // Only the leg's leaves: the space beside and in front of it is free.
  EXPECT_LT(map.logOdds({0.05, 0.25, 0.25}), 0.0);
  EXPECT_LT(map.logOdds({0.05, -0.15, 0.25}), 0.0);
  EXPECT_LT(map.logOdds({-0.45, 0.05, 0.25}), 0.0);
  // Both queries return it as a finest-level cell when the robot is near.
  const Eigen::Vector3d robot(-1.0, 0.0, 0.45), on_leg(0.05, 0.05, 0.25);
  const auto hasLeafOnLeg = [&](const std::vector<ObstacleCell>& cells) {
    return std::any_of(cells.begin(), cells.end(), [&](const ObstacleCell& c) {
      return cellContains(c, on_leg) && c.size_m < 0.1 + 1e-9;
    });
  };
  EXPECT_TRUE(hasLeafOnLeg(map.obstacleCells(robot)));
  EXPECT_TRUE(hasLeafOnLeg(map.flatObstacleCells(robot)));
}

// nav_blocker course_blocked seed 2 (README of navigation, "The chair leg"): the map held a 2.5 cm leg
// centred on a leaf corner in one leaf column of four. Integration alone does not lose it: from exact
// poses 2-5 m away, with the camera's noise, both leaf columns facing the camera (each holding a 1.25 cm
// sliver) stay occupied and the space around stays free; the two behind the leg's visible half are never
// hit (no return falls in them), so a leg seen from one side fills at most two of its four leaves.
TEST(OccupancyMap, AThinLegAcrossALeafCornerIsMappedInBothLeavesFacingTheCamera) {
  Scene scene;
  scene.ground = true;
  scene.boxes.push_back({{1.3, -6, 0}, {1.5, 6, 2.5}});
  scene.cylinders.push_back({{0.0, 0.0}, 0.0125, 0.0, 0.45});
  OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  Rng rng(12, "test/leg/poses");
  int k = 0;
  for (const double distance : {2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0})
    for (int i = 0; i < 6; ++i, ++k) {
      const Eigen::Vector3d p(-distance, rng.uniform(-0.3, 0.3), 0.45);
      const Pose3 X_MC = cameraPose(p, rng.uniform(-0.2, 0.2), 0.17);
      map.integrate(render(scene, cam, X_MC, 0.0014, 200 + static_cast<std::uint64_t>(k)), cam, X_MC);
    }
  for (const double y : {-0.05, 0.05}) {
    int occupied = 0;
    for (const double z : {0.15, 0.25, 0.35}) occupied += map.isOccupied({-0.05, y, z}) ? 1 : 0;
    EXPECT_GE(occupied, 2) << "the leaf column at x = -0.05, y = " << y;
  }
  EXPECT_LT(map.logOdds({0.05, 0.25, 0.25}), 0.0);
  EXPECT_LT(map.logOdds({-0.05, -0.25, 0.25}), 0.0);
  EXPECT_LT(map.logOdds({-0.45, 0.05, 0.25}), 0.0);
}

TEST(OccupancyMap, CopiesAreIndependent) {
  OccupancyMap a;
  const CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0}, 0.0);
  a.integrate(render(wallScene(), cam, X_MC), cam, X_MC);
  OccupancyMap b = a;
  EXPECT_EQ(b.blockCount(), a.blockCount());
  EXPECT_EQ(b.obstacleCells({2, 0, 0}).size(), a.obstacleCells({2, 0, 0}).size());
  b.clear();
  EXPECT_EQ(b.blockCount(), 0u);
  EXPECT_TRUE(b.obstacleCells({2, 0, 0}).empty());
  EXPECT_FALSE(a.obstacleCells({2, 0, 0}).empty());
  EXPECT_GT(a.memoryBytes(), a.blockCount() * 4096 * sizeof(std::int16_t));
}

}  // namespace
}  // namespace leash::mapping
