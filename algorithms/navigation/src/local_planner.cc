#include "leash/navigation/local_planner.h"

#include <algorithm>

namespace leash::navigation {

const char* toString(PersonSource source) { return source == PersonSource::kLidar ? "lidar" : "camera"; }

LocalPlanner::~LocalPlanner() = default;

int LocalPlanner::obstacleCellsUsed() const { return -1; }

bool LocalPlanner::lastTrace(PlannerTrace&, bool) const { return false; }

VelocityCommand clampToLimits(const VelocityCommand& c, const BaseLimits& limits) {
  VelocityCommand out;
  out.vx_mps = std::clamp(c.vx_mps, -limits.max_vx_mps, limits.max_vx_mps);
  out.vy_mps = std::clamp(c.vy_mps, -limits.max_vy_mps, limits.max_vy_mps);
  out.yaw_rate_radps = std::clamp(c.yaw_rate_radps, -limits.max_yaw_rate_radps, limits.max_yaw_rate_radps);
  return out;
}

}  // namespace leash::navigation
