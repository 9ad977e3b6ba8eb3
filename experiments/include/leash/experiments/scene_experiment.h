#pragma once
/// @file scene_experiment.h
/// The `scene` experiment kind: runs one simulated scene (datasets/sim scene.h) with the robot driven
/// along a fixed path by a scripted controller, and measures the simulator itself: its speed
/// (realtime_factor, per-sensor CPU time), the footprint's collisions and clearances, and scene
/// statistics. `leash record` writes the scene as a recorded episode (datasets/recorded/EPISODE_FORMAT.md)
/// plus a top-down picture. Scene specs live in experiments/specs/scenes/; other specs reuse one with
/// `scene_file:` and override its fields under `scene:`.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/time.h"
#include "leash/experiments/params_io.h"
#include "leash/pipeline/oracles.h"
#include "leash/sim/scene.h"
#include "leash/sim/scene_simulator.h"

namespace leash::experiments {

/// What a scene run writes besides its metrics (YAML `output:`).
struct SceneOutputParams {
  bool write_trajectories = true;  ///< runs/.../trajectories.csv (robot, leader) for the report
  double trajectory_rate_hz = 10;  ///< rows per second of that log [Hz]
  bool picture = true;             ///< `leash record` draws EPISODE/scene.png (needs python3-matplotlib)
  bool record_depth = true;        ///< `leash record` keeps the depth images (most of an episode's size)

  template <class V>
  void visit(V& v) {
    v.field("write_trajectories", write_trajectories, "write runs/<case>/<variant>/<seed>/trajectories.csv");
    v.field("trajectory_rate_hz", trajectory_rate_hz, "rows per second of trajectories.csv [Hz]",
            params::inHalfOpenRange(0, 1000));
    v.field("picture", picture,
            "`leash record` draws a top-down picture EPISODE/scene.png with reports/scene_figure.py");
    v.field("record_depth", record_depth,
            "`leash record` writes the depth images (about 6 MB per simulated second with four 160 x 120 cameras at "
            "15 Hz); false = the episode has no depth images, everything else is unchanged");
  }
  void validate() const { params::checkFields(*this); }
};

/// All sections of a `scene` spec.
struct SceneExperimentParams {
  std::string scene_file;       ///< optional base scene spec whose `scene:` and `drive:` this spec overrides
  std::string scene_case;       ///< a case of scene_file whose overrides the base takes too
  sim::SceneParams scene;       ///< the scene
  pipeline::OraclePathParams drive;  ///< how the robot moves (the planner oracle_path)
  SceneOutputParams output;     ///< logs and pictures

  template <class V>
  void visit(V& v) {
    v.field("scene_file", scene_file,
            "another scene spec (relative to this spec's folder) whose `scene:` and `drive:` sections are the base; "
            "fields given here under scene:/drive: override it; empty = this spec defines the scene");
    v.field("scene_case", scene_case,
            "a case of scene_file whose overrides the base takes before this spec's (e.g. obstacle_course.yaml's "
            "`blocked`); empty = the base spec's sections as written");
    v.field("scene", scene, "the simulated world, people, robot and sensors");
    v.field("drive", drive,
            "the scripted drive that moves the robot through the scene (the oracle planner oracle_path: it reads the "
            "true pose)");
    v.field("output", output, "per-run logs and the recording's picture");
  }
  void validate() const { params::checkFields(*this); }
};

/// The kind sections `body` with the `scene_file:` base (if any) merged in: for each of `sections`
/// (e.g. "scene", "drive") the base's section under this spec's overrides; a relative replay path of the
/// base is made relative to the base's folder. Throws InputError for an unreadable base, a base of
/// another kind or one with a scene_file itself (errors of the base name the base's file).
YAML::Node mergeSceneFile(const YAML::Node& body, const Origins& origins, const std::vector<std::string>& sections);

/// Resolves a relative `scene.people.replay.path` that this spec (not its base) gives against the
/// spec's folder, or the current folder when it came from --set.
void resolveReplayPath(sim::SceneParams& scene, const YAML::Node& body, const Origins& origins);

/// Reads the Params `P` of a kind built on a scene (members `scene_file` and `scene`) from `body`,
/// with mergeSceneFile(body, origins, base_sections) applied and the replay path resolved. Throws
/// InputError.
template <class P>
P readSceneBased(const YAML::Node& body, const Origins& origins, const std::vector<std::string>& base_sections) {
  P p;
  readParams(mergeSceneFile(body, origins, base_sections), "", origins, p);
  resolveReplayPath(p.scene, body, origins);
  return p;
}

/// The static world as JSON: {ground, boxes [{id, class, center_m, half_size_m, yaw_rad}], cylinders
/// [{id, class, center_m, radius_m, z_min_m, z_max_m}]} (truth_world.json of an episode, world.json of a
/// follow run; the pictures draw it).
nlohmann::json worldJson(const sim::World& world);

/// Completes an episode folder `dir` recorded from `sim`: writes truth_world.json (the static world,
/// for pictures) and, if `picture`, draws dir/scene.png with reports/scene_figure.py (a failure to draw
/// is a warning, not an error). Throws InputError if truth_world.json cannot be written.
void finishSceneRecording(const sim::SceneSimulator& sim, const std::string& dir, bool picture);

/// The parameters of case `case_name` (first variant; empty = the spec's first case) of the scene spec
/// `spec_file`, with `sets` ("dotted.path=value") applied and `scene_file` merged, as `leash run`
/// would use them (relative data paths resolved). Throws InputError like `leash validate`.
SceneExperimentParams readSceneSpec(const std::string& spec_file, const std::string& case_name = "",
                                    const std::vector<std::string>& sets = {});

}  // namespace leash::experiments
