#pragma once
/// @file set_point.h
/// The follow set-point (paper, "Leader Following"): from the leader's estimated position and velocity,
/// the goal for the base, "a fixed set point next to the leader at which the robot should aim to be",
/// at a set distance and angle relative to the leader's heading. The planner plans towards it; it does
/// not retrace the leader's path.
///
/// Frames: everything in the odometry frame O (where the tracker keeps the leader).

#include <optional>

#include <Eigen/Core>

#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::navigation {

/// Where the base should be, and what about the leader the planner may use.
struct FollowGoal {
  bool valid = false;                                ///< false while the tracker has no position
  Eigen::Vector2d p_OG = Eigen::Vector2d::Zero();    ///< goal position in O [m]
  double yaw_OG = 0.0;                               ///< goal yaw: facing the leader from the goal [rad]
  Eigen::Vector2d p_OL = Eigen::Vector2d::Zero();    ///< the leader's position it was built from [m]
  Eigen::Vector2d v_OL = Eigen::Vector2d::Zero();    ///< the leader's velocity [m/s]
  double heading_OL = 0.0;                           ///< the leader heading used [rad]
  double distance_m = 0.0;                           ///< the set distance from the leader [m]
  bool leader_moving = false;                        ///< the leader's speed is above the heading threshold
  tracking::TrackState state = tracking::TrackState::kSearching;  ///< the tracker's state
};

/// Where a set-point wants the robot relative to the leader: what the following metrics score.
struct SetPointGeometry {
  double distance_m = 1.5;    ///< distance from the leader [m]
  double angle_deg = 180.0;   ///< direction from the leader, CCW from its heading [deg]
  double moving_speed_mps = 0.3;  ///< the leader counts as moving above this speed [m/s]
};

/// A follow set-point. Stateful (it remembers the last heading); one per run.
class SetPoint {
 public:
  virtual ~SetPoint();
  /// The goal for the leader estimate `leader`, with the base at X_OR (odometry).
  virtual FollowGoal goal(const tracking::LeaderEstimate& leader, const Pose2& X_OR) = 0;
  /// The set distance and angle the goal keeps.
  virtual SetPointGeometry geometry() const = 0;
};

/// Parameters of the paper's set-point (`follow: {type: paper, paper: {...}}`).
struct FollowSetPointParams {
  double distance_m = 1.5;               ///< distance from the leader [m]
  double angle_deg = 180.0;              ///< direction of the set point from the leader, CCW from its heading [deg]
  double moving_speed_mps = 0.3;         ///< above this speed the heading follows the leader's velocity [m/s]
  double heading_time_constant_s = 0.5;  ///< low-pass time constant of the heading [s]; 0 = none

  template <class V>
  void visit(V& v) {
    v.field("distance_m", distance_m,
            "distance of the set point from the leader [m] (the paper sets a distance; its value is not given)",
            params::inRange(0.3, 10));
    v.field("angle_deg", angle_deg,
            "direction of the set point seen from the leader, counter-clockwise from the leader's heading [deg]: "
            "180 = right behind, 90 = on the leader's left, 135 = behind on the left",
            params::inRange(-360, 360));
    v.field("moving_speed_mps", moving_speed_mps,
            "leader speed above which its heading follows its velocity [m/s]; slower, the last heading is kept (or, "
            "before the leader first moves, the direction from the robot to the leader)",
            params::inRange(0, 5));
    v.field("heading_time_constant_s", heading_time_constant_s,
            "time constant of the first-order low-pass on the heading [s], against the jitter of a velocity "
            "estimate; 0 = the raw velocity direction",
            params::inRange(0, 10));
  }
  void validate() const { params::checkFields(*this); }
};

/// The paper's set-point: p_G = p_L + d (cos(h + a), sin(h + a)) with h the leader's heading and a the
/// set angle; the goal yaw faces the leader. The heading is the direction of the leader's velocity
/// (low-passed) while the leader moves faster than moving_speed_mps, is kept while it stands, and is the
/// direction from the robot to the leader before it first moves, so a standing leader gets a set point
/// on the robot's side rather than one across the leader.
class FollowSetPoint final : public SetPoint {
 public:
  /// Throws ParamError for invalid params.
  explicit FollowSetPoint(const FollowSetPointParams& params);
  FollowGoal goal(const tracking::LeaderEstimate& leader, const Pose2& X_OR) override;
  SetPointGeometry geometry() const override { return {p_.distance_m, p_.angle_deg, p_.moving_speed_mps}; }

 private:
  /// Places the set point of `g` around its leader position for leader heading `heading` [rad].
  FollowGoal finish(FollowGoal g, double heading, TimeNs t_ns);

  FollowSetPointParams p_;
  std::optional<double> heading_;  // low-passed leader heading [rad]
  TimeNs last_t_ns_ = 0;
};

}  // namespace leash::navigation
