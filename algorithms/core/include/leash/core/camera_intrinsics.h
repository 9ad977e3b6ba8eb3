#pragma once
/// @file camera_intrinsics.h
/// The pinhole camera model both the simulator and the mapping / perception code use, and the
/// depth image a depth camera delivers.
///
/// Frames: the optical frame C has its origin at the projection centre, z along the optical axis
/// (into the scene), x to the right of the image and y down (pixel rows grow downwards). Pixel
/// (u, v) is column u, row v; its centre sits at continuous image coordinates (u, v), so a pixel
/// centre maps to the ray direction ((u - cx) / fx, (v - cy) / fy, 1) in C. With cx = (width - 1) / 2
/// the optical axis passes through the middle of the image.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "leash/core/params.h"
#include "leash/core/time.h"

namespace leash {

/// Pinhole intrinsics without distortion (depth images are rectified).
struct CameraIntrinsics {
  int width = 160;    ///< image width [pixels]
  int height = 120;   ///< image height [pixels]
  double fx = 88.0;   ///< focal length along x [pixels]
  double fy = 88.0;   ///< focal length along y [pixels]
  double cx = 79.5;   ///< principal point column [pixels]
  double cy = 59.5;   ///< principal point row [pixels]

  template <class V>
  void visit(V& v) {
    v.field("width", width, "image width [pixels]; 160 (a 4x-binned 640x480 depth stream)", params::inRange(1, 8192));
    v.field("height", height, "image height [pixels]; 120", params::inRange(1, 8192));
    v.field("fx", fx, "focal length along x [pixels]; 88 px at 160 px width = 85 deg horizontal field of view",
            params::greaterThan(0));
    v.field("fy", fy, "focal length along y [pixels]; 88 px at 120 px height = 69 deg vertical field of view",
            params::greaterThan(0));
    v.field("cx", cx, "principal point column [pixels]; (width - 1) / 2 centres the optical axis",
            params::inRange(-1e4, 1e4));
    v.field("cy", cy, "principal point row [pixels]; (height - 1) / 2 centres the optical axis",
            params::inRange(-1e4, 1e4));
  }
  void validate() const { params::checkFields(*this); }

  /// Ray direction through the centre of pixel (u, v) in the optical frame C, scaled so that its
  /// z component is 1 (multiply by a depth z [m] to get the point).
  Eigen::Vector3d pixelRay(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  /// Horizontal field of view covered by the pixel centres' outer edges [rad].
  double horizontalFovRad() const;
  /// Vertical field of view [rad].
  double verticalFovRad() const;
};

/// One depth image: `depth_m[v * width + u]` is the depth of pixel (u, v) along the optical axis
/// (z in frame C, not the ray length) [m]; 0 marks an invalid pixel (no return, out of range),
/// as RealSense-class cameras report it.
struct DepthImage {
  TimeNs t_ns = 0;             ///< capture time
  int width = 0;               ///< [pixels]
  int height = 0;              ///< [pixels]
  std::vector<float> depth_m;  ///< row-major, width * height values [m], 0 = invalid
};

}  // namespace leash
