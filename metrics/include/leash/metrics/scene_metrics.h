#pragma once
/// @file scene_metrics.h
/// Statistics of one simulated (or annotated) episode, computed from what a Source delivered and
/// its ground truth: the robot footprint's collisions and clearances (the navigation metrics'
/// definitions: a collision is counted when an overlap starts, clearance is FCL's surface-to-surface
/// distance), the robot's path length, how many people were present, how far the leader was, and
/// what the sensors delivered (LiDAR return rate, detections per image, how often the leader was
/// detected while inside a camera's image).

#include <algorithm>
#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/messages.h"

namespace leash::metrics {

/// True if the world point p_W [m] projects inside camera `camera`'s image (pixel centres' outer
/// edges), in front of it and not beyond its max_range_m, with the robot at X_WR.
bool insideImage(const CameraInfo& camera, const Pose2& X_WR, const Eigen::Vector3d& p_W);

/// The most recent ground-truth states of an episode, to look up the state at a message's capture time.
class TruthHistory {
 public:
  /// Keeps the last `steps` states (at least one).
  explicit TruthHistory(std::size_t steps) : steps_(std::max<std::size_t>(1, steps)) {}
  /// Adds the newest state (states must come in time order).
  void add(const GroundTruth& truth);
  /// The state at exactly t_ns, or nullptr if it is older than the history or was never added.
  const GroundTruth* at(TimeNs t_ns) const;

 private:
  std::size_t steps_;
  std::deque<GroundTruth> states_;
};

/// The true bearing of the beacon in the array frame A (mounted at X_RA on the base) in state `truth`
/// [rad, CCW from +x_A], or nullopt without a leader.
std::optional<double> beaconBearingA(const GroundTruth& truth, const Pose3& X_RA);

/// Accumulates the statistics of one episode, step by step.
class SceneStatistics {
 public:
  /// `suite` describes the cameras the detections refer to; `history_steps` is how many recent
  /// ground-truth states are kept to look up the state at a detection's capture time (at least the
  /// largest latency in steps, plus one).
  SceneStatistics(const SensorSuite& suite, std::size_t history_steps);
  /// The history that scores every message of `suite`: its largest capture-to-delivery latency
  /// (odometry, LiDAR, depth, detector, AoA) in steps of `step_ns`, rounded up, plus two. Throws
  /// std::invalid_argument "SceneStatistics::historyStepsFor: step_ns must be > 0, got N".
  static std::size_t historyStepsFor(const SensorSuite& suite, TimeNs step_ns);
  /// One step: its ground truth (the state at the step's end) and what was delivered in it. The
  /// truth must be added in time order; detections whose capture state is older than the history
  /// are counted as images but not scored against the leader.
  void addStep(const GroundTruth& truth, const SensorFrame& frame);
  /// The named values (metric names of registerSimMetrics); a value without data (e.g. no LiDAR,
  /// no leader) is absent.
  std::vector<std::pair<std::string, double>> toNamedValues() const;
  /// Every name toNamedValues can emit.
  static std::vector<std::string> names();

 private:
  SensorSuite suite_;
  TruthHistory history_;
  Pose2 prev_;
  bool have_prev_ = false, in_static_ = false, in_people_ = false;
  int collisions_static_ = 0, collisions_people_ = 0, people_max_ = 0;
  double min_static_ = std::numeric_limits<double>::infinity();
  double min_people_ = std::numeric_limits<double>::infinity();
  double path_m_ = 0, leader_dist_sum_ = 0;
  long leader_dist_n_ = 0;
  std::size_t valid_returns_ = 0, firings_ = 0, images_ = 0, true_ = 0, false_ = 0;
  std::size_t leader_in_view_ = 0, leader_detected_ = 0;
};

}  // namespace leash::metrics
