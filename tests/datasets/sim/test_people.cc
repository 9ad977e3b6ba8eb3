// People of the simulated world: no overlap in a dense crossing, progress to goals, scripted paths at
// their analytic times, block_robot / cross_between / accompany_leader, ETH/UCY replay exact at the
// file's rows, determinism, the social force's physics, and the exact error messages.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/pose.h"
#include "leash/experiments/params_io.h"
#include "leash/recorded/ethucy.h"
#include "leash/sim/people.h"
#include "leash/sim/world.h"

namespace leash::sim {
namespace {

constexpr std::uint64_t kSeed = 42;
const Pose2 kRobotFarAway{0.0, 100.0, 0.0};
constexpr double kRobotRadius = 0.5;

WaypointParams waypoint(double x, double y, double speed = 0.0, double stop = 0.0) {
  WaypointParams w;
  w.x_m = x;
  w.y_m = y;
  w.speed_mps = speed;
  w.stop_s = stop;
  return w;
}

PersonParams person(int id, PersonBehaviour b, double x, double y) {
  PersonParams p;
  p.id = id;
  p.behaviour = b;
  p.x_m = x;
  p.y_m = y;
  return p;
}

/// Signed distance from p to a static object's footprint, written independently of the library.
double distanceToBox(const Box& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - b.center_W.head<2>();
  const Eigen::Vector2d q(b.cos_yaw * d.x() + b.sin_yaw * d.y(), -b.sin_yaw * d.x() + b.cos_yaw * d.y());
  const double ox = std::abs(q.x()) - b.half_size.x(), oy = std::abs(q.y()) - b.half_size.y();
  const double outside = std::hypot(std::max(ox, 0.0), std::max(oy, 0.0));
  return outside > 0.0 ? outside : std::max(ox, oy);
}
double distanceToCylinder(const Cylinder& c, const Eigen::Vector2d& p) { return (p - c.p_W).norm() - c.radius_m; }

/// Largest overlap [m] between two active bodies, and between a body and a static object, as the
/// World's bodies show them (what sensors and FCL see); negative: the smallest gap.
struct Overlaps {
  double people = -1e9;
  double obstacles = -1e9;
};
Overlaps measureOverlaps(const World& world, const People& people) {
  Overlaps o;
  const auto& s = people.states();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s[i].active) continue;
    const Body& bi = world.bodies()[static_cast<std::size_t>(s[i].body_index)];
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (!s[j].active) continue;
      const Body& bj = world.bodies()[static_cast<std::size_t>(s[j].body_index)];
      o.people = std::max(o.people, bi.radius_m + bj.radius_m - (bi.p_W - bj.p_W).norm());
    }
    for (const Box& b : world.boxes()) o.obstacles = std::max(o.obstacles, bi.radius_m - distanceToBox(b, bi.p_W));
    for (const Cylinder& c : world.cylinders())
      o.obstacles = std::max(o.obstacles, bi.radius_m - distanceToCylinder(c, bi.p_W));
  }
  return o;
}

/// A corridor 14 m long and 4 m wide between two walls, with a pillar in the middle.
SceneGeometryParams corridor() {
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kWall, 0.0, 2.1, 14.0, 0.2, 2.5));
  g.boxes.push_back(BoxParams::standing(2, SemanticClass::kWall, 0.0, -2.1, 14.0, 0.2, 2.5));
  g.cylinders.push_back(CylinderParams::standing(3, SemanticClass::kObstacle, 0.0, 0.3, 0.3, 2.5));
  return g;
}

/// Two groups of 10 (2 columns x 5 rows, 0.7 m apart) walking through each other along the corridor to
/// swap places (ids 10.. and 30..).
PeopleParams denseCrossing() {
  PeopleParams p;
  const double ys[] = {-1.4, -0.7, 0.0, 0.7, 1.4};
  const double columns[] = {5.5, 4.8};
  int k = 0;
  for (double x : columns)
    for (double y : ys) {
      PersonParams a = person(10 + k, PersonBehaviour::kSocialForce, -x, y);
      a.waypoints = std::vector<WaypointParams>{waypoint(x, y)};
      PersonParams b = person(30 + k, PersonBehaviour::kSocialForce, x, y);
      b.waypoints = std::vector<WaypointParams>{waypoint(-x, y)};
      p.people.push_back(a);
      p.people.push_back(b);
      ++k;
    }
  return p;
}

// ---------------------------------------------------------------- social force

TEST(SocialForce, DenseCrossingNeverOverlapsAndEveryoneArrives) {
  World world(corridor());
  const PeopleParams params = denseCrossing();
  People people(params, world, kSeed);
  Overlaps worst;
  double max_speed = 0.0, max_cap = 0.0;
  for (const PersonState& s : people.states()) max_cap = std::max(max_cap, 1.3 * s.desired_speed_mps);
  std::vector<double> closest(params.people.size(), 1e9);  // closest approach to the goal [m]
  TimeNs t = 0;
  for (int k = 0; k < 3000; ++k) {  // 30 s at 100 Hz
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
    const Overlaps o = measureOverlaps(world, people);
    worst.people = std::max(worst.people, o.people);
    worst.obstacles = std::max(worst.obstacles, o.obstacles);
    for (std::size_t i = 0; i < params.people.size(); ++i) {
      const PersonState& s = people.states()[i];
      max_speed = std::max(max_speed, s.v_W.norm());
      const WaypointParams& goal = params.people[i].waypoints[0];
      closest[i] = std::min(closest[i], (s.p_W - Eigen::Vector2d(goal.x_m, goal.y_m)).norm());
    }
  }
  std::printf("dense crossing: max overlap (negative: smallest gap) people %.5f m, obstacles %.5f m, "
              "max speed %.2f m/s\n",
              worst.people, worst.obstacles, max_speed);
  EXPECT_LE(worst.people, 0.02);
  EXPECT_LE(worst.obstacles, 0.02);
  EXPECT_LE(max_speed, max_cap + 1e-9);
  // Everyone got through: it came within 0.5 m of its goal and ends on the far side of the pillar, in its
  // group's new formation. The goals are packed 0.7 m apart, closer than standing people's social-force
  // equilibrium, so neighbours already standing nudge a late arrival off its exact spot: at least 18 of
  // the 20 reach the 0.2 m goal tolerance itself.
  int at_goal = 0;
  for (std::size_t i = 0; i < params.people.size(); ++i) {
    const WaypointParams& goal = params.people[i].waypoints[0];
    const PersonState& s = people.states()[i];
    EXPECT_LE(closest[i], 0.5) << "person " << s.id;
    at_goal += closest[i] <= 0.2 + 1e-6;
    EXPECT_GT(s.p_W.x() * goal.x_m, 3.5 * 3.5) << "person " << s.id << " at " << s.p_W.transpose();
    EXPECT_LT((s.p_W - Eigen::Vector2d(goal.x_m, goal.y_m)).norm(), 1.5) << "person " << s.id;
    EXPECT_TRUE(s.active);
  }
  EXPECT_GE(at_goal, 18);
}

// The same crossing, 3 m wide and stepped at the coarsest allowed dt (0.1 s, 5 sub-steps per call).
TEST(SocialForce, NarrowerCrossingAtCoarseStepsNeverOverlaps) {
  SceneGeometryParams g = corridor();
  g.boxes[0].y_m = 1.6;
  g.boxes[1].y_m = -1.6;
  World world(g);
  PeopleParams params = denseCrossing();
  for (PersonParams& p : params.people) {
    p.y_m *= 0.75;
    p.waypoints[0].y_m *= 0.75;
  }
  People people(params, world, kSeed);
  Overlaps worst;
  TimeNs t = 0;
  for (int k = 0; k < 400; ++k) {
    people.step(t, 0.1, kRobotFarAway, kRobotRadius);
    t += 100'000'000;
    const Overlaps o = measureOverlaps(world, people);
    worst.people = std::max(worst.people, o.people);
    worst.obstacles = std::max(worst.obstacles, o.obstacles);
  }
  std::printf("narrow crossing at 10 Hz: max overlap people %.5f m, obstacles %.5f m\n", worst.people,
              worst.obstacles);
  EXPECT_LE(worst.people, 0.02);
  EXPECT_LE(worst.obstacles, 0.02);
  int past = 0;
  for (std::size_t i = 0; i < params.people.size(); ++i)
    past += people.states()[i].p_W.x() * params.people[i].waypoints[0].x_m > 3.5 * 3.5;
  EXPECT_EQ(past, 20);
}

// A passer-by appears at start_s, pauses stop_s at a waypoint, walks on and vanishes at its end.
TEST(SocialForce, PasserByPausesAndVanishes) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams a = person(4, PersonBehaviour::kSocialForce, 0.0, 0.0);
  a.start_s = 1.0;
  a.present_before_start = false;
  a.vanish_at_end = true;
  a.desired_speed_mps = 1.0;
  a.waypoints = std::vector<WaypointParams>{waypoint(3.0, 0.0, 0.0, 2.0), waypoint(6.0, 0.0)};
  p.people = {a};
  People people(p, world, kSeed);
  double first_seen = -1, paused_from = -1, paused_to = -1, vanished = -1;
  TimeNs t = 0;
  for (int k = 0; k < 2000; ++k) {
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
    const double ts = nsToSeconds(t);
    const PersonState& s = people.states()[0];
    if (s.active && first_seen < 0) first_seen = ts;
    if (s.active && (s.p_W - Eigen::Vector2d(3.0, 0.0)).norm() < 0.25 && s.v_W.norm() < 0.25) {
      if (paused_from < 0) paused_from = ts;
      paused_to = ts;
    }
    if (first_seen >= 0 && !s.active && vanished < 0) vanished = ts;
  }
  EXPECT_NEAR(first_seen, 1.0, 1e-9);
  // ~2 s (nearly) standing on the waypoint; walking straight through it would never be this slow there.
  EXPECT_GT(paused_to - paused_from, 1.4);
  EXPECT_LT(paused_to - paused_from, 3.0);
  EXPECT_GT(vanished, paused_to);
  EXPECT_EQ(world.bodies()[0].p_W, kParkedPosition_W);
}

TEST(SocialForce, InteractionRepelsAndEvadesToTheRight) {
  const SocialForceParams sf;
  // i at the origin walking +x, j 2 m ahead walking -x: head-on.
  const Eigen::Vector2d f = socialInteraction({0, 0}, {1.3, 0}, {2, 0}, {-1.3, 0}, sf);
  EXPECT_LT(f.x(), 0.0);  // decelerates
  EXPECT_LT(f.y(), 0.0);  // evades to its right (-y)
  // Magnitude: theta = 0, so |f| = A exp(-d / B) sqrt(2) with B = gamma |lambda (v_i - v_j) + e|.
  const double B = sf.gamma * (sf.lambda * 2.6 + 1.0);
  EXPECT_NEAR(f.norm(), sf.social_factor * std::exp(-2.0 / B) * std::sqrt(2.0), 1e-12);
  // Weaker further away, nothing beyond the neighbour range.
  const Eigen::Vector2d far = socialInteraction({0, 0}, {1.3, 0}, {4, 0}, {-1.3, 0}, sf);
  EXPECT_LT(far.norm(), f.norm());
  EXPECT_EQ(socialInteraction({0, 0}, {1.3, 0}, {10.5, 0}, {-1.3, 0}, sf), Eigen::Vector2d::Zero());
  // Someone ahead-left makes i veer right; ahead-right makes it veer left.
  EXPECT_LT(socialInteraction({0, 0}, {1.3, 0}, {2, 0.3}, {0, 0}, sf).y(), 0.0);
  EXPECT_GT(socialInteraction({0, 0}, {1.3, 0}, {2, -0.3}, {0, 0}, sf).y(), 0.0);
  // Two people standing: the push is along the line joining them, A exp(-d / gamma).
  // Two people standing 1 m apart: D = e, B = gamma, theta = 0: a push of A exp(-d / gamma) away along the
  // line joining them and the same sideways (to i's right, seen looking at j).
  const Eigen::Vector2d still = socialInteraction({0, 0}, {0, 0}, {0, 1}, {0, 0}, sf);
  EXPECT_NEAR(still.y(), -sf.social_factor * std::exp(-1.0 / sf.gamma), 1e-12);
  EXPECT_NEAR(still.x(), sf.social_factor * std::exp(-1.0 / sf.gamma), 1e-12);
}

TEST(SocialForce, FootprintDistances) {
  World world(SceneGeometryParams{});
  Box b;
  b.center_W = {1.0, 2.0, 0.5};
  b.half_size = {1.0, 0.5, 0.5};
  b.cos_yaw = std::cos(deg2rad(90));
  b.sin_yaw = std::sin(deg2rad(90));  // long axis along world y
  FootprintDistance d = footprintDistance(b, {2.0, 2.0});
  EXPECT_NEAR(d.distance_m, 0.5, 1e-12);
  EXPECT_NEAR(d.normal_W.x(), 1.0, 1e-12);
  d = footprintDistance(b, {1.0, 4.0});
  EXPECT_NEAR(d.distance_m, 1.0, 1e-12);
  EXPECT_NEAR(d.normal_W.y(), 1.0, 1e-12);
  d = footprintDistance(b, {1.5 + 0.3, 3.0 + 0.4});  // beyond a corner: 0.5 m
  EXPECT_NEAR(d.distance_m, 0.5, 1e-12);
  d = footprintDistance(b, {1.3, 2.0});  // inside, 0.2 m from the +x face
  EXPECT_NEAR(d.distance_m, -0.2, 1e-12);
  EXPECT_NEAR(d.normal_W.x(), 1.0, 1e-12);
  Cylinder c;
  c.p_W = {0, 0};
  c.radius_m = 0.1;
  d = footprintDistance(c, {0, -1});
  EXPECT_NEAR(d.distance_m, 0.9, 1e-12);
  EXPECT_NEAR(d.normal_W.y(), -1.0, 1e-12);
}

// A fast walker at a coarse step heads straight at a 2.5 cm chair leg and a wall behind it: sub-steps
// and the contact step keep it out of both, and it walks around the leg.
TEST(SocialForce, NoTunnellingThroughThinObstaclesAtCoarseSteps) {
  SceneGeometryParams g;
  g.cylinders.push_back(CylinderParams::standing(1, SemanticClass::kFurniture, 3.0, 0.0, 0.0125, 0.45));
  g.boxes.push_back(BoxParams::standing(2, SemanticClass::kWall, 6.0, 1.5, 0.1, 2.0, 2.5));
  World world(g);
  PeopleParams p;
  PersonParams a = person(5, PersonBehaviour::kSocialForce, 0.0, 0.0);
  a.desired_speed_mps = 2.2;
  a.waypoints = std::vector<WaypointParams>{waypoint(8.0, 0.0)};
  p.people = {a};
  People people(p, world, kSeed);
  double worst = 0.0;
  TimeNs t = 0;
  for (int k = 0; k < 100; ++k) {
    people.step(t, 0.1, kRobotFarAway, kRobotRadius);
    t += 100'000'000;
    worst = std::max(worst, measureOverlaps(world, people).obstacles);
  }
  EXPECT_LE(worst, 0.02);
  EXPECT_LT((people.states()[0].p_W - Eigen::Vector2d(8.0, 0.0)).norm(), 0.5);
}

// A walker whose goal lies behind a wall never enters it; a standing person stays put; the robot pushes.
TEST(SocialForce, WallStopsAndRobotRepels) {
  SceneGeometryParams g;
  g.boxes.push_back(BoxParams::standing(1, SemanticClass::kWall, 3.0, 0.0, 0.2, 20.0, 2.5));
  World world(g);
  PeopleParams p;
  PersonParams a = person(5, PersonBehaviour::kSocialForce, 0.0, 0.0);
  a.waypoints = std::vector<WaypointParams>{waypoint(6.0, 0.0)};
  PersonParams idle = person(6, PersonBehaviour::kSocialForce, -3.0, -5.0);
  p.people = {a, idle};
  People people(p, world, kSeed);
  TimeNs t = 0;
  const Pose2 robot{-3.0, -5.6, 0.0};  // 0.6 m from the idle person, inside its personal space
  for (int k = 0; k < 1000; ++k) {
    people.step(t, 0.01, robot, 0.3);
    t += 10'000'000;
    EXPECT_LE(people.states()[0].p_W.x(), 2.9 - 0.25 - 0.01 + 1e-9);
  }
  EXPECT_GT(people.states()[0].p_W.x(), 2.0);  // it did walk up to the wall
  EXPECT_GT(people.states()[1].p_W.y(), -4.5);  // moved away from the robot (+y)
}

// ---------------------------------------------------------------- scripted behaviours

TEST(ScriptedPeople, PathHitsEachWaypointAtTheProfileTimeAndPauses) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams l = person(1, PersonBehaviour::kPath, 0.0, 0.0);
  l.start_s = 1.0;
  l.waypoints = std::vector<WaypointParams>{waypoint(3.0, 0.0, 1.5, 2.0), waypoint(3.0, 4.0, 1.0, 0.0), waypoint(0.0, 4.0, 0.5, 0.0)};
  p.people = {l};
  p.leader_id = 1;
  People people(p, world, kSeed);
  ASSERT_EQ(people.leaderIndex(), 0);
  EXPECT_TRUE(people.states()[0].is_leader);
  // Analytic schedule: start 1 s; 3 m at 1.5 m/s -> (3,0) at 3 s, pause to 5 s; 4 m at 1 m/s -> (3,4) at
  // 9 s; 3 m at 0.5 m/s -> (0,4) at 15 s.
  auto expected = [](double t) -> Eigen::Vector2d {
    if (t <= 1.0) return {0, 0};
    if (t <= 3.0) return {1.5 * (t - 1.0), 0};
    if (t <= 5.0) return {3, 0};
    if (t <= 9.0) return {3, t - 5.0};
    if (t <= 15.0) return {3.0 - 0.5 * (t - 9.0), 4};
    return {0, 4};
  };
  TimeNs t = 0;
  for (int k = 0; k < 1800; ++k) {
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
    const double ts = nsToSeconds(t);
    ASSERT_LT((people.states()[0].p_W - expected(ts)).norm(), 1e-9) << "t = " << ts;
    const int tenth = static_cast<int>(std::lround(ts * 100));
    if (tenth == 200) {
      EXPECT_NEAR(people.states()[0].v_W.x(), 1.5, 1e-9);
    }
    if (tenth == 400) {  // pausing at (3, 0), still facing +x
      EXPECT_EQ(people.states()[0].v_W, Eigen::Vector2d::Zero());
      EXPECT_NEAR(people.leaderHeadingRad(), 0.0, 1e-12);
    }
    if (tenth == 700) {
      EXPECT_NEAR(people.leaderHeadingRad(), kPi / 2, 1e-9);
    }
    if (tenth == 1700) {
      EXPECT_NEAR(std::abs(people.leaderHeadingRad()), kPi, 1e-9);  // kept after the end
    }
  }
}

TEST(ScriptedPeople, LoopingPathRepeatsAndLateStartersAreAbsentBefore) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams a = person(1, PersonBehaviour::kPath, 0.0, 0.0);
  a.waypoints = std::vector<WaypointParams>{waypoint(2.0, 0.0, 1.0), waypoint(0.0, 0.0, 1.0, 1.0)};  // 4 s walking + 1 s pause
  a.loop = true;
  PersonParams late = person(2, PersonBehaviour::kStand, 5.0, 5.0);
  late.start_s = 3.0;
  late.present_before_start = false;
  p.people = {a, late};
  People people(p, world, kSeed);
  EXPECT_FALSE(people.states()[1].active);
  EXPECT_EQ(world.bodies()[static_cast<std::size_t>(people.states()[1].body_index)].p_W, kParkedPosition_W);
  TimeNs t = 0;
  for (int k = 0; k < 2100; ++k) {
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
    const double ts = nsToSeconds(t);
    // Cycle of 5 s: out 2 s, back 2 s, 1 s pause at the origin.
    const double c = std::fmod(ts + 1e-9, 5.0);
    const double x = c < 2.0 ? c : (c < 4.0 ? 4.0 - c : 0.0);
    ASSERT_NEAR(people.states()[0].p_W.x(), x, 1e-6) << "t = " << ts;
    ASSERT_EQ(people.states()[1].active, ts >= 3.0 - 1e-9) << "t = " << ts;
  }
  EXPECT_EQ(world.bodies()[static_cast<std::size_t>(people.states()[1].body_index)].p_W, Eigen::Vector2d(5.0, 5.0));
}

TEST(ScriptedPeople, BlockRobotEndsDistanceAheadOfTheRobotAndStays) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams b = person(7, PersonBehaviour::kBlockRobot, 5.0, -2.0);
  b.trigger_s = 2.0;
  b.distance_ahead_m = 1.5;
  b.desired_speed_mps = 1.2;
  p.people = {b};
  People people(p, world, kSeed);
  const Pose2 robot{2.0, 1.0, deg2rad(30)};
  const Eigen::Vector2d target = robot * Eigen::Vector2d(1.5, 0.0);
  TimeNs t = 0;
  for (int k = 0; k < 1500; ++k) {
    people.step(t, 0.01, robot, kRobotRadius);
    t += 10'000'000;
    if (t <= 2'000'000'000) {
      ASSERT_EQ(people.states()[0].p_W, Eigen::Vector2d(5.0, -2.0));
    }
    ASSERT_LE(people.states()[0].v_W.norm(), 1.2 + 1e-9);
  }
  EXPECT_LT((people.states()[0].p_W - target).norm(), 1e-12);
  EXPECT_EQ(people.states()[0].v_W, Eigen::Vector2d::Zero());
  // It arrived when a straight walk at 1.2 m/s says: (distance / speed) after the trigger.
}

TEST(ScriptedPeople, CrossBetweenPassesBetweenLeaderAndRobot) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams leader = person(1, PersonBehaviour::kStand, 5.0, 0.0);
  PersonParams x = person(2, PersonBehaviour::kCrossBetween, 2.5, 2.0);
  x.period_s = 8.0;
  x.span_m = 4.0;
  p.people = {leader, x};
  p.leader_id = 1;
  People people(p, world, kSeed);
  const Pose2 robot{0.0, 0.0, 0.0};
  int crossings = 0;
  double prev_y = people.states()[1].p_W.y();
  TimeNs t = 0;
  for (int k = 0; k < 3200; ++k) {
    people.step(t, 0.01, robot, kRobotRadius);
    t += 10'000'000;
    const Eigen::Vector2d q = people.states()[1].p_W;
    if ((q.y() < 0.0) != (prev_y < 0.0)) {
      ++crossings;
      EXPECT_GT(q.x(), 0.8);  // between the robot (0, 0) and the leader (5, 0)
      EXPECT_LT(q.x(), 4.2);
    }
    prev_y = q.y();
    ASSERT_LE(measureOverlaps(world, people).people, 0.02);
  }
  EXPECT_GE(crossings, 7);  // 32 s = 4 cycles = 8 crossings, the first starting from y = 2
}

TEST(ScriptedPeople, AccompanyLeaderWalksAtTheOffset) {
  World world(SceneGeometryParams{});
  PeopleParams p;
  PersonParams leader = person(1, PersonBehaviour::kPath, 0.0, 0.0);
  leader.waypoints = std::vector<WaypointParams>{waypoint(30.0, 0.0, 1.0)};
  PersonParams c = person(2, PersonBehaviour::kAccompanyLeader, 0.0, 1.5);
  c.offset_forward_m = 0.0;
  c.offset_left_m = 1.2;
  p.people = {leader, c};
  p.leader_id = 1;
  People people(p, world, kSeed);
  TimeNs t = 0;
  for (int k = 0; k < 1500; ++k) {
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
  }
  const Eigen::Vector2d goal = people.states()[0].p_W + Eigen::Vector2d(0.0, 1.2);
  EXPECT_LT((people.states()[1].p_W - goal).norm(), 0.25);
  EXPECT_NEAR(people.states()[1].v_W.x(), 1.0, 0.1);
}

// ---------------------------------------------------------------- replay

const std::string kEthUcyDir = std::string(LEASH_SOURCE_DIR) + "/../shared/datasets/ethucy";

TEST(ReplayPeople, EveryRowOfZara01IsReproducedAtItsTimestamp) {
  const std::string path = kEthUcyDir + "/crowds_zara01.txt";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << "ETH/UCY file " << path << " is absent; replay checks skipped";
  World world(corridor());  // obstacle ids 1..3; replay ids 1000 + ped_id
  PeopleParams p;
  p.replay.enabled = true;
  p.replay.path = path;
  p.replay.file.frame_period_s = 0.4;
  p.replay.file.rotation_deg = 30.0;
  p.replay.file.translation_x_m = 2.0;
  p.replay.file.translation_y_m = -1.0;
  People people(p, world, kSeed);
  const auto tracks = recorded::readEthUcy(path, p.replay.file);
  ASSERT_EQ(people.states().size(), tracks.size());

  // The file's rows, read independently: time -> (id, x_file, y_file).
  std::map<TimeNs, std::vector<std::tuple<int, double, double>>> rows;
  std::ifstream in(path);
  std::string line;
  std::size_t n_rows = 0;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    double frame, id, x, y;
    if (!(ss >> frame >> id >> x >> y)) continue;
    rows[secondsToNs(frame / 10.0 * 0.4)].emplace_back(static_cast<int>(id), x, y);
    ++n_rows;
  }
  ASSERT_GT(n_rows, 5000u);
  const double c = std::cos(deg2rad(30.0)), s = std::sin(deg2rad(30.0));
  std::map<std::pair<int, TimeNs>, recorded::TrackPoint> exact;
  for (const auto& tr : tracks)
    for (const auto& pt : tr.points) exact[{tr.id, pt.t_ns}] = pt;

  std::size_t checked = 0;
  auto check = [&](TimeNs t) {
    const auto it = rows.find(t);
    if (it == rows.end()) return;
    for (const auto& [id, x, y] : it->second) {
      const int index = people.indexOf(1000 + id);
      ASSERT_GE(index, 0);
      const PersonState& st = people.states()[static_cast<std::size_t>(index)];
      ASSERT_TRUE(st.active) << "ped " << id << " at " << t;
      EXPECT_TRUE(st.replayed);
      const recorded::TrackPoint& pt = exact.at({id, t});
      ASSERT_EQ(st.p_W.x(), pt.x_m);
      ASSERT_EQ(st.p_W.y(), pt.y_m);
      ASSERT_NEAR(st.p_W.x(), c * x - s * y + 2.0, 1e-9);
      ASSERT_NEAR(st.p_W.y(), s * x + c * y - 1.0, 1e-9);
      ASSERT_EQ(world.bodies()[static_cast<std::size_t>(st.body_index)].p_W, st.p_W);
      ++checked;
    }
  };
  check(0);
  const TimeNs end = rows.rbegin()->first;
  for (TimeNs t = 0; t < end;) {
    people.step(t, 0.1, kRobotFarAway, kRobotRadius);
    t += 100'000'000;
    check(t);
    // Inactive replay people are parked.
    for (const PersonState& st : people.states())
      if (!st.active) {
        ASSERT_EQ(world.bodies()[static_cast<std::size_t>(st.body_index)].p_W, kParkedPosition_W);
      }
  }
  EXPECT_EQ(checked, n_rows);
}

TEST(ReplayPeople, MaxPeopleAndSocialForcePeopleAvoidReplayedOnes) {
  const std::string path = kEthUcyDir + "/crowds_zara01.txt";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << "ETH/UCY file " << path << " is absent; replay checks skipped";
  World world(SceneGeometryParams{});
  PeopleParams p;
  p.replay.enabled = true;
  p.replay.path = path;
  p.replay.file.frame_period_s = 0.4;
  p.replay.max_people = 12;
  // A social-force walker crossing the zara scene while it is busy.
  PersonParams w = person(1, PersonBehaviour::kSocialForce, 0.0, 6.0);
  w.waypoints = std::vector<WaypointParams>{waypoint(15.0, 6.0)};
  p.people = {w};
  People people(p, world, kSeed);
  EXPECT_EQ(people.states().size(), 13u);
  EXPECT_EQ(people.states().back().id, 1000 + 12);
  double worst = 0.0;
  TimeNs t = 0;
  for (int k = 0; k < 2000; ++k) {
    people.step(t, 0.01, kRobotFarAway, kRobotRadius);
    t += 10'000'000;
    const PersonState& me = people.states()[0];
    for (std::size_t j = 1; j < people.states().size(); ++j) {
      const PersonState& o = people.states()[j];
      if (o.active) worst = std::max(worst, me.radius_m + o.radius_m - (me.p_W - o.p_W).norm());
    }
  }
  EXPECT_LE(worst, 0.02);
}

// ---------------------------------------------------------------- determinism

TEST(People, SameSeedSameTrajectoriesOtherSeedOtherSpeeds) {
  const PeopleParams params = denseCrossing();
  auto run = [&](std::uint64_t seed) {
    World world(corridor());
    People people(params, world, seed);
    std::vector<PersonState> out;
    TimeNs t = 0;
    for (int k = 0; k < 500; ++k) {
      people.step(t, 0.01, kRobotFarAway, kRobotRadius);
      t += 10'000'000;
      out.insert(out.end(), people.states().begin(), people.states().end());
    }
    return out;
  };
  const auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].p_W, b[i].p_W);
    ASSERT_EQ(a[i].v_W, b[i].v_W);
  }
  int differ = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < params.people.size(); ++i) {
    differ += a[i].desired_speed_mps != c[i].desired_speed_mps;
    sum += a[i].desired_speed_mps;
    EXPECT_GE(a[i].desired_speed_mps, 0.5);
    EXPECT_LE(a[i].desired_speed_mps, 2.2);
  }
  EXPECT_EQ(differ, 20);
  EXPECT_NEAR(sum / 20.0, 1.34, 3 * 0.26 / std::sqrt(20.0));
  // A given desired speed is used as is.
  PeopleParams fixed = params;
  fixed.people[0].desired_speed_mps = 0.9;
  World world(corridor());
  EXPECT_EQ(People(fixed, world, 7).states()[0].desired_speed_mps, 0.9);
}

TEST(ScriptedPeople, VariationGivesEachSeedItsOwnPathWithinTheBounds) {
  PeopleParams p;
  PersonParams a = person(1, PersonBehaviour::kPath, 0.0, 0.0);
  a.start_s = 2.0;
  a.waypoints = std::vector<WaypointParams>{waypoint(4.0, 0.0, 1.0, 3.0), waypoint(4.0, 3.0, 0.5, 0.0)};
  p.people = {a, person(2, PersonBehaviour::kStand, 1.0, 2.0)};
  // The unvaried path: (0,0) until 2 s, (4,0) from 6 s to 9 s, (4,3) at 15 s; the bystander at (1,2).
  auto run = [&](const PeopleParams& params, std::uint64_t seed) {
    World world(SceneGeometryParams{});
    People people(params, world, seed);
    // Before the first step too, each stands at its (varied) start.
    std::vector<Eigen::Vector2d> walker{people.states()[0].p_W}, stander{people.states()[1].p_W};
    TimeNs t = 0;
    for (int k = 0; k < 2000; ++k) {
      people.step(t, 0.01, kRobotFarAway, kRobotRadius);
      t += 10'000'000;
      walker.push_back(people.states()[0].p_W);
      stander.push_back(people.states()[1].p_W);
    }
    return std::make_pair(walker, stander);
  };
  const auto plain = run(p, 1), plain_other_seed = run(p, 2);
  EXPECT_EQ(plain.first, plain_other_seed.first);  // all zero: nothing varies, nothing is drawn
  EXPECT_EQ(plain.first[700], Eigen::Vector2d(4.0, 0.0));

  PeopleParams v = p;
  v.people[0].vary.start_s = 0.5;
  v.people[0].vary.speed_fraction = 0.2;
  v.people[0].vary.position_m = 0.1;
  v.people[0].vary.stop_s = 1.0;
  v.people[1].vary.position_m = 0.3;
  std::set<double> first_x, stander_x;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const auto [walker, stander] = run(v, seed);
    EXPECT_EQ(walker, run(v, seed).first);  // deterministic per seed
    // The start moved by at most 0.1 per axis, and stays put until at least 1.5 s.
    EXPECT_LE((walker[0] - Eigen::Vector2d(0, 0)).lpNorm<Eigen::Infinity>(), 0.1 + 1e-12);
    EXPECT_EQ(walker[141], walker[0]);
    // It stands still at its first waypoint (4, 0) +- 0.1 for 3 +- 1 s: measure the pause.
    int still = 0;
    for (std::size_t k = 1; k < walker.size(); ++k)
      if (walker[k] == walker[k - 1] && (walker[k] - Eigen::Vector2d(4, 0)).lpNorm<Eigen::Infinity>() < 0.1 + 1e-12)
        ++still;
    EXPECT_GE(still, 199);
    EXPECT_LE(still, 401);
    // It ends at (4, 3) +- 0.1, no earlier than the slowest schedule allows.
    EXPECT_LE((walker.back() - Eigen::Vector2d(4, 3)).lpNorm<Eigen::Infinity>(), 0.1 + 1e-12);
    EXPECT_LE((stander[0] - Eigen::Vector2d(1, 2)).lpNorm<Eigen::Infinity>(), 0.3 + 1e-12);
    EXPECT_EQ(stander.back(), stander[0]);
    first_x.insert(walker[0].x());
    stander_x.insert(stander[0].x());
  }
  EXPECT_EQ(first_x.size(), 8u);  // every seed its own start
  EXPECT_EQ(stander_x.size(), 8u);
}

// ---------------------------------------------------------------- errors and YAML

template <class Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PeopleParams, ExactErrorMessages) {
  World world(corridor());
  auto make = [](const PeopleParams& p) {
    World fresh(corridor());
    return errorOf([&] { People(p, fresh, kSeed); });
  };
  PeopleParams p;
  p.people = {person(5, PersonBehaviour::kStand, 0, 0)};
  p.leader_id = 7;
  EXPECT_EQ(make(p), "leader_id: expected -1 or the id of a person in people, got 7");
  p.leader_id = -1;
  p.people.push_back(person(5, PersonBehaviour::kStand, 1, 0));
  EXPECT_EQ(make(p), "people[1].id: expected an id not used by another person, got 5 (also people[0])");
  p.people = {person(5, PersonBehaviour::kPath, 0, 0)};
  EXPECT_EQ(make(p), "people[0].waypoints: a path person needs at least one waypoint, got none");
  p.people = {person(5, PersonBehaviour::kCrossBetween, 0, 0)};
  EXPECT_EQ(make(p), "people[0].behaviour: cross_between needs a leader, but leader_id is -1");
  p.people = {person(5, PersonBehaviour::kAccompanyLeader, 0, 0)};
  p.leader_id = 5;
  EXPECT_EQ(make(p), "people[0].behaviour: the leader (id 5) cannot be accompany_leader");
  p.leader_id = -1;
  p.people = {person(2, PersonBehaviour::kStand, 0, 0)};
  EXPECT_EQ(make(p), "people[0].id: expected an id not used by an object of the world, got 2");
  p.people = {person(5, PersonBehaviour::kStand, 0, 0)};
  p.people[0].height_m = 0.4;
  EXPECT_EQ(make(p), "people[0].height_m: expected a number >= 2 radius_m (0.5) for a capsule, got 0.4");
  p.people[0].height_m = 1.7;
  p.people[0].behaviour = PersonBehaviour::kBlockRobot;
  p.people[0].start_s = 3;
  p.people[0].trigger_s = 1;
  EXPECT_EQ(make(p), "people[0].trigger_s: expected a number >= start_s (3), got 1");
  p.people[0].trigger_s = 3;
  p.people[0].waypoints = std::vector<WaypointParams>{waypoint(1, 1, -1)};
  EXPECT_EQ(make(p), "people[0].waypoints[0].speed_mps: expected a number in [0, 5], got -1");
  p.people[0].waypoints.clear();
  p.people[0].vary.position_m = 0.2;
  EXPECT_EQ(make(p), "people[0].vary: per-seed variation is for path and stand people only, got behaviour block_robot");
  p.people[0].behaviour = PersonBehaviour::kStand;
  p.people[0].vary.speed_fraction = 0.95;
  EXPECT_EQ(make(p), "people[0].vary.speed_fraction: expected a number in [0, 0.9], got 0.95");
  p.people[0].vary = PersonVariationParams{};
  p.people[0].behaviour = PersonBehaviour::kBlockRobot;
  p.social_force.relaxation_time_s = 0;
  EXPECT_EQ(make(p), "social_force.relaxation_time_s: expected a number > 0, got 0");
  p.social_force = SocialForceParams{};
  p.social_force.desired_speed_min_mps = 3;
  EXPECT_EQ(make(p), "social_force.desired_speed_min_mps: expected a number <= desired_speed_max_mps (2.2), got 3");
  p.social_force = SocialForceParams{};
  p.replay.enabled = true;
  p.replay.file.frame_period_s = 0.4;
  EXPECT_EQ(make(p), "replay.path: expected the path of an ETH/UCY file when enabled, got ''");
  p.replay.path = "/nonexistent/zara.txt";
  EXPECT_EQ(make(p), "/nonexistent/zara.txt: cannot open ETH/UCY trajectory file");
  p.replay.file.frame_period_s = 0;
  EXPECT_EQ(make(p).rfind("replay.file.frame_period_s: expected a number > 0", 0), 0u) << make(p);
  p.replay.enabled = false;  // the file's parameters are not checked when disabled
  EXPECT_EQ(make(p), "(no error)");
  const std::string zara = kEthUcyDir + "/crowds_zara01.txt";
  if (std::filesystem::exists(zara)) {
    p.replay.enabled = true;
    p.replay.path = zara;
    p.replay.file.frame_period_s = 0.4;
    p.replay.id_offset = 1;  // ped_id 1 -> id 2, a wall of the corridor
    EXPECT_EQ(make(p), "replay.id_offset: expected an offset that gives replayed people unused ids, but ped_id 1 "
                       "gets id 2, which is already used");
  }

  PeopleParams ok;
  ok.people = {person(5, PersonBehaviour::kStand, 0, 0)};
  People people(ok, world, kSeed);
  EXPECT_EQ(errorOf([&] { people.step(0, 0.2, kRobotFarAway, 0.5); }),
            "People::step: dt_s must be in (0, 0.1] s, got 0.2");
  EXPECT_EQ(errorOf([&] { people.step(0, 0.01, kRobotFarAway, -1); }),
            "People::step: robot_radius_m must be >= 0, got -1");
}

TEST(PeopleParams, ReadFromYaml) {
  const YAML::Node doc = YAML::Load(R"(
people:
  leader_id: 1
  social_force: {social_factor: 2.1, obstacle_sigma_m: 0.5}
  people:
    - id: 1
      behaviour: path
      x_m: 0
      y_m: 0
      waypoints:
        - {x_m: 4, y_m: 0, speed_mps: 1.2, stop_s: 3}
        - {x_m: 4, y_m: 4}
      loop: true
    - {id: 2, behaviour: accompany_leader, offset_left_m: -1.0, shape: cylinder}
    - {id: 3, behaviour: block_robot, trigger_s: 5, distance_ahead_m: 1.2}
  replay:
    enabled: true
    path: crowds_zara01.txt
    file: {frame_period_s: 0.4, rotation_deg: 90}
    max_people: 20
)");
  const experiments::Origins origins("scene.yaml");
  PeopleParams p;
  experiments::readParams(doc["people"], "people", origins, p);
  ASSERT_EQ(p.people.size(), 3u);
  EXPECT_EQ(p.leader_id, 1);
  EXPECT_EQ(p.social_force.social_factor, 2.1);
  EXPECT_EQ(p.people[0].behaviour, PersonBehaviour::kPath);
  ASSERT_EQ(p.people[0].waypoints.size(), 2u);
  EXPECT_EQ(p.people[0].waypoints[0].stop_s, 3);
  EXPECT_TRUE(p.people[0].loop);
  EXPECT_EQ(p.people[1].behaviour, PersonBehaviour::kAccompanyLeader);
  EXPECT_EQ(p.people[1].shape, BodyShape::kCylinder);
  EXPECT_EQ(p.people[2].distance_ahead_m, 1.2);
  EXPECT_EQ(p.replay.file.rotation_deg, 90);
  EXPECT_EQ(p.replay.max_people, 20);

  const YAML::Node bad = YAML::Load("people:\n  - {id: 1, behaviour: social_forces}\n");
  PeopleParams b;
  EXPECT_EQ(errorOf([&] { experiments::readParams(bad, "people", origins, b); }),
            "scene.yaml: people.people[0].behaviour: expected one of "
            "social_force|path|stand|block_robot|cross_between|accompany_leader, got 'social_forces'; did you "
            "mean social_force?");
  const YAML::Node no_leader = YAML::Load("leader_id: 4\npeople:\n  - {id: 1}\n");
  EXPECT_EQ(errorOf([&] { experiments::readParams(no_leader, "people", origins, b); }),
            "scene.yaml: people.leader_id: expected -1 or the id of a person in people, got 4");
}

}  // namespace
}  // namespace leash::sim
