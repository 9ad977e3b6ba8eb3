#pragma once
/// @file clearance_guard.h
/// A velocity-level guard on the RMP planner's command (rmp_planner.h, `guard`): the least change of the
/// command, in a weighted norm, under which every nearby obstacle's clearance to the footprint closes no
/// faster than the base can still stop from before contact (a control barrier condition on the
/// stopping distance).
///
/// Why it exists. The obstacle policies' metrics are at most 1 per cell (the reference's w_r(d) <= 1),
/// while the goal attractor's is `goal.a` I (20 on ANYmal). Where a few cells stand against the goal's
/// lateral pull, e.g. a door jamb beside the base while the leader turns behind the wall, the
/// metric-weighted average follows the goal and the footprint slides into the cells (navigation README,
/// "The last two contacts"). The guard does not change the policies; it bounds the closing speed of
/// every nearby obstacle, so the policies' command is kept where it is safe.
///
/// Allowed closing speed at clearance d: the base reacts after reaction_s (its velocity lag plus a
/// control period) and then brakes at brake_mps2, so it stops within d - margin_m when
///   v t + v^2 / (2 a) <= d - margin_m,  i.e.  v_max(d) = a (sqrt(t^2 + 2 (d - margin_m) / a) - t)
/// (t = reaction_s, a = brake_mps2); below the margin v_max(d) = (d - margin_m) / t < 0 asks the base to
/// back away at a speed that vanishes at the margin.
///
/// Condition, per obstacle i with footprint clearance 0 < d_i < within_m (footprint_contact.h), n_i the
/// planar part of the unit direction from the obstacle's nearest point to the footprint's (a unit
/// vector when the gap is planar), the footprint's nearest point at offset b_i from the base centre (O),
/// the obstacle's planar velocity v_i:
///   -d/dt d_i = -n_i . (v + w x b_i - v_i) <= v_max(d_i),
/// linear in the command u = (v_x, v_y, w) in O: a_i^T u <= c_i with
///   a_i = -(n_x, n_y, n_y b_x - n_x b_y),  c_i = v_max(d_i) - n_i . v_i - max(0, a_i^T e),
/// e the base's lag excess: its measured twist minus the previous command (O), the part by which the
/// base closes faster than it was told to (its lag behind a falling command). Without that term the
/// lagging base closes faster than v_max near contact and reaches the obstacle
/// (tests/algorithms/navigation, "TheGuardAloneStopsTheBaseBeforeAWallThePoliciesIgnore").
/// Obstacles the footprint already overlaps give no condition (their direction is undefined; the
/// policies push out of them). When the cells' and the people's conditions cannot all be met (a person
/// walking into a base with a wall behind it), the planner drops the people's and keeps the cells': the
/// guard never drives the base into the map to make room for a person.
///
/// Solution: min (u - u0)^T W (u - u0) s.t. all a_i^T u <= c_i, W = diag(1, 1, yaw_weight_m^2), by
/// Hildreth's dual coordinate ascent (exact at convergence for a feasible set; after `max_sweeps`
/// sweeps the last iterate is returned, which for an infeasible set, e.g. a person walking into the
/// base, is the best the sweeps reached).

#include <vector>

#include <Eigen/Core>

#include "leash/core/params.h"

namespace leash::navigation {

/// `planner.rmp.guard`: the clearance guard (off by default: the paper's planner is the policies alone).
struct ClearanceGuardParams {
  bool enabled = false;       ///< apply the guard to the command
  double reaction_s = 0.25;   ///< time before braking takes hold [s]
  double brake_mps2 = 0.5;    ///< deceleration the guard counts on [m/s^2]
  double within_m = 1.3;      ///< obstacles farther than this from the footprint give no condition [m]
  double margin_m = 0.0;      ///< the clearance the base may close to [m]
  bool people = true;         ///< people's boxes give conditions too (else the map's cells only)
  double yaw_weight_m = 0.3;  ///< a yaw rate change of 1 rad/s costs as much as a speed change of this [m]
  int max_sweeps = 50;        ///< Hildreth sweeps over the conditions

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled,
            "true = the command is changed as little as possible so that no map cell or person box within within_m "
            "of the footprint closes faster than the base could stop from before margin_m (after reaction_s, at "
            "brake_mps2; the footprint's nearest point, the base's turn included); false = the policies' command as "
            "it is (the paper)");
    v.field("reaction_s", reaction_s,
            "time before the base's braking takes hold [s]: its velocity lag plus one control period (the simulated "
            "base's lag is 0.2 s)",
            params::inHalfOpenRange(0, 10));
    v.field("brake_mps2", brake_mps2,
            "the deceleration the guard counts on [m/s^2]: below the base's limit (1 m/s^2 on the simulated ANYmal) "
            "since the lag's braking is not at the limit throughout",
            params::inHalfOpenRange(0, 100));
    v.field("within_m", within_m,
            "obstacles at a larger footprint clearance give no condition [m]; the default 1.3 m is where the allowed "
            "closing speed reaches the base's top speed (1 m/s) with the default reaction_s and brake_mps2, so "
            "the bound does not switch on suddenly",
            params::inHalfOpenRange(0, 100));
    v.field("margin_m", margin_m,
            "the clearance the base may close to [m]; nearer obstacles ask it to back away", params::inRange(0, 1));
    v.field("people", people,
            "true = people's boxes (moving, at their estimated velocities) give conditions as the map's cells do; "
            "false = the map's cells only, people are left to the people policy");
    v.field("yaw_weight_m", yaw_weight_m,
            "the weight of the yaw rate in the change's norm, as a length [m]: a change of 1 rad/s costs as much as "
            "one of this many m/s, so a larger value keeps the turn and changes the translation instead",
            params::inHalfOpenRange(0, 100));
    v.field("max_sweeps", max_sweeps, "sweeps of Hildreth's method over the conditions", params::inRange(1, 100000));
  }
  void validate() const { params::checkFields(*this); }
};

/// The closing speed allowed at clearance d_m [m/s] (see the file comment; negative below margin_m).
double allowedClosingSpeed(const ClearanceGuardParams& params, double d_m);

/// One condition a^T u <= c on the command u = (v_x [m/s], v_y [m/s], w [rad/s]) in O.
struct GuardCondition {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double c = 0.0;
};

/// The condition of one obstacle (see the file comment): clearance d_m > 0 [m], n_O the planar part of the
/// unit direction from the obstacle's nearest point to the footprint's (O), the footprint point's offset b_O from
/// the base centre [m, O], the obstacle's velocity v_O [m/s, O], the base's lag excess e_O (measured twist
/// minus the previous command: v_x, v_y [m/s], w [rad/s], O).
GuardCondition guardCondition(const ClearanceGuardParams& params, double d_m, const Eigen::Vector2d& n_O,
                              const Eigen::Vector2d& b_O, const Eigen::Vector2d& v_O,
                              const Eigen::Vector3d& e_O = Eigen::Vector3d::Zero());

/// The command nearest to u0 in the W norm that meets every condition (Hildreth's method, at most
/// params.max_sweeps sweeps). Returns u0 when it already meets them all. `met`, if given, is set to
/// whether the result meets every condition to 1e-6 m/s (false for an infeasible set, or one the sweeps
/// did not solve).
Eigen::Vector3d guardCommand(const ClearanceGuardParams& params, const Eigen::Vector3d& u0,
                             const std::vector<GuardCondition>& conditions, bool* met = nullptr);

}  // namespace leash::navigation
