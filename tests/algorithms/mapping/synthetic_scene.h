#pragma once
/// @file synthetic_scene.h
/// Analytic geometry for the mapping tests: axis-aligned boxes, vertical cylinders and an optional
/// ground plane z = 0, rendered into exact (or seeded noisy) depth images by ray casting.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "leash/core/camera_intrinsics.h"
#include "leash/core/messages.h"
#include "leash/core/pose.h"

namespace leash::mapping::testing {

/// An axis-aligned box [min, max] [m].
struct SceneBox {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

/// A vertical cylinder: axis (x, y), radius, z in [z_min, z_max] [m].
struct SceneCylinder {
  Eigen::Vector2d axis;
  double radius_m;
  double z_min_m;
  double z_max_m;
};

/// The scene.
struct Scene {
  bool ground = false;
  std::vector<SceneBox> boxes;
  std::vector<SceneCylinder> cylinders;

  /// Smallest t > 0 with o + t d on a surface (infinity if none); d need not be unit.
  double castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
  /// Distance from p to the nearest surface point (0 inside a solid).
  double distance(const Eigen::Vector3d& p) const;
  /// True if p lies inside (or on) a box or cylinder.
  bool inside(const Eigen::Vector3d& p) const;
};

/// A 160 x 120 camera with fx = fy = 88 px (the simulator's default), ranges [0.2, 6] m.
CameraInfo defaultCamera();
/// The same intrinsics at another size: width x height, focal length scaled by width / 160.
CameraInfo cameraOfSize(int width, int height);

/// The optical frame in M of a camera at `position` whose optical axis points along yaw (about z)
/// and pitch (positive looks down) [rad]; image x right, y down.
Pose3 cameraPose(const Eigen::Vector3d& position, double yaw_rad, double pitch_rad = 0.0);

/// Renders the depth image (depth along the optical axis, 0 where nothing is hit within the camera's
/// range) of `scene`; with noise_per_m > 0 adds k z^2 Gaussian noise from Rng(seed, "test/depth").
DepthImage render(const Scene& scene, const CameraInfo& camera, const Pose3& X_MC, double noise_per_m = 0.0,
                  std::uint64_t seed = 1);

}  // namespace leash::mapping::testing
