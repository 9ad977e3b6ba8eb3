#include "leash/experiments/scene_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <malloc.h>
#include <memory>

#include <nlohmann/json.hpp>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/stopwatch.h"
#include "leash/experiments/episode_loop.h"
#include "leash/experiments/kind.h"
#include "leash/experiments/observers.h"
#include "leash/experiments/spec.h"
#include "leash/metrics/runtime_metrics.h"
#include "leash/metrics/scene_metrics.h"
#include "leash/pipeline/oracles.h"
#include "leash/pipeline/pipeline.h"
#include "leash/recorded/episode.h"
#include "leash/sim/scene_simulator.h"

namespace leash::experiments {

namespace {

/// `over` merged into `base`: maps merge key by key, anything else in `over` replaces.
YAML::Node mergeNodes(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsDefined() || over.IsNull()) return base.IsDefined() ? YAML::Clone(base) : YAML::Node();
  if (!base.IsDefined() || !base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = mergeNodes(base[key], kv.second);
  }
  return out;
}

std::string dirOf(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

}  // namespace

YAML::Node mergeSceneFile(const YAML::Node& body, const Origins& origins, const std::vector<std::string>& sections) {
  YAML::Node merged = YAML::Clone(body);
  std::string file;
  if (body["scene_file"] && body["scene_file"].IsScalar()) file = body["scene_file"].as<std::string>();
  if (file.empty()) return merged;
  const std::string path = resolveSpecPath(origins, "scene_file", file);
  Spec base;
  try {
    base = loadSpec(path, {});
  } catch (const InputError& e) {
    throw InputError(formatError(origins.locate("scene_file"), "scene_file", e.what()));
  }
  if (base.kind != "scene")
    throw InputError(formatError(origins.locate("scene_file"), "scene_file",
                                 path + " is a spec of kind '" + base.kind + "', expected kind 'scene'"));
  if (base.body["scene_file"] && base.body["scene_file"].IsScalar() &&
      !base.body["scene_file"].as<std::string>().empty())
    throw InputError(formatError(origins.locate("scene_file"), "scene_file",
                                 path + " has a scene_file itself; only one level is supported"));
  // The base (with its case's overrides when scene_case names one) on its own first, so its errors point
  // into its own file.
  YAML::Node base_body = YAML::Clone(base.body);
  Origins base_origins = base.origins;
  std::string scene_case;
  if (body["scene_case"] && body["scene_case"].IsScalar()) scene_case = body["scene_case"].Scalar();
  if (!scene_case.empty()) {
    std::vector<std::string> names;
    bool found = false;
    for (const ResolvedCase& c : resolveCases(base)) {
      if (std::find(names.begin(), names.end(), c.case_name) == names.end()) names.push_back(c.case_name);
      if (!found && c.case_name == scene_case) {
        base_body = YAML::Clone(c.body);
        base_origins = c.origins;
        found = true;
      }
    }
    if (!found) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::string msg = "no case '" + scene_case + "' in " + path;
      const std::string near = closestMatch(scene_case, names);
      if (!near.empty()) msg += "; did you mean " + near + "?";
      throw InputError(formatError(origins.locate("scene_case"), "scene_case", msg + " (cases: " + list + ")"));
    }
  }
  SceneExperimentParams alone;
  readParams(base_body, "", base_origins, alone);
  const std::string& replay = alone.scene.people.replay.path;
  if (!replay.empty() && replay[0] != '/') base_body["scene"]["people"]["replay"]["path"] = dirOf(path) + "/" + replay;
  for (const std::string& section : sections) merged[section] = mergeNodes(base_body[section], body[section]);
  return merged;
}

void resolveReplayPath(sim::SceneParams& scene, const YAML::Node& body, const Origins& origins) {
  std::string& replay = scene.people.replay.path;
  const bool has_base = body["scene_file"] && body["scene_file"].IsScalar() && !body["scene_file"].Scalar().empty();
  const bool from_base = has_base && !(body["scene"] && body["scene"]["people"] && body["scene"]["people"]["replay"] &&
                                       body["scene"]["people"]["replay"]["path"]);
  if (!replay.empty() && !from_base) replay = resolveSpecPath(origins, "scene.people.replay.path", replay);
}

namespace {

SceneExperimentParams parseScene(const YAML::Node& body, const Origins& origins) {
  return readSceneBased<SceneExperimentParams>(body, origins, {"scene", "drive"});
}

/// The scene kind's pipeline: only the scripted drive, as the planner `oracle_path`, called at every
/// physics step (rate 1 / step), so it commands from the true state before each step.
pipeline::Pipeline drivePipeline(const pipeline::OraclePathParams& drive, TimeNs step_ns) {
  pipeline::PipelineRates rates;
  rates.planner_hz = 1e9 / static_cast<double>(step_ns);
  return pipeline::Pipeline(nullptr, nullptr, std::make_unique<pipeline::OraclePathPlanner>(drive), rates);
}

/// Builds the simulator, turning a ParamError into an InputError at the offending field.
std::unique_ptr<sim::SceneSimulator> makeSimulator(const SceneExperimentParams& p, const Origins& origins,
                                                   std::int64_t seed) {
  try {
    return std::make_unique<sim::SceneSimulator>(p.scene, static_cast<std::uint64_t>(seed));
  } catch (const ParamError& e) {
    const ParamError full = e.prefixed("scene");
    throw InputError(formatError(origins.locate(full.field()), full.field(), full.message()));
  }
}

class SceneKind final : public ExperimentKind {
 public:
  std::string name() const override { return "scene"; }
  std::string description() const override {
    return "a simulated scene (world, people, robot, LiDAR, depth cameras, detector, AoA) driven along a fixed "
           "path: simulator speed, collisions and clearances, scene statistics; `leash record` writes an episode";
  }
  nlohmann::json validate(const YAML::Node& body, const Origins& origins) const override {
    const SceneExperimentParams p = parseScene(body, origins);
    (void)makeSimulator(p, origins, 0);  // opens the replay file, checks cross-component constraints
    return toJson(p);
  }
  MetricValues run(const RunRequest& req) const override;
  void record(const RunRequest& req, const std::string& out_dir) const override;
  std::vector<FieldDoc> fields() const override { return describeFields<SceneExperimentParams>(""); }
};

MetricValues SceneKind::run(const RunRequest& req) const {
  // This worker process allocates and frees the same large buffers (AoA cycles, queued scans) every
  // step: keep them on the heap instead of glibc's default mmap/munmap above 128 kB, whose page faults
  // would be counted in the simulator's CPU time.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const SceneExperimentParams p = parseScene(req.body, req.origins);
  auto sim = makeSimulator(p, req.origins, req.seed);
  pipeline::Pipeline drive = drivePipeline(p.drive, sim->stepNs());
  SceneStatisticsObserver stats(sim->sensors(), sim->stepNs());
  std::vector<StepObserver*> observers{&stats};
  std::unique_ptr<TrajectoryLog> traj;
  if (p.output.write_trajectories) {
    traj = std::make_unique<TrajectoryLog>(
        req.run_dir + "/trajectories.csv",
        std::max<std::int64_t>(1, std::llround(p.scene.physics_rate_hz / p.output.trajectory_rate_hz)));
    observers.push_back(traj.get());
  }
  const std::int64_t k = runEpisode(*sim, drive, observers);
  MetricValues m;
  for (const auto& [name, value] : stats.statistics().toNamedValues()) m[name] = value;
  const auto& t = sim->timings();
  if (t.total_s > 0) m["realtime_factor"] = nsToSeconds(sim->now()) / t.total_s;
  if (k > 0) m["runtime_sim_step_mean_ms"] = t.total_s / static_cast<double>(k) * 1e3;
  for (const auto& [component, samples] : t.perComponent())
    if (!samples->empty())
      for (const auto& [name, value] : metrics::toNamedValues(metrics::runtimeSummary(*samples), component))
        m[name] = value;
  return m;
}

void SceneKind::record(const RunRequest& req, const std::string& out_dir) const {
  const SceneExperimentParams p = parseScene(req.body, req.origins);
  auto sim = makeSimulator(p, req.origins, req.seed);
  pipeline::Pipeline drive = drivePipeline(p.drive, sim->stepNs());
  const std::string dir = out_dir + "/" + req.case_name;
  recorded::EpisodeInfo info;
  info.name = req.experiment + "/" + req.case_name;
  info.source = "leash SceneSimulator (leash record, variant " + req.variant + ")";
  info.seed = static_cast<std::uint64_t>(req.seed);
  info.step_ns = sim->stepNs();
  info.start_ns = sim->now();
  info.spec = toJson(p).dump(2);
  EpisodeRecorder recorder(dir, sim->sensors(), info, p.output.record_depth);
  runEpisode(*sim, drive, {&recorder});
  recorder.finish();
  finishSceneRecording(*sim, dir, p.output.picture);
}

}  // namespace

nlohmann::json worldJson(const sim::World& world) {
  nlohmann::json j;
  j["ground"] = world.hasGround();
  j["boxes"] = nlohmann::json::array();
  for (const auto& b : world.boxes())
    j["boxes"].push_back({{"id", b.id},
                          {"class", sim::semanticClassName(b.semantic_class)},
                          {"center_m", {b.center_W.x(), b.center_W.y(), b.center_W.z()}},
                          {"half_size_m", {b.half_size.x(), b.half_size.y(), b.half_size.z()}},
                          {"yaw_rad", std::atan2(b.sin_yaw, b.cos_yaw)}});
  j["cylinders"] = nlohmann::json::array();
  for (const auto& c : world.cylinders())
    j["cylinders"].push_back({{"id", c.id},
                              {"class", sim::semanticClassName(c.semantic_class)},
                              {"center_m", {c.p_W.x(), c.p_W.y()}},
                              {"radius_m", c.radius_m},
                              {"z_min_m", c.z_min_m},
                              {"z_max_m", c.z_max_m}});
  return j;
}

void finishSceneRecording(const sim::SceneSimulator& sim, const std::string& dir, bool picture) {
  {
    std::ofstream w(dir + "/truth_world.json");
    w << worldJson(sim.world()).dump(1) << "\n";
    if (!w) throw InputError(dir + "/truth_world.json: cannot write");
  }
  if (picture) {
    const std::string script = std::string(LEASH_SOURCE_DIR) + "/reports/scene_figure.py";
    const ProcessResult r = runProcess({pythonInterpreter(), script, "--out", dir + "/scene.png", "--", dir});
    if (!r.ok())
      throw IncompleteOutput(dir + ": the episode is written but the scene picture was not drawn (" +
                             pythonInterpreter() + " " + script + " " + r.describe() + ")");
  }
}

SceneExperimentParams readSceneSpec(const std::string& spec_file, const std::string& case_name,
                                    const std::vector<std::string>& sets) {
  const Spec spec = loadSpec(spec_file, sets);
  if (spec.kind != "scene")
    throw InputError(spec_file + ": a spec of kind '" + spec.kind + "', expected kind 'scene'");
  for (const ResolvedCase& c : resolveCases(spec))
    if (case_name.empty() || c.case_name == case_name) return parseScene(c.body, c.origins);
  throw InputError(spec_file + ": no case '" + case_name + "'");
}

std::unique_ptr<ExperimentKind> makeSceneKind() { return std::make_unique<SceneKind>(); }

}  // namespace leash::experiments
