#pragma once
/// @file observers.h
/// The step observers the kinds share (episode_loop.h): scene statistics, the follow metrics, the
/// trajectory log, the estimate and command log, and the episode writer.
///
/// Logs (CSV, one header line, '.' decimals, empty field = unknown):
/// - trajectories.csv: t_s, robot_x_m, robot_y_m, robot_yaw_rad, leader_x_m, leader_y_m,
///   clearance_static_m, clearance_people_m (true world frame W, every 1 / rate_hz);
/// - estimates.csv: one row per step in which the tracker or the planner ran: t_s, state,
///   has_position, est_x_m, est_y_m (the estimate in W: X_WO * p_OL, empty without truth), est_vx_mps,
///   est_vy_mps (in O), true_x_m, true_y_m (the true leader in W), goal_valid, goal_x_m, goal_y_m (W),
///   cmd_vx_mps, cmd_vy_mps, cmd_yaw_rate_radps (the command now in force), tracker_ran (1 if the
///   tracker updated in this step), leader_id (the true leader's id, empty without one), on_id (the id
///   of the person the estimate is on: metrics::personOn within the identity radius, empty for nobody or
///   without a position), error_m (|estimate - true leader| in W);
/// - aoa_bearings.csv: one row per AoA cycle the tracker used: t_s (capture), valid, raw_deg, used_deg
///   (frame A), true_deg (the beacon's true bearing in A, empty when unknown), error_deg (used - true),
///   more_deg (the further candidates the tracker used, AoaBearing::more_A_rad, ';'-separated, frame A;
///   empty for one-bearing trackers);
/// - planner_log.csv: one row per planner call of a planner that keeps a trace
///   (LocalPlanner::lastTrace): t_s, robot_x_m, robot_y_m, robot_yaw_rad (true, W), planned, goal_x_m,
///   goal_y_m, then the planar accelerations a_goal, a_static, a_people, a_total (_x/_y, m/s^2, W),
///   cells, cells_active, people_boxes, guard_conditions (obstacles a velocity guard held the command
///   to; 0 without one), guard_dvx_mps, guard_dvy_mps (W), guard_dyaw_radps (the guard's change of the
///   command); positions and directions of O are drawn in W through the truth's X_WO (the planner's own
///   view, odometry drift included);
/// - planner_cells.csv: the cells of the first planner call, then of the first call at least
///   `cells_period_s` after the previous snapshot: t_s, x_m, y_m, z_m (centre, W), size_m (edge);
/// - planner_people.csv: per planner call, one row per person box it avoided: t_s (the call), x_m, y_m
///   (the box's centre at its capture, W), half_x_m, half_y_m (its horizontal half edges; the box is
///   axis-aligned in O), capture_t_s, source (camera: a detection lifted with its depth image; lidar:
///   the LiDAR people source), leader (1: marked as the leader's), vx_mps, vy_mps (the velocity the
///   planner gave it, W);
/// - tracks.csv: one row per tracker update that is in a track (metrics::TrackSegments: a run of
///   updates in state locked): t_s, track_id (0, 1, ... in the order the tracks start), x_m, y_m,
///   vx_mps, vy_mps (the estimate in the tracker's odometry frame O: no truth needed);
/// - scan_points.csv: the valid returns of one LiDAR scan every `period_s`: t_s (the scan's time), x_m,
///   y_m (in O: X_OR of the latest odometry message at or before the scan, the identity without any,
///   times the LiDAR mount X_RL).

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "leash/experiments/episode_loop.h"
#include "leash/metrics/follow_metrics.h"
#include "leash/metrics/scene_metrics.h"
#include "leash/metrics/tracking_metrics.h"
#include "leash/navigation/local_planner.h"
#include "leash/recorded/episode.h"

namespace leash::experiments {

/// Feeds metrics::SceneStatistics (collisions, clearances, what the sensors delivered).
class SceneStatisticsObserver final : public StepObserver {
 public:
  SceneStatisticsObserver(const SensorSuite& suite, TimeNs step_ns)
      : stats_(suite, metrics::SceneStatistics::historyStepsFor(suite, step_ns)) {}
  void onStep(const StepRecord& step) override {
    if (step.truth) stats_.addStep(*step.truth, step.frame);
  }
  const metrics::SceneStatistics& statistics() const { return stats_; }

 private:
  metrics::SceneStatistics stats_;
};

/// How many truth states an observer of the pipeline's outputs keeps: enough for the suite's largest
/// latency plus the slowest component's period (a cycle reaches the tracker up to one period after
/// its delivery).
std::size_t pipelineHistorySteps(const SensorSuite& suite, TimeNs step_ns, const pipeline::PipelineRates& rates);

/// Feeds metrics::FollowStatistics: the true state every step, the AoA bearings whenever the tracker
/// computed some. `history_steps`: pipelineHistorySteps.
class FollowStatisticsObserver final : public StepObserver {
 public:
  FollowStatisticsObserver(const SensorSuite& suite, std::size_t history_steps, const metrics::FollowScoring& scoring)
      : stats_(suite, history_steps, scoring) {}
  void onStep(const StepRecord& step) override;
  const metrics::FollowStatistics& statistics() const { return stats_; }

 private:
  metrics::FollowStatistics stats_;
};

/// The tracker's latest estimate in W for the tracking metrics: p_W = X_WO p_OL, the velocity and the
/// covariance rotated by X_WO's yaw (P_W = T P T^T, T = diag(R, R)), `locked` = state locked.
metrics::TrackerUpdate trackerUpdateInW(const tracking::LeaderEstimate& estimate, const Pose2& X_WO);

/// Feeds metrics::TrackingStatistics with every tracker update and the truth of its step.
class TrackingStatisticsObserver final : public StepObserver {
 public:
  explicit TrackingStatisticsObserver(const metrics::TrackingScoring& scoring) : stats_(scoring) {}
  void onStep(const StepRecord& step) override {
    if (step.truth && step.pipeline.trackerRan())
      stats_.addUpdate(trackerUpdateInW(step.pipeline.estimate(), step.truth->X_WO), *step.truth);
  }
  const metrics::TrackingStatistics& statistics() const { return stats_; }

 private:
  metrics::TrackingStatistics stats_;
};

/// Writes trajectories.csv into a run folder.
class TrajectoryLog final : public StepObserver {
 public:
  /// One row every `every_steps` steps. Throws InputError if the file cannot be created.
  TrajectoryLog(const std::string& path, std::int64_t every_steps);
  void onStep(const StepRecord& step) override;

 private:
  std::ofstream out_;
  std::int64_t every_;
};

/// Writes people.csv into a run folder: every person's true ground position in W, one row per person
/// (t_s, id, x_m, y_m, radius_m, leader = 1 for the beacon carrier) every `every_steps` steps, so the
/// report can draw who walked where and whom a tracker's estimate was on.
class PeopleLog final : public StepObserver {
 public:
  /// One row per person every `every_steps` steps. Throws InputError if the file cannot be created.
  PeopleLog(const std::string& path, std::int64_t every_steps);
  void onStep(const StepRecord& step) override;

 private:
  std::ofstream out_;
  std::int64_t every_;
};

/// Writes planner_log.csv, planner_cells.csv and planner_people.csv into a run folder (nothing for a
/// planner without a trace; the files hold only their header then).
class PlannerLog final : public StepObserver {
 public:
  /// Cells are written every `cells_period_s` [s] (> 0). Throws InputError if a file cannot be created.
  PlannerLog(const std::string& dir, double cells_period_s);
  void onStep(const StepRecord& step) override;

 private:
  std::ofstream log_, cells_, people_;
  TimeNs cells_period_ns_;
  TimeNs next_cells_ns_ = 0;
  bool first_ = true;
  navigation::PlannerTrace trace_;
};

/// Feeds metrics::TrackSegments with every tracker update (the tracker's own tracks in O) and, given a
/// path, writes tracks.csv there.
class TrackLog final : public StepObserver {
 public:
  /// `update_period_s` (> 0): the tracker's period; `path` empty: no file. Throws InputError if the
  /// file cannot be created.
  TrackLog(double update_period_s, const std::string& path);
  void onStep(const StepRecord& step) override;
  const metrics::TrackSegments& segments() const { return segments_; }

 private:
  metrics::TrackSegments segments_;
  std::ofstream out_;
  bool write_;
};

/// Writes scan_points.csv: one LiDAR scan every `period_s` (> 0) [s], placed in O.
class ScanPointsLog final : public StepObserver {
 public:
  /// Throws InputError if the file cannot be created.
  ScanPointsLog(const std::string& path, const SensorSuite& suite, double period_s);
  void onStep(const StepRecord& step) override;

 private:
  std::ofstream out_;
  Pose3 X_RL_;
  TimeNs period_ns_;
  std::optional<TimeNs> last_ns_;
  std::optional<Odometry> odometry_;
};

/// Writes estimates.csv and aoa_bearings.csv into a run folder.
class EstimateLog final : public StepObserver {
 public:
  /// `suite` gives the array mount for the AoA truth; `history_steps`: pipelineHistorySteps;
  /// `identity_radius_m` the radius of on_id (metrics::personOn). Throws InputError if a file cannot be
  /// created.
  EstimateLog(const std::string& dir, const SensorSuite& suite, std::size_t history_steps, double identity_radius_m);
  void onStep(const StepRecord& step) override;

 private:
  std::ofstream estimates_, bearings_;
  Pose3 X_RA_;
  double identity_radius_m_;
  metrics::TruthHistory history_;
};

/// Records the episode (recorded/episode.h): the command, the frame (without depth images when
/// `keep_depth` is false) and the truth of every step. finish() writes episode.json.
class EpisodeRecorder final : public StepObserver {
 public:
  EpisodeRecorder(const std::string& dir, const SensorSuite& suite, const recorded::EpisodeInfo& info, bool keep_depth)
      : writer_(dir, suite, info), keep_depth_(keep_depth) {}
  void onStep(const StepRecord& step) override;
  void finish() { writer_.finish(); }

 private:
  recorded::EpisodeWriter writer_;
  bool keep_depth_;
  SensorFrame without_depth_;
};

}  // namespace leash::experiments
