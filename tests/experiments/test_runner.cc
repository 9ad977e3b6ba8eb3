// The runner: the progress bar's counts, run folder names, validation of large sweeps.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/experiments/runner.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

fs::path runnerTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("leash_runner_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// stderr of `f()` (file descriptor 2, so that what forked children inherit is captured too).
template <class F>
std::string captureStderr(F f) {
  const fs::path file = runnerTempDir("stderr.txt");
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  FILE* sink = std::fopen(file.c_str(), "w");
  ::dup2(::fileno(sink), STDERR_FILENO);
  f();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(sink);
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// With --jobs 2, every update of the bar after the first runs are reaped counts the two workers that
// run from then on (it said "1 running" when it counted between reaping one and starting the next).
TEST(Runner, ProgressBarCountsEveryRunningWorker) {
  const fs::path spec_file = runnerTempDir("progress.yaml");
  std::ofstream(spec_file) << "experiment: progress\nkind: aoa\nseeds: {start: 1, count: 6}\n"
                              "protocol: {bearing_step_deg: 180, duration_s: 0.4, bias_floor_step_deg: 0, "
                              "write_estimates: false}\n";
  const Spec spec = loadSpec(spec_file.string(), {});
  RunOptions options;
  options.out_dir = runnerTempDir("progress_out").string();
  options.jobs = 2;
  options.progress = 1;
  std::ostringstream out;
  int code = -1;
  const std::string err = captureStderr([&] { code = runSpec(spec, KindRegistry::builtin(), options, out); });
  EXPECT_EQ(code, 0) << err;
  const std::regex update(R"(\] (\d+)/6 runs  (\d+) failed  (\d+) running)");
  int updates = 0;
  for (auto it = std::sregex_iterator(err.begin(), err.end(), update); it != std::sregex_iterator(); ++it) {
    const int done = std::stoi((*it)[1]), running = std::stoi((*it)[3]);
    EXPECT_EQ(running, std::min(2, 6 - done)) << "after " << done << " runs:\n" << err;
    ++updates;
  }
  EXPECT_EQ(updates, 7) << err;  // the start and one per finished run
}

TEST(Runner, SafeNamesStayInsideTheirFolder) {
  EXPECT_EQ(safeName("snr_10db"), "snr_10db");
  EXPECT_EQ(safeName("a b/c"), "a_b_c");
  EXPECT_EQ(safeName(".."), "_..");
  EXPECT_EQ(safeName("."), "_.");
  EXPECT_EQ(safeName(""), "_");
  EXPECT_EQ(safeName("caf\xc3\xa9"), "caf__");
}

// Cases named ".." would put their runs outside runs/: their folder is "_..".
TEST(Runner, ADotDotCaseRunsInsideRuns) {
  const fs::path spec_file = runnerTempDir("dots.yaml");
  std::ofstream(spec_file) << "experiment: dots\nkind: aoa\ncases:\n  '..': {}\n"
                              "protocol: {bearing_step_deg: 180, duration_s: 0.4, bias_floor_step_deg: 0}\n";
  RunOptions options;
  options.out_dir = runnerTempDir("dots_out").string();
  options.progress = 0;
  std::ostringstream out;
  std::string err;
  int code = -1;
  err = captureStderr([&] { code = runSpec(loadSpec(spec_file.string(), {}), KindRegistry::builtin(), options, out); });
  EXPECT_EQ(code, 0) << err;
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "runs" / "_.." / "default" / "1" / "run.json"));
  EXPECT_FALSE(fs::exists(fs::path(options.out_dir) / "default"));
}

// Validation keeps no resolved body per case, and each case costs the same whatever their number.
TEST(Runner, ValidatedCasesCarryTheirOverrides) {
  const fs::path spec_file = runnerTempDir("sweep.yaml");
  std::ofstream(spec_file) << "experiment: s\nkind: aoa\nvariants: {a: {}, b: {set: {estimator.type: plain_music}}}\n"
                              "cases:\n  s: {sweep: {path: scenario.noise.snr_db, values: [0, 5, 10]}}\n";
  const Spec spec = loadSpec(spec_file.string(), {"protocol.duration_s=1"});
  const auto cases = validateSpec(spec, KindRegistry::builtin());
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[3].case_name, "s_5");
  EXPECT_EQ(cases[3].variant, "b");
  EXPECT_EQ(cases[3].case_index, 1u);
  EXPECT_EQ(cases[3].params, nlohmann::json({{"scenario.noise.snr_db", 5}, {"estimator.type", "plain_music"},
                                             {"protocol.duration_s", 1}}));
  const ResolvedCase rc = resolveCase(spec, cases[3].case_index, cases[3].variant);
  EXPECT_EQ(rc.body["estimator"]["type"].as<std::string>(), "plain_music");
  EXPECT_EQ(rc.origins.locate("scenario.noise.snr_db"), spec_file.string() + ":5");
}

}  // namespace
}  // namespace leash::experiments
