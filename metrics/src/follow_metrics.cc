#include "leash/metrics/follow_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "leash/core/angles.h"
#include "leash/metrics/seed_stats.h"

namespace leash::metrics {

FollowStatistics::FollowStatistics(const SensorSuite& suite, std::size_t history_steps, const FollowScoring& scoring)
    : suite_(suite), s_(scoring), history_(history_steps) {
  if (!(s_.set_distance_m > 0)) throw std::invalid_argument("FollowStatistics: set_distance_m must be > 0");
  if (!(s_.out_of_range_m > 0)) throw std::invalid_argument("FollowStatistics: out_of_range_m must be > 0");
  if (!(s_.success_radius_m > 0)) throw std::invalid_argument("FollowStatistics: success_radius_m must be > 0");
  if (!(s_.aoa_gate_deg > 0)) throw std::invalid_argument("FollowStatistics: aoa_gate_deg must be > 0");
}

void FollowStatistics::addStep(const GroundTruth& g, double step_s) {
  history_.add(g);
  const PersonTruth* leader = nullptr;
  for (const auto& p : g.people)
    if (p.is_leader) leader = &p;
  if (!leader) return;
  const Eigen::Vector2d p_R(g.X_WR.x, g.X_WR.y);
  const Eigen::Vector2d from_leader = p_R - leader->p_W;
  if (leader->v_W.norm() > s_.moving_speed_mps) heading_ = std::atan2(leader->v_W.y(), leader->v_W.x());
  const double heading = heading_ ? *heading_ : std::atan2(-from_leader.y(), -from_leader.x());
  const double direction = heading + deg2rad(s_.set_angle_deg);
  const Eigen::Vector2d p_G = leader->p_W + s_.set_distance_m * Eigen::Vector2d(std::cos(direction), std::sin(direction));
  const double distance = from_leader.norm();
  distance_error_sum_ += std::abs(distance - s_.set_distance_m);
  if (distance > 1e-9)
    bearing_error_sum_deg_ += std::abs(rad2deg(angleDiff(std::atan2(from_leader.y(), from_leader.x()), direction)));
  if (distance > s_.out_of_range_m) out_of_range_s_ += step_s;
  ++scored_steps_;
  final_goal_distance_m_ = (p_R - p_G).norm();
}

void FollowStatistics::addBearing(TimeNs cycle_t_ns, bool valid, double used_A_rad) {
  ++bearings_;
  const GroundTruth* at = history_.at(cycle_t_ns);
  const auto truth = at ? beaconBearingA(*at, suite_.aoa.X_RA) : std::nullopt;
  if (!truth) return;
  ++scorable_;
  if (!valid) return;
  const double error = std::abs(rad2deg(angleDiff(used_A_rad, *truth)));
  bearing_abs_errors_deg_.push_back(error);
  if (error <= s_.aoa_gate_deg) ++in_gate_;
}

std::vector<std::pair<std::string, double>> FollowStatistics::toNamedValues(int collisions) const {
  std::vector<std::pair<std::string, double>> m;
  if (scored_steps_ > 0) {
    m.emplace_back("follow_distance_error_mean_m", distance_error_sum_ / static_cast<double>(scored_steps_));
    m.emplace_back("follow_bearing_error_mean_deg", bearing_error_sum_deg_ / static_cast<double>(scored_steps_));
    m.emplace_back("leader_out_of_range_time_s", out_of_range_s_);
  }
  if (final_goal_distance_m_) {
    m.emplace_back("follow_goal_distance_final_m", *final_goal_distance_m_);
    m.emplace_back("success", collisions == 0 && *final_goal_distance_m_ <= s_.success_radius_m ? 1.0 : 0.0);
  }
  if (bearings_ > 0) m.emplace_back("aoa_estimates", bearings_);
  if (!bearing_abs_errors_deg_.empty()) {
    m.emplace_back("aoa_abs_error_median_deg", percentile(bearing_abs_errors_deg_, 50.0));
    m.emplace_back("aoa_abs_error_p95_deg", percentile(bearing_abs_errors_deg_, 95.0));
  }
  if (scorable_ > 0) m.emplace_back("aoa_in_gate_rate", static_cast<double>(in_gate_) / static_cast<double>(scorable_));
  return m;
}

std::vector<std::string> FollowStatistics::names() {
  return {"follow_distance_error_mean_m", "follow_bearing_error_mean_deg", "leader_out_of_range_time_s",
          "follow_goal_distance_final_m", "success", "aoa_estimates", "aoa_abs_error_median_deg",
          "aoa_abs_error_p95_deg", "aoa_in_gate_rate"};
}

}  // namespace leash::metrics
