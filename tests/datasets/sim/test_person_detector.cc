// Tests of the person detector model (leash/sim/person_detector.h): the probability law, measured
// detection and false-positive rates against the configured ones (binomial / Poisson 4-sigma bands),
// visibility under occlusion against analytic geometry, boxes against the analytic projection of the
// body, jitter and score statistics, determinism and the exact parameter errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/pose.h"
#include "leash/experiments/params_io.h"
#include "leash/sim/depth_camera.h"
#include "leash/sim/person_detector.h"
#include "leash/sim/ray_caster.h"
#include "leash/sim/world.h"

namespace leash::sim {
namespace {

constexpr std::uint64_t kSeed = 20241213;
constexpr int kPersonId = 100;

/// The optical frame of a camera whose body frame (x forward, y left, z up) sits at (x, y, z) with
/// the given yaw and pitch (positive looks down) [rad].
Pose3 cameraAt(double x, double y, double z, double yaw = 0.0, double pitch = 0.0) {
  Pose3 X_KC;
  X_KC.R << 0, 0, 1,  //
      -1, 0, 0,       //
      0, -1, 0;
  return Pose3::fromXyzRpy(x, y, z, 0.0, pitch, yaw) * X_KC;
}

Body person(int id, double x, double y, BodyShape shape = BodyShape::kCylinder, double r = 0.25, double h = 1.75) {
  return Body::standing(id, x, y, shape, r, h);
}

/// Detector parameters without false positives, jitter or NMS (isolates one effect per test).
PersonDetectorParams plainParams() {
  PersonDetectorParams p;
  p.false_positives_per_frame = 0.0;
  p.box_jitter_std = 0.0;
  return p;
}

/// Bounding box (u_min, v_min, u_max, v_max) of the body's projection by dense sampling of its end
/// circles (cylinder) or of its two end spheres (capsule): the reference the exact code must meet.
std::array<double, 4> sampledBox(const Body& b, const Pose3& X_WC, const CameraIntrinsics& K) {
  const Pose3 X_CW = X_WC.inverse();
  std::array<double, 4> box = {1e300, 1e300, -1e300, -1e300};
  auto add = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p_C = X_CW * p_W;
    const double u = K.fx * p_C.x() / p_C.z() + K.cx, v = K.fy * p_C.y() / p_C.z() + K.cy;
    box[0] = std::min(box[0], u);
    box[1] = std::min(box[1], v);
    box[2] = std::max(box[2], u);
    box[3] = std::max(box[3], v);
  };
  const double r = b.radius_m;
  if (b.shape == BodyShape::kCylinder) {
    for (const double z : {0.0, b.height_m})
      for (int k = 0; k < 20000; ++k) {
        const double t = 2.0 * kPi * k / 20000;
        add(Eigen::Vector3d(b.p_W.x() + r * std::cos(t), b.p_W.y() + r * std::sin(t), z));
      }
  } else {
    for (const double zc : {r, b.height_m - r})
      for (int i = 0; i <= 400; ++i)
        for (int j = 0; j < 800; ++j) {
          const double polar = kPi * i / 400, az = 2.0 * kPi * j / 800;
          add(Eigen::Vector3d(b.p_W.x() + r * std::sin(polar) * std::cos(az),
                              b.p_W.y() + r * std::sin(polar) * std::sin(az), zc + r * std::cos(polar)));
        }
  }
  return box;
}

/// Bounding box of the projections that fall inside the image, of dense points on a cylinder's
/// side (every height, every angle): the reference box of a person cut by the image border.
std::array<double, 4> sampledBoxInImage(const Body& b, const Pose3& X_WC, const CameraIntrinsics& K) {
  const Pose3 X_CW = X_WC.inverse();
  std::array<double, 4> box = {1e300, 1e300, -1e300, -1e300};
  for (int i = 0; i <= 1000; ++i)
    for (int k = 0; k < 1000; ++k) {
      const double t = 2.0 * kPi * k / 1000;
      const Eigen::Vector3d p_C =
          X_CW * Eigen::Vector3d(b.p_W.x() + b.radius_m * std::cos(t), b.p_W.y() + b.radius_m * std::sin(t),
                                 b.height_m * i / 1000);
      if (p_C.z() <= 0) continue;
      const double u = K.fx * p_C.x() / p_C.z() + K.cx, v = K.fy * p_C.y() / p_C.z() + K.cy;
      if (u < -0.5 || u > K.width - 0.5 || v < -0.5 || v > K.height - 0.5) continue;
      box[0] = std::min(box[0], u);
      box[1] = std::min(box[1], v);
      box[2] = std::max(box[2], u);
      box[3] = std::max(box[3], v);
    }
  return box;
}

/// |count - n p| within 4 binomial standard deviations.
void expectBinomial(int count, int n, double p, const std::string& what) {
  const double mean = n * p, sigma = std::sqrt(n * p * (1.0 - p));
  EXPECT_LE(std::abs(count - mean), 4.0 * sigma + 1e-9) << what << ": " << count << " of " << n << ", p = " << p;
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

/// Detections of `id` over `frames` calls.
int countDetections(PersonDetector& det, RayCaster& caster, const World& world, const Pose3& X_WC, int frames,
                    int id, double max_range_m = 20.0) {
  DetectionFrame out;
  int count = 0;
  for (int i = 0; i < frames; ++i) {
    det.detect(caster, world, X_WC, max_range_m, i, out);
    for (const Detection2D& d : out.detections) count += d.truth_id == id;
  }
  return count;
}

// ---------------------------------------------------------------- the law

TEST(PersonDetectorLaw, DistanceOcclusionAndBoxHeight) {
  PersonDetectorParams p;  // 0.95, half at 8 m, exponent 4, visible 0.2 .. 0.6, 8 px
  PersonDetector det(p, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  EXPECT_DOUBLE_EQ(det.detectionProbability(0.0, 1.0, 50), 0.95);
  EXPECT_DOUBLE_EQ(det.detectionProbability(8.0, 1.0, 50), 0.95 / 2);
  EXPECT_DOUBLE_EQ(det.detectionProbability(4.0, 1.0, 50), 0.95 / (1.0 + 1.0 / 16.0));
  EXPECT_DOUBLE_EQ(det.detectionProbability(16.0, 1.0, 50), 0.95 / 17.0);
  // Occlusion: 0 below 0.2, linear to full at 0.6.
  EXPECT_EQ(det.detectionProbability(0.0, 0.19, 50), 0.0);
  EXPECT_DOUBLE_EQ(det.detectionProbability(0.0, 0.4, 50), 0.95 * 0.5);
  EXPECT_DOUBLE_EQ(det.detectionProbability(0.0, 0.6, 50), 0.95);
  EXPECT_DOUBLE_EQ(det.detectionProbability(0.0, 0.8, 50), 0.95);
  EXPECT_EQ(det.detectionProbability(0.0, 0.0, 50), 0.0);
  // Box height.
  EXPECT_EQ(det.detectionProbability(1.0, 1.0, 7.99), 0.0);
  EXPECT_GT(det.detectionProbability(1.0, 1.0, 8.0), 0.9);
  // Monotone in distance and visibility.
  double last = 1.0;
  for (double d = 0.0; d < 30.0; d += 0.5) {
    const double now = det.detectionProbability(d, 0.5, 30);
    EXPECT_LE(now, last);
    last = now;
  }
}

// ---------------------------------------------------------------- rates

TEST(PersonDetectorRate, FullyVisiblePersonMatchesTheLaw) {
  SceneGeometryParams g;
  World world(g);
  world.addBody(person(kPersonId, 8.0, 0.0));
  RayCaster caster(world);
  PersonDetector det(plainParams(), CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.0);
  std::vector<PersonView> views;
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_EQ(views[0].truth_id, kPersonId);
  EXPECT_EQ(views[0].visible_fraction, 1.0);
  EXPECT_FALSE(views[0].occluded);
  EXPECT_DOUBLE_EQ(views[0].distance_m, 8.0);
  const double p = det.detectionProbability(8.0, 1.0, views[0].box_height_px);
  EXPECT_DOUBLE_EQ(views[0].probability, p);
  EXPECT_NEAR(p, 0.475, 1e-12);
  const int n = 20000;
  expectBinomial(countDetections(det, caster, world, X_WC, n, kPersonId), n, p, "fully visible at 8 m");

  // Closer: the same law at 4 m.
  world.setBodyPosition(0, Eigen::Vector2d(4.0, 0.5));
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  const double p4 = det.detectionProbability(views[0].distance_m, 1.0, views[0].box_height_px);
  EXPECT_NEAR(p4, 0.95 / (1.0 + std::pow(std::hypot(4.0, 0.5) / 8.0, 4)), 1e-12);
  expectBinomial(countDetections(det, caster, world, X_WC, n, kPersonId), n, p4, "fully visible at 4 m");
}

TEST(PersonDetectorRate, HalfHiddenBehindABoxLaterally) {
  // A tall box covers exactly the sight lines with y_W > 0: the person's left half (image left) is hidden.
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kObstacle, 3.0, 0.5, 0.2, 1.0, 2.5));
  World world(g);
  const Body b = person(kPersonId, 6.0, 0.0);
  world.addBody(b);
  RayCaster caster(world);
  PersonDetector det(plainParams(), CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.0);
  std::vector<PersonView> views;
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_NEAR(views[0].visible_fraction, 0.5, 1e-12);
  EXPECT_TRUE(views[0].occluded);
  // The box is the visible (right) half: from the axis to the right silhouette edge, full height.
  const std::array<double, 4> full = sampledBox(b, X_WC, CameraIntrinsics{});
  EXPECT_NEAR(views[0].box.u_min, 0.5 * (full[0] + full[2]), 1.0);
  EXPECT_NEAR(views[0].box.u_max, full[2], 1.0);
  EXPECT_NEAR(views[0].box.v_min, full[1], 1.0);
  EXPECT_NEAR(views[0].box.v_max, full[3], 1.0);
  const double p = det.detectionProbability(6.0, 0.5, views[0].box_height_px);
  EXPECT_NEAR(p, 0.95 / (1.0 + std::pow(6.0 / 8.0, 4)) * 0.75, 1e-12);  // s(0.5) = (0.5 - 0.2) / 0.4
  EXPECT_NEAR(views[0].probability, p, 1e-12);
  const int n = 20000;
  expectBinomial(countDetections(det, caster, world, X_WC, n, kPersonId), n, p, "half hidden");
}

TEST(PersonDetectorRate, LowerPartHiddenBehindABox) {
  // Camera 1.2 m high; a box whose top (1.05 m) ends at x = 3.1 m. A sight line to a point at height z
  // on the silhouette chord (x_s = d - r^2 / d) passes below the box's top edge iff
  // z < 1.2 - 0.15 x_s / 3.1: the legs and hips are hidden.
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kObstacle, 3.0, 0.0, 0.2, 3.0, 1.05));
  World world(g);
  const double d = 6.0, r = 0.25, h = 1.75;
  const Body b = person(kPersonId, d, 0.0, BodyShape::kCylinder, r, h);
  world.addBody(b);
  RayCaster caster(world);
  PersonDetectorParams params = plainParams();
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.2);
  std::vector<PersonView> views;
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  const double x_s = d - r * r / d;
  const double z_occ = 1.2 - 0.15 * x_s / 3.1;
  const double f = (h - z_occ) / h;
  EXPECT_NEAR(f, 0.48, 0.01);
  EXPECT_NEAR(views[0].visible_fraction, f, 1.0 / params.visibility_grid_rows);
  // The bottom edge is where the occlusion line projects (within a grid row, ~1.5 px here, + 1 px).
  const double v_occ = CameraIntrinsics{}.fy * (1.2 - z_occ) / x_s + CameraIntrinsics{}.cy;
  const double row_px = CameraIntrinsics{}.fy * h / params.visibility_grid_rows / x_s;
  EXPECT_NEAR(views[0].box.v_max, v_occ, row_px + 1.0);
  EXPECT_NEAR(views[0].box.v_min, sampledBox(b, X_WC, CameraIntrinsics{})[1], 1.0);
  const double p = det.detectionProbability(d, views[0].visible_fraction, views[0].box_height_px);
  EXPECT_GT(p, 0.3);
  EXPECT_LT(p, 0.9);
  const int n = 20000;
  expectBinomial(countDetections(det, caster, world, X_WC, n, kPersonId), n, p, "lower part hidden");
}

TEST(PersonDetectorRate, NeverWhenOccludedBehindOrOutsideTheView) {
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kWall, 3.0, 0.0, 0.2, 4.0, 3.0));
  World world(g);
  world.addBody(person(kPersonId, 6.0, 0.0));         // behind the wall
  world.addBody(person(kPersonId + 1, -4.0, 0.0));    // behind the camera
  world.addBody(person(kPersonId + 2, 0.5, 4.0));     // 83 deg to the left, outside the 85 deg field of view
  world.addBody(person(kPersonId + 3, 1.5, -0.2, BodyShape::kCapsule));  // in view; beyond a 1.2 m range
  RayCaster caster(world);
  PersonDetectorParams params = plainParams();
  params.detection_probability = 1.0;
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.0);
  std::vector<PersonView> views;
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 2u);  // the hidden one and the near capsule; never the ones behind or outside
  EXPECT_EQ(views[0].truth_id, kPersonId);
  EXPECT_EQ(views[0].visible_fraction, 0.0);
  EXPECT_EQ(views[0].probability, 0.0);
  EXPECT_EQ(views[1].truth_id, kPersonId + 3);
  EXPECT_GT(views[1].probability, 0.5);
  DetectionFrame out;
  int near_hits = 0;
  for (int i = 0; i < 2000; ++i) {
    det.detect(caster, world, X_WC, 20.0, i, out);
    for (const Detection2D& d : out.detections) {
      EXPECT_EQ(d.truth_id, kPersonId + 3);
      ++near_hits;
    }
  }
  EXPECT_GT(near_hits, 1000);
  // With a 1.2 m range even the capsule (axis 1.51 m away, surface 1.26 m) is out of reach.
  det.observe(caster, world, X_WC, 1.2, views);
  EXPECT_TRUE(views.empty());
  for (int i = 0; i < 100; ++i) {
    det.detect(caster, world, X_WC, 1.2, i, out);
    EXPECT_TRUE(out.detections.empty());
  }
}

TEST(PersonDetectorRate, FalsePositivesArePoissonWithTheConfiguredMean) {
  SceneGeometryParams g;
  World world(g);
  RayCaster caster(world);
  const CameraIntrinsics K;
  for (const double lambda : {0.02, 1.5}) {
    PersonDetectorParams params;
    params.false_positives_per_frame = lambda;
    params.nms_iou_threshold = 1.0;  // count every drawn box
    PersonDetector det(params, K, kSeed, "sensors/detector/front");
    const int n = 20000;
    double sum = 0.0, sum2 = 0.0;
    DetectionFrame out;
    for (int i = 0; i < n; ++i) {
      det.detect(caster, world, cameraAt(0, 0, 1.0), 20.0, i, out);
      const double k = static_cast<double>(out.detections.size());
      sum += k;
      sum2 += k * k;
      for (const Detection2D& d : out.detections) {
        EXPECT_EQ(d.truth_id, -1);
        EXPECT_EQ(d.class_id, kPersonClassId);
        EXPECT_GE(d.u_min, -0.5f);
        EXPECT_LE(d.u_max, K.width - 0.5f);
        EXPECT_GE(d.v_min, -0.5f);
        EXPECT_LE(d.v_max, K.height - 0.5f);
        const double h = static_cast<double>(d.v_max) - d.v_min;
        EXPECT_GE(h, params.min_box_height_px - 1e-4);
        EXPECT_NEAR((d.u_max - d.u_min) / h, params.false_positive_aspect_ratio, 1e-4);
        EXPECT_GE(d.score, params.score_threshold);
        EXPECT_LE(d.score, 1.0f);
      }
    }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, lambda, 4.0 * std::sqrt(lambda / n)) << "lambda " << lambda;
    EXPECT_NEAR(var, lambda, 4.0 * std::sqrt((lambda + 2.0 * lambda * lambda) / n)) << "lambda " << lambda;
  }
}

TEST(PersonDetectorRate, NonMaximumSuppressionLeavesNoHeavyOverlap) {
  SceneGeometryParams g;
  World world(g);
  RayCaster caster(world);
  PersonDetectorParams params;
  params.false_positives_per_frame = 8.0;
  params.false_positive_aspect_ratio = 1.0;
  params.min_box_height_px = 60;  // big boxes overlap often
  params.nms_iou_threshold = 0.5;
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  params.nms_iou_threshold = 1.0;
  PersonDetector all(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  auto iou = [](const Detection2D& a, const Detection2D& b) {
    const double w = std::min(a.u_max, b.u_max) - std::max(a.u_min, b.u_min);
    const double h = std::min(a.v_max, b.v_max) - std::max(a.v_min, b.v_min);
    if (w <= 0 || h <= 0) return 0.0;
    const double areas = (a.u_max - a.u_min) * (a.v_max - a.v_min) + (b.u_max - b.u_min) * (b.v_max - b.v_min);
    return w * h / (areas - w * h);
  };
  DetectionFrame out, out_all;
  int suppressed = 0;
  for (int i = 0; i < 500; ++i) {
    det.detect(caster, world, cameraAt(0, 0, 1.0), 20.0, i, out);
    all.detect(caster, world, cameraAt(0, 0, 1.0), 20.0, i, out_all);
    ASSERT_LE(out.detections.size(), out_all.detections.size());
    suppressed += static_cast<int>(out_all.detections.size() - out.detections.size());
    for (std::size_t a = 0; a < out.detections.size(); ++a) {
      if (a > 0) {
        EXPECT_GE(out.detections[a - 1].score, out.detections[a].score);
      }
      for (std::size_t b = a + 1; b < out.detections.size(); ++b)
        EXPECT_LE(iou(out.detections[a], out.detections[b]), 0.5 + 1e-6);
    }
  }
  EXPECT_GT(suppressed, 100);  // the test would not notice a missing NMS otherwise
}

// ---------------------------------------------------------------- boxes

TEST(PersonDetectorBox, MatchesTheAnalyticProjection) {
  SceneGeometryParams g;
  World world(g);
  const CameraIntrinsics K;
  world.addBody(person(kPersonId, 4.0, 0.0));
  RayCaster caster(world);
  PersonDetectorParams params = plainParams();
  params.detection_probability = 1.0;
  params.range_half_m = 1e4;
  PersonDetector det(params, K, kSeed, "sensors/detector/front");
  struct Case {
    double x, y;
    BodyShape shape;
    Pose3 X_WC;
  };
  const std::vector<Case> cases = {
      {4.0, 0.0, BodyShape::kCylinder, cameraAt(0, 0, 1.0)},
      {5.0, 1.5, BodyShape::kCylinder, cameraAt(0, 0, 0.45, 0.0, deg2rad(10))},
      {3.5, -1.0, BodyShape::kCapsule, cameraAt(0, 0, 0.45, 0.0, deg2rad(10))},
      {2.0, 4.0, BodyShape::kCapsule, cameraAt(0.2, 0.3, 0.8, deg2rad(60), deg2rad(-5))},
      {-3.0, -3.0, BodyShape::kCylinder, cameraAt(0, 0, 0.45, deg2rad(-135), deg2rad(10))},
  };
  DetectionFrame out;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    World w(g);
    const Body b = person(kPersonId, cases[c].x, cases[c].y, cases[c].shape);
    w.addBody(b);
    RayCaster cast(w);
    det.detect(cast, w, cases[c].X_WC, 20.0, static_cast<TimeNs>(c), out);
    ASSERT_EQ(out.detections.size(), 1u) << "case " << c;
    const Detection2D& d = out.detections[0];
    EXPECT_EQ(d.truth_id, kPersonId);
    EXPECT_EQ(d.class_id, kPersonClassId);
    EXPECT_EQ(out.t_ns, static_cast<TimeNs>(c));
    ASSERT_EQ(det.lastViews().size(), 1u);
    EXPECT_EQ(det.lastViews()[0].visible_fraction, 1.0) << "case " << c;
    const std::array<double, 4> ref = sampledBox(b, cases[c].X_WC, K);
    ASSERT_GT(ref[0], -0.5) << "case " << c << " must lie inside the image";
    ASSERT_LT(ref[3], K.height - 0.5) << "case " << c;
    EXPECT_NEAR(d.u_min, ref[0], 0.05) << "case " << c;
    EXPECT_NEAR(d.v_min, ref[1], 0.05) << "case " << c;
    EXPECT_NEAR(d.u_max, ref[2], 0.05) << "case " << c;
    EXPECT_NEAR(d.v_max, ref[3], 0.05) << "case " << c;
  }
}

TEST(PersonDetectorBox, ClippedAtTheImageBorderAndTruncationLowersVisibility) {
  // 1.2 m in front of a camera 0.45 m high pitched 10 deg down: the head is above the image.
  SceneGeometryParams g;
  World world(g);
  const CameraIntrinsics K;
  const Body b = person(kPersonId, 1.2, 0.0, BodyShape::kCylinder);
  world.addBody(b);
  RayCaster caster(world);
  PersonDetector det(plainParams(), K, kSeed, "sensors/detector/front");
  std::vector<PersonView> views;
  const Pose3 X_WC = cameraAt(0, 0, 0.45, 0.0, deg2rad(10));
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_FALSE(views[0].occluded);
  EXPECT_EQ(views[0].box.v_min, -0.5f);
  // The box is the part inside the image: narrower than the clipped box of the whole body, whose
  // head (nearer to a camera looking down) projects wider above the image.
  const std::array<double, 4> ref = sampledBoxInImage(b, X_WC, K);
  const std::array<double, 4> whole = sampledBox(b, X_WC, K);
  EXPECT_LT(whole[0], ref[0] - 3.0);
  EXPECT_NEAR(views[0].box.u_min, ref[0], 1.0);
  EXPECT_NEAR(views[0].box.u_max, ref[2], 1.0);
  EXPECT_NEAR(views[0].box.v_max, ref[3], 0.05);
  // Visible share = silhouette rows below the image's top edge (row -0.5, atan(60 / 88) = 34.3 deg
  // above the axis, 24.3 deg above the horizon): z_top = 0.45 + tan(24.3 deg) x_s on the chord.
  const double x_s = 1.2 - 0.25 * 0.25 / 1.2;
  const double z_top = 0.45 + std::tan(std::atan(60.0 / 88.0) - deg2rad(10)) * x_s;
  EXPECT_NEAR(views[0].visible_fraction, z_top / 1.75, 1.0 / 16 + 0.02);
  EXPECT_LT(views[0].visible_fraction, 0.75);
}

TEST(PersonDetectorBox, BodyStraddlingTheCameraPlane) {
  // A person beside the camera, partly behind its image plane: no bounded projection exists; the box
  // is the visible samples' extent, inside the image, at the image's left edge (the person is on the left).
  SceneGeometryParams g;
  World world(g);
  const CameraIntrinsics K;
  world.addBody(person(kPersonId, 0.15, 0.3, BodyShape::kCapsule));  // spans x = -0.1 .. 0.4 m
  RayCaster caster(world);
  PersonDetector det(plainParams(), K, kSeed, "sensors/detector/front");
  std::vector<PersonView> views;
  det.observe(caster, world, cameraAt(0, 0, 1.0), 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_GT(views[0].visible_fraction, 0.0);
  EXPECT_LT(views[0].visible_fraction, 0.5);
  EXPECT_FALSE(views[0].occluded);
  const Detection2D& b = views[0].box;
  EXPECT_GE(b.u_min, -0.5f);
  EXPECT_LT(b.u_min, 10.0f);
  EXPECT_LT(b.u_max, K.cx);
  EXPECT_GE(b.v_min, -0.5f);
  EXPECT_LE(b.v_max, K.height - 0.5f);
  EXPECT_LT(b.u_min, b.u_max);
  EXPECT_LT(b.v_min, b.v_max);
}

TEST(PersonDetectorBox, JitterStdMatches) {
  SceneGeometryParams g;
  World world(g);
  const Body b = person(kPersonId, 4.0, 0.0);
  world.addBody(b);
  RayCaster caster(world);
  PersonDetectorParams params = plainParams();
  params.box_jitter_std = 0.05;
  params.detection_probability = 1.0;
  params.range_half_m = 1e4;
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.0);
  std::vector<PersonView> views;
  det.observe(caster, world, X_WC, 20.0, views);
  ASSERT_EQ(views.size(), 1u);
  const Detection2D truth = views[0].box;
  const double w = truth.u_max - truth.u_min, h = truth.v_max - truth.v_min;
  const int n = 10000;
  double sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0};
  DetectionFrame out;
  int got = 0;
  for (int i = 0; i < n; ++i) {
    det.detect(caster, world, X_WC, 20.0, i, out);
    if (out.detections.empty()) continue;
    ++got;
    const Detection2D& d = out.detections[0];
    const double e[4] = {(d.u_min - truth.u_min) / w, (d.v_min - truth.v_min) / h, (d.u_max - truth.u_max) / w,
                         (d.v_max - truth.v_max) / h};
    for (int k = 0; k < 4; ++k) {
      sum[k] += e[k];
      sum2[k] += e[k] * e[k];
    }
  }
  EXPECT_GE(got, n - 1);  // P = 1 / (1 + (4 / 1e4)^4): every frame
  for (int k = 0; k < 4; ++k) {
    const double mean = sum[k] / got, sd = std::sqrt(sum2[k] / got - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4.0 * 0.05 / std::sqrt(got)) << "edge " << k;
    EXPECT_NEAR(sd, 0.05, 4.0 * 0.05 / std::sqrt(2.0 * got)) << "edge " << k;
  }
}

// ---------------------------------------------------------------- scores

/// Mean of N(mu, s^2) truncated to [a, b].
double truncatedMean(double mu, double s, double a, double b) {
  const auto pdf = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); };
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  const double al = (a - mu) / s, be = (b - mu) / s;
  return mu + s * (pdf(al) - pdf(be)) / (cdf(be) - cdf(al));
}

TEST(PersonDetectorScore, TruncatedNormalsAboveTheThreshold) {
  SceneGeometryParams g;
  World world(g);
  world.addBody(person(kPersonId, 3.0, 0.0));
  RayCaster caster(world);
  PersonDetectorParams params;
  params.false_positives_per_frame = 1.0;
  params.false_positive_score_mean = 0.3;  // well into the truncation at 0.25
  params.nms_iou_threshold = 1.0;
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  const Pose3 X_WC = cameraAt(0, 0, 1.0);
  DetectionFrame out;
  double tp_sum = 0, fp_sum = 0;
  int tp = 0, fp = 0;
  for (int i = 0; i < 20000; ++i) {
    det.detect(caster, world, X_WC, 20.0, i, out);
    for (const Detection2D& d : out.detections) {
      ASSERT_GE(d.score, 0.25f);
      ASSERT_LE(d.score, 1.0f);
      if (d.truth_id == kPersonId) {
        tp_sum += d.score;
        ++tp;
      } else {
        fp_sum += d.score;
        ++fp;
      }
    }
  }
  ASSERT_EQ(det.lastViews().size(), 1u);
  const double quality = det.lastViews()[0].probability / params.detection_probability;
  const double tp_mu = 0.3 + (0.8 - 0.3) * quality;
  const double tp_ref = truncatedMean(tp_mu, 0.1, 0.25, 1.0), fp_ref = truncatedMean(0.3, 0.1, 0.25, 1.0);
  // The truncated std is below the untruncated 0.1, so 4 * 0.1 / sqrt(n) is a safe band.
  EXPECT_NEAR(tp_sum / tp, tp_ref, 4.0 * 0.1 / std::sqrt(tp));
  EXPECT_NEAR(fp_sum / fp, fp_ref, 4.0 * 0.1 / std::sqrt(fp));
  EXPECT_GT(fp_ref, 0.33);  // the truncation matters here
}

// ---------------------------------------------------------------- determinism, switches, params

TEST(PersonDetector, DeterministicPerSeedAndStream) {
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kObstacle, 3.0, 0.5, 0.2, 1.0, 2.5));
  World world(g);
  for (int i = 0; i < 6; ++i) world.addBody(person(kPersonId + i, 3.0 + i, -1.5 + 0.6 * i, BodyShape::kCapsule));
  RayCaster caster(world);
  PersonDetectorParams params;
  params.false_positives_per_frame = 0.5;
  auto run = [&](std::uint64_t seed, const char* stream) {
    PersonDetector det(params, CameraIntrinsics{}, seed, stream);
    std::vector<Detection2D> all;
    DetectionFrame out;
    for (int i = 0; i < 200; ++i) {
      det.detect(caster, world, cameraAt(0, 0, 0.45, 0.0, deg2rad(10)), 20.0, i, out);
      all.insert(all.end(), out.detections.begin(), out.detections.end());
    }
    return all;
  };
  const auto a = run(kSeed, "sensors/detector/front"), b = run(kSeed, "sensors/detector/front");
  const auto c = run(kSeed + 1, "sensors/detector/front"), d = run(kSeed, "sensors/detector/left");
  auto same = [](const std::vector<Detection2D>& x, const std::vector<Detection2D>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].u_min != y[i].u_min || x[i].v_min != y[i].v_min || x[i].u_max != y[i].u_max ||
          x[i].v_max != y[i].v_max || x[i].score != y[i].score || x[i].truth_id != y[i].truth_id)
        return false;
    return true;
  };
  ASSERT_GT(a.size(), 200u);
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, c));
  EXPECT_FALSE(same(a, d));
}

TEST(PersonDetector, DisabledGivesNothing) {
  SceneGeometryParams g;
  World world(g);
  world.addBody(person(kPersonId, 3.0, 0.0));
  RayCaster caster(world);
  PersonDetectorParams params;
  params.enabled = false;
  params.false_positives_per_frame = 5.0;
  PersonDetector det(params, CameraIntrinsics{}, kSeed, "sensors/detector/front");
  DetectionFrame out;
  out.camera = 3;
  out.detections.resize(2);
  det.detect(caster, world, cameraAt(0, 0, 1.0), 20.0, 77, out);
  EXPECT_TRUE(out.detections.empty());
  EXPECT_EQ(out.t_ns, 77);
  EXPECT_EQ(out.camera, 3);  // left to the caller
}

TEST(PersonDetector, OtherPeopleOccludeAndNonPersonBodiesAreNotDetected) {
  SceneGeometryParams g;
  World world(g);
  world.addBody(person(kPersonId, 3.0, 0.0));      // in front
  world.addBody(person(kPersonId + 1, 6.0, 0.0));  // right behind the first
  Body pole = person(kPersonId + 2, 5.0, 1.5);
  pole.semantic_class = SemanticClass::kObstacle;
  world.addBody(pole);
  RayCaster caster(world);
  PersonDetector det(plainParams(), CameraIntrinsics{}, kSeed, "sensors/detector/front");
  std::vector<PersonView> views;
  det.observe(caster, world, cameraAt(0, 0, 1.0), 20.0, views);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].visible_fraction, 1.0);
  EXPECT_EQ(views[1].truth_id, kPersonId + 1);
  // The near person (4.8 deg half-width) covers the far one (2.4 deg) entirely: sight lines to the
  // far one's top (1.75 m at 6 m) pass the near one at 1.32 m, below its top.
  EXPECT_EQ(views[1].visible_fraction, 0.0);
  EXPECT_TRUE(views[1].occluded);
}

TEST(PersonDetectorParams, ExactErrors) {
  const CameraIntrinsics K;
  auto make = [&](const PersonDetectorParams& p) { PersonDetector d(p, K, 1, "x"); };
  PersonDetectorParams p;
  p.detection_probability = 1.5;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "detection_probability: expected a number in [0, 1], got 1.5");
  p = PersonDetectorParams{};
  p.range_half_m = 0;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "range_half_m: expected a number > 0, got 0");
  p = PersonDetectorParams{};
  p.min_visible_fraction = 0.7;
  EXPECT_EQ(paramErrorOf([&] { make(p); }),
            "min_visible_fraction: expected a number < full_visible_fraction (0.6), got 0.7");
  p = PersonDetectorParams{};
  p.full_visible_fraction = 0;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "full_visible_fraction: expected a number in (0, 1], got 0");
  p = PersonDetectorParams{};
  p.false_positives_per_frame = -0.1;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "false_positives_per_frame: expected a number in [0, 20], got -0.1");
  p = PersonDetectorParams{};
  p.score_threshold = 1;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "score_threshold: expected a number in [0, 0.99], got 1");
  p = PersonDetectorParams{};
  p.visibility_grid_rows = 0;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "visibility_grid_rows: expected an integer in [1, 128], got 0");
  p = PersonDetectorParams{};
  p.latency_s = -1;
  EXPECT_EQ(paramErrorOf([&] { make(p); }), "latency_s: expected a number in [0, 10], got -1");
  CameraIntrinsics bad;
  bad.fx = 0;
  EXPECT_EQ(paramErrorOf([&] { PersonDetector d(PersonDetectorParams{}, bad, 1, "x"); }),
            "intrinsics.fx: expected a number > 0, got 0");
}

TEST(PersonDetectorParams, ReadFromTheDetectorSection) {
  const YAML::Node doc = YAML::Load(R"(
detector:
  latency_s: 0.08
  detection_probability: 0.9
  range_half_m: 6
  false_positives_per_frame: 0.1
  nms_iou_threshold: 1
)");
  const experiments::Origins origins("scene.yaml");
  PersonDetectorParams p;
  experiments::readParams(doc["detector"], "detector", origins, p);
  EXPECT_EQ(p.latency_s, 0.08);
  EXPECT_EQ(p.detection_probability, 0.9);
  EXPECT_EQ(p.range_half_m, 6);
  EXPECT_EQ(p.false_positives_per_frame, 0.1);
  EXPECT_EQ(p.nms_iou_threshold, 1);
  EXPECT_EQ(p.min_visible_fraction, 0.2);  // default kept
  const YAML::Node bad = YAML::Load("detection_probabilty: 0.9\n");
  PersonDetectorParams q;
  try {
    experiments::readParams(bad, "detector", origins, q);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean detector.detection_probability?"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------- the robot's four cameras

/// The largest detection probability over the default rig's four cameras of a person standing at
/// `bearing_deg` from the base's heading, `distance_m` from its centre (robot at the origin).
double rigProbability(double bearing_deg, double distance_m) {
  SceneGeometryParams g;
  World world(g);
  const double b = bearing_deg * kPi / 180.0;
  world.addBody(person(kPersonId, distance_m * std::cos(b), distance_m * std::sin(b)));
  RayCaster caster(world);
  const DepthCameraRigParams rig;
  double best = 0.0;
  std::vector<PersonView> views;
  for (const DepthCamera& cam : makeDepthCameraRig(rig, kSeed)) {
    PersonDetector det(plainParams(), cam.params().intrinsics, kSeed, "sensors/detector/rig");
    det.observe(caster, world, cam.X_RC(), cam.params().max_range_m, views);
    for (const PersonView& v : views) best = std::max(best, v.probability);
  }
  return best;
}

// The default rig (four 85 deg cameras at the body's edges, 90 deg apart) leaves a blind wedge on each
// diagonal that the mounts' offsets widen near the base: a person at 45 deg is never detected from 1 m to
// 3 m (in neither image is a fifth of the silhouette visible), one ahead or beside it at 2 m is.
TEST(PersonDetectorRig, TheDefaultRigMissesTheBaseDiagonals) {
  for (const double r : {1.0, 1.5, 2.0, 3.0}) {
    SCOPED_TRACE(r);
    EXPECT_EQ(rigProbability(45.0, r), 0.0);
    EXPECT_EQ(rigProbability(-45.0, r), 0.0);
    EXPECT_EQ(rigProbability(135.0, r), 0.0);
  }
  EXPECT_GT(rigProbability(0.0, 2.0), 0.9);
  EXPECT_GT(rigProbability(90.0, 2.0), 0.9);
  EXPECT_GT(rigProbability(65.0, 2.0), 0.9);
}

}  // namespace
}  // namespace leash::sim
