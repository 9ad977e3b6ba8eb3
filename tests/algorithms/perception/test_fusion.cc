// The sensor fusion: box bearings and the AoA gate, the frustum and the first large mass, the removal of
// large planes, and the real RGB-D cloud of five people (PCL test data), which must give five people.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/perception/cloud_ops.h"
#include "leash/perception/fusion.h"
#include "leash/perception/pose_history.h"
#include "fixtures/synthetic_people.h"

namespace leash::perception {
namespace {

using test::Cylinder;
using test::SyntheticWorld;

SyntheticWorld threePeople() {
  SyntheticWorld w;
  w.people = {Cylinder{{3.0, -1.2}}, Cylinder{{3.0, 0.0}}, Cylinder{{3.0, 1.2}}};
  w.wall_x_m = 5.0;
  w.azimuth_step_deg = 0.4;
  return w;
}

TEST(BoxBearing, ThroughTheIntrinsicsAndTheMount) {
  const SensorSuite s = test::syntheticSuite(threePeople());
  const CameraInfo& cam = s.cameras[0];
  Detection2D box;
  box.u_min = static_cast<float>(cam.intrinsics.cx - 10);
  box.u_max = static_cast<float>(cam.intrinsics.cx + 10);
  box.v_max = 50;
  const BoxBearing b = boxBearing(box, cam);
  EXPECT_NEAR(b.centre_rad, 0.0, 1e-9);
  EXPECT_NEAR(b.left_rad, std::atan(10.0 / cam.intrinsics.fx), 1e-9);  // u to the left = y_R positive
  EXPECT_NEAR(b.right_rad, -std::atan(10.0 / cam.intrinsics.fx), 1e-9);
  EXPECT_EQ(angleToBox(b, 0.05), 0.0);
  EXPECT_NEAR(angleToBox(b, 0.5), 0.5 - b.left_rad, 1e-9);
}

TEST(SelectBoxByBearing, PicksTheBoxClosestToTheBearingWithinTheGate) {
  const SyntheticWorld w = threePeople();
  const SensorSuite s = test::syntheticSuite(w);
  std::vector<DetectionFrame> frames{test::syntheticDetections(w, s, 0)};
  ASSERT_EQ(frames[0].detections.size(), 3u);
  Detection2D nan_box;
  nan_box.u_min = std::numeric_limits<float>::quiet_NaN();
  nan_box.u_max = 200;
  nan_box.v_max = 100;
  nan_box.score = 1;
  frames[0].detections.insert(frames[0].detections.begin(), nan_box);
  const double gate = deg2rad(20);
  for (std::size_t i = 0; i < 3; ++i) {
    const double bearing = std::atan2(w.people[i].p.y(), w.people[i].p.x()) + deg2rad(3);
    const auto c = selectBoxByBearing(frames, s, bearing, gate, 0.3);
    ASSERT_TRUE(c) << i;
    const BoxBearing b = boxBearing(frames[0].detections[c->detection], s.cameras[0]);
    EXPECT_NEAR(b.centre_rad, std::atan2(w.people[i].p.y(), w.people[i].p.x()), deg2rad(1)) << i;
  }
  EXPECT_FALSE(selectBoxByBearing(frames, s, deg2rad(70), gate, 0.3));                    // nobody there
  EXPECT_FALSE(selectBoxByBearing(frames, s, 0.0, gate, 0.95));                           // scores too low
  EXPECT_FALSE(selectBoxByBearing(frames, s, std::numeric_limits<double>::quiet_NaN(), gate, 0.3));
  frames[0].camera = 5;                                                                   // no such camera
  EXPECT_FALSE(selectBoxByBearing(frames, s, 0.0, gate, 0.3));
}

TEST(HypothesisFromBox, TheFirstLargeMassInTheFrustumIsThePersonNotTheWallOrFloor) {
  SyntheticWorld w = threePeople();
  w.people.push_back(Cylinder{{4.5, 0.1}});  // a second person behind the middle one, inside its box
  const SensorSuite s = test::syntheticSuite(w);
  const LidarScan scan = test::syntheticScan(w, 0);
  const Cloud cloud = scanInFrame(scan, s.lidar.X_RL);
  const DetectionFrame f = test::syntheticDetections(w, s, 0);
  const HypothesisParams p;
  int found = 0;
  for (const Detection2D& box : f.detections) {
    const auto h = hypothesisFromBox(cloud, 0, s.lidar.X_RL.p, s.cameras[0].X_RC, s.cameras[0].intrinsics, box, p);
    ASSERT_TRUE(h);
    double best = 1e9;
    for (std::size_t i = 0; i < 3; ++i) best = std::min(best, (h->p_O - w.people[i].p).norm());
    EXPECT_LT(best, 0.1);  // one of the front three, never the one behind, the wall or the floor
    EXPECT_GT(h->points_O.size(), 50u);
    for (const Eigen::Vector3f& q : h->points_O) EXPECT_GE(q.z(), static_cast<float>(p.ground_band_m));
    ++found;
  }
  EXPECT_GE(found, 3);
  EXPECT_EQ(found, static_cast<int>(f.detections.size()));
}

TEST(RemoveLargePlanes, TakesTheFloorAndTheWallButNotPeopleSideBySide) {
  SyntheticWorld w = threePeople();
  const LidarScan scan = test::syntheticScan(w, 0);
  const Cloud cloud = scanInFrame(scan, Pose3::fromXyzRpy(0, 0, w.lidar_height_m, 0, 0, 0));
  const PlaneRemoval r = removeLargePlanes(cloud, PlaneParams{});
  ASSERT_EQ(r.planes.size(), 2u);
  EXPECT_GT(std::abs(r.planes[0].z()), 0.99f);  // the floor first
  EXPECT_GT(std::abs(r.planes[1].x()), 0.99f);  // then the wall x = 5
  int people = 0, other = 0;
  for (int i : r.kept) {
    const Eigen::Vector3f& q = cloud[static_cast<std::size_t>(i)];
    bool on_person = false;
    for (const Cylinder& c : w.people) on_person |= (q.head<2>().cast<double>() - c.p).norm() < c.radius_m + 0.01;
    (on_person ? people : other) += 1;
  }
  int all_people = 0;
  for (const Eigen::Vector3f& q : cloud)
    for (const Cylinder& c : w.people)
      if ((q.head<2>().cast<double>() - c.p).norm() < c.radius_m + 0.01 && q.z() > 0.06f) ++all_people;
  EXPECT_GE(people, all_people);  // every body point above the floor's inlier band is kept
  EXPECT_EQ(other, 0);
  const auto clusters = euclideanClusters(cloud, r.kept, 0.2, 10);
  EXPECT_EQ(clusters.size(), 3u);
  const std::vector<int> off = outsidePlanes(cloud, r.planes, PlaneParams{}.distance_threshold_m);
  EXPECT_EQ(off.size(), r.kept.size());
}

TEST(RemoveLargePlanes, BadParamsNameTheField) {
  PlaneParams p;
  p.max_gap_m = 0.0;
  try {
    removeLargePlanes({}, p);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "max_gap_m: expected a number in (0, 100], got 0");
  }
}

TEST(PoseHistory, InterpolatesAndSkipsBadPoses) {
  PoseHistory h(secondsToNs(1.0));
  EXPECT_FALSE(h.at(0));
  EXPECT_TRUE(h.add(Odometry{0, {0.0, 0.0, 3.0}, 0, 0, 0}));
  EXPECT_TRUE(h.add(Odometry{secondsToNs(0.1), {1.0, 0.0, -3.0}, 0, 0, 0}));
  EXPECT_FALSE(h.add(Odometry{secondsToNs(0.05), {5.0, 0.0, 0.0}, 0, 0, 0}));            // older
  EXPECT_FALSE(h.add(Odometry{secondsToNs(0.2), {std::nan(""), 0.0, 0.0}, 0, 0, 0}));   // not finite
  const auto mid = h.at(secondsToNs(0.05));
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->x, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(mid->yaw), M_PI, 0.15);  // along the shorter arc through pi
  EXPECT_NEAR(h.at(secondsToNs(5))->x, 1.0, 1e-12);
}

// The real RGB-D cloud (Kinect, 640x480, camera frame): after the floor and walls are removed, the
// people standing in the room come out as five clusters of person size.
TEST(RgbdPeople, FivePeopleComeOutAsFiveClusters) {
  const std::string path = std::string(LEASH_SHARED_DIR) + "/datasets/rgbd_people/five_people.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent (fresh clone): the real cloud is not tested";
  pcl::PointCloud<pcl::PointXYZRGBA> pcd;
  ASSERT_EQ(pcl::io::loadPCDFile(path, pcd), 0);
  ASSERT_EQ(pcd.width, 640u);
  ASSERT_EQ(pcd.height, 480u);
  // Every third pixel each way (34k points), into a z-up frame: x forward = z_C, y left = -x_C, z up = -y_C.
  Cloud cloud;
  for (std::uint32_t v = 0; v < pcd.height; v += 3)
    for (std::uint32_t u = 0; u < pcd.width; u += 3) {
      const auto& q = pcd.at(u, v);
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) cloud.emplace_back(q.z, -q.x, -q.y);
    }
  PlaneParams planes;
  planes.max_tilt_deg = 30;  // the camera is pitched: its floor is not level in its frame
  planes.max_planes = 6;     // the floor and the room's walls
  planes.max_set_aside = 4;  // behind the dense fronts of the people near the camera
  const PlaneRemoval r = removeLargePlanes(cloud, planes);
  ASSERT_GE(r.planes.size(), 1u);
  const Eigen::Vector4f floor = r.planes[0];  // floors are searched first; oriented up
  ASSERT_GT(floor.z(), 0.85f);
  // 0.15 m joins a far person's points (Kinect depth noise grows with the square of the range).
  const auto clusters = euclideanClusters(cloud, r.kept, 0.15, 60);
  // A person: stands on the floor (lowest point within 0.3 m of it), reaches above 1.0 m (a person half hidden behind another too), is no wider
  // than 1.2 m either way and not flat (a wall's remnant).
  int people = 0;
  for (const auto& c : clusters) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    float bottom = 1e9f, top = -1e9f;
    for (int i : c) {
      const Eigen::Vector3f& q = cloud[static_cast<std::size_t>(i)];
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      const float h = floor.head<3>().dot(q) + floor[3];
      bottom = std::min(bottom, h);
      top = std::max(top, h);
    }
    const Eigen::Vector3f ext = hi - lo;
    if (bottom < 0.3f && top > 1.0f && ext.x() < 1.2f && ext.y() < 1.2f && std::min(ext.x(), ext.y()) > 0.1f) ++people;
  }
  EXPECT_EQ(people, 5);
}

}  // namespace
}  // namespace leash::perception
