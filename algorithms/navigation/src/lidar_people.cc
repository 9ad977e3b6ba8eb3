#include "leash/navigation/lidar_people.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::navigation {

namespace {

constexpr double kSecondsPerNs = 1e-9;

Pose2 lerp(const Pose2& a, const Pose2& b, double s) {
  Pose2 X;
  X.x = a.x + s * (b.x - a.x);
  X.y = a.y + s * (b.y - a.y);
  X.yaw = wrapToPi(a.yaw + s * wrapToPi(b.yaw - a.yaw));
  return X;
}

/// Horizontal distance from p to the box's footprint (0 inside).
double horizontalDistance(const mapping::Box3& box, const Eigen::Vector2d& p) {
  const double dx = std::max({box.min_M.x() - p.x(), 0.0, p.x() - box.max_M.x()});
  const double dy = std::max({box.min_M.y() - p.y(), 0.0, p.y() - box.max_M.y()});
  return std::hypot(dx, dy);
}

/// The largest log-odds of the map at p and at the eight points margin_m beside it (horizontally).
double nearLogOdds(const mapping::OccupancyMap& map, const Eigen::Vector3d& p, double margin_m) {
  double best = -std::numeric_limits<double>::infinity();
  for (int ix = -1; ix <= 1; ++ix)
    for (int iy = -1; iy <= 1; ++iy) best = std::max(best, map.logOdds(p + Eigen::Vector3d(ix * margin_m, iy * margin_m, 0.0)));
  return best;
}

}  // namespace

void LidarPeopleParams::validate() const {
  params::checkFields(*this);
  if (!(min_height_m < max_height_m))
    throw ParamError("max_height_m", "expected a number > min_height_m = " + params::formatNumber(min_height_m) +
                                         ", got " + params::formatNumber(max_height_m));
}

LidarPeople::LidarPeople(const LidarPeopleParams& params) : p_(params) { p_.validate(); }

void LidarPeople::update(const LidarScan& scan, const LidarInfo& lidar, const Pose2& X_OR_start, const Pose2& X_OR_end,
                         const std::vector<TimedBox>& camera_boxes, const mapping::OccupancyMap* map, bool has_leader,
                         const Eigen::Vector2d& leader_O, double leader_radius_m, std::vector<PersonBox>& out) {
  clusters_.clear();
  const std::size_t first_out = out.size();
  if (scan.num_rings < 0 || scan.azimuth_steps < 0 ||
      scan.points.size() != static_cast<std::size_t>(scan.num_rings) * static_cast<std::size_t>(scan.azimuth_steps))
    throw std::invalid_argument("LidarPeople: a scan of " + std::to_string(scan.points.size()) + " points for " +
                                std::to_string(scan.num_rings) + " rings x " + std::to_string(scan.azimuth_steps) +
                                " columns");
  // A revolution's duration; a description without a rate (recorded data) places every column at scan.t_ns.
  const double period_s = lidar.model.rate_hz > 0 ? 1.0 / lidar.model.rate_hz : 0.0;
  const double reach_m = p_.radius_m + 1.0;

  // The body band projected onto the ground: per column, the nearest return in the height band, in a
  // horizontal frame at the LiDAR's position at the revolution's start (so the range gate is the LiDAR's).
  band_.num_rings = 1;
  band_.azimuth_steps = scan.azimuth_steps;
  band_.t_ns = scan.t_ns;
  band_.points.assign(static_cast<std::size_t>(scan.azimuth_steps), LidarPoint{});
  band_O_.assign(static_cast<std::size_t>(scan.azimuth_steps), Eigen::Vector3d::Zero());
  band_t_.assign(static_cast<std::size_t>(scan.azimuth_steps), scan.t_ns);
  const Pose3 X_OL_start = X_OR_start.toPose3() * lidar.X_RL;
  const Eigen::Vector2d origin_O = X_OL_start.p.head<2>();
  const bool see_past = p_.see_past_static && map != nullptr;
  for (int a = 0; a < scan.azimuth_steps; ++a) {
    const double s = scan.azimuth_steps > 0 ? static_cast<double>(a) / scan.azimuth_steps : 0.0;
    const Pose3 X_OL = lerp(X_OR_start, X_OR_end, s).toPose3() * lidar.X_RL;
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < scan.num_rings; ++r) {
      const LidarPoint& q = scan.points[static_cast<std::size_t>(a) * static_cast<std::size_t>(scan.num_rings) +
                                        static_cast<std::size_t>(r)];
      if (!q.valid || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) continue;
      const Eigen::Vector3d p_O = X_OL * Eigen::Vector3d(q.x, q.y, q.z);
      if (p_O.z() < p_.min_height_m || p_O.z() > p_.max_height_m) continue;
      const double d = (p_O.head<2>() - X_OL.p.head<2>()).norm();
      if (d > reach_m || d >= best) continue;
      if (see_past && map->logOdds(p_O) >= p_.static_map_sure_log_odds) continue;  // the static scene
      best = d;
      LidarPoint& b = band_.points[static_cast<std::size_t>(a)];
      b.valid = true;
      b.x = static_cast<float>(p_O.x() - origin_O.x());
      b.y = static_cast<float>(p_O.y() - origin_O.y());
      b.z = 0.0f;
      b.range_m = static_cast<float>(d);
      b.azimuth_rad = q.azimuth_rad;
      band_O_[static_cast<std::size_t>(a)] = p_O;
      band_t_[static_cast<std::size_t>(a)] = scan.t_ns + static_cast<TimeNs>(std::llround(s * period_s * 1e9));
    }
  }
  const std::vector<perception::PlanarPerson> people = perception::extractPlanarPeople(band_, p_.clusters);

  const Eigen::Vector2d base_O = lerp(X_OR_start, X_OR_end, 0.5) * Eigen::Vector2d::Zero();
  const TimeNs oldest_track_ns = scan.t_ns - static_cast<TimeNs>(std::llround(p_.track_window_s * 1e9));
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return t.centres.back().first < oldest_track_ns; }),
                tracks_.end());
  std::vector<bool> track_taken(tracks_.size(), false);
  const TimeNs camera_oldest_ns = scan.t_ns - static_cast<TimeNs>(std::llround(p_.camera_box_window_s * 1e9));

  for (const perception::PlanarPerson& person : people) {
    if (person.points.empty()) continue;
    const Eigen::Vector2d centre_O = origin_O + person.centre_L;
    if ((centre_O - base_O).norm() > p_.radius_m) continue;
    Cluster c;
    c.centre_O = centre_O;
    c.width_m = person.width_m;
    for (const TimedBox& b : camera_boxes)
      if (b.t_ns >= camera_oldest_ns && horizontalDistance(b.box, centre_O) <= p_.camera_box_margin_m) c.explained = true;
    if (c.explained) {
      clusters_.push_back(c);
      continue;
    }
    // The middle column's firing time stamps the cluster.
    const int mid = person.points[person.points.size() / 2];
    const TimeNs t_ns = band_t_[static_cast<std::size_t>(mid)];

    int nearest = -1;
    double nearest_d = p_.track_match_m;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (track_taken[i]) continue;
      const double d = (tracks_[i].centres.back().second - centre_O).norm();
      if (d <= nearest_d) {
        nearest_d = d;
        nearest = static_cast<int>(i);
      }
    }
    if (nearest < 0) {
      Track t;
      t.first_ns = t_ns;
      t.first = centre_O;
      tracks_.push_back(t);
      track_taken.push_back(true);
      nearest = static_cast<int>(tracks_.size()) - 1;
    } else {
      track_taken[static_cast<std::size_t>(nearest)] = true;
    }
    Track& track = tracks_[static_cast<std::size_t>(nearest)];
    track.centres.emplace_back(t_ns, centre_O);
    while (track.centres.size() > 2 && track.centres.front().first < t_ns - static_cast<TimeNs>(std::llround(p_.track_window_s * 1e9)))
      track.centres.pop_front();
    track.max_displacement_m = std::max(track.max_displacement_m, (centre_O - track.first).norm());
    const double span_s = static_cast<double>(track.centres.back().first - track.centres.front().first) * kSecondsPerNs;
    c.speed_mps = span_s > 0 ? (track.centres.back().second - track.centres.front().second).norm() / span_s : 0.0;

    if (map) {
      int on = 0, sure = 0;
      for (const int i : person.points) {
        const double l = nearLogOdds(*map, band_O_[static_cast<std::size_t>(i)], p_.static_map_margin_m);
        on += l > map->occupiedThreshold() ? 1 : 0;  // the map's own isOccupied rule
        sure += l >= p_.static_map_sure_log_odds ? 1 : 0;
      }
      const double needed = p_.static_map_fraction * static_cast<double>(person.points.size());
      c.on_map = static_cast<double>(on) >= needed;
      c.on_map_sure = static_cast<double>(sure) >= needed;
    }
    const bool static_by_time = p_.static_after_s > 0 &&
                                static_cast<double>(t_ns - track.first_ns) * kSecondsPerNs >= p_.static_after_s &&
                                track.max_displacement_m <= p_.static_displacement_m;
    c.is_static = c.on_map_sure || (c.on_map && c.speed_mps < p_.moving_speed_mps) || static_by_time;
    if (c.is_static) {
      clusters_.push_back(c);
      continue;
    }

    PersonBox box;
    const Eigen::Vector2d away = person.centre_L.norm() > 1e-9 ? Eigen::Vector2d(person.centre_L.normalized())
                                                                : Eigen::Vector2d::Zero();
    const Eigen::Vector2d axis = centre_O + away * (2.0 / kPi) * 0.5 * person.width_m;
    box.center = Eigen::Vector3d(axis.x(), axis.y(), 0.5 * p_.person_height_m);
    box.half_extents = Eigen::Vector3d(p_.person_radius_m, p_.person_radius_m, 0.5 * p_.person_height_m);
    box.t_ns = t_ns;
    box.source = PersonSource::kLidar;
    c.boxed = true;
    clusters_.push_back(c);
    out.push_back(box);
  }

  if (has_leader && leader_radius_m > 0) {
    PersonBox* leader = nullptr;
    double best = leader_radius_m;
    for (std::size_t i = first_out; i < out.size(); ++i) {
      PersonBox& b = out[i];
      const double d = (b.center.head<2>() - leader_O).norm();
      if (d <= best) {
        best = d;
        leader = &b;
      }
    }
    if (leader) leader->leader = true;
  }
}

}  // namespace leash::navigation
