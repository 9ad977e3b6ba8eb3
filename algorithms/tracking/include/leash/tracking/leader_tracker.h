#pragma once
/// @file leader_tracker.h
/// The leader tracker interface (paper, "Sensor Fusion" and "Leader Tracking"): sensor messages in,
/// an estimate of the leader's planar position and velocity in the odometry frame O out.
///
/// The pipeline (leash/pipeline/pipeline.h) calls `update` at the tracker's rate with every message
/// delivered since the previous call, truth-only fields scrubbed (core/messages.h scrubTruth). An
/// implementation keeps whatever state it needs (the robot's odometry, the leader's point set, a
/// filter) between calls. Frames (core/messages.h): O the odometry frame, R the base, A the array.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/time.h"

namespace leash::tracking {

/// Where a tracker is in finding and keeping the leader.
enum class TrackState {
  kSearching,  ///< no leader hypothesis yet (or after a restart): no position
  kTentative,  ///< a hypothesis, not yet confirmed (e.g. waiting for a second consistent one)
  kLocked,     ///< tracking the leader
  kLost,       ///< the track was given up; `p_OL` is the last known position (go there and wait)
};

/// "searching", "tentative", "locked", "lost".
const char* toString(TrackState state);

/// One AoA bearing a tracker computed from one TDM cycle, for the estimate log and the AoA metrics of
/// a run (scored against the truth bearing of the beacon in frame A at the cycle's time).
struct AoaBearing {
  TimeNs t_ns = 0;           ///< capture time of the cycle
  bool valid = false;        ///< the estimator returned a bearing
  double raw_A_rad = 0.0;    ///< the estimator's bearing, frame A, CCW from +x_A [rad]
  double used_A_rad = 0.0;   ///< the bearing the tracker used (after its filter), frame A [rad]
  /// Further bearing candidates of the cycle beside the one the tracker used (paper_candidates; beacon_only:
  /// the estimator's other candidates), frame A [rad]; empty for trackers that use one bearing.
  std::vector<double> more_A_rad;
};

/// The leader as a tracker sees it at one instant.
struct LeaderEstimate {
  TimeNs t_ns = 0;                                      ///< the time the estimate is for
  TrackState state = TrackState::kSearching;            ///< see TrackState
  bool has_position = false;                            ///< p_OL / v_OL are meaningful
  Eigen::Vector2d p_OL = Eigen::Vector2d::Zero();       ///< ground position of the leader in O [m]
  Eigen::Vector2d v_OL = Eigen::Vector2d::Zero();       ///< velocity of the leader in O [m/s]
  /// Covariance of (p_x, p_y, v_x, v_y) [m^2, m^2/s, m^2/s^2]; zero when the tracker has none.
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
};

/// A leader tracker. Implementations are built from their own Params by the component registry
/// and validate them in their constructor.
class LeaderTracker {
 public:
  virtual ~LeaderTracker();
  /// Consumes `messages` (everything delivered since the previous call, truth fields scrubbed; its
  /// t_ns is the current time) and returns the estimate at messages.t_ns.
  virtual LeaderEstimate update(const SensorFrame& messages) = 0;
  /// The AoA bearings computed during the last update (empty if it used none).
  virtual const std::vector<AoaBearing>& lastBearings() const;

 private:
  std::vector<AoaBearing> none_;
};

}  // namespace leash::tracking
