#pragma once
/// @file footprint_contact.h
/// Closest points between the base's footprint and an axis-aligned box: where the RMP planner's
/// obstacle policies act on the robot (rmp_planner.h).
///
/// Geometry: the footprint is the box FootprintInfo (length along x_R, width along y_R, height from the
/// ground) centred on R's origin, standing on the ground (z in [0, height]) and yawed with the base; the
/// obstacle is a box axis-aligned in O (a map cell, a person's box). Both are prisms over z, so the
/// distance is sqrt(planar polygon distance^2 + vertical gap^2), exact.

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/pose.h"

namespace leash::navigation {

/// The nearest points of the footprint and a box.
struct FootprintContact {
  /// Surface-to-surface distance [m]; 0 when they touch or overlap.
  double distance_m = 0.0;
  /// The footprint's point nearest to the box [m, O]. On overlap: the footprint's centre (at the
  /// height of the overlap).
  Eigen::Vector3d p_O_robot = Eigen::Vector3d::Zero();
  /// The box's point nearest to the footprint [m, O]. On overlap: the box's centre at that height.
  Eigen::Vector3d p_O_box = Eigen::Vector3d::Zero();
  /// The footprint and the box overlap (or touch) in 3D.
  bool overlap = false;
};

/// The nearest points of the footprint at X_OR and the box with centre `center_O` [m, O] and half
/// extents `half_extents_m` [m] (each >= 0). A footprint of zero size is a point (or a vertical segment).
FootprintContact footprintContact(const FootprintInfo& footprint, const Pose2& X_OR, const Eigen::Vector3d& center_O,
                                  const Eigen::Vector3d& half_extents_m);

}  // namespace leash::navigation
