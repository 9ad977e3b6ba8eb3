// The paper's full closed loop (experiments/specs/paper_closed_loop.yaml): the tracker's estimate and
// state feed the follow set point and the RMP planner; a lost track sends the robot to the set point of
// the last known position, where it waits, and a searching tracker holds it still.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "csv_rows.h"
#include "leash/experiments/components.h"
#include "leash/experiments/kind.h"
#include "leash/experiments/scene_experiment.h"
#include "leash/experiments/spec.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/set_point.h"
#include "leash/sim/scene_simulator.h"
#include "leash/tracking/leader_tracker.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

std::string loopSpecFile(const std::string& name) { return std::string(LEASH_SOURCE_DIR) + "/experiments/specs/" + name; }

// The estimate the paper's tracker gives (fusion_tracker.cc): locked on a leader walking along +x at
// 0.7 m/s from 3 m ahead until 6 s, then lost at the last measured position (velocity zero) for its
// lost_hold_s (5 s), then searching without a position.
tracking::LeaderEstimate scriptedEstimate(TimeNs t_ns) {
  tracking::LeaderEstimate e;
  e.t_ns = t_ns;
  const double t = nsToSeconds(t_ns);
  if (t < 6.0) {
    e.state = tracking::TrackState::kLocked;
    e.has_position = true;
    e.p_OL = {3.0 + 0.7 * t, 0.0};
    e.v_OL = {0.7, 0.0};
  } else if (t < 11.0) {
    e.state = tracking::TrackState::kLost;
    e.has_position = true;
    e.p_OL = {3.0 + 0.7 * 6.0, 0.0};
  }
  return e;
}

// The RMP planner (as built for a follow run, on the simulated robot's sensors) and the paper's set point
// driven by that estimate, the base moving exactly as commanded at 50 Hz in an empty world.
TEST(PaperClosedLoop, ALostTrackSendsTheRmpFollowerToTheLastKnownPositionToWait) {
  const SceneExperimentParams scene = readSceneSpec(loopSpecFile("scenes/open_field.yaml"), "", {"scene.duration_s=1"});
  sim::SceneSimulator sim(scene.scene, 1);
  ComponentContext context;
  context.suite = sim.sensors();
  auto planner = registry<navigation::LocalPlanner>().make(ComponentChoice<navigation::LocalPlanner>("rmp"), context);
  navigation::FollowSetPointParams follow_params;
  follow_params.distance_m = 1.5;
  follow_params.angle_deg = 180.0;
  navigation::FollowSetPoint follow(follow_params);

  const TimeNs dt_ns = 20'000'000;
  Pose2 X_OR;
  VelocityCommand v_R;
  SensorFrame messages;
  Pose2 at_lock_end, at_hold_end;
  double speed_at_hold_end = -1.0, max_speed_searching = 0.0, max_x = 0.0;
  for (TimeNs t = 0; t <= secondsToNs(20.0); t += dt_ns) {
    messages.clear();
    messages.t_ns = t;
    messages.odometry.push_back({t, X_OR, v_R.vx_mps, v_R.vy_mps, v_R.yaw_rate_radps});
    const tracking::LeaderEstimate e = scriptedEstimate(t);
    const navigation::FollowGoal goal = follow.goal(e, X_OR);
    const double t_s = nsToSeconds(t);
    if (t_s >= 6.0 && t_s < 11.0) {
      // Lost: the goal is the set point of the last known position, 1.5 m behind it along the last heading.
      ASSERT_TRUE(goal.valid) << t_s;
      EXPECT_EQ(goal.state, tracking::TrackState::kLost);
      EXPECT_NEAR(goal.p_OG.x(), 3.0 + 0.7 * 6.0 - 1.5, 1e-9) << t_s;
      EXPECT_NEAR(goal.p_OG.y(), 0.0, 1e-9) << t_s;
    }
    if (t_s >= 11.0) {
      EXPECT_FALSE(goal.valid) << t_s;
    }
    v_R = planner->plan({t, X_OR, v_R, goal, e, messages});
    const double dt = nsToSeconds(dt_ns);
    X_OR.x += dt * (std::cos(X_OR.yaw) * v_R.vx_mps - std::sin(X_OR.yaw) * v_R.vy_mps);
    X_OR.y += dt * (std::sin(X_OR.yaw) * v_R.vx_mps + std::cos(X_OR.yaw) * v_R.vy_mps);
    X_OR.yaw += dt * v_R.yaw_rate_radps;
    const double speed = std::hypot(v_R.vx_mps, v_R.vy_mps);
    max_x = std::max(max_x, X_OR.x);
    if (std::abs(t_s - 6.0) < 1e-6) at_lock_end = X_OR;
    if (std::abs(t_s - 10.98) < 1e-6) {
      at_hold_end = X_OR;
      speed_at_hold_end = speed;
    }
    if (t_s >= 11.0) max_speed_searching = std::max(max_speed_searching, speed);
  }
  // It followed while locked (at the leader's 0.7 m/s), then walked on to the last known position's set
  // point, slowing down, and never past it towards the last position itself.
  EXPECT_GT(at_lock_end.x, 3.5);
  EXPECT_NEAR(at_hold_end.x, 5.7, 0.25);
  EXPECT_NEAR(at_hold_end.y, 0.0, 0.05);
  EXPECT_GE(speed_at_hold_end, 0.0);
  EXPECT_LT(speed_at_hold_end, 0.1);
  EXPECT_LT(max_x, 5.75);
  // Searching (no position): the command is zero and the robot stays where it waited.
  EXPECT_EQ(max_speed_searching, 0.0);
  EXPECT_NEAR(X_OR.x, at_hold_end.x, 0.01);
  EXPECT_NEAR(X_OR.y, at_hold_end.y, 0.01);
}

using test_support::csvRows;

// The spec's `paper` variant (the paper's tracker and the RMP planner) between the chairs, the first 20 s
// (the leader has passed the chairs and stopped 6 m on), seed 1: the tracker locks the leader and stays on
// it, the goal is the set point of its estimate, the robot passes the chairs (x 4.8-5.2 m) without touching
// anything, and people.csv logs every person with the leader flagged. (A `...Long`
// suite: a closed-loop run with mapping, about 2.5 s of CPU in Release, left out of the sanitizer step,
// scripts/test.sh.)
TEST(PaperClosedLoopLong, ThePaperTrackerAndRmpFollowBetweenTheChairs) {
  const fs::path dir = fs::temp_directory_path() / ("leash_closed_loop_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Spec spec = loadSpec(loopSpecFile("paper_closed_loop.yaml"), {"scene.duration_s=20"});
  RunRequest req;
  for (const ResolvedCase& c : resolveCases(spec)) {
    if (c.case_name != "between_chairs" || c.variant != "paper") continue;
    req.experiment = spec.experiment;
    req.case_name = c.case_name;
    req.variant = c.variant;
    req.seed = 1;
    req.body = c.body;
    req.origins = c.origins;
  }
  ASSERT_EQ(req.variant, "paper");
  req.run_dir = dir.string();
  const MetricValues m = KindRegistry::builtin().get(spec.kind, "test").run(req);
  EXPECT_GE(m.at("leader_id_accuracy"), 0.95);
  EXPECT_EQ(m.at("wrong_lock_events"), 0.0);
  EXPECT_EQ(m.at("collisions_static"), 0.0);
  EXPECT_EQ(m.at("collisions_people"), 0.0);
  EXPECT_GT(m.at("min_clearance_static_m"), 0.0);

  // estimates.csv: the goal of every planner row with a locked estimate is 1.5 m from that estimate.
  const auto est = csvRows(dir / "estimates.csv");
  ASSERT_GT(est.size(), 100u);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < est[0].size(); ++i)
      if (est[0][i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t state = column("state"), ex = column("est_x_m"), ey = column("est_y_m"),
                    gv = column("goal_valid"), gx = column("goal_x_m"), gy = column("goal_y_m");
  int locked_goals = 0;
  for (std::size_t r = 1; r < est.size(); ++r) {
    if (est[r][state] != "locked" || est[r][gv] != "1") continue;
    ++locked_goals;
    const double d = std::hypot(std::stod(est[r][gx]) - std::stod(est[r][ex]), std::stod(est[r][gy]) - std::stod(est[r][ey]));
    EXPECT_NEAR(d, 1.5, 1e-3) << r;
  }
  EXPECT_GT(locked_goals, 500);  // 50 Hz rows over most of the 20 s

  const auto path = csvRows(dir / "trajectories.csv");
  ASSERT_GT(path.size(), 100u);
  ASSERT_EQ(path[0][1], "robot_x_m");
  EXPECT_GT(std::stod(path.back()[1]), 5.8);  // past the chairs' far legs

  const auto people = csvRows(dir / "people.csv");
  ASSERT_GT(people.size(), 100u);
  EXPECT_EQ(people[0], (std::vector<std::string>{"t_s", "id", "x_m", "y_m", "radius_m", "leader"}));
  std::set<std::string> leaders;
  for (std::size_t r = 1; r < people.size(); ++r)
    if (people[r][5] == "1") leaders.insert(people[r][1]);
  EXPECT_EQ(leaders, (std::set<std::string>{"1"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace leash::experiments
