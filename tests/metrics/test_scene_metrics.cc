// SceneStatistics: collisions are counted when an overlap starts, clearances are minima, the leader
// detection rate counts only images the leader is inside of, at the detection's capture time.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "expect_error.h"
#include "leash/metrics/scene_metrics.h"

namespace leash::metrics {
namespace {

std::map<std::string, double> asMap(const SceneStatistics& s) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.toNamedValues()) m[k] = v;
  return m;
}

SensorSuite frontCameraSuite() {
  SensorSuite suite;
  CameraInfo cam;
  cam.name = "front";
  // Optical frame C (z forward, x right, y down) at 0.5 m height looking along +x_R.
  cam.X_RC.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  cam.X_RC.p = Eigen::Vector3d(0, 0, 0.5);
  cam.max_range_m = 6.0;
  suite.cameras.push_back(cam);
  return suite;
}

GroundTruth stateAt(TimeNs t, double x, bool collide_static, double clearance_static) {
  GroundTruth g;
  g.t_ns = t;
  g.X_WR.x = x;
  g.collision_static = collide_static;
  g.clearance_static_m = clearance_static;
  g.clearance_people_m = 2.0;
  return g;
}

TEST(SceneStatistics, CollisionsCountOverlapStartsAndClearanceIsTheMinimum) {
  SceneStatistics s(SensorSuite{}, 4);
  const bool overlaps[] = {false, true, true, false, true, false};
  const double clearance[] = {0.5, 0.0, 0.0, 0.2, 0.0, 0.7};
  SensorFrame empty;
  for (int k = 0; k < 6; ++k) s.addStep(stateAt(k * 10, 0.1 * k, overlaps[k], clearance[k]), empty);
  const auto m = asMap(s);
  EXPECT_EQ(m.at("collisions_static"), 2.0);  // two overlap episodes, not three overlapping steps
  EXPECT_EQ(m.at("collisions_people"), 0.0);
  EXPECT_EQ(m.at("min_clearance_static_m"), 0.0);
  EXPECT_EQ(m.at("min_clearance_people_m"), 2.0);
  EXPECT_NEAR(m.at("path_length_m"), 0.5, 1e-12);
  EXPECT_EQ(m.count("sim_lidar_valid_rate"), 0u);  // no LiDAR data: absent, not 0
  EXPECT_EQ(m.count("sim_leader_detected_rate"), 0u);
}

TEST(SceneStatistics, LeaderDetectionRateUsesTheCaptureTimeStateAndTheImage) {
  SceneStatistics s(frontCameraSuite(), 10);
  auto withLeader = [](TimeNs t, double leader_x, double leader_y) {
    GroundTruth g;
    g.t_ns = t;
    g.clearance_static_m = g.clearance_people_m = INFINITY;
    PersonTruth p;
    p.id = 7;
    p.p_W = Eigen::Vector2d(leader_x, leader_y);
    p.height_m = 1.7;
    p.is_leader = true;
    g.people.push_back(p);
    g.leader_id = 7;
    return g;
  };
  SensorFrame none;
  s.addStep(withLeader(10, 3.0, 0.0), none);   // leader ahead: inside the front image
  s.addStep(withLeader(20, -3.0, 0.0), none);  // leader behind
  // Step 30 delivers two detection frames captured at 10 (leader in view, detected) and 20 (not in view).
  SensorFrame f;
  DetectionFrame d10;
  d10.t_ns = 10;
  d10.detections.push_back(Detection2D{});
  d10.detections.back().truth_id = 7;
  d10.detections.push_back(Detection2D{});  // a false positive
  DetectionFrame d20;
  d20.t_ns = 20;
  f.detections = {d10, d20};
  s.addStep(withLeader(30, 3.0, 0.0), f);
  // Step 40: captured at 30 with the leader in view, but only a false positive.
  SensorFrame g;
  DetectionFrame d30;
  d30.t_ns = 30;
  d30.detections.push_back(Detection2D{});
  g.detections = {d30};
  s.addStep(withLeader(40, 3.0, 0.0), g);
  const auto m = asMap(s);
  EXPECT_DOUBLE_EQ(m.at("sim_leader_detected_rate"), 0.5);  // in view at 10 and 30, detected at 10
  EXPECT_DOUBLE_EQ(m.at("sim_detections_true_per_frame"), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.at("sim_detections_false_per_frame"), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.at("sim_leader_distance_mean_m"), 3.0);
  EXPECT_EQ(m.count("min_clearance_static_m"), 0u);  // nothing static in the world: +inf is not reported
}

TEST(SceneStatistics, InsideImageFollowsThePinholeModel) {
  const SensorSuite suite = frontCameraSuite();
  const CameraInfo& cam = suite.cameras[0];
  Pose2 X_WR;
  EXPECT_TRUE(insideImage(cam, X_WR, Eigen::Vector3d(3, 0, 0.5)));
  EXPECT_FALSE(insideImage(cam, X_WR, Eigen::Vector3d(-3, 0, 0.5)));  // behind
  EXPECT_FALSE(insideImage(cam, X_WR, Eigen::Vector3d(7, 0, 0.5)));   // beyond max_range_m
  // Horizontal half field of view: atan((79.5 + 0.5) / 88) = 42.3 deg.
  const double edge = std::atan(80.0 / 88.0);
  EXPECT_TRUE(insideImage(cam, X_WR, Eigen::Vector3d(3, 3 * std::tan(edge - 0.01), 0.5)));
  EXPECT_FALSE(insideImage(cam, X_WR, Eigen::Vector3d(3, 3 * std::tan(edge + 0.01), 0.5)));
  X_WR.yaw = M_PI;  // the robot turned around: the point behind is now in front
  EXPECT_TRUE(insideImage(cam, X_WR, Eigen::Vector3d(-3, 0, 0.5)));
}

}  // namespace
}  // namespace leash::metrics

namespace leash::metrics {
namespace {

// The history must reach back over the largest latency of the suite (the regression: one second of
// states while a detector may take up to 10 s, so late detections were never scored).
using test_util::expectInvalidArgument;

TEST(SceneStatistics, HistoryCoversTheLargestLatency) {
  SensorSuite suite;
  suite.odometry_latency_ns = 10'000'000;
  EXPECT_EQ(SceneStatistics::historyStepsFor(suite, 5'000'000), 4u);  // 2 steps + 2
  CameraInfo cam;
  cam.latency_ns = 30'000'000;
  cam.has_detector = true;
  cam.detector_latency_ns = 8'000'000'001;  // rounds up to 1601 steps
  suite.cameras.push_back(cam);
  EXPECT_EQ(SceneStatistics::historyStepsFor(suite, 5'000'000), 1603u);
  suite.cameras[0].has_detector = false;  // a camera without a detector delivers no detections
  EXPECT_EQ(SceneStatistics::historyStepsFor(suite, 5'000'000), 8u);
  suite.has_aoa = true;
  suite.aoa.latency_ns = 100'000'000;
  EXPECT_EQ(SceneStatistics::historyStepsFor(suite, 5'000'000), 22u);
  expectInvalidArgument([&] { SceneStatistics::historyStepsFor(suite, 0); },
                        "SceneStatistics::historyStepsFor: step_ns must be > 0, got 0");
}

}  // namespace
}  // namespace leash::metrics
