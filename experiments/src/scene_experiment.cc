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
#include "leash/experiments/kind.h"
#include "leash/experiments/spec.h"
#include "leash/metrics/runtime_metrics.h"
#include "leash/metrics/scene_metrics.h"
#include "leash/recorded/episode.h"
#include "leash/sim/scene_simulator.h"

namespace leash::experiments {

void SceneDriveParams::validate() const {
  params::checkFields(*this);
  if (type == Type::kPath && waypoints.empty())
    throw ParamError("waypoints", "a path drive needs at least one waypoint (or type: stand)");
}

DriveController::DriveController(const SceneDriveParams& drive) : p_(drive) {
  finished_ = p_.type == SceneDriveParams::Type::kStand;
}

VelocityCommand DriveController::command(const Pose2& X_WR, TimeNs t_ns) {
  VelocityCommand cmd;
  if (finished_ || nsToSeconds(t_ns) < p_.start_s) return cmd;
  const Eigen::Vector2d p(X_WR.x, X_WR.y);
  if (!started_) {
    start_W_ = p;
    started_ = true;
  }
  // Path: start, waypoint 0, waypoint 1, ...; segment i goes from corner i to corner i + 1.
  auto corner = [this](std::size_t i) {
    if (i == 0) return start_W_;
    return Eigen::Vector2d(p_.waypoints[i - 1].x_m, p_.waypoints[i - 1].y_m);
  };
  const std::size_t n_corners = p_.waypoints.size() + 1;
  const Eigen::Vector2d goal = corner(n_corners - 1);
  // Advance the segment index while the robot has passed the segment's end (projection beyond it, or
  // within the look-ahead of it); never move back.
  while (segment_ + 2 < n_corners) {
    const Eigen::Vector2d a = corner(segment_), b = corner(segment_ + 1);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? (p - a).dot(ab) / len2 : 1.0;
    if (s < 1.0 && (b - p).norm() > p_.lookahead_m) break;
    ++segment_;
  }
  const bool last_segment = segment_ + 2 >= n_corners;
  if (last_segment && (goal - p).norm() < p_.goal_tolerance_m) {
    finished_ = true;
    return cmd;
  }
  // Projection onto the current segment, and the path length left from there.
  Eigen::Vector2d a = corner(segment_), b = corner(segment_ + 1);
  Eigen::Vector2d ab = b - a;
  double s = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 1.0;
  Eigen::Vector2d q = a + s * ab;
  double remaining_m = (b - q).norm();
  for (std::size_t i = segment_ + 1; i + 1 < n_corners; ++i) remaining_m += (corner(i + 1) - corner(i)).norm();
  if (last_segment) remaining_m = (goal - p).norm();
  // Look-ahead point: walk lookahead_m along the path from the projection.
  double ahead = p_.lookahead_m;
  std::size_t seg = segment_;
  while (true) {
    const double left = (corner(seg + 1) - q).norm();
    if (left >= ahead || seg + 2 >= n_corners) {
      const Eigen::Vector2d dir = corner(seg + 1) - q;
      q = left > 0 ? Eigen::Vector2d(q + dir * std::min(1.0, ahead / left)) : q;
      break;
    }
    ahead -= left;
    q = corner(++seg);
  }
  Eigen::Vector2d d = q - p;
  if (d.norm() < 1e-9) d = goal - p;
  // Slow down over the last metre of the path (1 m/s per metre left, at least 0.1 m/s).
  const double speed = std::min(p_.speed_mps, std::max(0.1, remaining_m));
  const Eigen::Vector2d v_W = d.normalized() * speed;
  const double c = std::cos(X_WR.yaw), sn = std::sin(X_WR.yaw);
  cmd.vx_mps = c * v_W.x() + sn * v_W.y();
  cmd.vy_mps = -sn * v_W.x() + c * v_W.y();
  if (p_.face_motion) cmd.yaw_rate_radps = p_.yaw_gain_per_s * wrapToPi(std::atan2(d.y(), d.x()) - X_WR.yaw);
  return cmd;
}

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

/// The spec's parameters with `scene_file` applied and relative data paths resolved.
SceneExperimentParams parseScene(const YAML::Node& body, const Origins& origins) {
  YAML::Node merged = YAML::Clone(body);
  std::string file;
  if (body["scene_file"] && body["scene_file"].IsScalar()) file = body["scene_file"].as<std::string>();
  if (!file.empty()) {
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
    // The base on its own first, so its errors point into its own file.
    SceneExperimentParams alone;
    readParams(base.body, "", base.origins, alone);
    YAML::Node base_body = YAML::Clone(base.body);
    const std::string& replay = alone.scene.people.replay.path;
    if (!replay.empty() && replay[0] != '/')
      base_body["scene"]["people"]["replay"]["path"] = dirOf(path) + "/" + replay;
    merged["scene"] = mergeNodes(base_body["scene"], body["scene"]);
    merged["drive"] = mergeNodes(base_body["drive"], body["drive"]);
  }
  SceneExperimentParams p;
  readParams(merged, "", origins, p);
  std::string& replay = p.scene.people.replay.path;
  const bool from_base = !file.empty() && !(body["scene"] && body["scene"]["people"] &&
                                            body["scene"]["people"]["replay"] &&
                                            body["scene"]["people"]["replay"]["path"]);
  if (!replay.empty() && !from_base) replay = resolveSpecPath(origins, "scene.people.replay.path", replay);
  return p;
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

void addRuntime(MetricValues& m, const std::string& component, const std::vector<double>& samples) {
  if (samples.empty()) return;
  const auto rt = metrics::runtimeSummary(samples);
  m["runtime_" + component + "_p50_ms"] = rt.p50_ms;
  m["runtime_" + component + "_p95_ms"] = rt.p95_ms;
  m["runtime_" + component + "_max_ms"] = rt.max_ms;
}

/// The static world as JSON (truth_world.json of a recorded episode; the picture draws it).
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
  DriveController drive(p.drive);
  // Keep one second of states: enough to look up the capture-time state of any delayed detection.
  metrics::SceneStatistics stats(sim->sensors(), static_cast<std::size_t>(p.scene.physics_rate_hz) + 2);
  std::ofstream traj;
  if (p.output.write_trajectories) {
    traj.open(req.run_dir + "/trajectories.csv");
    traj << "t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,clearance_people_m\n";
  }
  const std::int64_t log_every =
      std::max<std::int64_t>(1, std::llround(p.scene.physics_rate_hz / p.output.trajectory_rate_hz));
  SensorFrame frame;
  GroundTruth truth;
  std::int64_t k = 0;
  while (!sim->done()) {
    const VelocityCommand cmd = drive.command(sim->robot().X_WR(), sim->now());
    sim->step(cmd, frame, &truth);
    stats.addStep(truth, frame);
    if (traj.is_open() && k % log_every == 0) {
      char line[256];
      double lx = NAN, ly = NAN;
      for (const auto& person : truth.people)
        if (person.is_leader) lx = person.p_W.x(), ly = person.p_W.y();
      std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", nsToSeconds(truth.t_ns),
                    truth.X_WR.x, truth.X_WR.y, truth.X_WR.yaw, lx, ly, truth.clearance_static_m,
                    truth.clearance_people_m);
      traj << line;
    }
    ++k;
  }
  MetricValues m;
  for (const auto& [name, value] : stats.toNamedValues()) m[name] = value;
  const auto& t = sim->timings();
  if (t.total_s > 0) m["realtime_factor"] = nsToSeconds(sim->now()) / t.total_s;
  if (k > 0) m["runtime_sim_step_mean_ms"] = t.total_s / static_cast<double>(k) * 1e3;
  addRuntime(m, "physics", t.physics_s);
  addRuntime(m, "lidar", t.lidar_s);
  addRuntime(m, "depth", t.depth_s);
  addRuntime(m, "detector", t.detector_s);
  addRuntime(m, "rf", t.rf_s);
  return m;
}

void SceneKind::record(const RunRequest& req, const std::string& out_dir) const {
  const SceneExperimentParams p = parseScene(req.body, req.origins);
  auto sim = makeSimulator(p, req.origins, req.seed);
  DriveController drive(p.drive);
  const std::string dir = out_dir + "/" + req.case_name;
  recorded::EpisodeInfo info;
  info.name = req.experiment + "/" + req.case_name;
  info.source = "leash SceneSimulator (leash record, variant " + req.variant + ")";
  info.seed = static_cast<std::uint64_t>(req.seed);
  info.step_ns = sim->stepNs();
  info.start_ns = sim->now();
  info.spec = toJson(p).dump(2);
  recorded::EpisodeWriter writer(dir, sim->sensors(), info);
  SensorFrame frame;
  GroundTruth truth;
  while (!sim->done()) {
    const VelocityCommand cmd = drive.command(sim->robot().X_WR(), sim->now());
    sim->step(cmd, frame, &truth);
    if (!p.output.record_depth) frame.depth.clear();
    writer.write(cmd, frame, &truth);
  }
  writer.finish();
  {
    std::ofstream w(dir + "/truth_world.json");
    w << worldJson(sim->world()).dump(1) << "\n";
    if (!w) throw InputError(dir + "/truth_world.json: cannot write");
  }
  if (p.output.picture) {
    const std::string script = std::string(LEASH_SOURCE_DIR) + "/reports/scene_figure.py";
    const ProcessResult r = runProcess({pythonInterpreter(), script, "--out", dir + "/scene.png", "--", dir});
    if (!r.ok())
      throw IncompleteOutput(dir + ": the episode is written but the scene picture was not drawn (" +
                             pythonInterpreter() + " " + script + " " + r.describe() + ")");
  }
}

}  // namespace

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
