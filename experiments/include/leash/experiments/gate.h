#pragma once
/// @file gate.h
/// The regression gate (`leash gate DIR --baseline FILE`, docs/gate.md): compares the summary.json
/// of a results folder with a baseline, a summary.json of the same experiment committed earlier
/// (per-seed values included), under per-metric rules, and says per rule, case and variant whether
/// the metric regressed.
///
/// Rules come from the spec's `gate:` section (stored in summary.json's "spec") or a gate file (a
/// YAML file with a top-level `gate:` map, e.g. another spec):
/// @code
/// gate:
///   alpha: 0.05                          # default significance level of the statistical rules
///   rules:
///     - metric: aoa_abs_error_median_deg # a registered metric with a direction (better: lower|higher)
///       test: rank                       # threshold (default) | rank | wilcoxon | mann_whitney | fisher
///       cases: [open_space]              # default: every case;  variants: [...] likewise
///       tolerance: 0.10                  # relative; default the registry's gate_tolerance
///       abs_tolerance: 0.05              # in the metric's unit; default the registry's gate_abs_tolerance
///     - metric: aoa_outlier_rate
///       test: fisher
///       trials: aoa_estimates            # per-seed trial count: a metric name or a positive integer (default 1)
///     - metric: runtime_aoa_p50_ms       # runtime: only as a ratio within one run ...
///       ratio_to: {metric: runtime_sim_p50_ms}  # ... and/or {case: ..., variant: ...}
///     - metric: runtime_aoa_p95_ms
///       fixed_hardware: true             # ... or on purpose, as an absolute time on fixed hardware
/// @endcode
///
/// Every (rule, case, variant) that either file reports is one row. Its headline is the registry's
/// aggregation of the per-seed values (for fisher: the pooled rate, events / trials); "worse" is the
/// change in the metric's bad direction, and the allowance (the minimum effect) is
/// max(tolerance * |baseline headline|, abs_tolerance). Verdicts:
/// - threshold: regressed when worse > allowance; improved when better by more than the allowance.
/// - rank: wilcoxon when both files have the same seeds (paired by seed), else mann_whitney; at least
///   kMinStatisticalSeeds values (pairs) each. fisher: the pooled events of both files. These regress
///   only when the one-sided p-value is below alpha AND worse > allowance (a tiny but significant
///   change passes); improved likewise in the other direction.
/// - missing: the baseline has the case or metric and the results folder does not (fails);
///   new: only the results folder has it (passes); failed_runs: a case with more failed runs than in
///   the baseline (fails; one implicit row per case).

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/experiments/results_store.h"
#include "leash/metrics/registry.h"

namespace leash::experiments {

/// Fewest values per file (pairs, for wilcoxon) a rank rule accepts.
inline constexpr int kMinStatisticalSeeds = 9;
/// Most rules of one gate section.
inline constexpr std::size_t kMaxGateRules = 1000;

/// The comparison a rule makes (see the file comment).
enum class GateTest { kThreshold, kRank, kWilcoxon, kMannWhitney, kFisher };

/// "threshold", "rank", "wilcoxon", "mann_whitney", "fisher".
std::string toString(GateTest test);

/// One rule as read (defaults applied).
struct GateRule {
  std::string metric;
  GateTest test = GateTest::kThreshold;
  std::vector<std::string> cases, variants;  ///< empty: all
  double tolerance = 0, abs_tolerance = 0;   ///< the minimum effect (see the file comment)
  double alpha = 0.05;
  std::string trials_metric;                  ///< fisher: per-seed trials from this metric, or ...
  std::int64_t trials = 1;                    ///< ... this constant (when trials_metric is empty)
  /// Runtime ratio: the value divided by `ratio_metric` of `ratio_case` / `ratio_variant` (empty: the
  /// rule's own metric / the row's own case or variant) of the same file, seed by seed.
  bool ratio = false;
  std::string ratio_metric, ratio_case, ratio_variant;
  bool fixed_hardware = false;
  metrics::MetricInfo info;  ///< the registry's entry of `metric`
  std::string location;      ///< where the rule is written ("spec.yaml:40", "summary.json spec.gate.rules[0]")
};

/// A gate section.
struct GateRules {
  double alpha = 0.05;
  std::vector<GateRule> rules;
  std::string source;  ///< the file the rules came from
};

/// Reads a `gate:` map. `locate(path)` names where the dotted path ("gate.rules[1].test") is written.
/// Throws InputError "LOCATION: gate.rules[1].test: ..." for an unknown key (with a suggestion), a
/// wrong type, a value out of range, an unregistered or undirected metric, a runtime metric without
/// ratio_to or fixed_hardware, trials on a non-fisher rule, fisher on a metric that is no rate, and
/// more than kMaxGateRules rules.
GateRules parseGateRules(const YAML::Node& gate, const std::function<std::string(const std::string&)>& locate,
                         const metrics::MetricRegistry& registry);

/// The `gate:` map of a gate file (YAML, at most 1 MiB, its other top-level keys ignored). Throws
/// InputError for an unreadable or oversized file, a YAML error (with line) and no `gate:` map.
GateRules loadGateFile(const std::string& file, const metrics::MetricRegistry& registry);

/// The per-seed data of one summary.json, checked.
struct GateSummary {
  struct Case {
    std::string name, variant;
    std::vector<std::int64_t> seeds;
    int failed_runs = 0;
    std::vector<std::pair<std::string, std::vector<std::optional<double>>>> metrics;  ///< in file order
    const std::vector<std::optional<double>>* find(const std::string& metric) const;
  };
  /// The build the runs came from (summary.json context; empty where the file does not record it).
  struct Build {
    std::string build_type, compiler, sanitizers;
    bool operator==(const Build& o) const {
      return build_type == o.build_type && compiler == o.compiler && sanitizers == o.sanitizers;
    }
    /// "Release, GNU 12.2.0, sanitizers none" ("unrecorded" for each empty field).
    std::string describe() const;
  };
  std::string file;
  std::string experiment;
  nlohmann::json spec;  ///< the resolved spec (null if absent)
  Build build;
  std::vector<Case> cases;
  const Case* find(const std::string& name, const std::string& variant) const;
};

/// Reads and checks a summary.json (at most kMaxSummaryBytes, nesting depth at most 64): throws
/// InputError "FILE: cases[2].metrics.x.values: ..." for a missing or mistyped field, values whose
/// count differs from seed_values, a duplicate seed or (case, variant), a non-snake_case metric name, a
/// context that is not an object or whose build_type / compiler / sanitizers is not a string.
GateSummary loadGateSummary(const std::string& file);

/// One row of the verdict table.
struct GateRow {
  int rule = 0;              ///< 1-based rule index; 0 for the implicit failed_runs row
  std::string metric;        ///< the metric, "A / B" for a ratio, "failed_runs" for the implicit row
  std::string case_name, variant;
  std::string test;          ///< the test used: threshold, wilcoxon, mann_whitney, fisher
  std::optional<double> baseline, current;  ///< headlines (nullopt: absent or undefined)
  int n_baseline = 0, n_current = 0;        ///< values (fisher: trials) behind each headline
  std::optional<double> allowance;          ///< the minimum effect in the metric's unit
  std::optional<double> p_value;            ///< one-sided p of "worse" (statistical tests)
  std::string verdict;       ///< pass, improved, regressed, missing, new
  std::string note;          ///< e.g. the Wilson intervals of a fisher row, why a row is missing
  bool fails() const { return verdict == "regressed" || verdict == "missing"; }
};

/// The whole comparison.
struct GateReport {
  std::string results, baseline, rules_source;
  std::vector<GateRow> rows;
  /// True if any row fails (the gate's exit code 1).
  bool failed() const;
  /// JSON for CI: {"verdict": "pass"|"fail", "results", "baseline", "rules", "counts": {...}, "rows": [...]}.
  nlohmann::json toJson() const;
  /// A Markdown page: a verdict line and the table (for a CI job summary or a review comment).
  std::string toMarkdown() const;
  /// The terminal table, one line per row, then a verdict line.
  std::string toText() const;
};

/// Compares `current` with `baseline` under `rules`. Throws InputError when the experiments differ,
/// a rule's case or variant names none of either file's, a rule matches no row, a rank rule has fewer
/// than kMinStatisticalSeeds values (pairs), wilcoxon finds no common seeds, fisher's events are no
/// whole numbers (value x trials), a ratio's reference is absent, or a rule on a runtime metric compares
/// files whose builds differ or are unrecorded (runtime ratios move with the build: the sanitizers slow
/// some components far more than others).
GateReport evaluateGate(const GateRules& rules, const GateSummary& current, const GateSummary& baseline);

/// What `leash gate` was asked.
struct GateCommand {
  std::string dir;            ///< results folder (its summary.json)
  std::string baseline;       ///< baseline summary.json
  std::string rules_file;     ///< gate file; empty: the spec's gate section in DIR/summary.json
  std::string json_out, markdown_out;  ///< empty: DIR/gate.json, DIR/gate.md
  bool update = false;        ///< refresh the baseline from DIR instead of gating
};

/// Runs `leash gate`: prints the table to `out` and writes the JSON and Markdown files; with `update`,
/// checks that the rules apply to DIR, prints what changed against the old baseline (if any) and
/// replaces the baseline with DIR/summary.json. Returns 1 if the gate fails, else 0; throws InputError
/// for bad input (2), including an update from a folder with failed runs.
int runGateCommand(const GateCommand& command, std::ostream& out);

}  // namespace leash::experiments
