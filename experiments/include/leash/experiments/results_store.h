#pragma once
/// @file results_store.h
/// results.sqlite: every run and metric of a sweep, with the context (DESIGN.md "Results folder").
///
/// Tables:
/// - `context(key TEXT PRIMARY KEY, value TEXT)`: git_sha, build_type, compiler, sanitizers, host,
///   started_at, shard, cpu, cores, command, leash_version, experiment, spec_json (the resolved spec);
/// - `runs(id INTEGER PRIMARY KEY, "case" TEXT, variant TEXT, seed INTEGER, params_json TEXT,
///   status TEXT ('ok' | 'failed'), error TEXT, wall_s REAL, cpu_s REAL, started_at TEXT, run_dir TEXT)`;
///   params_json is the run's complete typed configuration, defaults included;
/// - `metrics(run_id INTEGER, name TEXT, value REAL, PRIMARY KEY (run_id, name))`;
/// - `metric_info(name TEXT PRIMARY KEY, unit, better, aggregation, description, runtime INTEGER)`.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

struct sqlite3;

namespace leash::experiments {

/// Largest summary.json that any reader of a results folder accepts (`leash merge`, `leash gate`, its
/// baselines) [bytes].
inline constexpr std::uintmax_t kMaxSummaryBytes = std::uintmax_t{512} << 20;

/// One finished run as stored.
struct StoredRun {
  std::string case_name, variant;
  std::int64_t seed = 0;
  std::string params_json;
  std::string status;  ///< "ok" or "failed"
  std::string error;
  double wall_s = 0, cpu_s = 0;
  std::string started_at, run_dir;
  std::map<std::string, double> metrics;
  std::vector<std::string> warnings;  ///< RunRequest::warn messages, in order (summary.json, not the database)
};

/// Writes a results database. Creates (replacing) the file; throws std::runtime_error on SQLite errors.
class ResultsStore {
 public:
  explicit ResultsStore(const std::string& path);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  /// Writes the context rows (key -> value; non-string values as JSON text).
  void setContext(const std::map<std::string, std::string>& context);
  /// Inserts a run and its metrics in one transaction; returns its id.
  std::int64_t addRun(const StoredRun& run);
  /// Records a metric's registry entry (better: lower|higher|none; aggregation: mean|median|max|min|sum).
  void addMetricInfo(const std::string& name, const std::string& unit, const std::string& better,
                     const std::string& aggregation, const std::string& description, bool runtime);

 private:
  void exec(const std::string& sql);
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace leash::experiments
