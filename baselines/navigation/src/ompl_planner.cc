#include "leash/baselines/navigation/ompl_planner.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "leash/core/angles.h"
#include "leash/core/rng.h"
#include "leash/core/stopwatch.h"

namespace leash::baselines::navigation {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using leash::navigation::Obstacle;
using leash::navigation::PersonBox;
using leash::navigation::PlannerInput;

const params::Choices<OmplAlgorithm>& omplAlgorithmChoices() {
  static const params::Choices<OmplAlgorithm> choices{{OmplAlgorithm::kRrtConnect, "rrt_connect"},
                                                      {OmplAlgorithm::kRrtStar, "rrt_star"}};
  return choices;
}

const char* omplStatusName(OmplStatus status) {
  switch (status) {
    case OmplStatus::kNoGoal: return "no_goal";
    case OmplStatus::kFollowing: return "following";
    case OmplStatus::kReached: return "reached";
    case OmplStatus::kNoPath: return "no_path";
    case OmplStatus::kStartBlocked: return "start_blocked";
  }
  return "?";
}

namespace {

/// Uniform SE(2) sampling in the space's bounds from its own seeded generator (OMPL's default sampler
/// seeds itself from the process-wide seed sequence, which a run cannot reset).
class SeededSe2Sampler final : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]));
    s->setYaw(rng_.uniformReal(-kPi, kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(n->getX() + rng_.uniformReal(-distance, distance), n->getY() + rng_.uniformReal(-distance, distance));
    s->setYaw(n->getYaw() + rng_.uniformReal(-distance, distance));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(rng_.gaussian(m->getX(), stddev), rng_.gaussian(m->getY(), stddev));
    s->setYaw(rng_.gaussian(m->getYaw(), stddev));
    space_->enforceBounds(state);
  }
};

/// RRTConnect with an exact nearest-neighbour structure (OMPL's default, GNAT, draws its own unseeded
/// random numbers) and a seeded generator.
class SeededRrtConnect final : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

/// RRT* likewise.
class SeededRrtStar final : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

/// The path simplifier with a seeded generator.
class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

/// Obstacle boxes in one FCL broad-phase structure.
class World {
 public:
  void clear() {
    manager_.clear();
    objects_.clear();
  }
  /// Adds the box with centre c and half extents h [m, O].
  void add(const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
    auto object = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(2.0 * h.x(), 2.0 * h.y(), 2.0 * h.z()));
    object->setTranslation(c);
    object->computeAABB();
    objects_.push_back(std::move(object));
  }
  void setup() {
    std::vector<fcl::CollisionObjectd*> raw;
    raw.reserve(objects_.size());
    for (const auto& o : objects_) raw.push_back(o.get());
    manager_.registerObjects(raw);
    manager_.setup();
  }
  /// True if `robot` (its AABB computed) touches any box.
  bool collides(fcl::CollisionObjectd& robot) const {
    if (objects_.empty()) return false;
    bool hit = false;
    manager_.collide(&robot, &hit, &World::stopAtContact);
    return hit;
  }

 private:
  static bool stopAtContact(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    bool& hit = *static_cast<bool*>(data);
    if (hit) return true;
    const fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(a, b, request, result);
    hit = result.isCollision();
    return hit;
  }

  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
};

bool boxesOverlap(const PersonBox& a, const PersonBox& b) {
  return ((a.center - b.center).cwiseAbs() - a.half_extents - b.half_extents).maxCoeff() < 0.0;
}

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

struct OmplPlanner::Impl {
  OmplPlannerParams p;
  FootprintInfo footprint;
  BaseLimits limits;
  std::unique_ptr<leash::navigation::ObstacleSource> obstacles;
  std::unique_ptr<leash::navigation::PeopleSource> people;
  Rng rng;
  std::vector<PersonBox> buffer, fresh;
  std::vector<Obstacle> cells;
  World with_margins, without_margins;
  bool world_built = false;
  bool without_margins_built = false;
  bool use_margins = true;  // which world the validity checker reads
  mutable fcl::CollisionObjectd robot;
  ob::SpaceInformationPtr si;  // of the last replan; its checker reads the current world
  std::vector<Pose2> path;
  std::size_t segment = 0;     // the path's segment nearest the base, last cycle
  bool tried = false;          // a replan ran since the goal became valid
  OmplStatus failure = OmplStatus::kNoPath;  // the last replan's status when it found no path
  TimeNs last_replan_ns = 0;
  OmplCycle cycle;

  Impl(const OmplPlannerParams& params, const SensorSuite& suite,
       std::unique_ptr<leash::navigation::ObstacleSource> o, std::unique_ptr<leash::navigation::PeopleSource> pe,
       std::uint64_t seed)
      : p(params),
        footprint(suite.footprint),
        limits(suite.limits),
        obstacles(std::move(o)),
        people(std::move(pe)),
        rng(seed, "planner/ompl"),
        robot(std::make_shared<fcl::Boxd>(std::max(suite.footprint.length_m, 1e-3),
                                          std::max(suite.footprint.width_m, 1e-3),
                                          std::max(suite.footprint.height_m, 1e-3))) {}

  std::uint_fast32_t nextSeed() { return static_cast<std::uint_fast32_t>(rng.nextU64() & 0xffffffffu); }

  bool collides(double x, double y, double yaw, bool margins) const {
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, 0.5 * footprint.height_m);
    robot.setTransform(T);
    robot.computeAABB();
    return (margins ? with_margins : without_margins).collides(robot);
  }

  void buildWorld(World& w, double static_margin, double people_margin) const {
    w.clear();
    const Eigen::Vector3d grow_static(static_margin, static_margin, 0.0);
    for (const Obstacle& c : cells) w.add(c.center, Eigen::Vector3d::Constant(0.5 * c.size_m) + grow_static);
    const Eigen::Vector3d grow_people(people_margin, people_margin, 0.0);
    for (const PersonBox& b : buffer) w.add(b.center, b.half_extents + grow_people);
    w.setup();
  }

  void updatePeople(const PlannerInput& in) {
    fresh.clear();
    people->boxes(in, fresh);
    buffer.erase(std::remove_if(buffer.begin(), buffer.end(),
                                [this](const PersonBox& old) {
                                  return std::any_of(fresh.begin(), fresh.end(), [&](const PersonBox& b) {
                                    return b.t_ns > old.t_ns && boxesOverlap(b, old);
                                  });
                                }),
                 buffer.end());
    buffer.insert(buffer.end(), fresh.begin(), fresh.end());
    const TimeNs oldest = in.t_ns - secondsToNs(p.people_buffer_s);
    buffer.erase(std::remove_if(buffer.begin(), buffer.end(), [oldest](const PersonBox& b) { return b.t_ns < oldest; }),
                 buffer.end());
  }

  /// True if the path from the nearest segment on is free in the current world (the margins'
  /// world unless the last replan dropped them).
  bool restOfPathFree() {
    if (!si || path.size() < 2) return false;
    const auto space = si->getStateSpace();
    ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
    for (std::size_t i = segment; i + 1 < path.size(); ++i) {
      a->setXY(path[i].x, path[i].y);
      a->setYaw(path[i].yaw);
      b->setXY(path[i + 1].x, path[i + 1].y);
      b->setYaw(path[i + 1].yaw);
      if (!si->checkMotion(a.get(), b.get())) return false;
    }
    return true;
  }

  /// Plans from X_OR to the goal; fills `path` (empty on failure) and the cycle's record.
  void replan(const Pose2& X_OR, const leash::navigation::FollowGoal& goal) {
    const Stopwatch clock;
    path.clear();
    segment = 0;
    cycle.replanned = true;
    use_margins = true;
    if (collides(X_OR.x, X_OR.y, X_OR.yaw, true)) {
      if (!without_margins_built) {
        buildWorld(without_margins, 0.0, 0.0);
        without_margins_built = true;
      }
      if (collides(X_OR.x, X_OR.y, X_OR.yaw, false)) {
        cycle.status = OmplStatus::kStartBlocked;
        return;
      }
      use_margins = false;
      cycle.without_margins = true;
    }
    // A goal in collision moves towards the base until it is free.
    Eigen::Vector2d g = goal.p_OG;
    const Eigen::Vector2d start(X_OR.x, X_OR.y);
    const double gap = (g - start).norm();
    const int steps = static_cast<int>(std::ceil(gap / p.validity_resolution_m));
    int k = 0;
    while (k < steps && collides(g.x(), g.y(), goal.yaw_OG, use_margins)) {
      ++k;
      g = goal.p_OG + (start - goal.p_OG) * std::min(1.0, k * p.validity_resolution_m / gap);
    }
    if (collides(g.x(), g.y(), goal.yaw_OG, use_margins)) {
      cycle.status = OmplStatus::kNoPath;
      return;
    }

    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    for (int d = 0; d < 2; ++d) {
      bounds.setLow(d, std::min(start[d], g[d]) - p.window_margin_m - p.goal_tolerance_m);
      bounds.setHigh(d, std::max(start[d], g[d]) + p.window_margin_m + p.goal_tolerance_m);
    }
    space->setBounds(bounds);
    const std::uint_fast32_t sampler_seed = nextSeed();
    space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<SeededSe2Sampler>(s, sampler_seed);
    });
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([this](const ob::State* state) {
      const auto* s = state->as<ob::SE2StateSpace::StateType>();
      return !collides(s->getX(), s->getY(), s->getYaw(), use_margins);
    });
    si->setStateValidityCheckingResolution(std::min(1.0, p.validity_resolution_m / space->getMaximumExtent()));
    si->setup();

    ob::ScopedState<ob::SE2StateSpace> from(space), to(space);
    from->setXY(X_OR.x, X_OR.y);
    from->setYaw(wrapToPi(X_OR.yaw));
    to->setXY(g.x(), g.y());
    to->setYaw(wrapToPi(goal.yaw_OG));
    auto problem = std::make_shared<ob::ProblemDefinition>(si);
    problem->setStartAndGoalStates(from, to, p.goal_tolerance_m);

    ob::PlannerPtr planner;
    if (p.algorithm == OmplAlgorithm::kRrtStar) {
      auto star = std::make_shared<SeededRrtStar>(si, nextSeed());
      star->setRange(p.range_m);
      star->setGoalBias(p.goal_bias);
      planner = star;
    } else {
      auto connect = std::make_shared<SeededRrtConnect>(si, nextSeed());
      connect->setRange(p.range_m);
      planner = connect;
    }
    planner->setProblemDefinition(problem);
    planner->setup();
    int checks = 0;
    const ob::PlannerTerminationCondition ptc([&checks, &clock, this] {
      return ++checks > p.max_iterations || clock.elapsedCpuS() > p.time_budget_s;
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    cycle.iterations = std::min(checks, p.max_iterations);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      cycle.status = OmplStatus::kNoPath;
      return;
    }
    og::PathGeometric solution = *problem->getSolutionPath()->as<og::PathGeometric>();
    SeededSimplifier simplifier(si, nextSeed());
    for (int r = 0; r < p.simplify_rounds && clock.elapsedCpuS() < p.time_budget_s; ++r) {
      bool changed = simplifier.reduceVertices(solution);
      changed = simplifier.shortcutPath(solution) || changed;
      changed = simplifier.collapseCloseVertices(solution) || changed;
      if (!changed) break;
    }
    for (std::size_t i = 0; i < solution.getStateCount(); ++i) {
      const auto* s = solution.getState(i)->as<ob::SE2StateSpace::StateType>();
      path.push_back({s->getX(), s->getY(), s->getYaw()});
    }
  }

  /// True if the straight motion from X to (p, yaw), yaw interpolated, is free at every
  /// validity_resolution_m of SE(2) distance.
  bool motionFree(const Pose2& X, const Eigen::Vector2d& p_O, double yaw, bool margins) const {
    const double dyaw = wrapToPi(yaw - X.yaw);
    const double length = std::hypot(p_O.x() - X.x, p_O.y() - X.y) + 0.5 * std::abs(dyaw);
    const int n = std::max(1, static_cast<int>(std::ceil(length / p.validity_resolution_m)));
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      if (collides(X.x + s * (p_O.x() - X.x), X.y + s * (p_O.y() - X.y), X.yaw + s * dyaw, margins)) return false;
    }
    return true;
  }

  /// Pure pursuit along `path` from X_OR (see the file comment).
  VelocityCommand follow(const Pose2& X_OR) {
    const Eigen::Vector2d pos(X_OR.x, X_OR.y);
    // Nearest point on the path from the last nearest segment on.
    double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
    std::size_t best_i = segment;
    for (std::size_t i = segment; i + 1 < path.size(); ++i) {
      const Eigen::Vector2d a(path[i].x, path[i].y), b(path[i + 1].x, path[i + 1].y);
      const Eigen::Vector2d ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((pos - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (a + t * ab - pos).norm();
      if (d < best) {
        best = d;
        best_i = i;
        best_t = t;
      }
    }
    segment = best_i;
    // Walk lookahead_m along the path from there; sum the length left.
    auto point = [&](std::size_t i) { return Eigen::Vector2d(path[i].x, path[i].y); };
    const Eigen::Vector2d nearest = point(best_i) + best_t * (point(best_i + 1) - point(best_i));
    double remaining = (point(best_i + 1) - nearest).norm();
    for (std::size_t i = best_i + 1; i + 1 < path.size(); ++i) remaining += (point(i + 1) - point(i)).norm();
    const Pose2& end = path.back();
    const double to_end = (point(path.size() - 1) - pos).norm();
    VelocityCommand cmd;
    if (to_end <= p.goal_tolerance_m) {
      cycle.status = OmplStatus::kReached;
      cmd.yaw_rate_radps = p.yaw_gain_per_s * wrapToPi(end.yaw - X_OR.yaw);
      return leash::navigation::clampToLimits(cmd, limits);
    }
    cycle.status = OmplStatus::kFollowing;
    // The point `ahead` [m] along the path from the nearest point, and the path's yaw there.
    auto along = [&](double ahead, Eigen::Vector2d& target, double& target_yaw) {
      double left = ahead, t0 = best_t;
      for (std::size_t i = best_i;; ++i) {
        const Eigen::Vector2d a = point(i), b = point(i + 1);
        const double len = (b - a).norm();
        const double avail = (1.0 - t0) * len;
        if (avail >= left && len > 0.0) {
          const double t = t0 + left / len;
          target = a + t * (b - a);
          target_yaw = path[i].yaw + t * wrapToPi(path[i + 1].yaw - path[i].yaw);
          return;
        }
        left -= avail;
        t0 = 0.0;
        if (i + 2 >= path.size()) {
          target = b;
          target_yaw = path[i + 1].yaw;
          return;
        }
      }
    };
    // The lookahead halves until the straight motion to its point is free (with the margins unless
    // the base already touches them), down to validity_resolution_m: pure pursuit cuts the path's
    // corners by up to the lookahead, and the path keeps only static_margin_m from the obstacles.
    const bool margins = use_margins && !collides(X_OR.x, X_OR.y, X_OR.yaw, true);
    if (!margins && !without_margins_built) {
      buildWorld(without_margins, 0.0, 0.0);
      without_margins_built = true;
    }
    Eigen::Vector2d target;
    double target_yaw = 0.0;
    double ahead = p.lookahead_m;
    while (true) {
      along(ahead, target, target_yaw);
      if (ahead <= p.validity_resolution_m || motionFree(X_OR, target, target_yaw, margins)) break;
      ahead = std::max(0.5 * ahead, p.validity_resolution_m);
    }
    const Eigen::Vector2d d = target - pos;
    const double speed = std::min(p.cruise_speed_mps, p.approach_gain_per_s * (remaining + best));
    const double dn = d.norm();
    if (limits.max_vy_mps > 0.0) {
      if (dn > 1e-9) {
        const Eigen::Vector2d v = rotate(-X_OR.yaw, d * (speed / dn));
        double scale = 1.0;
        if (std::abs(v.x()) > limits.max_vx_mps) scale = std::min(scale, limits.max_vx_mps / std::abs(v.x()));
        if (std::abs(v.y()) > limits.max_vy_mps) scale = std::min(scale, limits.max_vy_mps / std::abs(v.y()));
        cmd.vx_mps = scale * v.x();
        cmd.vy_mps = scale * v.y();
      }
      cmd.yaw_rate_radps = p.yaw_gain_per_s * wrapToPi(target_yaw - X_OR.yaw);
    } else {
      const double heading_error = dn > 1e-9 ? wrapToPi(std::atan2(d.y(), d.x()) - X_OR.yaw) : 0.0;
      cmd.vx_mps = speed * std::max(0.0, std::cos(heading_error));
      cmd.yaw_rate_radps = p.yaw_gain_per_s * heading_error;
    }
    return leash::navigation::clampToLimits(cmd, limits);
  }

  VelocityCommand plan(const PlannerInput& in) {
    cycle = OmplCycle{};
    updatePeople(in);
    obstacles->integrate(in, buffer);
    obstacles->cellsAround({in.X_OR.x, in.X_OR.y, 0.0}, cells);
    cycle.static_cells = static_cast<int>(cells.size());
    cycle.people_boxes = static_cast<int>(buffer.size());
    if (!in.goal.valid) {
      path.clear();
      si.reset();
      tried = false;
      cycle.status = OmplStatus::kNoGoal;
      return {};
    }
    buildWorld(with_margins, p.static_margin_m, p.people_inflation_m);
    without_margins_built = false;
    if (!use_margins) {
      buildWorld(without_margins, 0.0, 0.0);
      without_margins_built = true;
    }
    world_built = true;
    const bool due = !tried || in.t_ns - last_replan_ns >= secondsToNs(p.replan_period_s);
    if (due || (!path.empty() && !restOfPathFree())) {
      last_replan_ns = in.t_ns;
      tried = true;
      replan(in.X_OR, in.goal);
      if (path.size() < 2) {
        if (cycle.status != OmplStatus::kStartBlocked) cycle.status = OmplStatus::kNoPath;
        failure = cycle.status;
        path.clear();
        return {};
      }
    } else if (path.empty()) {
      cycle.status = failure;  // waiting stopped for the next replan
      return {};
    }
    return follow(in.X_OR);
  }
};

OmplPlanner::OmplPlanner(const OmplPlannerParams& params, const SensorSuite& suite,
                         std::unique_ptr<leash::navigation::ObstacleSource> obstacles,
                         std::unique_ptr<leash::navigation::PeopleSource> people, std::uint64_t seed) {
  params.validate();
  if (!obstacles) throw std::invalid_argument("OmplPlanner: no obstacle source");
  if (!people) throw std::invalid_argument("OmplPlanner: no people source");
  const FootprintInfo& f = suite.footprint;
  if (!(f.length_m > 0.0 && f.width_m > 0.0 && f.height_m > 0.0))
    throw std::invalid_argument("OmplPlanner: the footprint needs a length, width and height > 0, got " +
                                params::formatNumber(f.length_m) + " x " + params::formatNumber(f.width_m) + " x " +
                                params::formatNumber(f.height_m) + " m");
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  impl_ = std::make_unique<Impl>(params, suite, std::move(obstacles), std::move(people), seed);
}

OmplPlanner::~OmplPlanner() = default;

VelocityCommand OmplPlanner::plan(const PlannerInput& input) { return impl_->plan(input); }

int OmplPlanner::obstacleCellsUsed() const { return impl_->cycle.static_cells; }

const OmplCycle& OmplPlanner::lastCycle() const { return impl_->cycle; }

const std::vector<Pose2>& OmplPlanner::path() const { return impl_->path; }

bool OmplPlanner::collides(const Pose2& X_OR, bool with_margins) const {
  if (!impl_->world_built) return false;
  if (!with_margins && !impl_->without_margins_built) {
    impl_->buildWorld(impl_->without_margins, 0.0, 0.0);
    impl_->without_margins_built = true;
  }
  return impl_->collides(X_OR.x, X_OR.y, X_OR.yaw, with_margins);
}

std::unique_ptr<OmplPlanner> makeOmplMapPlanner(const OmplMapPlannerParams& params, const SensorSuite& suite,
                                                std::uint64_t seed) {
  params.validate();
  auto perception = std::make_shared<leash::navigation::DepthPerception>(suite, params.perception);
  auto map = std::make_unique<leash::navigation::MapObstacleSource>(perception, params.map,
                                                                    leash::navigation::MapQuery::kMultiResolution);
  perception->setStaticMap(&map->map());  // people's boxes look past the static scene, as the RMP planner's
  return std::make_unique<OmplPlanner>(params, suite, std::move(map),
                                       std::make_unique<leash::navigation::DepthPeopleSource>(perception), seed);
}

}  // namespace leash::baselines::navigation
