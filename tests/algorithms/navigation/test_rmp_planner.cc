// The RMP planner (navigation/rmp_planner.h) in closed loop with the simulated base (sim::RobotBase:
// lag and acceleration limits) among synthetic obstacles: map cells from boxes voxelised at 0.1 m,
// people as the boxes of the world's bodies, clearances from FCL (sim::CollisionWorld).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/navigation/footprint_contact.h"
#include "leash/navigation/rmp_planner.h"
#include "leash/sim/collision.h"
#include "leash/sim/robot.h"
#include "leash/sim/world.h"

namespace leash::navigation {
namespace {

constexpr double kStepS = 0.005;  // physics
constexpr int kStepsPerPlan = 4;  // planner at 50 Hz

/// Static boxes (axis-aligned, standing on the ground) and the map cells a 0.1 m map would return
/// for them: every cell the box touches, from 0.1 m above the ground up.
struct PlannerScene {
  sim::SceneGeometryParams geometry;
  std::vector<Obstacle> cells;

  void addBox(double x0, double x1, double y0, double y1, double height) {
    const int id = static_cast<int>(geometry.boxes.size()) + 1001;  // apart from the walkers' 1, 2, ...
    geometry.boxes.push_back(sim::BoxParams::standing(id, sim::SemanticClass::kObstacle, 0.5 * (x0 + x1),
                                                      0.5 * (y0 + y1), x1 - x0, y1 - y0, height));
    const double s = 0.1;
    for (int ix = static_cast<int>(std::floor(x0 / s + 1e-9)); ix < static_cast<int>(std::ceil(x1 / s - 1e-9)); ++ix)
      for (int iy = static_cast<int>(std::floor(y0 / s + 1e-9)); iy < static_cast<int>(std::ceil(y1 / s - 1e-9)); ++iy)
        for (int iz = 1; iz < static_cast<int>(std::ceil(height / s - 1e-9)); ++iz)
          cells.push_back({Eigen::Vector3d((ix + 0.5) * s, (iy + 0.5) * s, (iz + 0.5) * s), s});
  }
};

/// The multi-resolution query of issue 10 on a scene's 0.1 m cells (a test double of the map's): a
/// node of tree height h (edge 0.1 * 2^h, aligned to its grid) with an occupied cell inside is one
/// obstacle when its centre is farther than R(h) from the query point, else its children are looked at.
class MultiResolutionCells final : public ObstacleSource {
 public:
  explicit MultiResolutionCells(const std::vector<Obstacle>& fine, int top_height = 6) : top_(top_height) {
    levels_.resize(static_cast<std::size_t>(top_ + 1));
    for (const Obstacle& c : fine) {
      const Key k{static_cast<long>(std::floor(c.center.x() / 0.1)), static_cast<long>(std::floor(c.center.y() / 0.1)),
                  static_cast<long>(std::floor(c.center.z() / 0.1))};
      for (int h = 0; h <= top_; ++h) levels_[static_cast<std::size_t>(h)].insert({k.x >> h, k.y >> h, k.z >> h});
    }
  }
  void integrate(const PlannerInput&, const std::vector<PersonBox>&) override {}
  void cellsAround(const Eigen::Vector3d& p, std::vector<Obstacle>& cells) override {
    cells.clear();
    for (const Key& k : levels_[static_cast<std::size_t>(top_)]) visit(k, top_, p, cells);
  }

 private:
  struct Key {
    long x, y, z;
    bool operator<(const Key& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }
  };
  void visit(const Key& k, int h, const Eigen::Vector3d& p, std::vector<Obstacle>& cells) const {
    const double size = 0.1 * std::ldexp(1.0, h);
    const Eigen::Vector3d centre((static_cast<double>(k.x) + 0.5) * size, (static_cast<double>(k.y) + 0.5) * size,
                                 (static_cast<double>(k.z) + 0.5) * size);
    if (h == 0 || (centre - p).norm() > multiResolutionRange(h)) {
      cells.push_back({centre, size});
      return;
    }
    for (int i = 0; i < 8; ++i) {
      const Key child{2 * k.x + (i & 1), 2 * k.y + ((i >> 1) & 1), 2 * k.z + ((i >> 2) & 1)};
      if (levels_[static_cast<std::size_t>(h - 1)].count(child)) visit(child, h - 1, p, cells);
    }
  }
  int top_;
  std::vector<std::set<Key>> levels_;
};

/// A person walking at constant velocity from `start` after `t_start_s` (standing before) until
/// `t_stop_s` (standing after).
struct Walker {
  Eigen::Vector2d start;
  Eigen::Vector2d velocity;
  double t_start_s = 0.0;
  double t_stop_s = std::numeric_limits<double>::infinity();
  Eigen::Vector2d at(double t_s) const {
    return start + std::max(0.0, std::min(t_s, t_stop_s) - t_start_s) * velocity;
  }
};

/// A perfect detector: the box of every body of the world at each call (each marked as the leader's
/// if `leader`), except, with `blind_within_m` > 0, the bodies within that clearance of the footprint at
/// the base's odometry pose (the cameras' blind zone near the base).
class WorldPeople final : public PeopleSource {
 public:
  explicit WorldPeople(const sim::World* world, bool leader = false, double blind_within_m = 0.0,
                       const FootprintInfo& footprint = {})
      : world_(world), leader_(leader), blind_within_m_(blind_within_m), footprint_(footprint) {}
  void boxes(const PlannerInput& input, std::vector<PersonBox>& out) override {
    for (const sim::Body& b : world_->bodies()) {
      const Eigen::Vector3d center(b.p_W.x(), b.p_W.y(), 0.5 * b.height_m);
      const Eigen::Vector3d half(b.radius_m, b.radius_m, 0.5 * b.height_m);
      if (blind_within_m_ > 0.0 && footprintContact(footprint_, input.X_OR, center, half).distance_m < blind_within_m_)
        continue;
      out.push_back({center, half, input.t_ns, leader_});
    }
  }

 private:
  const sim::World* world_;
  bool leader_;
  double blind_within_m_;
  FootprintInfo footprint_;
};

sim::RobotParams robotParams() {
  sim::RobotParams p;
  p.odometry.scale_error_std = 0;
  p.odometry.yaw_drift_std_radps = 0;
  p.odometry.position_noise_std_m_per_sqrt_m = 0;
  p.odometry.yaw_noise_std_rad_per_sqrt_rad = 0;
  return p;
}

SensorSuite suiteOf(const sim::RobotParams& r) {
  SensorSuite s;
  s.footprint = {r.length_m, r.width_m, r.height_m};
  s.limits = {r.max_vx_mps, r.max_vy_mps, r.max_yaw_rate_radps, r.max_accel_mps2, r.max_yaw_accel_radps2};
  return s;
}

struct Outcome {
  double min_static_m = std::numeric_limits<double>::infinity();
  double min_people_m = std::numeric_limits<double>::infinity();
  bool collided = false;
  bool within_limits = true;
  Pose2 final;
  double final_speed_mps = 0.0;
  double max_x_m = -1e9;
  double min_progress_speed_mps = 1e9;  // slowest forward speed after 2 s, farther than 1 m from the goal
  double cells_sum = 0.0;                // cells the source returned, summed over the cycles
  long guard_cycles = 0;                 // cycles whose trace shows the guard changing the command
  long guard_people_dropped = 0;         // cycles whose guard kept the cells' conditions only
  long plans = 0;                        // planner cycles
};

/// Which cells the planner gets: all of the scene's 0.1 m cells (the flat variant), or the
/// multi-resolution query's.
enum class Cells { kFlat, kMultiResolution };

/// Drives the base from the origin towards `goal` for duration_s among `scene` and `walkers`.
Outcome drive(const PlannerScene& scene, const std::vector<Walker>& walkers, const Eigen::Vector2d& goal, double duration_s,
              Cells which = Cells::kFlat, const RmpPlannerParams& params = {}, bool see_people = true,
              bool people_are_leader = false, const Walker* leader_path = nullptr, double blind_within_m = 0.0) {
  sim::World world(scene.geometry);
  for (std::size_t i = 0; i < walkers.size(); ++i) {
    const Eigen::Vector2d p = walkers[i].at(0);
    world.addBody(sim::Body::standing(static_cast<int>(i) + 1, p.x(), p.y(), sim::BodyShape::kCylinder, 0.25, 1.75));
  }
  const sim::RobotParams rp = robotParams();
  sim::RobotBase robot(rp, 1);
  sim::CollisionWorld collision(world, robot.footprint());
  const SensorSuite suite = suiteOf(rp);
  std::unique_ptr<PeopleSource> people;
  if (see_people) people = std::make_unique<WorldPeople>(&world, people_are_leader, blind_within_m, suite.footprint);
  else people = std::make_unique<NoPeopleSource>();
  std::unique_ptr<ObstacleSource> cells;
  if (which == Cells::kMultiResolution) cells = std::make_unique<MultiResolutionCells>(scene.cells);
  else cells = std::make_unique<FixedObstacleSource>(scene.cells);
  RmpPlanner planner(params, suite, std::move(cells), std::move(people));

  FollowGoal g;
  g.valid = true;
  g.p_OG = goal;
  g.p_OL = goal;  // the leader stands at the goal unless `leader_path` walks it
  const tracking::LeaderEstimate leader;
  const SensorFrame frame;
  Outcome out;
  VelocityCommand cmd;
  const auto steps = static_cast<long>(std::llround(duration_s / kStepS));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * kStepS;
    if (k % kStepsPerPlan == 0) {
      if (leader_path) g.p_OL = leader_path->at(t);
      const Odometry odo = robot.odometry(secondsToNs(t));
      cmd = planner.plan({secondsToNs(t), odo.X_OR, {odo.vx_mps, odo.vy_mps, odo.yaw_rate_radps}, g, leader, frame});
      out.cells_sum += planner.lastCycle().static_cells;
      PlannerTrace trace;
      if (planner.lastTrace(trace, false) && trace.guard_change.norm() > 0.0) {
        ++out.guard_cycles;
        EXPECT_GT(trace.guard_conditions, 0);
      }
      out.guard_people_dropped += planner.lastCycle().guard_people_dropped ? 1 : 0;
      ++out.plans;
      out.within_limits &= std::abs(cmd.vx_mps) <= suite.limits.max_vx_mps &&
                           std::abs(cmd.vy_mps) <= suite.limits.max_vy_mps &&
                           std::abs(cmd.yaw_rate_radps) <= suite.limits.max_yaw_rate_radps;
    }
    robot.step(cmd, kStepS);
    for (std::size_t i = 0; i < walkers.size(); ++i)
      world.setBodyPosition(static_cast<int>(i), walkers[i].at(t + kStepS));
    const sim::Clearance c = collision.query(robot.X_WR());
    out.min_static_m = std::min(out.min_static_m, c.static_m);
    out.min_people_m = std::min(out.min_people_m, c.people_m);
    out.collided |= c.collision_static || c.collision_people;
    out.max_x_m = std::max(out.max_x_m, robot.X_WR().x);
    if (t > 2.0 && (goal - Eigen::Vector2d(robot.X_WR().x, robot.X_WR().y)).norm() > 1.0)
      out.min_progress_speed_mps = std::min(out.min_progress_speed_mps, robot.velocity().vx_mps);
  }
  out.final = robot.X_WR();
  out.final_speed_mps = std::hypot(robot.velocity().vx_mps, robot.velocity().vy_mps);
  return out;
}

double distanceTo(const Pose2& X, const Eigen::Vector2d& p) { return std::hypot(X.x - p.x(), X.y - p.y()); }

PlannerScene door() {
  PlannerScene s;  // a 0.9 m opening (the door scene's) in a 2 m high wall at x = 2.5 m
  s.addBox(2.5, 2.6, -3.0, -0.45, 2.0);
  s.addBox(2.5, 2.6, 0.45, 3.0, 2.0);
  return s;
}

/// The closed-loop behaviours hold for both queries, with the clearance guard (clearance_guard.h) off (the
/// paper's planner) and on.
class ClosedLoop : public ::testing::TestWithParam<std::tuple<Cells, bool>> {
 protected:
  Cells cells() const { return std::get<0>(GetParam()); }
  /// `base` with the guard as the parameter says.
  RmpPlannerParams params(RmpPlannerParams base = {}) const {
    base.guard.enabled = std::get<1>(GetParam());
    return base;
  }
};

TEST_P(ClosedLoop, ReachesAGoalInFreeSpaceWithinTheLimits) {
  const Outcome o = drive(PlannerScene{}, {}, {5.0, 1.0}, 15.0, cells(), params());
  EXPECT_LT(distanceTo(o.final, {5.0, 1.0}), 0.1);
  EXPECT_LT(o.final_speed_mps, 0.05);
  EXPECT_TRUE(o.within_limits);
  EXPECT_FALSE(o.collided);
  EXPECT_NEAR(o.min_progress_speed_mps, 25.0 / 35.0, 0.1);  // alpha / beta once under way
}

TEST_P(ClosedLoop, StopsShortOfAWall) {
  PlannerScene s;  // 4 m wide, 1 m high, across the way to the goal
  s.addBox(2.5, 2.6, -2.0, 2.0, 1.0);
  const Outcome o = drive(s, {}, {5.0, 0.0}, 15.0, cells(), params());
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.min_static_m, 0.3);
  EXPECT_LT(o.min_static_m, 0.6);  // it went up to the wall
  EXPECT_LT(o.final_speed_mps, 0.01);
  EXPECT_TRUE(o.within_limits);
}

TEST_P(ClosedLoop, PassesThroughADoorway) {
  for (const double goal_y : {0.0, 0.25}) {
    SCOPED_TRACE(goal_y);
    const Outcome o = drive(door(), {}, {5.0, goal_y}, 20.0, cells(), params());
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_static_m, 0.1);
    EXPECT_LT(distanceTo(o.final, {5.0, goal_y}), 0.25);
  }
}

TEST_P(ClosedLoop, AvoidsAThinLegJustOffTheWay) {
  // A 2.5 cm chair leg, 0.45 m high, 0.1-0.4 m beside the straight line: within the footprint's half
  // width (0.265 m) up to 0.25 m, so that the base must leave the line; at 0.1 m it straddles 2 x 2
  // cells. Pushing along the least-overlap axis of a cell the footprint overlaps, instead of from the
  // cell's centre, touched the leg at 0.1 m (multi-resolution) and 0.25 m (both).
  for (const double off : {0.1, 0.2, 0.25, 0.3, 0.35, 0.4}) {
    SCOPED_TRACE(off);
    PlannerScene s;
    s.addBox(2.4875, 2.5125, off - 0.0125, off + 0.0125, 0.45);
    // 20 s: with the guard the base stops before the leg's cells at 0.1 m and slides past in about 4 s.
    const Outcome o = drive(s, {}, {5.0, 0.0}, 20.0, cells(), params());
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_static_m, 0.015);
    EXPECT_LT(distanceTo(o.final, {5.0, 0.0}), 0.2);
  }
}

// The guard on its own: with the static obstacle policy's gains at 0 the cells have no say in the
// policies, and the base drives into a wall across its way at its top speed; with the guard it brakes
// in time and stops before it. A person walking into the base's side is
// not such a case (the guard cannot outrun them), so only the static wall is checked.
TEST(RmpPlanner, TheGuardAloneStopsTheBaseBeforeAWallThePoliciesIgnore) {
  PlannerScene s;
  s.addBox(2.5, 2.6, -2.0, 2.0, 1.0);
  RmpPlannerParams blind;
  blind.static_obstacles.eta_rep = 0.0;
  blind.static_obstacles.eta_damp = 0.0;
  const Outcome unguarded = drive(s, {}, {5.0, 0.0}, 10.0, Cells::kFlat, blind);
  EXPECT_TRUE(unguarded.collided);
  EXPECT_EQ(unguarded.guard_cycles, 0);
  RmpPlannerParams guarded = blind;
  guarded.guard.enabled = true;
  for (const Cells which : {Cells::kFlat, Cells::kMultiResolution}) {
    const Outcome o = drive(s, {}, {5.0, 0.0}, 10.0, which, guarded);
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_static_m, 0.0);
    EXPECT_LT(o.min_static_m, 0.1);  // it came up to the wall: the guard slows, it does not repel
    EXPECT_LT(o.max_x_m, 2.5 - 0.465);
    EXPECT_TRUE(o.within_limits);
    EXPECT_GT(o.guard_cycles, 0);
  }
}

// Cornered: a person walks into the base's front and stops where the base, with a wall 0.6 m behind it,
// has no room to back away. The people policy pushes the base on into the wall; with the guard the base
// stops before the wall and the person touches it instead. While cornered the planner keeps the cells'
// conditions alone (RmpCycle::guard_people_dropped); in this scene the sweeps over all conditions would
// also have ended on the wall's side, so the contact check alone does not single that rule out.
TEST(RmpPlanner, TheGuardDoesNotDriveTheBaseIntoAWallToMakeRoomForAPerson) {
  PlannerScene s;
  s.addBox(-1.2, -1.1, -2.0, 2.0, 1.0);
  const std::vector<Walker> walker{{{4.0, 0.0}, {-1.0, 0.0}, 0.0, 4.2}};  // stops at x = -0.2
  const Outcome unguarded = drive(s, walker, {0.0, 0.0}, 10.0);
  EXPECT_LE(unguarded.min_static_m, 0.0);
  RmpPlannerParams guarded;
  guarded.guard.enabled = true;
  const Outcome o = drive(s, walker, {0.0, 0.0}, 10.0, Cells::kFlat, guarded);
  EXPECT_GT(o.min_static_m, 0.0);
  EXPECT_LE(o.min_people_m, 0.0);
  EXPECT_GT(o.guard_cycles, 0);
  EXPECT_GT(o.guard_people_dropped, 0);  // cornered, the person's conditions could not be met
}

INSTANTIATE_TEST_SUITE_P(RmpPlanner, ClosedLoop,
                         ::testing::Combine(::testing::Values(Cells::kFlat, Cells::kMultiResolution), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<Cells, bool>>& p) {
                           return std::string(std::get<0>(p.param) == Cells::kFlat ? "Flat" : "MultiResolution") +
                                  (std::get<1>(p.param) ? "Guarded" : "");
                         });

TEST(RmpPlanner, TheMultiResolutionQueryReturnsFarFewerCells) {
  const Outcome flat = drive(door(), {}, {5.0, 0.0}, 20.0, Cells::kFlat);
  const Outcome multi = drive(door(), {}, {5.0, 0.0}, 20.0, Cells::kMultiResolution);
  EXPECT_LT(multi.cells_sum, 0.25 * flat.cells_sum);
}

TEST(RmpPlanner, YieldsToAPersonCrossingAhead) {
  // A person walks across the straight line at x = 3 m at 1 m/s, reaching it 3.5-4.1 s after the
  // start: the base going straight would meet them.
  for (const double t_start : {0.5, 0.8, 1.1}) {
    SCOPED_TRACE(t_start);
    const std::vector<Walker> crosser{{{3.0, -3.0}, {0.0, 1.0}, t_start}};
    const Outcome blind = drive(PlannerScene{}, crosser, {6.0, 0.0}, 15.0, Cells::kFlat, {}, false);
    const Outcome o = drive(PlannerScene{}, crosser, {6.0, 0.0}, 15.0);
    EXPECT_TRUE(blind.collided);
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_people_m, 0.15);
    EXPECT_LT(o.min_progress_speed_mps, 0.5 * blind.min_progress_speed_mps);  // it slowed down to let them pass
    EXPECT_LT(distanceTo(o.final, {6.0, 0.0}), 0.2);
  }
}

/// The door scene's frame as the map holds it: a 0.15 m wall 2.5 m high (two 0.1 m cells thick), a 0.9 m
/// opening under a lintel from 2 m up, at x = 2.5 m.
PlannerScene tallDoor() {
  PlannerScene s;
  s.addBox(2.45, 2.6, -3.0, -0.45, 2.5);
  s.addBox(2.45, 2.6, 0.45, 3.0, 2.5);
  const int id = static_cast<int>(s.geometry.boxes.size()) + 1;
  sim::BoxParams lintel = sim::BoxParams::standing(id, sim::SemanticClass::kObstacle, 2.525, 0.0, 0.15, 0.9, 0.5);
  lintel.z_min_m = 2.0;
  s.geometry.boxes.push_back(lintel);
  for (const double x : {2.45, 2.55})
    for (double y = -0.45; y < 0.449; y += 0.1)
      for (double z = 2.0; z < 2.499; z += 0.1) s.cells.push_back({Eigen::Vector3d(x + 0.05, y + 0.05, z + 0.05), 0.1});
  return s;
}

// Regression (nav_door: no RMP run passed the door in any seed): in the door scene's taller, thicker wall
// the cells above the base (the upper wall and the lintel) added their push to the frame's, and the base
// stopped ~0.5 m before the frame with the goal 3.5 m beyond. A planar base passes under them.
TEST_P(ClosedLoop, PassesADoorInATallWallUnderALintel) {
  for (const double goal_y : {0.0, 0.3}) {
    SCOPED_TRACE(goal_y);
    const Outcome o = drive(tallDoor(), {}, {6.0, goal_y}, 25.0, cells(), params());
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_static_m, 0.05);
    EXPECT_LT(distanceTo(o.final, {6.0, goal_y}), 0.3);
  }
}

// nav_door turn_behind_door: the set point swung behind the wall as the leader turned, and the base waited
// before the wall. The goal 2.5 m to the side behind the tall door's wall is a local minimum before the
// wall; with path_fallback and the leader's path through the door, the base follows it through and
// reaches the goal.
TEST_P(ClosedLoop, FollowsTheLeadersPathWhenTheGoalIsBehindAWall) {
  const Walker leader{{0.5, 0.0}, {1.0, 0.0}, 0.0, 4.0};  // through the door on its axis, to (4.5, 0)
  const Eigen::Vector2d goal(4.0, 2.5);
  const Outcome waits = drive(tallDoor(), {}, goal, 25.0, cells(), params(), true, false, &leader);
  EXPECT_FALSE(waits.collided);
  EXPECT_LT(waits.max_x_m, 2.45);  // never through the door
  RmpPlannerParams fallback;
  fallback.path_fallback.enabled = true;
  const Outcome o = drive(tallDoor(), {}, goal, 25.0, cells(), params(fallback), true, false, &leader);
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.min_static_m, 0.05);
  EXPECT_LT(distanceTo(o.final, goal), 0.3);
}

// With every cell acting (surface_only false), the footprint-point pull-back turns the base across a door:
// the corners' torques turn it, the yaw attractor's pull vanishes at rest, and it stalls before the frame.
// With the surface cells only, both pull-backs pass.
TEST(RmpPlannerLong, FootprintPointPullbackStallsAtADoorFrameOnlyWhenEveryCellActs) {
  RmpPlannerParams p;
  p.obstacle_pullback = ObstaclePullback::kFootprintPoint;
  p.static_obstacles.surface_only = false;
  const Outcome o = drive(tallDoor(), {}, {5.0, 0.1}, 20.0, Cells::kFlat, p);
  EXPECT_FALSE(o.collided);
  EXPECT_LT(o.max_x_m, 2.45);  // never through the door
  p.static_obstacles.surface_only = true;
  const Outcome surface = drive(tallDoor(), {}, {5.0, 0.1}, 20.0, Cells::kFlat, p);
  EXPECT_FALSE(surface.collided);
  EXPECT_LT(distanceTo(surface.final, {5.0, 0.1}), 0.25);
  const Outcome base = drive(tallDoor(), {}, {5.0, 0.1}, 20.0, Cells::kFlat);
  EXPECT_LT(distanceTo(base.final, {5.0, 0.1}), 0.25);
}

// The leader's own box acts only near the base (people.leader_within_m): the base reaches a goal 1.5 m
// behind a standing leader, which the full people policy holds it short of, and it does not drive through
// the leader to a goal on the leader's far side, which ignoring the leader does.
TEST(RmpPlanner, TheLeadersBoxActsOnlyNearTheBase) {
  const std::vector<Walker> leader{{{2.5, 0.0}, {0.0, 0.0}, 0.0}};
  const Outcome behind = drive(PlannerScene{}, leader, {1.0, 0.0}, 10.0, Cells::kFlat, {}, true, true);
  EXPECT_LT(distanceTo(behind.final, {1.0, 0.0}), 0.1);
  const Outcome fought = drive(PlannerScene{}, leader, {1.0, 0.0}, 10.0, Cells::kFlat, {}, true, false);
  EXPECT_GT(distanceTo(fought.final, {1.0, 0.0}), 0.3);
  const Outcome beyond = drive(PlannerScene{}, leader, {5.0, 0.0}, 15.0, Cells::kFlat, {}, true, true);
  EXPECT_FALSE(beyond.collided);
  EXPECT_GT(beyond.min_people_m, 0.01);  // the people policy holds a base pulled straight at a person near contact
  RmpPlannerParams ignore;
  ignore.people.leader_within_m = 0.0;
  const Outcome through = drive(PlannerScene{}, leader, {5.0, 0.0}, 15.0, Cells::kFlat, ignore, true, true);
  EXPECT_TRUE(through.collided);
}

RmpPlannerParams withoutVelocities() {
  RmpPlannerParams p;
  p.people.velocity_window_s = 0.0;
  return p;
}

// Regression (nav_blocker: a bystander walked into the base): a person walking at 1 m/s into a base that
// stands at its goal. Without velocities the people policy balances the goal only near contact and the
// person walks into the base; with them the base backs away before contact, also from one who walks on
// through where it stood.
TEST(RmpPlanner, BacksAwayFromAPersonWalkingIntoIt) {
  for (const double stop_x : {0.0, -5.0}) {
    SCOPED_TRACE(stop_x);
    const std::vector<Walker> walker{{{4.0, 0.0}, {-1.0, 0.0}, 0.0, 4.0 - stop_x}};
    const Outcome blind = drive(PlannerScene{}, walker, {0.0, 0.0}, 8.0, Cells::kFlat, withoutVelocities());
    const Outcome o = drive(PlannerScene{}, walker, {0.0, 0.0}, 8.0);
    EXPECT_TRUE(blind.collided);
    EXPECT_FALSE(o.collided);
    EXPECT_GT(o.min_people_m, 0.3);
    EXPECT_LT(o.final.x, -1.0);
  }
}

// A person walking away from the base, or past it (parallel, 1 m to the side, either way), moves it no
// more than a person of unknown velocity does: no closing speed, and the closest approach is now.
TEST(RmpPlanner, APersonWalkingAwayOrPastDoesNotPushTheBaseBack) {
  const std::vector<std::vector<Walker>> cases{{{{1.0, 0.0}, {1.0, 0.0}, 0.5}},
                                               {{{4.0, 1.0}, {-1.0, 0.0}, 0.0}},
                                               {{{-4.0, 1.0}, {1.0, 0.0}, 0.0}}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    const Outcome blind = drive(PlannerScene{}, cases[i], {0.0, 0.0}, 8.0, Cells::kFlat, withoutVelocities());
    const Outcome o = drive(PlannerScene{}, cases[i], {0.0, 0.0}, 8.0);
    EXPECT_FALSE(o.collided);
    EXPECT_LT(std::hypot(o.final.x - blind.final.x, o.final.y - blind.final.y), 0.02);
    EXPECT_GE(o.min_people_m, blind.min_people_m - 0.01);
  }
}

// Regression (nav_obstacle_course between_chairs: the leader walked back into the base): the leader's box
// acts only below leader_within_m, which the leader walking back at 1 m/s closes faster than the base can
// back away; at its predicted clearance the base yields in time.
TEST(RmpPlanner, YieldsToTheLeaderWalkingBack) {
  const std::vector<Walker> leader{{{3.0, 0.0}, {-1.0, 0.0}, 0.5, 6.5}};
  const Outcome blind = drive(PlannerScene{}, leader, {0.0, 0.0}, 10.0, Cells::kFlat, withoutVelocities(), true, true);
  const Outcome o = drive(PlannerScene{}, leader, {0.0, 0.0}, 10.0, Cells::kFlat, {}, true, true);
  EXPECT_TRUE(blind.collided);
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.min_people_m, 0.2);
}

RmpPlannerParams withoutHold() {
  RmpPlannerParams p;
  p.people.hold_s = 0.0;
  return p;
}

RmpPlannerParams withHold() {
  RmpPlannerParams p;
  p.people.hold_s = 1.0;
  p.people.hold_within_m = 1.0;
  return p;
}

// Regression (nav_obstacle_course between_chairs, nav_blocker: the person's boxes stopped as they came
// within the cameras' blind zone near the base, and they walked into it). The detector reports no person
// within `blind` of the footprint. A person walking at 0.3 m/s into the base at its goal and on through
// where it stood, unseen within 0.8 m: without the hold the base returns towards its goal once the last
// box is people.buffer_s old and is walked into; with it the base keeps backing away and sees them again.
// The leader walking back at 1 m/s and stopping 0.65 m ahead of the base's centre, unseen within 0.5 m:
// the base backs farther (closest 0.085 m without the hold, 0.18 m with it).
TEST(RmpPlanner, KeepsBackingAwayFromAPersonWhoseBoxesStopNearIt) {
  const std::vector<Walker> walker{{{3.0, 0.0}, {-0.3, 0.0}, 0.5, 30.0}};
  const Outcome blind = drive(PlannerScene{}, walker, {0.0, 0.0}, 10.0, Cells::kFlat, withoutHold(), true, false, nullptr, 0.8);
  const Outcome o = drive(PlannerScene{}, walker, {0.0, 0.0}, 10.0, Cells::kFlat, withHold(), true, false, nullptr, 0.8);
  EXPECT_TRUE(blind.collided);
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.min_people_m, 0.3);

  const std::vector<Walker> leader{{{3.0, 0.0}, {-1.0, 0.0}, 0.5, 0.5 + (3.0 - 0.65)}};
  const Outcome leader_blind = drive(PlannerScene{}, leader, {0.0, 0.0}, 10.0, Cells::kFlat, withoutHold(), true, true, nullptr, 0.5);
  const Outcome leader_held =
      drive(PlannerScene{}, leader, {0.0, 0.0}, 10.0, Cells::kFlat, withHold(), true, true, nullptr, 0.5);
  EXPECT_FALSE(leader_held.collided);
  EXPECT_LT(leader_blind.min_people_m, 0.1);
  EXPECT_GT(leader_held.min_people_m, 0.15);
}

/// Counts the calls and hands out scripted boxes.
class ScriptedPeople final : public PeopleSource {
 public:
  std::vector<std::vector<PersonBox>> script;  // boxes of call k
  int calls = 0;
  void boxes(const PlannerInput&, std::vector<PersonBox>& out) override {
    if (static_cast<std::size_t>(calls) < script.size())
      out.insert(out.end(), script[static_cast<std::size_t>(calls)].begin(), script[static_cast<std::size_t>(calls)].end());
    ++calls;
  }
};

/// Counts integrate calls and remembers the people it was given.
class CountingCells final : public ObstacleSource {
 public:
  explicit CountingCells(std::vector<Obstacle> cells) : cells_(std::move(cells)) {}
  int* integrations = nullptr;
  std::size_t* people_seen = nullptr;
  void integrate(const PlannerInput&, const std::vector<PersonBox>& people) override {
    ++*integrations;
    *people_seen = people.size();
  }
  void cellsAround(const Eigen::Vector3d&, std::vector<Obstacle>& out) override { out = cells_; }

 private:
  std::vector<Obstacle> cells_;
};

SensorSuite anymalSuite() { return suiteOf(robotParams()); }

VelocityCommand planAt(RmpPlanner& planner, double t_s, const Pose2& X_OR, const FollowGoal& goal,
                       const VelocityCommand& v_R = {}) {
  const tracking::LeaderEstimate leader;
  const SensorFrame frame;
  return planner.plan({secondsToNs(t_s), X_OR, v_R, goal, leader, frame});
}

FollowGoal goalAt(double x, double y) {
  FollowGoal g;
  g.valid = true;
  g.p_OG = {x, y};
  g.p_OL = {x, y};
  return g;
}

TEST(RmpPlanner, WithoutAGoalItStandsAndTheSourcesStillRun) {
  int integrations = 0;
  std::size_t people_seen = 0;
  auto cells = std::make_unique<CountingCells>(std::vector<Obstacle>{});
  cells->integrations = &integrations;
  cells->people_seen = &people_seen;
  auto people = std::make_unique<ScriptedPeople>();
  people->script = {{{Eigen::Vector3d(3, 0, 0.9), Eigen::Vector3d(0.25, 0.25, 0.9), 0}}};
  RmpPlanner planner(RmpPlannerParams{}, anymalSuite(), std::move(cells), std::move(people));
  for (int k = 0; k < 20; ++k) planAt(planner, 0.02 * k, Pose2{}, goalAt(5, 0));
  const VelocityCommand moving = planAt(planner, 0.4, Pose2{}, goalAt(5, 0));
  EXPECT_GT(moving.vx_mps, 0.3);
  const VelocityCommand none = planAt(planner, 0.42, Pose2{}, FollowGoal{});
  EXPECT_EQ(none.vx_mps, 0.0);
  EXPECT_EQ(none.vy_mps, 0.0);
  EXPECT_EQ(none.yaw_rate_radps, 0.0);
  EXPECT_FALSE(planner.lastCycle().planned);
  EXPECT_EQ(integrations, 22);
  EXPECT_EQ(people_seen, 1u);
  // The next goal starts from rest, not from the old command: at most max_accel * period.
  const VelocityCommand again = planAt(planner, 0.44, Pose2{}, goalAt(5, 0));
  EXPECT_LE(std::hypot(again.vx_mps, again.vy_mps), 1.0 * 0.02 + 1e-12);
}

TEST(RmpPlanner, TheCommandChangesWithinTheAccelerationLimits) {
  RmpPlanner planner(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                     std::make_unique<NoPeopleSource>());
  VelocityCommand prev;
  for (int k = 0; k < 50; ++k) {
    const VelocityCommand c = planAt(planner, 0.02 * k, Pose2{}, goalAt(0, 5));  // to the left: turn and go
    EXPECT_LE(std::hypot(c.vx_mps - prev.vx_mps, c.vy_mps - prev.vy_mps), 1.0 * 0.02 + 1e-9);
    EXPECT_LE(std::abs(c.yaw_rate_radps - prev.yaw_rate_radps), 2.0 * 0.02 + 1e-9);
    EXPECT_LE(std::abs(c.vy_mps), 0.5);
    prev = c;
  }
  EXPECT_NEAR(prev.vy_mps, 0.5, 1e-12);  // sideways at the limit (the base stands still, so it does not turn)
}

TEST(RmpPlanner, MeasuredInitialVelocityStartsFromTheOdometry) {
  RmpPlannerParams p;
  p.initial_velocity = InitialVelocity::kMeasured;
  RmpPlanner measured(p, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                      std::make_unique<NoPeopleSource>());
  RmpPlanner command(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                     std::make_unique<NoPeopleSource>());
  const VelocityCommand v{0.6, 0.0, 0.0};
  EXPECT_NEAR(planAt(measured, 0, Pose2{}, goalAt(5, 0), v).vx_mps, 0.6, 0.02 + 1e-12);
  EXPECT_LE(planAt(command, 0, Pose2{}, goalAt(5, 0), v).vx_mps, 0.02 + 1e-12);
}

TEST(RmpPlanner, PeopleBufferForgetsOldBoxesAndReplacesOverlappedOnes) {
  RmpPlannerParams p;
  p.people.buffer_s = 0.1;
  p.people.max_boxes = 3;
  auto people = std::make_unique<ScriptedPeople>();
  const Eigen::Vector3d half(0.25, 0.25, 0.9);
  auto box = [&](double x, double y, double t) { return PersonBox{Eigen::Vector3d(x, y, 0.9), half, secondsToNs(t)}; };
  people->script = {{box(3, 0, 0.0), box(3, 2, 0.0)},  // two people
                    {box(3.1, 0, 0.02)},                // the first one again, moved: replaces its old box
                    {},
                    {box(6, 0, 0.06), box(7, 0, 0.06), box(8, 0, 0.06)}};
  RmpPlanner planner(p, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                     std::move(people));
  planAt(planner, 0.0, Pose2{}, goalAt(5, 0));
  EXPECT_EQ(planner.peopleBuffer().size(), 2u);
  planAt(planner, 0.02, Pose2{}, goalAt(5, 0));
  ASSERT_EQ(planner.peopleBuffer().size(), 2u);
  EXPECT_EQ(planner.peopleBuffer()[0].center.y(), 2.0);
  EXPECT_EQ(planner.peopleBuffer()[1].center.x(), 3.1);
  planAt(planner, 0.11, Pose2{}, goalAt(5, 0));  // the boxes of t = 0 are older than 0.1 s
  ASSERT_EQ(planner.peopleBuffer().size(), 1u);
  EXPECT_EQ(planner.peopleBuffer()[0].center.x(), 3.1);
  planAt(planner, 0.12, Pose2{}, goalAt(5, 0));  // four boxes, three kept: the newest
  ASSERT_EQ(planner.peopleBuffer().size(), 3u);
  for (const PersonBox& b : planner.peopleBuffer()) EXPECT_EQ(b.t_ns, secondsToNs(0.06));
  EXPECT_EQ(planner.lastCycle().people_boxes, 3);
}

TEST(RmpPlanner, EstimatesEachPersonsVelocityFromTheirBoxes) {
  const Eigen::Vector3d half(0.25, 0.25, 0.9);
  auto script = [&](double speed_a) {
    auto people = std::make_unique<ScriptedPeople>();
    for (int k = 0; k <= 25; ++k) {
      const double t = 0.02 * k;
      // A walks along x, B along -y; C's box is a false positive of one frame, far from both.
      std::vector<PersonBox> boxes{{Eigen::Vector3d(3.0 + speed_a * t, 0.0, 0.9), half, secondsToNs(t)},
                                   {Eigen::Vector3d(0.0, 2.0 - 0.5 * t, 0.9), half, secondsToNs(t)}};
      if (k == 20) boxes.push_back({Eigen::Vector3d(-3.0, -3.0, 0.9), half, secondsToNs(t)});
      people->script.push_back(boxes);
    }
    return people;
  };
  const auto velocityOf = [](const RmpPlanner& planner, double x_min) {
    for (const PersonBox& b : planner.peopleBuffer())
      if (b.center.x() > x_min) return b.v_O;
    return Eigen::Vector2d(Eigen::Vector2d::Constant(std::nan("")));
  };
  RmpPlanner planner(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                     script(1.0));
  for (int k = 0; k <= 12; ++k) planAt(planner, 0.02 * k, Pose2{}, goalAt(5, 0));
  EXPECT_EQ(velocityOf(planner, 2.0), Eigen::Vector2d::Zero());  // 0.24 s of boxes: less than half the window
  for (int k = 13; k <= 25; ++k) planAt(planner, 0.02 * k, Pose2{}, goalAt(5, 0));
  ASSERT_EQ(planner.peopleBuffer().size(), 3u);
  EXPECT_NEAR(velocityOf(planner, 2.0).x(), 1.0, 1e-9);
  EXPECT_NEAR(velocityOf(planner, 2.0).y(), 0.0, 1e-9);
  const PersonBox* b = nullptr;
  for (const PersonBox& box : planner.peopleBuffer())
    if (std::abs(box.center.x()) < 1e-9) b = &box;
  ASSERT_NE(b, nullptr);
  EXPECT_NEAR(b->v_O.x(), 0.0, 1e-9);
  EXPECT_NEAR(b->v_O.y(), -0.5, 1e-9);
  for (const PersonBox& box : planner.peopleBuffer()) {
    if (box.center.x() < -2.0) {
      EXPECT_EQ(box.v_O, Eigen::Vector2d::Zero());  // one box: no velocity
    }
  }

  RmpPlanner fast(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                  script(4.0));
  for (int k = 0; k <= 25; ++k) planAt(fast, 0.02 * k, Pose2{}, goalAt(5, 0));
  EXPECT_NEAR(velocityOf(fast, 2.0).x(), 2.5, 1e-9);  // capped at max_speed_mps

  RmpPlanner none(withoutVelocities(), anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                  script(1.0));
  for (int k = 0; k <= 25; ++k) planAt(none, 0.02 * k, Pose2{}, goalAt(5, 0));
  for (const PersonBox& box : none.peopleBuffer()) EXPECT_EQ(box.v_O, Eigen::Vector2d::Zero());
}

// Regression (issue 10, nav_obstacle_course between_chairs seed 6): the leader walking back at 0.6 m/s
// went unseen for 0.4 s near the base; their next two boxes alone were less than half the velocity
// window apart, so the estimate fell to zero as they came closest and the people policy no longer
// looked ahead. The boxes before such a gap (within buffer_s) stay in the fit.
TEST(RmpPlanner, KeepsAPersonsVelocityAcrossAGapInTheirBoxes) {
  const Eigen::Vector3d half(0.25, 0.25, 0.9);
  auto people = std::make_unique<ScriptedPeople>();
  for (int k = 0; k <= 65; ++k) {
    const double t = 0.02 * k;
    std::vector<PersonBox> boxes;
    // A box every 0.1 s up to 0.7 s, none until 1.2 s, then at 1.2 and 1.3 s.
    if (k % 5 == 0 && (t < 0.75 || t > 1.15)) boxes.push_back({Eigen::Vector3d(4.0 - 0.6 * t, 0.0, 0.9), half, secondsToNs(t)});
    people->script.push_back(boxes);
  }
  RmpPlanner planner(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                     std::move(people));
  for (int k = 0; k <= 65; ++k) {
    planAt(planner, 0.02 * k, Pose2{}, goalAt(-5, 0));
    if (k == 60 || k == 65) {
      ASSERT_EQ(planner.peopleBuffer().size(), 1u) << "t " << 0.02 * k;
      EXPECT_NEAR(planner.peopleBuffer()[0].v_O.x(), -0.6, 1e-9) << "t " << 0.02 * k;
      EXPECT_NEAR(planner.peopleBuffer()[0].v_O.y(), 0.0, 1e-9) << "t " << 0.02 * k;
    }
  }
}

TEST(RmpPlanner, OnlyTheFootprintPointPullbackTurnsTheBase) {
  const std::vector<Obstacle> beside_nose{{Eigen::Vector3d(0.45, 0.45, 0.35), 0.1}};
  for (const ObstaclePullback mode : {ObstaclePullback::kBase, ObstaclePullback::kFootprintPoint}) {
    RmpPlannerParams p;
    p.obstacle_pullback = mode;
    RmpPlanner planner(p, anymalSuite(), std::make_unique<FixedObstacleSource>(beside_nose),
                       std::make_unique<NoPeopleSource>());
    planAt(planner, 0, Pose2{}, goalAt(5, 0));
    const RmpCycle& c = planner.lastCycle();
    EXPECT_LT(c.a_static.y(), -1.0);  // pushed away, to the right
    if (mode == ObstaclePullback::kBase) EXPECT_EQ(c.a_static.z(), 0.0);
    else EXPECT_LT(c.a_static.z(), -1.0);  // the nose is pushed right: turn clockwise
    EXPECT_EQ(c.static_cells, 1);
    EXPECT_EQ(c.static_cells_active, 1);
  }
}

TEST(RmpPlanner, CellsOutOfReachAreLeftOutWithoutChangingTheCommand) {
  PlannerScene s;
  s.addBox(1.5, 1.6, -1.0, 1.0, 1.0);
  std::vector<Obstacle> with_far = s.cells;
  for (int i = 0; i < 50; ++i) with_far.push_back({Eigen::Vector3d(-4.0 - 0.1 * i, 3.0, 0.5), 0.1});
  RmpPlanner near_only(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(s.cells),
                       std::make_unique<NoPeopleSource>());
  RmpPlanner all(RmpPlannerParams{}, anymalSuite(), std::make_unique<FixedObstacleSource>(with_far),
                 std::make_unique<NoPeopleSource>());
  for (int k = 0; k < 30; ++k) {
    const Pose2 X{0.02 * k, 0.0, 0.0};
    const VelocityCommand a = planAt(near_only, 0.02 * k, X, goalAt(5, 0));
    const VelocityCommand b = planAt(all, 0.02 * k, X, goalAt(5, 0));
    EXPECT_EQ(a.vx_mps, b.vx_mps);
    EXPECT_EQ(a.vy_mps, b.vy_mps);
    EXPECT_EQ(a.yaw_rate_radps, b.yaw_rate_radps);
  }
  EXPECT_EQ(all.lastCycle().static_cells, static_cast<int>(with_far.size()));
  EXPECT_EQ(all.lastCycle().static_cells_active, near_only.lastCycle().static_cells_active);
  EXPECT_GT(all.lastCycle().static_cells_active, 0);
}

TEST(RmpPlannerParams, DefaultsAreTheReferencesAndBadValuesNameTheField) {
  RmpPlannerParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.goal.alpha, 25.0);
  EXPECT_EQ(p.yaw.beta, 20.0);
  EXPECT_EQ(p.people.r, 160.0);
  EXPECT_EQ(p.substeps, 4);
  EXPECT_EQ(p.control_period_s, 0.02);
  auto message = [](const RmpPlannerParams& bad) {
    try {
      bad.validate();
    } catch (const ParamError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  RmpPlannerParams bad = p;
  bad.goal.c = 0.0;
  EXPECT_EQ(message(bad), "goal.c: expected a number in (0, 100], got 0");
  bad = p;
  bad.people.max_boxes = 0;
  EXPECT_EQ(message(bad), "people.max_boxes: expected an integer in [1, 100000], got 0");
  bad = p;
  bad.substeps = 0;
  EXPECT_EQ(message(bad), "substeps: expected an integer in [1, 1000], got 0");
  bad = p;
  bad.static_obstacles.finest_cell_m = 0.001;
  EXPECT_EQ(message(bad), "static_obstacles.finest_cell_m: expected a number in [0.005, 10], got 0.001");
  bad = p;
  bad.control_period_s = std::nan("");
  EXPECT_EQ(message(bad), "control_period_s: expected a number in (0, 1], got nan");
}

TEST(RmpPlanner, NeedsBothSources) {
  auto message = [](std::unique_ptr<ObstacleSource> o, std::unique_ptr<PeopleSource> p) {
    try {
      RmpPlanner planner(RmpPlannerParams{}, SensorSuite{}, std::move(o), std::move(p));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(nullptr, std::make_unique<NoPeopleSource>()), "RmpPlanner: no obstacle source");
  EXPECT_EQ(message(std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}), nullptr),
            "RmpPlanner: no people source");
  try {
    FixedObstacleSource bad({{Eigen::Vector3d::Zero(), 0.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "FixedObstacleSource: cell 0 needs a finite centre and a size > 0, got size 0");
  }
}

// The hold's ends (people.hold_s 1 s, hold_within_m 1 m, buffer_s 1 s): boxes of a person 0.5 s long, then
// none. Standing 0.3 m off the base's front: kept until 2 s after the last box (with hold_s 0: 1 s), then
// dropped; seen in one frame only: not held. Walking away at 1 m/s: not held, its box advanced to the planner's time is then 1.8 m off the
// base. Seen again during the hold: the new box replaces the held one.
TEST(RmpPlanner, HoldsAPersonOutOfViewNearTheBaseForHoldSAtMost) {
  const Eigen::Vector3d half(0.25, 0.25, 0.9);
  const double x0 = 0.465 + 0.3 + 0.25;  // 0.3 m off the front of the 0.93 m footprint
  auto planner = [&](double speed, const RmpPlannerParams& params, double again_s = -1.0, bool leader = false,
                     double again_y = 0.0) {
    auto people = std::make_unique<ScriptedPeople>();
    for (int k = 0; k <= 150; ++k) {
      const double t = 0.02 * k;
      std::vector<PersonBox> boxes;
      if (k <= 25)
        boxes.push_back({Eigen::Vector3d(x0 + speed * t, 0.0, 0.9), half, secondsToNs(t), leader});
      if (again_s >= 0.0 && std::abs(t - again_s) < 1e-9)
        boxes.push_back({Eigen::Vector3d(x0 + speed * 0.5, again_y, 0.9), half, secondsToNs(t), leader});
      people->script.push_back(boxes);
    }
    return std::make_unique<RmpPlanner>(params, anymalSuite(),
                                        std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                                        std::move(people));
  };
  // Buffer sizes after each cycle at 50 Hz from t = 0; the base stands at the origin (goal there).
  const auto sizes = [](RmpPlanner& p) {
    std::vector<std::size_t> n;
    for (int k = 0; k <= 150; ++k) {
      planAt(p, 0.02 * k, Pose2{}, goalAt(0, 0));
      n.push_back(p.peopleBuffer().size());
    }
    return n;
  };
  // The last box at t = 0.5 s: in the buffer up to 1.5 s (cycle 75), on hold up to 2.5 s (cycle 125).
  const std::vector<std::size_t> standing = sizes(*planner(0.0, withHold()));
  EXPECT_EQ(standing[75], 1u);
  EXPECT_EQ(standing[100], 1u);
  EXPECT_EQ(standing[125], 1u);
  EXPECT_EQ(standing[126], 0u);
  EXPECT_EQ(standing[150], 0u);
  const std::vector<std::size_t> no_hold = sizes(*planner(0.0, withoutHold()));
  EXPECT_EQ(no_hold[75], 1u);
  EXPECT_EQ(no_hold[76], 0u);
  // Walking away: 0.8 m off at t = 0.5 s, at 1 m/s (fitted over the last 0.5 s of boxes): 1.82 m at 1.52 s.
  const std::vector<std::size_t> away = sizes(*planner(1.0, withHold()));
  EXPECT_EQ(away[75], 1u);
  EXPECT_EQ(away[76], 0u);
  // Seen again at 2.0 s during the hold: one box, the new one, which then lives buffer_s (to 3.0 s).
  auto again = planner(0.0, withHold(), 2.0);
  for (int k = 0; k <= 100; ++k) planAt(*again, 0.02 * k, Pose2{}, goalAt(0, 0));
  ASSERT_EQ(again->peopleBuffer().size(), 1u);
  EXPECT_EQ(again->peopleBuffer()[0].t_ns, secondsToNs(2.0));
  for (int k = 101; k <= 150; ++k) planAt(*again, 0.02 * k, Pose2{}, goalAt(0, 0));
  EXPECT_EQ(again->peopleBuffer().size(), 1u);  // 3.0 s: buffer_s after the new box
  // One box only (a false positive, or a person glimpsed): never held.
  {
    auto people = std::make_unique<ScriptedPeople>();
    people->script.push_back({{Eigen::Vector3d(x0, 0.0, 0.9), half, 0}});
    RmpPlanner once(withHold(), anymalSuite(), std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}),
                    std::move(people));
    const std::vector<std::size_t> n = sizes(once);
    EXPECT_EQ(n[50], 1u);
    EXPECT_EQ(n[51], 0u);
  }
  // The leader, held, seen again 2 m to the side (they turned out of view): the held box goes; a bystander
  // seen so is a second person, and both are kept.
  for (const bool leader : {true, false}) {
    auto turned = planner(0.0, withHold(), 2.0, leader, 2.0);
    for (int k = 0; k <= 100; ++k) planAt(*turned, 0.02 * k, Pose2{}, goalAt(0, 0));
    EXPECT_EQ(turned->peopleBuffer().size(), leader ? 1u : 2u) << leader;
  }
}

}  // namespace
}  // namespace leash::navigation
