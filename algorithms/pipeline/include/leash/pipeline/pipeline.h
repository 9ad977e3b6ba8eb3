#pragma once
/// @file pipeline.h
/// The leader-following pipeline (paper, Fig. 2): tracker (sensor fusion + leader tracking) -> follow
/// set-point -> local planner, each at its own rate on the simulated clock and each timed on its own.
///
/// Contract:
/// - `step` is called once per source step with the frame the source delivered; the pipeline copies
///   the messages into one inbox per component and scrubs the copies' truth-only fields
///   (core/messages.h scrubTruth), so no algorithm can read them, whatever it does.
/// - Call k of a component is due at round(k * 1e9 / rate) ns; it runs in the first step whose frame
///   time is at or after that, with every message delivered since its previous call. The tracker runs
///   before the set-point and the planner of the same step, so they see its new estimate. Computation
///   takes no simulated time (the command of step k is applied in step k + 1).
/// - The command is held between planner calls; before the first it is zero.
/// - Components that implement TruthInput (only `oracle_*` ones: the component registry checks the
///   name) get the ground truth of the step before they run; without ground truth they get none.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/set_point.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::pipeline {

/// The components' rates (YAML `pipeline.rates`).
struct PipelineRates {
  double tracker_hz = 10.0;  ///< leader tracker calls per second (paper: 10 Hz EKF) [Hz]
  double planner_hz = 50.0;  ///< set-point + planner calls per second (paper: 50 Hz) [Hz]

  template <class V>
  void visit(V& v) {
    v.field("tracker_hz", tracker_hz, "leader tracker calls per simulated second (paper: 10 Hz) [Hz]",
            params::inHalfOpenRange(0, 2000));
    v.field("planner_hz", planner_hz,
            "follow set-point and local planner calls per simulated second (paper: 50 Hz) [Hz]",
            params::inHalfOpenRange(0, 2000));
  }
  void validate() const { params::checkFields(*this); }
};

/// Thread CPU time of every call of each component [s per call], and of the whole pipeline.
struct PipelineTimings {
  std::vector<double> tracker_s;  ///< one tracker update
  std::vector<double> follow_s;   ///< one set-point evaluation
  std::vector<double> planner_s;  ///< one planner call
  double total_s = 0.0;           ///< every step() call, including the inboxes and the scrub

  /// The per-call series with their component names ("tracker", "follow", "planner"): the one list of
  /// the pipeline's timed components (runtime_<name>_{p50,p95,max}_ms).
  std::vector<std::pair<std::string, const std::vector<double>*>> perComponent() const {
    return {{"tracker", &tracker_s}, {"follow", &follow_s}, {"planner", &planner_s}};
  }
};

/// The pipeline. Not thread-safe; one per run.
class Pipeline {
 public:
  /// Any component may be null: without a tracker the estimate stays "searching" without a position,
  /// without a set-point the goal stays invalid, without a planner the command stays zero.
  /// Throws ParamError for invalid rates.
  Pipeline(std::unique_ptr<tracking::LeaderTracker> tracker, std::unique_ptr<navigation::SetPoint> follow,
           std::unique_ptr<navigation::LocalPlanner> planner, const PipelineRates& rates);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// One source step: `frame` as the source delivered it (not modified), `truth` the state at its end
  /// (null when the source has none). Returns the command to apply in the next step.
  const VelocityCommand& step(const SensorFrame& frame, const GroundTruth* truth);

  /// The latest leader estimate (updated when the tracker ran).
  const tracking::LeaderEstimate& estimate() const { return estimate_; }
  /// The latest follow goal (updated when the planner ran).
  const navigation::FollowGoal& goal() const { return goal_; }
  /// The command in force.
  const VelocityCommand& command() const { return command_; }
  /// True if the tracker / the planner ran in the last step.
  bool trackerRan() const { return tracker_ran_; }
  bool plannerRan() const { return planner_ran_; }
  /// The AoA bearings the tracker computed in the last step (empty if it did not run or used none).
  const std::vector<tracking::AoaBearing>& bearings() const;
  /// The pose of the base from the latest odometry message (identity before any).
  const Pose2& X_OR() const { return X_OR_; }
  /// CPU times so far.
  const PipelineTimings& timings() const { return timings_; }
  /// The planner (null if none).
  const navigation::LocalPlanner* planner() const { return planner_.get(); }

 private:
  std::unique_ptr<tracking::LeaderTracker> tracker_;
  std::unique_ptr<navigation::SetPoint> follow_;
  std::unique_ptr<navigation::LocalPlanner> planner_;
  PipelineRates rates_;
  SensorFrame tracker_inbox_, planner_inbox_;
  std::int64_t tracker_calls_ = 0, planner_calls_ = 0;
  tracking::LeaderEstimate estimate_;
  navigation::FollowGoal goal_;
  VelocityCommand command_;
  Pose2 X_OR_;
  VelocityCommand v_R_;
  bool tracker_ran_ = false, planner_ran_ = false;
  std::vector<tracking::AoaBearing> no_bearings_;
  PipelineTimings timings_;
};

/// Appends every message of `from` to `to`, with its truth-only fields scrubbed (to.t_ns unchanged).
void appendScrubbed(const SensorFrame& from, SensorFrame& to);

}  // namespace leash::pipeline
