#include "leash/perception/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "leash/core/angles.h"

namespace leash::perception {

BoxBearing boxBearing(const Detection2D& box, const CameraInfo& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  const auto bearing = [&](double u) {
    const Eigen::Vector3d d_R = camera.X_RC.rotate(k.pixelRay(u, k.cy));
    return std::atan2(d_R.y(), d_R.x());
  };
  BoxBearing b;
  b.centre_rad = bearing(0.5 * (static_cast<double>(box.u_min) + static_cast<double>(box.u_max)));
  b.left_rad = bearing(box.u_min);
  b.right_rad = bearing(box.u_max);
  return b;
}

bool validBox(const Detection2D& box) {
  return std::isfinite(box.u_min) && std::isfinite(box.u_max) && std::isfinite(box.v_min) && std::isfinite(box.v_max) &&
         std::isfinite(box.score) && box.u_min < box.u_max && box.v_min < box.v_max && box.class_id == kPersonClassId;
}

double angleToBox(const BoxBearing& b, double bearing_rad) {
  const double width = wrapToPi(b.left_rad - b.right_rad);
  const double from_right = wrapToPi(bearing_rad - b.right_rad);
  if (width >= 0.0 && from_right >= 0.0 && from_right <= width) return 0.0;
  return std::min(std::abs(angleDiff(bearing_rad, b.left_rad)), std::abs(angleDiff(bearing_rad, b.right_rad)));
}

std::optional<BoxChoice> selectBoxByBearing(const std::vector<DetectionFrame>& frames, const SensorSuite& suite,
                                            double bearing_R, double gate_rad, double min_score) {
  std::optional<BoxChoice> best;
  if (!std::isfinite(bearing_R)) return best;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const DetectionFrame& frame = frames[f];
    if (frame.camera < 0 || static_cast<std::size_t>(frame.camera) >= suite.cameras.size()) continue;
    const CameraInfo& cam = suite.cameras[static_cast<std::size_t>(frame.camera)];
    for (std::size_t d = 0; d < frame.detections.size(); ++d) {
      const Detection2D& box = frame.detections[d];
      if (!validBox(box) || box.score < min_score) continue;
      const BoxBearing b = boxBearing(box, cam);
      if (angleToBox(b, bearing_R) > gate_rad) continue;
      const double offset = std::abs(angleDiff(bearing_R, b.centre_rad));
      if (!best || offset < best->offset_rad) best = BoxChoice{f, d, offset};
    }
  }
  return best;
}

Cloud scanInFrame(const LidarScan& scan, const Pose3& X_OL) {
  Cloud out;
  out.reserve(scan.points.size());
  const Eigen::Matrix3f R = X_OL.R.cast<float>();
  const Eigen::Vector3f t = X_OL.p.cast<float>();
  for (const LidarPoint& pt : scan.points) {
    if (!pt.valid || !std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
    out.push_back(R * Eigen::Vector3f(pt.x, pt.y, pt.z) + t);
  }
  return out;
}

std::vector<int> frustumIndices(const Cloud& cloud_O, const Pose3& X_OC, const CameraIntrinsics& k,
                                const Detection2D& box, double margin_px, double max_range_m) {
  std::vector<int> out;
  if (!validBox(box)) return out;
  const Pose3 X_CO = X_OC.inverse();
  const Eigen::Matrix3f R = X_CO.R.cast<float>();
  const Eigen::Vector3f t = X_CO.p.cast<float>();
  const double u0 = box.u_min - margin_px, u1 = box.u_max + margin_px;
  const double v0 = box.v_min - margin_px, v1 = box.v_max + margin_px;
  const float r2 = static_cast<float>(max_range_m * max_range_m);
  for (std::size_t i = 0; i < cloud_O.size(); ++i) {
    const Eigen::Vector3f p = R * cloud_O[i] + t;
    if (!(p.z() > 0.0f) || p.squaredNorm() > r2) continue;
    const double u = k.fx * p.x() / p.z() + k.cx;
    const double v = k.fy * p.y() / p.z() + k.cy;
    if (u >= u0 && u <= u1 && v >= v0 && v <= v1) out.push_back(static_cast<int>(i));
  }
  return out;
}

Eigen::Vector2d bodyCentre(const Cloud& points, const std::vector<int>& indices, const Eigen::Vector3d& lidar_O,
                           double surface_to_centre_m) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  if (indices.empty()) return c;
  for (int i : indices) c += points[static_cast<std::size_t>(i)].head<2>().cast<double>();
  c /= static_cast<double>(indices.size());
  const Eigen::Vector2d los = c - lidar_O.head<2>();
  if (los.norm() > 1e-9) c += surface_to_centre_m * los.normalized();
  return c;
}

std::vector<LeaderHypothesis> hypothesesFromBox(const Cloud& cloud_O, TimeNs t_ns, const Eigen::Vector3d& lidar_O,
                                                const Pose3& X_OC, const CameraIntrinsics& intrinsics,
                                                const Detection2D& box, const HypothesisParams& params) {
  std::vector<LeaderHypothesis> out;
  const std::vector<int> in_box = frustumIndices(cloud_O, X_OC, intrinsics, box, params.box_margin_px, params.max_range_m);
  if (in_box.size() < static_cast<std::size_t>(params.min_cluster_points)) return out;
  Cloud frustum;
  frustum.reserve(in_box.size());
  for (int i : in_box)
    if (cloud_O[static_cast<std::size_t>(i)].z() >= params.ground_band_m) frustum.push_back(cloud_O[static_cast<std::size_t>(i)]);
  const PlaneRemoval planes = removeLargePlanes(frustum, params.planes);
  const auto clusters = euclideanClusters(frustum, planes.kept, params.cluster_tolerance_m, params.min_cluster_points);
  const Eigen::Vector3f cam = X_OC.p.cast<float>();
  std::vector<float> d;
  for (const auto& c : clusters) {
    float top = -std::numeric_limits<float>::max();
    d.clear();
    for (int i : c) {
      top = std::max(top, frustum[static_cast<std::size_t>(i)].z());
      d.push_back((frustum[static_cast<std::size_t>(i)] - cam).norm());
    }
    if (top < params.min_height_m) continue;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    LeaderHypothesis h;
    h.t_ns = t_ns;
    h.range_m = d[d.size() / 2];
    h.p_O = bodyCentre(frustum, c, lidar_O, params.surface_to_centre_m);
    h.points_O.reserve(c.size());
    for (int i : c) h.points_O.push_back(frustum[static_cast<std::size_t>(i)]);
    out.push_back(std::move(h));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.range_m < b.range_m; });
  return out;
}

std::optional<LeaderHypothesis> hypothesisFromBox(const Cloud& cloud_O, TimeNs t_ns, const Eigen::Vector3d& lidar_O,
                                                  const Pose3& X_OC, const CameraIntrinsics& intrinsics,
                                                  const Detection2D& box, const HypothesisParams& params) {
  auto all = hypothesesFromBox(cloud_O, t_ns, lidar_O, X_OC, intrinsics, box, params);
  if (all.empty()) return std::nullopt;
  return std::move(all.front());
}

}  // namespace leash::perception
