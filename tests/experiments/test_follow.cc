// The follow kind and the pipeline's contracts: a run of the beacon-only follower is scored, a planner
// registered from this file alone runs from a spec by name, no non-oracle component reads the truth
// fields of a frame, and the per-type errors of a follow spec.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "csv_rows.h"
#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/experiments/components.h"
#include "leash/experiments/kind.h"
#include "leash/experiments/observers.h"
#include "leash/experiments/scene_experiment.h"
#include "leash/experiments/spec.h"
#include "leash/navigation/local_planner.h"
#include "leash/pipeline/pipeline.h"
#include "leash/recorded/ros1_import.h"
#include "leash/sim/scene_simulator.h"
#include "leash/tracking/leader_tracker.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("leash_follow_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string specFile(const std::string& name) { return std::string(LEASH_SOURCE_DIR) + "/experiments/specs/" + name; }

// The 1-based line of `file` that starts with `prefix` ("" if none), so a message's file:line follows the
// spec as it grows.
std::string lineStartingWith(const std::string& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.rfind(prefix, 0) == 0) return std::to_string(n);
  return "";
}

/// The request of case `case_name`, variant `variant` of `spec` with `sets`, first seed; its kind in `kind`.
RunRequest requestFor(const std::string& spec_path, const std::string& case_name, const std::string& variant,
                      const std::vector<std::string>& sets, std::string* kind) {
  const Spec spec = loadSpec(spec_path, sets);
  *kind = spec.kind;
  for (const ResolvedCase& c : resolveCases(spec)) {
    if (c.case_name != case_name || c.variant != variant) continue;
    RunRequest req;
    req.experiment = spec.experiment;
    req.case_name = c.case_name;
    req.variant = c.variant;
    req.seed = spec.seeds.start;
    req.body = c.body;
    req.origins = c.origins;
    return req;
  }
  throw std::invalid_argument("no case " + case_name + "/" + variant + " in " + spec_path);
}

/// Runs case `case_name`, variant `variant` of `spec` with `sets`, first seed, in this process.
MetricValues runCase(const std::string& spec_path, const std::string& case_name, const std::string& variant,
                     const std::vector<std::string>& sets, const fs::path& dir, std::vector<std::string>* warnings = nullptr) {
  std::string kind;
  RunRequest req = requestFor(spec_path, case_name, variant, sets, &kind);
  req.run_dir = dir.string();
  req.warnings = warnings;
  return KindRegistry::builtin().get(kind, "test").run(req);
}

TEST(FollowKindLong, TheBeaconOnlyFollowerIsScored) {
  const fs::path dir = tempDir("beacon");
  const MetricValues m = runCase(specFile("follow_beacon.yaml"), "open_field", "beacon_only", {"scene.duration_s=20"}, dir);
  for (const char* name : {"follow_distance_error_mean_m", "follow_bearing_error_mean_deg", "leader_out_of_range_time_s",
                           "success", "collisions_static", "collisions_people", "min_clearance_people_m",
                           "aoa_in_gate_rate", "aoa_abs_error_median_deg", "aoa_abs_error_p95_deg",
                           "runtime_pipeline_cores", "realtime_factor", "runtime_tracker_p50_ms", "runtime_planner_p95_ms",
                           "runtime_follow_max_ms", "runtime_depth_p50_ms", "path_length_m", "intimate_time_s",
                           "stuck_time_s", "jerk_rms"})
    EXPECT_EQ(m.count(name), 1u) << name;
  EXPECT_LT(m.at("follow_distance_error_mean_m"), 1.0);
  EXPECT_GT(m.at("aoa_in_gate_rate"), 0.9);
  for (const char* log : {"trajectories.csv", "estimates.csv", "aoa_bearings.csv"}) EXPECT_TRUE(fs::exists(dir / log)) << log;
  // The last column lists the cycle's other candidates (plain MUSIC's further peaks), ';'-separated.
  std::ifstream bearings(dir / "aoa_bearings.csv");
  std::string header, first;
  std::getline(bearings, header);
  std::getline(bearings, first);
  EXPECT_EQ(header, "t_s,valid,raw_deg,used_deg,true_deg,error_deg,more_deg");
  ASSERT_EQ(std::count(first.begin(), first.end(), ','), 6) << first;
  const std::string more = first.substr(first.rfind(',') + 1);
  ASSERT_FALSE(more.empty()) << first;
  std::size_t at = 0;
  for (int k = 0; k < 8 && at <= more.size(); ++k) {
    std::size_t end = more.find(';', at);
    if (end == std::string::npos) end = more.size();
    const double deg = std::stod(more.substr(at, end - at));
    EXPECT_TRUE(deg >= -180.0 && deg <= 180.0) << first;
    at = end + 1;
  }
}

// The estimate in O mapped into W for the tracking metrics: the position through X_WO, the velocity and
// the covariance rotated by its yaw, so the NEES is the same in either frame.
TEST(TrackingObserver, TheEstimateInTheWorldFrame) {
  tracking::LeaderEstimate e;
  e.state = tracking::TrackState::kLocked;
  e.has_position = true;
  e.p_OL = {1.0, 0.0};
  e.v_OL = {0.5, 0.0};
  e.P = Eigen::Vector4d(4.0, 1.0, 0.25, 0.01).asDiagonal();
  const Pose2 X_WO{10.0, 20.0, M_PI / 2};  // O turned 90 deg: x_O = y_W
  const metrics::TrackerUpdate u = trackerUpdateInW(e, X_WO);
  EXPECT_TRUE(u.locked);
  EXPECT_NEAR(u.p_W.x(), 10.0, 1e-12);
  EXPECT_NEAR(u.p_W.y(), 21.0, 1e-12);
  EXPECT_NEAR(u.v_W.x(), 0.0, 1e-12);
  EXPECT_NEAR(u.v_W.y(), 0.5, 1e-12);
  EXPECT_NEAR(u.P_W(0, 0), 1.0, 1e-12);  // the variances swap axes
  EXPECT_NEAR(u.P_W(1, 1), 4.0, 1e-12);
  EXPECT_NEAR(u.P_W(2, 2), 0.01, 1e-12);
  EXPECT_NEAR(u.P_W(3, 3), 0.25, 1e-12);
  e.state = tracking::TrackState::kLost;
  e.has_position = false;
  EXPECT_FALSE(trackerUpdateInW(e, X_WO).locked);
  EXPECT_TRUE(trackerUpdateInW(e, X_WO).P_W.isZero());
}

using test_support::csvRows;

// A tracking spec: the oracle follower moves the robot on the truth alone, so the robot's path is the same
// whichever tracker runs; the tracking metrics are reported, perfect for the true leader, and
// estimates.csv names the person each update is on.
TEST(FollowKindLong, TrackersSeeTheSameRobotMotionAndAreScoredOnIdentity) {
  const std::vector<std::string> sets{"scene.duration_s=12"};
  const fs::path oracle_dir = tempDir("tracking_oracle"), beacon_dir = tempDir("tracking_beacon");
  const MetricValues oracle = runCase(specFile("tracking_occlusion.yaml"), "walk_beside", "oracle_leader", sets, oracle_dir);
  const MetricValues beacon = runCase(specFile("tracking_occlusion.yaml"), "walk_beside", "beacon_only", sets, beacon_dir);
  for (const char* name : {"leader_id_accuracy", "wrong_lock_events", "wrong_lock_time_s", "leader_pos_rmse_m",
                           "track_loss_rate", "time_to_lock_s", "runtime_tracker_p50_ms", "runtime_tracker_p95_ms"}) {
    EXPECT_EQ(oracle.count(name), 1u) << name;
    EXPECT_EQ(beacon.count(name), 1u) << name;
  }
  EXPECT_EQ(oracle.at("leader_id_accuracy"), 1.0);
  EXPECT_EQ(oracle.at("wrong_lock_events"), 0.0);
  EXPECT_EQ(oracle.count("nees_mean"), 0u);  // the oracle reports no covariance
  EXPECT_LT(oracle.at("leader_pos_rmse_m"), beacon.at("leader_pos_rmse_m"));
  const auto a = csvRows(oracle_dir / "trajectories.csv"), b = csvRows(beacon_dir / "trajectories.csv");
  ASSERT_GT(a.size(), 50u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t c = 0; c < 4; ++c) ASSERT_EQ(a[i][c], b[i][c]) << "row " << i << " column " << a[0][c];
  EXPECT_GT(std::stod(a.back()[1]) - std::stod(a[1][1]), 1.0);  // the robot moved
  const auto e = csvRows(oracle_dir / "estimates.csv");
  ASSERT_EQ(e[0].size(), 19u);
  EXPECT_EQ(e[0][15], "tracker_ran");
  EXPECT_EQ(e[0][17], "on_id");
  int updates = 0;
  for (std::size_t i = 1; i < e.size(); ++i) {
    if (e[i][15] != "1") continue;
    ++updates;
    EXPECT_EQ(e[i][17], e[i][16]) << "row " << i;  // on the leader
  }
  EXPECT_EQ(updates, 120);  // 10 Hz for 12 s
}

// The paper's planner and its flat-map ablation are registered with their own Params and build on the
// simulated robot's sensors.
TEST(FollowKind, TheRmpPlannersAreRegisteredAndBuild) {
  auto& planners = registry<navigation::LocalPlanner>();
  const SceneExperimentParams p = readSceneSpec(specFile("scenes/open_field.yaml"), "", {"scene.duration_s=1"});
  sim::SceneSimulator sim(p.scene, 1);
  ComponentContext context;
  context.suite = sim.sensors();
  for (const char* name : {"rmp", "rmp_flat"}) {
    ASSERT_TRUE(planners.has(name)) << name;
    EXPECT_FALSE(planners.readsTruth(name)) << name;
    EXPECT_NE(planners.make(ComponentChoice<navigation::LocalPlanner>(name), context), nullptr) << name;
    bool map_documented = false, perception_documented = false;
    for (const FieldDoc& f : planners.fields("pipeline.planner", "beacon_only", "the planner")) {
      map_documented |= f.path == std::string("pipeline.planner.") + name + ".map.resolution_m";
      perception_documented |= f.path == std::string("pipeline.planner.") + name + ".perception.leader_radius_m";
    }
    EXPECT_TRUE(map_documented && perception_documented) << name;
  }
}

// The OMPL baseline is registered with its own Params (the planner's, the map's and the perception's, as
// rmp's) and builds on the simulated robot's sensors without reading truth.
TEST(FollowKind, TheOmplPlannerIsRegisteredAndBuilds) {
  auto& planners = registry<navigation::LocalPlanner>();
  const SceneExperimentParams p = readSceneSpec(specFile("scenes/open_field.yaml"), "", {"scene.duration_s=1"});
  sim::SceneSimulator sim(p.scene, 1);
  ComponentContext context;
  context.suite = sim.sensors();
  ASSERT_TRUE(planners.has("ompl"));
  EXPECT_FALSE(planners.readsTruth("ompl"));
  EXPECT_NE(planners.make(ComponentChoice<navigation::LocalPlanner>("ompl"), context), nullptr);
  int documented = 0;
  for (const FieldDoc& f : planners.fields("pipeline.planner", "beacon_only", "the planner"))
    for (const char* field : {"max_iterations", "time_budget_s", "replan_period_s", "algorithm", "map.resolution_m",
                              "perception.leader_radius_m"})
      documented += f.path == std::string("pipeline.planner.ompl.") + field ? 1 : 0;
  EXPECT_EQ(documented, 6);
}

// In the obstacle course, where the leader turns around a chair so that the straight line to the follow
// point cuts it, the RMP planner on its own map (no truth) passes without touching the chair or anyone;
// the no-avoidance follower walks into the chair. (A `...Long` suite: three whole 30 s closed-loop runs,
// left out of the sanitizer step, see scripts/test.sh.)
TEST(FollowKindLong, TheRmpPlannerAvoidsTheChairTheBeaconOnlyFollowerHits) {
  const fs::path rmp_dir = tempDir("rmp_chair");
  const MetricValues rmp = runCase(specFile("nav_obstacle_course.yaml"), "around_chair", "rmp", {}, rmp_dir);
  EXPECT_EQ(rmp.at("collisions_static"), 0.0);
  EXPECT_EQ(rmp.at("collisions_people"), 0.0);
  EXPECT_EQ(rmp.at("success"), 1.0);
  const MetricValues flat =
      runCase(specFile("nav_obstacle_course.yaml"), "around_chair", "rmp_flat", {}, tempDir("rmp_flat_chair"));
  EXPECT_EQ(flat.at("collisions_static"), 0.0);
  // Both saw the chairs in their maps; the multi-resolution query hands the planner fewer cells.
  EXPECT_GT(rmp.at("obstacle_cells_mean"), 0.0);
  EXPECT_GT(flat.at("obstacle_cells_mean"), rmp.at("obstacle_cells_mean"));
  const fs::path beacon_dir = tempDir("beacon_chair");
  const MetricValues beacon = runCase(specFile("nav_obstacle_course.yaml"), "around_chair", "beacon_only", {}, beacon_dir);
  EXPECT_GT(beacon.at("collisions_static"), 0.0);
  EXPECT_EQ(beacon.count("obstacle_cells_mean"), 0u);  // no map, no cells
  // Mapping and planning cost the RMP planner far more than the follower's turn-and-hold, and they are
  // part of the whole pipeline's time.
  EXPECT_GT(rmp.at("runtime_navigation_cores"), 5.0 * beacon.at("runtime_navigation_cores"));
  EXPECT_LE(rmp.at("runtime_navigation_cores"), rmp.at("runtime_pipeline_cores"));
  // The planner log: a row per planner call (50 Hz over the 30 s), the cells once a second (30
  // snapshots); the follower
  // keeps no trace, so its files hold only their headers.
  const auto lines = [](const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) ++n;
    return n;
  };
  EXPECT_EQ(lines(rmp_dir / "planner_log.csv"), 1 + 1500);
  std::ifstream cells(rmp_dir / "planner_cells.csv");
  std::string line;
  std::getline(cells, line);
  EXPECT_EQ(line, "t_s,x_m,y_m,z_m,size_m");
  std::set<std::string> snapshots;
  while (std::getline(cells, line)) snapshots.insert(line.substr(0, line.find(',')));
  EXPECT_EQ(snapshots.size(), 29u);  // the first snapshot (t = 0, no image mapped yet) holds no cell
  // The people boxes: one row per box of each call (the log's people_boxes), each named by its source;
  // the leader's boxes are marked.
  // The guard is off in the spec: it holds no condition and changes nothing.
  const std::vector<std::vector<std::string>> log = test_support::csvRows(rmp_dir / "planner_log.csv");
  ASSERT_FALSE(log.empty());
  const auto column = [&log](const std::string& name) {
    const auto it = std::find(log[0].begin(), log[0].end(), name);
    EXPECT_NE(it, log[0].end()) << name;
    return static_cast<std::size_t>(it - log[0].begin());
  };
  const std::size_t boxes_col = column("people_boxes"), guard_col = column("guard_conditions"),
                    guard_dvx_col = column("guard_dvx_mps");
  EXPECT_EQ(log[0].size(), 22u);
  long boxes = 0;
  for (std::size_t i = 1; i < log.size(); ++i) {
    ASSERT_EQ(log[i].size(), log[0].size()) << "row " << i;
    boxes += std::stol(log[i][boxes_col]);
    EXPECT_EQ(log[i][guard_col], "0") << "row " << i;
    EXPECT_EQ(std::stod(log[i][guard_dvx_col]), 0.0) << "row " << i;
  }
  const std::vector<std::vector<std::string>> people = test_support::csvRows(rmp_dir / "planner_people.csv");
  ASSERT_FALSE(people.empty());
  EXPECT_EQ(people[0], (std::vector<std::string>{"t_s", "x_m", "y_m", "half_x_m", "half_y_m", "capture_t_s", "source",
                                                 "leader", "vx_mps", "vy_mps"}));
  const long rows = static_cast<long>(people.size()) - 1;
  long leader_rows = 0;
  for (std::size_t i = 1; i < people.size(); ++i) {
    ASSERT_EQ(people[i].size(), 10u) << "row " << i;
    EXPECT_TRUE(people[i][6] == "camera" || people[i][6] == "lidar") << "row " << i;
    leader_rows += people[i][7] == "1" ? 1 : 0;
  }
  EXPECT_GT(boxes, 0);
  EXPECT_EQ(rows, boxes);
  EXPECT_GT(leader_rows, 0);
  EXPECT_EQ(lines(beacon_dir / "planner_log.csv"), 1);
  EXPECT_EQ(lines(beacon_dir / "planner_cells.csv"), 1);
  EXPECT_EQ(lines(beacon_dir / "planner_people.csv"), 1);
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A follow run recorded with `leash record` and replayed through the same pipeline gives the same
// estimates, goals and commands in the same frames, row for row, and the same scores: the episode holds
// the base's limits (the planner's clamp) and X_WO (the estimate in W), here with a robot that does not
// start at the world's origin.
TEST(FollowKind, ARecordedRunReplaysToTheSameEstimatesCommandsAndScores) {
  const std::vector<std::string> sets{"scene.duration_s=8", "scene.robot.x_m=-1.0", "scene.robot.y_m=-0.5",
                                      "scene.robot.yaw_deg=10"};
  const fs::path live = tempDir("live"), replay = tempDir("replay"), episodes = tempDir("episodes");
  const MetricValues a = runCase(specFile("follow_beacon.yaml"), "open_field", "beacon_only", sets, live);
  std::string kind;
  KindRegistry::builtin()
      .get("follow", "test")
      .record(requestFor(specFile("follow_beacon.yaml"), "open_field", "beacon_only", sets, &kind), episodes.string());
  std::vector<std::string> replay_sets = sets;
  replay_sets.push_back("source.type=recorded");
  replay_sets.push_back("source.path=" + (episodes / "open_field").string());
  std::vector<std::string> warnings;
  const MetricValues b = runCase(specFile("follow_beacon.yaml"), "open_field", "beacon_only", replay_sets, replay, &warnings);
  const std::string estimates = readText(live / "estimates.csv");
  EXPECT_GT(std::count(estimates.begin(), estimates.end(), '\n'), 300);
  EXPECT_EQ(estimates, readText(replay / "estimates.csv"));
  EXPECT_EQ(readText(live / "aoa_bearings.csv"), readText(replay / "aoa_bearings.csv"));
  for (const auto& [name, value] : a) {
    if (name.rfind("runtime_", 0) == 0 || name == "realtime_factor") continue;
    ASSERT_EQ(b.count(name), 1u) << name;
    EXPECT_EQ(value, b.at(name)) << name;
  }
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "open loop on a recording: the pipeline's commands were not applied");
}

/// A planner that only turns, registered from this file alone: one struct of params, one class, one line.
struct SpinParams {
  double yaw_rate_radps = 0.5;
  template <class V>
  void visit(V& v) {
    v.field("yaw_rate_radps", yaw_rate_radps, "the yaw rate it commands [rad/s]", params::inRange(-1, 1));
  }
  void validate() const { params::checkFields(*this); }
};
class SpinPlanner final : public navigation::LocalPlanner {
 public:
  explicit SpinPlanner(const SpinParams& p) : p_(p) {}
  VelocityCommand plan(const navigation::PlannerInput&) override { return {0.0, 0.0, p_.yaw_rate_radps}; }

 private:
  SpinParams p_;
};
const bool kSpinRegistered = [] {
  registry<navigation::LocalPlanner>().add<SpinParams>(
      "test_spin", "turns in place (registered by a test)",
      [](const SpinParams& p, const ComponentContext&) { return std::make_unique<SpinPlanner>(p); });
  return true;
}();

TEST(FollowKind, APlannerRegisteredFromATestFileRunsFromASpecByName) {
  ASSERT_TRUE(kSpinRegistered);
  const fs::path dir = tempDir("spin");
  const MetricValues m =
      runCase(specFile("follow_beacon.yaml"), "open_field", "beacon_only",
              {"scene.duration_s=6", "pipeline.planner.type=test_spin", "pipeline.planner.test_spin.yaw_rate_radps=0.4"},
              dir);
  EXPECT_EQ(m.at("path_length_m"), 0.0);  // it never drove
  // The last pose: the base turned at 0.4 rad/s (after its lag) for most of the 6 s.
  std::ifstream in(dir / "trajectories.csv");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  const double yaw = std::stod(last.substr(last.find(',', last.find(',', last.find(',') + 1) + 1) + 1));
  EXPECT_NEAR(std::remainder(yaw - 0.4 * 5.8, 2 * M_PI), 0.0, 0.15) << last;
}

/// A tracker that takes the nearest LiDAR return for the leader, registered from this file: it needs
/// no AoA, so it runs on an imported laser bag.
struct NearestReturnParams {
  double min_range_m = 0.1;
  template <class V>
  void visit(V& v) {
    v.field("min_range_m", min_range_m, "returns nearer than this are ignored [m]", params::inRange(0, 10));
  }
  void validate() const { params::checkFields(*this); }
};
class NearestReturnTracker final : public tracking::LeaderTracker {
 public:
  explicit NearestReturnTracker(const NearestReturnParams& p) : p_(p) {}
  tracking::LeaderEstimate update(const SensorFrame& messages) override {
    e_.t_ns = messages.t_ns;
    for (const LidarScan& scan : messages.lidar) {
      double best = std::numeric_limits<double>::infinity();
      for (const LidarPoint& pt : scan.points)
        if (pt.valid && pt.range_m >= p_.min_range_m && pt.range_m < best) {
          best = pt.range_m;
          e_.p_OL = {pt.x, pt.y};
          e_.has_position = true;
          e_.state = tracking::TrackState::kLocked;
        }
    }
    return e_;
  }

 private:
  NearestReturnParams p_;
  tracking::LeaderEstimate e_;
};
const bool kNearestRegistered = [] {
  registry<tracking::LeaderTracker>().add<NearestReturnParams>(
      "test_nearest_return", "the nearest LiDAR return (registered by a test)",
      [](const NearestReturnParams& p, const ComponentContext&) { return std::make_unique<NearestReturnTracker>(p); });
  return true;
}();

// A real laser bag imported with `leash import-ros1` (no ground truth, no AoA) goes through the same
// loop open loop: the pipeline runs on every step, only the tracker's own tracks and runtime metrics are
// reported, and the run says why.
TEST(FollowKind, AnImportedBagWithoutTruthReplaysWithItsOwnTracksAndRuntimesOnly) {
  ASSERT_TRUE(kNearestRegistered && kSpinRegistered);
  const std::string bag =
      std::string(LEASH_SHARED_DIR) + "/datasets/ros1_laser_people/demo_stationary_simple_environment.bag";
  if (!fs::exists(bag)) GTEST_SKIP() << bag << " absent (fresh clone): real bag not tested";
  const fs::path episode = tempDir("bag_episode"), dir = tempDir("bag_replay");
  recorded::Ros1ImportOptions options;
  options.step_ns = 20'000'000;
  recorded::importRos1Bag(bag, options, episode.string());
  std::vector<std::string> warnings;
  const MetricValues m =
      runCase(specFile("follow_beacon.yaml"), "open_field", "beacon_only",
              {"source.type=recorded", "source.path=" + episode.string(), "pipeline.tracker.type=test_nearest_return",
               "pipeline.planner.type=test_spin"},
              dir, &warnings);
  const std::vector<std::string> own_tracks = metrics::TrackSegments::names();
  for (const auto& [name, value] : m)
    EXPECT_TRUE(name.rfind("runtime_", 0) == 0 || name == "realtime_factor" ||
                std::find(own_tracks.begin(), own_tracks.end(), name) != own_tracks.end())
        << name << " needs truth";
  EXPECT_EQ(m.count("track_count"), 1u);
  EXPECT_GT(m.at("locked_time_rate"), 0.9);  // the nearest return is always there
  EXPECT_EQ(m.count("runtime_tracker_p50_ms"), 1u);
  EXPECT_EQ(m.count("runtime_planner_max_ms"), 1u);
  EXPECT_GT(m.at("runtime_pipeline_cores"), 0.0);
  EXPECT_EQ(warnings, (std::vector<std::string>{"the episode has no ground truth: only the tracker's own tracks "
                                                "(track_count, ...) and runtime metrics are reported",
                                                "open loop on a recording: the pipeline's commands were not applied"}));
  // One estimate row per tracker update at 10 Hz over the bag's ~126 s, the truth columns empty.
  std::ifstream in(dir / "estimates.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0, located = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.find(",locked,1,") != std::string::npos) ++located;
    EXPECT_NE(line.find(",,,"), std::string::npos) << line;  // no truth
  }
  EXPECT_GT(rows, 1200);
  EXPECT_GT(located, 1200);
}

/// Frames of a short simulation of the open field, each also with its truth-only fields scrambled.
struct RecordedFrames {
  SensorSuite suite;
  std::vector<SensorFrame> frames, scrambled;
};

const RecordedFrames& recordedFrames() {
  static const RecordedFrames recorded = [] {
    RecordedFrames r;
    const SceneExperimentParams p =
        readSceneSpec(specFile("scenes/open_field.yaml"), "", {"scene.duration_s=4"});
    sim::SceneSimulator sim(p.scene, 3);
    r.suite = sim.sensors();
    Rng rng(7, "scramble");
    SensorFrame frame;
    GroundTruth truth;
    const VelocityCommand forward{0.4, 0.0, 0.1};
    while (!sim.done()) {
      sim.step(forward, frame, &truth);
      r.frames.push_back(frame);
      SensorFrame s = frame;
      for (auto& scan : s.lidar)
        for (auto& pt : scan.points) pt.hit_id = static_cast<std::int32_t>(rng.uniformInt(-5, 5000));
      for (auto& image : s.detections)
        for (auto& d : image.detections) d.truth_id = static_cast<int>(rng.uniformInt(-5, 5000));
      r.scrambled.push_back(std::move(s));
    }
    return r;
  }();
  return recorded;
}

bool sameEstimate(const tracking::LeaderEstimate& a, const tracking::LeaderEstimate& b) {
  return a.t_ns == b.t_ns && a.state == b.state && a.has_position == b.has_position && a.p_OL == b.p_OL &&
         a.v_OL == b.v_OL && a.P == b.P;
}

// Every non-oracle tracker and planner gives the same output on frames whose truth-only fields were
// scrambled (not scrubbed: this checks the components themselves, the pipeline scrubs on top).
TEST(TruthScrub, NoNonOracleComponentReadsTruthFields) {
  const RecordedFrames& rec = recordedFrames();
  ASSERT_GT(rec.frames.size(), 100u);
  ComponentContext context;
  context.suite = rec.suite;
  context.seed = 5;
  int checked = 0;
  std::vector<std::string> checked_planners;
  auto& trackers = registry<tracking::LeaderTracker>();
  for (const std::string& name : trackers.names()) {
    if (trackers.readsTruth(name)) continue;
    auto a = trackers.make(ComponentChoice<tracking::LeaderTracker>(name), context);
    auto b = trackers.make(ComponentChoice<tracking::LeaderTracker>(name), context);
    SensorFrame in_a, in_b;
    for (std::size_t k = 0; k < rec.frames.size(); ++k) {
      pipeline::appendScrubbed(rec.frames[k], in_a);
      in_b.odometry.insert(in_b.odometry.end(), rec.scrambled[k].odometry.begin(), rec.scrambled[k].odometry.end());
      in_b.lidar.insert(in_b.lidar.end(), rec.scrambled[k].lidar.begin(), rec.scrambled[k].lidar.end());
      in_b.detections.insert(in_b.detections.end(), rec.scrambled[k].detections.begin(), rec.scrambled[k].detections.end());
      in_b.depth.insert(in_b.depth.end(), rec.scrambled[k].depth.begin(), rec.scrambled[k].depth.end());
      in_b.aoa.insert(in_b.aoa.end(), rec.scrambled[k].aoa.begin(), rec.scrambled[k].aoa.end());
      if (k % 20 != 19) continue;
      in_a.t_ns = in_b.t_ns = rec.frames[k].t_ns;
      ASSERT_TRUE(sameEstimate(a->update(in_a), b->update(in_b))) << name << " at step " << k;
      in_a.clear();
      in_b.clear();
    }
    ++checked;
  }
  auto& planners = registry<navigation::LocalPlanner>();
  tracking::LeaderEstimate leader;
  leader.has_position = true;
  leader.state = tracking::TrackState::kLocked;
  leader.p_OL = {3.0, 0.5};
  navigation::FollowGoal goal;
  goal.valid = true;
  goal.p_OL = leader.p_OL;
  goal.p_OG = {1.5, 0.5};
  goal.distance_m = 1.5;
  for (const std::string& name : planners.names()) {
    if (planners.readsTruth(name)) continue;
    auto a = planners.make(ComponentChoice<navigation::LocalPlanner>(name), context);
    auto b = planners.make(ComponentChoice<navigation::LocalPlanner>(name), context);
    bool moved = false;
    for (std::size_t k = 0; k < rec.frames.size(); k += 4) {
      const navigation::PlannerInput ia{rec.frames[k].t_ns, Pose2{}, VelocityCommand{}, goal, leader, rec.frames[k]};
      const navigation::PlannerInput ib{rec.frames[k].t_ns, Pose2{}, VelocityCommand{}, goal, leader, rec.scrambled[k]};
      const VelocityCommand ca = a->plan(ia), cb = b->plan(ib);
      ASSERT_TRUE(ca.vx_mps == cb.vx_mps && ca.vy_mps == cb.vy_mps && ca.yaw_rate_radps == cb.yaw_rate_radps)
          << name << " at step " << k;
      moved |= ca.vx_mps != 0.0 || ca.yaw_rate_radps != 0.0;
    }
    EXPECT_TRUE(moved) << name << " never commanded a motion: nothing was compared";
    checked_planners.push_back(name);
    ++checked;
  }
  EXPECT_GE(checked, 2);  // beacon_only tracker and planner at least
  for (const char* name : {"beacon_only", "rmp", "rmp_flat"})
    EXPECT_NE(std::find(checked_planners.begin(), checked_planners.end(), name), checked_planners.end()) << name;
}

// The pipeline scrubs what it hands on, whatever the source delivered.
TEST(TruthScrub, ThePipelineHandsOnScrubbedMessages) {
  const RecordedFrames& rec = recordedFrames();
  SensorFrame inbox;
  for (const auto& f : rec.scrambled) pipeline::appendScrubbed(f, inbox);
  std::size_t points = 0, boxes = 0;
  for (const auto& scan : inbox.lidar)
    for (const auto& pt : scan.points) {
      EXPECT_EQ(pt.hit_id, -1);
      ++points;
    }
  for (const auto& image : inbox.detections)
    for (const auto& d : image.detections) {
      EXPECT_EQ(d.truth_id, -1);
      ++boxes;
    }
  EXPECT_GT(points, 0u);
  EXPECT_GT(boxes, 0u);
}

std::string validateError(const std::vector<std::string>& sets) {
  try {
    const Spec spec = loadSpec(specFile("follow_beacon.yaml"), sets);
    for (const ResolvedCase& c : resolveCases(spec)) KindRegistry::builtin().get("follow", "test").validate(c.body, c.origins);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FollowSpec, PerTypeErrorsNameTheField) {
  EXPECT_EQ(validateError({"pipeline.planner.type=beacon"}),
            "--set pipeline.planner.type: unknown planner 'beacon'; did you mean beacon_only? (known: beacon_only, "
            "ompl, oracle_follower, oracle_path, rmp, rmp_flat, test_spin)");
  EXPECT_EQ(validateError({"pipeline.planner.oracle_path.speed_mps=1"}),
            "--set pipeline.planner.oracle_path: a section for planner type oracle_path, but pipeline.planner.type is "
            "beacon_only (remove it, or set pipeline.planner.type: oracle_path)");
  EXPECT_EQ(validateError({"pipeline.tracker.beacon_only.median_windw=3"}),
            "--set pipeline.tracker.beacon_only.median_windw: unknown field; did you mean "
            "pipeline.tracker.beacon_only.median_window?");
  EXPECT_EQ(validateError({"pipeline.rates.tracker_hz=0"}),
            "--set pipeline.rates.tracker_hz: expected a number in (0, 2000], got 0");
  EXPECT_EQ(validateError({"scene.aoa.enabled=false"}),
            specFile("follow_beacon.yaml") + ":" + lineStartingWith(specFile("follow_beacon.yaml"), "pipeline:") +
                ": pipeline.tracker: the beacon-only tracker needs an AoA sensor, and the robot has none");
}

}  // namespace
}  // namespace leash::experiments
