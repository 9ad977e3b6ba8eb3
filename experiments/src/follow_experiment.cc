#include "leash/experiments/follow_experiment.h"

#include <malloc.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "leash/core/error.h"
#include "leash/experiments/components.h"
#include "leash/experiments/episode_loop.h"
#include "leash/experiments/kind.h"
#include "leash/experiments/observers.h"
#include "leash/experiments/scene_experiment.h"
#include "leash/metrics/runtime_metrics.h"
#include "leash/recorded/episode.h"
#include "leash/sim/scene_simulator.h"

namespace leash::experiments {

void FollowSourceParams::validate() const {
  params::checkFields(*this);
  if (type == Type::kRecorded && path.empty())
    throw ParamError("path", "required when type is recorded (an episode folder)");
  if (type == Type::kRos1Bag && path.empty()) throw ParamError("path", "required when type is ros1_bag (a ROS1 bag)");
}

namespace {

/// The mean of the planner's obstacleCellsUsed() over the calls where it used a map.
class ObstacleCellsObserver final : public StepObserver {
 public:
  void onStep(const StepRecord& step) override {
    if (!step.pipeline.plannerRan() || !step.pipeline.planner()) return;
    const int cells = step.pipeline.planner()->obstacleCellsUsed();
    if (cells < 0) return;
    sum_ += cells;
    ++calls_;
  }
  /// False if no call used a map.
  bool any() const { return calls_ > 0; }
  double mean() const { return calls_ > 0 ? sum_ / static_cast<double>(calls_) : 0.0; }

 private:
  double sum_ = 0.0;
  std::int64_t calls_ = 0;
};

FollowExperimentParams parseFollow(const YAML::Node& body, const Origins& origins) {
  return readSceneBased<FollowExperimentParams>(body, origins, {"scene"});
}

/// A ROS1 bag imported (recorded::importRos1Bag) into a temporary episode folder, replayed from there;
/// the folder is removed with the source.
class ImportedBag final : public Source {
 public:
  /// Throws InputError for a bag the importer cannot use (its message names the bag), std::runtime_error
  /// if no temporary folder can be made.
  ImportedBag(const std::string& bag, const recorded::Ros1ImportOptions& options) {
    std::string pattern = (std::filesystem::temp_directory_path() / "leash_bag_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder for " + bag);
    dir_ = pattern;
    try {
      recorded::importRos1Bag(bag, options, dir_ + "/episode");
      episode_ = std::make_unique<recorded::RecordedEpisode>(dir_ + "/episode");
    } catch (...) {
      removeDir();
      throw;
    }
  }
  ~ImportedBag() override {
    episode_.reset();
    removeDir();
  }
  ImportedBag(const ImportedBag&) = delete;
  ImportedBag& operator=(const ImportedBag&) = delete;
  const SensorSuite& sensors() const override { return episode_->sensors(); }
  TimeNs stepNs() const override { return episode_->stepNs(); }
  TimeNs now() const override { return episode_->now(); }
  bool done() const override { return episode_->done(); }
  bool closedLoop() const override { return false; }
  bool hasGroundTruth() const override { return false; }
  void step(const VelocityCommand& command, SensorFrame& frame, GroundTruth* truth) override {
    episode_->step(command, frame, truth);
  }

 private:
  void removeDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string dir_;
  std::unique_ptr<recorded::RecordedEpisode> episode_;
};

/// The source of a run: the simulator with the run's seed, the recorded episode, or the imported bag.
std::unique_ptr<Source> makeSource(const FollowExperimentParams& p, const Origins& origins, std::int64_t seed) {
  if (p.source.type == FollowSourceParams::Type::kRecorded)
    return std::make_unique<recorded::RecordedEpisode>(resolveSpecPath(origins, "source.path", p.source.path));
  if (p.source.type == FollowSourceParams::Type::kRos1Bag)
    return std::make_unique<ImportedBag>(resolveSpecPath(origins, "source.path", p.source.path), p.source.ros1);
  try {
    return std::make_unique<sim::SceneSimulator>(p.scene, static_cast<std::uint64_t>(seed));
  } catch (const ParamError& e) {
    const ParamError full = e.prefixed("scene");
    throw InputError(formatError(origins.locate(full.field()), full.field(), full.message()));
  }
}

/// Builds the component chosen at `field` (e.g. "pipeline.tracker"); a ParamError or a setup it cannot
/// run with is bad input at that field.
template <class I>
std::unique_ptr<I> build(const ComponentChoice<I>& choice, const ComponentContext& context, const Origins& origins,
                         const std::string& field) {
  try {
    return registry<I>().make(choice, context);
  } catch (const ParamError& e) {
    const ParamError full = e.prefixed(field + "." + choice.type);
    throw InputError(formatError(origins.locate(full.field()), full.field(), full.message()));
  } catch (const std::invalid_argument& e) {
    throw InputError(formatError(origins.locate(field), field, e.what()));
  }
}

struct BuiltPipeline {
  std::unique_ptr<pipeline::Pipeline> pipeline;
  navigation::SetPointGeometry geometry;
};

BuiltPipeline buildPipeline(const FollowExperimentParams& p, const SensorSuite& suite, std::int64_t seed,
                            const Origins& origins) {
  ComponentContext context;
  context.suite = suite;
  context.seed = static_cast<std::uint64_t>(seed);
  auto follow = build(p.pipeline.follow, context, origins, "pipeline.follow");
  BuiltPipeline out;
  out.geometry = follow->geometry();
  out.pipeline = std::make_unique<pipeline::Pipeline>(build(p.pipeline.tracker, context, origins, "pipeline.tracker"),
                                                      std::move(follow),
                                                      build(p.pipeline.planner, context, origins, "pipeline.planner"),
                                                      p.pipeline.rates);
  return out;
}

metrics::FollowScoring scoringOf(const FollowExperimentParams& p, const navigation::SetPointGeometry& g) {
  metrics::FollowScoring s;
  s.set_distance_m = g.distance_m;
  s.set_angle_deg = g.angle_deg;
  s.moving_speed_mps = g.moving_speed_mps;
  s.out_of_range_m = p.scoring.out_of_range_m;
  s.success_radius_m = p.scoring.success_radius_m;
  s.aoa_gate_deg = p.scoring.aoa_gate_deg;
  s.intimate_distance_m = p.scoring.intimate_distance_m;
  s.stuck_speed_mps = p.scoring.stuck_speed_mps;
  s.stuck_distance_m = p.scoring.stuck_distance_m;
  s.jerk_period_s = p.scoring.jerk_period_s;
  return s;
}

void addRuntimes(MetricValues& m, const std::vector<std::pair<std::string, const std::vector<double>*>>& series) {
  for (const auto& [component, samples] : series)
    if (!samples->empty())
      for (const auto& [name, value] : metrics::toNamedValues(metrics::runtimeSummary(*samples), component)) m[name] = value;
}

/// world.json of a run (the static world, for the report's path figures): the simulator's world, or
/// the episode's truth_world.json when it has one.
void writeWorld(const Source& source, const FollowExperimentParams& p, const RunRequest& req) {
  const std::string out = req.run_dir + "/world.json";
  if (const auto* sim = dynamic_cast<const sim::SceneSimulator*>(&source)) {
    std::ofstream w(out);
    w << worldJson(sim->world()).dump(1) << "\n";
    if (!w) throw InputError(out + ": cannot write");
    return;
  }
  if (p.source.type != FollowSourceParams::Type::kRecorded) return;  // a bag has no world
  const std::string recorded = resolveSpecPath(req.origins, "source.path", p.source.path) + "/truth_world.json";
  std::error_code ec;
  if (std::filesystem::exists(recorded)) std::filesystem::copy_file(recorded, out, ec);
}

class FollowKind final : public ExperimentKind {
 public:
  std::string name() const override { return "follow"; }
  std::string description() const override {
    return "the leader-following pipeline (tracker, follow set-point, planner) in closed loop with a simulated scene "
           "or open loop on a recorded episode: following, collision, AoA, tracking and runtime metrics from the "
           "ground truth";
  }
  nlohmann::json validate(const YAML::Node& body, const Origins& origins) const override {
    const FollowExperimentParams p = parseFollow(body, origins);
    const auto source = makeSource(p, origins, 0);  // opens the replay or the episode
    (void)buildPipeline(p, source->sensors(), 0, origins);  // the components accept the suite
    return toJson(p);
  }
  MetricValues run(const RunRequest& req) const override;
  void record(const RunRequest& req, const std::string& out_dir) const override;
  std::vector<FieldDoc> fields() const override { return describeFields<FollowExperimentParams>(""); }
};

MetricValues FollowKind::run(const RunRequest& req) const {
  // As the scene kind: large per-step buffers stay on the heap (no mmap page faults in the CPU times).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const FollowExperimentParams p = parseFollow(req.body, req.origins);
  auto source = makeSource(p, req.origins, req.seed);
  const SensorSuite& suite = source->sensors();
  BuiltPipeline built = buildPipeline(p, suite, req.seed, req.origins);
  SceneStatisticsObserver scene_stats(suite, source->stepNs());
  const std::size_t history = pipelineHistorySteps(suite, source->stepNs(), p.pipeline.rates);
  FollowStatisticsObserver follow_stats(suite, history, scoringOf(p, built.geometry));
  ObstacleCellsObserver cells;
  metrics::TrackingScoring tracking_scoring;
  tracking_scoring.update_period_s = 1.0 / p.pipeline.rates.tracker_hz;
  tracking_scoring.identity_radius_m = p.scoring.identity_radius_m;
  tracking_scoring.wrong_lock_min_s = p.scoring.wrong_lock_min_s;
  TrackingStatisticsObserver tracking_stats(tracking_scoring);
  TrackLog tracks(tracking_scoring.update_period_s, p.output.write_logs ? req.run_dir + "/tracks.csv" : "");
  std::vector<StepObserver*> observers{&scene_stats, &follow_stats, &cells, &tracking_stats, &tracks};
  std::unique_ptr<ScanPointsLog> scan_points;
  if (p.output.write_logs && p.output.scan_points_period_s > 0 && suite.has_lidar) {
    scan_points = std::make_unique<ScanPointsLog>(req.run_dir + "/scan_points.csv", suite, p.output.scan_points_period_s);
    observers.push_back(scan_points.get());
  }
  std::unique_ptr<TrajectoryLog> trajectories;
  std::unique_ptr<PeopleLog> people;
  std::unique_ptr<EstimateLog> estimates;
  std::unique_ptr<PlannerLog> planner_log;
  if (p.output.write_logs) {
    const double step_s = nsToSeconds(source->stepNs());
    const std::int64_t every_steps = std::llround(1.0 / (p.output.trajectory_rate_hz * step_s));
    trajectories = std::make_unique<TrajectoryLog>(req.run_dir + "/trajectories.csv", every_steps);
    people = std::make_unique<PeopleLog>(req.run_dir + "/people.csv", every_steps);
    observers.push_back(people.get());
    estimates = std::make_unique<EstimateLog>(req.run_dir, suite, history, p.scoring.identity_radius_m);
    observers.push_back(trajectories.get());
    planner_log = std::make_unique<PlannerLog>(req.run_dir, p.output.planner_cells_period_s);
    observers.push_back(estimates.get());
    observers.push_back(planner_log.get());
  }
  if (p.output.write_logs) writeWorld(*source, p, req);
  const TimeNs start = source->now();
  runEpisode(*source, *built.pipeline, observers);
  const double simulated_s = nsToSeconds(source->now() - start);

  MetricValues m;
  if (source->hasGroundTruth()) {
    const auto scene = scene_stats.statistics().toNamedValues();
    int collisions = 0;
    for (const auto& [name, value] : scene) {
      m[name] = value;
      if (name == "collisions_static" || name == "collisions_people") collisions += static_cast<int>(value);
    }
    for (const auto& [name, value] : follow_stats.statistics().toNamedValues(collisions)) m[name] = value;
    for (const auto& [name, value] : tracking_stats.statistics().toNamedValues()) m[name] = value;
  } else {
    req.warn("the episode has no ground truth: only the tracker's own tracks (track_count, ...) and runtime "
             "metrics are reported");
    for (const auto& [name, value] : tracks.segments().toNamedValues()) m[name] = value;
  }
  if (cells.any()) m["obstacle_cells_mean"] = cells.mean();
  if (!source->closedLoop()) req.warn("open loop on a recording: the pipeline's commands were not applied");
  const pipeline::PipelineTimings& t = built.pipeline->timings();
  addRuntimes(m, t.perComponent());
  double cpu_s = t.total_s;
  if (const auto* sim = dynamic_cast<const sim::SceneSimulator*>(source.get())) {
    addRuntimes(m, sim->timings().perComponent());
    cpu_s += sim->timings().total_s;
  }
  if (simulated_s > 0) m["runtime_pipeline_cores"] = t.total_s / simulated_s;
  if (simulated_s > 0 && built.pipeline->planner() && !t.planner_s.empty()) {
    double planner_s = 0.0;
    for (const double s : t.planner_s) planner_s += s;
    m["runtime_navigation_cores"] = planner_s / simulated_s;
  }
  if (cpu_s > 0) m["realtime_factor"] = simulated_s / cpu_s;
  return m;
}

void FollowKind::record(const RunRequest& req, const std::string& out_dir) const {
  const FollowExperimentParams p = parseFollow(req.body, req.origins);
  if (p.source.type != FollowSourceParams::Type::kSim)
    throw InputError("leash record: case " + req.case_name + " replays a recording; only the simulator can be recorded");
  sim::SceneSimulator sim(p.scene, static_cast<std::uint64_t>(req.seed));
  BuiltPipeline built = buildPipeline(p, sim.sensors(), req.seed, req.origins);
  const std::string dir = out_dir + "/" + req.case_name;
  recorded::EpisodeInfo info;
  info.name = req.experiment + "/" + req.case_name;
  info.source = "leash SceneSimulator, follow pipeline (leash record, variant " + req.variant + ")";
  info.seed = static_cast<std::uint64_t>(req.seed);
  info.step_ns = sim.stepNs();
  info.start_ns = sim.now();
  info.spec = toJson(p).dump(2);
  EpisodeRecorder recorder(dir, sim.sensors(), info, p.output.record_depth);
  runEpisode(sim, *built.pipeline, {&recorder});
  recorder.finish();
  finishSceneRecording(sim, dir, p.output.picture);
}

}  // namespace

std::unique_ptr<ExperimentKind> makeFollowKind() { return std::make_unique<FollowKind>(); }

}  // namespace leash::experiments
