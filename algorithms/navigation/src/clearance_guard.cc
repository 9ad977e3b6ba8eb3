#include "leash/navigation/clearance_guard.h"

#include <algorithm>
#include <cmath>

namespace leash::navigation {

double allowedClosingSpeed(const ClearanceGuardParams& params, double d_m) {
  const double gap = d_m - params.margin_m, t = params.reaction_s, a = params.brake_mps2;
  if (gap <= 0.0) return gap / t;
  return a * (std::sqrt(t * t + 2.0 * gap / a) - t);
}

GuardCondition guardCondition(const ClearanceGuardParams& params, double d_m, const Eigen::Vector2d& n_O,
                              const Eigen::Vector2d& b_O, const Eigen::Vector2d& v_O, const Eigen::Vector3d& e_O) {
  GuardCondition g;
  g.a = -Eigen::Vector3d(n_O.x(), n_O.y(), n_O.y() * b_O.x() - n_O.x() * b_O.y());
  g.c = allowedClosingSpeed(params, d_m) - n_O.dot(v_O) - std::max(0.0, g.a.dot(e_O));
  return g;
}

Eigen::Vector3d guardCommand(const ClearanceGuardParams& params, const Eigen::Vector3d& u0,
                             const std::vector<GuardCondition>& conditions, bool* met) {
  const auto meets = [&conditions](const Eigen::Vector3d& u, double tolerance) {
    return std::all_of(conditions.begin(), conditions.end(),
                       [&](const GuardCondition& g) { return g.a.dot(u) <= g.c + tolerance; });
  };
  if (met) *met = true;
  if (meets(u0, 0.0)) return u0;
  // Dual coordinate ascent on min 1/2 (u - u0)^T W (u - u0), A u <= c: u = u0 - W^-1 A^T lambda, lambda >= 0.
  const Eigen::Vector3d w_inv(1.0, 1.0, 1.0 / (params.yaw_weight_m * params.yaw_weight_m));
  std::vector<double> lambda(conditions.size(), 0.0), curvature(conditions.size(), 0.0);
  for (std::size_t i = 0; i < conditions.size(); ++i)
    curvature[i] = conditions[i].a.cwiseProduct(w_inv).dot(conditions[i].a);
  Eigen::Vector3d u = u0;
  for (int sweep = 0; sweep < params.max_sweeps; ++sweep) {
    double change = 0.0;
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      if (curvature[i] <= 1e-12) continue;
      const GuardCondition& g = conditions[i];
      const double next = std::max(0.0, lambda[i] + (g.a.dot(u) - g.c) / curvature[i]);
      const double step = next - lambda[i];
      if (step == 0.0) continue;
      u -= step * w_inv.cwiseProduct(g.a);
      lambda[i] = next;
      change = std::max(change, std::abs(step) * std::sqrt(curvature[i]));
    }
    if (change < 1e-9) break;
  }
  if (met) *met = meets(u, 1e-6);
  return u;
}

}  // namespace leash::navigation
