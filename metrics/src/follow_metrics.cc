#include "leash/metrics/follow_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
  if (!(s_.intimate_distance_m > 0)) throw std::invalid_argument("FollowStatistics: intimate_distance_m must be > 0");
  if (!(s_.stuck_speed_mps > 0)) throw std::invalid_argument("FollowStatistics: stuck_speed_mps must be > 0");
  if (!(s_.stuck_distance_m > 0)) throw std::invalid_argument("FollowStatistics: stuck_distance_m must be > 0");
  if (!(s_.jerk_period_s > 0)) throw std::invalid_argument("FollowStatistics: jerk_period_s must be > 0");
}

double footprintToPersonM(const FootprintInfo& fp, const Pose2& X_WR, const PersonTruth& person) {
  const Eigen::Vector2d rel = person.p_W - Eigen::Vector2d(X_WR.x, X_WR.y);
  const double c = std::cos(X_WR.yaw), s = std::sin(X_WR.yaw);
  const Eigen::Vector2d local(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
  const Eigen::Vector2d nearest(std::clamp(local.x(), -0.5 * fp.length_m, 0.5 * fp.length_m),
                                std::clamp(local.y(), -0.5 * fp.width_m, 0.5 * fp.width_m));
  return std::max(0.0, (local - nearest).norm() - person.radius_m);
}

void FollowStatistics::addStep(const GroundTruth& g, double step_s) {
  history_.add(g);
  const PersonTruth* leader = nullptr;
  double bystander_m = std::numeric_limits<double>::infinity();
  for (const auto& p : g.people) {
    if (p.is_leader) leader = &p;
    else bystander_m = std::min(bystander_m, footprintToPersonM(suite_.footprint, g.X_WR, p));
  }
  if (bystander_m <= s_.intimate_distance_m) intimate_s_ += step_s;
  addJerkSample(g);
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
  if (std::hypot(g.v_R.vx_mps, g.v_R.vy_mps) < s_.stuck_speed_mps && *final_goal_distance_m_ > s_.stuck_distance_m)
    stuck_s_ += step_s;
}

void FollowStatistics::addJerkSample(const GroundTruth& g) {
  const TimeNs period = std::max<TimeNs>(1, secondsToNs(s_.jerk_period_s));
  if (next_sample_ns_ && g.t_ns < *next_sample_ns_) return;
  TimeNs next = next_sample_ns_ ? *next_sample_ns_ : g.t_ns;
  while (next <= g.t_ns) next += period;
  next_sample_ns_ = next;
  const double c = std::cos(g.X_WR.yaw), s = std::sin(g.X_WR.yaw);
  samples_.push_back({g.t_ns, Eigen::Vector2d(c * g.v_R.vx_mps - s * g.v_R.vy_mps, s * g.v_R.vx_mps + c * g.v_R.vy_mps)});
  if (samples_.size() > 3) samples_.erase(samples_.begin());
  if (samples_.size() < 3) return;
  const double t01 = nsToSeconds(samples_[1].t_ns - samples_[0].t_ns);
  const double t12 = nsToSeconds(samples_[2].t_ns - samples_[1].t_ns);
  const Eigen::Vector2d a01 = (samples_[1].v_W - samples_[0].v_W) / t01;
  const Eigen::Vector2d a12 = (samples_[2].v_W - samples_[1].v_W) / t12;
  jerk_squared_sum_ += ((a12 - a01) / (0.5 * (t01 + t12))).squaredNorm();
  ++jerks_;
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
    m.emplace_back("stuck_time_s", stuck_s_);
  }
  if (!samples_.empty()) m.emplace_back("intimate_time_s", intimate_s_);
  if (jerks_ > 0) m.emplace_back("jerk_rms", std::sqrt(jerk_squared_sum_ / static_cast<double>(jerks_)));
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
          "follow_goal_distance_final_m", "success", "stuck_time_s", "intimate_time_s", "jerk_rms", "aoa_estimates",
          "aoa_abs_error_median_deg", "aoa_abs_error_p95_deg", "aoa_in_gate_rate"};
}

}  // namespace leash::metrics
