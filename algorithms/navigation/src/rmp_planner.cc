#include "leash/navigation/rmp_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <utility>
#include <vector>

#include "leash/navigation/footprint_contact.h"

namespace leash::navigation {

const params::Choices<ObstaclePullback>& obstaclePullbackChoices() {
  static const params::Choices<ObstaclePullback> choices{{ObstaclePullback::kBase, "base"},
                                                         {ObstaclePullback::kFootprintPoint, "footprint_point"}};
  return choices;
}

const params::Choices<InitialVelocity>& initialVelocityChoices() {
  static const params::Choices<InitialVelocity> choices{{InitialVelocity::kCommand, "command"},
                                                        {InitialVelocity::kMeasured, "measured"}};
  return choices;
}

struct RmpPlanner::ActiveCell {
  Eigen::Vector3d center;
  Eigen::Vector3d half_extents;
  ObstacleTuning tuning;
};

struct RmpPlanner::PersonTrack {
  std::vector<std::pair<TimeNs, Eigen::Vector2d>> history;  // capture time order
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  bool updated = false;  // a box joined it in this cycle
  PersonBox last;        // the newest box that joined it, with its velocity (for the hold)
  bool confirmed = false;  // at the last update its boxes spanned half of people.velocity_window_s
  bool was_held = false;   // on hold when this cycle's boxes came
};

namespace {

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// Adds the pull-back of one obstacle policy at the footprint's distance from the box, acting on the
/// base position or on the footprint's nearest point (ObstaclePullback).
/// `within_m` > 0: the policy acts only at a clearance below within_m, its metric scaled by a ramp from 0
/// there to 1 at within_m / 2 (the leader's box); 0: always. `v_box` is the box's velocity [m/s, O]: the
/// damping acts on the acting point's velocity relative to it.
void addObstacle(RmpSum<3>& sum, const ObstacleTuning& tuning, const FootprintInfo& footprint, ObstaclePullback pullback,
                 const Eigen::Vector3d& q, const Eigen::Vector3d& qdot, const Eigen::Vector3d& center,
                 const Eigen::Vector3d& half_extents, double within_m = 0.0,
                 const Eigen::Vector2d& v_box = Eigen::Vector2d::Zero()) {
  const FootprintContact contact = footprintContact(footprint, Pose2{q.x(), q.y(), q.z()}, center, half_extents);
  if (contact.distance_m > tuning.r) return;  // no metric: no say
  double scale = 1.0;
  if (within_m > 0.0) {
    if (contact.distance_m >= within_m) return;
    scale = std::min(1.0, 2.0 * (within_m - contact.distance_m) / within_m);
  }
  Eigen::Vector3d n;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // the acting point's offset from the base centre, in O
  if (contact.overlap) {
    n = contact.p_O_robot - contact.p_O_box;
    n.z() = 0.0;
    const double norm = n.norm();
    n = norm > 1e-9 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d(-std::cos(q.z()), -std::sin(q.z()), 0.0);
  } else {
    n = (contact.p_O_robot - contact.p_O_box) / contact.distance_m;
    if (pullback == ObstaclePullback::kFootprintPoint) b = contact.p_O_robot.head<2>() - q.head<2>();
  }
  const double w = qdot.z();
  const Eigen::Vector3d xdot(qdot.x() - w * b.y() - v_box.x(), qdot.y() + w * b.x() - v_box.y(), 0.0);
  Rmp<3> rmp = obstaclePolicy(tuning, contact.distance_m, n, xdot);
  rmp.A *= scale;
  Eigen::Matrix3d J;
  J << 1, 0, -b.y(), 0, 1, b.x(), 0, 0, 0;
  sum.addPulledBack<3>(rmp, J, Eigen::Vector3d(-w * w * b.x(), -w * w * b.y(), 0.0));
}

bool boxesOverlap(const PersonBox& a, const PersonBox& b) {
  return ((a.center - b.center).cwiseAbs() - a.half_extents - b.half_extents).maxCoeff() < 0.0;
}

}  // namespace

RmpPlanner::RmpPlanner(const RmpPlannerParams& params, const SensorSuite& suite,
                       std::unique_ptr<ObstacleSource> obstacles, std::unique_ptr<PeopleSource> people)
    : p_(params),
      footprint_(suite.footprint),
      limits_(suite.limits),
      obstacles_(std::move(obstacles)),
      people_(std::move(people)) {
  p_.validate();
  if (!obstacles_) throw std::invalid_argument("RmpPlanner: no obstacle source");
  if (!people_) throw std::invalid_argument("RmpPlanner: no people source");
  people_tuning_ = p_.people.tuning();
}

RmpPlanner::~RmpPlanner() = default;

Eigen::Vector3d RmpPlanner::clampVelocity(const Eigen::Vector3d& qdot, double yaw) const {
  const Eigen::Vector2d body = rotate(-yaw, qdot.head<2>());
  const VelocityCommand c = clampToLimits({body.x(), body.y(), qdot.z()}, limits_);
  const Eigen::Vector2d o = rotate(yaw, {c.vx_mps, c.vy_mps});
  return {o.x(), o.y(), c.yaw_rate_radps};
}

Eigen::Vector3d RmpPlanner::acceleration(const Eigen::Vector3d& q, const Eigen::Vector3d& qdot, const FollowGoal& goal,
                                         bool record) {
  RmpSum<3> goal_sum, yaw_sum, static_sum, people_sum;
  Eigen::Matrix<double, 2, 3> J_goal;
  J_goal << 1, 0, 0, 0, 1, 0;
  goal_sum.addPulledBack<2>(goalPolicy(p_.goal, q.head<2>(), qdot.head<2>(), goal.p_OG), J_goal);
  const double target = yawTarget(p_.yaw, Pose2{q.x(), q.y(), q.z()}, goal.p_OG, goal.yaw_OG);
  const Eigen::Matrix<double, 1, 3> J_yaw(0, 0, 1);
  yaw_sum.addPulledBack<1>(yawPolicy(p_.yaw, q.z(), qdot.z(), qdot.head<2>().norm(), target), J_yaw);
  for (const ActiveCell& c : active_)
    addObstacle(static_sum, c.tuning, footprint_, p_.obstacle_pullback, q, qdot, c.center, c.half_extents);
  for (const MovingBox& b : moving_) {
    if (b.leader && p_.people.leader_within_m <= 0.0) continue;
    Eigen::Vector3d center = b.center;
    const Eigen::Vector2d w = b.v_O - qdot.head<2>();  // the person's velocity relative to the base's
    const double ww = w.squaredNorm();
    if (ww > 1e-12 && p_.people.predict_horizon_s > 0.0) {
      const double tau = std::clamp(-(center.head<2>() - q.head<2>()).dot(w) / ww, 0.0, p_.people.predict_horizon_s);
      center.head<2>() += tau * b.v_O;
    }
    addObstacle(people_sum, people_tuning_, footprint_, p_.obstacle_pullback, q, qdot, center, b.half_extents,
                b.leader ? p_.people.leader_within_m : 0.0, b.v_O);
  }
  RmpSum<3> total = goal_sum;
  total += yaw_sum;
  total += static_sum;
  total += people_sum;
  const Eigen::Vector3d a = total.resolve().f;
  if (record) {
    cycle_.a_goal = goal_sum.resolve().f;
    cycle_.a_yaw = yaw_sum.resolve().f;
    cycle_.a_static = static_sum.resolve().f;
    cycle_.a_people = people_sum.resolve().f;
    cycle_.a_total = a;
  }
  return a;
}

namespace {

/// A cell's grid key: its level (log2 of its edge over the finest, 0-7) in bits 61-63, its integer
/// position along x, y, z in 20 bits each (cells 2^19 edges apart alias; the query spans metres).
std::uint64_t cellKey(int level, const Eigen::Vector3d& p, double size_m) {
  const auto index = [size_m](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size_m)) + (1 << 19)) & 0xFFFFF;
  };
  return (static_cast<std::uint64_t>(level) << 61) | (index(p.x()) << 41) | (index(p.y()) << 21) | (index(p.z()) << 1);
}

int levelOf(double size_m, double finest_m) {
  return std::clamp(static_cast<int>(std::lround(std::log2(size_m / finest_m))), 0, 7);
}

}  // namespace

void RmpPlanner::indexCells() {
  occupied_.clear();
  levels_present_ = 0;
  const double finest = p_.static_obstacles.finest_cell_m;
  for (const Obstacle& c : cells_) {
    const int level = levelOf(c.size_m, finest);
    levels_present_ |= 1u << level;
    occupied_.insert(cellKey(level, c.center, std::ldexp(finest, level)));
  }
}

bool RmpPlanner::hiddenFrom(const Obstacle& c, const Eigen::Vector2d& p_OR) const {
  const Eigen::Vector2d to_base = p_OR - c.center.head<2>();
  Eigen::Vector3d neighbour = c.center;
  if (std::abs(to_base.x()) >= std::abs(to_base.y())) neighbour.x() += std::copysign(c.size_m, to_base.x());
  else neighbour.y() += std::copysign(c.size_m, to_base.y());
  const double finest = p_.static_obstacles.finest_cell_m;
  for (int level = 0; level < 8; ++level)
    if ((levels_present_ & (1u << level)) && occupied_.count(cellKey(level, neighbour, std::ldexp(finest, level))))
      return true;
  return false;
}

void RmpPlanner::trackPeople(TimeNs now, const Pose2& X_OR) {
  const PeoplePolicyParams& pp = p_.people;
  const TimeNs buffer_ns = secondsToNs(pp.buffer_s);
  for (PersonTrack& t : tracks_) {
    t.updated = false;
    t.was_held = t.history.back().first < now - buffer_ns;
  }
  std::stable_sort(fresh_.begin(), fresh_.end(), [](const PersonBox& a, const PersonBox& b) { return a.t_ns < b.t_ns; });
  std::vector<std::size_t> joined(fresh_.size());
  for (std::size_t i = 0; i < fresh_.size(); ++i) {
    const PersonBox& box = fresh_[i];
    const Eigen::Vector2d c = box.center.head<2>();
    std::size_t best = tracks_.size();
    double best_m = pp.match_radius_m;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const auto& [t_last, c_last] = tracks_[k].history.back();
      const double d = (c_last + nsToSeconds(box.t_ns - t_last) * tracks_[k].velocity - c).norm();
      if (d <= best_m) {
        best = k;
        best_m = d;
      }
    }
    if (best == tracks_.size()) tracks_.emplace_back();
    PersonTrack& track = tracks_[best];
    track.history.emplace_back(box.t_ns, c);
    std::inplace_merge(track.history.begin(), track.history.end() - 1, track.history.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    track.updated = true;
    joined[i] = best;
  }
  const auto max_history = static_cast<std::size_t>(pp.max_boxes);
  for (PersonTrack& t : tracks_) {
    if (!t.updated) continue;
    const Eigen::Vector2d previous = t.velocity;
    const TimeNs newest = t.history.back().first;
    const TimeNs from = newest - secondsToNs(pp.velocity_window_s);
    auto keep = std::find_if(t.history.begin(), t.history.end(), [from](const auto& e) { return e.first >= from; });
    // After a gap in the boxes (the person out of view near the base), the boxes before it, up to
    // buffer_s old, stay in the fit until the window's boxes span half of it again: the estimate goes on
    // from the person's motion instead of falling to zero as they come closest.
    while (keep != t.history.begin() && nsToSeconds(newest - keep->first) < 0.5 * pp.velocity_window_s &&
           std::prev(keep)->first >= newest - buffer_ns)
      --keep;
    if (static_cast<std::size_t>(t.history.end() - keep) > max_history) keep = t.history.end() - static_cast<std::ptrdiff_t>(max_history);
    t.history.erase(t.history.begin(), keep);
    t.velocity.setZero();
    const double span_s = nsToSeconds(newest - t.history.front().first);
    t.confirmed = t.was_held || span_s >= 0.5 * pp.velocity_window_s;
    if (pp.velocity_window_s <= 0.0) continue;
    if (span_s < 0.5 * pp.velocity_window_s) {
      if (t.was_held) t.velocity = previous;  // seen again after a hold: the estimate from before it
      continue;
    }
    double t_mean = 0.0;
    Eigen::Vector2d c_mean = Eigen::Vector2d::Zero();
    for (const auto& [t_ns, c] : t.history) {
      t_mean += nsToSeconds(t_ns - newest);
      c_mean += c;
    }
    const auto n = static_cast<double>(t.history.size());
    t_mean /= n;
    c_mean /= n;
    double stt = 0.0;
    Eigen::Vector2d stc = Eigen::Vector2d::Zero();
    for (const auto& [t_ns, c] : t.history) {
      const double dt = nsToSeconds(t_ns - newest) - t_mean;
      stt += dt * dt;
      stc += dt * (c - c_mean);
    }
    if (stt <= 0.0) continue;
    t.velocity = stc / stt;
    const double speed = t.velocity.norm();
    if (speed > pp.max_speed_mps) t.velocity *= pp.max_speed_mps / speed;
  }
  for (std::size_t i = 0; i < fresh_.size(); ++i) {
    PersonTrack& t = tracks_[joined[i]];
    fresh_[i].v_O = t.velocity;
    if (fresh_[i].t_ns >= t.last.t_ns) t.last = fresh_[i];
  }
  // A track whose newest box is older than buffer_s is on hold while the person is near the base, for at
  // most hold_s; else it is dropped.
  const TimeNs oldest = now - buffer_ns;
  const TimeNs hold_end = oldest - secondsToNs(pp.hold_s);
  // There is one leader: a new box of theirs ends the hold of their old one wherever it was advanced to.
  const bool leader_seen = std::any_of(fresh_.begin(), fresh_.end(), [](const PersonBox& b) { return b.leader; });
  const auto expired = [&](const PersonTrack& t) {
    const TimeNs newest = t.history.back().first;
    if (newest >= oldest) return false;
    if (pp.hold_s <= 0.0 || !t.confirmed || newest < hold_end || (t.last.leader && leader_seen)) return true;
    Eigen::Vector3d center = t.last.center;
    center.head<2>() += nsToSeconds(now - t.last.t_ns) * t.last.v_O;
    return footprintContact(footprint_, X_OR, center, t.last.half_extents).distance_m > pp.hold_within_m;
  };
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), expired), tracks_.end());
  if (tracks_.size() > max_history) {
    std::stable_sort(tracks_.begin(), tracks_.end(), [](const PersonTrack& a, const PersonTrack& b) {
      return a.history.back().first > b.history.back().first;
    });
    tracks_.resize(max_history);
  }
}

bool RmpPlanner::lineBlocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const Eigen::Vector2d d = b - a;
  for (const ActiveCell& c : active_) {
    // Slab test of the segment a + s d, s in [0, 1], against the cell's planar box grown by the clearance.
    const Eigen::Vector2d half = c.half_extents.head<2>().array() + p_.path_fallback.clearance_m;
    double s0 = 0.0, s1 = 1.0;
    bool miss = false;
    for (int k = 0; k < 2 && !miss; ++k) {
      const double lo = c.center[k] - half[k] - a[k], hi = c.center[k] + half[k] - a[k];
      if (std::abs(d[k]) < 1e-12) {
        miss = lo > 0.0 || hi < 0.0;
        continue;
      }
      double t0 = lo / d[k], t1 = hi / d[k];
      if (t0 > t1) std::swap(t0, t1);
      s0 = std::max(s0, t0);
      s1 = std::min(s1, t1);
      miss = s0 > s1;
    }
    if (!miss) return true;
  }
  return false;
}

bool RmpPlanner::lastTrace(PlannerTrace& out, bool with_cells) const {
  out.planned = cycle_.planned;
  out.p_OG = cycle_.p_OG;
  if (with_cells) out.cells = cells_;
  else out.cells.clear();
  out.cells_active = cycle_.static_cells_active;
  out.people_boxes = cycle_.people_boxes;
  out.people.clear();
  for (const PersonBox& b : people_buffer_)
    out.people.push_back({b.center.head<2>(), b.half_extents.head<2>(), b.t_ns, b.source, b.leader, b.v_O});
  out.a_goal = cycle_.a_goal.head<2>();
  out.a_static = cycle_.a_static.head<2>();
  out.a_people = cycle_.a_people.head<2>();
  out.a_total = cycle_.a_total.head<2>();
  out.guard_conditions = cycle_.guard_conditions;
  out.guard_change = cycle_.guard_change;
  return true;
}

Eigen::Vector3d RmpPlanner::guarded(const Pose2& X_OR, const VelocityCommand& v_R, const Eigen::Vector3d& u) {
  std::vector<GuardCondition> conditions;
  const Eigen::Vector2d v_meas = rotate(X_OR.yaw, {v_R.vx_mps, v_R.vy_mps});
  const Eigen::Vector3d excess = Eigen::Vector3d(v_meas.x(), v_meas.y(), v_R.yaw_rate_radps) - reference_;
  const Eigen::Vector2d p_OR(X_OR.x, X_OR.y);
  const auto add = [&](const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents, const Eigen::Vector2d& v_O) {
    const FootprintContact contact = footprintContact(footprint_, X_OR, center, half_extents);
    if (contact.overlap || contact.distance_m >= p_.guard.within_m) return;
    // The planar part of the 3D unit direction: d's rate is n_xy . (planar velocity of the nearest point).
    const Eigen::Vector2d n = (contact.p_O_robot - contact.p_O_box).head<2>() / contact.distance_m;
    if (n.norm() < 1e-6) return;  // the gap is vertical: planar motion does not close it
    conditions.push_back(
        guardCondition(p_.guard, contact.distance_m, n, contact.p_O_robot.head<2>() - p_OR, v_O, excess));
  };
  for (const ActiveCell& c : active_) add(c.center, c.half_extents, Eigen::Vector2d::Zero());
  const std::size_t cell_conditions = conditions.size();
  if (p_.guard.people)
    for (const MovingBox& b : moving_)
      if (!b.leader || p_.people.leader_within_m > 0.0) add(b.center, b.half_extents, b.v_O);
  bool met = true;
  Eigen::Vector3d v = guardCommand(p_.guard, u, conditions, &met);
  if (!met && conditions.size() > cell_conditions) {  // the cells' conditions come first
    conditions.resize(cell_conditions);
    v = guardCommand(p_.guard, u, conditions);
    cycle_.guard_people_dropped = true;
  }
  cycle_.guard_conditions = static_cast<int>(conditions.size());
  cycle_.guard_change = v - u;
  return v;
}

VelocityCommand RmpPlanner::plan(const PlannerInput& in) {
  cycle_ = RmpCycle{};
  fresh_.clear();
  people_->boxes(in, fresh_);
  trackPeople(in.t_ns, in.X_OR);
  // A new box replaces the older ones it overlaps: the same person seen again.
  people_buffer_.erase(std::remove_if(people_buffer_.begin(), people_buffer_.end(),
                                      [this](const PersonBox& old) {
                                        return std::any_of(fresh_.begin(), fresh_.end(), [&](const PersonBox& b) {
                                          return b.t_ns > old.t_ns && boxesOverlap(b, old);
                                        });
                                      }),
                       people_buffer_.end());
  people_buffer_.insert(people_buffer_.end(), fresh_.begin(), fresh_.end());
  const TimeNs oldest = in.t_ns - secondsToNs(p_.people.buffer_s);
  people_buffer_.erase(std::remove_if(people_buffer_.begin(), people_buffer_.end(),
                                      [oldest](const PersonBox& b) { return b.t_ns < oldest; }),
                       people_buffer_.end());
  // People on hold (trackPeople): their newest box rejoins the buffer for this cycle.
  for (const PersonTrack& t : tracks_)
    if (t.history.back().first < oldest) people_buffer_.push_back(t.last);
  const auto max_boxes = static_cast<std::size_t>(p_.people.max_boxes);
  if (people_buffer_.size() > max_boxes) {
    std::stable_sort(people_buffer_.begin(), people_buffer_.end(),
                     [](const PersonBox& a, const PersonBox& b) { return a.t_ns < b.t_ns; });
    people_buffer_.erase(people_buffer_.begin(),
                         people_buffer_.begin() + static_cast<std::ptrdiff_t>(people_buffer_.size() - max_boxes));
  }
  obstacles_->integrate(in, people_buffer_);
  obstacles_->cellsAround({in.X_OR.x, in.X_OR.y, 0.0}, cells_);
  cycle_.static_cells = static_cast<int>(cells_.size());
  cycle_.people_boxes = static_cast<int>(people_buffer_.size());
  if (!in.goal.valid) {
    reference_.setZero();
    return {};
  }
  cycle_.planned = true;
  const PathFallbackParams& fb = p_.path_fallback;
  if (fb.enabled && (leader_path_.empty() || (in.goal.p_OL - leader_path_.back()).norm() >= fb.spacing_m)) {
    leader_path_.push_back(in.goal.p_OL);
    if (leader_path_.size() > static_cast<std::size_t>(fb.max_points)) leader_path_.erase(leader_path_.begin());
  }
  moving_.clear();
  for (const PersonBox& b : people_buffer_) {
    Eigen::Vector3d center = b.center;
    center.head<2>() += nsToSeconds(in.t_ns - b.t_ns) * b.v_O;
    moving_.push_back({center, b.half_extents, b.v_O, b.leader});
  }

  // Cells no footprint point can bring within their activation radius during this cycle stay out, and
  // so do cells above the base and (surface_only) cells behind another cell as seen from the base.
  const double footprint_radius = 0.5 * std::hypot(footprint_.length_m, footprint_.width_m);
  const double reach = (std::hypot(limits_.max_vx_mps, limits_.max_vy_mps) +
                        footprint_radius * limits_.max_yaw_rate_radps) * p_.control_period_s;
  const Eigen::Vector2d p_OR(in.X_OR.x, in.X_OR.y);
  active_.clear();
  const double overhead_m = footprint_.height_m + p_.static_obstacles.overhead_margin_m;
  if (p_.static_obstacles.surface_only) indexCells();
  for (const Obstacle& c : cells_) {
    if (c.center.z() - 0.5 * c.size_m > overhead_m) continue;  // the base passes under it
    if (p_.static_obstacles.surface_only && hiddenFrom(c, p_OR)) continue;
    const ObstacleTuning t = p_.static_obstacles.tuningFor(c.size_m);
    const double lower_bound = (c.center.head<2>() - p_OR).norm() - footprint_radius - std::sqrt(0.5) * c.size_m;
    if (lower_bound <= t.r + reach) active_.push_back({c.center, Eigen::Vector3d::Constant(0.5 * c.size_m), t});
  }
  cycle_.static_cells_active = static_cast<int>(active_.size());

  FollowGoal goal = in.goal;
  if (fb.enabled && lineBlocked(p_OR, goal.p_OG)) {
    for (auto it = leader_path_.rbegin(); it != leader_path_.rend(); ++it) {
      if (!lineBlocked(p_OR, *it)) {
        goal.p_OG = *it;
        cycle_.path_fallback = true;
        break;
      }
    }
  }
  cycle_.p_OG = goal.p_OG;

  Eigen::Vector3d q(in.X_OR.x, in.X_OR.y, in.X_OR.yaw);
  Eigen::Vector3d qdot = reference_;
  if (p_.initial_velocity == InitialVelocity::kMeasured) {
    const Eigen::Vector2d v = rotate(in.X_OR.yaw, {in.v_R.vx_mps, in.v_R.vy_mps});
    qdot = {v.x(), v.y(), in.v_R.yaw_rate_radps};
  }
  qdot = clampVelocity(qdot, q.z());
  const double dt = p_.control_period_s / p_.substeps;
  for (int k = 0; k < p_.substeps; ++k) {
    Eigen::Vector3d a = acceleration(q, qdot, goal, k == 0);
    const double planar = a.head<2>().norm();
    if (limits_.max_accel_mps2 > 0.0 && planar > limits_.max_accel_mps2)
      a.head<2>() *= limits_.max_accel_mps2 / planar;
    if (limits_.max_yaw_accel_radps2 > 0.0)
      a.z() = std::clamp(a.z(), -limits_.max_yaw_accel_radps2, limits_.max_yaw_accel_radps2);
    const Eigen::Vector3d next = clampVelocity(qdot + a * dt, q.z());
    q += 0.5 * (qdot + next) * dt;
    qdot = next;
  }
  if (p_.guard.enabled) qdot = guarded(in.X_OR, in.v_R, qdot);
  const Eigen::Vector2d body = rotate(-in.X_OR.yaw, qdot.head<2>());
  const VelocityCommand cmd = clampToLimits({body.x(), body.y(), qdot.z()}, limits_);
  const Eigen::Vector2d o = rotate(in.X_OR.yaw, {cmd.vx_mps, cmd.vy_mps});
  reference_ = {o.x(), o.y(), cmd.yaw_rate_radps};
  return cmd;
}

}  // namespace leash::navigation
