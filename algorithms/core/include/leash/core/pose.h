#pragma once
/// @file pose.h
/// Rigid transforms in the monogram notation: `X_AB` is the pose of frame B measured in frame A, so
/// `p_A = X_AB * p_B` and `X_AC = X_AB * X_BC`. Rotations are `R_AB` (columns = B's axes in A).
/// Roll-pitch-yaw angles are intrinsic z-y'-x'' (R = Rz(yaw) Ry(pitch) Rx(roll)): a positive pitch
/// tilts the x axis DOWN (towards -z), a positive yaw turns it counter-clockwise seen from above.

#include <Eigen/Core>

#include "leash/core/params.h"

namespace leash {

/// A proper rigid transform in 3D (SE(3)): rotation R_AB and translation p_AB [m].
struct Pose3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< rotation of B in A
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< origin of B in A [m]

  /// The identity.
  static Pose3 identity() { return {}; }
  /// Translation (x, y, z) [m] and roll, pitch, yaw [rad] (z-y'-x'', see the file comment).
  static Pose3 fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);
  /// The inverse transform X_BA.
  Pose3 inverse() const;
  /// Composition X_AC = X_AB * X_BC.
  Pose3 operator*(const Pose3& X_BC) const { return {R * X_BC.R, R * X_BC.p + p}; }
  /// A point of B expressed in A: p_A = R p_B + p.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_B) const { return R * p_B + p; }
  /// A free vector (direction) of B expressed in A: R v_B.
  Eigen::Vector3d rotate(const Eigen::Vector3d& v_B) const { return R * v_B; }
};

/// A planar pose (SE(2)) on the ground plane: position (x, y) [m] and yaw [rad, CCW from +x].
struct Pose2 {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double yaw = 0.0;  ///< [rad], counter-clockwise from the parent's +x

  /// Composition X_AC = X_AB * X_BC (yaw wrapped to [-pi, pi)).
  Pose2 operator*(const Pose2& X_BC) const;
  /// The inverse transform X_BA.
  Pose2 inverse() const;
  /// A planar point of B in A.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_B) const;
  /// The same pose in 3D, its origin raised to height z [m] (no roll or pitch).
  Pose3 toPose3(double z = 0.0) const;
};

/// A mounting pose as written in a spec (YAML keys = field names): translation in metres and
/// roll / pitch / yaw in degrees, z-y'-x'' (positive pitch = nose down).
struct PoseParams {
  double x_m = 0.0;        ///< translation along the parent's x [m]
  double y_m = 0.0;        ///< translation along the parent's y [m]
  double z_m = 0.0;        ///< translation along the parent's z [m]
  double roll_deg = 0.0;   ///< rotation about x'' [deg]
  double pitch_deg = 0.0;  ///< rotation about y' [deg], positive tilts x down
  double yaw_deg = 0.0;    ///< rotation about z [deg], counter-clockwise from above

  template <class V>
  void visit(V& v) {
    v.field("x_m", x_m, "translation along the parent frame's x axis (forward) [m]", params::inRange(-1e4, 1e4));
    v.field("y_m", y_m, "translation along the parent frame's y axis (left) [m]", params::inRange(-1e4, 1e4));
    v.field("z_m", z_m, "translation along the parent frame's z axis (up) [m]", params::inRange(-1e4, 1e4));
    v.field("roll_deg", roll_deg, "roll about the child's x axis [deg]", params::inRange(-360, 360));
    v.field("pitch_deg", pitch_deg, "pitch about the child's y axis [deg]; positive tilts x down",
            params::inRange(-360, 360));
    v.field("yaw_deg", yaw_deg, "yaw about z [deg], counter-clockwise seen from above", params::inRange(-360, 360));
  }
  void validate() const { params::checkFields(*this); }

  /// The transform X_parent_child.
  Pose3 toPose3() const;
};

}  // namespace leash
