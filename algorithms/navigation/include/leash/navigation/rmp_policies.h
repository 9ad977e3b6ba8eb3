#pragma once
/// @file rmp_policies.h
/// The paper's four navigation policies ("Local Navigation"), as RMPs (rmp.h) with the formulas and
/// defaults of ../shared/reference/rmp.md (waverider and its ANYmal port, whose configuration the
/// paper ran):
/// 1. goal attractor in R^2 on the base's position, towards the follow set-point;
/// 2. yaw attractor in SO(2), facing the goal;
/// 3. static obstacles: one obstacle policy per map cell, tuned by the cell's size (multi-resolution);
/// 4. people: one obstacle policy per person box, tuned separately (a larger safety distance).
/// The obstacle policies live in R^3; rmp_planner.h pulls them back into SE(2).
///
/// Notation: s(v) = softNormalize(v, c) (rmp.h); frames: O, the odometry frame.

#include <Eigen/Core>

#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/navigation/rmp.h"

namespace leash::navigation {

/// Goal attractor: f = alpha min(|e|, 1) s(e) - beta xdot with e = x_goal - x, A = a I (R^2).
/// Defaults: the ANYmal configuration (waverider's own: 20 / 25 / 0.2 / 10). Without obstacles the
/// base approaches the goal at alpha / beta [m/s] from afar.
struct GoalPolicyParams {
  double alpha = 25.0;  ///< attraction gain [m/s^2]
  double beta = 35.0;   ///< velocity damping [1/s]
  double c = 0.2;       ///< soft-normalisation length [m]
  double a = 20.0;      ///< metric weight [-]

  template <class V>
  void visit(V& v) {
    v.field("alpha", alpha,
            "attraction gain [m/s^2]: f = alpha min(|e|, 1) s(e) - beta v, e = goal - position (ANYmal config 25; "
            "waverider 20)",
            params::inRange(0, 1e4));
    v.field("beta", beta, "velocity damping [1/s]; alpha / beta is the approach speed from afar (ANYmal config 35)",
            params::inRange(0, 1e4));
    v.field("c", c, "soft-normalisation length of the goal error [m]: below it the pull fades linearly (0.2)",
            params::inHalfOpenRange(0, 100));
    v.field("a", a, "metric weight: A = a I, its importance against the obstacle policies (ANYmal config 20)",
            params::inRange(0, 1e6));
  }
  void validate() const { params::checkFields(*this); }
};

/// The goal attractor at base position p_OR [m] with velocity v_OR [m/s] towards p_OG [m], all in O.
Rmp<2> goalPolicy(const GoalPolicyParams& params, const Eigen::Vector2d& p_OR, const Eigen::Vector2d& v_OR,
                  const Eigen::Vector2d& p_OG);

/// What the yaw attractor turns the base towards.
enum class YawTarget {
  kBearing,  ///< the direction from the base to the goal (the paper)
  kGoalYaw,  ///< the goal's own yaw (the set-point's: facing the leader)
};

/// The spellings of YawTarget in a spec.
const params::Choices<YawTarget>& yawTargetChoices();

/// Yaw attractor: f = alpha min(|v_xy|, 1) s(wrap(target - yaw)) - beta yawdot, A = a (SO(2)). The
/// pull vanishes while the base stands still. Defaults: the ANYmal configuration.
struct YawPolicyParams {
  double alpha = 15.0;                     ///< attraction gain [rad/s^2 per m/s]
  double beta = 20.0;                      ///< yaw-rate damping [1/s]
  double c = 0.1;                          ///< soft-normalisation angle [rad]
  double a = 20.0;                         ///< metric weight [-]
  YawTarget target = YawTarget::kBearing;  ///< what to face

  template <class V>
  void visit(V& v) {
    v.field("alpha", alpha,
            "attraction gain, scaled by the planar speed capped at 1 m/s [rad/s^2 per m/s]: f = alpha min(|v|, 1) "
            "s(wrap(target - yaw)) - beta yaw_rate (ANYmal config 15)",
            params::inRange(0, 1e4));
    v.field("beta", beta, "yaw-rate damping [1/s] (ANYmal config 20)", params::inRange(0, 1e4));
    v.field("c", c, "soft-normalisation angle of the yaw error [rad] (ANYmal config 0.1)",
            params::inHalfOpenRange(0, 10));
    v.field("a", a, "metric weight of the yaw policy (ANYmal config 20)", params::inRange(0, 1e6));
    v.choice("target", target, yawTargetChoices(),
             "bearing = face the direction from the base to the goal (the paper); goal_yaw = take the goal's yaw "
             "(facing the leader from the set point)");
  }
  void validate() const { params::checkFields(*this); }
};

/// The yaw the policy turns to with the base at X_OR and the goal at p_OG with yaw goal_yaw [rad], in
/// O. With the base on the goal (within 1e-9 m) the bearing is undefined and the base's yaw is returned.
double yawTarget(const YawPolicyParams& params, const Pose2& X_OR, const Eigen::Vector2d& p_OG, double goal_yaw);

/// The yaw attractor for yaw and yaw rate [rad, rad/s], planar speed [m/s] and the target yaw [rad].
Rmp<1> yawPolicy(const YawPolicyParams& params, double yaw, double yaw_rate, double planar_speed, double target_yaw);

/// The constants of one obstacle policy (rmp.md, "Policies as waverider implements them").
struct ObstacleTuning {
  double r = 1.3;         ///< activation radius: the metric is 0 beyond [m]
  double c = 0.2;         ///< soft-normalisation of the acceleration in the metric [m/s^2]
  double eta_rep = 22.0;  ///< repulsion gain [m/s^2]
  double nu_rep = 1.4;    ///< repulsion length [m]
  double eta_damp = 140.0;  ///< damping gain [1/m]
  double nu_damp = 1.2;   ///< damping length [m]
};

/// One obstacle seen from a point of the robot at `distance_m` [m] (floored at 1e-4 m), `n` the unit
/// vector from the obstacle to that point, `xdot` the point's velocity [m/s] (R^3, O):
/// f = eta_rep exp(-d / nu_rep) n - eta_damp / (d / nu_damp + 1e-6) max(0, -xdot.n) (n n^T xdot),
/// A = w(d) s(f) s(f)^T with w(d) = (1 - d / r)^2 for d <= r, else 0.
Rmp<3> obstaclePolicy(const ObstacleTuning& tuning, double distance_m, const Eigen::Vector3d& n,
                      const Eigen::Vector3d& xdot);

/// Static obstacles (map cells). A cell of edge s is at tree height h = log2(s / finest_cell_m)
/// (at least 0); the map uses it when it is farther than R(h) = 3^(h / 3) - 0.25 m, and its policy has
/// r = level_radius_factor R(h), nu_rep = nu_rep_factor r, nu_damp = nu_damp_factor r (the ANYmal port).
/// Gains: the ANYmal map policy (waverider's own: c 0.2, eta_rep 22, eta_damp 140).
struct StaticObstaclePolicyParams {
  double c = 0.1;                     ///< soft-normalisation [m/s^2]
  double eta_rep = 30.0;              ///< repulsion gain [m/s^2]
  double eta_damp = 340.0;            ///< damping gain [1/m]
  double finest_cell_m = 0.1;         ///< the map's finest cell edge [m]
  double level_radius_factor = 1.5;   ///< r = factor * R(h)
  double nu_rep_factor = 0.5;         ///< nu_rep = factor * r
  double nu_damp_factor = 0.3;        ///< nu_damp = factor * r
  /// Cells whose bottom is higher than this above the footprint's top are left out [m].
  double overhead_margin_m = 0.1;
  /// Only cells on the obstacles' surface facing the base act (see the field's doc).
  bool surface_only = true;

  template <class V>
  void visit(V& v) {
    v.field("c", c, "soft-normalisation of the acceleration in each cell's metric [m/s^2] (ANYmal map policy 0.1)",
            params::inHalfOpenRange(0, 1e3));
    v.field("eta_rep", eta_rep, "repulsion gain of each cell [m/s^2]: eta_rep exp(-d / nu_rep) (ANYmal map policy 30)",
            params::inRange(0, 1e5));
    v.field("eta_damp", eta_damp,
            "damping gain [1/m]: eta_damp / (d / nu_damp) times the squared approach speed (ANYmal map policy 340)",
            params::inRange(0, 1e6));
    v.field("finest_cell_m", finest_cell_m,
            "edge of the map's finest cells [m]: a cell of edge s is at tree height log2(s / finest_cell_m)",
            params::inRange(0.005, 10));
    v.field("level_radius_factor", level_radius_factor,
            "activation radius of a cell of tree height h: r = factor * (3^(h/3) - 0.25) m (1.5)",
            params::inHalfOpenRange(0, 100));
    v.field("nu_rep_factor", nu_rep_factor, "repulsion length nu_rep = factor * r (0.5)",
            params::inHalfOpenRange(0, 100));
    v.field("nu_damp_factor", nu_damp_factor, "damping length nu_damp = factor * r (0.3)",
            params::inHalfOpenRange(0, 100));
    v.field("overhead_margin_m", overhead_margin_m,
            "cells whose bottom is more than this above the footprint's top are left out [m]: the planar base passes "
            "under them (a lintel, the wall above a door, a table top), and their summed push would otherwise hold "
            "the base before an opening (the ANYmal port keeps a height band around the base likewise)",
            params::inRange(0, 100));
    v.field("surface_only", surface_only,
            "true = a cell whose neighbour of the same size towards the base (along the larger planar component of "
            "the direction from the cell to the base) is itself a cell of the query is left out, hidden behind it: "
            "an obstacle pushes through its surface facing the base, so a wall two cells thick does not push twice "
            "as hard as one cell thick (which held the base before the door scene's 0.15 m frame); false = every cell");
  }
  void validate() const { params::checkFields(*this); }

  /// The tuning of a cell of edge size_m [m].
  ObstacleTuning tuningFor(double size_m) const;
};

/// R(h) = 3^(h / 3) - 0.25 [m]: the distance beyond which the map summarises obstacles in cells of
/// tree height h (0.75, 1.19, 1.83, 2.75, ... m for h = 0, 1, 2, 3).
double multiResolutionRange(double height);

/// People, from their 3D boxes (the paper's dynamic obstacle policy). Defaults: the ANYmal AABB policy
/// (r 160 as configured there, so the metric is active at any distance; nu from waverider's defaults).
struct PeoplePolicyParams {
  double r = 160.0;         ///< activation radius [m]
  double c = 0.2;           ///< soft-normalisation [m/s^2]
  double eta_rep = 500.0;   ///< repulsion gain [m/s^2]
  double nu_rep = 1.4;      ///< repulsion length [m]
  double eta_damp = 300.0;  ///< damping gain [1/m]
  double nu_damp = 1.2;     ///< damping length [m]
  double leader_within_m = 0.7;  ///< the leader's box acts only at a smaller clearance [m]
  double buffer_s = 1.0;    ///< boxes are kept this long after their capture [s]
  int max_boxes = 256;      ///< at most this many boxes are kept (the newest)
  double velocity_window_s = 0.5;  ///< a person's velocity is fitted to their boxes of this long [s]
  double match_radius_m = 0.5;     ///< a new box is the person predicted nearest it, within this [m]
  double max_speed_mps = 2.5;      ///< velocity estimates are capped at this speed [m/s]
  double predict_horizon_s = 1.0;  ///< a box is advanced to the closest approach, at most this far ahead [s]
  double hold_s = 0.0;             ///< a person whose boxes stop near the base is kept this much longer [s]
  double hold_within_m = 1.0;      ///< near: the footprint's clearance to the person's held box at most this [m]

  template <class V>
  void visit(V& v) {
    v.field("r", r, "activation radius of a person box [m]: metric weight (1 - d/r)^2 (ANYmal AABB policy 160)",
            params::inHalfOpenRange(0, 1e4));
    v.field("c", c, "soft-normalisation of the acceleration in the metric [m/s^2] (0.2)",
            params::inHalfOpenRange(0, 1e3));
    v.field("eta_rep", eta_rep, "repulsion gain [m/s^2] (ANYmal AABB policy 500)", params::inRange(0, 1e5));
    v.field("nu_rep", nu_rep, "repulsion length [m] (waverider default 1.4)", params::inHalfOpenRange(0, 100));
    v.field("eta_damp", eta_damp, "damping gain [1/m] (ANYmal AABB policy 300)", params::inRange(0, 1e6));
    v.field("nu_damp", nu_damp, "damping length [m] (waverider default 1.2)", params::inHalfOpenRange(0, 100));
    v.field("leader_within_m", leader_within_m,
            "the leader's own box (PersonBox::leader) acts only while the footprint's clearance to it is below this "
            "[m], its metric ramping from 0 there to full at half of it: the base keeps off the leader when the set "
            "point swings to the leader's far side, and the goal beside the leader (0.8 m clearance at the paper's "
            "1.5 m) is not fought; 0 = the leader is never avoided",
            params::inRange(0, 100));
    v.field("buffer_s", buffer_s,
            "a person box stays in the rolling buffer this long after its capture time [s], unless a newer box "
            "overlapping it replaces it (the same person seen again): how long a person out of view is remembered",
            params::inHalfOpenRange(0, 10));
    v.field("max_boxes", max_boxes,
            "most boxes kept in the buffer, and most people whose velocity is tracked; beyond, the oldest are dropped",
            params::inRange(1, 100000));
    v.field("velocity_window_s", velocity_window_s,
            "each person's planar velocity is the least-squares slope of their boxes' centres over the last this "
            "long [s], once those boxes span half of it (before: 0; after a gap in a person's boxes, their boxes "
            "before it, up to buffer_s old, stay in the fit until then); 0 = no velocities, every person is treated "
            "as standing (the reference's policy)",
            params::inRange(0, 10));
    v.field("match_radius_m", match_radius_m,
            "a new box belongs to the person whose last box, advanced along their velocity to the new box's "
            "capture time, is horizontally nearest, if within this [m]; else it starts a new person (boxes carry "
            "no identity: the detector's boxes are matched by their centres)",
            params::inHalfOpenRange(0, 100));
    v.field("max_speed_mps", max_speed_mps,
            "a velocity estimate faster than this is scaled down to it [m/s] (a walker is at most ~2 m/s; a box "
            "matched to the wrong person gives a jump)",
            params::inHalfOpenRange(0, 100));
    v.field("predict_horizon_s", predict_horizon_s,
            "the people policy acts on each box advanced along the person's velocity to the time of closest "
            "approach of the person's and the base's centres at their current velocities, at most this far ahead "
            "[s] (0 = the box where the person is now); the box is first brought from its capture time to the "
            "planner's, and the damping acts on the base's velocity relative to the person's",
            params::inRange(0, 10));
    v.field("hold_s", hold_s,
            "a person (boxes spanning at least half of velocity_window_s, so not a one-frame false positive) whose "
            "newest box leaves the buffer (people.buffer_s after its capture) while they are near the base "
            "(hold_within_m) is kept up to this much longer [s]: their newest box stays in the buffer, "
            "advanced along their velocity, and acts as before; the hold ends earlier when a new box joins the "
            "person (for the leader: any new box of the leader's) or they are no longer near the base. Why: the "
            "cameras do not see a person at the base's diagonals or too close to a camera, so the boxes stop when "
            "the person is closest; 0 = no hold (the default: in 5 seeds of nav_blocker, nav_obstacle_course and "
            "nav_door, 1 s gave as many contacts as none, see the navigation README)",
            params::inRange(0, 10));
    v.field("hold_within_m", hold_within_m,
            "a person is near the base while the footprint's clearance to their newest box, advanced along their "
            "velocity to the planner's time, is at most this [m]",
            params::inRange(0, 100));
  }
  void validate() const { params::checkFields(*this); }

  /// The obstacle tuning of a person box.
  ObstacleTuning tuning() const { return {r, c, eta_rep, nu_rep, eta_damp, nu_damp}; }
};

}  // namespace leash::navigation
