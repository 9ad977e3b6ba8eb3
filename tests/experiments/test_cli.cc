// End-to-end tests of the `leash` executable: exit codes, exact error messages, determinism across
// --jobs, failed runs, sharding, record -> recorded replay, hostile folder names, the limits of the
// spec layer. The executable is started from an argument vector (no shell), as leash starts its
// scripts.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "leash/experiments/kind.h"
#include "leash/experiments/process.h"

namespace fs = std::filesystem;
namespace ex = leash::experiments;

namespace {

struct Result {
  int code;
  std::string out;  // stdout + stderr
  long max_rss_kb;
};

Result leash(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
             const std::string& cwd = "") {
  std::vector<std::string> argv{LEASH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  ex::ProcessOptions o;
  o.capture_stdout = true;
  o.merge_stderr = true;
  o.env = env;
  o.cwd = cwd;
  const ex::ProcessResult r = ex::runProcess(argv, o);
  return {r.started && r.signal == 0 ? r.exit_code : -1, r.output, r.max_rss_kb};
}

std::string source(const std::string& rel) { return std::string(LEASH_SOURCE_DIR) + "/" + rel; }
std::string fixture(const std::string& name) { return source("tests/experiments/fixtures/" + name); }
const std::string kTiny = fixture("tiny_aoa.yaml");

fs::path cliTempDir(const std::string& name) {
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
  const fs::path p = cliTempDir("specs") / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p.string();
}

std::string readTextFile(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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

// A spec of one quick run, for the tests of what comes after a run (report).
std::string miniSpec() {
  const fs::path p = fs::temp_directory_path() / ("leash_cli_" + std::to_string(getpid())) / "mini.yaml";
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "experiment: mini\nkind: aoa\nprotocol: {bearing_step_deg: 180, duration_s: 0.4, "
                      "bias_floor_step_deg: 0}\n";
  return p.string();
}
const std::vector<std::string> kQuick{"--no-progress"};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Cli, ValidateAcceptsTheFixture) {
  const Result r = leash({"validate", kTiny});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("valid (4 cases x variants, 2 seeds from 1)"), std::string::npos) << r.out;
}

TEST(Cli, BadInputExitsTwoWithTheMessage) {
  Result r = leash({"validate", kTiny, "--set", "scenario.noise.snr=5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set scenario.noise.snr: unknown field; did you mean scenario.noise.snr_db? (case free, variant paper)\n");
  r = leash({"validate", kTiny, "--set", "estimator.music.num_modes=4"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--set estimator.music.num_modes: "), std::string::npos) << r.out;
  r = leash({"validate", "/nonexistent.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: /nonexistent.yaml: cannot read the spec file\n");
  const std::string bad = writeSpec("bad.yaml", "experiment: x\nkind: aoa\nscenario:\n  noise:\n    snr_db: 500\n");
  r = leash({"validate", bad});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + bad + ":5: scenario.noise.snr_db: expected a number in [-100, 200], got 500\n");
  const std::string kind_spec = writeSpec("kind.yaml", "experiment: x\nkind: aao\n");
  std::string known;
  const ex::KindRegistry kinds = ex::KindRegistry::builtin();
  for (const auto* k : kinds.all()) known += (known.empty() ? "" : ", ") + k->name();
  r = leash({"validate", kind_spec});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + kind_spec + ":2: kind: unknown experiment kind 'aao'; did you mean aoa? (known: " + known + ")\n");
  r = leash({"run", kTiny, "--shard", "3/2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --shard 3/2: expected K/N with 1 <= K <= N\n");
}

// Usage errors of the command line: each names what was given and what is expected.
TEST(Cli, UsageErrorsSayWhatIsExpected) {
  // The commands as `leash --help` lists them (CLI11's "Subcommands:" section), so that the test does not
  // keep its own copy of the list.
  std::string commands;
  {
    std::istringstream help(leash({"--help"}).out);
    bool in_list = false;
    for (std::string line; std::getline(help, line);) {
      if (line == "Subcommands:") {
        in_list = true;
      } else if (in_list && line.rfind("  ", 0) == 0) {
        commands += (commands.empty() ? "" : ", ") + line.substr(2, line.find(' ', 2) - 2);
      } else if (in_list) {
        break;
      }
    }
  }
  EXPECT_EQ(commands.rfind("run, validate, ", 0), 0u) << commands;
  Result r = leash({"bogus"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: unknown command 'bogus'; the commands are " + commands + " (leash --help)\n");
  r = leash({"rnu", kTiny});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: unknown command 'rnu'; did you mean run?; the commands are " + commands + " (leash --help)\n");
  r = leash({});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: a command is required: " + commands + " (leash --help)\n");
  for (const std::string jobs : {"-1", "0", "1025", "two", "99999999999999999999"}) {
    r = leash({"run", kTiny, "--jobs", jobs});
    EXPECT_EQ(r.code, 2) << jobs;
    EXPECT_EQ(r.out, "leash: --jobs " + jobs +
                         ": expected an integer in [1, 1024] (worker processes at once; without --jobs: one per online core)\n");
  }
  r = leash({"validate", fs::temp_directory_path().string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + fs::temp_directory_path().string() + ": is a directory, not a spec file (YAML)\n");
  const std::string seed = writeSpec("seed.yaml", "experiment: x\nkind: aoa\nseed: 3\n");
  r = leash({"validate", seed});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + seed + ":3: seed: unknown field; did you mean seeds?\n");
  r = leash({"validate", kTiny, "--set", "seed=3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set seed: unknown field; did you mean seeds?\n");
  const std::string far = writeSpec("far.yaml", "experiment: x\nkind: aoa\nzzzzzzzz: 3\n");
  r = leash({"validate", far});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + far + ":3: zzzzzzzz: unknown field; valid fields here: experiment, kind, description, "
                                     "seeds, variants, cases, gate, source, scenario, estimator, protocol\n");
  const std::string per_case = writeSpec("percase.yaml", "experiment: x\nkind: aoa\ncases:\n  a: {set: {seeds.count: 2}}\n");
  r = leash({"validate", per_case});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + per_case +
                       ":4: seeds: a case or variant sets only the kind's sections (source, scenario, estimator, protocol)\n");
  const fs::path nocase = cliTempDir("nocase");
  r = leash({"record", kTiny, "--out", nocase.string(), "--case", "fre"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --case fre: no such case in " + kTiny + "; did you mean free? (cases: free, wall)\n");
  EXPECT_FALSE(fs::exists(nocase));
}

// --set paths and values, seeds and run counts beyond the limits: bad input, exit 2.
TEST(Cli, OverridesAndSeedsBeyondTheirRanges) {
  Result r = leash({"validate", kTiny, "--set", "scenario.walls[x]=1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set scenario.walls[x]: 'walls[x]': a list index is a non-negative integer in brackets, e.g. walls[0]\n");
  r = leash({"validate", kTiny, "--set", "scenario.walls[-1]=1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set scenario.walls[-1]: 'walls[-1]': a list index is a non-negative integer in brackets, e.g. walls[0]\n");
  r = leash({"run", kTiny, "--seeds", "9223372036854775807:2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --seeds 9223372036854775807:2: the last seed, START + COUNT - 1, must be <= 9223372036854775807\n");
  r = leash({"run", kTiny, "--seeds", "1000001"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --seeds 1000001: at most 1000000 seeds, got 1000001\n");
  r = leash({"run", kTiny, "--seeds", "300000"});  // 4 (case, variant) pairs x 300000 seeds
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + kTiny + ": 4 (case, variant) pairs x 300000 seeds is more than 1000000 runs, the limit for a spec\n");
  const std::string many = writeSpec("many.yaml", "experiment: x\nkind: aoa\nseeds: {start: 1, count: 1000000000000}\n");
  r = leash({"validate", many});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + many + ":3: seeds.count: expected an integer in [1, 1000000], got 1000000000000\n");
  r = leash({"validate", kTiny, "--set", "protocol.duration_s=1e300"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set protocol.duration_s: 3 positions x 5e+300 cycles each (duration_s x rate_hz) is more "
                   "than 1e+07 AoA cycles, the limit for one run (case free, variant paper)\n");
  r = leash({"validate", kTiny, "--set", "protocol.duration_s=.inf"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set protocol.duration_s: expected a number > 0, got inf (case free, variant paper)\n");
  r = leash({"validate", kTiny, "--set", "protocol.bearing_step_deg=1e-6"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set protocol.bearing_step_deg: expected at most 36000 beacon positions, got 3.6e+08 "
                   "(bearing_step_deg 1e-06) (case free, variant paper)\n");
  r = leash({"validate", kTiny, "--set", "protocol.bias_floor_step_deg=1e-300"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set protocol.bias_floor_step_deg: expected 0 (off) or a step of at least 0.001 deg, got "
                   "1e-300 (case free, variant paper)\n");
}

// AddressSanitizer's shadow memory and quarantine raise a process's peak memory (the alias bomb: 447 MB
// under ASan against a 400 MB bound), so the memory bounds below scale by this in a sanitizer build.
#if defined(__SANITIZE_ADDRESS__)
constexpr long kAsanMemoryFactor = 3;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr long kAsanMemoryFactor = 3;
#else
constexpr long kAsanMemoryFactor = 1;
#endif
#else
constexpr long kAsanMemoryFactor = 1;
#endif

// The reproducers of ../shared/reproducers: a "billion laughs" of nested aliases is refused after
// counting at most the node limit; a sweep of 10,000 distinct values validates in linear time and memory, and
// the reproducer's own 20,000 values (0..39 repeated) name the same cases many times over.
TEST(Cli, SpecLimitsHoldForHostileAndLargeSpecs) {
  Result r = leash({"validate", fixture("spec_alias_bomb.yaml")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + fixture("spec_alias_bomb.yaml") +
                       ": more than 500000 YAML nodes with its aliases expanded, the limit for a spec\n");
  EXPECT_LT(r.max_rss_kb, kAsanMemoryFactor * 400 * 1024);  // (before: 2.4 GB and more than 120 s)
  r = leash({"validate", fixture("spec_sweep_20000.yaml")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + fixture("spec_sweep_20000.yaml") +
                       ":17: cases.s.sweep.values[40]: case name 's_0' is already used by cases.s.sweep.values[0] "
                       "(line 17); case names must be distinct\n");
  // The same spec with 10,000 distinct values: valid, in memory linear in the cases (20,000 took
  // 7.9 GB before; ~60 MB now, ~300 MB under ASan). Its speed is measured in bench/bench_spec.cc.
  std::string text = readTextFile(fixture("spec_sweep_20000.yaml"));
  text = text.substr(0, text.find("      values:")) + "      values: [";
  for (int i = 0; i < 10000; ++i) text += (i ? ", " : "") + std::to_string(i / 100) + "." + std::to_string(i % 100);
  text += "]\n";
  const std::string distinct = writeSpec("sweep_distinct.yaml", text);
  r = leash({"validate", distinct});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, distinct + ": valid (10000 cases x variants, 1 seeds from 1)\n");
  EXPECT_LT(r.max_rss_kb, kAsanMemoryFactor * 1024 * 1024);

  const fs::path big = cliTempDir("big.yaml");
  {
    std::ofstream out(big);
    out << "experiment: x\nkind: aoa\njunk: [" << std::string(600'000, '1') << ", " << std::string(600'000, '2') << "]\n";
  }
  r = leash({"validate", big.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + big.string() + ": larger than 1048576 bytes, the limit for a spec file\n");
  r = leash({"validate", "/dev/zero"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: /dev/zero: larger than 1048576 bytes, the limit for a spec file\n");
}

TEST(Cli, BadInputLeavesNoResultsFolder) {
  const fs::path out = cliTempDir("never");
  const Result r = leash({"run", kTiny, "--out", out.string(), "--set", "protocol.rate_hz=-1"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// An output path that is a file, lies under a file, or cannot be written: exit 2 with the reason.
TEST(Cli, OutputFoldersThatCannotBeWritten) {
  const fs::path file = cliTempDir("a_file");
  std::ofstream(file) << "x";
  for (const std::string cmd : {"run", "record"}) {
    Result r = leash({cmd, kTiny, "--out", file.string()});
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_EQ(r.out, "leash: --out " + file.string() + ": exists and is not a folder\n") << cmd;
    const std::string under = (file / "sub").string();
    r = leash({cmd, kTiny, "--out", under});
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_EQ(r.out, "leash: --out " + under + ": cannot create the folder: Not a directory\n") << cmd;
  }
}

// Without write permission (as user nobody, via setpriv) and on a read-only file system (a read-only
// bind mount in a private mount namespace, via unshare): exit 2, not "internal error".
TEST(Cli, OutputFolderWithoutPermissionOrOnAReadOnlyFileSystem) {
  const fs::path dir = cliTempDir("readonly");
  fs::create_directories(dir);
  const auto rx = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                  fs::perms::others_exec;
  const std::string out = (dir / "out").string();
  const std::string spec = writeSpec("ro.yaml", readTextFile(kTiny));
  for (const fs::path& p : {dir, dir.parent_path(), fs::path(spec).parent_path()}) fs::permissions(p, rx);
  fs::permissions(spec, fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  bool tested = false;
  if (geteuid() == 0 && fs::exists("/usr/bin/setpriv")) {
    for (const std::string cmd : {"run", "record"}) {
      const ex::ProcessResult p = ex::runProcess(
          {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", LEASH_EXE, cmd, spec, "--out", out},
          [] {
            ex::ProcessOptions o;
            o.capture_stdout = o.merge_stderr = true;
            return o;
          }());
      if (p.output.find("setpriv:") != std::string::npos) break;  // no permission to change users here
      EXPECT_EQ(p.exit_code, 2) << p.output;
      EXPECT_EQ(p.output, "leash: --out " + out + ": cannot create the folder: Permission denied\n") << cmd;
      tested = true;
    }
  }
  if (fs::exists("/usr/bin/unshare")) {
    // sh receives the paths as its positional parameters; nothing is interpolated into the script.
    const std::string script =
        "mount --bind \"$1\" \"$1\" 2>/dev/null && mount -o remount,ro,bind \"$1\" 2>/dev/null || exit 77; "
        "exec \"$2\" \"$3\" \"$4\" --out \"$1/out\"";
    for (const std::string cmd : {"run", "record"}) {
      ex::ProcessOptions o;
      o.capture_stdout = o.merge_stderr = true;
      const ex::ProcessResult p = ex::runProcess(
          {"/usr/bin/unshare", "-m", "/bin/sh", "-c", script, "sh", dir.string(), LEASH_EXE, cmd, spec}, o);
      if (p.exit_code == 77 || p.output.find("unshare:") != std::string::npos) break;  // not permitted here
      EXPECT_EQ(p.exit_code, 2) << p.output;
      EXPECT_EQ(p.output, "leash: --out " + out + ": cannot create the folder: Read-only file system\n") << cmd;
      tested = true;
    }
  }
  if (!tested) GTEST_SKIP() << "neither setpriv (as root) nor unshare -m is permitted here";
}

// Folder names are bytes: one that is not UTF-8 still gets its results (the JSON files carry U+FFFD
// for the byte; it was "internal error: [json.exception.type_error.316]" after every run had finished).
TEST(Cli, AResultsFolderNameThatIsNotUtf8) {
  const fs::path out = cliTempDir("latin1_\xff");
  const Result r = leash(concat({"run", miniSpec(), "--out", out.string()}, kQuick));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(readJson(out / "summary.json")["cases"].size(), 1u);
}

TEST(Cli, SameMetricsWhateverJobs) {
  const fs::path a = cliTempDir("jobs1"), b = cliTempDir("jobs2");
  Result r = leash({"run", kTiny, "--out", a.string(), "--jobs", "1"});
  ASSERT_EQ(r.code, 0) << r.out;
  r = leash({"run", kTiny, "--out", b.string(), "--jobs", "2"});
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
    const fs::path out = cliTempDir("fail" + mode.substr(mode.empty() ? 0 : 1));
    const Result r = leash({"run", spec, "--out", out.string()}, {"LEASH_FAULT_INJECT=bad/default/2" + mode});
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
  const fs::path dir = cliTempDir("corrupt");
  fs::create_directories(dir);
  const std::string shipped = source("datasets/recorded/data/aoa_demo_open_space");
  fs::copy_file(shipped + ".sigmf-meta", dir / "r.sigmf-meta");
  fs::copy_file(shipped + ".sigmf-data", dir / "r.sigmf-data");
  fs::resize_file(dir / "r.sigmf-data", fs::file_size(dir / "r.sigmf-data") - 3);
  const fs::path out = cliTempDir("corrupt_out");
  const Result r = leash({"run", source("experiments/specs/aoa_recorded.yaml"), "--out", out.string(), "--set",
                          "source.path=" + (dir / "r.sigmf-meta").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + (dir / "r.sigmf-data").string() +
                       ": truncated: 3932157 bytes is not a whole number of samples (2 channels x 4 bytes of ci16_le = "
                       "8 bytes per sample index) (case recording, variant paper)\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ShardsPartitionTheRuns) {
  const fs::path s1 = cliTempDir("shard1"), s2 = cliTempDir("shard2");
  ASSERT_EQ(leash({"run", kTiny, "--out", s1.string(), "--shard", "1/2", "--set", "protocol.bias_floor_step_deg=0"}).code, 0);
  ASSERT_EQ(leash({"run", kTiny, "--out", s2.string(), "--shard", "2/2", "--set", "protocol.bias_floor_step_deg=0"}).code, 0);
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

TEST(Cli, VariantsAndCasesSelectTheRuns) {
  const fs::path d = cliTempDir("select");
  ASSERT_EQ(leash({"run", kTiny, "--out", d.string(), "--variants", "plain_music", "--cases", "wall,free", "--set",
                   "protocol.bias_floor_step_deg=0"})
                .code,
            0);
  const auto summary = readJson(d / "summary.json");
  std::set<std::string> pairs;
  for (const auto& c : summary["cases"]) pairs.insert(c["case"].get<std::string>() + "/" + c["variant"].get<std::string>());
  EXPECT_EQ(pairs, (std::set<std::string>{"free/plain_music", "wall/plain_music"}));
  const auto resolved = readJson(d / "spec.resolved.json");
  EXPECT_FALSE(resolved["variants"].contains("paper"));
  EXPECT_TRUE(resolved["variants"].contains("plain_music"));
  EXPECT_TRUE(resolved["cases"].contains("wall"));
  // One case: the other's definition leaves the resolved spec too.
  const fs::path one = cliTempDir("select_one");
  ASSERT_EQ(leash({"run", kTiny, "--out", one.string(), "--cases", "free", "--set", "protocol.bias_floor_step_deg=0"}).code, 0);
  EXPECT_EQ(readJson(one / "summary.json")["cases"].size(), 2u);  // free x {paper, plain_music}
  EXPECT_FALSE(readJson(one / "spec.resolved.json")["cases"].contains("wall"));

  Result r = leash({"run", kTiny, "--out", cliTempDir("select_bad").string(), "--variants", "plain"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --variants: unknown variant 'plain' (the spec's variants: paper, plain_music); did you mean "
                   "plain_music?\n");
  r = leash({"run", kTiny, "--out", cliTempDir("select_bad2").string(), "--cases", "free,door"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --cases: unknown case 'door' (the spec's cases: free, wall)\n");
}

TEST(Cli, ListPrintsRegistries) {
  const Result r = leash({"list"});
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"aoa ", "music", "plain_music", "aoa_abs_error_p95_deg", "runtime_<component>_{p50,p95,max}_ms"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const ex::KindRegistry registry = ex::KindRegistry::builtin();
  for (const auto* k : registry.all()) EXPECT_NE(r.out.find("  " + k->name() + " "), std::string::npos) << k->name();
  // Every shipped scene, whatever is added to experiments/specs/scenes/.
  std::size_t scenes = 0;
  for (const auto& e : fs::directory_iterator(source("experiments/specs/scenes"))) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NE(r.out.find(e.path().filename().string()), std::string::npos) << e.path();
    ++scenes;
  }
  EXPECT_GT(scenes, 0u);
  const Result f = leash({"list", "--fields", "aoa"});
  EXPECT_EQ(f.code, 0);
  EXPECT_NE(f.out.find("scenario.noise.snr_db"), std::string::npos);
}

TEST(Cli, FieldDocsInTheRepositoryAreCurrent) {
  // docs/spec_fields_<kind>.md are generated for every registered kind; regenerate with
  // `leash list --fields KIND > docs/spec_fields_KIND.md`.
  std::set<std::string> kinds;
  const ex::KindRegistry registry = ex::KindRegistry::builtin();
  for (const auto* k : registry.all()) {
    kinds.insert(k->name());
    const Result r = leash({"list", "--fields", k->name()});
    ASSERT_EQ(r.code, 0);
    const std::string doc = readTextFile(source("docs/spec_fields_" + k->name() + ".md"));
    EXPECT_EQ(r.out, doc) << "docs/spec_fields_" << k->name() << ".md is stale or missing: regenerate it with leash list --fields "
                          << k->name();
  }
  for (const auto& e : fs::directory_iterator(source("docs"))) {
    const std::string name = e.path().filename().string();
    if (name.rfind("spec_fields_", 0) != 0) continue;
    const std::string kind = name.substr(12, name.size() - 12 - 3);
    EXPECT_TRUE(kinds.count(kind)) << "docs/" << name << " documents no registered kind";
  }
}

TEST(Cli, RecordThenReplayScoresTheRecording) {
  const fs::path rec = cliTempDir("rec"), out = cliTempDir("replay");
  Result r = leash({"record", kTiny, "--out", rec.string(), "--case", "free"});
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(rec / "free.sigmf-meta"));
  r = leash({"run", kTiny, "--out", out.string(), "--set", "source.type=recorded", "--set",
             "source.path=" + (rec / "free.sigmf-meta").string()});
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = readJson(out / "summary.json");
  const auto& m = s["cases"][0]["metrics"];
  EXPECT_EQ(m["aoa_estimates"]["mean"], 30.0);  // 3 bearings x 2 s x 5 Hz
  EXPECT_LT(m["aoa_abs_error_p95_deg"]["mean"].get<double>(), 10.0);
  EXPECT_TRUE(m.contains("aoa_realtime_factor"));  // its value is a speed: bench/ measures speed
}

// Every file under `dir`, relative to it.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// Results folders named with quotes, spaces, $(...), backquotes, ';' and non-ASCII letters: `leash run`,
// `leash record` (its scene picture) and `leash report` write inside them, and nothing else appears
// (an injected `touch INJECTED` would create the file in the working folder of leash, `parent`).
TEST(Cli, HostileFolderNamesReachTheScriptsAsTheyAre) {
  const fs::path parent = cliTempDir("hostile");
  fs::create_directories(parent);
  const std::vector<std::string> names{"bob's results; naïve café 結果", "x';touch INJECTED;' $(touch INJECTED) `touch INJECTED`"};
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const fs::path dir = parent / name;
    Result r = leash(concat({"run", miniSpec(), "--out", dir.string()}, kQuick), {}, parent.string());
    ASSERT_EQ(r.code, 0) << r.out;
    r = leash({"record", source("experiments/specs/scenes/obstacle_course.yaml"), "--case", "clear", "--set",
               "scene.duration_s=0.5", "--set", "output.record_depth=false", "--out", (dir / "episodes").string()},
              {}, parent.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
    EXPECT_GT(fs::file_size(dir / "episodes" / "clear" / "scene.png"), 1000u);
    r = leash({"report", dir.string()}, {}, parent.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(dir / "report" / "index.html")) << r.out;
  }
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(parent)) top.insert(e.path().filename().string());
  EXPECT_EQ(top, std::set<std::string>(names.begin(), names.end()));
  for (const auto& name : names)
    for (const auto& f : listing(parent / name)) EXPECT_EQ(f.find("INJECTED"), std::string::npos) << f;
}

// LEASH_PYTHON runs both scripts; an interpreter that cannot start is bad input for `report`, and
// leaves `record` with its episode but without the picture (exit 1).
TEST(Cli, LeashPythonRunsTheReportAndThePicture) {
  const fs::path dir = cliTempDir("python");
  fs::create_directories(dir);
  const fs::path log = dir / "calls.txt", wrapper = dir / "python wrapper";
  std::ofstream(wrapper) << "#!/bin/sh\nprintf '%s\\n' \"$1\" >> \"$(dirname \"$0\")/calls.txt\"\nexec /usr/bin/python3 \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const fs::path results = dir / "results";
  ASSERT_EQ(leash(concat({"run", miniSpec(), "--out", results.string()}, kQuick)).code, 0);
  const std::string env = "LEASH_PYTHON=" + wrapper.string();
  Result r = leash({"report", results.string()}, {env});
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::string> scene{"record", source("experiments/specs/scenes/obstacle_course.yaml"), "--case",
                                       "clear", "--set", "scene.duration_s=0.5", "--set", "output.record_depth=false"};
  r = leash(concat(scene, {"--out", (dir / "ep").string()}), {env});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(readTextFile(log), source("reports/report.py") + "\n" + source("reports/scene_figure.py") + "\n");

  r = leash({"report", results.string()}, {"LEASH_PYTHON=/no/python"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: cannot run the report: /no/python could not be started: No such file or directory (set "
                   "LEASH_PYTHON to a Python 3 with numpy and matplotlib)\n");
  r = leash(concat(scene, {"--out", (dir / "ep2").string()}), {"LEASH_PYTHON=/no/python"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "leash: " + (dir / "ep2" / "clear").string() +
                       ": the episode is written but the scene picture was not drawn (/no/python " +
                       source("reports/scene_figure.py") + " could not be started: No such file or directory)\n"
                       "leash: recorded case clear (seed 1) into " + (dir / "ep2").string() + "\n");
  EXPECT_TRUE(fs::exists(dir / "ep2" / "clear" / "episode.json"));
}

// README "Exit codes": 0 success, 1 done but part failed (FailedAndCrashedRuns..., the picture above),
// 2 bad input (every test above), 3 internal error; `report` passes on report.py's 2 and calls any
// other failure of the script internal.
TEST(Cli, ReportExitCodes) {
  const fs::path results = cliTempDir("report_codes");
  ASSERT_EQ(leash(concat({"run", miniSpec(), "--out", results.string()}, kQuick)).code, 0);
  Result r = leash({"report", results.string()}, {"LEASH_PYTHON=/bin/false"});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "leash: internal error: /bin/false " + source("reports/report.py") + " exited with code 1\n");
  std::ofstream(results / "summary.json") << "{\"schema_version\": 1,";
  r = leash({"report", results.string()});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("leash report: " + (results / "summary.json").string(), 0), 0u) << r.out;
  EXPECT_EQ(r.out.find("exited with"), std::string::npos) << r.out;
  fs::remove(results / "summary.json");
  r = leash({"report", results.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + results.string() + ": not a complete results folder (no summary.json)\n");
  r = leash({"report", (results / "nothing").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + (results / "nothing").string() + ": not a results folder (no such folder)\n");
}

// The README's exit-code table lists exactly the codes main returns and the tests above check:
// 0 (ValidateAcceptsTheFixture), 1 (FailedAndCrashedRuns..., LeashPython...), 2, 3 (ReportExitCodes).
TEST(Cli, ReadmeHasOneTableOfTheExitCodes) {
  std::istringstream readme(readTextFile(source("README.md")));
  std::vector<std::string> codes;
  int tables = 0;
  bool in_table = false;
  for (std::string line; std::getline(readme, line);) {
    if (line == "| exit code | meaning |") {
      ++tables;
      in_table = true;
    } else if (in_table && line.rfind("| ", 0) == 0 && line.rfind("|---", 0) != 0) {
      codes.push_back(line.substr(2, line.find(" |", 2) - 2));
    } else if (line.rfind("|---", 0) != 0) {
      in_table = false;
    }
  }
  EXPECT_EQ(tables, 1);
  EXPECT_EQ(codes, (std::vector<std::string>{"0", "1", "2", "3"}));
}

}  // namespace
