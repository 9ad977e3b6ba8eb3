// The RMP planner's map and people sources (map_sources.h): a depth image waits for its detections,
// the person's pixels stay out of the map, the leader's own box is not handed to the people policy,
// images are placed at the odometry pose of their capture, and bad input is named.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "leash/core/error.h"
#include "leash/navigation/map_sources.h"
#include "synthetic_scene.h"

namespace leash::navigation {
namespace {

using mapping::testing::cameraPose;
using mapping::testing::defaultCamera;
using mapping::testing::render;
using mapping::testing::Scene;
using mapping::testing::SceneCylinder;

constexpr TimeNs kMs = 1'000'000;

/// The tight 2D box of a vertical cylinder in the image.
Detection2D detectionOf(const SceneCylinder& c, const CameraInfo& cam, const Pose3& X_MC) {
  const Pose3 X_CM = X_MC.inverse();
  Detection2D d;
  d.u_min = d.v_min = std::numeric_limits<float>::max();
  d.u_max = d.v_max = -std::numeric_limits<float>::max();
  for (int a = 0; a < 72; ++a)
    for (const double z : {c.z_min_m, c.z_max_m}) {
      const double phi = 2 * M_PI * a / 72;
      const Eigen::Vector3d p_C =
          X_CM * Eigen::Vector3d(c.axis.x() + c.radius_m * std::cos(phi), c.axis.y() + c.radius_m * std::sin(phi), z);
      d.u_min = std::min(d.u_min, static_cast<float>(cam.intrinsics.cx + cam.intrinsics.fx * p_C.x() / p_C.z()));
      d.u_max = std::max(d.u_max, static_cast<float>(cam.intrinsics.cx + cam.intrinsics.fx * p_C.x() / p_C.z()));
      d.v_min = std::min(d.v_min, static_cast<float>(cam.intrinsics.cy + cam.intrinsics.fy * p_C.y() / p_C.z()));
      d.v_max = std::max(d.v_max, static_cast<float>(cam.intrinsics.cy + cam.intrinsics.fy * p_C.y() / p_C.z()));
    }
  d.score = 0.9f;
  d.truth_id = -1;
  return d;
}

/// One front camera with a detector (depth 30 ms, detections 50 ms after capture) on a base at rest at
/// the origin, a person 2.4 m ahead and a wall at 4 m.
struct World {
  Scene scene;
  SceneCylinder person{{2.4, 0.3}, 0.25, 0.0, 1.75};
  SensorSuite suite;
  DepthImage image;
  Detection2D detection;
  World() {
    scene.ground = true;
    scene.boxes.push_back({{4.05, -6, 0}, {4.3, 6, 2.5}});
    scene.cylinders.push_back(person);
    CameraInfo cam = defaultCamera();
    cam.X_RC = cameraPose({0, 0, 0.45}, 0.1, 0.17);
    cam.has_detector = true;
    cam.latency_ns = 30 * kMs;
    cam.detector_latency_ns = 50 * kMs;
    suite.cameras.push_back(cam);
    image = render(scene, cam, cam.X_RC, 0.0, 3);
    image.t_ns = 0;
    detection = detectionOf(person, cam, cam.X_RC);
  }
};

/// Occupied leaves inside the person's cylinder (padded by a leaf), above the ground cut.
int occupiedOnThePerson(const mapping::OccupancyMap& map, const SceneCylinder& person) {
  int n = 0;
  map.forEachLeaf([&](const Eigen::Vector3i& index, double log_odds) {
    const Eigen::Vector3d c = (index.cast<double>() + Eigen::Vector3d::Constant(0.5)) * 0.1;
    if (log_odds > 0 && (c.head<2>() - person.axis).norm() < person.radius_m + 0.1 && c.z() > 0.2 && c.z() < 1.7) ++n;
  });
  return n;
}

/// Occupied leaves on the wall.
int occupiedOnTheWall(const mapping::OccupancyMap& map) {
  int n = 0;
  map.forEachLeaf([&](const Eigen::Vector3i& index, double log_odds) {
    const double x = (index.x() + 0.5) * 0.1;
    if (log_odds > 0 && x > 3.9 && x < 4.4) ++n;
  });
  return n;
}

/// Runs one cycle at t through both sources, the people source first as the planner does.
struct Cycle {
  FollowGoal goal;
  tracking::LeaderEstimate leader;
  SensorFrame messages;
  std::vector<PersonBox> boxes;
  void run(TimeNs t, DepthPeopleSource& people, MapObstacleSource& map) {
    messages.t_ns = t;
    const PlannerInput input{t, Pose2{}, VelocityCommand{}, goal, leader, messages};
    boxes.clear();
    people.boxes(input, boxes);
    map.integrate(input, boxes);
    messages.clear();
  }
};

TEST(MapSources, AnImageWaitsForItsDetectionsAndThePersonStaysOutOfTheMap) {
  const World w;
  auto perception = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
  DepthPeopleSource people(perception);
  MapObstacleSource map(perception, mapping::MapParams{}, MapQuery::kMultiResolution);
  Cycle cycle;
  cycle.messages.odometry.push_back({0, Pose2{}, 0, 0, 0});
  cycle.messages.depth.push_back({0, w.image});
  cycle.run(30 * kMs, people, map);
  EXPECT_TRUE(perception->ready().empty());  // waiting for the detections
  EXPECT_EQ(occupiedOnTheWall(map.map()), 0);

  cycle.messages.detections.push_back({0, 0, {w.detection}});
  cycle.run(50 * kMs, people, map);
  ASSERT_EQ(perception->ready().size(), 1u);
  ASSERT_EQ(cycle.boxes.size(), 1u);  // no leader estimate: the person is avoided
  EXPECT_NEAR(cycle.boxes[0].center.x(), 2.4, 0.35);
  EXPECT_NEAR(cycle.boxes[0].center.y(), 0.3, 0.2);
  EXPECT_EQ(cycle.boxes[0].t_ns, 0);
  EXPECT_GT(occupiedOnTheWall(map.map()), 50);
  EXPECT_EQ(occupiedOnThePerson(map.map(), w.person), 0);

  std::vector<Obstacle> cells;
  map.cellsAround(Eigen::Vector3d::Zero(), cells);
  EXPECT_FALSE(cells.empty());
  for (const Obstacle& c : cells) EXPECT_GT(c.center.x() + c.size_m / 2, 3.9) << "a cell off the wall";
}

TEST(MapSources, AnImageWithoutDetectionsIsMappedAfterTheWaitPersonIncluded) {
  const World w;
  DepthPerceptionParams p;
  p.detection_wait_s = 0.1;
  auto perception = std::make_shared<DepthPerception>(w.suite, p);
  DepthPeopleSource people(perception);
  MapObstacleSource map(perception, mapping::MapParams{}, MapQuery::kFlat);
  Cycle cycle;
  cycle.messages.depth.push_back({0, w.image});
  cycle.run(30 * kMs, people, map);
  cycle.run(149 * kMs, people, map);
  EXPECT_TRUE(perception->ready().empty());
  cycle.run(150 * kMs, people, map);  // 50 ms latency + 100 ms wait
  ASSERT_EQ(perception->ready().size(), 1u);
  EXPECT_TRUE(cycle.boxes.empty());
  EXPECT_GT(occupiedOnThePerson(map.map(), w.person), 0);  // nothing said it was a person
}

TEST(MapSources, TheLeadersOwnBoxIsMarkedAndStaysOutOfTheMap) {
  const World w;
  auto perception = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
  DepthPeopleSource people(perception);
  MapObstacleSource map(perception, mapping::MapParams{}, MapQuery::kMultiResolution);
  Cycle cycle;
  cycle.leader.state = tracking::TrackState::kLocked;
  cycle.leader.has_position = true;
  cycle.leader.p_OL = {2.9, 0.6};  // 0.6 m from the person: within the default 1 m
  cycle.messages.depth.push_back({0, w.image});
  cycle.messages.detections.push_back({0, 0, {w.detection}});
  cycle.run(50 * kMs, people, map);
  ASSERT_EQ(perception->ready().size(), 1u);
  ASSERT_EQ(cycle.boxes.size(), 1u);
  EXPECT_TRUE(cycle.boxes[0].leader);
  EXPECT_EQ(perception->recentBoxes().size(), 1u);
  EXPECT_EQ(occupiedOnThePerson(map.map(), w.person), 0);

  // A leader estimate beyond the radius, or no radius: this person is someone else, and still kept out of
  // the map.
  for (const double radius : {1.0, 0.0}) {
    SCOPED_TRACE(radius);
    DepthPerceptionParams params;
    params.leader_radius_m = radius;
    auto perception2 = std::make_shared<DepthPerception>(w.suite, params);
    DepthPeopleSource people2(perception2);
    MapObstacleSource map2(perception2, mapping::MapParams{}, MapQuery::kMultiResolution);
    cycle.leader.p_OL = radius > 0 ? Eigen::Vector2d(2.4, 1.5) : Eigen::Vector2d(2.9, 0.6);
    cycle.messages.depth.push_back({0, w.image});
    cycle.messages.detections.push_back({0, 0, {w.detection}});
    cycle.run(50 * kMs, people2, map2);
    ASSERT_EQ(cycle.boxes.size(), 1u);
    EXPECT_FALSE(cycle.boxes[0].leader);
    EXPECT_EQ(occupiedOnThePerson(map2.map(), w.person), 0);
  }
}

// A lost track's last known position (the follower waits near it) and a tentative hypothesis mark no box as
// the leader's: a passer-by walking over that spot is avoided like anyone, not let within leader_within_m.
TEST(MapSources, OnlyALockedTrackMarksTheLeadersBox) {
  const World w;
  for (const tracking::TrackState state :
       {tracking::TrackState::kLost, tracking::TrackState::kTentative, tracking::TrackState::kSearching}) {
    SCOPED_TRACE(tracking::toString(state));
    auto perception = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
    DepthPeopleSource people(perception);
    MapObstacleSource map(perception, mapping::MapParams{}, MapQuery::kMultiResolution);
    Cycle cycle;
    cycle.leader.state = state;
    cycle.leader.has_position = true;
    cycle.leader.p_OL = {2.9, 0.6};  // 0.6 m from the person, as for the locked leader above
    cycle.messages.depth.push_back({0, w.image});
    cycle.messages.detections.push_back({0, 0, {w.detection}});
    cycle.run(50 * kMs, people, map);
    ASSERT_EQ(cycle.boxes.size(), 1u);
    EXPECT_FALSE(cycle.boxes[0].leader);
    EXPECT_EQ(occupiedOnThePerson(map.map(), w.person), 0);  // still a person: kept out of the map
  }
}

TEST(MapSources, ImagesArePlacedAtTheOdometryPoseOfTheirCapture) {
  World w;
  auto perception = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
  DepthPeopleSource people(perception);
  MapObstacleSource map(perception, mapping::MapParams{}, MapQuery::kMultiResolution);
  Cycle cycle;
  EXPECT_EQ(perception->poseAt(5).x, 0.0);  // no odometry: identity
  cycle.messages.odometry.push_back({0, Pose2{0.0, 0.0, 3.0}, 0, 0, 0});
  cycle.messages.odometry.push_back({100 * kMs, Pose2{1.0, 0.5, -3.0}, 0, 0, 0});
  cycle.run(110 * kMs, people, map);
  const Pose2 mid = perception->poseAt(50 * kMs);
  EXPECT_NEAR(mid.x, 0.5, 1e-12);
  EXPECT_NEAR(mid.y, 0.25, 1e-12);
  EXPECT_NEAR(std::cos(mid.yaw), -1.0, 1e-9);  // across the wrap, not through 0
  EXPECT_EQ(perception->poseAt(-5).yaw, 3.0);
  EXPECT_EQ(perception->poseAt(200 * kMs).x, 1.0);

  // The wall seen from a base at (1, 0) facing +x at capture: mapped 1 m farther than from the origin.
  auto p2 = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
  DepthPeopleSource people2(p2);
  MapObstacleSource map2(p2, mapping::MapParams{}, MapQuery::kMultiResolution);
  w.image.t_ns = 50 * kMs;
  cycle.messages.odometry.push_back({0, Pose2{0.0, 0.0, 0.0}, 0, 0, 0});
  cycle.messages.odometry.push_back({100 * kMs, Pose2{2.0, 0.0, 0.0}, 0, 0, 0});
  cycle.messages.depth.push_back({0, w.image});
  cycle.messages.detections.push_back({50 * kMs, 0, {}});
  cycle.run(110 * kMs, people2, map2);
  ASSERT_EQ(p2->ready().size(), 1u);
  int near = 0, far = 0;
  map2.map().forEachLeaf([&](const Eigen::Vector3i& index, double log_odds) {
    const double x = (index.x() + 0.5) * 0.1;
    if (log_odds <= 0 || index.z() < 2) return;
    if (x > 3.9 && x < 4.4) ++near;
    if (x > 4.9 && x < 5.4) ++far;
  });
  EXPECT_EQ(near, 0);
  EXPECT_GT(far, 50);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(MapSources, BadInputIsNamed) {
  const World w;
  auto perception = std::make_shared<DepthPerception>(w.suite, DepthPerceptionParams{});
  FollowGoal goal;
  tracking::LeaderEstimate leader;
  SensorFrame m;
  m.depth.push_back({3, w.image});
  EXPECT_EQ(errorOf([&] { perception->update({1, Pose2{}, VelocityCommand{}, goal, leader, m}); }),
            "DepthPerception: a depth image of camera 3, but the robot has 1 cameras");
  m.depth[0].camera = 0;
  m.depth[0].image.width = 80;
  EXPECT_EQ(errorOf([&] { perception->update({2, Pose2{}, VelocityCommand{}, goal, leader, m}); }),
            "DepthPerception: a 80x120 depth image from camera test (160x120 expected)");

  RmpMapPlannerParams p;
  p.map.resolution_m = 0.05;
  EXPECT_EQ(errorOf([&] { p.validate(); }),
            "static_obstacles.finest_cell_m: expected the map's finest cell (map.resolution_m = 0.05), got 0.1");
  EXPECT_EQ(errorOf([] { MapObstacleSource(nullptr, mapping::MapParams{}, MapQuery::kFlat); }),
            "MapObstacleSource: no perception");
}

}  // namespace
}  // namespace leash::navigation
