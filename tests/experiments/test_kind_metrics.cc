// What the experiment kinds report, run in process on short specs: the metrics that must appear (or
// must not) and the warnings a run gives when it skips or cannot score something.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/experiments/kind.h"
#include "leash/experiments/spec.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

struct RunOutput {
  MetricValues metrics;
  std::vector<std::string> warnings;
};

fs::path kindTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("leash_kind_metrics_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunRequest kindRequestFor(const std::string& spec_file, const std::vector<std::string>& sets, const fs::path& dir) {
  const Spec spec = loadSpec(spec_file, sets);
  const ResolvedCase c = resolveCases(spec).front();
  RunRequest req;
  req.experiment = spec.experiment;
  req.case_name = c.case_name;
  req.variant = c.variant;
  req.seed = spec.seeds.start;
  req.body = c.body;
  req.origins = c.origins;
  req.run_dir = dir.string();
  return req;
}

/// Runs the first case of `spec_file` (relative to the source tree) with `sets`, in this process.
RunOutput runFirstCase(const std::string& spec_file, const std::vector<std::string>& sets, const std::string& name) {
  const std::string path = std::string(LEASH_SOURCE_DIR) + "/" + spec_file;
  RunRequest req = kindRequestFor(path, sets, kindTempDir(name));
  RunOutput out;
  req.warnings = &out.warnings;
  const KindRegistry kinds = KindRegistry::builtin();
  out.metrics = kinds.get(loadSpec(path, sets).kind, "test").run(req);
  return out;
}

// The regression: SceneStatistics kept one second of states, so a detector slower than that was never
// scored (sim_leader_detected_rate was absent).
TEST(SceneKindMetrics, LateDetectionsAreStillScored) {
  const std::vector<std::string> base{"scene.duration_s=8", "output.write_trajectories=false", "scene.lidar.enabled=false"};
  std::vector<std::string> slow = base;
  slow.push_back("scene.detector.latency_s=3");
  const RunOutput fast_run = runFirstCase("experiments/specs/scenes/obstacle_course.yaml", base, "fast");
  const RunOutput slow_run = runFirstCase("experiments/specs/scenes/obstacle_course.yaml", slow, "slow");
  ASSERT_EQ(fast_run.metrics.count("sim_leader_detected_rate"), 1u);
  ASSERT_EQ(slow_run.metrics.count("sim_leader_detected_rate"), 1u);
  EXPECT_GT(slow_run.metrics.at("sim_leader_detected_rate"), 0.5);
  // Per-call times of every simulated component, under the names the runtime helpers build.
  for (const char* name : {"runtime_physics_p50_ms", "runtime_depth_p95_ms", "runtime_detector_max_ms", "runtime_rf_p50_ms"})
    EXPECT_EQ(fast_run.metrics.count(name), 1u) << name;
  EXPECT_EQ(fast_run.metrics.count("runtime_lidar_p50_ms"), 0u);  // switched off: no calls, no metric
}

// The noise-only bound is reported where its model holds, and not beside multipath (where it read
// 2e-4 deg and a ratio of 67,143 in aoa_paper's wall cases).
TEST(AoaKindMetrics, TheBoundOnlyWhereItsModelHolds) {
  const std::vector<std::string> shorter{"protocol.duration_s=1", "protocol.bearing_step_deg=120",
                                         "protocol.bias_floor_step_deg=0", "protocol.write_estimates=false"};
  const RunOutput ideal = runFirstCase("experiments/specs/aoa_crb.yaml", shorter, "crb");
  EXPECT_EQ(ideal.metrics.count("aoa_crb_deg"), 1u);
  EXPECT_EQ(ideal.metrics.count("aoa_rmse_over_crb"), 1u);
  EXPECT_EQ(ideal.metrics.count("aoa_snapshot_snr_db"), 1u);
  std::vector<std::string> walled = shorter;
  walled.push_back("scenario.walls=[{distance_m: 0.5, azimuth_deg: 90}]");
  const RunOutput wall = runFirstCase("experiments/specs/aoa_crb.yaml", walled, "crb_wall");
  EXPECT_EQ(wall.metrics.count("aoa_crb_deg"), 0u);
  EXPECT_EQ(wall.metrics.count("aoa_rmse_over_crb"), 0u);
  EXPECT_EQ(wall.metrics.count("aoa_snapshot_snr_db"), 1u);  // the configuration is still described
  const RunOutput paper = runFirstCase("experiments/specs/aoa_paper.yaml", shorter, "paper");
  EXPECT_EQ(paper.metrics.count("aoa_rmse_over_crb"), 0u);
  EXPECT_EQ(paper.metrics.at("aoa_valid_rate"), 1.0);
  EXPECT_EQ(paper.metrics.at("aoa_estimates"), 15.0);  // 3 bearings x 1 s x 5 Hz, every call counted
  EXPECT_TRUE(paper.warnings.empty());
}

// An episode's SigMF holds back-to-back cycles without spatial:emitter_bearing: the run says that it
// skipped cycles and scored nothing, instead of reporting a partial result without a word.
TEST(AoaKindMetrics, ARecordingWithoutTruthAndSkippedCyclesSaysSo) {
  const fs::path episodes = kindTempDir("episode");
  RunRequest rec = kindRequestFor(std::string(LEASH_SOURCE_DIR) + "/experiments/specs/scenes/obstacle_course.yaml",
                              {"scene.duration_s=1.5", "output.picture=false", "output.record_depth=false"}, episodes);
  KindRegistry::builtin().get("scene", "test").record(rec, episodes.string());
  const fs::path meta = episodes / rec.case_name / "aoa.sigmf-meta";
  ASSERT_TRUE(fs::exists(meta)) << meta;
  const RunOutput out = runFirstCase("experiments/specs/aoa_recorded.yaml", {"source.path=" + meta.string()}, "rec");
  ASSERT_EQ(out.warnings.size(), 2u);
  EXPECT_NE(out.warnings[0].find("th cycle and skips the rest (set protocol.rate_hz to"), std::string::npos)
      << out.warnings[0];
  EXPECT_NE(out.warnings[1].find("no estimate could be scored: no capture of the recording carries "
                                 "spatial:emitter_bearing"),
            std::string::npos)
      << out.warnings[1];
  EXPECT_GT(out.metrics.at("aoa_estimates"), 0.0);
  EXPECT_EQ(out.metrics.count("aoa_abs_error_p95_deg"), 0u);
}

}  // namespace
}  // namespace leash::experiments
