// Walls from a LiDAR scan (lidar_walls.h) and finite known walls (aoa::KnownWall::rayDistance).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "leash/aoa/estimator.h"
#include "leash/tracking/lidar_walls.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::tracking {
namespace {

void addPoint(LidarScan& scan, double x, double y, double z) {
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.valid = true;
  scan.points.push_back(p);
}

// A wall along y = 2 from x = -1 to x = 3 (returns every 2 cm at two heights), a 0.4 m "person" at
// (1, -1), floor returns, and invalid points.
LidarScan roomScan() {
  LidarScan scan;
  for (double x = -1.0; x <= 3.0 + 1e-9; x += 0.02) {
    addPoint(scan, x, 2.0, 0.5);
    addPoint(scan, x, 2.0, 1.2);
  }
  for (double a = 0; a < kTwoPi; a += 0.1) addPoint(scan, 1.0 + 0.2 * std::cos(a), -1.0 + 0.2 * std::sin(a), 1.0);
  for (double x = 0.5; x <= 4.0; x += 0.02) addPoint(scan, x, -0.5, 0.01);  // floor: below min_height_m
  scan.points.push_back(LidarPoint{});                                        // invalid
  return scan;
}

TEST(LidarWalls, FindsTheWallSegmentInTheArrayFrameAndNotThePersonOrTheFloor) {
  Rng rng(1, "test");
  // Array 0.5 m ahead of R, turned by 90 deg: in A, +x_A is R's +y, the wall's normal.
  const Pose3 X_RA = Pose3::fromXyzRpy(0.5, 0.0, 0.7, 0, 0, kPi / 2);
  const auto walls = wallsFromScan(roomScan(), Pose3::identity(), X_RA, LidarWallParams{}, rng);
  ASSERT_EQ(walls.size(), 1u);
  const aoa::KnownWall& w = walls[0];
  EXPECT_NEAR(w.distance_m, 2.0, 0.01);
  EXPECT_NEAR(wrapToPi(deg2rad(w.azimuth_deg)), 0.0, 0.01);  // R's +y is A's +x
  EXPECT_NEAR(w.half_length_m, 2.0, 0.03);
  // Along A's tangent (+y_A = R's -x) the wall's centre (x_R = 1) lies at -(1 - 0.5) = -0.5.
  EXPECT_NEAR(w.offset_m, -0.5, 0.03);
  // The ray from the array towards R's (1, 2) meets it at its true distance; one past its end does not.
  const Eigen::Vector2d to_wall(2.0, -0.5);  // (1, 2) - (0.5, 0) in A: x_A = y_R, y_A = -(x_R - 0.5)
  EXPECT_NEAR(w.rayDistance(std::atan2(to_wall.y(), to_wall.x())), to_wall.norm(), 0.02);
  const Eigen::Vector2d past_end(2.0, 3.0);   // R's (-2.5, 2): beyond x_R = -1
  EXPECT_EQ(w.rayDistance(std::atan2(past_end.y(), past_end.x())), std::numeric_limits<double>::infinity());
}

TEST(LidarWalls, AShortSegmentIsNoWallAndMaxWallsCaps) {
  Rng rng(2, "test");
  LidarScan scan;
  for (double x = 0.0; x <= 1.0; x += 0.02) addPoint(scan, x, 1.5, 1.0);  // 1 m long: below min_length_m
  EXPECT_TRUE(wallsFromScan(scan, Pose3::identity(), Pose3::identity(), LidarWallParams{}, rng).empty());
  LidarWallParams none;
  none.max_walls = 0;
  EXPECT_TRUE(wallsFromScan(roomScan(), Pose3::identity(), Pose3::identity(), none, rng).empty());
}

TEST(LidarWalls, AGapCutsTheRun) {
  Rng rng(3, "test");
  LidarScan scan;
  for (double x = 0.0; x <= 2.0 + 1e-9; x += 0.02) addPoint(scan, x, 1.0, 1.0);
  for (double x = 3.0; x <= 3.8 + 1e-9; x += 0.02) addPoint(scan, x, 1.0, 1.0);  // 1 m gap, then 0.8 m
  const auto walls = wallsFromScan(scan, Pose3::identity(), Pose3::identity(), LidarWallParams{}, rng);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_NEAR(walls[0].half_length_m, 1.0, 0.03);
  EXPECT_NEAR(walls[0].offset_m, -1.0, 0.03);  // tangent of normal +y is -x: centre x = 1 -> -1
}

TEST(KnownWall, InfiniteAndFiniteRayDistances) {
  aoa::KnownWall w;  // 1 m to the left, infinite
  EXPECT_NEAR(w.rayDistance(deg2rad(90.0)), 1.0, 1e-12);
  EXPECT_NEAR(w.rayDistance(deg2rad(30.0)), 2.0, 1e-12);
  EXPECT_EQ(w.rayDistance(deg2rad(-90.0)), std::numeric_limits<double>::infinity());
  w.half_length_m = 0.5;
  w.offset_m = -1.0;  // the segment x in [0.5, 1.5] of the line y = 1 (tangent of normal +y is -x)
  EXPECT_EQ(w.rayDistance(deg2rad(90.0)), std::numeric_limits<double>::infinity());  // hits x = 0
  EXPECT_NEAR(w.rayDistance(deg2rad(45.0)), std::sqrt(2.0), 1e-12);                 // hits x = 1
}

// A wall the segment from the array to the leader crosses (the leader stands behind it) is dropped; a
// wall beyond the leader, one beside the segment, and a segment whose end stops short of a wall stay.
TEST(LidarWalls, DropsOnlyTheWallsBetweenTheArrayAndTheLeader) {
  aoa::KnownWall block;  // x = 2, y in [-1, 1] (normal +x, tangent +y)
  block.distance_m = 2.0;
  block.azimuth_deg = 0.0;
  block.half_length_m = 1.0;
  aoa::KnownWall beyond = block;  // x = 5
  beyond.distance_m = 5.0;
  aoa::KnownWall beside = block;  // x = 2, y in [2, 4]
  beside.offset_m = 3.0;
  const std::vector<aoa::KnownWall> all{block, beyond, beside};
  std::vector<aoa::KnownWall> w = all;
  dropWallsInFrontOf(w, 0.0, 3.0);  // leader at (3, 0): behind the block
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].distance_m, 5.0);
  EXPECT_EQ(w[1].offset_m, 3.0);
  w = all;
  dropWallsInFrontOf(w, 0.0, 1.9);  // leader at (1.9, 0): in front of the block, nothing in between
  EXPECT_EQ(w.size(), 3u);
  w = all;
  // (6, 2.4): meets x = 2 at y = 0.8 (the block) and x = 5 at y = 2 (past that wall's end).
  dropWallsInFrontOf(w, std::atan2(2.4, 6.0), std::hypot(2.4, 6.0));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].distance_m, 5.0);
  w = all;
  dropWallsInFrontOf(w, 0.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(w.size(), 3u);
  dropWallsInFrontOf(w, 0.0, 0.0);
  EXPECT_EQ(w.size(), 3u);
}

TEST(LidarWallParams, Messages) {
  LidarWallParams p;
  p.min_height_m = 2.0;
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "max_height_m: expected a number > min_height_m = 2, got 2");
  }
  p = LidarWallParams();
  p.min_points = 1;
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "min_points: expected an integer in [2, 10000], got 1");
  }
}

}  // namespace
}  // namespace leash::tracking
