#include "synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "leash/core/rng.h"

namespace leash::mapping::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double rayBox(const SceneBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0.0, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < b.min[a] || o[a] > b.max[a]) return kInf;
      continue;
    }
    double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > 0.0 ? t0 : kInf;
}

double rayCylinder(const SceneCylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = kInf;
  const Eigen::Vector2d oc = o.head<2>() - c.axis, dx = d.head<2>();
  const double a = dx.squaredNorm(), b = 2 * oc.dot(dx), cc = oc.squaredNorm() - c.radius_m * c.radius_m;
  if (a > 1e-15) {
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0) {
      for (const double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)}) {
        const double z = o.z() + t * d.z();
        if (t > 0 && z >= c.z_min_m && z <= c.z_max_m) best = std::min(best, t);
      }
    }
  }
  if (std::abs(d.z()) > 1e-15)
    for (const double zc : {c.z_min_m, c.z_max_m}) {
      const double t = (zc - o.z()) / d.z();
      if (t > 0 && (o.head<2>() + t * dx - c.axis).norm() <= c.radius_m) best = std::min(best, t);
    }
  return best;
}

}  // namespace

double Scene::castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  double best = kInf;
  if (ground && d.z() < 0 && o.z() > 0) best = -o.z() / d.z();
  for (const SceneBox& b : boxes) best = std::min(best, rayBox(b, o, d));
  for (const SceneCylinder& c : cylinders) best = std::min(best, rayCylinder(c, o, d));
  return best;
}

double Scene::distance(const Eigen::Vector3d& p) const {
  double best = ground ? std::abs(p.z()) : kInf;
  for (const SceneBox& b : boxes) {
    const Eigen::Vector3d outside = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
    best = std::min(best, outside.norm());
  }
  for (const SceneCylinder& c : cylinders) {
    const double radial = std::max(0.0, (p.head<2>() - c.axis).norm() - c.radius_m);
    const double axial = std::max({0.0, c.z_min_m - p.z(), p.z() - c.z_max_m});
    best = std::min(best, std::hypot(radial, axial));
  }
  return best;
}

bool Scene::inside(const Eigen::Vector3d& p) const {
  for (const SceneBox& b : boxes)
    if ((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all()) return true;
  for (const SceneCylinder& c : cylinders)
    if ((p.head<2>() - c.axis).norm() <= c.radius_m && p.z() >= c.z_min_m && p.z() <= c.z_max_m) return true;
  return false;
}

CameraInfo defaultCamera() { return cameraOfSize(160, 120); }

CameraInfo cameraOfSize(int width, int height) {
  CameraInfo c;
  c.name = "test";
  c.intrinsics.width = width;
  c.intrinsics.height = height;
  c.intrinsics.fx = c.intrinsics.fy = 88.0 * width / 160.0;
  c.intrinsics.cx = (width - 1) / 2.0;
  c.intrinsics.cy = (height - 1) / 2.0;
  c.min_range_m = 0.2;
  c.max_range_m = 6.0;
  return c;
}

Pose3 cameraPose(const Eigen::Vector3d& position, double yaw_rad, double pitch_rad) {
  Pose3 X_KC;
  X_KC.R << 0, 0, 1,  //
      -1, 0, 0,       //
      0, -1, 0;
  return Pose3::fromXyzRpy(position.x(), position.y(), position.z(), 0.0, pitch_rad, yaw_rad) * X_KC;
}

DepthImage render(const Scene& scene, const CameraInfo& camera, const Pose3& X_MC, double noise_per_m,
                  std::uint64_t seed) {
  const CameraIntrinsics& in = camera.intrinsics;
  DepthImage image;
  image.width = in.width;
  image.height = in.height;
  image.depth_m.assign(static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height), 0.0f);
  Rng rng(seed, "test/depth");
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const Eigen::Vector3d d = X_MC.rotate(in.pixelRay(u, v));  // z_C component 1: t is the depth
      const double z = scene.castRay(X_MC.p, d);
      const double noise = noise_per_m > 0 ? rng.normal() * noise_per_m * z * z : 0.0;
      if (z >= camera.min_range_m && z <= camera.max_range_m)
        image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(u)] =
            static_cast<float>(z + noise);
    }
  return image;
}

}  // namespace leash::mapping::testing
