#include "leash/mapping/person_boxes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "leash/mapping/occupancy_map.h"

namespace leash::mapping {
namespace {

void checkImage(const DepthImage& image, const CameraIntrinsics& in, const char* who) {
  if (image.width != in.width || image.height != in.height ||
      image.depth_m.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw std::invalid_argument(std::string(who) + ": depth image of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " pixels with " + std::to_string(image.depth_m.size()) +
                                " values does not match the camera's " + std::to_string(in.width) + " x " +
                                std::to_string(in.height));
}

}  // namespace

std::optional<Box3> personBox(const Detection2D& detection, const DepthImage& image, const CameraInfo& camera,
                              const Pose3& X_MC, const PersonBoxParams& params, const OccupancyMap* static_map) {
  params.validate();
  const CameraIntrinsics& in = camera.intrinsics;
  checkImage(image, in, "personBox");
  if (!std::isfinite(detection.u_min) || !std::isfinite(detection.u_max) || !std::isfinite(detection.v_min) ||
      !std::isfinite(detection.v_max))
    return std::nullopt;
  // The central part of the box, as pixel centres inside it.
  const double du = 0.5 * (1.0 - params.center_fraction) * (detection.u_max - detection.u_min);
  const double dv = 0.5 * (1.0 - params.center_fraction) * (detection.v_max - detection.v_min);
  const double u_lo = std::max(0.0, std::ceil(detection.u_min + du));
  const double u_hi = std::min<double>(in.width - 1, std::floor(detection.u_max - du));
  const double v_lo = std::max(0.0, std::ceil(detection.v_min + dv));
  const double v_hi = std::min<double>(in.height - 1, std::floor(detection.v_max - dv));
  if (!(u_lo <= u_hi && v_lo <= v_hi)) return std::nullopt;
  std::vector<float> depths, on_map;
  const float z_lo = static_cast<float>(std::max(camera.min_range_m, 1e-3));
  const float z_hi = static_cast<float>(params.max_range_m);
  for (int v = static_cast<int>(v_lo); v <= static_cast<int>(v_hi); ++v)
    for (int u = static_cast<int>(u_lo); u <= static_cast<int>(u_hi); ++u) {
      const float d = image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                                    static_cast<std::size_t>(u)];
      if (!(d >= z_lo && d <= z_hi)) continue;
      if (static_map &&
          static_map->logOdds(X_MC * (in.pixelRay(u, v) * static_cast<double>(d))) >= params.occluder_log_odds)
        on_map.push_back(d);
      else
        depths.push_back(d);
    }
  if (static_cast<int>(depths.size()) < params.min_valid_pixels) depths.insert(depths.end(), on_map.begin(), on_map.end());
  if (static_cast<int>(depths.size()) < params.min_valid_pixels) return std::nullopt;
  const auto mid = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
  std::nth_element(depths.begin(), mid, depths.end());
  const double median = *mid;
  // The frustum slice of the whole 2D box between the near and far depth, as a hull in M.
  const double z0 = std::max(median - params.depth_front_m, 1e-3), z1 = median + params.depth_back_m;
  Box3 box;
  box.min_M = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  box.max_M = -box.min_M;
  for (int k = 0; k < 8; ++k) {
    const double u = (k & 1) ? detection.u_max : detection.u_min;
    const double v = (k & 2) ? detection.v_max : detection.v_min;
    const double z = (k & 4) ? z1 : z0;
    const Eigen::Vector3d p = X_MC * Eigen::Vector3d((u - in.cx) / in.fx * z, (v - in.cy) / in.fy * z, z);
    box.min_M = box.min_M.cwiseMin(p);
    box.max_M = box.max_M.cwiseMax(p);
  }
  box.min_M.array() -= params.padding_m;
  box.max_M.array() += params.padding_m;
  return box;
}

std::vector<Box3> personBoxes(const DetectionFrame& detections, const DepthImage& image, const CameraInfo& camera,
                              const Pose3& X_MC, const PersonBoxParams& params, const OccupancyMap* static_map) {
  std::vector<Box3> boxes;
  for (const Detection2D& d : detections.detections) {
    if (d.class_id != kPersonClassId) continue;
    if (const std::optional<Box3> box = personBox(d, image, camera, X_MC, params, static_map)) boxes.push_back(*box);
  }
  return boxes;
}

int maskBoxes(DepthImage& image, const CameraIntrinsics& in, const Pose3& X_MC, const std::vector<Box3>& boxes) {
  checkImage(image, in, "maskBoxes");
  int cleared = 0;
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      float& d = image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width) +
                               static_cast<std::size_t>(u)];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const Eigen::Vector3d p = X_MC * Eigen::Vector3d((u - in.cx) / in.fx * d, (v - in.cy) / in.fy * d, d);
      for (const Box3& box : boxes)
        if (box.contains(p)) {
          d = 0.0f;
          ++cleared;
          break;
        }
    }
  return cleared;
}

}  // namespace leash::mapping
