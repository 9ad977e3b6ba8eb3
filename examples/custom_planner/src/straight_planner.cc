#include "custom_planner/straight_planner.h"

#include <algorithm>
#include <cmath>

#include <leash/core/angles.h>

namespace custom_planner {

StraightPlanner::StraightPlanner(const StraightPlannerParams& params, const leash::BaseLimits& limits)
    : p_(params), limits_(limits) {
  p_.validate();
}

leash::VelocityCommand StraightPlanner::plan(const leash::navigation::PlannerInput& in) {
  leash::VelocityCommand cmd;
  if (!in.goal.valid) return cmd;
  const Eigen::Vector2d p_RG = in.X_OR.inverse() * in.goal.p_OG;
  const double distance = p_RG.norm();
  if (distance <= p_.tolerance_m) return cmd;
  const double bearing = std::atan2(p_RG.y(), p_RG.x());
  cmd.yaw_rate_radps = p_.yaw_gain_per_s * bearing;
  if (std::abs(bearing) < leash::deg2rad(p_.turn_first_deg))
    cmd.vx_mps = std::min(p_.max_speed_mps, p_.gain_per_s * distance) * std::cos(bearing);
  return leash::navigation::clampToLimits(cmd, limits_);
}

}  // namespace custom_planner
