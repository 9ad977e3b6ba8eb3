#pragma once
/// @file obstacle_source.h
/// What the RMP planner (rmp_planner.h) avoids, and where it comes from: static obstacle cells from an
/// ObstacleSource (the multi-resolution occupancy map, issue 10, plugs in here) and people's 3D boxes
/// from a PeopleSource (the detector's boxes lifted to 3D with the depth images). The planner owns one
/// of each and calls them at every cycle, in this order: PeopleSource::boxes, ObstacleSource::integrate
/// (with the people's boxes, so that their pixels stay out of the map), ObstacleSource::cellsAround.
/// All positions are in the odometry frame O.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "leash/core/time.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/obstacle.h"

namespace leash::navigation {

/// A person as an axis-aligned box in O, stamped with the capture time of the data it came from.
struct PersonBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< box centre in O [m]
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< half the edge lengths [m] (each >= 0)
  TimeNs t_ns = 0;                                         ///< capture time
  bool leader = false;  ///< the person the robot follows (the people policy's `leader_within_m` applies)
  PersonSource source = PersonSource::kCamera;  ///< where the box came from (for logs; the planner treats both alike)
  /// The person's planar velocity in O [m/s]. Sources leave it zero; the RMP planner's buffer holds its
  /// estimate from the person's earlier boxes (rmp_planner.h, "People's velocities").
  Eigen::Vector2d v_O = Eigen::Vector2d::Zero();
};

/// The static obstacles around the robot.
class ObstacleSource {
 public:
  virtual ~ObstacleSource();
  /// Integrates what `input.messages` delivered since the previous call (depth images, odometry), with
  /// the base at input.X_OR now. `people` are the boxes the planner currently holds; depth pixels
  /// inside them belong to people and must not be mapped.
  virtual void integrate(const PlannerInput& input, const std::vector<PersonBox>& people) = 0;
  /// Fills `cells` (cleared first) with the occupied cells to avoid around p_O, the base's ground
  /// point (R's origin) in O [m].
  virtual void cellsAround(const Eigen::Vector3d& p_O, std::vector<Obstacle>& cells) = 0;
};

/// Where the people's boxes come from.
class PeopleSource {
 public:
  virtual ~PeopleSource();
  /// Appends to `boxes` the people's boxes found in what `input.messages` delivered since the previous
  /// call (none if nothing new).
  virtual void boxes(const PlannerInput& input, std::vector<PersonBox>& boxes) = 0;
};

/// A fixed set of cells (a prior map, a test or benchmark scene): integrate() ignores the messages, and
/// cellsAround returns the cells whose centre lies within `range_m` of the point (all of them by default).
class FixedObstacleSource final : public ObstacleSource {
 public:
  /// Throws std::invalid_argument if a cell's size is not > 0 or range_m is negative (NaN included).
  explicit FixedObstacleSource(std::vector<Obstacle> cells, double range_m = std::numeric_limits<double>::infinity());
  void integrate(const PlannerInput&, const std::vector<PersonBox>&) override {}
  void cellsAround(const Eigen::Vector3d& p_O, std::vector<Obstacle>& cells) override;

 private:
  std::vector<Obstacle> cells_;
  double range_m_;
};

/// No people (a scene without them, or a planner variant that ignores them).
class NoPeopleSource final : public PeopleSource {
 public:
  void boxes(const PlannerInput&, std::vector<PersonBox>&) override {}
};

}  // namespace leash::navigation
