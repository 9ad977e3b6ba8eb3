#include "leash/baselines/tracking/beacon_only.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::baselines::tracking {

using leash::tracking::AoaBearing;
using leash::tracking::LeaderEstimate;
using leash::tracking::TrackState;

void BeaconOnlyParams::validate() const {
  params::checkFields(*this);
  if (!(min_height_m < max_height_m))
    throw ParamError("max_height_m", "expected a number > min_height_m = " + params::formatNumber(min_height_m) +
                                         ", got " + params::formatNumber(max_height_m));
  if (!(min_range_m < max_range_m))
    throw ParamError("max_range_m", "expected a number > min_range_m = " + params::formatNumber(min_range_m) +
                                        ", got " + params::formatNumber(max_range_m));
}

BeaconOnlyTracker::BeaconOnlyTracker(const BeaconOnlyParams& params, const SensorSuite& suite,
                                     std::unique_ptr<aoa::Estimator> estimator)
    : p_(params), suite_(suite), estimator_(std::move(estimator)), median_(params.median_window) {
  p_.validate();
  if (!estimator_) throw std::invalid_argument("BeaconOnlyTracker: no AoA estimator");
  if (!suite_.has_aoa) throw std::invalid_argument("BeaconOnlyTracker: the sensor suite has no AoA sensor");
}

std::optional<double> BeaconOnlyTracker::sectorRange(const LidarScan& scan, double bearing_R,
                                                     std::optional<double> expected_m, double gate_m) const {
  const Pose3& X_RL = suite_.lidar.X_RL;
  const Eigen::Vector2d p_RA = suite_.aoa.X_RA.p.head<2>();
  const Eigen::Vector2d ray(std::cos(bearing_R), std::sin(bearing_R));
  std::vector<double> ranges;
  for (const LidarPoint& pt : scan.points) {
    if (!pt.valid) continue;
    const Eigen::Vector3d p_R = X_RL * Eigen::Vector3d(pt.x, pt.y, pt.z);
    if (p_R.z() < p_.min_height_m || p_R.z() > p_.max_height_m) continue;
    const Eigen::Vector2d d = p_R.head<2>() - p_RA;
    const double r = d.norm();
    if (r < p_.min_range_m || r > p_.max_range_m) continue;
    const double along = d.dot(ray);
    if (along <= 0 || std::abs(ray.x() * d.y() - ray.y() * d.x()) > p_.corridor_half_width_m) continue;
    ranges.push_back(r);
  }
  std::sort(ranges.begin(), ranges.end());
  std::optional<double> best;
  for (std::size_t i = 0, j = 0; i < ranges.size(); ++i) {
    j = std::max(j, i);
    while (j < ranges.size() && ranges[j] <= ranges[i] + p_.group_depth_m) ++j;
    if (j - i < static_cast<std::size_t>(p_.min_returns)) continue;
    const double r = ranges[i + (j - i) / 2] + p_.surface_to_centre_m;
    if (!expected_m) return r;
    if (std::abs(r - *expected_m) <= gate_m && (!best || std::abs(r - *expected_m) < std::abs(*best - *expected_m)))
      best = r;
  }
  return best;
}

LeaderEstimate BeaconOnlyTracker::update(const SensorFrame& messages) {
  if (!messages.odometry.empty()) X_OR_ = messages.odometry.back().X_OR;
  bearings_.clear();
  const Eigen::Matrix3d& R_RA = suite_.aoa.X_RA.R;
  const double yaw_RA = std::atan2(R_RA(1, 0), R_RA(0, 0));
  if (p_.lidar_walls && suite_.has_lidar && !messages.lidar.empty() && !messages.aoa.empty() &&
      estimator_->usesKnownWalls()) {
    std::vector<aoa::KnownWall> walls =
        leash::tracking::wallsFromScan(messages.lidar.back(), suite_.lidar.X_RL, suite_.aoa.X_RA, p_.walls, wall_rng_);
    // A wall between the array and the leader (who stands behind it) reflects nothing of the beacon.
    if (range_m_ && bearing_R_) leash::tracking::dropWallsInFrontOf(walls, wrapToPi(*bearing_R_ - yaw_RA), *range_m_);
    estimator_->setKnownWalls(walls);
    // A leader standing in front of a wall is not behind it: the wall test looks near the known range.
    if (range_m_) estimator_->setRangeHint(std::max(0.0, *range_m_ - p_.wall_range_margin_m), *range_m_ + p_.wall_range_margin_m);
  }
  for (const AoaCycle& cycle : messages.aoa) {
    const aoa::Estimate e = estimator_->estimate(cycle);
    AoaBearing b;
    b.t_ns = cycle.t_ns;
    b.valid = e.valid;
    if (e.valid) {
      b.raw_A_rad = e.bearing_rad;
      const int n_candidates = std::min(e.num_candidates, aoa::kMaxBearingCandidates);
      double chosen = e.bearing_rad;
      if (p_.candidate_continuity_deg > 0.0 && used_A_ &&
          std::abs(angleDiff(e.bearing_rad, *used_A_)) > deg2rad(p_.candidate_continuity_deg)) {
        std::optional<double> nearest;
        for (int k = 1; k < n_candidates; ++k) {
          const double c = e.candidates[static_cast<std::size_t>(k)].bearing_rad;
          const double off = std::abs(angleDiff(c, *used_A_));
          if (off <= deg2rad(p_.candidate_continuity_deg) &&
              (!nearest || off < std::abs(angleDiff(*nearest, *used_A_))))
            nearest = c;
        }
        // Counted while the first stays far, found or not: after candidate_continuity_cycles the firsts go
        // in until the filter has followed them (a first near the filtered bearing again resets it).
        if (far_in_a_row_ < p_.candidate_continuity_cycles) {
          ++far_in_a_row_;
          if (nearest) chosen = *nearest;
        }
      } else {
        far_in_a_row_ = 0;
      }
      for (int k = 0; k < n_candidates; ++k) {
        const double c = e.candidates[static_cast<std::size_t>(k)].bearing_rad;
        if (c != chosen) b.more_A_rad.push_back(c);
      }
      b.used_A_rad = median_.push(chosen);
      used_A_ = b.used_A_rad;
      bearing_R_ = wrapToPi(b.used_A_rad + yaw_RA);
      bearing_t_ns_ = messages.t_ns;
    }
    bearings_.push_back(b);
  }
  if (bearing_R_ && suite_.has_lidar && !messages.lidar.empty()) {
    std::optional<double> expected;
    double gate = 0.0;
    if (last_p_OL_) {
      expected = (X_OR_.inverse() * *last_p_OL_ - suite_.aoa.X_RA.p.head<2>()).norm();
      gate = p_.range_gate_m + p_.max_range_rate_mps * nsToSeconds(messages.t_ns - range_t_ns_);
    }
    if (const auto r = sectorRange(messages.lidar.back(), *bearing_R_, expected, gate)) {
      range_m_ = r;
      range_t_ns_ = messages.t_ns;
    } else if (expected) {
      // Nothing along the bearing that can be the leader: as far as the range goes, it is where it was last.
      range_m_ = expected;
    }
  }

  LeaderEstimate& e = estimate_;
  e.t_ns = messages.t_ns;
  if (!bearing_R_) return e;  // searching
  if (!range_m_) {
    e.state = TrackState::kTentative;
    return e;
  }
  const bool stale = nsToSeconds(messages.t_ns - bearing_t_ns_) > p_.lost_after_s;
  e.state = stale ? TrackState::kLost : TrackState::kLocked;
  if (stale) return e;  // keep the last position
  const Eigen::Vector2d p_R = suite_.aoa.X_RA.p.head<2>() + *range_m_ * Eigen::Vector2d(std::cos(*bearing_R_), std::sin(*bearing_R_));
  const Eigen::Vector2d p_O = X_OR_ * p_R;
  if (last_p_OL_ && messages.t_ns > last_p_t_ns_) {
    const double dt = nsToSeconds(messages.t_ns - last_p_t_ns_);
    const Eigen::Vector2d measured = (p_O - *last_p_OL_) / dt;
    const double alpha = 1.0 - std::exp(-dt / p_.velocity_time_constant_s);
    e.v_OL += alpha * (measured - e.v_OL);
  }
  last_p_OL_ = p_O;
  last_p_t_ns_ = messages.t_ns;
  e.p_OL = p_O;
  e.has_position = true;
  return e;
}

}  // namespace leash::baselines::tracking
