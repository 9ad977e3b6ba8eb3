#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "leash/core/angles.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/mapping/person_boxes.h"
#include "synthetic_scene.h"

namespace leash::mapping {
namespace {

using testing::cameraPose;
using testing::defaultCamera;
using testing::render;
using testing::Scene;
using testing::SceneCylinder;


/// The tight 2D box of a vertical cylinder in the image (projected surface samples).
Detection2D detectionOf(const SceneCylinder& c, const CameraInfo& cam, const Pose3& X_MC) {
  const Pose3 X_CM = X_MC.inverse();
  Detection2D d;
  d.u_min = d.v_min = std::numeric_limits<float>::max();
  d.u_max = d.v_max = -std::numeric_limits<float>::max();
  for (int a = 0; a < 72; ++a)
    for (const double z : {c.z_min_m, c.z_max_m}) {
      const double phi = 2 * kPi * a / 72;
      const Eigen::Vector3d p_C =
          X_CM * Eigen::Vector3d(c.axis.x() + c.radius_m * std::cos(phi), c.axis.y() + c.radius_m * std::sin(phi), z);
      const float u = static_cast<float>(cam.intrinsics.cx + cam.intrinsics.fx * p_C.x() / p_C.z());
      const float v = static_cast<float>(cam.intrinsics.cy + cam.intrinsics.fy * p_C.y() / p_C.z());
      d.u_min = std::min(d.u_min, u);
      d.u_max = std::max(d.u_max, u);
      d.v_min = std::min(d.v_min, v);
      d.v_max = std::max(d.v_max, v);
    }
  d.score = 0.9f;
  return d;
}

struct PersonScene {
  Scene scene;
  SceneCylinder person{{2.4, 0.3}, 0.25, 0.0, 1.75};
  CameraInfo cam = defaultCamera();
  Pose3 X_MC = cameraPose({0, 0, 0.45}, 0.1, 0.17);
  PersonScene() {
    scene.ground = true;
    scene.boxes.push_back({{4.05, -6, 0}, {4.3, 6, 2.5}});
    scene.cylinders.push_back(person);
  }
};

TEST(PersonBox, MedianDepthBoxHoldsThePersonAndNotTheBackground) {
  const PersonScene s;
  const DepthImage image = render(s.scene, s.cam, s.X_MC, 0.0014, 3);
  const Detection2D det = detectionOf(s.person, s.cam, s.X_MC);
  const std::optional<Box3> box = personBox(det, image, s.cam, s.X_MC, PersonBoxParams{});
  ASSERT_TRUE(box.has_value());
  // Every surface point of the person that the camera sees lies in the box.
  int seen = 0;
  const CameraIntrinsics& in = s.cam.intrinsics;
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const float d = image.depth_m[static_cast<std::size_t>(v * in.width + u)];
      if (d <= 0) continue;
      const Eigen::Vector3d p = s.X_MC * (in.pixelRay(u, v) * d);
      const double to_axis = (p.head<2>() - s.person.axis).norm();
      if (to_axis < s.person.radius_m + 0.02 && p.z() > 0.02) {
        ++seen;
        EXPECT_TRUE(box->contains(p)) << p.transpose();
      }
      if (p.x() > 4.0) { EXPECT_FALSE(box->contains(p)) << "the wall behind is in the box: " << p.transpose(); }
    }
  EXPECT_GT(seen, 200);
  // Upright and person-sized: feet to head, about a metre deep with the margins.
  EXPECT_LT(box->min_M.z(), 0.0);
  EXPECT_GT(box->max_M.z(), 1.75);
  EXPECT_LT(box->max_M.x() - box->min_M.x(), 1.6);
}

TEST(PersonBox, RemovingTheBoxRemovesThePersonFromTheMap) {
  const PersonScene s;
  const DepthImage image = render(s.scene, s.cam, s.X_MC, 0.0014, 4);
  DetectionFrame frame;
  frame.detections.push_back(detectionOf(s.person, s.cam, s.X_MC));
  Detection2D chair = frame.detections.back();
  chair.class_id = 56;  // not a person: no box
  frame.detections.push_back(chair);
  const std::vector<Box3> boxes = personBoxes(frame, image, s.cam, s.X_MC, PersonBoxParams{});
  ASSERT_EQ(boxes.size(), 1u);
  const auto personLeaves = [&](const OccupancyMap& map) {
    int n = 0;
    map.forEachLeaf([&](const Eigen::Vector3i& i, double l) {
      const Eigen::Vector3d c = (i.cast<double>().array() + 0.5) * map.params().resolution_m;
      if (l > 0 && (c.head<2>() - s.person.axis).norm() < s.person.radius_m + 0.15 && c.z() > 0.1) ++n;
    });
    return n;
  };
  OccupancyMap mapped, removed;
  mapped.integrate(image, s.cam, s.X_MC);
  removed.integrate(image, s.cam, s.X_MC, boxes);
  EXPECT_GT(personLeaves(mapped), 50);
  EXPECT_EQ(personLeaves(removed), 0);
  EXPECT_GT(removed.obstacleCells({0, 0, 0.45}).size(), 0u);  // the wall is still there
  for (const ObstacleCell& c : removed.flatObstacleCells({2.0, 0.3, 0.45}))
    EXPECT_FALSE(boxes[0].contains(c.center));
}

// Regression (issue 10, nav_blocker course_blocked seed 9): a bystander walking past behind a chair was
// boxed at the chair's depth (the seat and back filled most of the box's central part), 1-1.5 m short of
// where they were. With the static map, pixels on its sure leaves do not count for the median.
TEST(PersonBox, APersonBehindAMappedChairIsBoxedAtTheirOwnDepth) {
  const PersonScene s;
  Scene with_chair = s.scene;
  with_chair.boxes.push_back({{1.3, 0.0, 0.45}, {1.6, 0.6, 0.8}});  // a seat and back 0.8 m before the person
  Scene chair_only = with_chair;
  chair_only.cylinders.clear();
  OccupancyMap map;
  for (int i = 0; i < 8; ++i) map.integrate(render(chair_only, s.cam, s.X_MC), s.cam, s.X_MC);
  const DepthImage image = render(with_chair, s.cam, s.X_MC);
  const Detection2D det = detectionOf(s.person, s.cam, s.X_MC);
  const Eigen::Vector3d axis(s.person.axis.x(), s.person.axis.y(), 1.0);
  const std::optional<Box3> alone = personBox(det, image, s.cam, s.X_MC, PersonBoxParams{});
  ASSERT_TRUE(alone.has_value());
  EXPECT_FALSE(alone->contains(axis));  // without the map: at the chair's depth
  const Eigen::Vector3d chair_front(1.3, 0.3, 0.6);
  EXPECT_TRUE(alone->contains(chair_front));
  const std::optional<Box3> box = personBox(det, image, s.cam, s.X_MC, PersonBoxParams{}, &map);
  ASSERT_TRUE(box.has_value());
  EXPECT_TRUE(box->contains(axis));
  EXPECT_FALSE(box->contains(chair_front));
  // Every pixel on the chair: the chair's depth after all (no better one is there).
  PersonBoxParams all_on_map;
  all_on_map.occluder_log_odds = 100.0;
  const std::optional<Box3> off = personBox(det, image, s.cam, s.X_MC, all_on_map, &map);
  ASSERT_TRUE(off.has_value());
  EXPECT_EQ(off->min_M, alone->min_M);
  EXPECT_EQ(off->max_M, alone->max_M);
}

TEST(PersonBox, TooFewValidDepthsGiveNoBox) {
  const PersonScene s;
  DepthImage image = render(s.scene, s.cam, s.X_MC);
  const Detection2D det = detectionOf(s.person, s.cam, s.X_MC);
  for (float& d : image.depth_m) d = 0.0f;
  EXPECT_FALSE(personBox(det, image, s.cam, s.X_MC, PersonBoxParams{}).has_value());
  Detection2D outside = det;
  outside.u_min = 500;
  outside.u_max = 520;
  EXPECT_FALSE(personBox(outside, render(s.scene, s.cam, s.X_MC), s.cam, s.X_MC, PersonBoxParams{}).has_value());
  Detection2D nan = det;
  nan.u_max = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(personBox(nan, render(s.scene, s.cam, s.X_MC), s.cam, s.X_MC, PersonBoxParams{}).has_value());
}

TEST(PersonBox, MismatchedImageIsRejected) {
  const PersonScene s;
  DepthImage image;
  image.width = 10;
  image.height = 10;
  image.depth_m.assign(100, 1.0f);
  try {
    personBox(Detection2D{}, image, s.cam, s.X_MC, PersonBoxParams{});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "personBox: depth image of 10 x 10 pixels with 100 values does not match the camera's 160 x 120");
  }
  PersonBoxParams bad;
  bad.depth_back_m = -1;
  try {
    personBox(Detection2D{}, render(s.scene, s.cam, s.X_MC), s.cam, s.X_MC, bad);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "depth_back_m: expected a number in [0, 10], got -1");
  }
}

TEST(PersonBox, MaskBoxesClearsExactlyThePixelsInside) {
  const PersonScene s;
  DepthImage image = render(s.scene, s.cam, s.X_MC);
  const Box3 box{{2.0, -0.1, -1.0}, {2.8, 0.7, 3.0}};
  int inside = 0;
  const CameraIntrinsics& in = s.cam.intrinsics;
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const float d = image.depth_m[static_cast<std::size_t>(v * in.width + u)];
      inside += d > 0 && box.contains(s.X_MC * (in.pixelRay(u, v) * d));
    }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(maskBoxes(image, in, s.X_MC, {box}), inside);
  EXPECT_EQ(maskBoxes(image, in, s.X_MC, {box}), 0);
}

}  // namespace
}  // namespace leash::mapping
