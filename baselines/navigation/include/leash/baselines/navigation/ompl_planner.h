#pragma once
/// @file ompl_planner.h
/// The sampling-based baseline the paper's RMP planner is compared against (issue 10): a local planner
/// in SE(2) with OMPL (RRTConnect, or RRT*), its path shortened by OMPL's path simplifier, every state
/// checked with FCL (the footprint box against the map's occupied cells and the people's inflated
/// boxes), replanned at a set rate within an iteration and time budget, and followed by a pure-pursuit
/// controller that turns it into a body-frame velocity command within the base's limits.
///
/// It is fed exactly what the RMP planner is fed (navigation::ObstacleSource and PeopleSource; in a spec
/// the same multi-resolution occupancy map and depth-lifted people boxes, map_sources.h), and the same
/// follow goal. OMPL and FCL stay inside the implementation: no leash header includes them.
///
/// One cycle (one plan() call):
/// 1. fresh people boxes enter the rolling buffer (a new box replaces the older ones it overlaps; boxes
///    older than people_buffer_s are dropped), the obstacle source integrates the messages and returns
///    its cells around the base;
/// 2. without a valid goal: stop (status kNoGoal), the path is dropped;
/// 3. the collision world is built: each cell an FCL box (its cube grown by static_margin_m on each
///    horizontal side), each buffered person box grown by people_inflation_m on each horizontal side;
///    the footprint is the SensorSuite's box standing on the ground, yawed with the base;
/// 4. a replan happens at the first cycle with a valid goal, when replan_period_s has passed since the
///    last one, and at once when the rest of the path (from the segment nearest the base on) now
///    collides; without a path the base waits, stopped, for the next one. A replan plans from the base's
///    pose to the goal (position p_OG, yaw yaw_OG: facing the leader) within the box spanning both,
///    grown by window_margin_m; a goal in collision is moved towards the base in steps of
///    validity_resolution_m until it is free (at most its whole distance). A base whose footprint
///    collides only because of the margins plans in the world without them; a base that collides
///    without them, or a planner that finds no exact path within the budget, stops (status kStartBlocked,
///    kNoPath) and drops the path;
/// 5. the controller (pure pursuit) tracks the point lookahead_m further along the path than the path's
///    point nearest the base, the lookahead halved (down to validity_resolution_m) until the straight
///    motion there is free (with the margins, unless the base already touches them), so that it does
///    not cut the path's corners into an obstacle: the planar velocity points at it at min(cruise_speed_mps,
///    approach_gain_per_s * remaining path length), the yaw rate is yaw_gain_per_s times the error to
///    the path's yaw at that point; (vx, vy) is scaled down together to the base's limits (direction
///    kept), the yaw rate clamped. A base without sideways motion (max_vy 0) turns towards the tracked
///    point instead and drives forward at the speed scaled by the cosine of the heading error (zero
///    beyond 90 deg). Within goal_tolerance_m of the path's end the base only turns (status kReached).
///
/// Determinism: every random number OMPL draws (the state sampler, the planners' and the path
/// simplifier's generators) comes from streams seeded from the run seed, and the planners use an exact
/// (linear) nearest-neighbour structure; the budget that ends a replan is max_iterations, and
/// time_budget_s (thread CPU time, so another process's load does not shorten it) only a safety cap
/// above it: runs with equal seeds and inputs are equal unless that cap cuts a replan short.

#include <cstdint>
#include <memory>
#include <vector>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/mapping/map_params.h"
#include "leash/navigation/local_planner.h"
#include "leash/navigation/map_sources.h"
#include "leash/navigation/obstacle_source.h"

namespace leash::baselines::navigation {

/// OMPL's sampling planner to run.
enum class OmplAlgorithm {
  kRrtConnect,  ///< bidirectional RRT: stops at the first path found
  kRrtStar,     ///< asymptotically optimal RRT*: refines the shortest path until the budget ends
};

/// The spellings of OmplAlgorithm in a spec.
const params::Choices<OmplAlgorithm>& omplAlgorithmChoices();

/// `planner: {type: ompl, ompl: {...}}` without the perception (see OmplMapPlannerParams).
struct OmplPlannerParams {
  OmplAlgorithm algorithm = OmplAlgorithm::kRrtConnect;  ///< the sampling planner
  double replan_period_s = 0.2;        ///< a new plan at most this often, unless the path collides [s]
  int max_iterations = 1000;           ///< planner iterations per replan (the deterministic budget)
  double time_budget_s = 0.25;         ///< CPU-time cap of one replan, planning and simplification [s]
  double range_m = 0.5;                ///< longest tree extension [m]
  double goal_bias = 0.05;             ///< RRT*: probability of sampling the goal
  int simplify_rounds = 2;             ///< path-simplification rounds; 0 = raw path
  double window_margin_m = 2.0;        ///< sampling box: the base-goal box grown by this [m]
  double validity_resolution_m = 0.05; ///< motion checks every this much of the SE(2) distance [m]
  double static_margin_m = 0.05;       ///< map cells grown by this on each horizontal side [m]
  double people_inflation_m = 0.3;     ///< people boxes grown by this on each horizontal side [m]
  double people_buffer_s = 1.0;        ///< people boxes are kept this long after capture [s]
  double goal_tolerance_m = 0.15;      ///< the path's end is reached within this [m]
  double lookahead_m = 0.5;            ///< pure pursuit's lookahead along the path [m]
  double cruise_speed_mps = 0.7;       ///< planar speed along the path [m/s]
  double approach_gain_per_s = 1.0;    ///< speed per metre of path left, near its end [1/s]
  double yaw_gain_per_s = 2.0;         ///< yaw rate per radian of yaw error [1/s]

  template <class V>
  void visit(V& v) {
    v.choice("algorithm", algorithm, omplAlgorithmChoices(),
             "OMPL planner: rrt_connect = bidirectional RRT, first path found (default); rrt_star = RRT*, refines the "
             "shortest path until max_iterations or time_budget_s ends");
    v.field("replan_period_s", replan_period_s,
            "a new plan from the base's pose to the current goal this often [s]; at once when the path left collides "
            "with what the map or the people buffer now hold; without a path the base waits stopped this long",
            params::inRange(0, 60));
    v.field("max_iterations", max_iterations,
            "planner iterations per replan: the budget that keeps runs deterministic (no exact path within it: the "
            "base stops)",
            params::inRange(1, 100000));
    v.field("time_budget_s", time_budget_s,
            "cap on one replan's thread CPU time, planning plus simplification [s]: a safety net above what "
            "max_iterations takes (about 20 ms for 1000 iterations among a door's cells here); a replan it cuts short "
            "depends on the machine's speed, so runs then differ between machines",
            params::inHalfOpenRange(0, 10));
    v.field("range_m", range_m, "longest extension of a tree towards a sample (OMPL's range) [m]",
            params::inHalfOpenRange(0, 100));
    v.field("goal_bias", goal_bias, "rrt_star: probability of sampling the goal state instead of a random one",
            params::inRange(0, 1));
    v.field("simplify_rounds", simplify_rounds,
            "rounds of OMPL's path simplification (vertex reduction, shortcuts, close-vertex collapse) on each new "
            "path; 0 = follow the raw tree path",
            params::inRange(0, 100));
    v.field("window_margin_m", window_margin_m,
            "states are sampled in the box spanning the base and the goal, grown by this on each side [m]",
            params::inRange(0, 100));
    v.field("validity_resolution_m", validity_resolution_m,
            "a motion is checked at states this far apart in SE(2) distance (position plus half the yaw change "
            "[rad]) [m]; also the step by which a goal in collision is moved towards the base",
            params::inRange(0.001, 1));
    v.field("static_margin_m", static_margin_m,
            "each map cell is grown by this on each horizontal side before the footprint is checked against it [m]",
            params::inRange(0, 2));
    v.field("people_inflation_m", people_inflation_m,
            "each person box is grown by this on each horizontal side before the footprint is checked against it "
            "[m]",
            params::inRange(0, 5));
    v.field("people_buffer_s", people_buffer_s,
            "a person box is avoided this long after its capture, unless a newer overlapping box replaces it [s]",
            params::inHalfOpenRange(0, 10));
    v.field("goal_tolerance_m", goal_tolerance_m,
            "the planner's goal region and the controller's stop radius around the path's end [m]",
            params::inHalfOpenRange(0, 5));
    v.field("lookahead_m", lookahead_m, "pure pursuit tracks the point this far along the path [m]",
            params::inHalfOpenRange(0, 10));
    v.field("cruise_speed_mps", cruise_speed_mps, "planar speed along the path, before the base's limits [m/s]",
            params::inHalfOpenRange(0, 10));
    v.field("approach_gain_per_s", approach_gain_per_s,
            "near the path's end the speed is this times the path length left [1/s]", params::inHalfOpenRange(0, 100));
    v.field("yaw_gain_per_s", yaw_gain_per_s, "yaw-rate command per radian of error to the path's yaw [1/s]",
            params::inRange(0, 100));
  }
  void validate() const { params::checkFields(*this); }
};

/// `planner: {type: ompl, ompl: {...}}`: the planner's params, the map's and the perception's (the same
/// sources as the RMP planner's, map_sources.h).
struct OmplMapPlannerParams : OmplPlannerParams {
  mapping::MapParams map;                            ///< the occupancy map
  leash::navigation::DepthPerceptionParams perception;  ///< people's boxes, the leader's box, timing

  template <class V>
  void visit(V& v) {
    OmplPlannerParams::visit(v);
    v.field("map", map, "the multi-resolution occupancy map fused from the four depth images (as rmp's)");
    v.field("perception", perception,
            "people's 3D boxes from the detections and the depth images, the leader's own box (as rmp's)");
  }
  void validate() const { params::checkFields(*this); }
};

/// What the last plan() call did.
enum class OmplStatus {
  kNoGoal,        ///< no valid goal: stopped
  kFollowing,     ///< following a path
  kReached,       ///< within goal_tolerance_m of the path's end: turning only
  kNoPath,        ///< no exact path within the budget: stopped
  kStartBlocked,  ///< the footprint collides at the base's pose even without the margins: stopped
};

/// The spelling of a status (for logs and tests).
const char* omplStatusName(OmplStatus status);

/// What the last cycle used and produced.
struct OmplCycle {
  OmplStatus status = OmplStatus::kNoGoal;  ///< see OmplStatus
  bool replanned = false;        ///< a replan ran in this cycle
  bool without_margins = false;  ///< that replan used the world without the margins
  int iterations = 0;            ///< termination checks the replan's planner made (about one per iteration)
  int static_cells = 0;          ///< cells the obstacle source returned
  int people_boxes = 0;          ///< boxes in the buffer
};

/// The OMPL planner. One per run; stateful (the path, the people buffer, the random streams).
class OmplPlanner final : public leash::navigation::LocalPlanner {
 public:
  /// `suite` gives the footprint and the base's limits, `seed` the run seed of the random streams.
  /// Throws ParamError for invalid params, std::invalid_argument "OmplPlanner: ..." for a missing
  /// source or a footprint without a positive length, width and height.
  OmplPlanner(const OmplPlannerParams& params, const SensorSuite& suite,
              std::unique_ptr<leash::navigation::ObstacleSource> obstacles,
              std::unique_ptr<leash::navigation::PeopleSource> people, std::uint64_t seed);
  ~OmplPlanner() override;
  OmplPlanner(const OmplPlanner&) = delete;
  OmplPlanner& operator=(const OmplPlanner&) = delete;

  VelocityCommand plan(const leash::navigation::PlannerInput& input) override;
  /// The cells the obstacle source returned in the last cycle.
  int obstacleCellsUsed() const override;
  /// The last cycle's record.
  const OmplCycle& lastCycle() const;
  /// The path being followed (states in O), empty if none.
  const std::vector<Pose2>& path() const;
  /// Whether the footprint at X_OR collides with the last cycle's world (with the margins if
  /// `with_margins`). False before the first cycle with a goal.
  bool collides(const Pose2& X_OR, bool with_margins) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The OMPL planner on the map and the depth-lifted people of `suite`'s cameras (the RMP planner's
/// sources). Throws ParamError for invalid params.
std::unique_ptr<OmplPlanner> makeOmplMapPlanner(const OmplMapPlannerParams& params, const SensorSuite& suite,
                                                std::uint64_t seed);

}  // namespace leash::baselines::navigation
