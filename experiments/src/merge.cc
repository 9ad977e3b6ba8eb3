#include "leash/experiments/merge.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "leash/core/error.h"
#include "leash/experiments/bounded_read.h"
#include "leash/experiments/json_text.h"
#include "leash/experiments/runner.h"
#include "leash/experiments/spec.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

std::string runId(const StoredRun& r) { return r.case_name + "/" + r.variant + "/" + std::to_string(r.seed); }

/// `obj[key]` of JSON type `type` ("string", "object", "array", "integer", "boolean"); throws InputError
/// "FILE: WHERE.KEY: expected a TYPE" (or "...: required field missing").
const nlohmann::json& field(const nlohmann::json& obj, const std::string& key, const std::string& type,
                            const std::string& file, const std::string& where) {
  const std::string path = where.empty() ? key : where + "." + key;
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file + ": " + path + ": required field missing");
  const bool ok = (type == "string" && it->is_string()) || (type == "object" && it->is_object()) ||
                  (type == "array" && it->is_array()) || (type == "integer" && it->is_number_integer()) ||
                  (type == "boolean" && it->is_boolean());
  if (!ok) throw InputError(file + ": " + path + ": expected " + (type == "array" || type == "integer" ? "an " : "a ") + type);
  return *it;
}

nlohmann::json readSummaryJson(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a results folder (no such folder)");
  const std::string file = (fs::path(dir) / "summary.json").string();
  if (!fs::exists(file, ec)) throw InputError(dir + ": not a complete results folder (no summary.json)");
  const nlohmann::json j = readSummaryFile(file);
  if (!j.is_object()) throw InputError(file + ": expected a JSON object (a leash summary)");
  const nlohmann::json& version = field(j, "schema_version", "integer", file, "");
  if (version != kSummarySchemaVersion)
    throw InputError(file + ": schema_version " + version.dump() + ": this leash reads version " +
                     std::to_string(kSummarySchemaVersion));
  field(j, "experiment", "string", file, "");
  field(j, "spec", "object", file, "");
  const nlohmann::json& context = field(j, "context", "object", file, "");
  field(context, "git_sha", "string", file, "context");
  field(context, "build_type", "string", file, "context");
  field(j, "cases", "array", file, "");
  const nlohmann::json& info = field(j, "metrics_info", "object", file, "");
  for (auto it = info.begin(); it != info.end(); ++it) {
    const std::string where = "metrics_info." + it.key();
    if (!it->is_object()) throw InputError(file + ": " + where + ": expected an object");
    for (const char* key : {"unit", "better", "aggregation", "description"}) field(*it, key, "string", file, where);
    field(*it, "runtime", "boolean", file, where);
  }
  return j;
}

/// A read-only results.sqlite; errors name the file.
class Database {
 public:
  explicit Database(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(path + ": cannot open: " + msg);
    }
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Prepares `sql`; a missing table or column, or a file that is no database, is bad input.
  sqlite3_stmt* prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK)
      throw InputError(path_ + ": not a leash results database (" + sqlite3_errmsg(db_) + ")");
    return s;
  }
  /// sqlite3_step; SQLITE_ROW -> true, SQLITE_DONE -> false, anything else is bad input.
  bool step(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(path_ + ": cannot read (" + sqlite3_errmsg(db_) + ")");
  }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

struct StatementGuard {
  sqlite3_stmt* s;
  ~StatementGuard() { sqlite3_finalize(s); }
};

std::string textColumn(sqlite3_stmt* s, int i, bool required, const std::string& file, const std::string& what) {
  const int type = sqlite3_column_type(s, i);
  if (type == SQLITE_NULL && !required) return "";
  if (type != SQLITE_TEXT) throw InputError(file + ": " + what + ": expected text");
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s, i)));
}

double realColumn(sqlite3_stmt* s, int i, const std::string& file, const std::string& what) {
  const int type = sqlite3_column_type(s, i);
  if (type == SQLITE_NULL) return 0;
  if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) throw InputError(file + ": " + what + ": expected a number");
  return sqlite3_column_double(s, i);
}

std::int64_t countRows(Database& db, const char* sql) {
  StatementGuard st{db.prepare(sql)};
  db.step(st.s);
  return sqlite3_column_int64(st.s, 0);
}

void readDatabase(const std::string& dir, ResultsFolder& folder) {
  const std::string file = (fs::path(dir) / "results.sqlite").string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(dir + ": not a complete results folder (no results.sqlite)");
  Database db(file);
  const std::int64_t runs = countRows(db, "SELECT COUNT(*) FROM runs;");
  if (runs > kMaxRuns)
    throw InputError(file + ": " + std::to_string(runs) + " runs, more than " + std::to_string(kMaxRuns) +
                     ", the limit for a sweep");
  const std::int64_t metric_rows = countRows(db, "SELECT COUNT(*) FROM metrics;");
  if (metric_rows > kMaxMetricRows)
    throw InputError(file + ": " + std::to_string(metric_rows) + " metric values, more than " +
                     std::to_string(kMaxMetricRows) + ", the limit of a reader");
  std::map<std::int64_t, std::size_t> by_id;
  std::set<std::string> seen;
  {
    StatementGuard st{db.prepare("SELECT id, \"case\", variant, seed, params_json, status, error, wall_s, cpu_s, "
                                 "started_at, run_dir FROM runs ORDER BY id;")};
    folder.runs.reserve(static_cast<std::size_t>(runs));
    while (db.step(st.s)) {
      const std::int64_t id = sqlite3_column_int64(st.s, 0);
      const std::string where = "runs row " + std::to_string(id);
      StoredRun r;
      r.case_name = textColumn(st.s, 1, true, file, where + " case");
      r.variant = textColumn(st.s, 2, true, file, where + " variant");
      if (sqlite3_column_type(st.s, 3) != SQLITE_INTEGER) throw InputError(file + ": " + where + " seed: expected an integer");
      r.seed = sqlite3_column_int64(st.s, 3);
      if (r.seed < 0) throw InputError(file + ": " + where + " seed " + std::to_string(r.seed) + ": expected >= 0");
      r.params_json = textColumn(st.s, 4, false, file, where + " params_json");
      r.status = textColumn(st.s, 5, true, file, where + " status");
      if (r.status != "ok" && r.status != "failed")
        throw InputError(file + ": " + where + " status \"" + r.status + "\": expected ok or failed");
      r.error = textColumn(st.s, 6, false, file, where + " error");
      r.wall_s = realColumn(st.s, 7, file, where + " wall_s");
      r.cpu_s = realColumn(st.s, 8, file, where + " cpu_s");
      r.started_at = textColumn(st.s, 9, false, file, where + " started_at");
      r.run_dir = textColumn(st.s, 10, false, file, where + " run_dir");
      if (!seen.insert(runId(r)).second) throw InputError(file + ": run " + runId(r) + " is stored twice");
      by_id[id] = folder.runs.size();
      folder.runs.push_back(std::move(r));
    }
  }
  StatementGuard st{db.prepare("SELECT run_id, name, value FROM metrics;")};
  while (db.step(st.s)) {
    const std::int64_t id = sqlite3_column_int64(st.s, 0);
    const auto it = by_id.find(id);
    if (it == by_id.end()) throw InputError(file + ": metrics row of run_id " + std::to_string(id) + ": no such run");
    const std::string name = textColumn(st.s, 1, true, file, "metrics row of run_id " + std::to_string(id) + " name");
    const int type = sqlite3_column_type(st.s, 2);
    const double v = sqlite3_column_double(st.s, 2);
    if ((type != SQLITE_FLOAT && type != SQLITE_INTEGER) || !std::isfinite(v))
      throw InputError(file + ": metric " + name + " of run " + runId(folder.runs[it->second]) +
                       ": expected a finite number");
    folder.runs[it->second].metrics[name] = v;
  }
}

/// Better / Aggregation from their summary.json spelling (metrics::toString's).
metrics::MetricInfo metricInfoFromJson(const std::string& name, const nlohmann::json& j, const std::string& file) {
  metrics::MetricInfo m;
  m.name = name;
  m.unit = j["unit"].get<std::string>();
  m.description = j["description"].get<std::string>();
  m.runtime = j["runtime"].get<bool>();
  const std::string better = j["better"].get<std::string>();
  bool ok = false;
  for (auto b : {metrics::Better::kLower, metrics::Better::kHigher, metrics::Better::kNone})
    if (metrics::toString(b) == better) m.better = b, ok = true;
  if (!ok)
    throw InputError(file + ": metrics_info." + name + ".better \"" + better + "\": expected lower, higher or none");
  const std::string aggregation = j["aggregation"].get<std::string>();
  ok = false;
  for (auto a : {metrics::Aggregation::kMean, metrics::Aggregation::kMedian, metrics::Aggregation::kMax,
                 metrics::Aggregation::kMin, metrics::Aggregation::kSum})
    if (metrics::toString(a) == aggregation) m.aggregation = a, ok = true;
  if (!ok)
    throw InputError(file + ": metrics_info." + name + ".aggregation \"" + aggregation +
                     "\": expected mean, median, max, min or sum");
  return m;
}

/// Parses "K/N" of context.shard.
bool parseShardText(const std::string& text, int& index, int& count) {
  try {
    parseShard(text, index, count);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

/// The first top-level key of two objects whose values differ ("" if equal).
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b) {
  std::set<std::string> keys;
  for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
  for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
  for (const auto& k : keys)
    if (!a.contains(k) || !b.contains(k) || a[k] != b[k]) return k;
  return "";
}

struct Shard {
  ResultsFolder folder;
  int index = 0, count = 0;
};

/// A (case, variant) across the shards.
struct Pair {
  std::string case_name, variant;
  nlohmann::json params;
  std::string params_json;
  std::string first_dir;                                 ///< shard it was first seen in
  std::vector<std::pair<std::size_t, std::size_t>> runs;  ///< (shard, run index)
  std::size_t position = 0;                              ///< in the unsharded sweep
};

}  // namespace

ResultsFolder readResultsFolder(const std::string& dir) {
  ResultsFolder folder;
  folder.dir = dir;
  folder.summary = readSummaryJson(dir);
  readDatabase(dir, folder);
  const std::string file = (fs::path(dir) / "summary.json").string();
  std::map<std::string, std::size_t> run_of;
  for (std::size_t i = 0; i < folder.runs.size(); ++i) run_of[runId(folder.runs[i])] = i;
  std::set<std::size_t> listed;
  const nlohmann::json& cases = folder.summary["cases"];
  std::set<std::pair<std::string, std::string>> pairs;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const std::string where = "cases[" + std::to_string(c) + "]";
    if (!cases[c].is_object()) throw InputError(file + ": " + where + ": expected an object");
    FolderCase fc;
    fc.case_name = field(cases[c], "case", "string", file, where).get<std::string>();
    fc.variant = field(cases[c], "variant", "string", file, where).get<std::string>();
    fc.params = field(cases[c], "params", "object", file, where);
    if (!pairs.insert({fc.case_name, fc.variant}).second)
      throw InputError(file + ": " + where + ": case " + fc.case_name + ", variant " + fc.variant + " is listed twice");
    const nlohmann::json& seeds = field(cases[c], "seed_values", "array", file, where);
    std::map<std::int64_t, std::size_t> run_of_seed;
    for (const auto& s : seeds) {
      if (!s.is_number_integer()) throw InputError(file + ": " + where + ".seed_values: expected integers");
      StoredRun key;
      key.case_name = fc.case_name;
      key.variant = fc.variant;
      key.seed = s.get<std::int64_t>();
      const auto it = run_of.find(runId(key));
      if (it == run_of.end() || !listed.insert(it->second).second)
        throw InputError(dir + ": results.sqlite and summary.json disagree: run " + runId(key) +
                         (it == run_of.end() ? " is not in results.sqlite" : " is listed twice"));
      fc.runs.push_back(it->second);
      run_of_seed[key.seed] = it->second;
    }
    if (const auto w = cases[c].find("warnings"); w != cases[c].end()) {
      if (!w->is_array()) throw InputError(file + ": " + where + ".warnings: expected an array");
      for (const auto& entry : *w) {
        if (!entry.is_object()) throw InputError(file + ": " + where + ".warnings: expected {seed, message} objects");
        const std::int64_t seed = field(entry, "seed", "integer", file, where + ".warnings[]").get<std::int64_t>();
        const std::string message = field(entry, "message", "string", file, where + ".warnings[]").get<std::string>();
        const auto it = run_of_seed.find(seed);
        if (it == run_of_seed.end())
          throw InputError(file + ": " + where + ".warnings: seed " + std::to_string(seed) + " is not in seed_values");
        folder.runs[it->second].warnings.push_back(message);
      }
    }
    std::sort(fc.runs.begin(), fc.runs.end(),
              [&](std::size_t a, std::size_t b) { return folder.runs[a].seed < folder.runs[b].seed; });
    folder.cases.push_back(std::move(fc));
  }
  if (listed.size() != folder.runs.size())
    for (std::size_t i = 0; i < folder.runs.size(); ++i)
      if (!listed.count(i))
        throw InputError(dir + ": results.sqlite and summary.json disagree: run " + runId(folder.runs[i]) +
                         " is not in summary.json");
  return folder;
}

int mergeShards(const MergeOptions& options, std::ostream& out) {
  if (options.shard_dirs.empty()) throw InputError("merge: no shard folders given (leash merge OUT DIR...)");
  std::vector<Shard> shards;
  for (const auto& dir : options.shard_dirs) {
    Shard s;
    s.folder = readResultsFolder(dir);
    const nlohmann::json& context = s.folder.summary["context"];
    const auto shard = context.find("shard");
    if (shard == context.end())
      throw InputError(dir + ": not a shard: its summary.json has no context.shard (`leash run --shard K/N` writes one)");
    if (!shard->is_string() || !parseShardText(shard->get<std::string>(), s.index, s.count))
      throw InputError(dir + "/summary.json: context.shard " + shard->dump() + ": expected \"K/N\" with 1 <= K <= N");
    shards.push_back(std::move(s));
  }

  // Same sweep, same build, a complete split.
  const Shard& first = shards.front();
  const std::string& dir0 = first.folder.dir;
  const nlohmann::json& ctx0 = first.folder.summary["context"];
  auto shardName = [](const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); };
  std::map<int, std::string> dir_of_index;
  for (const Shard& s : shards) {
    const std::string& dir = s.folder.dir;
    const nlohmann::json& sum = s.folder.summary;
    if (sum["experiment"] != first.folder.summary["experiment"])
      throw InputError(dir + ": experiment " + sum["experiment"].get<std::string>() + ", but " + dir0 + " is experiment " +
                       first.folder.summary["experiment"].get<std::string>() + ": shards of different specs");
    if (const std::string key = firstDifference(sum["spec"], first.folder.summary["spec"]); !key.empty())
      throw InputError(dir + ": its spec differs from " + dir0 + "'s in field " + key + ": shards of different specs");
    for (const char* key : {"git_sha", "build_type", "compiler", "sanitizers", "leash_version"}) {
      const nlohmann::json a = sum["context"].value(key, nlohmann::json()), b = ctx0.value(key, nlohmann::json());
      if (a != b)
        throw InputError(dir + ": " + key + " " + (a.is_string() ? a.get<std::string>() : a.dump()) + ", but " + dir0 +
                         " has " + (b.is_string() ? b.get<std::string>() : b.dump()) + ": shards of different builds");
    }
    if (s.count != first.count)
      throw InputError(dir + ": shard " + shardName(s) + ", but " + dir0 + " is shard " + shardName(first) +
                       ": shards of different splits");
    const auto [it, inserted] = dir_of_index.emplace(s.index, dir);
    if (!inserted)
      throw InputError(dir + ": shard " + shardName(s) + " again (" + it->second + " is shard " + shardName(s) +
                       " too): overlapping shards; give each shard once");
  }
  if (static_cast<int>(dir_of_index.size()) != first.count) {
    std::string missing, given;
    int n_missing = 0;
    for (int k = 1; k <= first.count; ++k) {
      const std::string name = std::to_string(k) + "/" + std::to_string(first.count);
      if (dir_of_index.count(k)) {
        given += (given.empty() ? "" : ", ") + name;
      } else if (n_missing++ < 10) {
        missing += (missing.empty() ? "" : ", ") + name;
      }
    }
    if (n_missing > 10) missing += ", ... (" + std::to_string(n_missing - 10) + " more)";
    throw InputError("shard" + std::string(n_missing > 1 ? "s " : " ") + missing + (n_missing > 1 ? " are" : " is") +
                     " missing: merge needs every shard of the sweep (given: " + given + ")");
  }

  // The (case, variant) pairs, their configurations and runs.
  std::vector<Pair> pairs;
  std::map<std::pair<std::string, std::string>, std::size_t> pair_of;
  std::int64_t min_seed = INT64_MAX;
  for (std::size_t si = 0; si < shards.size(); ++si) {
    const ResultsFolder& f = shards[si].folder;
    for (const FolderCase& fc : f.cases) {
      auto [it, inserted] = pair_of.emplace(std::make_pair(fc.case_name, fc.variant), pairs.size());
      if (inserted) {
        Pair p;
        p.case_name = fc.case_name;
        p.variant = fc.variant;
        p.params = fc.params;
        p.params_json = f.runs[fc.runs.front()].params_json;
        p.first_dir = f.dir;
        pairs.push_back(std::move(p));
      }
      Pair& p = pairs[it->second];
      const std::string what = "case " + fc.case_name + ", variant " + fc.variant;
      if (fc.params != p.params)
        throw InputError(f.dir + ": " + what + " sets " + dumpJson(fc.params) + ", but in " + p.first_dir + " " +
                         dumpJson(p.params) + ": shards of different --set overrides");
      for (std::size_t ri : fc.runs) {
        const StoredRun& r = f.runs[ri];
        if (r.params_json != p.params_json)
          throw InputError(f.dir + ": run " + runId(r) + " has another configuration than " + what + " in " +
                           p.first_dir + ": shards of different specs, --set overrides or builds");
        p.runs.emplace_back(si, ri);
        min_seed = std::min(min_seed, r.seed);
      }
    }
  }
  if (pairs.empty()) throw InputError(dir0 + ": the shards hold no runs");

  // Seeds: every pair has the same contiguous seeds, each in exactly one shard.
  auto seedOf = [&](const std::pair<std::size_t, std::size_t>& ref) { return shards[ref.first].folder.runs[ref.second].seed; };
  for (Pair& p : pairs)
    std::sort(p.runs.begin(), p.runs.end(), [&](const auto& a, const auto& b) { return seedOf(a) < seedOf(b); });
  const std::int64_t seeds = static_cast<std::int64_t>(pairs.front().runs.size());
  for (const Pair& p : pairs) {
    if (static_cast<std::int64_t>(p.runs.size()) != seeds)
      throw InputError("case " + p.case_name + ", variant " + p.variant + " has " + std::to_string(p.runs.size()) +
                       " runs across the shards, case " + pairs.front().case_name + ", variant " +
                       pairs.front().variant + " " + std::to_string(seeds) +
                       ": shards of different --seeds, or runs missing from a shard");
    for (std::int64_t s = 0; s < seeds; ++s) {
      const std::int64_t seed = seedOf(p.runs[static_cast<std::size_t>(s)]);
      if (seed - min_seed == s) continue;  // seeds are >= 0, so no overflow
      const bool duplicate = s > 0 && seed == seedOf(p.runs[static_cast<std::size_t>(s) - 1]);
      const std::string id = p.case_name + "/" + p.variant + "/" + std::to_string(duplicate ? seed : min_seed + s);
      if (duplicate)
        throw InputError("run " + id + " is in both " + shards[p.runs[static_cast<std::size_t>(s) - 1].first].folder.dir +
                         " and " + shards[p.runs[static_cast<std::size_t>(s)].first].folder.dir + ": overlapping shards");
      throw InputError("run " + id + " is in no shard: shards of different --seeds, or runs missing from a shard");
    }
  }

  // Positions in the unsharded sweep: run number = position * seeds + (seed - first seed), and shard K of N
  // has the numbers = K - 1 (mod N). Each pair's first seed lies in the shard of residue position * seeds
  // mod N; within a shard, pairs are listed in sweep order.
  const std::size_t n_pairs = pairs.size();
  const auto n_shards = static_cast<std::int64_t>(first.count);
  std::vector<std::size_t> shard_of_index(static_cast<std::size_t>(first.count) + 1);
  for (std::size_t si = 0; si < shards.size(); ++si) shard_of_index[static_cast<std::size_t>(shards[si].index)] = si;
  const std::string mismatch = "the shards' runs do not fit one sweep of " + std::to_string(n_pairs) +
                               " (case, variant) pairs x " + std::to_string(seeds) + " seeds split " +
                               std::to_string(first.count) + " ways: shards of different sweeps";
  std::vector<std::vector<std::size_t>> group(static_cast<std::size_t>(first.count));  // by shard K - 1
  for (int k = 1; k <= first.count; ++k) {
    const std::size_t si = shard_of_index[static_cast<std::size_t>(k)];
    for (const FolderCase& fc : shards[si].folder.cases) {
      const std::size_t pi = pair_of.at({fc.case_name, fc.variant});
      if (pairs[pi].runs.front().first == si) group[static_cast<std::size_t>(k - 1)].push_back(pi);
    }
  }
  std::vector<std::size_t> used(group.size(), 0);
  for (std::size_t pos = 0; pos < n_pairs; ++pos) {
    const auto k = static_cast<std::size_t>((static_cast<std::int64_t>(pos) * seeds) % n_shards);
    if (used[k] == group[k].size()) throw InputError(mismatch);
    pairs[group[k][used[k]++]].position = pos;
  }
  for (std::size_t k = 0; k < group.size(); ++k)
    if (used[k] != group[k].size()) throw InputError(mismatch);
  for (const Pair& p : pairs)
    for (const auto& ref : p.runs) {
      const std::int64_t number = static_cast<std::int64_t>(p.position) * seeds + (seedOf(ref) - min_seed);
      const Shard& s = shards[ref.first];
      if (number % n_shards != s.index - 1)
        throw InputError("run " + runId(s.folder.runs[ref.second]) + " is in " + s.folder.dir + " (shard " +
                         shardName(s) + ") but belongs to shard " + std::to_string(number % n_shards + 1) + "/" +
                         std::to_string(n_shards) + ": shards of different sweeps");
    }
  std::vector<std::size_t> order(n_pairs);
  for (std::size_t i = 0; i < n_pairs; ++i) order[pairs[i].position] = i;
  for (const Shard& s : shards) {
    std::size_t last = 0;
    bool any = false;
    for (const FolderCase& fc : s.folder.cases) {
      const std::size_t pos = pairs[pair_of.at({fc.case_name, fc.variant})].position;
      if (any && pos <= last) throw InputError(s.folder.dir + ": its cases are not in sweep order: " + mismatch);
      last = pos;
      any = true;
    }
  }

  // The shards' metric registry entries.
  std::map<std::string, metrics::MetricInfo> info;
  std::map<std::string, std::pair<nlohmann::json, std::string>> info_source;  // entry, folder
  for (const Shard& s : shards) {
    const nlohmann::json& mi = s.folder.summary["metrics_info"];
    for (auto it = mi.begin(); it != mi.end(); ++it) {
      const auto [at, inserted] = info_source.emplace(it.key(), std::make_pair(*it, s.folder.dir));
      if (inserted)
        info[it.key()] = metricInfoFromJson(it.key(), *it, (fs::path(s.folder.dir) / "summary.json").string());
      else if (*it != at->second.first)
        throw InputError(s.folder.dir + ": the registry entry of metric " + it.key() + " differs from " +
                         at->second.second + "'s: shards of different builds");
    }
  }

  // Every run folder is there before anything is written.
  const std::string& out_dir = options.out_dir;
  std::error_code ec;
  for (const Shard& s : shards)
    if (fs::exists(out_dir, ec) && fs::equivalent(out_dir, s.folder.dir, ec))
      throw InputError("OUT " + out_dir + ": is the shard folder " + s.folder.dir + "; merge into another folder");
  auto runPath = [](const std::string& dir, const StoredRun& r) {
    return dir + "/runs/" + safeName(r.case_name) + "/" + safeName(r.variant) + "/" + std::to_string(r.seed);
  };
  for (const Shard& s : shards)
    for (const StoredRun& r : s.folder.runs)
      if (!fs::is_directory(runPath(s.folder.dir, r), ec))
        throw InputError(runPath(s.folder.dir, r) + ": missing: the folder of run " + runId(r) +
                         " (merge reads a shard folder with its runs/)");

  prepareResultsFolder(out_dir, "OUT");
  const nlohmann::json& spec = first.folder.summary["spec"];
  writeFileAtomic(out_dir + "/spec.resolved.json", dumpJson(spec, 2) + "\n");
  nlohmann::json context = ctx0;
  context.erase("shard");
  context["command"] = options.command_line;
  context["merged_shards"] = nlohmann::json::array();
  std::vector<const Shard*> by_index;
  for (int k = 1; k <= first.count; ++k) by_index.push_back(&shards[shard_of_index[static_cast<std::size_t>(k)]]);
  for (const Shard* s : by_index) {
    nlohmann::json entry = s->folder.summary["context"];
    entry["dir"] = s->folder.dir;
    context["merged_shards"].push_back(entry);
    const nlohmann::json started = entry.value("started_at", nlohmann::json());
    if (started.is_string() && context["started_at"].is_string() &&
        started.get<std::string>() < context["started_at"].get<std::string>())
      context["started_at"] = started;
  }
  ResultsStore store(out_dir + "/results.sqlite");
  store.setContext(contextRows(context, first.folder.summary["experiment"].get<std::string>(), spec));

  std::vector<StoredRun> merged;
  merged.reserve(n_pairs * static_cast<std::size_t>(seeds));
  std::size_t failed = 0;
  for (std::size_t pos = 0; pos < n_pairs; ++pos)
    for (const auto& ref : pairs[order[pos]].runs) {
      const Shard& s = shards[ref.first];
      StoredRun r = s.folder.runs[ref.second];
      r.run_dir = runPath(out_dir, r);
      fs::create_directories(fs::path(r.run_dir).parent_path());
      fs::copy(runPath(s.folder.dir, r), r.run_dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
      store.addRun(r);
      if (r.status != "ok") ++failed;
      r.params_json = std::string();  // stored; the summary needs only the metrics
      merged.push_back(std::move(r));
    }
  std::vector<CaseRuns> case_runs;
  std::size_t next = 0;
  for (std::size_t pos = 0; pos < n_pairs; ++pos) {
    const Pair& p = pairs[order[pos]];
    CaseRuns cr{p.case_name, p.variant, p.params, {}};
    for (std::size_t i = 0; i < p.runs.size(); ++i) cr.runs.push_back(&merged[next++]);
    case_runs.push_back(std::move(cr));
  }
  writeSummary(out_dir, first.folder.summary["experiment"].get<std::string>(), spec, context, case_runs,
               [&info](const std::string& name) -> std::optional<metrics::MetricInfo> {
                 const auto it = info.find(name);
                 return it == info.end() ? std::nullopt : std::optional<metrics::MetricInfo>(it->second);
               },
               store);
  out << "leash: merged " << shards.size() << " shards, " << merged.size() << " runs, " << failed
      << " failed; summary: " << out_dir << "/summary.json" << std::endl;  // before the failures on stderr
  for (const StoredRun& r : merged)
    if (r.status != "ok")
      std::fprintf(stderr, "leash: failed run %s: %s\n", runId(r).c_str(), r.error.c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace leash::experiments
