#pragma once
/// @file oracles.h
/// Oracle components: stand-ins that read ground truth (core/messages.h TruthInput), used where an
/// experiment isolates one part of the pipeline (tracking with a perfect follower, navigation with the
/// true leader) or just moves the sensors through a scene. They are registered under `oracle_*` names
/// only, named in the spec and recorded in the run's params: never a shortcut inside an algorithm.

#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/rng.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/set_point.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::pipeline {

/// `tracker: {type: oracle_leader, oracle_leader: {...}}`: the true leader.
struct OracleLeaderParams {
  double position_noise_std_m = 0.0;  ///< std of white Gaussian noise on each position coordinate [m]
  double latency_s = 0.0;             ///< the estimate shows the leader as it was this long ago [s]

  template <class V>
  void visit(V& v) {
    v.field("position_noise_std_m", position_noise_std_m,
            "standard deviation of independent Gaussian noise added to each coordinate of the position at every "
            "update [m] (stream oracle_leader/noise); 0 = exact",
            params::inRange(0, 10));
    v.field("latency_s", latency_s,
            "age of the truth the estimate reports [s]: the leader as it was this long before the update", params::inRange(0, 10));
  }
  void validate() const { params::checkFields(*this); }
};

/// The true leader as a perfect relative sensor would place it in O: the true position relative to the
/// base, p_RL = X_WR^-1 p_WL, put into O with the base's odometry pose X_OR (the latest odometry
/// message), so the planner, which also knows only the odometry, sees the true relative geometry.
/// Velocity likewise (rotated by the odometry's yaw error). State: searching until a truth sample at
/// least latency_s old exists, then locked (on the last known leader if it leaves the scene).
/// Covariance: position_noise_std_m^2 on each position coordinate.
class OracleLeaderTracker final : public tracking::LeaderTracker, public TruthInput {
 public:
  /// Throws ParamError for invalid params; noise from Rng(seed, "oracle_leader/noise").
  OracleLeaderTracker(const OracleLeaderParams& params, std::uint64_t seed);
  void setTruth(const GroundTruth& truth) override;
  tracking::LeaderEstimate update(const SensorFrame& messages) override;

 private:
  struct Sample {
    TimeNs t_ns;
    Eigen::Vector2d p_RL, v_RL;  // leader relative to the true base [m, m/s]
  };
  OracleLeaderParams p_;
  Rng noise_;
  std::deque<Sample> history_;  // truth samples, oldest first, covering latency_s
  Pose2 X_OR_;                  // latest odometry
};

/// A point of a path, world frame [m].
struct PathPointParams {
  double x_m = 0.0;  ///< world x [m]
  double y_m = 0.0;  ///< world y [m]

  template <class V>
  void visit(V& v) {
    v.field("x_m", x_m, "world x [m]", params::inRange(-1e4, 1e4));
    v.field("y_m", y_m, "world y [m]", params::inRange(-1e4, 1e4));
  }
  void validate() const { params::checkFields(*this); }
};

/// `planner: {type: oracle_path, ...}` and the scene kind's `drive:` section: a scripted pure-pursuit
/// drive along fixed world waypoints that reads the TRUE base pose. A test driver that moves the sensors
/// through a scene repeatably (recordings, the simulator's throughput), not a navigation algorithm.
struct OraclePathParams {
  enum class Type { kStand, kPath };
  Type type = Type::kPath;                 ///< stand still, or follow `waypoints`
  std::vector<PathPointParams> waypoints;  ///< the path, from the robot's start (world frame)
  double speed_mps = 0.6;                  ///< cruise speed along the path [m/s]
  double lookahead_m = 0.6;                ///< pure-pursuit look-ahead distance [m]
  double yaw_gain_per_s = 2.0;             ///< yaw rate per radian of heading error [1/s]
  bool face_motion = true;                 ///< turn the body towards the direction of travel
  double goal_tolerance_m = 0.1;           ///< stop when this close to the last waypoint [m]
  double start_s = 0.0;                    ///< the robot stands still until this time [s]

  template <class V>
  void visit(V& v) {
    v.choice("type", type, {{Type::kStand, "stand"}, {Type::kPath, "path"}},
             "stand: zero command throughout; path: pure pursuit along `waypoints` at `speed_mps`");
    v.field("waypoints", waypoints, "path corners in the world frame, visited in order (type path)");
    v.field("speed_mps", speed_mps, "cruise speed along the path [m/s]; slows down within 1 m of the end",
            params::inHalfOpenRange(0, 3));
    v.field("lookahead_m", lookahead_m, "pure-pursuit look-ahead distance along the path [m]",
            params::inHalfOpenRange(0, 10));
    v.field("yaw_gain_per_s", yaw_gain_per_s, "yaw-rate command per radian of heading error [1/s]",
            params::inRange(0, 50));
    v.field("face_motion", face_motion, "turn the body to face the direction of travel (false: keep the yaw)");
    v.field("goal_tolerance_m", goal_tolerance_m, "the drive stops within this distance of the last waypoint [m]",
            params::inHalfOpenRange(0, 10));
    v.field("start_s", start_s, "the robot stands still until this simulated time [s] (e.g. while the leader waits)",
            params::inRange(0, 1e5));
  }
  /// Field bounds, then a path needs at least one waypoint.
  void validate() const;
};

/// The pure pursuit of OraclePathParams on the true pose: holonomic, it commands vx and vy towards the
/// look-ahead point and turns the body with a proportional yaw-rate law; zero before start_s and after
/// the goal. The path starts where the robot is at its first moving call.
class PathDrive {
 public:
  /// Throws ParamError for invalid params.
  explicit PathDrive(const OraclePathParams& params);
  /// The body-frame command for the robot at true pose X_WR at time t_ns.
  VelocityCommand command(const Pose2& X_WR, TimeNs t_ns);
  /// True once the last waypoint is within goal_tolerance_m (always for type stand).
  bool finished() const { return finished_; }

 private:
  OraclePathParams p_;
  std::size_t segment_ = 0;  // index of the path segment the robot is on (monotone)
  bool finished_ = false;
  bool started_ = false;
  Eigen::Vector2d start_W_ = Eigen::Vector2d::Zero();
};

/// PathDrive as a planner: it ignores the goal and the messages and drives on the truth it gets.
/// Before any truth it commands zero.
class OraclePathPlanner final : public navigation::LocalPlanner, public TruthInput {
 public:
  /// Throws ParamError for invalid params.
  explicit OraclePathPlanner(const OraclePathParams& params) : drive_(params) {}
  void setTruth(const GroundTruth& truth) override;
  VelocityCommand plan(const navigation::PlannerInput& input) override;

 private:
  PathDrive drive_;
  bool have_truth_ = false;
  Pose2 X_WR_;
};

/// `planner: {type: oracle_follower, oracle_follower: {...}}`: the robot kept behind the TRUE leader (its
/// set point, or its own path), so that every tracker of a tracking experiment sees the same robot motion
/// whatever it estimates.
struct OracleFollowerParams {
  enum class Mode { kSetPoint, kTrail };
  Mode mode = Mode::kSetPoint;                 ///< what the robot drives to
  navigation::FollowSetPointParams set_point;  ///< the set-point around the true leader (mode set_point)
  double trail_distance_m = 1.5;     ///< mode trail: how far behind the leader along its own path [m]
  double position_gain_per_s = 1.5;  ///< commanded speed per metre from the set point [1/s]
  double max_speed_mps = 1.0;        ///< planar speed limit of the command [m/s]
  double yaw_gain_per_s = 2.0;       ///< yaw rate per radian between the body's heading and the leader [1/s]
  double start_s = 0.0;              ///< the robot stands still until this time [s]

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {{Mode::kSetPoint, "set_point"}, {Mode::kTrail, "trail"}},
             "set_point: the true leader's set point (`set_point`); trail: along the leader's own true path, "
             "trail_distance_m behind it (measured along the path), so the robot passes people and obstacles where "
             "the leader did (it stands until the leader has walked that far)");
    v.field("set_point", set_point,
            "mode set_point: the set point around the true leader (the paper's rule, navigation/set_point.h); keep "
            "it equal to pipeline.follow so the following metrics score the same set point");
    v.field("trail_distance_m", trail_distance_m,
            "mode trail: distance behind the leader measured along the leader's true path [m]",
            params::inHalfOpenRange(0, 100));
    v.field("position_gain_per_s", position_gain_per_s,
            "planar speed command per metre the base is behind its target (the set point, or trail_distance_m behind "
            "the leader along its path) [1/s]", params::inHalfOpenRange(0, 20));
    v.field("max_speed_mps", max_speed_mps, "the planar speed of the command is at most this [m/s] (and the base's limits)",
            params::inHalfOpenRange(0, 5));
    v.field("yaw_gain_per_s", yaw_gain_per_s,
            "yaw-rate command per radian between the body's heading and the direction to the true leader [1/s]",
            params::inRange(0, 50));
    v.field("start_s", start_s, "the robot stands still until this simulated time [s]", params::inRange(0, 1e5));
  }
  void validate() const { params::checkFields(*this); }
};

/// Drives behind the TRUE leader (ground truth, through TruthInput), ignoring the goal, the estimate and
/// the messages, with a holonomic law in W capped at max_speed_mps, the body turned to face the leader,
/// clamped to the base's limits. Mode set_point: v_W = gain (p_G - p_R) with p_G navigation::FollowSetPoint
/// on the true leader position and velocity and the true base pose (W in the role of O). Mode trail: the
/// leader's true path is kept as points 5 cm apart; points within 0.5 m of the base are dropped as
/// reached; the base heads for the first point left, at gain x (its distance along that point and the
/// path to the leader - trail_distance_m), and stands while that first point is less than
/// trail_distance_m from the leader along the path. So it walks where the leader walked, around whatever
/// the leader went around, and waits until the leader has walked trail_distance_m.
/// Zero before start_s, before any truth and while the truth has no leader.
class OracleFollowerPlanner final : public navigation::LocalPlanner, public TruthInput {
 public:
  /// Throws ParamError for invalid params.
  OracleFollowerPlanner(const OracleFollowerParams& params, const BaseLimits& limits);
  void setTruth(const GroundTruth& truth) override;
  VelocityCommand plan(const navigation::PlannerInput& input) override;

 private:
  OracleFollowerParams p_;
  BaseLimits limits_;
  navigation::FollowSetPoint set_point_;
  /// Mode trail: the velocity in W along the leader's path for the base at p_WR (see the class comment).
  /// Drops the path points the base has reached.
  Eigen::Vector2d trailVelocity(const Eigen::Vector2d& p_WR);

  bool have_leader_ = false;
  Pose2 X_WR_;
  Eigen::Vector2d p_WL_ = Eigen::Vector2d::Zero(), v_WL_ = Eigen::Vector2d::Zero();
  std::deque<Eigen::Vector2d> trail_;  // the leader's past positions in W, oldest first
};

}  // namespace leash::pipeline
