#include "leash/navigation/rmp_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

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

namespace {

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// Adds the pull-back of one obstacle policy at the footprint's distance from the box, acting on the
/// base position or on the footprint's nearest point (ObstaclePullback).
/// `within_m` > 0: the policy acts only at a clearance below within_m, its metric scaled by a ramp from 0
/// there to 1 at within_m / 2 (the leader's box); 0: always.
void addObstacle(RmpSum<3>& sum, const ObstacleTuning& tuning, const FootprintInfo& footprint, ObstaclePullback pullback,
                 const Eigen::Vector3d& q, const Eigen::Vector3d& qdot, const Eigen::Vector3d& center,
                 const Eigen::Vector3d& half_extents, double within_m = 0.0) {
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
  const Eigen::Vector3d xdot(qdot.x() - w * b.y(), qdot.y() + w * b.x(), 0.0);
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
  for (const PersonBox& b : people_buffer_) {
    if (b.leader && p_.people.leader_within_m <= 0.0) continue;
    addObstacle(people_sum, people_tuning_, footprint_, p_.obstacle_pullback, q, qdot, b.center, b.half_extents,
                b.leader ? p_.people.leader_within_m : 0.0);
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

bool RmpPlanner::lastTrace(PlannerTrace& out, bool with_cells) const {
  out.planned = cycle_.planned;
  out.p_OG = cycle_.p_OG;
  if (with_cells) out.cells = cells_;
  else out.cells.clear();
  out.cells_active = cycle_.static_cells_active;
  out.people_boxes = cycle_.people_boxes;
  out.a_goal = cycle_.a_goal.head<2>();
  out.a_static = cycle_.a_static.head<2>();
  out.a_people = cycle_.a_people.head<2>();
  out.a_total = cycle_.a_total.head<2>();
  return true;
}

VelocityCommand RmpPlanner::plan(const PlannerInput& in) {
  cycle_ = RmpCycle{};
  fresh_.clear();
  people_->boxes(in, fresh_);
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
  cycle_.p_OG = in.goal.p_OG;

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

  Eigen::Vector3d q(in.X_OR.x, in.X_OR.y, in.X_OR.yaw);
  Eigen::Vector3d qdot = reference_;
  if (p_.initial_velocity == InitialVelocity::kMeasured) {
    const Eigen::Vector2d v = rotate(in.X_OR.yaw, {in.v_R.vx_mps, in.v_R.vy_mps});
    qdot = {v.x(), v.y(), in.v_R.yaw_rate_radps};
  }
  qdot = clampVelocity(qdot, q.z());
  const double dt = p_.control_period_s / p_.substeps;
  for (int k = 0; k < p_.substeps; ++k) {
    Eigen::Vector3d a = acceleration(q, qdot, in.goal, k == 0);
    const double planar = a.head<2>().norm();
    if (limits_.max_accel_mps2 > 0.0 && planar > limits_.max_accel_mps2)
      a.head<2>() *= limits_.max_accel_mps2 / planar;
    if (limits_.max_yaw_accel_radps2 > 0.0)
      a.z() = std::clamp(a.z(), -limits_.max_yaw_accel_radps2, limits_.max_yaw_accel_radps2);
    const Eigen::Vector3d next = clampVelocity(qdot + a * dt, q.z());
    q += 0.5 * (qdot + next) * dt;
    qdot = next;
  }
  const Eigen::Vector2d body = rotate(-in.X_OR.yaw, qdot.head<2>());
  const VelocityCommand cmd = clampToLimits({body.x(), body.y(), qdot.z()}, limits_);
  const Eigen::Vector2d o = rotate(in.X_OR.yaw, {cmd.vx_mps, cmd.vy_mps});
  reference_ = {o.x(), o.y(), cmd.yaw_rate_radps};
  return cmd;
}

}  // namespace leash::navigation
