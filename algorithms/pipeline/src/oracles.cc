#include "leash/pipeline/oracles.h"

#include <algorithm>
#include <cmath>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/time.h"

namespace leash::pipeline {

OracleLeaderTracker::OracleLeaderTracker(const OracleLeaderParams& params, std::uint64_t seed)
    : p_(params), noise_(seed, "oracle_leader/noise") {
  p_.validate();
}

void OracleLeaderTracker::setTruth(const GroundTruth& truth) {
  for (const PersonTruth& person : truth.people) {
    if (!person.is_leader) continue;
    const Pose2 X_RW = truth.X_WR.inverse();
    const double c = std::cos(X_RW.yaw), s = std::sin(X_RW.yaw);
    const Eigen::Vector2d v_RL(c * person.v_W.x() - s * person.v_W.y(), s * person.v_W.x() + c * person.v_W.y());
    history_.push_back({truth.t_ns, X_RW * person.p_W, v_RL});
  }
  // Keep the newest sample at least latency_s old, and everything after it.
  const TimeNs latency = secondsToNs(p_.latency_s);
  while (history_.size() > 1 && history_[1].t_ns <= truth.t_ns - latency) history_.pop_front();
}

tracking::LeaderEstimate OracleLeaderTracker::update(const SensorFrame& messages) {
  if (!messages.odometry.empty()) X_OR_ = messages.odometry.back().X_OR;
  tracking::LeaderEstimate e;
  e.t_ns = messages.t_ns;
  const TimeNs latency = secondsToNs(p_.latency_s);
  if (history_.empty() || history_.front().t_ns > messages.t_ns - latency) return e;  // nothing old enough yet
  const Sample& s = history_.front();
  e.state = tracking::TrackState::kLocked;
  e.has_position = true;
  e.p_OL = X_OR_ * s.p_RL;
  const double c = std::cos(X_OR_.yaw), sn = std::sin(X_OR_.yaw);
  e.v_OL = Eigen::Vector2d(c * s.v_RL.x() - sn * s.v_RL.y(), sn * s.v_RL.x() + c * s.v_RL.y());
  if (p_.position_noise_std_m > 0) {
    e.p_OL += Eigen::Vector2d(noise_.normal(0.0, p_.position_noise_std_m), noise_.normal(0.0, p_.position_noise_std_m));
    e.P(0, 0) = e.P(1, 1) = p_.position_noise_std_m * p_.position_noise_std_m;
  }
  return e;
}

void OraclePathParams::validate() const {
  params::checkFields(*this);
  if (type == Type::kPath && waypoints.empty())
    throw ParamError("waypoints", "a path drive needs at least one waypoint (or type: stand)");
}

PathDrive::PathDrive(const OraclePathParams& params) : p_(params) {
  p_.validate();
  finished_ = p_.type == OraclePathParams::Type::kStand;
}

VelocityCommand PathDrive::command(const Pose2& X_WR, TimeNs t_ns) {
  VelocityCommand cmd;
  if (finished_ || nsToSeconds(t_ns) < p_.start_s) return cmd;
  const Eigen::Vector2d p(X_WR.x, X_WR.y);
  if (!started_) {
    start_W_ = p;
    started_ = true;
  }
  // Path: start, waypoint 0, waypoint 1, ...; segment i goes from corner i to corner i + 1.
  auto corner = [this](std::size_t i) {
    if (i == 0) return start_W_;
    return Eigen::Vector2d(p_.waypoints[i - 1].x_m, p_.waypoints[i - 1].y_m);
  };
  const std::size_t n_corners = p_.waypoints.size() + 1;
  const Eigen::Vector2d goal = corner(n_corners - 1);
  // Advance the segment index while the robot has passed the segment's end (projection beyond it, or
  // within the look-ahead of it); never move back.
  while (segment_ + 2 < n_corners) {
    const Eigen::Vector2d a = corner(segment_), b = corner(segment_ + 1);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? (p - a).dot(ab) / len2 : 1.0;
    if (s < 1.0 && (b - p).norm() > p_.lookahead_m) break;
    ++segment_;
  }
  const bool last_segment = segment_ + 2 >= n_corners;
  if (last_segment && (goal - p).norm() < p_.goal_tolerance_m) {
    finished_ = true;
    return cmd;
  }
  // Projection onto the current segment, and the path length left from there.
  Eigen::Vector2d a = corner(segment_), b = corner(segment_ + 1);
  Eigen::Vector2d ab = b - a;
  double s = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 1.0;
  Eigen::Vector2d q = a + s * ab;
  double remaining_m = (b - q).norm();
  for (std::size_t i = segment_ + 1; i + 1 < n_corners; ++i) remaining_m += (corner(i + 1) - corner(i)).norm();
  if (last_segment) remaining_m = (goal - p).norm();
  // Look-ahead point: walk lookahead_m along the path from the projection.
  double ahead = p_.lookahead_m;
  std::size_t seg = segment_;
  while (true) {
    const double left = (corner(seg + 1) - q).norm();
    if (left >= ahead || seg + 2 >= n_corners) {
      const Eigen::Vector2d dir = corner(seg + 1) - q;
      q = left > 0 ? Eigen::Vector2d(q + dir * std::min(1.0, ahead / left)) : q;
      break;
    }
    ahead -= left;
    q = corner(++seg);
  }
  Eigen::Vector2d d = q - p;
  if (d.norm() < 1e-9) d = goal - p;
  // Slow down over the last metre of the path (1 m/s per metre left, at least 0.1 m/s).
  const double speed = std::min(p_.speed_mps, std::max(0.1, remaining_m));
  const Eigen::Vector2d v_W = d.normalized() * speed;
  const double c = std::cos(X_WR.yaw), sn = std::sin(X_WR.yaw);
  cmd.vx_mps = c * v_W.x() + sn * v_W.y();
  cmd.vy_mps = -sn * v_W.x() + c * v_W.y();
  if (p_.face_motion) cmd.yaw_rate_radps = p_.yaw_gain_per_s * wrapToPi(std::atan2(d.y(), d.x()) - X_WR.yaw);
  return cmd;
}

void OraclePathPlanner::setTruth(const GroundTruth& truth) {
  X_WR_ = truth.X_WR;
  have_truth_ = true;
}

VelocityCommand OraclePathPlanner::plan(const navigation::PlannerInput& input) {
  if (!have_truth_) return {};
  return drive_.command(X_WR_, input.t_ns);
}

OracleFollowerPlanner::OracleFollowerPlanner(const OracleFollowerParams& params, const BaseLimits& limits)
    : p_(params), limits_(limits), set_point_(params.set_point) {
  p_.validate();
}

void OracleFollowerPlanner::setTruth(const GroundTruth& truth) {
  X_WR_ = truth.X_WR;
  have_leader_ = false;
  for (const PersonTruth& person : truth.people) {
    if (!person.is_leader) continue;
    p_WL_ = person.p_W;
    v_WL_ = person.v_W;
    have_leader_ = true;
    if (trail_.empty() || (trail_.back() - p_WL_).norm() >= 0.05) trail_.push_back(p_WL_);
  }
}

Eigen::Vector2d OracleFollowerPlanner::trailVelocity(const Eigen::Vector2d& p_WR) {
  constexpr double kReachedM = 0.5;
  while (trail_.size() > 1 && (trail_.front() - p_WR).norm() < kReachedM) trail_.pop_front();
  if (trail_.empty()) return Eigen::Vector2d::Zero();
  double ahead_m = (p_WL_ - trail_.back()).norm();  // along the path from the front point to the leader
  for (std::size_t i = 0; i + 1 < trail_.size(); ++i) ahead_m += (trail_[i + 1] - trail_[i]).norm();
  if (ahead_m < p_.trail_distance_m) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d to_front = trail_.front() - p_WR;
  const double excess_m = to_front.norm() + ahead_m - p_.trail_distance_m;
  if (to_front.norm() < 1e-9) return Eigen::Vector2d::Zero();
  return to_front.normalized() * (p_.position_gain_per_s * excess_m);
}

VelocityCommand OracleFollowerPlanner::plan(const navigation::PlannerInput& input) {
  if (!have_leader_ || nsToSeconds(input.t_ns) < p_.start_s) return {};
  const Eigen::Vector2d p_WR(X_WR_.x, X_WR_.y);
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();
  if (p_.mode == OracleFollowerParams::Mode::kSetPoint) {
    tracking::LeaderEstimate leader;
    leader.t_ns = input.t_ns;
    leader.state = tracking::TrackState::kLocked;
    leader.has_position = true;
    leader.p_OL = p_WL_;
    leader.v_OL = v_WL_;
    v_W = p_.position_gain_per_s * (set_point_.goal(leader, X_WR_).p_OG - p_WR);
  } else {
    v_W = trailVelocity(p_WR);
  }
  if (v_W.norm() > p_.max_speed_mps) v_W *= p_.max_speed_mps / v_W.norm();
  const double c = std::cos(X_WR_.yaw), sn = std::sin(X_WR_.yaw);
  VelocityCommand cmd;
  cmd.vx_mps = c * v_W.x() + sn * v_W.y();
  cmd.vy_mps = -sn * v_W.x() + c * v_W.y();
  const Eigen::Vector2d to_leader = p_WL_ - p_WR;
  if (to_leader.norm() > 1e-9)
    cmd.yaw_rate_radps = p_.yaw_gain_per_s * wrapToPi(std::atan2(to_leader.y(), to_leader.x()) - X_WR_.yaw);
  return navigation::clampToLimits(cmd, limits_);
}

}  // namespace leash::pipeline
