#pragma once
/// @file rmp_planner.h
/// The paper's local planner ("Local Navigation"; waverider adapted to a legged base): the four
/// policies of rmp_policies.h combined by their metric-weighted average into one SE(2) acceleration,
/// integrated over the control period and sent as a body-frame velocity command.
///
/// Configuration space q = (x, y, yaw) of the base in O. Each cycle (one plan() call, 50 Hz in the paper):
/// 1. new person boxes from the PeopleSource enter the rolling buffer, which drops boxes older than
///    people.buffer_s (and the oldest beyond people.max_boxes);
/// 2. the ObstacleSource integrates the messages (with the buffer's boxes) and returns the cells around
///    the base; cells that cannot come within their activation radius during the cycle are left out;
/// 3. from the base's odometry pose and the initial velocity (the previous command, or the measured
///    twist: initial_velocity), `substeps` sub-steps of control_period_s / substeps: the policies are
///    evaluated at the propagated state and resolved, the acceleration is clamped to the base's
///    acceleration limits (planar magnitude and yaw, when given), v += a dt (then clamped to the
///    velocity limits in the propagated body frame), q += (v_old + v_new) / 2 dt (trapezoidal);
/// 4. with guard.enabled (off by default: not in the paper), the clearance guard (clearance_guard.h)
///    changes the final velocity as little as possible so that no cell or person box near the footprint
///    closes faster than the base could stop from;
/// 5. the final velocity, rotated into the body frame at the measured yaw and clamped to the limits
///    (clampToLimits), is the command, and the next cycle's initial velocity.
/// Without a valid goal the command is zero (the sources still integrate).
///
/// Where the obstacle policies act (the pull-back from R^3). Each obstacle's distance d, direction n
/// and nearest points are those between the footprint box and the obstacle's box (footprint_contact.h),
/// so d is the true surface-to-surface clearance of the rectangular base (0.93 x 0.53 m on ANYmal, far
/// from a disc), not the distance from its centre. The policy is then pulled back (obstacle_pullback):
/// - base (default): through the base position, x = (q_x, q_y, z), J = [[1, 0, 0], [0, 1, 0], [0, 0, 0]]
///   constant (the reference's pull-back; the z row is 0 since the base's height is not controlled),
///   with the base's velocity in the damping: obstacles push the base, they do not turn it;
/// - footprint_point: through the footprint's nearest point p = (q_x, q_y) + R(yaw) b, b fixed in the
///   body for the instant: J = [[1, 0, -(R b)_y], [0, 1, (R b)_x], [0, 0, 0]], curvature term
///   Jdot qdot = -yawdot^2 (R b, 0), the point's velocity in the damping: obstacles also turn the base.
///   At a door frame the corners' torques turn the base; the yaw attractor's pull vanishes at rest,
///   so the base stays turned, wider than the opening, and stops (tests/algorithms/navigation:
///   a 0.9 m door with the goal 0.1 m off its axis), which is why it is not the default.
/// On overlap the policy acts on the centre, pushing the centres apart.
///
/// Path fallback (path_fallback.enabled, off by default). The planner keeps the leader's recent path
/// (the goal's p_OL, a point every path_fallback.spacing_m). A line is clear when it keeps
/// path_fallback.clearance_m from every acting cell's box (planar). While the line from the base to the
/// set point is not clear (a wall between: the set point swung behind it as the leader turned), the goal
/// attractor pulls to the newest path point whose line from the base is clear, if any: the base follows
/// the leader's way round the obstacle instead of waiting in the local minimum before it (the yaw
/// attractor faces that point likewise). Not the default: turned towards the set point as soon as its
/// centre sees it, with its rear still in a door, the base's rear corner can swing into the frame (the
/// base pull-back does not let cells turn the base; measured in nav_door, see the README).
///
/// People's velocities (people.velocity_window_s > 0). The boxes carry no identity; each new box joins
/// the person whose last box, advanced along their velocity to the new box's capture time, is
/// horizontally nearest (within people.match_radius_m), or starts a new person. A person's planar
/// velocity is the least-squares slope of their box centres over the last velocity_window_s, once those
/// span half of it (zero before), capped at people.max_speed_mps; the buffer's boxes carry it
/// (PersonBox::v_O). The people policy then acts on each box brought from its capture time to the
/// cycle's, and advanced along the person's velocity u by tau = the time of closest approach of the
/// person's and the base's centres at their current velocities (p the person's centre relative to the
/// base's, w = u - base velocity: tau = -p.w / |w|^2), clamped to [0, people.predict_horizon_s]; its
/// damping acts on the base's velocity relative to u. A person walking into the base thus pushes it away
/// before contact (the damping grows with the closing speed over the clearance), one walking away or
/// past does not (tau = 0, no closing speed). The leader's box is gated (leader_within_m) at its
/// advanced clearance likewise.
///
/// Hold (people.hold_s > 0). A person whose boxes spanned at least half of people.velocity_window_s (not
/// a one-frame false positive) and whose newest box is people.buffer_s old while that box, advanced
/// along their velocity to the cycle's time, is within people.hold_within_m of the footprint stays on hold:
/// the box rejoins the buffer each cycle and acts as above, for at most hold_s more, until a new box joins
/// the person (which then replaces it; a person seen again keeps their velocity estimate until the new
/// boxes span half the window), a new box of the leader's comes (for the leader's held box: there is one
/// leader, and one who turned out of view is not where their box was advanced to) or the advanced box is
/// no longer near. Why: the four cameras do not see
/// the base's diagonals near it, nor a person too close to a camera, so the boxes stop when the person is
/// closest (nav_blocker, nav_obstacle_course).

#include <cstdint>
#include <memory>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/navigation/clearance_guard.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/obstacle_source.h"
#include "leash/navigation/rmp_policies.h"

namespace leash::navigation {

/// Through which map the obstacle policies are pulled back into SE(2) (see the file comment).
enum class ObstaclePullback {
  kBase,            ///< the base position (constant Jacobian)
  kFootprintPoint,  ///< the footprint's point nearest to each obstacle (rigid-body Jacobian)
};

/// The spellings of ObstaclePullback in a spec.
const params::Choices<ObstaclePullback>& obstaclePullbackChoices();

/// Where each cycle's integration starts from.
enum class InitialVelocity {
  kCommand,   ///< the previous command (a velocity reference the base tracks with its lag)
  kMeasured,  ///< the odometry's twist (waverider's choice on ANYmal)
};

/// The spellings of InitialVelocity in a spec.
const params::Choices<InitialVelocity>& initialVelocityChoices();

/// The goal along the leader's recent path when the set point is out of sight (rmp_planner.h, "Path
/// fallback").
struct PathFallbackParams {
  bool enabled = false;       ///< use the fallback
  double spacing_m = 0.2;     ///< a leader position is kept when this far from the last kept one [m]
  int max_points = 150;       ///< most leader positions kept (the newest)
  double clearance_m = 0.25;  ///< a line is blocked within this of a cell [m]

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled,
            "true = while the straight line from the base to the set point passes within clearance_m of an acting "
            "cell, the goal is the newest point of the leader's recent path whose line from the base does not (the "
            "set point if none): the base follows the leader round a wall instead of waiting before it, but can "
            "swing its rear into a door frame as it turns to the set point; false = always the set point (the "
            "reference)");
    v.field("spacing_m", spacing_m,
            "the leader's position (the goal's p_OL) joins the path when at least this far from the last point kept [m]",
            params::inHalfOpenRange(0, 100));
    v.field("max_points", max_points, "most path points kept; beyond, the oldest are dropped",
            params::inRange(1, 100000));
    v.field("clearance_m", clearance_m,
            "a line from the base is blocked when it passes within this of an acting cell's box (planar, the box grown "
            "by it on every side) [m]: about half the footprint's width, so that a free line leaves the base room",
            params::inRange(0, 10));
  }
  void validate() const { params::checkFields(*this); }
};

/// `planner: {type: rmp, rmp: {...}}`.
struct RmpPlannerParams {
  GoalPolicyParams goal;                         ///< goal attractor
  YawPolicyParams yaw;                           ///< yaw attractor
  StaticObstaclePolicyParams static_obstacles;   ///< map cells
  PeoplePolicyParams people;                     ///< person boxes
  double control_period_s = 0.02;                ///< integration horizon per cycle [s]
  int substeps = 4;                              ///< trapezoidal sub-steps per cycle
  InitialVelocity initial_velocity = InitialVelocity::kCommand;  ///< start of each integration
  ObstaclePullback obstacle_pullback = ObstaclePullback::kBase;  ///< how obstacles act on the base
  PathFallbackParams path_fallback;              ///< the goal along the leader's path behind obstacles
  ClearanceGuardParams guard;                    ///< the velocity-level clearance guard (off: the paper)

  template <class V>
  void visit(V& v) {
    v.field("goal", goal, "the goal attractor in R^2 (towards the follow set point)");
    v.field("yaw", yaw, "the yaw attractor in SO(2)");
    v.field("static_obstacles", static_obstacles, "the static obstacle policy on the map's cells");
    v.field("people", people, "the dynamic obstacle policy on people's 3D boxes, and their rolling buffer");
    v.field("control_period_s", control_period_s,
            "time integrated per cycle [s]: the planner's period (0.02 s at the paper's 50 Hz)",
            params::inHalfOpenRange(0, 1));
    v.field("substeps", substeps, "trapezoidal integration sub-steps per cycle (4: 5 ms each at 50 Hz)",
            params::inRange(1, 1000));
    v.choice("initial_velocity", initial_velocity, initialVelocityChoices(),
             "where each cycle's integration starts: command = the previous command (a reference the base tracks "
             "with its lag), measured = the odometry's twist (waverider on ANYmal; with a lagging base it slows "
             "every acceleration, braking included)");
    v.choice("obstacle_pullback", obstacle_pullback, obstaclePullbackChoices(),
             "how the obstacle policies, at the footprint's clearance, act on the base: base = they push its position "
             "(the reference's constant Jacobian), footprint_point = they act on the footprint's nearest point, so "
             "they also turn the base (a base turned at a door frame can stall there)");
    v.field("path_fallback", path_fallback,
            "the goal along the leader's recent path while the set point is behind an obstacle as seen from the base");
    v.field("guard", guard,
            "a velocity-level guard on the command: no cell or person box near the footprint may close faster than "
            "the base could still stop from before touching it (clearance_guard.h); off in the paper's planner");
  }
  void validate() const { params::checkFields(*this); }
};

/// What one cycle used and produced (for figures and statistics). Accelerations are of the SE(2)
/// configuration (x, y [m/s^2], yaw [rad/s^2], in O), each policy group resolved on its own, at the
/// cycle's first sub-step; zero for a group without a say.
struct RmpCycle {
  bool planned = false;              ///< a valid goal existed and the policies ran
  int static_cells = 0;              ///< cells the source returned
  int static_cells_active = 0;       ///< of those, the ones within reach of their activation radius
  int people_boxes = 0;              ///< boxes in the buffer
  Eigen::Vector3d a_goal = Eigen::Vector3d::Zero();    ///< goal attractor
  Eigen::Vector3d a_yaw = Eigen::Vector3d::Zero();     ///< yaw attractor
  Eigen::Vector3d a_static = Eigen::Vector3d::Zero();  ///< static obstacles combined
  Eigen::Vector3d a_people = Eigen::Vector3d::Zero();  ///< people combined
  Eigen::Vector3d a_total = Eigen::Vector3d::Zero();   ///< all four, before the acceleration limits
  Eigen::Vector2d p_OG = Eigen::Vector2d::Zero();      ///< the goal the cycle steered to (O) [m]
  bool path_fallback = false;  ///< p_OG is a point of the leader's path, not the set point
  int guard_conditions = 0;    ///< obstacles the guard held the command to (0 with the guard off)
  bool guard_people_dropped = false;  ///< the cells' and people's conditions conflicted: the cells' alone held
  /// The guard's change of the policies' final velocity (v_x, v_y [m/s], yaw rate [rad/s]; O), before
  /// the limits' clamp.
  Eigen::Vector3d guard_change = Eigen::Vector3d::Zero();
};

/// The RMP planner. One per run; stateful (the command reference and the people buffer).
class RmpPlanner final : public LocalPlanner {
 public:
  /// `suite` gives the footprint and the base's limits. Throws ParamError for invalid params and
  /// std::invalid_argument "RmpPlanner: ..." for a missing source.
  RmpPlanner(const RmpPlannerParams& params, const SensorSuite& suite, std::unique_ptr<ObstacleSource> obstacles,
             std::unique_ptr<PeopleSource> people);
  ~RmpPlanner() override;
  VelocityCommand plan(const PlannerInput& input) override;
  /// The cells the obstacle source returned in the last cycle (lastCycle().static_cells).
  int obstacleCellsUsed() const override { return cycle_.static_cells; }
  /// The last cycle: its cells, its goal and each policy group's acceleration (RmpCycle).
  bool lastTrace(PlannerTrace& out, bool with_cells) const override;
  /// The last cycle's record.
  const RmpCycle& lastCycle() const { return cycle_; }
  /// The cells the last cycle received from the obstacle source.
  const std::vector<Obstacle>& lastCells() const { return cells_; }
  /// The person boxes the last cycle used.
  const std::vector<PersonBox>& peopleBuffer() const { return people_buffer_; }

 private:
  struct ActiveCell;
  /// One person's recent box centres (capture time, planar centre in O) and velocity estimate.
  struct PersonTrack;
  /// A buffer box as the people policy uses it in this cycle: centre at the cycle's time [m, O].
  struct MovingBox {
    Eigen::Vector3d center;
    Eigen::Vector3d half_extents;
    Eigen::Vector2d v_O;
    bool leader;
  };
  /// Matches the new boxes (fresh_) to the people's tracks, updates their velocities, sets each new box's
  /// v_O and drops tracks without a box since people.buffer_s before `now`, except those on hold: at most
  /// people.hold_s longer, while their newest box advanced along its velocity to `now` is within
  /// people.hold_within_m of the footprint at X_OR.
  void trackPeople(TimeNs now, const Pose2& X_OR);
  /// True if the segment from a to b (O, planar) passes within path_fallback.clearance_m of an active cell's
  /// box (planar).
  bool lineBlocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// The combined SE(2) acceleration at state (q, qdot); fills the group accelerations of cycle_ if
  /// `record`.
  Eigen::Vector3d acceleration(const Eigen::Vector3d& q, const Eigen::Vector3d& qdot, const FollowGoal& goal,
                               bool record);
  /// Fills occupied_ with the keys of cells_ (for hiddenFrom).
  void indexCells();
  /// True if the cell's neighbour of the same size on the base's side (along the larger planar component
  /// of the direction from the cell's centre to p_OR) lies inside a cell of cells_.
  bool hiddenFrom(const Obstacle& cell, const Eigen::Vector2d& p_OR) const;
  /// The guard's command (clearance_guard.h) for the command u (O) at the measured pose X_OR and twist v_R
  /// (body frame; its excess over the previous command is the lag term): conditions from the active cells
  /// and the people's boxes at the cycle's time (the leader's only when the people policy acts on it,
  /// people.leader_within_m > 0). Counts the conditions in cycle_.guard_conditions.
  Eigen::Vector3d guarded(const Pose2& X_OR, const VelocityCommand& v_R, const Eigen::Vector3d& u);
  /// Clamps the planar velocity of qdot (in O) to the velocity limits in the body frame at `yaw`.
  Eigen::Vector3d clampVelocity(const Eigen::Vector3d& qdot, double yaw) const;

  RmpPlannerParams p_;
  FootprintInfo footprint_;
  BaseLimits limits_;
  std::unique_ptr<ObstacleSource> obstacles_;
  std::unique_ptr<PeopleSource> people_;
  std::vector<PersonBox> people_buffer_, fresh_;
  std::vector<Obstacle> cells_;
  std::vector<ActiveCell> active_;
  std::vector<PersonTrack> tracks_;
  std::vector<MovingBox> moving_;  // people_buffer_ at the cycle's time
  std::vector<Eigen::Vector2d> leader_path_;  // oldest first (path_fallback)
  std::unordered_set<std::uint64_t> occupied_;  // keys of cells_ (surface_only)
  unsigned levels_present_ = 0;                 // bit h: cells_ holds cells of tree height h
  ObstacleTuning people_tuning_;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();  // the last command's (vx, vy) in O and yaw rate
  RmpCycle cycle_;
};

}  // namespace leash::navigation
