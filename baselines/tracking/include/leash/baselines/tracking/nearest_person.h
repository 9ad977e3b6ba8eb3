#pragma once
/// @file nearest_person.h
/// The nearest-person tracker (vision and LiDAR, no beacon): at every update, every person box of the
/// latest detection frame of each camera becomes a hypothesis in the LiDAR scan nearest to it in time
/// (perception::hypothesisFromBox: frustum, large planes removed, first large mass), and the nearest
/// hypothesis to the robot is the leader. No identity is kept: whoever is nearest is followed, the
/// failure the paper's AoA gate exists for. Between detections the last position is held; the velocity
/// is a low-pass of the positions' finite differences.
///
/// Frames: hypotheses in O (scans placed with the odometry pose at their time, core/messages.h).

#include <deque>
#include <memory>
#include <optional>

#include "leash/core/params.h"
#include "leash/perception/fusion.h"
#include "leash/perception/pose_history.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::baselines::tracking {

/// `tracker: {type: nearest_person, nearest_person: {...}}`.
struct NearestPersonParams {
  perception::HypothesisParams selection;  ///< box -> hypothesis in the scan
  double min_box_score = 0.3;              ///< boxes with a lower detector score are ignored
  double max_box_scan_dt_s = 0.06;         ///< a box and a scan pair only this close in time [s]
  double lost_after_s = 2.0;               ///< no hypothesis for this long: state lost [s]
  double velocity_time_constant_s = 0.5;   ///< low-pass of the finite-difference velocity [s]

  template <class V>
  void visit(V& v) {
    v.field("selection", selection, "how each person box becomes a hypothesis in the LiDAR scan");
    v.field("min_box_score", min_box_score, "person boxes with a lower detector score are ignored", params::inRange(0, 1));
    v.field("max_box_scan_dt_s", max_box_scan_dt_s,
            "a detection and a LiDAR scan are paired only if their capture times are this close [s]",
            params::inRange(0, 10));
    v.field("lost_after_s", lost_after_s, "without a hypothesis for this long the track is lost [s]",
            params::inHalfOpenRange(0, 1e4));
    v.field("velocity_time_constant_s", velocity_time_constant_s,
            "time constant of the low-pass on the position's finite differences that gives the velocity [s]",
            params::inHalfOpenRange(0, 100));
  }
  void validate() const { params::checkFields(*this); }
};

/// The tracker. State: searching before the first hypothesis, locked while hypotheses come, lost
/// (last position) after lost_after_s without one.
class NearestPersonTracker final : public leash::tracking::LeaderTracker {
 public:
  /// Throws ParamError for invalid params.
  NearestPersonTracker(const NearestPersonParams& params, const SensorSuite& suite);
  leash::tracking::LeaderEstimate update(const SensorFrame& messages) override;

 private:
  struct ScanEntry {
    TimeNs t_ns;
    Pose3 X_OL;
    perception::Cloud cloud_O;
  };
  NearestPersonParams p_;
  SensorSuite suite_;
  perception::PoseHistory poses_;
  std::deque<ScanEntry> scans_;
  std::optional<Eigen::Vector2d> last_p_;
  TimeNs last_t_ns_ = 0;
  leash::tracking::LeaderEstimate estimate_;
};

}  // namespace leash::baselines::tracking
