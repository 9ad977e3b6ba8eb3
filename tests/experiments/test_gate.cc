// The regression gate's rules, summary reader and verdicts (gate.h) on synthetic summaries; the CLI and
// the shipped smoke specs are tested by tests/cli/test_gate.py.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/experiments/context.h"
#include "leash/experiments/gate.h"

namespace leash::experiments {
namespace {

namespace fs = std::filesystem;

GateRules rulesFrom(const std::string& yaml) {
  const YAML::Node doc = YAML::Load(yaml);
  return parseGateRules(doc["gate"], [](const std::string&) { return std::string("g.yaml"); },
                        metrics::defaultRegistry());
}

std::string ruleError(const std::string& yaml) {
  try {
    rulesFrom(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

using Values = std::vector<std::optional<double>>;

GateSummary::Case makeCase(const std::string& name, const std::string& variant, std::vector<std::int64_t> seeds,
                           std::vector<std::pair<std::string, Values>> metrics, int failed_runs = 0) {
  GateSummary::Case c;
  c.name = name;
  c.variant = variant;
  c.seeds = std::move(seeds);
  c.metrics = std::move(metrics);
  c.failed_runs = failed_runs;
  return c;
}

const GateSummary::Build kReleaseGcc{"Release", "GNU 12.2.0", "none"};

GateSummary makeSummary(const std::string& file, std::vector<GateSummary::Case> cases, const std::string& experiment = "e",
                        const GateSummary::Build& build = kReleaseGcc) {
  GateSummary s;
  s.file = file;
  s.experiment = experiment;
  s.cases = std::move(cases);
  s.build = build;
  return s;
}

std::vector<std::int64_t> seeds(int n, int start = 1) {
  std::vector<std::int64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(start + i);
  return out;
}

Values scaled(const Values& v, double factor, double offset = 0) {
  Values out;
  for (const auto& x : v) out.push_back(x ? std::optional<double>(*x * factor + offset) : std::nullopt);
  return out;
}

const Values kMedians{3.1, 2.7, 4.4, 3.9, 5.2, 2.2, 4.8, 3.5, 4.1, 3.3};

std::string evalError(const GateRules& rules, const GateSummary& cur, const GateSummary& base) {
  try {
    evaluateGate(rules, cur, base);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GateRules, DefaultsComeFromTheRegistry) {
  const GateRules r = rulesFrom(
      "gate: {alpha: 0.01, rules: [{metric: aoa_abs_error_median_deg}, {metric: success, test: fisher, alpha: 0.1},"
      " {metric: runtime_aoa_p50_ms, ratio_to: {variant: bartlett}}]}");
  ASSERT_EQ(r.rules.size(), 3u);
  EXPECT_EQ(r.rules[0].test, GateTest::kThreshold);
  EXPECT_DOUBLE_EQ(r.rules[0].tolerance, 0.10);
  EXPECT_DOUBLE_EQ(r.rules[0].abs_tolerance, 0.05);
  EXPECT_DOUBLE_EQ(r.rules[0].alpha, 0.01);
  EXPECT_DOUBLE_EQ(r.rules[1].alpha, 0.1);
  EXPECT_EQ(r.rules[1].trials, 1);
  EXPECT_TRUE(r.rules[2].ratio);
  EXPECT_DOUBLE_EQ(r.rules[2].tolerance, 0.5);
  EXPECT_DOUBLE_EQ(r.rules[2].abs_tolerance, 0.0);  // a ratio has no unit
  EXPECT_EQ(r.rules[2].ratio_variant, "bartlett");
}

TEST(GateRules, BadRulesNameTheFieldAndWhatWasExpected) {
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, tolerence: 0.1}]}"),
            "g.yaml: gate.rules[0].tolerence: unknown key; did you mean tolerance? (expected metric, test, cases, "
            "variants, tolerance, abs_tolerance, alpha, trials, ratio_to, fixed_hardware)");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_degs}]}"),
            "g.yaml: gate.rules[0].metric: unknown metric \"aoa_rmse_degs\"; did you mean aoa_rmse_deg? (`leash list` "
            "names every metric)");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_error_mean_deg}]}"),
            "g.yaml: gate.rules[0].metric: metric aoa_error_mean_deg has no better direction (better: none); the gate "
            "cannot tell a regression");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: runtime_aoa_p50_ms}]}"),
            "g.yaml: gate.rules[0].metric: runtime metric runtime_aoa_p50_ms depends on the machine: gate it as a ratio "
            "within one run (ratio_to:) or opt in with fixed_hardware: true on hardware of your own");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, fixed_hardware: true}]}"),
            "g.yaml: gate.rules[0].fixed_hardware: applies to runtime metrics only; aoa_rmse_deg is not one");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, test: fisher}]}"),
            "g.yaml: gate.rules[0].test: fisher compares rates (unit fraction); aoa_rmse_deg has unit deg");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, trials: 5}]}"),
            "g.yaml: gate.rules[0].trials: applies to test: fisher only");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: success, test: fisher, trials: 0}]}"),
            "g.yaml: gate.rules[0].trials: must be in [1, 10000000], got 0");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, test: wilcoxn}]}"),
            "g.yaml: gate.rules[0].test: unknown test \"wilcoxn\"; did you mean wilcoxon? (expected threshold, rank, "
            "wilcoxon, mann_whitney, fisher)");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, tolerance: -0.1}]}"),
            "g.yaml: gate.rules[0].tolerance: must be >= 0 (a share of the baseline value)");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, abs_tolerance: x}]}"),
            "g.yaml: gate.rules[0].abs_tolerance: expected a number, got \"x\"");
  EXPECT_EQ(ruleError("gate: {alpha: 0.7, rules: [{metric: aoa_rmse_deg}]}"), "g.yaml: gate.alpha: must be in (0, 0.5]");
  EXPECT_EQ(ruleError("gate: {rules: []}"), "g.yaml: gate.rules: expected a non-empty list of rules (- metric: ...)");
  EXPECT_EQ(ruleError("gate: {rules: [{test: rank}]}"), "g.yaml: gate.rules[0]: metric: is required");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: aoa_rmse_deg, cases: open}]}"),
            "g.yaml: gate.rules[0].cases: expected a non-empty list of names");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: success, test: fisher, ratio_to: {variant: x}}]}"),
            "g.yaml: gate.rules[0].ratio_to: a fisher rule compares event counts, not ratios");
  EXPECT_EQ(ruleError("gate: {rules: [{metric: runtime_aoa_p50_ms, ratio_to: {varaint: x}}]}"),
            "g.yaml: gate.rules[0].ratio_to.varaint: unknown key; did you mean variant? (expected metric, case, variant)");
  EXPECT_EQ(ruleError("gate: [1]"), "g.yaml: gate: expected a map (alpha:, rules:)");
}

class GateFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("leash_test_gate_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string fileError(const std::string& path, bool summary) {
    try {
      if (summary)
        loadGateSummary(path);
      else
        loadGateFile(path, metrics::defaultRegistry());
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(GateFiles, AGateFileNamesTheLineOfABadRule) {
  const std::string f = write("g.yaml", "experiment: x\ngate:\n  rules:\n    - metric: aoa_rmse_deg\n    - metric: aoa_rmse_deg\n      test: nope\n");
  EXPECT_EQ(fileError(f, false),
            f + ":6: gate.rules[1].test: unknown test \"nope\" (expected threshold, rank, wilcoxon, mann_whitney, fisher)");
  const std::string none = write("n.yaml", "rules: []\n");
  EXPECT_EQ(fileError(none, false), none + ": expected a top-level gate: map (gate: {rules: [...]})");
  const std::string syntax = write("s.yaml", "gate: {rules: [\n");
  EXPECT_NE(fileError(syntax, false).find(syntax + ":2:1: YAML syntax error"), std::string::npos);
  EXPECT_EQ(fileError((dir_ / "absent.yaml").string(), false),
            (dir_ / "absent.yaml").string() + ": cannot read a gate file (no such file or no permission)");
}

TEST_F(GateFiles, ASummaryIsCheckedBeforeItIsTrusted) {
  const std::string ok = write("ok.json",
                               R"({"experiment": "e", "cases": [{"case": "c", "variant": "v", "seed_values": [1, 2],
                                   "failed_runs": 0, "metrics": {"m": {"values": [1.5, null]}}}]})");
  const GateSummary s = loadGateSummary(ok);
  ASSERT_EQ(s.cases.size(), 1u);
  ASSERT_NE(s.cases[0].find("m"), nullptr);
  EXPECT_FALSE((*s.cases[0].find("m"))[1].has_value());
  const std::string count = write("count.json", R"({"experiment": "e", "cases": [{"case": "c", "variant": "v",
      "seed_values": [1, 2], "metrics": {"m": {"values": [1.5]}}}]})");
  EXPECT_EQ(fileError(count, true),
            count + ": cases[0].metrics.m.values: 1 values for 2 seeds (one per seed_values entry expected)");
  const std::string dup = write("dup.json", R"({"experiment": "e", "cases": [{"case": "c", "variant": "v",
      "seed_values": [1, 1], "metrics": {}}]})");
  EXPECT_EQ(fileError(dup, true), dup + ": cases[0].seed_values: seed 1 appears twice");
  const std::string type = write("type.json", R"({"experiment": "e", "cases": [{"case": "c", "variant": "v",
      "seed_values": [1], "metrics": {"m": {"values": ["x"]}}}]})");
  EXPECT_EQ(fileError(type, true), type + ": cases[0].metrics.m.values[0]: expected a number or null");
  const std::string failed = write("failed.json", R"({"experiment": "e", "cases": [{"case": "c", "variant": "v",
      "seed_values": [1], "failed_runs": 2, "metrics": {}}]})");
  EXPECT_EQ(fileError(failed, true), failed + ": cases[0].failed_runs: expected an integer in [0, 1]");
  const std::string noexp = write("noexp.json", R"({"cases": []})");
  EXPECT_EQ(fileError(noexp, true), noexp + ": experiment: expected a string");
  const std::string deep = write("deep.json", std::string(100, '[') + std::string(100, ']'));
  EXPECT_EQ(fileError(deep, true), deep + ": nested deeper than 64 levels");
  const std::string broken = write("broken.json", "{");
  EXPECT_NE(fileError(broken, true).find(broken + ": not valid JSON ([json.exception.parse_error"), std::string::npos);
  // A number out of double range is nlohmann's out_of_range, not a parse_error: bad input all the same.
  const std::string huge = write("huge.json", R"({"experiment": "e", "cases": [{"case": "c", "variant": "v",
      "seed_values": [1], "metrics": {"m": {"values": [1e999]}}}]})");
  EXPECT_EQ(fileError(huge, true),
            huge + ": not valid JSON ([json.exception.out_of_range.406] number overflow parsing '1e999')");
  EXPECT_EQ(fileError(dir_.string(), true), dir_.string() + ": is a directory, not a summary.json");
  const std::string ctx = write("ctx.json", R"({"experiment": "e", "context": [], "cases": []})");
  EXPECT_EQ(fileError(ctx, true), ctx + ": context: expected an object");
  const std::string san = write("san.json", R"({"experiment": "e", "context": {"sanitizers": 1}, "cases": []})");
  EXPECT_EQ(fileError(san, true), san + ": context.sanitizers: expected a string");
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LEASH_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define LEASH_TEST_ASAN 1
#endif

TEST(RunContext, RecordsTheCompilerAndTheSanitizersOfThisBuild) {
  const RunContext c = currentContext("leash run x", "");
#if defined(__clang__)
  EXPECT_EQ(c.compiler.rfind("Clang ", 0), 0u) << c.compiler;
#elif defined(__GNUC__)
  EXPECT_EQ(c.compiler.rfind("GNU ", 0), 0u) << c.compiler;
#endif
#ifdef LEASH_TEST_ASAN
  EXPECT_EQ(c.sanitizers.rfind("address,undefined", 0), 0u) << c.sanitizers;
#else
  EXPECT_EQ(c.sanitizers, "none");
#endif
  const nlohmann::json j = c.toJson();
  EXPECT_EQ(j.at("compiler"), c.compiler);
  EXPECT_EQ(j.at("sanitizers"), c.sanitizers);
}

TEST_F(GateFiles, TheSummaryRecordsItsBuild) {
  const std::string f = write("b.json", R"({"experiment": "e", "context": {"build_type": "Release",
      "compiler": "Clang 14.0.6", "sanitizers": "address,undefined", "host": "h"}, "cases": []})");
  const GateSummary s = loadGateSummary(f);
  EXPECT_EQ(s.build.describe(), "Release, Clang 14.0.6, sanitizers address,undefined");
  const std::string old = write("old.json", R"({"experiment": "e", "context": {"build_type": "Release"}, "cases": []})");
  EXPECT_EQ(loadGateSummary(old).build.describe(), "Release, unrecorded, sanitizers unrecorded");
}

TEST(GateEvaluate, ThresholdUsesTheAllowanceInTheMetricsBadDirection) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_abs_error_p95_deg, tolerance: 0.1, abs_tolerance: 0}, "
                                "{metric: aoa_valid_rate, abs_tolerance: 0.05, tolerance: 0}]}");
  const GateSummary base = makeSummary("b", {makeCase("c", "v", seeds(3), {{"aoa_abs_error_p95_deg", {10, 10, 10}},
                                                                            {"aoa_valid_rate", {0.9, 0.9, 0.9}}})});
  auto verdicts = [&](double p95, double valid) {
    const GateSummary cur = makeSummary("r", {makeCase("c", "v", seeds(3), {{"aoa_abs_error_p95_deg", {p95, p95, p95}},
                                                                             {"aoa_valid_rate", {valid, valid, valid}}})});
    const GateReport rep = evaluateGate(r, cur, base);
    EXPECT_EQ(rep.rows.size(), 2u);
    return rep.rows[0].verdict + "," + rep.rows[1].verdict + (rep.failed() ? ",fail" : ",ok");
  };
  EXPECT_EQ(verdicts(11.0, 0.9), "pass,pass,ok");        // exactly at the allowance
  EXPECT_EQ(verdicts(11.01, 0.9), "regressed,pass,fail");
  EXPECT_EQ(verdicts(8.9, 0.96), "improved,improved,ok");
  EXPECT_EQ(verdicts(10, 0.84), "pass,regressed,fail");  // higher is better: a drop regresses
}

TEST(GateEvaluate, RankRulesNeedSignificanceAndTheMinimumEffect) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_abs_error_median_deg, test: rank, tolerance: 0.1, "
                                "abs_tolerance: 0}]}");
  const GateSummary base = makeSummary("b", {makeCase("c", "v", seeds(10), {{"aoa_abs_error_median_deg", kMedians}})});
  auto row = [&](const Values& v, std::vector<std::int64_t> s) {
    return evaluateGate(r, makeSummary("r", {makeCase("c", "v", std::move(s), {{"aoa_abs_error_median_deg", v}})}), base)
        .rows.at(0);
  };
  // Every seed 1 % worse: significant (p = 2^-10) but below the 10 % minimum effect.
  const GateRow tiny = row(scaled(kMedians, 1.01), seeds(10));
  EXPECT_EQ(tiny.test, "wilcoxon");
  EXPECT_EQ(tiny.verdict, "pass");
  EXPECT_NEAR(*tiny.p_value, 1.0 / 1024.0, 1e-12);
  EXPECT_EQ(tiny.note, "significant, within the allowance (minimum effect)");
  // Every seed 30 % worse: regressed.
  const GateRow worse = row(scaled(kMedians, 1.3), seeds(10));
  EXPECT_EQ(worse.verdict, "regressed");
  // One seed far worse moves the mean by more than 10 % but is not significant.
  Values one = kMedians;
  one[0] = 20;
  const GateRow outlier = row(one, seeds(10));
  EXPECT_EQ(outlier.verdict, "pass");
  EXPECT_EQ(outlier.note, "worse than the allowance, not significant");
  EXPECT_GT(*outlier.p_value, 0.05);
  // Other seeds: unpaired, Mann-Whitney.
  const GateRow unpaired = row(scaled(kMedians, 1.5), seeds(10, 101));
  EXPECT_EQ(unpaired.test, "mann_whitney");
  EXPECT_EQ(unpaired.verdict, "regressed");
  EXPECT_EQ(row(scaled(kMedians, 0.5), seeds(10, 101)).verdict, "improved");
}

TEST(GateEvaluate, RankRulesRefuseTooFewSeeds) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_abs_error_median_deg, test: rank}]}");
  const Values eight(kMedians.begin(), kMedians.begin() + 8);
  const GateSummary base = makeSummary("b", {makeCase("c", "v", seeds(8), {{"aoa_abs_error_median_deg", eight}})});
  EXPECT_EQ(evalError(r, makeSummary("r", {makeCase("c", "v", seeds(8), {{"aoa_abs_error_median_deg", eight}})}), base),
            "g.yaml: rule 1 (aoa_abs_error_median_deg) on case c variant v: wilcoxon needs at least 9 seeds defined "
            "in both files, has 8");
  EXPECT_EQ(
      evalError(r, makeSummary("r", {makeCase("c", "v", seeds(8, 50), {{"aoa_abs_error_median_deg", eight}})}), base),
      "g.yaml: rule 1 (aoa_abs_error_median_deg) on case c variant v: mann_whitney needs at least 9 defined seeds in "
      "each file, has 8 in the baseline and 8 in the results");
}

TEST(GateEvaluate, FisherPoolsEventsOverSeeds) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_outlier_rate, test: fisher, trials: aoa_estimates}]}");
  const Values trials(10, 240.0);
  const GateSummary base = makeSummary(
      "b", {makeCase("c", "v", seeds(10), {{"aoa_outlier_rate", Values(10, 1.0 / 240.0)}, {"aoa_estimates", trials}})});
  EXPECT_EQ(evalError(r, makeSummary("r", {makeCase("c", "v", seeds(10), {{"aoa_outlier_rate", Values(10, 0.01)},
                                                                           {"aoa_estimates", trials}})}),
                      base),
            "g.yaml: rule 1 (aoa_outlier_rate): 0.01 x 240 trials at seed 1 of case c variant v in r is not a whole "
            "number of events; trials: must count the rate's denominator");
  const GateRow worse = evaluateGate(r, makeSummary("r", {makeCase("c", "v", seeds(10), {{"aoa_outlier_rate", Values(10, 6.0 / 240.0)},
                                                                                          {"aoa_estimates", trials}})}),
                                     base)
                            .rows.at(0);
  EXPECT_EQ(worse.test, "fisher");
  EXPECT_EQ(worse.n_current, 2400);
  EXPECT_NEAR(*worse.baseline, 10.0 / 2400.0, 1e-15);
  EXPECT_NEAR(*worse.current, 60.0 / 2400.0, 1e-15);
  EXPECT_LT(*worse.p_value, 1e-6);
  EXPECT_EQ(worse.verdict, "regressed");
  EXPECT_EQ(worse.note.substr(0, 25), "10/2400 vs 60/2400 events");
}

TEST(GateEvaluate, SuccessIsARateWhereHigherIsBetter) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: success, test: fisher}]}");
  const GateSummary base = makeSummary("b", {makeCase("c", "v", seeds(20), {{"success", Values(20, 1.0)}})});
  Values some(20, 1.0);
  for (int i = 0; i < 8; ++i) some[i] = 0.0;
  const GateRow row = evaluateGate(r, makeSummary("r", {makeCase("c", "v", seeds(20), {{"success", some}})}), base).rows.at(0);
  EXPECT_EQ(row.verdict, "regressed");
  EXPECT_NEAR(*row.p_value, 0.001638001638, 1e-12);  // 20/20 vs 12/20: C(32, 20) / C(40, 20)
  Values one(20, 1.0);
  one[0] = 0.0;
  EXPECT_EQ(evaluateGate(r, makeSummary("r", {makeCase("c", "v", seeds(20), {{"success", one}})}), base).rows.at(0).verdict,
            "pass");
}

TEST(GateEvaluate, MissingNewAndFailedRuns) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_rmse_deg}]}");
  const GateSummary base = makeSummary("b", {makeCase("a", "v", seeds(2), {{"aoa_rmse_deg", {1, 1}}}),
                                             makeCase("b", "v", seeds(2), {{"aoa_rmse_deg", {1, 1}}})});
  const GateSummary cur = makeSummary("r", {makeCase("a", "v", seeds(2), {{"aoa_rmse_deg", {1, 1}}}, 1),
                                            makeCase("n", "v", seeds(2), {{"aoa_rmse_deg", {1, 1}}})});
  const GateReport rep = evaluateGate(r, cur, base);
  ASSERT_EQ(rep.rows.size(), 4u);
  EXPECT_EQ(rep.rows[0].case_name + ":" + rep.rows[0].verdict, "a:pass");
  EXPECT_EQ(rep.rows[1].case_name + ":" + rep.rows[1].verdict, "n:new");
  EXPECT_EQ(rep.rows[2].case_name + ":" + rep.rows[2].verdict, "b:missing");
  EXPECT_EQ(rep.rows[2].note, "the case is not in the results");
  EXPECT_EQ(rep.rows[3].metric + ":" + rep.rows[3].case_name + ":" + rep.rows[3].verdict, "failed_runs:a:regressed");
  EXPECT_TRUE(rep.failed());
  const nlohmann::json j = rep.toJson();
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["counts"]["missing"], 1);
  EXPECT_EQ(j["counts"]["regressed"], 1);
  EXPECT_NE(rep.toMarkdown().find("| 1 | `aoa_rmse_deg` | b / v | threshold | 1 | - | - | - | - | **missing** |"),
            std::string::npos);
  EXPECT_NE(rep.toText().find("FAIL: 2 of 4 rows regressed or missing (r against b)"), std::string::npos);
}

TEST(GateEvaluate, InputThatCannotBeComparedIsBadInput) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: aoa_rmse_deg, cases: [opn]}]}");
  const GateSummary base = makeSummary("b", {makeCase("open", "v", seeds(2), {{"aoa_rmse_deg", {1, 1}}})});
  EXPECT_EQ(evalError(r, base, base),
            "g.yaml: rule 1 (aoa_rmse_deg): no case \"opn\" in b or b; did you mean open? (cases: open)");
  EXPECT_EQ(evalError(rulesFrom("gate: {rules: [{metric: aoa_rmse_deg}]}"), makeSummary("r", base.cases, "other"), base),
            "r is experiment \"other\", the baseline b is experiment \"e\": a baseline gates the experiment it came from");
  EXPECT_EQ(evalError(rulesFrom("gate: {rules: [{metric: aoa_abs_error_p95_deg}]}"), base, base),
            "g.yaml: rule 1 (aoa_abs_error_p95_deg): no selected case of b or b reports it");
}

TEST(GateEvaluate, RuntimeRatiosPairSeedsWithinOneFile) {
  const GateRules r = rulesFrom("gate: {rules: [{metric: runtime_aoa_p50_ms, variants: [paper], ratio_to: {variant: ref}}]}");
  auto file = [](const std::string& name, double paper, double ref) {
    return makeSummary(name, {makeCase("c", "paper", seeds(3), {{"runtime_aoa_p50_ms", {paper, paper, paper}}}),
                              makeCase("c", "ref", seeds(3), {{"runtime_aoa_p50_ms", {ref, ref, ref}}})});
  };
  // A machine twice as slow: the ratio is unchanged.
  const GateReport same = evaluateGate(r, file("r", 0.4, 0.2), file("b", 0.2, 0.1));
  ASSERT_EQ(same.rows.size(), 1u);
  EXPECT_EQ(same.rows[0].metric, "runtime_aoa_p50_ms / runtime_aoa_p50_ms of c/ref");
  EXPECT_DOUBLE_EQ(*same.rows[0].current, 2.0);
  EXPECT_EQ(same.rows[0].verdict, "pass");
  EXPECT_EQ(evaluateGate(r, file("r", 0.7, 0.2), file("b", 0.2, 0.1)).rows[0].verdict, "regressed");
  const GateSummary no_ref = makeSummary("r", {makeCase("c", "paper", seeds(3), {{"runtime_aoa_p50_ms", {1, 1, 1}}})});
  EXPECT_EQ(evalError(r, no_ref, file("b", 0.2, 0.1)),
            "g.yaml: rule 1 (runtime_aoa_p50_ms): ratio_to: case c variant ref is not in r");
}

TEST(GateEvaluate, RuntimeRulesRefuseRunsOfAnotherBuild) {
  // Under ASan the tracker / AoA runtime ratio of gate_smoke_follow is 2.40 against 0.41 in Release: a
  // ratio is only comparable within one build.
  const GateRules runtime =
      rulesFrom("gate: {rules: [{metric: runtime_aoa_p50_ms, variants: [paper], ratio_to: {variant: ref}}]}");
  const GateRules accuracy = rulesFrom("gate: {rules: [{metric: aoa_rmse_deg}]}");
  auto file = [](const std::string& name, const GateSummary::Build& build) {
    return makeSummary(name,
                       {makeCase("c", "paper", seeds(3), {{"runtime_aoa_p50_ms", {1, 1, 1}}, {"aoa_rmse_deg", {2, 2, 2}}}),
                        makeCase("c", "ref", seeds(3), {{"runtime_aoa_p50_ms", {1, 1, 1}}, {"aoa_rmse_deg", {2, 2, 2}}})},
                       "e", build);
  };
  const GateSummary::Build asan{"Release", "Clang 14.0.6", "address,undefined"};
  EXPECT_EQ(evalError(runtime, file("r", asan), file("b", kReleaseGcc)),
            "g.yaml: rule 1 (runtime_aoa_p50_ms): a runtime rule compares runs of one build, but r comes from Release, "
            "Clang 14.0.6, sanitizers address,undefined and the baseline b from Release, GNU 12.2.0, sanitizers none: "
            "run the gate from the baseline's build, or refresh the baseline from this one (--update)");
  EXPECT_EQ(evalError(runtime, file("r", kReleaseGcc), file("b", {"Release", "", ""})),
            "g.yaml: rule 1 (runtime_aoa_p50_ms): a runtime rule compares runs of one build, but r comes from Release, "
            "GNU 12.2.0, sanitizers none and the baseline b from Release, unrecorded, sanitizers unrecorded: run the "
            "gate from the baseline's build, or refresh the baseline from this one (--update)");
  EXPECT_EQ(evalError(runtime, file("r", kReleaseGcc), file("b", kReleaseGcc)), "no error");
  // Accuracy metrics do not depend on the build: gated across builds as before.
  EXPECT_EQ(evalError(accuracy, file("r", asan), file("b", kReleaseGcc)), "no error");
}

}  // namespace
}  // namespace leash::experiments
