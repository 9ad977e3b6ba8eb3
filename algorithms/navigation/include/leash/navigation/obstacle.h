#pragma once
/// @file obstacle.h
/// One static obstacle cell as the map delivers it to the planner (issue 10: the multi-resolution
/// occupancy map's query returns these, fine near the robot and coarse far away).

#include <Eigen/Core>

namespace leash::navigation {

/// An occupied cube, axis-aligned in the odometry frame O: centre [m, O] and edge length [m].
struct Obstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< cube centre in O [m]
  double size_m = 0.0;                               ///< edge length [m] (> 0)
};

}  // namespace leash::navigation
