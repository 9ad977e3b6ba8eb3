#pragma once
/// @file people.h
/// People in the simulated world: a social force model (Helbing & Molnar 1995 driving force with the
/// Moussaid, Helbing et al. 2009 pedestrian interaction, exponential obstacle and robot repulsion),
/// scripted behaviours of the paper's experiments (a leader on a repeatable path with a speed profile and
/// stops, a person who steps into the robot's way and stays, people crossing between leader and robot,
/// people standing or walking beside the leader), and replay of real ETH/UCY trajectories.
///
/// Frame W (world, z up, ground z_W = 0); positions are the ground points of the body axes [m],
/// velocities [m/s], headings [rad] counter-clockwise from +x_W. Every person is one World body
/// (class person) whose position People updates every step; inactive people (not yet appeared, vanished,
/// replay people outside their track) are parked at kParkedPosition_W, far outside any scene.
///
/// Two radii: `PersonParams::radius_m` (default 0.25 m) is the BODY: what the LiDAR, the cameras, FCL
/// and the contact step see. `SocialForceParams::social_radius_m` (default 0.35 m, the field's value) is
/// the personal radius from which the obstacle and robot repulsions are measured.
/// Model, parameters and behaviours in detail: datasets/sim/docs/people.md.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/time.h"
#include "leash/recorded/ethucy.h"
#include "leash/sim/world.h"

namespace leash::sim {

/// What a scripted person does.
enum class PersonBehaviour {
  kSocialForce,      ///< walks through its waypoints by the social force model (avoids people, obstacles, robot)
  kPath,             ///< follows the polyline start -> waypoints exactly, at the leg speeds, with stops (no forces)
  kStand,            ///< stands at its start position (not pushed)
  kBlockRobot,       ///< at trigger_s walks straight to distance_ahead_m in front of the robot and stays
  kCrossBetween,     ///< social force towards alternating points on either side of the leader-robot segment
  kAccompanyLeader,  ///< social force towards a point fixed in the leader's heading frame
};

/// YAML spellings: social_force, path, stand, block_robot, cross_between, accompany_leader.
const params::Choices<PersonBehaviour>& personBehaviourChoices();
/// YAML spellings of a person's body shape: cylinder, capsule.
const params::Choices<BodyShape>& personShapeChoices();

/// One waypoint of a person's route.
struct WaypointParams {
  double x_m = 0.0;        ///< world x [m]
  double y_m = 0.0;        ///< world y [m]
  double speed_mps = 0.0;  ///< walking speed on the leg towards it [m/s]; 0 = the person's desired speed
  double stop_s = 0.0;     ///< pause on arrival [s]

  template <class V>
  void visit(V& v) {
    v.field("x_m", x_m, "world x of the waypoint [m]", params::inRange(-1e4, 1e4));
    v.field("y_m", y_m, "world y of the waypoint [m]", params::inRange(-1e4, 1e4));
    v.field("speed_mps", speed_mps,
            "walking speed on the leg towards this waypoint [m/s]; 0 = the person's desired_speed_mps",
            params::inRange(0.0, 5.0));
    v.field("stop_s", stop_s, "pause after arriving at this waypoint [s]; 0 = walk straight on",
            params::inRange(0.0, 1e6));
  }
  /// Field bounds. @throws ParamError naming the field.
  void validate() const { params::checkFields(*this); }
};

/// Per-seed variation of a scripted person (`vary:`), so that one scene gives each seed its own geometry and
/// timing instead of one fixed contact. All zero (the default) changes nothing and draws nothing; otherwise
/// it is drawn once, at construction, from Rng(seed, "people/<id>/vary") in this order: the start time, the
/// speed factor, then (x, y) of the start and of each waypoint in order, then each waypoint's stop. Only
/// for `path` and `stand` people.
struct PersonVariationParams {
  double start_s = 0.0;          ///< start_s + U(-start_s, start_s), clamped at 0 [s]
  double speed_fraction = 0.0;   ///< every leg speed (and the desired speed) times one U(1 - f, 1 + f)
  double position_m = 0.0;       ///< start and every waypoint + independent U(-p, p) per axis [m]
  double stop_s = 0.0;           ///< every nonzero stop_s + independent U(-s, s), clamped at 0 [s]

  template <class V>
  void visit(V& v) {
    v.field("start_s", start_s,
            "start_s moves by a per-seed U(-start_s, start_s) [s] (clamped at 0); 0 = as written",
            params::inRange(0.0, 1e4));
    v.field("speed_fraction", speed_fraction,
            "every leg speed is multiplied by one per-seed factor U(1 - f, 1 + f); 0 = as written",
            params::inRange(0.0, 0.9));
    v.field("position_m", position_m,
            "the start and every waypoint move by independent per-seed U(-p, p) in x and y [m]; 0 = as written",
            params::inRange(0.0, 100.0));
    v.field("stop_s", stop_s,
            "every nonzero stop_s of a waypoint moves by an independent per-seed U(-s, s) [s] (clamped at 0; "
            "one draw per waypoint, stop or not); 0 = as written",
            params::inRange(0.0, 1e4));
  }
  /// Field bounds. @throws ParamError naming the field.
  void validate() const { params::checkFields(*this); }
  /// True when every field is 0 (nothing varies, nothing is drawn).
  bool none() const { return start_s == 0.0 && speed_fraction == 0.0 && position_m == 0.0 && stop_s == 0.0; }
};

/// One scripted person (an entry of `people.people:` in a scene spec).
///
/// Time line: before `start_s` the person stands at (x_m, y_m) facing heading_deg if
/// `present_before_start`, otherwise is absent (inactive, parked); from `start_s` it acts by its
/// behaviour. A person with `vanish_at_end` disappears once its last (non-looping) waypoint is reached
/// and its stop there is over (a passer-by leaving the scene).
struct PersonParams {
  int id = 1;                                               ///< >= 1, unique (also the World body id)
  PersonBehaviour behaviour = PersonBehaviour::kSocialForce;  ///< what the person does
  double x_m = 0.0;                                         ///< start position, world x [m]
  double y_m = 0.0;                                         ///< start position, world y [m]
  double heading_deg = 0.0;                                 ///< facing before the first motion [deg]
  double start_s = 0.0;                                     ///< time the behaviour starts [s]
  bool present_before_start = true;                         ///< stand at the start before start_s (false: absent)
  std::vector<WaypointParams> waypoints;                    ///< route (social_force goals / path vertices)
  bool loop = false;                                        ///< after the last waypoint continue with the first
  bool vanish_at_end = false;                               ///< disappear after the last waypoint (no loop)
  double desired_speed_mps = 0.0;                           ///< <= 0: drawn from N(mean, std) of SocialForceParams
  double radius_m = 0.25;                                   ///< body radius for sensors and contact [m]
  double height_m = 1.75;                                   ///< body height [m]
  BodyShape shape = BodyShape::kCapsule;                    ///< body shape for the sensors
  // block_robot
  double trigger_s = 0.0;          ///< time the blocker starts walking into the robot's way [s]
  double distance_ahead_m = 1.5;   ///< distance in front of the robot's trigger-time pose [m]
  // cross_between
  double period_s = 8.0;           ///< one back-and-forth cycle [s] (the side changes every period_s / 2)
  double span_m = 4.0;             ///< distance between the two crossing points [m]
  // accompany_leader
  double offset_forward_m = 0.0;   ///< goal ahead of the leader along its heading [m]
  double offset_left_m = 1.0;      ///< goal left of the leader [m] (negative: right)
  PersonVariationParams vary;      ///< per-seed variation of start, speeds, positions and stops (path, stand)

  template <class V>
  void visit(V& v) {
    v.field("id", id, "unique person id (>= 1), also its World body id; must differ from obstacle ids",
            params::atLeast(1).req());
    v.choice("behaviour", behaviour, personBehaviourChoices(),
             "social_force | path | stand | block_robot | cross_between | accompany_leader");
    v.field("x_m", x_m, "start position, world x [m]", params::inRange(-1e4, 1e4));
    v.field("y_m", y_m, "start position, world y [m]", params::inRange(-1e4, 1e4));
    v.field("heading_deg", heading_deg,
            "direction the person faces until it first moves, counter-clockwise from world x [deg]",
            params::inRange(-360, 360));
    v.field("start_s", start_s, "simulated time at which the behaviour starts [s]", params::inRange(0.0, 1e6));
    v.field("present_before_start", present_before_start,
            "true: stands at the start position before start_s; false: absent (parked, invisible) until then");
    v.field("waypoints", waypoints,
            "route: goals in order (social_force), polyline vertices after the start (path, at least one)");
    v.field("loop", loop, "after the last waypoint continue with the first one again, forever");
    v.field("vanish_at_end", vanish_at_end,
            "disappear (parked, invisible) once the last waypoint is reached and its stop is over; needs loop false");
    v.field("desired_speed_mps", desired_speed_mps,
            "free walking speed [m/s]; <= 0 draws it from N(social_force.desired_speed_mean_mps, _std_mps)",
            params::atMost(5.0));
    v.field("radius_m", radius_m, "body radius seen by sensors, FCL and the contact step [m]",
            params::inRange(0.05, 1.0));
    v.field("height_m", height_m, "body height [m]", params::inRange(0.1, 3.0));
    v.choice("shape", shape, personShapeChoices(), "body shape for the sensors: capsule or cylinder");
    v.field("trigger_s", trigger_s, "block_robot: time at which it walks into the robot's way [s] (>= start_s)",
            params::inRange(0.0, 1e6));
    v.field("distance_ahead_m", distance_ahead_m,
            "block_robot: where it stops, this far in front of the robot's pose at trigger time [m]",
            params::greaterThan(0.0));
    v.field("period_s", period_s,
            "cross_between: duration of one back-and-forth cycle [s]; the side changes every period_s / 2",
            params::greaterThan(0.0));
    v.field("span_m", span_m,
            "cross_between: distance between the crossing points on either side of the leader-robot midpoint [m]",
            params::greaterThan(0.0));
    v.field("offset_forward_m", offset_forward_m,
            "accompany_leader: goal ahead of the leader along its heading [m] (negative: behind)",
            params::inRange(-20, 20));
    v.field("offset_left_m", offset_left_m, "accompany_leader: goal left of the leader [m] (negative: right)",
            params::inRange(-20, 20));
    v.field("vary", vary,
            "per-seed variation (path, stand): start time, leg speeds, start / waypoint positions, stops; "
            "all 0 = the person exactly as written");
  }
  /// Field bounds, then: a path needs at least one waypoint; a capsule is at least as tall as its
  /// diameter; trigger_s >= start_s; vanish_at_end excludes loop; `vary` only for path and stand. @throws ParamError naming the field.
  void validate() const;
};

/// Social force model parameters. Sources: Helbing & Molnar 1995 (driving term), Moussaid, Helbing,
/// Garnier, Johansson, Combe, Theraulaz 2009 (interaction), PySocialForce / libpedsim defaults.
struct SocialForceParams {
  double desired_speed_mean_mps = 1.34;  ///< mean free walking speed [m/s] (Helbing & Molnar 1995)
  double desired_speed_std_mps = 0.26;   ///< its standard deviation [m/s]
  double desired_speed_min_mps = 0.5;    ///< draws are clipped to [min, max] [m/s]
  double desired_speed_max_mps = 2.2;    ///< [m/s]
  double relaxation_time_s = 0.5;        ///< tau of the driving force [s]
  double max_speed_factor = 1.3;         ///< speed cap = factor x desired speed
  double social_radius_m = 0.35;         ///< personal radius for obstacle / robot repulsion [m]
  double social_factor = 5.1;            ///< A of the interaction [m/s^2]
  double lambda = 2.0;                   ///< weight of the relative velocity in the interaction direction
  double gamma = 0.35;                   ///< B = gamma |D| [m]
  double n = 2.0;                        ///< angular decay of the sideways (evasion) term
  double n_prime = 3.0;                  ///< angular decay of the deceleration term
  double neighbour_range_m = 10.0;       ///< people further apart do not interact [m]
  double obstacle_factor = 10.0;         ///< obstacle repulsion at the personal radius [m/s^2]
  double obstacle_sigma_m = 0.2;         ///< its decay length [m]
  double obstacle_range_m = 3.0;         ///< obstacles further (beyond the personal radius) are ignored [m]
  double obstacle_evasion = 1.0;         ///< sideways share of the repulsion of an obstacle ahead
  double robot_factor = 10.0;            ///< robot repulsion at the personal radius [m/s^2]
  double robot_sigma_m = 0.4;            ///< its decay length [m]
  double goal_tolerance_m = 0.2;         ///< a waypoint counts as reached within this distance [m]
  double follow_gain_per_s = 1.0;        ///< accompany_leader: gain on the offset error [1/s]
  double max_substep_s = 0.02;           ///< integration sub-step bound [s]
  double contact_margin_m = 0.01;        ///< extra gap the contact step keeps between bodies [m]
  int contact_iterations = 8;            ///< Gauss-Seidel passes of the contact step

  template <class V>
  void visit(V& v) {
    v.field("desired_speed_mean_mps", desired_speed_mean_mps,
            "mean of the free walking speed drawn for people without desired_speed_mps [m/s] (1.34: Helbing & "
            "Molnar 1995, PySocialForce)",
            params::greaterThan(0.0));
    v.field("desired_speed_std_mps", desired_speed_std_mps,
            "standard deviation of that draw [m/s] (0.26, same sources); 0 = everyone at the mean",
            params::atLeast(0.0));
    v.field("desired_speed_min_mps", desired_speed_min_mps, "draws below are clipped to this [m/s]",
            params::greaterThan(0.0));
    v.field("desired_speed_max_mps", desired_speed_max_mps, "draws above are clipped to this [m/s]",
            params::greaterThan(0.0));
    v.field("relaxation_time_s", relaxation_time_s,
            "tau of the driving force (v_desired - v) / tau [s] (0.5: Helbing & Molnar 1995, PySocialForce)",
            params::greaterThan(0.0));
    v.field("max_speed_factor", max_speed_factor,
            "speed cap as a multiple of the desired speed (1.3: Helbing, Farkas, Vicsek 2000; PySocialForce)",
            params::atLeast(1.0));
    v.field("social_radius_m", social_radius_m,
            "personal radius from which obstacle and robot distances are measured [m] (0.35: PySocialForce "
            "agent_radius); the body radius is PersonParams::radius_m",
            params::inRange(0.0, 2.0));
    v.field("social_factor", social_factor,
            "A, strength of the person-person interaction [m/s^2] (5.1: PySocialForce; 4.5 Moussaid 2009; 2.1 "
            "libpedsim)",
            params::atLeast(0.0));
    v.field("lambda", lambda,
            "weight of the relative velocity in the interaction direction D = lambda (v_i - v_j) + e_ij "
            "(2.0: Moussaid 2009)",
            params::atLeast(0.0));
    v.field("gamma", gamma, "interaction range B = gamma |D| [m] (0.35: Moussaid 2009)", params::greaterThan(0.0));
    v.field("n", n, "angular decay of the sideways (evasion) term exp(-(n B theta)^2) (2: Moussaid 2009)",
            params::atLeast(0.0));
    v.field("n_prime", n_prime,
            "angular decay of the deceleration term exp(-(n' B theta)^2) (3: Moussaid 2009)", params::atLeast(0.0));
    v.field("neighbour_range_m", neighbour_range_m,
            "people whose centres are further apart do not interact [m] (10: PySocialForce, ORCA)",
            params::greaterThan(0.0));
    v.field("obstacle_factor", obstacle_factor,
            "obstacle repulsion factor * exp(-d / sigma), d = distance of the personal radius to the footprint "
            "[m/s^2] (10: PySocialForce)",
            params::atLeast(0.0));
    v.field("obstacle_sigma_m", obstacle_sigma_m,
            "decay length of the obstacle repulsion [m] (0.2 PySocialForce; the field uses 0.2-0.8)",
            params::greaterThan(0.0));
    v.field("obstacle_range_m", obstacle_range_m,
            "obstacles further than this from the personal radius exert no force [m] (3: PySocialForce threshold)",
            params::atLeast(0.0));
    v.field("obstacle_evasion", obstacle_evasion,
            "sideways push of an obstacle ahead, as a multiple of its repulsion times the share ahead (-e . n), "
            "towards the side the person wants to go (right if dead ahead); 0 = pure Helbing repulsion, which "
            "stalls people in front of symmetric obstacles",
            params::inRange(0.0, 10.0));
    v.field("robot_factor", robot_factor,
            "repulsion of the robot's circle, like an obstacle [m/s^2]; 0 = people ignore the robot",
            params::atLeast(0.0));
    v.field("robot_sigma_m", robot_sigma_m,
            "decay length of the robot repulsion [m] (0.4: people keep more room from a robot than from a wall)",
            params::greaterThan(0.0));
    v.field("goal_tolerance_m", goal_tolerance_m,
            "a social-force waypoint counts as reached within this distance [m] (0.2: PySocialForce goal_threshold)",
            params::greaterThan(0.0));
    v.field("follow_gain_per_s", follow_gain_per_s,
            "accompany_leader: desired velocity = leader velocity + gain x (goal - position) [1/s]",
            params::greaterThan(0.0));
    v.field("max_substep_s", max_substep_s,
            "step() integrates in equal sub-steps no longer than this [s] (0.02: at 2.9 m/s a body moves 6 cm, far "
            "less than its radius, so nothing tunnels)",
            params::inHalfOpenRange(0.0, 0.1));
    v.field("contact_margin_m", contact_margin_m,
            "the contact step separates bodies to the sum of their radii plus this margin [m]",
            params::inRange(0.0, 0.2));
    v.field("contact_iterations", contact_iterations,
            "Gauss-Seidel passes of the contact step per sub-step (people pairs, then obstacles)",
            params::inRange(1, 100));
  }
  /// Field bounds, then desired_speed_min_mps <= desired_speed_max_mps. @throws ParamError naming the field.
  void validate() const;
};

/// Real trajectories replayed as extra people (not pushed by forces; social-force people avoid them).
struct EthUcyCrowdParams {
  bool enabled = false;           ///< replay a file
  std::string path;               ///< ETH/UCY file (as given; the spec reader resolves relative paths)
  recorded::EthUcyParams file;    ///< frame period, time window, placement in the world
  int id_offset = 1000;           ///< body id = id_offset + the file's ped_id
  int max_people = 0;             ///< replay only the first max_people tracks by ped_id; 0 = all
  double radius_m = 0.25;         ///< body radius [m]
  double height_m = 1.75;         ///< body height [m]
  BodyShape shape = BodyShape::kCapsule;  ///< body shape

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "replay the trajectories of an ETH/UCY file as extra people");
    v.field("path", path, "path of the ETH/UCY text file (frame ped_id x y rows); required when enabled");
    v.field("file", file, "how the file is timed and placed: frame period, time window, rotation, translation");
    v.field("id_offset", id_offset, "body id of a replayed person = id_offset + its ped_id in the file",
            params::atLeast(1));
    v.field("max_people", max_people, "replay only the first max_people tracks (by ped_id); 0 = all",
            params::atLeast(0));
    v.field("radius_m", radius_m, "body radius of replayed people [m]", params::inRange(0.05, 1.0));
    v.field("height_m", height_m, "body height of replayed people [m]", params::inRange(0.1, 3.0));
    v.choice("shape", shape, personShapeChoices(), "body shape of replayed people: capsule or cylinder");
  }
  /// Field bounds; when enabled also `file` and a non-empty path; a capsule at least as tall as its
  /// diameter. When disabled, `file` is not checked. @throws ParamError naming the field.
  void validate() const;
};

/// The `people:` section of a scene spec.
struct PeopleParams {
  SocialForceParams social_force;  ///< the model every social-force person uses
  std::vector<PersonParams> people;  ///< scripted people
  EthUcyCrowdParams replay;        ///< real trajectories as extra people
  int leader_id = -1;              ///< id of the person who carries the beacon; -1 = no leader

  template <class V>
  void visit(V& v) {
    v.field("social_force", social_force, "social force model parameters (defaults from the literature)");
    v.field("people", people, "scripted people: behaviour, start, route, body");
    v.field("replay", replay, "ETH/UCY trajectories replayed as extra people");
    v.field("leader_id", leader_id, "id of the person in `people` who carries the beacon; -1 = no leader",
            params::atLeast(-1));
  }
  /// Field bounds, then: ids unique; leader_id -1 or the id of a person; the leader is not itself a
  /// cross_between / accompany_leader person, and those behaviours need a leader. @throws ParamError.
  void validate() const;
};

/// Where inactive people are parked (far outside any scene) so sensors cannot see them.
inline const Eigen::Vector2d kParkedPosition_W{1.0e6, 1.0e6};

/// The state of one person (scripted or replayed) after the latest step.
struct PersonState {
  int id = 0;                                      ///< person id = World body id
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();   ///< ground position of the body axis [m] (parked if inactive)
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();   ///< velocity [m/s] (0 if inactive)
  double heading_rad = 0.0;                        ///< direction of motion, kept while standing [rad]
  double desired_speed_mps = 0.0;                  ///< free walking speed (given or drawn) [m/s]; 0 for replay
  double radius_m = 0.25;                          ///< body radius [m]
  double height_m = 1.75;                          ///< body height [m]
  bool active = false;                             ///< present in the scene
  bool is_leader = false;                          ///< carries the beacon
  bool replayed = false;                           ///< comes from the ETH/UCY replay
  int body_index = -1;                             ///< index in World::bodies()
};

/// Signed distance from a ground point to an obstacle footprint, and the outward unit normal.
struct FootprintDistance {
  double distance_m = 0.0;                          ///< < 0 inside the footprint [m]
  Eigen::Vector2d normal_W = Eigen::Vector2d::UnitX();  ///< from the footprint towards the point
};

/// Signed distance from p_W to the (possibly yawed) rectangle footprint of `box`; inside, the normal
/// points through the nearest face.
FootprintDistance footprintDistance(const Box& box, const Eigen::Vector2d& p_W);
/// Signed distance from p_W to the circular footprint of `cylinder` (at the centre, normal +x).
FootprintDistance footprintDistance(const Cylinder& cylinder, const Eigen::Vector2d& p_W);

/// The Moussaid et al. 2009 interaction acceleration on person i from person j [m/s^2]:
/// with e = (p_j - p_i) / d, D = lambda (v_i - v_j) + e, t = D / |D|, nl = t turned left by 90 deg,
/// theta the signed angle from t to e, B = gamma |D|:
/// f = -A exp(-d / B) [exp(-(n' B theta)^2) t + K exp(-(n B theta)^2) nl], K = sign(theta) (+1 at 0,
/// so people meeting head-on both evade to their right). Zero beyond neighbour_range_m or at d = 0.
Eigen::Vector2d socialInteraction(const Eigen::Vector2d& p_i, const Eigen::Vector2d& v_i, const Eigen::Vector2d& p_j,
                                  const Eigen::Vector2d& v_j, const SocialForceParams& params);

/// All the people of a scene, moved step by step. Deterministic: the same params, seed and step calls
/// give bit-identical states. Not thread-safe.
class People {
 public:
  /// Validates `params` (ParamError; also for a person or replay id that a static obstacle of `world`
  /// already uses: field "people[i].id" / "replay.id_offset"), reads the replay file if enabled
  /// (InputError from readEthUcy), draws each scripted person's desired speed from the stream
  /// Rng(seed, "people/<id>") (drawn whether used or not), and adds one World body per person
  /// (scripted, then replay in ped_id order) to `world`, placed at its t = 0 state (inactive ones at
  /// kParkedPosition_W). `world` must outlive People; its boxes and cylinders repel and block people.
  People(const PeopleParams& params, World& world, std::uint64_t seed);

  /// Advances everyone from t_ns to t_ns + dt_s and updates the world's body positions. dt_s in
  /// (0, 0.1] [s]. X_WR is the robot's true pose and robot_radius_m >= 0 the radius of a circle around
  /// its footprint: social-force people are repelled by it (no contact step with the robot, so a robot
  /// driving into a person is a collision the metrics see); block_robot reads X_WR at trigger time.
  /// Scripted paths and the replay are evaluated at the step's end time, so t_ns should be the previous
  /// end time. @throws std::invalid_argument for dt_s or robot_radius_m out of range.
  void step(TimeNs t_ns, double dt_s, const Pose2& X_WR, double robot_radius_m);

  /// Every person (scripted in spec order, then replay in ped_id order), at time().
  const std::vector<PersonState>& states() const { return states_; }
  /// Time of states() [ns]: 0 after construction, then the end of the latest step.
  TimeNs time() const { return t_ns_; }
  /// Index into states() of the leader, -1 if none.
  int leaderIndex() const { return leader_index_; }
  /// Index into states() of person `id`, -1 if unknown.
  int indexOf(int id) const;
  /// Heading of the leader [rad]: its direction of motion, kept while it stands (initially its
  /// heading_deg); 0 if there is no leader.
  double leaderHeadingRad() const;

 private:
  /// A leg of a scripted path: walk from `from` to `to` in [t_begin_s, t_arrive_s), stand at `to` until
  /// t_leave_s (times elapsed since start_s).
  struct PathLeg {
    double t_begin_s = 0.0;
    double t_arrive_s = 0.0;
    double t_leave_s = 0.0;
    Eigen::Vector2d from = Eigen::Vector2d::Zero();
    Eigen::Vector2d to = Eigen::Vector2d::Zero();
  };
  /// Internal state of one person.
  struct Agent {
    PersonParams spec;
    bool replayed = false;
    int track = -1;                 // replay track index
    bool dynamic = false;           // integrated by the social force model (else kinematic)
    double v0 = 1.34;               // desired speed [m/s]
    double speed_cap = 1.742;       // current cap [m/s]
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    double heading = 0.0;
    bool active = false;
    bool vanished = false;
    std::size_t waypoint = 0;       // social force: index of the current goal
    bool finished = false;          // social force: last waypoint reached (no loop)
    double pause_until_s = -1.0;    // social force: standing at a waypoint until then
    Eigen::Vector2d hold = Eigen::Vector2d::Zero();  // social force: the waypoint it pauses on
    std::vector<PathLeg> legs;      // path: the first pass, then (loop) one cycle from first_cycle_leg on
    std::size_t first_cycle_leg = 0;
    double cycle_s = 0.0;           // duration of one loop cycle (0: no loop)
    bool triggered = false;         // block_robot
    Eigen::Vector2d target = Eigen::Vector2d::Zero();  // block_robot
  };

  void buildPath(Agent& a) const;
  void evaluatePath(Agent& a, double t_s) const;
  void updateKinematic(Agent& a, TimeNs t_ns, double h, const Pose2& X_WR);
  Eigen::Vector2d desiredVelocity(Agent& a, double t_s, const Pose2& X_WR);
  void integrate(double t_s, double h, const Pose2& X_WR, double robot_radius_m);
  void resolveContacts();
  void publish();

  SocialForceParams sf_;
  World* world_ = nullptr;
  std::vector<Agent> agents_;
  std::vector<PersonState> states_;
  int leader_index_ = -1;
  TimeNs t_ns_ = 0;
  recorded::EthUcyReplay replay_;
  std::vector<Box> boxes_;            // the world's static boxes and cylinders (copied)
  std::vector<Cylinder> cylinders_;
  std::vector<Eigen::Vector2d> acceleration_;  // per-sub-step buffer, reused
};

}  // namespace leash::sim
