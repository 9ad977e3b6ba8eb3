#include "leash/baselines/navigation/beacon_follower.h"

#include <algorithm>
#include <cmath>

#include "leash/core/angles.h"

namespace leash::baselines::navigation {

BeaconFollower::BeaconFollower(const BeaconFollowerParams& params, const BaseLimits& limits)
    : p_(params), limits_(limits) {
  p_.validate();
}

VelocityCommand BeaconFollower::plan(const leash::navigation::PlannerInput& in) {
  VelocityCommand cmd;
  if (!in.goal.valid) return cmd;
  const Eigen::Vector2d p_RL = in.X_OR.inverse() * in.goal.p_OL;
  const double distance = p_RL.norm();
  const double bearing = std::atan2(p_RL.y(), p_RL.x());
  cmd.yaw_rate_radps = p_.yaw_gain_per_s * bearing;
  if (std::abs(bearing) < deg2rad(p_.turn_first_deg))
    cmd.vx_mps = std::max(-p_.max_reverse_mps, p_.distance_gain_per_s * (distance - in.goal.distance_m)) * std::cos(bearing);
  return leash::navigation::clampToLimits(cmd, limits_);
}

}  // namespace leash::baselines::navigation
