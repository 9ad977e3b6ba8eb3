#pragma once
/// @file local_planner.h
/// The local planner interface (paper, "Local Navigation"): the base's state, the follow goal and
/// what the sensors delivered since the last call in; a body-frame velocity command out.
///
/// The pipeline calls `plan` at the planner's rate (50 Hz in the paper) and holds the command until the
/// next call. Implementations get the SensorSuite (mounts, intrinsics and the base's limits) at
/// construction and must return commands within `suite.limits` (the base clamps what is beyond).

#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/pose.h"
#include "leash/navigation/obstacle.h"
#include "leash/navigation/set_point.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::navigation {

/// What a planner sees at one call. All references stay valid for the duration of the call only.
struct PlannerInput {
  TimeNs t_ns = 0;                          ///< current time
  Pose2 X_OR;                               ///< the base's pose from the latest odometry (identity before any)
  VelocityCommand v_R;                      ///< the base's measured twist from the latest odometry
  const FollowGoal& goal;                   ///< the set-point's goal from the latest leader estimate
  const tracking::LeaderEstimate& leader;   ///< the latest leader estimate
  const SensorFrame& messages;              ///< everything delivered since the last call (truth scrubbed)
};

/// Where a person's box came from: a detection lifted to 3D with its depth image (the paper's source) or
/// a cluster of the robot's LiDAR scan (lidar_people.h).
enum class PersonSource { kCamera, kLidar };

/// "camera" or "lidar".
const char* toString(PersonSource source);

/// A person box a planner avoided in its last call, for the planner log. Frame O.
struct TracedPerson {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();        ///< the box's centre at its capture [m]
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();  ///< half its horizontal edges [m]
  TimeNs t_ns = 0;                                         ///< its capture time
  PersonSource source = PersonSource::kCamera;             ///< where it came from
  bool leader = false;                                     ///< marked as the leader's
  Eigen::Vector2d v_O = Eigen::Vector2d::Zero();           ///< the velocity the planner gave it [m/s]
};

/// What a planner's last plan() call used and produced, for the per-run planner log and the navigation
/// figure. Frame O; accelerations are planar [m/s^2], zero for a part without a say.
struct PlannerTrace {
  bool planned = false;                                 ///< a valid goal existed and the planner acted on it
  Eigen::Vector2d p_OG = Eigen::Vector2d::Zero();       ///< the goal position it steered to [m] (the given one, or
                                                        ///< a planner's own, e.g. the RMP planner's path fallback)
  std::vector<Obstacle> cells;                          ///< the static obstacle cells it received
  int cells_active = 0;                                 ///< of those, the ones that could act in the call
  int people_boxes = 0;                                 ///< person boxes it avoided
  std::vector<TracedPerson> people;                     ///< those boxes
  Eigen::Vector2d a_goal = Eigen::Vector2d::Zero();     ///< the goal's pull
  Eigen::Vector2d a_static = Eigen::Vector2d::Zero();   ///< the static obstacles' push, combined
  Eigen::Vector2d a_people = Eigen::Vector2d::Zero();   ///< the people's push, combined
  Eigen::Vector2d a_total = Eigen::Vector2d::Zero();    ///< the resolved acceleration of everything
  int guard_conditions = 0;                             ///< obstacles a velocity guard held the command to
  Eigen::Vector3d guard_change = Eigen::Vector3d::Zero();  ///< the guard's change of the command (v_x, v_y
                                                           ///< [m/s], yaw rate [rad/s]; O); 0 without one
};

/// A local planner. One per run; stateful.
class LocalPlanner {
 public:
  virtual ~LocalPlanner();
  /// The command to hold until the next call.
  virtual VelocityCommand plan(const PlannerInput& input) = 0;
  /// How many static-obstacle cells (map cells) the last plan() call received from its map; -1 if the
  /// planner uses no map (the metric obstacle_cells_mean averages the others over the calls).
  virtual int obstacleCellsUsed() const;
  /// Fills `out` with the last call's trace (cells copied only if `with_cells`) and returns true; false
  /// (out untouched) if the planner keeps none.
  virtual bool lastTrace(PlannerTrace& out, bool with_cells) const;
};

/// `command` with each component clamped to `limits` (vx, vy, yaw rate); a limit of 0 forbids that
/// motion. The acceleration limits are the base's to enforce.
VelocityCommand clampToLimits(const VelocityCommand& command, const BaseLimits& limits);

}  // namespace leash::navigation
