#pragma once
/// @file pose_history.h
/// A short history of the robot's odometry poses X_OR, so that a message captured at time t (a LiDAR
/// scan, a detection) is placed in the odometry frame O with the pose the robot had at t rather than
/// the latest one (the sensors' latencies differ: the detector's inference is slower than the LiDAR).

#include <deque>
#include <optional>

#include "leash/core/messages.h"
#include "leash/core/pose.h"
#include "leash/core/time.h"

namespace leash::perception {

/// Odometry poses in time order, kept for `span_ns` behind the newest.
class PoseHistory {
 public:
  /// Keeps poses up to `span_ns` older than the newest one. Throws std::invalid_argument if span_ns <= 0.
  explicit PoseHistory(TimeNs span_ns = secondsToNs(2.0));
  /// Adds one odometry message; a message older than the newest held, or with a non-finite pose, is
  /// ignored (returns false).
  bool add(const Odometry& odometry);
  /// X_OR at `t_ns`: linear interpolation (yaw along the shorter arc) between the two poses around
  /// it; the oldest / newest pose outside the held span. nullopt when nothing is held.
  std::optional<Pose2> at(TimeNs t_ns) const;
  /// The newest pose, nullopt when nothing is held.
  std::optional<Pose2> latest() const;
  /// Forgets every pose.
  void clear() { poses_.clear(); }

 private:
  struct Stamped {
    TimeNs t_ns;
    Pose2 X_OR;
  };
  TimeNs span_ns_;
  std::deque<Stamped> poses_;
};

}  // namespace leash::perception
