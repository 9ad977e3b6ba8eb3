#pragma once
/// @file beacon_follower.h
/// The beacon-only follower, the related work's controller (Fang et al. 2010, Afghani et al. 2013): turn
/// towards the leader and hold the set distance along the line to it, with no obstacle avoidance and no
/// sideways motion. It uses the leader position of the estimate (the beacon-only tracker's bearing and
/// range, or any tracker's) and the set distance of the follow goal; the set point's angle is ignored.

#include "leash/core/params.h"
#include "leash/navigation/local_planner.h"

namespace leash::baselines::navigation {

/// `planner: {type: beacon_only, beacon_only: {...}}`.
struct BeaconFollowerParams {
  double distance_gain_per_s = 1.0;  ///< forward speed per metre of distance error [1/s]
  double yaw_gain_per_s = 2.0;       ///< yaw rate per radian of bearing error [1/s]
  double max_reverse_mps = 1.0;      ///< fastest backing away when the leader is too close [m/s]
  double turn_first_deg = 60.0;      ///< above this bearing error the base only turns [deg]

  template <class V>
  void visit(V& v) {
    v.field("distance_gain_per_s", distance_gain_per_s,
            "forward speed command per metre the leader is beyond the set distance [1/s]", params::inRange(0, 20));
    v.field("yaw_gain_per_s", yaw_gain_per_s, "yaw-rate command per radian of bearing to the leader [1/s]",
            params::inRange(0, 50));
    v.field("max_reverse_mps", max_reverse_mps,
            "fastest backward speed when the leader is nearer than the set distance [m/s]; 0 = never back up",
            params::inRange(0, 5));
    v.field("turn_first_deg", turn_first_deg,
            "with the leader more than this far off the heading the base turns in place; below, the forward speed "
            "is scaled by the cosine of the bearing [deg]",
            params::inRange(0, 180));
  }
  void validate() const { params::checkFields(*this); }
};

/// The follower. Zero command while the goal is invalid (no leader position).
class BeaconFollower final : public leash::navigation::LocalPlanner {
 public:
  /// Throws ParamError for invalid params.
  BeaconFollower(const BeaconFollowerParams& params, const BaseLimits& limits);
  VelocityCommand plan(const leash::navigation::PlannerInput& input) override;

 private:
  BeaconFollowerParams p_;
  BaseLimits limits_;
};

}  // namespace leash::baselines::navigation
