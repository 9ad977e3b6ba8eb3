// End-to-end tests of the `leash` executable: exit codes, exact error messages, determinism across
// --jobs, failed runs, sharding, record -> recorded replay.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out;  // stdout + stderr
};

Result leash(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : env + " ") + std::string(LEASH_EXE) + " " + args + " 2>&1";
  Result r{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string fixture(const std::string& name) { return std::string(LEASH_SOURCE_DIR) + "/tests/experiments/fixtures/" + name; }

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("leash_cli_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  nlohmann::json j;
  in >> j;
  return j;
}

std::string writeSpec(const std::string& name, const std::string& text) {
  const fs::path p = tempDir("specs") / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p.string();
}

// Metric values of every case, runtime metrics removed.
std::map<std::string, nlohmann::json> deterministicMetrics(const nlohmann::json& summary) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& c : summary["cases"]) {
    nlohmann::json m = c["metrics"];
    for (auto it = m.begin(); it != m.end();) {
      const bool runtime = summary["metrics_info"][it.key()]["runtime"].get<bool>();
      it = runtime ? m.erase(it) : std::next(it);
    }
    out[c["case"].get<std::string>() + "/" + c["variant"].get<std::string>()] = m;
  }
  return out;
}

TEST(Cli, ValidateAcceptsTheFixture) {
  const Result r = leash("validate " + fixture("tiny_aoa.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("valid (4 cases x variants, 2 seeds from 1)"), std::string::npos) << r.out;
}

TEST(Cli, BadInputExitsTwoWithTheMessage) {
  Result r = leash("validate " + fixture("tiny_aoa.yaml") + " --set scenario.noise.snr=5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set scenario.noise.snr: unknown field; did you mean scenario.noise.snr_db? (case free, variant paper)\n");
  r = leash("validate " + fixture("tiny_aoa.yaml") + " --set estimator.music.num_modes=4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--set estimator.music.num_modes: "), std::string::npos) << r.out;
  r = leash("validate /nonexistent.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: /nonexistent.yaml: cannot read the spec file\n");
  const std::string bad = writeSpec("bad.yaml", "experiment: x\nkind: aoa\nscenario:\n  noise:\n    snr_db: 500\n");
  r = leash("validate " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + bad + ":5: scenario.noise.snr_db: expected a number in [-100, 200], got 500\n");
  const std::string kind = writeSpec("kind.yaml", "experiment: x\nkind: aao\n");
  r = leash("validate " + kind);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + kind + ":2: kind: unknown experiment kind 'aao'; did you mean aoa? (known: aoa, scene, follow)\n");
  r = leash("run " + fixture("tiny_aoa.yaml") + " --shard 3/2");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --shard 3/2: expected K/N with 1 <= K <= N\n");
  r = leash("frobnicate");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, BadInputLeavesNoResultsFolder) {
  const fs::path out = tempDir("never");
  const Result r = leash("run " + fixture("tiny_aoa.yaml") + " --out " + out.string() + " --set protocol.rate_hz=-1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, SameMetricsWhateverJobs) {
  const fs::path a = tempDir("jobs1"), b = tempDir("jobs2");
  Result r = leash("run " + fixture("tiny_aoa.yaml") + " --out " + a.string() + " --jobs 1");
  ASSERT_EQ(r.code, 0) << r.out;
  r = leash("run " + fixture("tiny_aoa.yaml") + " --out " + b.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto sa = readJson(a / "summary.json"), sb = readJson(b / "summary.json");
  EXPECT_EQ(sa["cases"].size(), 4u);
  EXPECT_EQ(deterministicMetrics(sa), deterministicMetrics(sb));
  EXPECT_TRUE(fs::exists(a / "results.sqlite"));
  EXPECT_TRUE(fs::exists(a / "runs/free/paper/1/aoa_estimates.csv"));
  EXPECT_TRUE(fs::exists(a / "runs/free/paper/1/run.json"));
  EXPECT_EQ(sa["cases"][0]["seed_values"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(sa["cases"][0]["metrics"]["aoa_abs_error_p95_deg"]["values"].size(), 2u);
}

TEST(Cli, FailedAndCrashedRunsAreRecordedAndTheSweepGoesOn) {
  const std::string spec = writeSpec("fail.yaml",
                                     "experiment: fail\nkind: aoa\nseeds: {start: 1, count: 2}\n"
                                     "cases:\n  ok: {}\n  bad: {}\n"
                                     "protocol: {bearing_step_deg: 180, duration_s: 1, bias_floor_step_deg: 0}\n");
  for (const std::string mode : {"", ":crash"}) {
    const fs::path out = tempDir("fail" + mode.substr(mode.empty() ? 0 : 1));
    const Result r = leash("run " + spec + " --out " + out.string(), "LEASH_FAULT_INJECT=bad/default/2" + mode);
    EXPECT_EQ(r.code, 1) << r.out;
    const auto s = readJson(out / "summary.json");
    ASSERT_EQ(s["cases"].size(), 2u);
    EXPECT_EQ(s["cases"][0]["failed_runs"], 0);
    EXPECT_EQ(s["cases"][1]["failed_runs"], 1);
    EXPECT_EQ(s["cases"][1]["seeds"], 2);
    // The failed seed has no values; the other seed of the same case has its metrics.
    const auto& values = s["cases"][1]["metrics"]["aoa_rmse_deg"]["values"];
    ASSERT_EQ(values.size(), 2u);
    EXPECT_TRUE(values[0].is_number());
    EXPECT_TRUE(values[1].is_null());
    if (mode.empty()) {
      const auto run = readJson(out / "runs/bad/default/2/run.json");
      EXPECT_EQ(run["status"], "failed");
      EXPECT_EQ(run["error"], "fault injected by LEASH_FAULT_INJECT=bad/default/2");
    } else {
      EXPECT_NE(r.out.find("leash: failed run bad/default/2: worker crashed with signal 6 (Aborted)"), std::string::npos)
          << r.out;
    }
  }
}

TEST(Cli, CorruptRecordingIsBadInputNotAFailedRun) {
  const fs::path dir = tempDir("corrupt");
  fs::create_directories(dir);
  const std::string shipped = std::string(LEASH_SOURCE_DIR) + "/datasets/recorded/data/aoa_demo_open_space";
  fs::copy_file(shipped + ".sigmf-meta", dir / "r.sigmf-meta");
  fs::copy_file(shipped + ".sigmf-data", dir / "r.sigmf-data");
  fs::resize_file(dir / "r.sigmf-data", fs::file_size(dir / "r.sigmf-data") - 3);
  const fs::path out = tempDir("corrupt_out");
  const Result r = leash("run " + std::string(LEASH_SOURCE_DIR) + "/experiments/specs/aoa_recorded.yaml --out " +
                         out.string() + " --set source.path=" + (dir / "r.sigmf-meta").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + (dir / "r.sigmf-data").string() +
                       ": truncated: 3932157 bytes is not a whole number of samples (2 channels x 4 bytes of ci16_le = "
                       "8 bytes per sample index) (case recording, variant paper)\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ShardsPartitionTheRuns) {
  const fs::path s1 = tempDir("shard1"), s2 = tempDir("shard2");
  ASSERT_EQ(leash("run " + fixture("tiny_aoa.yaml") + " --out " + s1.string() + " --shard 1/2 --set protocol.bias_floor_step_deg=0").code, 0);
  ASSERT_EQ(leash("run " + fixture("tiny_aoa.yaml") + " --out " + s2.string() + " --shard 2/2 --set protocol.bias_floor_step_deg=0").code, 0);
  const auto a = readJson(s1 / "summary.json"), b = readJson(s2 / "summary.json");
  EXPECT_EQ(a["context"]["shard"], "1/2");
  std::set<std::string> runs;
  int total = 0;
  for (const auto* s : {&a, &b})
    for (const auto& c : (*s)["cases"])
      for (const auto& seed : c["seed_values"]) {
        runs.insert(c["case"].get<std::string>() + c["variant"].get<std::string>() + std::to_string(seed.get<int>()));
        ++total;
      }
  EXPECT_EQ(total, 8);
  EXPECT_EQ(runs.size(), 8u);
}

TEST(Cli, ListPrintsRegistries) {
  const Result r = leash("list");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"aoa ", "music", "plain_music", "aoa_abs_error_p95_deg", "runtime_<component>_{p50,p95,max}_ms"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const Result f = leash("list --fields aoa");
  EXPECT_EQ(f.code, 0);
  EXPECT_NE(f.out.find("scenario.noise.snr_db"), std::string::npos);
}

TEST(Cli, FieldDocsInTheRepositoryAreCurrent) {
  // docs/spec_fields_<kind>.md are generated; regenerate with
  // `leash list --fields KIND > docs/spec_fields_KIND.md`.
  for (const std::string kind : {"aoa", "scene"}) {
    const Result r = leash("list --fields " + kind);
    ASSERT_EQ(r.code, 0);
    std::ifstream in(std::string(LEASH_SOURCE_DIR) + "/docs/spec_fields_" + kind + ".md");
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(r.out, doc) << "docs/spec_fields_" << kind << ".md is stale: regenerate it with leash list --fields "
                          << kind;
  }
}

TEST(Cli, RecordThenReplayScoresTheRecording) {
  const fs::path rec = tempDir("rec"), out = tempDir("replay");
  Result r = leash("record " + fixture("tiny_aoa.yaml") + " --out " + rec.string() + " --case free");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(rec / "free.sigmf-meta"));
  r = leash("run " + fixture("tiny_aoa.yaml") + " --out " + out.string() + " --set source.type=recorded --set source.path=" +
            (rec / "free.sigmf-meta").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = readJson(out / "summary.json");
  const auto& m = s["cases"][0]["metrics"];
  EXPECT_EQ(m["aoa_estimates"]["mean"], 30.0);  // 3 bearings x 2 s x 5 Hz
  EXPECT_LT(m["aoa_abs_error_p95_deg"]["mean"].get<double>(), 10.0);
  EXPECT_GT(m["aoa_realtime_factor"]["mean"].get<double>(), 100.0);
}

}  // namespace
