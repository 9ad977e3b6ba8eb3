#pragma once
/// @file follow_experiment.h
/// The `follow` experiment kind: the leader-following pipeline (tracker -> follow set-point -> local
/// planner, pipeline/pipeline.h) in closed loop with the simulated scene, or open loop on a recorded
/// episode, scored from the ground truth (metrics/follow_metrics.h, metrics/scene_metrics.h).
///
/// Sections: `scene_file` / `scene` (as the scene kind: the base scene's `scene:` under this spec's
/// overrides), `pipeline` (the components, each chosen by name with its own section, and their rates),
/// `source` (the simulator, a recorded episode folder or a ROS1 bag: then commands are ignored and only
/// the metrics its truth allows are computed; without truth, the tracker's own tracks), `scoring` (thresholds of the metrics), `output` (logs).
/// `leash record` writes the closed-loop run as an episode (datasets/recorded/EPISODE_FORMAT.md) that
/// replays frame for frame.

#include <string>

#include "leash/core/component_choice.h"
#include "leash/core/params.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/set_point.h"
#include "leash/pipeline/pipeline.h"
#include "leash/recorded/ros1_import.h"
#include "leash/sim/scene.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::experiments {

/// The pipeline's components and rates (YAML `pipeline:`).
struct FollowPipelineParams {
  ComponentChoice<tracking::LeaderTracker> tracker{"beacon_only"};  ///< the leader tracker
  ComponentChoice<navigation::SetPoint> follow{"paper"};            ///< the follow set-point
  ComponentChoice<navigation::LocalPlanner> planner{"beacon_only"}; ///< the local planner
  pipeline::PipelineRates rates;                                     ///< the components' rates

  template <class V>
  void visit(V& v) {
    v.field("tracker", tracker, "the leader tracker (sensor fusion + tracking), chosen by name");
    v.field("follow", follow, "the follow set-point: where the base should be relative to the leader");
    v.field("planner", planner, "the local planner that turns the goal into velocity commands");
    v.field("rates", rates, "the components' rates on the simulated clock");
  }
  void validate() const { params::checkFields(*this); }
};

/// Where the frames come from (YAML `source:`).
struct FollowSourceParams {
  enum class Type { kSim, kRecorded, kRos1Bag };
  Type type = Type::kSim;  ///< the simulated scene, a recorded episode, or a ROS1 bag imported per run
  std::string path;        ///< the episode folder (type recorded) or the bag (type ros1_bag)
  recorded::Ros1ImportOptions ros1;  ///< how a ros1_bag is imported (as `leash import-ros1 --set`)

  template <class V>
  void visit(V& v) {
    v.choice("type", type, {{Type::kSim, "sim"}, {Type::kRecorded, "recorded"}, {Type::kRos1Bag, "ros1_bag"}},
             "sim: the scene (`scene`, closed loop); recorded: the episode folder at `path` (open loop, commands "
             "ignored, scored from its truth if it has any); ros1_bag: the ROS1 bag at `path`, imported by each run "
             "into a temporary episode folder as `leash import-ros1` does (options `ros1`), then replayed as recorded "
             "(no ground truth)");
    v.field("path", path,
            "episode folder (type recorded: from `leash record` or `leash import-ros1`) or ROS1 bag (type ros1_bag); "
            "relative paths resolve against the spec's folder, or the current folder when given with --set");
    v.field("ros1", ros1, "type ros1_bag: the import options (topics, step, LiDAR mount, a time slice)");
  }
  /// Field bounds, then a recorded source or a bag needs a path.
  void validate() const;
};

/// Thresholds of the following metrics (YAML `scoring:`); the set distance and angle come from the
/// follow set-point (navigation::SetPoint::geometry).
struct FollowScoringParams {
  double out_of_range_m = 5.0;    ///< leader_out_of_range_time_s counts beyond this distance [m]
  double success_radius_m = 3.0;  ///< `success` needs the final distance to the set point within this [m]
  double aoa_gate_deg = 20.0;     ///< aoa_in_gate_rate: the fusion gate (paper: 20 deg) [deg]
  double intimate_distance_m = 0.45;  ///< intimate_time_s: a bystander within this of the footprint [m]
  double stuck_speed_mps = 0.05;  ///< stuck_time_s: slower than this [m/s] ...
  double stuck_distance_m = 0.5;  ///< ... with the set point farther than this [m]
  double jerk_period_s = 0.1;     ///< jerk_rms: velocity sample period [s]
  double identity_radius_m = 1.0; ///< the tracking metrics: an estimate is on a person within this [m]
  double wrong_lock_min_s = 0.5;  ///< wrong_lock_events: at least this long on someone else [s]

  template <class V>
  void visit(V& v) {
    v.field("out_of_range_m", out_of_range_m, "leader_out_of_range_time_s counts the time the leader is further [m]",
            params::inHalfOpenRange(0, 1e3));
    v.field("success_radius_m", success_radius_m,
            "success: no collision and the robot within this distance of the true set point at the end [m]",
            params::inHalfOpenRange(0, 1e3));
    v.field("aoa_gate_deg", aoa_gate_deg,
            "aoa_in_gate_rate counts the AoA cycles within this angle of the true bearing (paper's gate: 20) [deg]",
            params::inHalfOpenRange(0, 180));
    v.field("intimate_distance_m", intimate_distance_m,
            "intimate_time_s counts the time a bystander (not the leader) is within this distance of the robot's "
            "footprint, surface to surface (proxemics' intimate zone: 0.45) [m]",
            params::inHalfOpenRange(0, 100));
    v.field("stuck_speed_mps", stuck_speed_mps,
            "stuck_time_s counts the time the robot is slower than this while the set point is farther than "
            "stuck_distance_m [m/s]",
            params::inHalfOpenRange(0, 10));
    v.field("stuck_distance_m", stuck_distance_m, "see stuck_speed_mps [m]", params::inHalfOpenRange(0, 1e3));
    v.field("jerk_period_s", jerk_period_s,
            "jerk_rms samples the robot's true velocity at this period (not at every physics step, which would set "
            "its value) [s]",
            params::inHalfOpenRange(0, 10));
    v.field("identity_radius_m", identity_radius_m,
            "the tracking metrics (leader_id_accuracy, wrong locks, estimates.csv on_id): a tracker update is on the "
            "person nearest to its estimate if within this distance (1 m: TrackEval's ground-plane threshold) [m]",
            params::inHalfOpenRange(0, 100));
    v.field("wrong_lock_min_s", wrong_lock_min_s,
            "wrong_lock_events counts a stretch between updates on the leader holding at least this much time on "
            "someone else [s]",
            params::inHalfOpenRange(0, 1e3));
  }
  void validate() const { params::checkFields(*this); }
};

/// What a follow run writes besides its metrics (YAML `output:`).
struct FollowOutputParams {
  bool write_logs = true;          ///< trajectories.csv, estimates.csv, aoa_bearings.csv per run
  double trajectory_rate_hz = 10;  ///< rows per second of trajectories.csv and people.csv [Hz]
  double planner_cells_period_s = 1.0;  ///< time between the planner's cell snapshots in planner_cells.csv [s]
  bool picture = true;             ///< `leash record` draws EPISODE/scene.png
  bool record_depth = true;        ///< `leash record` keeps the depth images
  double scan_points_period_s = 0;  ///< with write_logs, one LiDAR scan per this period to scan_points.csv [s]; 0 none

  template <class V>
  void visit(V& v) {
    v.field("write_logs", write_logs,
            "write runs/<case>/<variant>/<seed>/trajectories.csv, people.csv, estimates.csv, aoa_bearings.csv, "
            "planner_log.csv, planner_cells.csv and tracks.csv (observers.h)");
    v.field("trajectory_rate_hz", trajectory_rate_hz, "rows per second of trajectories.csv and people.csv [Hz]",
            params::inHalfOpenRange(0, 1000));
    v.field("planner_cells_period_s", planner_cells_period_s,
            "with write_logs, the obstacle cells the planner used are written to planner_cells.csv once per this "
            "period [s] (its accelerations go to planner_log.csv at every call; observers.h)",
            params::inRange(0.02, 1e6));
    v.field("picture", picture, "`leash record` draws a top-down picture EPISODE/scene.png");
    v.field("scan_points_period_s", scan_points_period_s,
            "with write_logs, the valid returns of one LiDAR scan per this period go to scan_points.csv in the odometry "
            "frame (the report's track figure draws them) [s]; 0 = none (a VLP-16 scan is 28,800 points)",
            params::inRange(0, 1e6));
    v.field("record_depth", record_depth,
            "`leash record` writes the depth images (most of an episode's size); false = none, all else unchanged");
  }
  void validate() const { params::checkFields(*this); }
};

/// All sections of a `follow` spec.
struct FollowExperimentParams {
  std::string scene_file;  ///< optional base scene spec whose `scene:` this spec overrides
  std::string scene_case;  ///< a case of scene_file whose overrides the base takes too
  sim::SceneParams scene;  ///< the simulated world (source sim)
  FollowPipelineParams pipeline;
  FollowSourceParams source;
  FollowScoringParams scoring;
  FollowOutputParams output;

  template <class V>
  void visit(V& v) {
    v.field("scene_file", scene_file,
            "a scene spec (relative to this spec's folder) whose `scene:` is the base; fields under scene: override "
            "it; empty = this spec defines the scene");
    v.field("scene_case", scene_case,
            "a case of scene_file whose overrides the base takes before this spec's (e.g. obstacle_course.yaml's "
            "`blocked`); empty = the base spec's sections as written");
    v.field("scene", scene, "the simulated world, people, robot and sensors (source sim)");
    v.field("pipeline", pipeline, "the leader-following pipeline: tracker, follow set-point, planner, rates");
    v.field("source", source, "the simulator (closed loop) or a recorded episode (open loop)");
    v.field("scoring", scoring, "thresholds of the following metrics");
    v.field("output", output, "per-run logs and the recording's picture");
  }
  void validate() const { params::checkFields(*this); }
};

}  // namespace leash::experiments
