#pragma once
/// @file local_planner.h
/// The local planner interface (paper, "Local Navigation"): the base's state, the follow goal and
/// what the sensors delivered since the last call in; a body-frame velocity command out.
///
/// The pipeline calls `plan` at the planner's rate (50 Hz in the paper) and holds the command until the
/// next call. Implementations get the SensorSuite (mounts, intrinsics and the base's limits) at
/// construction and must return commands within `suite.limits` (the base clamps what is beyond).

#include "leash/core/messages.h"
#include "leash/core/pose.h"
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

/// A local planner. One per run; stateful.
class LocalPlanner {
 public:
  virtual ~LocalPlanner();
  /// The command to hold until the next call.
  virtual VelocityCommand plan(const PlannerInput& input) = 0;
  /// How many static-obstacle cells (map cells) the last plan() call received from its map; -1 if the
  /// planner uses no map (the metric obstacle_cells_mean averages the others over the calls).
  virtual int obstacleCellsUsed() const;
};

/// `command` with each component clamped to `limits` (vx, vy, yaw rate); a limit of 0 forbids that
/// motion. The acceleration limits are the base's to enforce.
VelocityCommand clampToLimits(const VelocityCommand& command, const BaseLimits& limits);

}  // namespace leash::navigation
