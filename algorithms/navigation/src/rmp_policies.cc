#include "leash/navigation/rmp_policies.h"

#include <algorithm>
#include <cmath>

#include "leash/core/angles.h"

namespace leash::navigation {

Rmp<2> goalPolicy(const GoalPolicyParams& p, const Eigen::Vector2d& p_OR, const Eigen::Vector2d& v_OR,
                  const Eigen::Vector2d& p_OG) {
  const Eigen::Vector2d e = p_OG - p_OR;
  Rmp<2> out;
  out.f = p.alpha * std::min(e.norm(), 1.0) * softNormalize<2>(e, p.c) - p.beta * v_OR;
  out.A = p.a * Eigen::Matrix2d::Identity();
  return out;
}

const params::Choices<YawTarget>& yawTargetChoices() {
  static const params::Choices<YawTarget> choices{{YawTarget::kBearing, "bearing"}, {YawTarget::kGoalYaw, "goal_yaw"}};
  return choices;
}

double yawTarget(const YawPolicyParams& p, const Pose2& X_OR, const Eigen::Vector2d& p_OG, double goal_yaw) {
  if (p.target == YawTarget::kGoalYaw) return goal_yaw;
  const Eigen::Vector2d e = p_OG - Eigen::Vector2d(X_OR.x, X_OR.y);
  if (e.norm() <= 1e-9) return X_OR.yaw;
  return std::atan2(e.y(), e.x());
}

Rmp<1> yawPolicy(const YawPolicyParams& p, double yaw, double yaw_rate, double planar_speed, double target_yaw) {
  const double e = angleDiff(target_yaw, yaw);
  Rmp<1> out;
  out.f(0) = p.alpha * std::min(planar_speed, 1.0) * e / softNorm(std::abs(e), p.c) - p.beta * yaw_rate;
  out.A(0, 0) = p.a;
  return out;
}

Rmp<3> obstaclePolicy(const ObstacleTuning& t, double distance_m, const Eigen::Vector3d& n, const Eigen::Vector3d& xdot) {
  Rmp<3> out;
  const double d = std::max(distance_m, 1e-4);
  if (d > t.r) return out;  // w(d) = 0: no say in anything
  const double approach = std::max(0.0, -xdot.dot(n));
  const double rep = t.eta_rep * std::exp(-d / t.nu_rep);
  const double damp = t.eta_damp / (d / t.nu_damp + 1e-6) * approach;
  out.f = rep * n - damp * (n.dot(xdot)) * n;
  const double w = (1.0 - d / t.r) * (1.0 - d / t.r);
  const Eigen::Vector3d s = softNormalize<3>(out.f, t.c);
  out.A = w * s * s.transpose();
  return out;
}

double multiResolutionRange(double height) { return std::pow(3.0, height / 3.0) - 0.25; }

ObstacleTuning StaticObstaclePolicyParams::tuningFor(double size_m) const {
  const double height = std::max(0.0, std::log2(size_m / finest_cell_m));
  ObstacleTuning t;
  t.r = level_radius_factor * multiResolutionRange(height);
  t.c = c;
  t.eta_rep = eta_rep;
  t.nu_rep = nu_rep_factor * t.r;
  t.eta_damp = eta_damp;
  t.nu_damp = nu_damp_factor * t.r;
  return t;
}

}  // namespace leash::navigation
