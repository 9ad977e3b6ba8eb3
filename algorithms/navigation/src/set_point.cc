#include "leash/navigation/set_point.h"

#include <cmath>

#include "leash/core/angles.h"

namespace leash::navigation {

SetPoint::~SetPoint() = default;

FollowSetPoint::FollowSetPoint(const FollowSetPointParams& params) : p_(params) { p_.validate(); }

FollowGoal FollowSetPoint::goal(const tracking::LeaderEstimate& leader, const Pose2& X_OR) {
  FollowGoal g;
  g.state = leader.state;
  g.distance_m = p_.distance_m;
  if (!leader.has_position) return g;
  g.valid = true;
  g.p_OL = leader.p_OL;
  g.v_OL = leader.v_OL;
  const double speed = leader.v_OL.norm();
  g.leader_moving = speed > p_.moving_speed_mps;
  if (g.leader_moving) {
    const double measured = std::atan2(leader.v_OL.y(), leader.v_OL.x());
    if (!heading_ || p_.heading_time_constant_s <= 0) {
      heading_ = measured;
    } else {
      const double dt = std::max(0.0, nsToSeconds(leader.t_ns - last_t_ns_));
      const double alpha = 1.0 - std::exp(-dt / p_.heading_time_constant_s);
      heading_ = wrapToPi(*heading_ + alpha * angleDiff(measured, *heading_));
    }
  } else if (!heading_) {
    const Eigen::Vector2d to_leader = leader.p_OL - Eigen::Vector2d(X_OR.x, X_OR.y);
    if (to_leader.norm() > 1e-9) return finish(g, std::atan2(to_leader.y(), to_leader.x()), leader.t_ns);
  }
  return finish(g, heading_.value_or(X_OR.yaw), leader.t_ns);
}

FollowGoal FollowSetPoint::finish(FollowGoal g, double heading, TimeNs t_ns) {
  last_t_ns_ = t_ns;
  g.heading_OL = heading;
  const double direction = heading + deg2rad(p_.angle_deg);
  g.p_OG = g.p_OL + p_.distance_m * Eigen::Vector2d(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d to_leader = g.p_OL - g.p_OG;
  g.yaw_OG = std::atan2(to_leader.y(), to_leader.x());
  return g;
}

}  // namespace leash::navigation
