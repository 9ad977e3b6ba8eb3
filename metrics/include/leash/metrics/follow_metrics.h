#pragma once
/// @file follow_metrics.h
/// Leader-following metrics of one episode, from its ground truth: how well the robot held the follow
/// set-point (distance and bearing from the leader, relative to the leader's heading), how long the
/// leader was out of range, whether the run succeeded, and the AoA bearings the pipeline used, scored
/// per cycle against the true bearing of the beacon in the array frame.
///
/// Definitions (all over the steps in which a leader exists, from the true state at each step's end):
/// - the leader's heading h: the direction of its true velocity while it moves faster than
///   `moving_speed_mps`; kept while it stands; before it first moves, the direction from the robot to
///   the leader (the follow set-point's rule, navigation/set_point.h);
/// - the true set point p_G = p_L + d (cos(h + a), sin(h + a)) for set distance d and angle a;
/// - follow_distance_error_mean_m: mean of | |p_R - p_L| - d |;
/// - follow_bearing_error_mean_deg: mean of |wrap(atan2(p_R - p_L) - (h + a))| [deg];
/// - leader_out_of_range_time_s: time with |p_R - p_L| > out_of_range_m;
/// - follow_goal_distance_final_m: |p_R - p_G| at the last step;
/// - success: 1 if no collision started (static or people, counted by the caller) and the final
///   |p_R - p_G| <= success_radius_m, else 0;
/// - intimate_time_s: time with a bystander (a person who is not the leader) within intimate_distance_m
///   (0.45 m, the intimate zone of proxemics) of the footprint, surface to surface (footprintToPersonM);
/// - stuck_time_s: time the base's planar speed is below stuck_speed_mps while the true set point is
///   farther than stuck_distance_m;
/// - jerk_rms: root mean square of the planar jerk |d^3 p_R / dt^3| [m/s^3], from the true velocity in W
///   sampled every jerk_period_s (at the first step at or after each sample time; the second difference
///   over the actual sample times), so that the physics step does not set its value; absent with
///   fewer than three samples;
/// - AoA, per cycle the pipeline used: the error of its bearing (after the tracker's filter) against
///   the true bearing of the beacon in frame A at the cycle's capture time: aoa_abs_error_median_deg and
///   aoa_abs_error_p95_deg over the valid cycles, aoa_in_gate_rate = share of the cycles with a known
///   truth whose bearing was valid and within aoa_gate_deg, aoa_estimates = cycles used.
/// Positions are the base's origin (R) and the leader's ground position, horizontal. intimate_time_s
/// is counted in every step, the others need a leader.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/metrics/scene_metrics.h"

namespace leash::metrics {

/// The set-point and thresholds the metrics score against.
struct FollowScoring {
  double set_distance_m = 1.5;     ///< d [m]
  double set_angle_deg = 180.0;    ///< a, CCW from the leader's heading [deg]
  double moving_speed_mps = 0.3;   ///< the leader moves above this speed [m/s]
  double out_of_range_m = 5.0;     ///< leader_out_of_range_time_s counts beyond this distance [m]
  double success_radius_m = 3.0;   ///< success needs the final |p_R - p_G| within this [m]
  double aoa_gate_deg = 20.0;      ///< aoa_in_gate_rate counts |error| within this [deg] (the paper's gate)
  double intimate_distance_m = 0.45;  ///< intimate_time_s counts a bystander within this [m]
  double stuck_speed_mps = 0.05;   ///< stuck_time_s: the base is slower than this [m/s] ...
  double stuck_distance_m = 0.5;   ///< ... while the set point is farther than this [m]
  double jerk_period_s = 0.1;      ///< jerk_rms samples the velocity at this period [s]
};

/// Surface-to-surface distance from the footprint (a box centred on R, FootprintInfo) at X_WR to an
/// upright person (a vertical cylinder of radius_m around p_W, standing on the ground) [m]: the
/// horizontal gap, 0 on overlap. Equal to FCL's 3D distance for a cylinder, and for a capsule whenever
/// the footprint is at least as tall as the capsule's radius (the simulator's people and base).
double footprintToPersonM(const FootprintInfo& footprint, const Pose2& X_WR, const PersonTruth& person);

/// Accumulates the metrics of one episode. Truth must be added in time order, every step.
class FollowStatistics {
 public:
  /// `suite` gives the array mount (for the AoA truth, scene_metrics.h beaconBearingA), `history_steps`
  /// how many truth states are kept to find the state at a cycle's capture time
  /// (SceneStatistics::historyStepsFor).
  /// Throws std::invalid_argument "FollowStatistics: NAME must be > 0" for a non-positive distance,
  /// radius, gate, speed or period of `scoring`.
  FollowStatistics(const SensorSuite& suite, std::size_t history_steps, const FollowScoring& scoring);
  /// One step's true state; `step_s` the step length [s].
  void addStep(const GroundTruth& truth, double step_s);
  /// One AoA cycle the pipeline used: its capture time, whether the estimator returned a bearing, and
  /// the bearing it used in frame A [rad]. Cycles whose capture state is no longer in the history, or
  /// without a leader then, are counted in aoa_estimates but not scored.
  void addBearing(TimeNs cycle_t_ns, bool valid, double used_A_rad);
  /// The named values; `collisions` = collisions that started in the episode (static + people), for
  /// `success`. A value without data is absent.
  std::vector<std::pair<std::string, double>> toNamedValues(int collisions) const;
  /// Every name toNamedValues can emit.
  static std::vector<std::string> names();

 private:
  /// Takes g's velocity as a jerk sample if a sample time has come, and scores the jerk.
  void addJerkSample(const GroundTruth& g);

  SensorSuite suite_;
  FollowScoring s_;
  TruthHistory history_;
  std::optional<double> heading_;
  double distance_error_sum_ = 0, bearing_error_sum_deg_ = 0, out_of_range_s_ = 0;
  long scored_steps_ = 0;
  std::optional<double> final_goal_distance_m_;
  int bearings_ = 0, scorable_ = 0, in_gate_ = 0;
  std::vector<double> bearing_abs_errors_deg_;
  double intimate_s_ = 0, stuck_s_ = 0;
  /// Velocity samples for the jerk: the last three (time, planar velocity in W).
  struct VelocitySample {
    TimeNs t_ns = 0;
    Eigen::Vector2d v_W = Eigen::Vector2d::Zero();
  };
  std::vector<VelocitySample> samples_;
  std::optional<TimeNs> next_sample_ns_;
  double jerk_squared_sum_ = 0;
  long jerks_ = 0;
};

}  // namespace leash::metrics
