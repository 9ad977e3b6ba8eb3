// People of the simulated world (leash/sim/people.h): behaviours, integration and the contact step.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/sim/people.h"

namespace leash::sim {
namespace {

/// Reads the replay file (or nothing when disabled), keeping the first max_people tracks by ped_id.
recorded::EthUcyReplay loadReplay(const EthUcyCrowdParams& p) {
  if (!p.enabled) return recorded::EthUcyReplay({});
  std::vector<recorded::PersonTrack> tracks = recorded::readEthUcy(p.path, p.file);
  if (p.max_people > 0 && tracks.size() > static_cast<std::size_t>(p.max_people))
    tracks.resize(static_cast<std::size_t>(p.max_people));
  return recorded::EthUcyReplay(std::move(tracks), p.file.max_gap_s);
}

/// True if a static object spanning [z_min, z_max] reaches into a body of this height standing on the ground.
bool reachesBody(double z_min, double z_max, double height_m) { return z_min < height_m && z_max > 0.0; }

bool boxReaches(const Box& b, double height_m) {
  return reachesBody(b.center_W.z() - b.half_size.z(), b.center_W.z() + b.half_size.z(), height_m);
}

bool cylinderReaches(const Cylinder& c, double height_m) { return reachesBody(c.z_min_m, c.z_max_m, height_m); }

/// Speed below which a person counts as standing (its heading is kept) [m/s].
constexpr double kStandingSpeedMps = 0.05;

/// `p` with its per-seed variation applied (PersonVariationParams: the draw order is its contract);
/// `speed_factor` receives the factor for the desired speed (1 without variation).
PersonParams variedPerson(const PersonParams& p, std::uint64_t seed, double& speed_factor) {
  speed_factor = 1.0;
  if (p.vary.none()) return p;
  const PersonVariationParams& v = p.vary;
  Rng rng(seed, "people/" + std::to_string(p.id) + "/vary");
  PersonParams out = p;
  out.start_s = std::max(0.0, p.start_s + rng.uniform(-v.start_s, v.start_s));
  speed_factor = rng.uniform(1.0 - v.speed_fraction, 1.0 + v.speed_fraction);
  out.x_m += rng.uniform(-v.position_m, v.position_m);
  out.y_m += rng.uniform(-v.position_m, v.position_m);
  for (WaypointParams& w : out.waypoints) {
    w.x_m += rng.uniform(-v.position_m, v.position_m);
    w.y_m += rng.uniform(-v.position_m, v.position_m);
  }
  for (WaypointParams& w : out.waypoints) {
    const double stop = std::max(0.0, w.stop_s + rng.uniform(-v.stop_s, v.stop_s));
    if (w.stop_s > 0.0) w.stop_s = stop;
    w.speed_mps *= speed_factor;
  }
  return out;
}

}  // namespace

People::People(const PeopleParams& params, World& world, std::uint64_t seed)
    : sf_((params.validate(), params.social_force)),
      world_(&world),
      replay_(loadReplay(params.replay)),
      boxes_(world.boxes()),
      cylinders_(world.cylinders()) {
  for (std::size_t i = 0; i < params.people.size(); ++i) {
    const PersonParams& p = params.people[i];
    if (world.classOf(p.id) != SemanticClass::kNone)
      throw ParamError("people[" + std::to_string(i) + "].id",
                       "expected an id not used by an object of the world, got " + std::to_string(p.id));
  }
  for (const recorded::PersonTrack& track : replay_.tracks()) {
    const long long id = static_cast<long long>(params.replay.id_offset) + track.id;
    bool used = world.classOf(static_cast<int>(id)) != SemanticClass::kNone;
    for (const PersonParams& p : params.people) used = used || p.id == id;
    if (used || id > 2147483647LL || id < 1)
      throw ParamError("replay.id_offset", "expected an offset that gives replayed people unused ids, but ped_id " +
                                               std::to_string(track.id) + " gets id " + std::to_string(id) +
                                               ", which is already used");
  }

  agents_.reserve(params.people.size() + replay_.tracks().size());
  for (const PersonParams& p : params.people) {
    Agent a;
    double speed_factor = 1.0;
    a.spec = variedPerson(p, seed, speed_factor);
    Rng rng(seed, "people/" + std::to_string(p.id));
    const double drawn = std::clamp(rng.normal(sf_.desired_speed_mean_mps, sf_.desired_speed_std_mps),
                                    sf_.desired_speed_min_mps, sf_.desired_speed_max_mps);
    a.v0 = (a.spec.desired_speed_mps > 0.0 ? a.spec.desired_speed_mps : drawn) * speed_factor;
    a.speed_cap = sf_.max_speed_factor * a.v0;
    a.dynamic = p.behaviour == PersonBehaviour::kSocialForce || p.behaviour == PersonBehaviour::kCrossBetween ||
                p.behaviour == PersonBehaviour::kAccompanyLeader;
    a.p = Eigen::Vector2d(a.spec.x_m, a.spec.y_m);
    a.heading = wrapToPi(deg2rad(p.heading_deg));
    a.active = a.spec.present_before_start || a.spec.start_s <= 0.0;
    if (p.behaviour == PersonBehaviour::kPath) buildPath(a);
    agents_.push_back(std::move(a));
  }
  for (std::size_t k = 0; k < replay_.tracks().size(); ++k) {
    Agent a;
    a.spec.id = params.replay.id_offset + replay_.tracks()[k].id;
    a.spec.behaviour = PersonBehaviour::kStand;
    a.spec.radius_m = params.replay.radius_m;
    a.spec.height_m = params.replay.height_m;
    a.spec.shape = params.replay.shape;
    a.replayed = true;
    a.track = static_cast<int>(k);
    a.v0 = 0.0;
    agents_.push_back(std::move(a));
  }

  states_.resize(agents_.size());
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    if (a.spec.id == params.leader_id && !a.replayed) leader_index_ = static_cast<int>(i);
    Body body;
    body.id = a.spec.id;
    body.semantic_class = SemanticClass::kPerson;
    body.shape = a.spec.shape;
    body.radius_m = a.spec.radius_m;
    body.height_m = a.spec.height_m;
    body.p_W = kParkedPosition_W;
    states_[i].body_index = world.addBody(body);
  }
  // The t = 0 state of the kinematic people (scripted paths and the replay).
  for (Agent& a : agents_)
    if (!a.dynamic) updateKinematic(a, 0, 0.0, Pose2{});
  publish();
}

void People::buildPath(Agent& a) const {
  const std::vector<WaypointParams>& w = a.spec.waypoints;
  auto legTo = [&](const Eigen::Vector2d& from, const WaypointParams& to, double t_begin) {
    PathLeg leg;
    leg.from = from;
    leg.to = Eigen::Vector2d(to.x_m, to.y_m);
    const double speed = to.speed_mps > 0.0 ? to.speed_mps : a.v0;
    leg.t_begin_s = t_begin;
    leg.t_arrive_s = t_begin + (leg.to - leg.from).norm() / speed;
    leg.t_leave_s = leg.t_arrive_s + to.stop_s;
    return leg;
  };
  Eigen::Vector2d from(a.spec.x_m, a.spec.y_m);
  double t = 0.0;
  for (const WaypointParams& wp : w) {
    a.legs.push_back(legTo(from, wp, t));
    from = a.legs.back().to;
    t = a.legs.back().t_leave_s;
  }
  a.first_cycle_leg = a.legs.size();
  a.cycle_s = 0.0;
  if (a.spec.loop) {
    const double t_cycle_begin = t;
    for (const WaypointParams& wp : w) {
      a.legs.push_back(legTo(from, wp, t));
      from = a.legs.back().to;
      t = a.legs.back().t_leave_s;
    }
    a.cycle_s = t - t_cycle_begin;
    if (a.cycle_s <= 0.0) a.legs.resize(a.first_cycle_leg);  // a zero-length loop without stops: stand at the end
  }
}

void People::evaluatePath(Agent& a, double elapsed_s) const {
  double tau = elapsed_s;
  const double t_first_pass_end = a.legs[a.first_cycle_leg - 1].t_leave_s;
  if (a.cycle_s > 0.0 && tau >= t_first_pass_end)
    tau = t_first_pass_end + std::fmod(tau - t_first_pass_end, a.cycle_s);
  const auto it = std::upper_bound(a.legs.begin(), a.legs.end(), tau,
                                   [](double t, const PathLeg& leg) { return t < leg.t_begin_s; });
  const PathLeg& leg = *(it == a.legs.begin() ? it : it - 1);
  if (a.cycle_s <= 0.0 && tau >= a.legs.back().t_leave_s) {
    a.p = a.legs.back().to;
    a.v.setZero();
    if (a.spec.vanish_at_end) {
      a.active = false;
      a.vanished = true;
    }
    return;
  }
  if (tau < leg.t_arrive_s) {
    const double duration = leg.t_arrive_s - leg.t_begin_s;
    a.p = leg.from + (leg.to - leg.from) * ((tau - leg.t_begin_s) / duration);
    a.v = (leg.to - leg.from) / duration;
  } else {
    a.p = leg.to;
    a.v.setZero();
  }
}

void People::updateKinematic(Agent& a, TimeNs t_ns, double h, const Pose2& X_WR) {
  const double t_s = nsToSeconds(t_ns);
  if (a.replayed) {
    const auto st = replay_.stateAt(replay_.tracks()[static_cast<std::size_t>(a.track)].id, t_ns);
    a.active = st.has_value();
    if (st) {
      a.p = Eigen::Vector2d(st->x_m, st->y_m);
      a.v = Eigen::Vector2d(st->vx_mps, st->vy_mps);
    } else {
      a.v.setZero();
    }
  } else if (a.vanished) {
    a.active = false;
  } else if (t_s < a.spec.start_s) {
    a.active = a.spec.present_before_start;
    a.p = Eigen::Vector2d(a.spec.x_m, a.spec.y_m);
    a.v.setZero();
  } else {
    a.active = true;
    switch (a.spec.behaviour) {
      case PersonBehaviour::kPath:
        evaluatePath(a, t_s - a.spec.start_s);
        break;
      case PersonBehaviour::kBlockRobot:
        if (!a.triggered && h > 0.0 && t_s - h >= a.spec.trigger_s - 1e-9) {  // walks from trigger_s on
          a.triggered = true;
          a.target = X_WR * Eigen::Vector2d(a.spec.distance_ahead_m, 0.0);
        }
        a.v.setZero();
        if (a.triggered && h > 0.0) {
          const Eigen::Vector2d rest = a.target - a.p;
          const double step = a.v0 * h;
          if (rest.norm() <= step) {
            a.p = a.target;
            a.v = rest / h;
          } else {
            a.v = rest.normalized() * a.v0;
            a.p += a.v * h;
          }
        }
        break;
      default:  // kStand
        a.p = Eigen::Vector2d(a.spec.x_m, a.spec.y_m);
        a.v.setZero();
        break;
    }
  }
  if (a.v.norm() > kStandingSpeedMps) a.heading = std::atan2(a.v.y(), a.v.x());
}

Eigen::Vector2d People::desiredVelocity(Agent& a, double t_s, const Pose2& X_WR) {
  a.speed_cap = sf_.max_speed_factor * a.v0;
  if (t_s < a.spec.start_s) return Eigen::Vector2d::Zero();
  // Walk towards `goal` at `speed`; when `arrive`, at most distance / tau (a person that stops there slows
  // down over the last metre; with the driving term's lag it overshoots by ~15 cm and settles back).
  auto towards = [&](const Eigen::Vector2d& goal, double speed, bool arrive) -> Eigen::Vector2d {
    const Eigen::Vector2d d = goal - a.p;
    const double dist = d.norm();
    if (dist <= 1e-9) return Eigen::Vector2d::Zero();
    if (arrive) speed = std::min(speed, dist / sf_.relaxation_time_s);
    return d * (speed / dist);
  };
  const Agent* leader = leader_index_ >= 0 ? &agents_[static_cast<std::size_t>(leader_index_)] : nullptr;
  switch (a.spec.behaviour) {
    case PersonBehaviour::kSocialForce: {
      const std::vector<WaypointParams>& w = a.spec.waypoints;
      if (w.empty()) return Eigen::Vector2d::Zero();
      if (!a.finished) {
        const WaypointParams& goal = w[a.waypoint];
        if ((Eigen::Vector2d(goal.x_m, goal.y_m) - a.p).norm() <= sf_.goal_tolerance_m && a.pause_until_s <= t_s) {
          a.pause_until_s = t_s + goal.stop_s;
          a.hold = Eigen::Vector2d(goal.x_m, goal.y_m);
          if (a.waypoint + 1 < w.size()) {
            ++a.waypoint;
          } else if (a.spec.loop) {
            a.waypoint = 0;
          } else {
            a.finished = true;
          }
        }
      }
      if (a.finished) {
        if (a.spec.vanish_at_end && t_s >= a.pause_until_s) {
          a.active = false;
          a.vanished = true;
          return Eigen::Vector2d::Zero();
        }
        // Holds its final spot: pushed further than the tolerance away, it walks back.
        const Eigen::Vector2d end(w.back().x_m, w.back().y_m);
        if ((end - a.p).norm() <= sf_.goal_tolerance_m) return Eigen::Vector2d::Zero();
        return towards(end, a.v0, true);
      }
      if (t_s < a.pause_until_s) return towards(a.hold, a.v0, true);  // pauses on the waypoint
      const WaypointParams& goal = w[a.waypoint];
      const double speed = goal.speed_mps > 0.0 ? goal.speed_mps : a.v0;
      a.speed_cap = sf_.max_speed_factor * std::max(speed, a.v0);
      const bool last = a.waypoint + 1 == w.size() && !a.spec.loop;
      return towards(Eigen::Vector2d(goal.x_m, goal.y_m), speed, last || goal.stop_s > 0.0);
    }
    case PersonBehaviour::kCrossBetween: {
      if (leader == nullptr || !leader->active) return Eigen::Vector2d::Zero();
      const Eigen::Vector2d p_WR(X_WR.x, X_WR.y);
      const Eigen::Vector2d along = leader->p - p_WR;
      if (along.norm() < 1e-6) return Eigen::Vector2d::Zero();
      const Eigen::Vector2d u = along.normalized();
      const Eigen::Vector2d left(-u.y(), u.x());
      const auto half_periods = static_cast<long long>(std::floor((t_s - a.spec.start_s) / (0.5 * a.spec.period_s)));
      const double side = half_periods % 2 == 0 ? 1.0 : -1.0;
      const Eigen::Vector2d goal = 0.5 * (leader->p + p_WR) + side * 0.5 * a.spec.span_m * left;
      if ((goal - a.p).norm() <= sf_.goal_tolerance_m) return Eigen::Vector2d::Zero();
      return towards(goal, a.v0, true);
    }
    case PersonBehaviour::kAccompanyLeader: {
      if (leader == nullptr || !leader->active) return Eigen::Vector2d::Zero();
      const double c = std::cos(leader->heading), s = std::sin(leader->heading);
      const Eigen::Vector2d goal = leader->p + Eigen::Vector2d(c * a.spec.offset_forward_m - s * a.spec.offset_left_m,
                                                               s * a.spec.offset_forward_m + c * a.spec.offset_left_m);
      a.speed_cap = sf_.max_speed_factor * std::max(a.v0, leader->v.norm());
      Eigen::Vector2d v = leader->v + sf_.follow_gain_per_s * (goal - a.p);
      if (v.norm() > a.speed_cap) v *= a.speed_cap / v.norm();
      return v;
    }
    default:
      return Eigen::Vector2d::Zero();
  }
}

void People::integrate(double t_s, double h, const Pose2& X_WR, double robot_radius_m) {
  const std::size_t n = agents_.size();
  std::vector<Eigen::Vector2d>& acc = acceleration_;
  acc.assign(n, Eigen::Vector2d::Zero());
  const Eigen::Vector2d p_WR(X_WR.x, X_WR.y);
  for (std::size_t i = 0; i < n; ++i) {
    Agent& a = agents_[i];
    if (!a.dynamic || a.vanished) continue;
    if (t_s >= a.spec.start_s && !a.active) {  // appears now
      a.active = true;
      a.p = Eigen::Vector2d(a.spec.x_m, a.spec.y_m);
      a.v.setZero();
    }
    if (!a.active) continue;
    const Eigen::Vector2d v_desired = desiredVelocity(a, t_s, X_WR);
    if (!a.active) continue;  // vanished at its end
    Eigen::Vector2d f = (v_desired - a.v) / sf_.relaxation_time_s;
    for (std::size_t j = 0; j < n; ++j) {
      const Agent& b = agents_[j];
      if (j == i || !b.active) continue;
      f += socialInteraction(a.p, a.v, b.p, b.v, sf_);
    }
    // Obstacle repulsion along the footprint normal, plus the evasion term: the share of the obstacle that
    // lies ahead (-e . normal) turns the push sideways, towards the side the person wants to go (right when
    // the obstacle is dead ahead), so nobody stalls in front of a pillar.
    const double desired_speed = v_desired.norm();
    const Eigen::Vector2d e_desired = desired_speed > 1e-9 ? Eigen::Vector2d(v_desired / desired_speed)
                                                           : Eigen::Vector2d::Zero();
    auto repel = [&](const FootprintDistance& fd) {
      const double d = std::max(fd.distance_m - sf_.social_radius_m, -1.0);
      if (d >= sf_.obstacle_range_m) return;
      const double magnitude = sf_.obstacle_factor * std::exp(-d / sf_.obstacle_sigma_m);
      f += magnitude * fd.normal_W;
      const double ahead = -e_desired.dot(fd.normal_W);
      if (ahead <= 0.0 || sf_.obstacle_evasion == 0.0) return;
      Eigen::Vector2d tangent(fd.normal_W.y(), -fd.normal_W.x());  // normal turned right
      const double along = tangent.dot(e_desired);
      if (along < 0.0 || (along == 0.0 && (e_desired.x() * tangent.y() - e_desired.y() * tangent.x()) > 0.0))
        tangent = -tangent;
      f += sf_.obstacle_evasion * ahead * magnitude * tangent;
    };
    for (const Box& box : boxes_)
      if (boxReaches(box, a.spec.height_m)) repel(footprintDistance(box, a.p));
    for (const Cylinder& cyl : cylinders_)
      if (cylinderReaches(cyl, a.spec.height_m)) repel(footprintDistance(cyl, a.p));
    if (sf_.robot_factor > 0.0) {
      const Eigen::Vector2d away = a.p - p_WR;
      const double r = away.norm();
      const double d = std::max(r - robot_radius_m - sf_.social_radius_m, -1.0);
      if (r > 0.0 && d < sf_.obstacle_range_m) f += sf_.robot_factor * std::exp(-d / sf_.robot_sigma_m) * (away / r);
    }
    acc[i] = f;
  }
  for (std::size_t i = 0; i < n; ++i) {
    Agent& a = agents_[i];
    if (!a.dynamic || !a.active) continue;
    a.v += h * acc[i];  // semi-implicit Euler: the new velocity moves the position
    const double speed = a.v.norm();
    if (speed > a.speed_cap) a.v *= a.speed_cap / speed;
    a.p += h * a.v;
  }
}

void People::resolveContacts() {
  const std::size_t n = agents_.size();
  const double margin = sf_.contact_margin_m;
  for (int iteration = 0; iteration < sf_.contact_iterations; ++iteration) {
    bool moved = false;
    for (std::size_t i = 0; i < n; ++i) {
      Agent& a = agents_[i];
      if (!a.active) continue;
      const double w_a = a.dynamic ? 1.0 : 0.0;
      for (std::size_t j = i + 1; j < n; ++j) {
        Agent& b = agents_[j];
        const double w_b = b.dynamic ? 1.0 : 0.0;
        if (!b.active || w_a + w_b == 0.0) continue;
        const Eigen::Vector2d diff = b.p - a.p;
        const double need = a.spec.radius_m + b.spec.radius_m + margin;
        const double d2 = diff.squaredNorm();
        if (d2 >= need * need) continue;
        const double d = std::sqrt(d2);
        // Coincident centres: separate along a fixed direction (deterministic).
        const Eigen::Vector2d normal = d > 1e-12 ? Eigen::Vector2d(diff / d) : Eigen::Vector2d::UnitX();
        const double share_a = w_a / (w_a + w_b), share_b = w_b / (w_a + w_b);
        const double depth = need - d;
        a.p -= share_a * depth * normal;
        b.p += share_b * depth * normal;
        const double approach = (a.v - b.v).dot(normal);  // > 0: closing in
        if (approach > 0.0) {
          a.v -= share_a * approach * normal;
          b.v += share_b * approach * normal;
        }
        moved = true;
      }
    }
    for (Agent& a : agents_) {
      if (!a.dynamic || !a.active) continue;
      const double need = a.spec.radius_m + margin;
      auto pushOut = [&](const FootprintDistance& fd) {
        if (fd.distance_m >= need) return;
        a.p += (need - fd.distance_m) * fd.normal_W;
        const double into = a.v.dot(fd.normal_W);
        if (into < 0.0) a.v -= into * fd.normal_W;
        moved = true;
      };
      for (const Box& box : boxes_)
        if (boxReaches(box, a.spec.height_m)) pushOut(footprintDistance(box, a.p));
      for (const Cylinder& cyl : cylinders_)
        if (cylinderReaches(cyl, a.spec.height_m)) pushOut(footprintDistance(cyl, a.p));
    }
    if (!moved) break;
  }
}

void People::step(TimeNs t_ns, double dt_s, const Pose2& X_WR, double robot_radius_m) {
  if (!(dt_s > 0.0 && dt_s <= 0.1))
    throw std::invalid_argument("People::step: dt_s must be in (0, 0.1] s, got " + params::formatNumber(dt_s));
  if (!(robot_radius_m >= 0.0 && std::isfinite(robot_radius_m)))
    throw std::invalid_argument("People::step: robot_radius_m must be >= 0, got " +
                                params::formatNumber(robot_radius_m));
  const TimeNs dt_ns = secondsToNs(dt_s);
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / sf_.max_substep_s - 1e-9)));
  const double h = dt_s / substeps;
  for (int k = 1; k <= substeps; ++k) {
    const TimeNs t_sub_ns = t_ns + (dt_ns * k) / substeps;
    const double t_sub_s = nsToSeconds(t_sub_ns);
    for (Agent& a : agents_)
      if (!a.dynamic) updateKinematic(a, t_sub_ns, h, X_WR);
    integrate(t_sub_s, h, X_WR, robot_radius_m);
    resolveContacts();
    for (Agent& a : agents_)
      if (a.dynamic && a.v.norm() > kStandingSpeedMps) a.heading = std::atan2(a.v.y(), a.v.x());
  }
  t_ns_ = t_ns + dt_ns;
  publish();
}

void People::publish() {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const Agent& a = agents_[i];
    PersonState& s = states_[i];
    s.id = a.spec.id;
    s.active = a.active;
    s.p_W = a.active ? a.p : kParkedPosition_W;
    s.v_W = a.active ? a.v : Eigen::Vector2d::Zero();
    s.heading_rad = a.heading;
    s.desired_speed_mps = a.v0;
    s.radius_m = a.spec.radius_m;
    s.height_m = a.spec.height_m;
    s.is_leader = static_cast<int>(i) == leader_index_;
    s.replayed = a.replayed;
    world_->setBodyPosition(s.body_index, s.p_W);
  }
}

int People::indexOf(int id) const {
  for (std::size_t i = 0; i < states_.size(); ++i)
    if (states_[i].id == id) return static_cast<int>(i);
  return -1;
}

double People::leaderHeadingRad() const {
  return leader_index_ >= 0 ? agents_[static_cast<std::size_t>(leader_index_)].heading : 0.0;
}

}  // namespace leash::sim
