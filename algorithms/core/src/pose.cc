#include "leash/core/pose.h"

#include <cmath>

#include "leash/core/angles.h"

namespace leash {

Pose3 Pose3::fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Pose3 X;
  X.R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,     //
      -sp, cp * sr, cp * cr;
  X.p = Eigen::Vector3d(x, y, z);
  return X;
}

Pose3 Pose3::inverse() const {
  const Eigen::Matrix3d Rt = R.transpose();
  return {Rt, -(Rt * p)};
}

Pose2 Pose2::operator*(const Pose2& X_BC) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * X_BC.x - s * X_BC.y, y + s * X_BC.x + c * X_BC.y, wrapToPi(yaw + X_BC.yaw)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-(c * x + s * y), s * x - c * y, wrapToPi(-yaw)};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p_B) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * p_B.x() - s * p_B.y(), y + s * p_B.x() + c * p_B.y()};
}

Pose3 Pose2::toPose3(double z) const { return Pose3::fromXyzRpy(x, y, z, 0.0, 0.0, yaw); }

Pose3 PoseParams::toPose3() const {
  return Pose3::fromXyzRpy(x_m, y_m, z_m, deg2rad(roll_deg), deg2rad(pitch_deg), deg2rad(yaw_deg));
}

}  // namespace leash
