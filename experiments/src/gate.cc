#include "leash/experiments/gate.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "leash/core/error.h"
#include "leash/experiments/bounded_read.h"
#include "leash/experiments/gate_stats.h"
#include "leash/experiments/params_io.h"
#include "leash/experiments/spec.h"
#include "leash/metrics/seed_stats.h"

namespace leash::experiments {

namespace fs = std::filesystem;

std::string toString(GateTest test) {
  switch (test) {
    case GateTest::kThreshold: return "threshold";
    case GateTest::kRank: return "rank";
    case GateTest::kWilcoxon: return "wilcoxon";
    case GateTest::kMannWhitney: return "mann_whitney";
    case GateTest::kFisher: return "fisher";
  }
  return "threshold";
}

namespace {

constexpr std::size_t kMaxGateFileBytes = 1 << 20;

using Locate = std::function<std::string(const std::string&)>;

[[noreturn]] void failAt(const Locate& locate, const std::string& path, const std::string& message) {
  throw InputError(formatError(locate(path), path, message));
}

std::string joinList(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

void checkKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed,
               const Locate& locate) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = closestMatch(key, allowed);
    failAt(locate, path + "." + key,
           "unknown key" + (near.empty() ? std::string() : "; did you mean " + near + "?") + " (expected " +
               joinList(allowed) + ")");
  }
}

std::string readScalar(const YAML::Node& node, const std::string& path, const std::string& what, const Locate& locate) {
  if (!node.IsScalar()) failAt(locate, path, "expected " + what);
  return node.Scalar();
}

double readNumber(const YAML::Node& node, const std::string& path, const Locate& locate) {
  const std::string s = readScalar(node, path, "a number", locate);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    failAt(locate, path, "expected a number, got \"" + s + "\"");
  return v;
}

bool readBool(const YAML::Node& node, const std::string& path, const Locate& locate) {
  const std::string s = readScalar(node, path, "true or false", locate);
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  failAt(locate, path, "expected true or false, got \"" + s + "\"");
}

std::vector<std::string> readNames(const YAML::Node& node, const std::string& path, const Locate& locate) {
  if (!node.IsSequence() || node.size() == 0) failAt(locate, path, "expected a non-empty list of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(readScalar(node[i], path + "[" + std::to_string(i) + "]", "a name", locate));
  return out;
}

metrics::MetricInfo findMetric(const std::string& name, const std::string& path, const metrics::MetricRegistry& registry,
                               const Locate& locate) {
  if (auto m = registry.find(name)) return *m;
  std::vector<std::string> names;
  for (const auto& m : registry.all()) names.push_back(m.name);
  const std::string near = closestMatch(name, names);
  failAt(locate, path,
         "unknown metric \"" + name + "\"" + (near.empty() ? std::string() : "; did you mean " + near + "?") +
             " (`leash list` names every metric)");
}

GateRule parseRule(const YAML::Node& node, const std::string& path, double alpha, const Locate& locate,
                   const metrics::MetricRegistry& registry) {
  if (!node.IsMap()) failAt(locate, path, "expected a map (metric:, test:, ...)");
  checkKeys(node,
            path, {"metric", "test", "cases", "variants", "tolerance", "abs_tolerance", "alpha", "trials", "ratio_to",
                   "fixed_hardware"},
            locate);
  GateRule r;
  r.location = locate(path);
  r.alpha = alpha;
  if (!node["metric"]) failAt(locate, path, "metric: is required");
  r.metric = readScalar(node["metric"], path + ".metric", "a metric name", locate);
  r.info = findMetric(r.metric, path + ".metric", registry, locate);
  if (r.info.better == metrics::Better::kNone)
    failAt(locate, path + ".metric",
           "metric " + r.metric + " has no better direction (better: none); the gate cannot tell a regression");
  if (const YAML::Node t = node["test"]) {
    const std::string s = readScalar(t, path + ".test", "a test name", locate);
    const std::vector<GateTest> all{GateTest::kThreshold, GateTest::kRank, GateTest::kWilcoxon, GateTest::kMannWhitney,
                                    GateTest::kFisher};
    std::vector<std::string> names;
    bool found = false;
    for (GateTest g : all) {
      names.push_back(toString(g));
      if (s == toString(g)) {
        r.test = g;
        found = true;
      }
    }
    if (!found) {
      const std::string near = closestMatch(s, names);
      failAt(locate, path + ".test",
             "unknown test \"" + s + "\"" + (near.empty() ? std::string() : "; did you mean " + near + "?") +
                 " (expected " + joinList(names) + ")");
    }
  }
  if (node["cases"]) r.cases = readNames(node["cases"], path + ".cases", locate);
  if (node["variants"]) r.variants = readNames(node["variants"], path + ".variants", locate);
  if (const YAML::Node f = node["fixed_hardware"]) r.fixed_hardware = readBool(f, path + ".fixed_hardware", locate);
  if (const YAML::Node q = node["ratio_to"]) {
    const std::string qp = path + ".ratio_to";
    if (!q.IsMap() || q.size() == 0) failAt(locate, qp, "expected a map with metric:, case: and/or variant:");
    checkKeys(q, qp, {"metric", "case", "variant"}, locate);
    r.ratio = true;
    if (q["metric"]) {
      r.ratio_metric = readScalar(q["metric"], qp + ".metric", "a metric name", locate);
      findMetric(r.ratio_metric, qp + ".metric", registry, locate);
    }
    if (q["case"]) r.ratio_case = readScalar(q["case"], qp + ".case", "a case name", locate);
    if (q["variant"]) r.ratio_variant = readScalar(q["variant"], qp + ".variant", "a variant name", locate);
    if (r.test == GateTest::kFisher) failAt(locate, qp, "a fisher rule compares event counts, not ratios");
  }
  if (r.info.runtime && !r.ratio && !r.fixed_hardware)
    failAt(locate, path + ".metric",
           "runtime metric " + r.metric +
               " depends on the machine: gate it as a ratio within one run (ratio_to:) or opt in with "
               "fixed_hardware: true on hardware of your own");
  if (r.fixed_hardware && !r.info.runtime)
    failAt(locate, path + ".fixed_hardware", "applies to runtime metrics only; " + r.metric + " is not one");
  // Defaults: the registry's allowances; a ratio has no unit, so only the relative one carries over.
  r.tolerance = r.info.gate_tolerance;
  r.abs_tolerance = r.ratio ? 0.0 : r.info.gate_abs_tolerance;
  if (const YAML::Node t = node["tolerance"]) {
    r.tolerance = readNumber(t, path + ".tolerance", locate);
    if (r.tolerance < 0) failAt(locate, path + ".tolerance", "must be >= 0 (a share of the baseline value)");
  }
  if (const YAML::Node t = node["abs_tolerance"]) {
    r.abs_tolerance = readNumber(t, path + ".abs_tolerance", locate);
    if (r.abs_tolerance < 0) failAt(locate, path + ".abs_tolerance", "must be >= 0 (in the metric's unit)");
  }
  if (const YAML::Node a = node["alpha"]) {
    r.alpha = readNumber(a, path + ".alpha", locate);
    if (!(r.alpha > 0 && r.alpha <= 0.5)) failAt(locate, path + ".alpha", "must be in (0, 0.5]");
  }
  if (const YAML::Node t = node["trials"]) {
    if (r.test != GateTest::kFisher) failAt(locate, path + ".trials", "applies to test: fisher only");
    const std::string s = readScalar(t, path + ".trials", "a metric name or a positive integer", locate);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (!s.empty() && end == s.c_str() + s.size()) {
      if (errno == ERANGE || v < 1 || static_cast<std::uint64_t>(v) > kMaxFisherTrials)
        failAt(locate, path + ".trials", "must be in [1, " + std::to_string(kMaxFisherTrials) + "], got " + s);
      r.trials = v;
    } else {
      r.trials_metric = s;
      findMetric(s, path + ".trials", registry, locate);
    }
  }
  if (r.test == GateTest::kFisher && !r.info.isFraction())
    failAt(locate, path + ".test",
           "fisher compares rates (unit " + std::string(metrics::kFractionUnit) + "); " + r.metric + " has unit " +
               r.info.unit);
  return r;
}

void writeUserFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write (no such folder or no permission)");
    out << content;
    out.flush();
    if (!out) throw InputError(path + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path + ": cannot write: " + ec.message());
}

}  // namespace

GateRules parseGateRules(const YAML::Node& gate, const Locate& locate, const metrics::MetricRegistry& registry) {
  if (!gate.IsMap()) failAt(locate, "gate", "expected a map (alpha:, rules:)");
  checkKeys(gate, "gate", {"alpha", "rules"}, locate);
  GateRules out;
  if (const YAML::Node a = gate["alpha"]) {
    out.alpha = readNumber(a, "gate.alpha", locate);
    if (!(out.alpha > 0 && out.alpha <= 0.5)) failAt(locate, "gate.alpha", "must be in (0, 0.5]");
  }
  const YAML::Node rules = gate["rules"];
  if (!rules || !rules.IsSequence() || rules.size() == 0)
    failAt(locate, "gate.rules", "expected a non-empty list of rules (- metric: ...)");
  if (rules.size() > kMaxGateRules)
    failAt(locate, "gate.rules", "more than " + std::to_string(kMaxGateRules) + " rules");
  for (std::size_t i = 0; i < rules.size(); ++i)
    out.rules.push_back(parseRule(rules[i], "gate.rules[" + std::to_string(i) + "]", out.alpha, locate, registry));
  return out;
}

GateRules loadGateFile(const std::string& file, const metrics::MetricRegistry& registry) {
  const std::string text = readFileLimited(file, kMaxGateFileBytes, "a gate file");
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": YAML error: " + e.msg);
  }
  if (countExpandedNodes(doc, kMaxSpecNodes) > kMaxSpecNodes)
    throw InputError(file + ": more than " + std::to_string(kMaxSpecNodes) + " YAML nodes with its aliases expanded");
  if (!doc.IsMap() || !doc["gate"]) throw InputError(file + ": expected a top-level gate: map (gate: {rules: [...]})");
  Origins origins(file);
  origins.indexLines(doc);
  GateRules rules = parseGateRules(doc["gate"], [&](const std::string& p) { return origins.locate(p); }, registry);
  rules.source = file;
  return rules;
}

const std::vector<std::optional<double>>* GateSummary::Case::find(const std::string& metric) const {
  for (const auto& [name, values] : metrics)
    if (name == metric) return &values;
  return nullptr;
}

const GateSummary::Case* GateSummary::find(const std::string& name, const std::string& variant) const {
  for (const auto& c : cases)
    if (c.name == name && c.variant == variant) return &c;
  return nullptr;
}

GateSummary loadGateSummary(const std::string& file) {
  const nlohmann::json j = readSummaryFile(file);
  auto bad = [&](const std::string& field, const std::string& what) -> InputError {
    return InputError(file + ": " + field + ": expected " + what);
  };
  if (!j.is_object()) throw InputError(file + ": expected a JSON object (a leash summary.json)");
  GateSummary s;
  s.file = file;
  if (!j.contains("experiment") || !j["experiment"].is_string()) throw bad("experiment", "a string");
  s.experiment = j["experiment"].get<std::string>();
  if (j.contains("spec")) s.spec = j["spec"];
  if (j.contains("context")) {
    const nlohmann::json& ctx = j["context"];
    if (!ctx.is_object()) throw bad("context", "an object");
    for (auto [key, out] : {std::pair<const char*, std::string*>{"build_type", &s.build.build_type},
                            {"compiler", &s.build.compiler},
                            {"sanitizers", &s.build.sanitizers}}) {
      if (!ctx.contains(key)) continue;
      if (!ctx[key].is_string()) throw bad(std::string("context.") + key, "a string");
      *out = ctx[key].get<std::string>();
    }
  }
  if (!j.contains("cases") || !j["cases"].is_array()) throw bad("cases", "a list");
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 0; i < j["cases"].size(); ++i) {
    const nlohmann::json& c = j["cases"][i];
    const std::string at = "cases[" + std::to_string(i) + "]";
    if (!c.is_object()) throw bad(at, "an object");
    GateSummary::Case out;
    if (!c.contains("case") || !c["case"].is_string()) throw bad(at + ".case", "a string");
    if (!c.contains("variant") || !c["variant"].is_string()) throw bad(at + ".variant", "a string");
    out.name = c["case"].get<std::string>();
    out.variant = c["variant"].get<std::string>();
    if (!seen.insert({out.name, out.variant}).second)
      throw InputError(file + ": " + at + ": case " + out.name + " variant " + out.variant + " appears twice");
    if (!c.contains("seed_values") || !c["seed_values"].is_array()) throw bad(at + ".seed_values", "a list of seeds");
    std::set<std::int64_t> seeds;
    for (std::size_t k = 0; k < c["seed_values"].size(); ++k) {
      const nlohmann::json& v = c["seed_values"][k];
      if (!v.is_number_integer()) throw bad(at + ".seed_values[" + std::to_string(k) + "]", "an integer seed");
      const auto seed = v.get<std::int64_t>();
      if (!seeds.insert(seed).second)
        throw InputError(file + ": " + at + ".seed_values: seed " + std::to_string(seed) + " appears twice");
      out.seeds.push_back(seed);
    }
    if (c.contains("failed_runs")) {
      if (!c["failed_runs"].is_number_integer() || c["failed_runs"].get<std::int64_t>() < 0 ||
          c["failed_runs"].get<std::int64_t>() > static_cast<std::int64_t>(out.seeds.size()))
        throw bad(at + ".failed_runs", "an integer in [0, " + std::to_string(out.seeds.size()) + "]");
      out.failed_runs = c["failed_runs"].get<int>();
    }
    if (!c.contains("metrics") || !c["metrics"].is_object()) throw bad(at + ".metrics", "an object");
    for (auto it = c["metrics"].begin(); it != c["metrics"].end(); ++it) {
      const std::string mat = at + ".metrics." + it.key();
      if (!metrics::isSnakeCaseName(it.key()))
        throw InputError(file + ": " + at + ".metrics: metric name \"" + it.key() + "\" is not snake_case");
      if (!it->is_object() || !it->contains("values") || !(*it)["values"].is_array())
        throw bad(mat + ".values", "a list of per-seed values");
      const nlohmann::json& values = (*it)["values"];
      if (values.size() != out.seeds.size())
        throw InputError(file + ": " + mat + ".values: " + std::to_string(values.size()) + " values for " +
                         std::to_string(out.seeds.size()) + " seeds (one per seed_values entry expected)");
      std::vector<std::optional<double>> v;
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (values[k].is_null()) {
          v.emplace_back();
        } else if (values[k].is_number()) {
          v.emplace_back(values[k].get<double>());
        } else {
          throw bad(mat + ".values[" + std::to_string(k) + "]", "a number or null");
        }
      }
      out.metrics.emplace_back(it.key(), std::move(v));
    }
    s.cases.push_back(std::move(out));
  }
  return s;
}

namespace {

/// A per-seed series of one (case, variant) of one file: values in seed order.
struct Series {
  std::vector<std::int64_t> seeds;
  std::vector<std::optional<double>> values;
};

std::optional<double> headlineOf(const std::vector<std::optional<double>>& values, metrics::Aggregation aggregation) {
  return metrics::headline(metrics::summarizeSeeds(values), aggregation);
}

std::string ratioName(const GateRule& r, const std::string& case_name, const std::string& variant) {
  std::string den = r.ratio_metric.empty() ? r.metric : r.ratio_metric;
  if (!r.ratio_case.empty() || !r.ratio_variant.empty())
    den += " of " + (r.ratio_case.empty() ? case_name : r.ratio_case) + "/" +
           (r.ratio_variant.empty() ? variant : r.ratio_variant);
  return r.metric + " / " + den;
}

/// The rule's series of `c` in `file` (the ratio, seed by seed, for ratio rules); nullopt when the
/// metric is absent. Throws InputError when a ratio's reference case is absent from a file that has `c`.
std::optional<Series> seriesOf(const GateRule& r, int index, const GateSummary& file, const GateSummary::Case& c) {
  const auto* values = c.find(r.metric);
  if (!values) return std::nullopt;
  Series s{c.seeds, *values};
  if (!r.ratio) return s;
  const std::string ref_case = r.ratio_case.empty() ? c.name : r.ratio_case;
  const std::string ref_variant = r.ratio_variant.empty() ? c.variant : r.ratio_variant;
  const GateSummary::Case* ref = file.find(ref_case, ref_variant);
  if (!ref)
    throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): ratio_to: case " + ref_case +
                     " variant " + ref_variant + " is not in " + file.file);
  const auto* ref_values = ref->find(r.ratio_metric.empty() ? r.metric : r.ratio_metric);
  if (!ref_values) return std::nullopt;
  std::unordered_map<std::int64_t, std::size_t> ref_index;
  for (std::size_t k = 0; k < ref->seeds.size(); ++k) ref_index.emplace(ref->seeds[k], k);
  for (std::size_t i = 0; i < s.seeds.size(); ++i) {
    std::optional<double> den;
    if (auto it = ref_index.find(s.seeds[i]); it != ref_index.end()) den = (*ref_values)[it->second];
    if (s.values[i] && den && *den != 0)
      s.values[i] = *s.values[i] / *den;
    else
      s.values[i].reset();
  }
  return s;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct Counts {
  std::uint64_t events = 0, trials = 0;
};

Counts countEvents(const GateRule& r, int index, const GateSummary& file, const GateSummary::Case& c, const Series& s) {
  const std::vector<std::optional<double>>* trials = nullptr;
  if (!r.trials_metric.empty()) {
    trials = c.find(r.trials_metric);
    if (!trials)
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): trials metric " +
                       r.trials_metric + " is not reported for case " + c.name + " variant " + c.variant + " in " +
                       file.file);
  }
  Counts out;
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const std::optional<double> t = trials ? (*trials)[i] : std::optional<double>(static_cast<double>(r.trials));
    if (!s.values[i] || !t) continue;
    const double v = *s.values[i];
    const std::string where = " at seed " + std::to_string(s.seeds[i]) + " of case " + c.name + " variant " +
                              c.variant + " in " + file.file;
    if (!(*t >= 0) || *t != std::floor(*t) || *t > static_cast<double>(kMaxFisherTrials))
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): trials " +
                       num(*t) + where + " is not a whole number in [0, " +
                       std::to_string(kMaxFisherTrials) + "]");
    if (!(v >= 0 && v <= 1))
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): rate " +
                       num(v) + where + " is not in [0, 1]");
    const double e = v * *t;
    if (std::fabs(e - std::round(e)) > 1e-6 * std::max(1.0, *t))
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): " + num(v) + " x " +
                       num(*t) + " trials" + where +
                       " is not a whole number of events; trials: must count the rate's denominator");
    out.events += static_cast<std::uint64_t>(std::llround(e));
    out.trials += static_cast<std::uint64_t>(*t);
    if (out.trials > kMaxFisherTrials)
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): more than " +
                       std::to_string(kMaxFisherTrials) + " trials in case " + c.name + " variant " + c.variant +
                       " of " + file.file);
  }
  return out;
}

/// Sets the verdict of a row from the signed worsening and the p-values (nullopt: threshold only).
void decide(GateRow& row, double worse, std::optional<double> p_worse, std::optional<double> p_better, double alpha) {
  const double allowance = row.allowance.value_or(0);
  row.p_value = p_worse;
  const bool sig_worse = !p_worse || *p_worse < alpha;
  const bool sig_better = !p_better || *p_better < alpha;
  if (worse > allowance && sig_worse)
    row.verdict = "regressed";
  else if (-worse > allowance && sig_better)
    row.verdict = "improved";
  else
    row.verdict = "pass";
  if (p_worse && worse > allowance && !sig_worse) row.note = "worse than the allowance, not significant";
  if (p_worse && sig_worse && !(worse > allowance)) row.note = "significant, within the allowance (minimum effect)";
}

void evaluatePair(const GateRule& r, int index, const GateSummary& cur_file, const GateSummary& base_file,
                  const GateSummary::Case& cur_case, const GateSummary::Case& base_case, const Series& cur,
                  const Series& base, GateRow& row) {
  const double sign = r.info.better == metrics::Better::kLower ? 1.0 : -1.0;
  const std::string who = r.location + ": rule " + std::to_string(index) + " (" + r.metric + ") on case " +
                          cur_case.name + " variant " + cur_case.variant;
  if (r.test == GateTest::kFisher) {
    const Counts b = countEvents(r, index, base_file, base_case, base);
    const Counts c = countEvents(r, index, cur_file, cur_case, cur);
    row.test = "fisher";
    row.n_baseline = static_cast<int>(b.trials);
    row.n_current = static_cast<int>(c.trials);
    if (b.trials == 0 || c.trials == 0) {
      row.verdict = b.trials == 0 ? "pass" : "regressed";
      row.note = b.trials == 0 ? "no trials in the baseline" : "no trials in the results";
      if (b.trials) row.baseline = static_cast<double>(b.events) / static_cast<double>(b.trials);
      if (c.trials) row.current = static_cast<double>(c.events) / static_cast<double>(c.trials);
      return;
    }
    const double pb = static_cast<double>(b.events) / static_cast<double>(b.trials);
    const double pc = static_cast<double>(c.events) / static_cast<double>(c.trials);
    row.baseline = pb;
    row.current = pc;
    row.allowance = std::max(r.tolerance * std::fabs(pb), r.abs_tolerance);
    const bool lower = r.info.better == metrics::Better::kLower;
    const double p_up = fisherExactGreater(c.events, c.trials, b.events, b.trials);
    const double p_down = fisherExactGreater(b.events, b.trials, c.events, c.trials);
    decide(row, sign * (pc - pb), lower ? p_up : p_down, lower ? p_down : p_up, r.alpha);
    const auto wb = metrics::wilsonInterval95(pb, static_cast<int>(b.trials));
    const auto wc = metrics::wilsonInterval95(pc, static_cast<int>(c.trials));
    char buf[160];
    std::snprintf(buf, sizeof buf, "%llu/%llu vs %llu/%llu events; Wilson 95%% [%.4g, %.4g] vs [%.4g, %.4g]%s",
                  static_cast<unsigned long long>(b.events), static_cast<unsigned long long>(b.trials),
                  static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.trials), wb.first,
                  wb.second, wc.first, wc.second, row.note.empty() ? "" : "; ");
    row.note = buf + row.note;
    return;
  }
  row.baseline = headlineOf(base.values, r.info.aggregation);
  row.current = headlineOf(cur.values, r.info.aggregation);
  std::vector<double> xb, xc;
  for (const auto& v : base.values)
    if (v) xb.push_back(*v);
  for (const auto& v : cur.values)
    if (v) xc.push_back(*v);
  row.n_baseline = static_cast<int>(xb.size());
  row.n_current = static_cast<int>(xc.size());
  if (!row.baseline || !row.current) {
    row.test = toString(r.test == GateTest::kRank ? GateTest::kThreshold : r.test);
    row.verdict = row.baseline && !row.current ? "regressed" : "pass";
    row.note = !row.baseline && !row.current ? "undefined in both"
               : row.baseline                ? "undefined in the results"
                                             : "undefined in the baseline";
    return;
  }
  row.allowance = std::max(r.tolerance * std::fabs(*row.baseline), r.abs_tolerance);
  const double worse = sign * (*row.current - *row.baseline);
  if (r.test == GateTest::kThreshold) {
    row.test = "threshold";
    decide(row, worse, std::nullopt, std::nullopt, r.alpha);
    return;
  }
  const bool paired = r.test == GateTest::kWilcoxon || (r.test == GateTest::kRank && cur.seeds == base.seeds);
  if (paired) {
    row.test = "wilcoxon";
    std::unordered_map<std::int64_t, std::size_t> base_index;
    for (std::size_t k = 0; k < base.seeds.size(); ++k) base_index.emplace(base.seeds[k], k);
    std::vector<double> d;
    for (std::size_t i = 0; i < cur.seeds.size(); ++i) {
      const auto it = base_index.find(cur.seeds[i]);
      if (!cur.values[i] || it == base_index.end() || !base.values[it->second]) continue;
      d.push_back(sign * (*cur.values[i] - *base.values[it->second]));
    }
    if (static_cast<int>(d.size()) < kMinStatisticalSeeds)
      throw InputError(who + ": wilcoxon needs at least " + std::to_string(kMinStatisticalSeeds) +
                       " seeds defined in both files, has " + std::to_string(d.size()));
    row.n_baseline = row.n_current = static_cast<int>(d.size());
    std::vector<double> neg(d.size());
    std::transform(d.begin(), d.end(), neg.begin(), [](double x) { return -x; });
    decide(row, worse, wilcoxonGreater(d).p_value, wilcoxonGreater(neg).p_value, r.alpha);
    return;
  }
  row.test = "mann_whitney";
  if (row.n_baseline < kMinStatisticalSeeds || row.n_current < kMinStatisticalSeeds)
    throw InputError(who + ": mann_whitney needs at least " + std::to_string(kMinStatisticalSeeds) +
                     " defined seeds in each file, has " + std::to_string(row.n_baseline) + " in the baseline and " +
                     std::to_string(row.n_current) + " in the results");
  for (double& v : xb) v *= sign;
  for (double& v : xc) v *= sign;
  decide(row, worse, mannWhitneyGreater(xc, xb).p_value, mannWhitneyGreater(xb, xc).p_value, r.alpha);
}

bool selected(const std::vector<std::string>& names, const std::string& name) {
  return names.empty() || std::find(names.begin(), names.end(), name) != names.end();
}

void checkNamesExist(const GateRule& r, int index, const std::vector<std::string>& names, bool variants,
                     const GateSummary& cur, const GateSummary& base) {
  std::vector<std::string> known;
  for (const GateSummary* f : {&cur, &base})
    for (const auto& c : f->cases) {
      const std::string& n = variants ? c.variant : c.name;
      if (std::find(known.begin(), known.end(), n) == known.end()) known.push_back(n);
    }
  const std::string what = variants ? "variant" : "case";
  for (const auto& n : names) {
    if (std::find(known.begin(), known.end(), n) != known.end()) continue;
    const std::string near = closestMatch(n, known);
    throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric + "): no " + what + " \"" + n +
                     "\" in " + cur.file + " or " + base.file +
                     (near.empty() ? std::string() : "; did you mean " + near + "?") + " (" + what + "s: " +
                     joinList(known) + ")");
  }
}

std::string fmt(std::optional<double> v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

std::string fmtChange(const GateRow& row) {
  if (!row.baseline || !row.current) return "-";
  const double d = *row.current - *row.baseline;
  char buf[64];
  if (*row.baseline != 0)
    std::snprintf(buf, sizeof buf, "%+.4g (%+.1f%%)", d, 100.0 * d / std::fabs(*row.baseline));
  else
    std::snprintf(buf, sizeof buf, "%+.4g", d);
  return buf;
}

std::string fmtP(std::optional<double> p) {
  if (!p) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", *p);
  return buf;
}

nlohmann::json optJson(std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

std::string GateSummary::Build::describe() const {
  auto text = [](const std::string& v) { return v.empty() ? std::string("unrecorded") : v; };
  return text(build_type) + ", " + text(compiler) + ", sanitizers " + text(sanitizers);
}

GateReport evaluateGate(const GateRules& rules, const GateSummary& current, const GateSummary& baseline) {
  if (current.experiment != baseline.experiment)
    throw InputError(current.file + " is experiment \"" + current.experiment + "\", the baseline " + baseline.file +
                     " is experiment \"" + baseline.experiment + "\": a baseline gates the experiment it came from");
  const auto recorded = [](const GateSummary::Build& b) {
    return !b.build_type.empty() && !b.compiler.empty() && !b.sanitizers.empty();
  };
  const bool same_build = current.build == baseline.build && recorded(current.build);
  for (std::size_t i = 0; i < rules.rules.size(); ++i) {
    const GateRule& r = rules.rules[i];
    if (!r.info.runtime || same_build) continue;
    throw InputError(r.location + ": rule " + std::to_string(i + 1) + " (" + r.metric +
                     "): a runtime rule compares runs of one build, but " + current.file + " comes from " +
                     current.build.describe() + " and the baseline " + baseline.file + " from " +
                     baseline.build.describe() +
                     ": run the gate from the baseline's build, or refresh the baseline from this one (--update)");
  }
  GateReport report;
  report.results = current.file;
  report.baseline = baseline.file;
  report.rules_source = rules.source;
  // Every (case, variant) of either file: the results' order, then the baseline's own.
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const GateSummary* f : {&current, &baseline})
    for (const auto& c : f->cases)
      if (std::find(pairs.begin(), pairs.end(), std::make_pair(c.name, c.variant)) == pairs.end())
        pairs.emplace_back(c.name, c.variant);
  for (std::size_t i = 0; i < rules.rules.size(); ++i) {
    const GateRule& r = rules.rules[i];
    const int index = static_cast<int>(i + 1);
    checkNamesExist(r, index, r.cases, false, current, baseline);
    checkNamesExist(r, index, r.variants, true, current, baseline);
    std::size_t rows_before = report.rows.size();
    for (const auto& [case_name, variant] : pairs) {
      if (!selected(r.cases, case_name) || !selected(r.variants, variant)) continue;
      const GateSummary::Case* cc = current.find(case_name, variant);
      const GateSummary::Case* bc = baseline.find(case_name, variant);
      const std::optional<Series> cs = cc ? seriesOf(r, index, current, *cc) : std::nullopt;
      const std::optional<Series> bs = bc ? seriesOf(r, index, baseline, *bc) : std::nullopt;
      if (!cs && !bs) continue;
      GateRow row;
      row.rule = index;
      row.metric = r.ratio ? ratioName(r, case_name, variant) : r.metric;
      row.case_name = case_name;
      row.variant = variant;
      row.test = toString(r.test);
      if (!cs) {
        row.verdict = "missing";
        row.baseline = r.test == GateTest::kFisher ? std::nullopt : headlineOf(bs->values, r.info.aggregation);
        row.note = cc ? "the results do not report it" : "the case is not in the results";
      } else if (!bs) {
        row.verdict = "new";
        row.current = r.test == GateTest::kFisher ? std::nullopt : headlineOf(cs->values, r.info.aggregation);
        row.note = "not in the baseline (leash gate --update adds it)";
      } else {
        evaluatePair(r, index, current, baseline, *cc, *bc, *cs, *bs, row);
      }
      report.rows.push_back(std::move(row));
    }
    if (report.rows.size() == rows_before)
      throw InputError(r.location + ": rule " + std::to_string(index) + " (" + r.metric +
                       "): no selected case of " + current.file + " or " + baseline.file + " reports it");
  }
  for (const auto& bc : baseline.cases) {
    const GateSummary::Case* cc = current.find(bc.name, bc.variant);
    if (!cc || (cc->failed_runs == 0 && bc.failed_runs == 0)) continue;
    GateRow row;
    row.metric = "failed_runs";
    row.case_name = bc.name;
    row.variant = bc.variant;
    row.test = "threshold";
    row.baseline = bc.failed_runs;
    row.current = cc->failed_runs;
    row.n_baseline = static_cast<int>(bc.seeds.size());
    row.n_current = static_cast<int>(cc->seeds.size());
    row.allowance = 0;
    row.verdict = cc->failed_runs > bc.failed_runs ? "regressed" : cc->failed_runs < bc.failed_runs ? "improved" : "pass";
    report.rows.push_back(std::move(row));
  }
  return report;
}

bool GateReport::failed() const {
  return std::any_of(rows.begin(), rows.end(), [](const GateRow& r) { return r.fails(); });
}

nlohmann::json GateReport::toJson() const {
  nlohmann::json j;
  j["verdict"] = failed() ? "fail" : "pass";
  j["results"] = results;
  j["baseline"] = baseline;
  j["rules"] = rules_source;
  std::map<std::string, int> counts{{"pass", 0}, {"improved", 0}, {"regressed", 0}, {"missing", 0}, {"new", 0}};
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) {
    ++counts[r.verdict];
    j["rows"].push_back({{"rule", r.rule},
                         {"metric", r.metric},
                         {"case", r.case_name},
                         {"variant", r.variant},
                         {"test", r.test},
                         {"baseline", optJson(r.baseline)},
                         {"current", optJson(r.current)},
                         {"n_baseline", r.n_baseline},
                         {"n_current", r.n_current},
                         {"allowance", optJson(r.allowance)},
                         {"p_value", optJson(r.p_value)},
                         {"verdict", r.verdict},
                         {"note", r.note}});
  }
  j["counts"] = counts;
  return j;
}

namespace {
std::string verdictLine(const GateReport& r) {
  std::size_t failing = 0;
  for (const auto& row : r.rows) failing += row.fails() ? 1 : 0;
  return std::string(r.failed() ? "FAIL" : "PASS") + ": " + std::to_string(failing) + " of " +
         std::to_string(r.rows.size()) + " rows regressed or missing (" + r.results + " against " + r.baseline + ")";
}
}  // namespace

std::string GateReport::toMarkdown() const {
  std::ostringstream s;
  s << "## leash gate: " << verdictLine(*this) << "\n\nRules: " << rules_source << "\n\n";
  s << "| rule | metric | case / variant | test | baseline | current | change | allowance | p | verdict | note |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto cell = [](std::string v) {
    for (std::size_t i = 0; (i = v.find('|', i)) != std::string::npos; i += 2) v.replace(i, 1, "\\|");
    return v;
  };
  for (const auto& r : rows) {
    const std::string verdict = r.fails() ? "**" + r.verdict + "**" : r.verdict;
    s << "| " << (r.rule ? std::to_string(r.rule) : "-") << " | `" << cell(r.metric) << "` | " << cell(r.case_name)
      << " / " << cell(r.variant) << " | " << r.test << " | " << fmt(r.baseline) << " | " << fmt(r.current) << " | "
      << fmtChange(r) << " | " << fmt(r.allowance) << " | " << fmtP(r.p_value) << " | " << verdict << " | "
      << cell(r.note) << " |\n";
  }
  return s.str();
}

std::string GateReport::toText() const {
  std::vector<std::vector<std::string>> table{
      {"rule", "metric", "case/variant", "test", "baseline", "current", "change", "allowance", "p", "verdict"}};
  for (const auto& r : rows)
    table.push_back({r.rule ? std::to_string(r.rule) : "-", r.metric, r.case_name + "/" + r.variant, r.test,
                     fmt(r.baseline), fmt(r.current), fmtChange(r), fmt(r.allowance), fmtP(r.p_value),
                     r.fails() ? r.verdict + " <--" : r.verdict});
  std::vector<std::size_t> width(table[0].size(), 0);
  for (const auto& line : table)
    for (std::size_t k = 0; k < line.size(); ++k) width[k] = std::max(width[k], line[k].size());
  std::ostringstream s;
  for (const auto& line : table) {
    std::string text;
    for (std::size_t k = 0; k < line.size(); ++k)
      text += line[k] + (k + 1 < line.size() ? std::string(width[k] - line[k].size() + 2, ' ') : "");
    s << text << "\n";
  }
  for (const auto& r : rows)
    if (!r.note.empty() && (r.fails() || r.verdict == "new"))
      s << "  rule " << (r.rule ? std::to_string(r.rule) : "-") << " " << r.metric << " " << r.case_name << "/"
        << r.variant << ": " << r.note << "\n";
  s << verdictLine(*this) << "\n";
  return s.str();
}

int runGateCommand(const GateCommand& command, std::ostream& out) {
  std::error_code ec;
  if (!fs::is_directory(command.dir, ec)) throw InputError(command.dir + ": not a results folder (no such folder)");
  const std::string summary_file = (fs::path(command.dir) / "summary.json").string();
  if (!fs::exists(summary_file, ec))
    throw InputError(command.dir + ": not a complete results folder (no summary.json)");
  const metrics::MetricRegistry registry = metrics::defaultRegistry();
  const GateSummary current = loadGateSummary(summary_file);
  GateRules rules;
  if (!command.rules_file.empty()) {
    rules = loadGateFile(command.rules_file, registry);
  } else {
    if (!current.spec.is_object() || !current.spec.contains("gate"))
      throw InputError(summary_file + ": its spec has no gate: section; add one to the spec or give --rules FILE");
    const std::string where = summary_file + " (its spec)";
    YAML::Node gate;
    try {
      gate = YAML::Load(current.spec["gate"].dump());
    } catch (const YAML::Exception& e) {
      throw InputError(where + ": gate: not readable as YAML: " + e.msg);
    }
    rules = parseGateRules(gate, [&](const std::string&) { return where; }, registry);
    rules.source = where;
  }
  const bool have_baseline = fs::exists(command.baseline, ec);
  if (command.update) {
    for (const auto& c : current.cases)
      if (c.failed_runs > 0)
        throw InputError(summary_file + ": case " + c.name + " variant " + c.variant + " has " +
                         std::to_string(c.failed_runs) + " failed runs; a baseline comes from a complete run");
    evaluateGate(rules, current, current);  // the rules apply to the new baseline (names, seed counts)
    if (have_baseline) {
      const GateSummary old = loadGateSummary(command.baseline);
      GateRules comparable = rules;
      std::vector<int> rule_number;  // comparable's rule i is rule rule_number[i] of `rules`
      for (std::size_t i = 0; i < rules.rules.size(); ++i) rule_number.push_back(static_cast<int>(i + 1));
      if (!(old.build == current.build)) {
        // Runtime values of another build are no reference: say so, and compare the other rules.
        comparable.rules.clear();
        rule_number.clear();
        for (std::size_t i = 0; i < rules.rules.size(); ++i) {
          if (rules.rules[i].info.runtime) continue;
          comparable.rules.push_back(rules.rules[i]);
          rule_number.push_back(static_cast<int>(i + 1));
        }
        out << "leash: the old baseline comes from " << old.build.describe() << ", the results from "
            << current.build.describe() << ": its runtime rules are not compared\n";
      }
      GateReport changes;
      bool compared = true;
      try {
        if (!comparable.rules.empty()) changes = evaluateGate(comparable, current, old);
        for (auto& row : changes.rows)
          if (row.rule > 0) row.rule = rule_number[static_cast<std::size_t>(row.rule - 1)];
      } catch (const InputError& e) {
        if (old.experiment != current.experiment) throw;
        // An old baseline the rules no longer apply to (fewer seeds, other cases) is replaced all the same.
        out << "leash: the old baseline " << command.baseline << " cannot be compared (" << e.what()
            << "); replacing it\n";
        compared = false;
      }
      std::size_t changed = 0;
      for (const auto& r : changes.rows) {
        if (r.baseline == r.current && r.verdict != "new" && r.verdict != "missing") continue;
        if (changed++ == 0) out << "leash: changes against the old baseline " << command.baseline << ":\n";
        out << "  rule " << (r.rule ? std::to_string(r.rule) : "-") << " " << r.metric << " " << r.case_name << "/"
            << r.variant << ": " << fmt(r.baseline) << " -> " << fmt(r.current) << " (" << fmtChange(r) << ", "
            << (r.verdict == "new" ? "added" : r.verdict == "missing" ? "removed" : r.verdict) << ")\n";
      }
      if (compared && changed == 0) out << "leash: no gated value changed against the old baseline " << command.baseline << "\n";
    }
    const fs::path parent = fs::path(command.baseline).parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    writeUserFileAtomic(command.baseline, readFileLimited(summary_file, kMaxSummaryBytes, "a summary.json"));
    out << "leash: " << (have_baseline ? "updated" : "created") << " the baseline " << command.baseline << " from "
        << summary_file << " (" << current.cases.size() << " cases x variants)\n";
    return 0;
  }
  if (!have_baseline)
    throw InputError(command.baseline + ": no such baseline; create it with leash gate " + command.dir +
                     " --update --baseline " + command.baseline);
  const GateReport report = evaluateGate(rules, current, loadGateSummary(command.baseline));
  out << report.toText();
  const std::string json_out =
      command.json_out.empty() ? (fs::path(command.dir) / "gate.json").string() : command.json_out;
  const std::string md_out = command.markdown_out.empty() ? (fs::path(command.dir) / "gate.md").string() : command.markdown_out;
  writeUserFileAtomic(json_out, report.toJson().dump(2) + "\n");
  writeUserFileAtomic(md_out, report.toMarkdown());
  out << "leash: wrote " << json_out << " and " << md_out << "\n";
  return report.failed() ? 1 : 0;
}

}  // namespace leash::experiments
