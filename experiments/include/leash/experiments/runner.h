#pragma once
/// @file runner.h
/// Runs a spec's sweep (cases x variants x seeds) in parallel worker processes and writes the
/// results folder: runs/<case>/<variant>/<seed>/ (run.json, log.txt and the kind's logs),
/// results.sqlite, and summary.json last, atomically.
///
/// Each run executes in its own forked process, so global state inside libraries cannot leak between
/// runs and a crashing run cannot take the sweep down; it is recorded as failed with its error. The
/// same spec and seeds give identical metrics whatever `jobs` is (runtime metrics aside).

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/experiments/kind.h"
#include "leash/experiments/results_store.h"
#include "leash/experiments/spec.h"
#include "leash/metrics/registry.h"

namespace leash::experiments {

/// Options of `leash run`.
struct RunOptions {
  std::string out_dir;        ///< results folder; empty: results/<experiment>
  int jobs = 0;               ///< worker processes at once, in [1, kMaxJobs]; 0: one per online core
  int shard_index = 1;        ///< K of --shard K/N (1-based)
  int shard_count = 1;        ///< N of --shard K/N
  std::string command_line;   ///< for the context
  int progress = -1;          ///< 1: progress bar, 0: none, -1: when stderr is a terminal
};

/// Most worker processes `leash run --jobs` starts at once.
inline constexpr int kMaxJobs = 1024;

/// Parses "K/N" (1 <= K <= N); throws InputError("--shard X: expected K/N with 1 <= K <= N").
void parseShard(const std::string& text, int& index, int& count);

/// Parses the value of --jobs: an integer in [1, kMaxJobs]; throws InputError naming the option.
int parseJobs(const std::string& text);

/// One validated (case, variant) of a spec. Its body is not kept (a sweep of many cases would hold
/// every body at once): resolveCase(spec, case_index, variant) gives it again.
struct ValidatedCase {
  std::size_t case_index = 0;  ///< into Spec::cases
  std::string case_name;
  std::string variant;
  nlohmann::json params;       ///< the dotted paths the case, the variant and --set set (ResolvedCase::params)
};

/// Validates every (case, variant) of `spec` with its kind, one at a time (time and memory linear in
/// the number of cases): unknown top-level fields first (with the closest framework key or kind
/// section), then each resolved body. Throws InputError on the first invalid one, naming the case and
/// variant unless the spec has neither.
std::vector<ValidatedCase> validateSpec(const Spec& spec, const KindRegistry& kinds);

/// Checks that `dir` is, or can be created as, a folder this process can write into, creating it.
/// Throws InputError "OPTION DIR: ..." (e.g. `--out x: exists and is not a folder`, `...: cannot create
/// the folder: Permission denied`, `...: cannot write into the folder: Read-only file system`).
void prepareWritableFolder(const std::string& dir, const std::string& option);

/// Runs the sweep. Prints progress to stderr and the summary path to `out`. Returns the exit code:
/// 0 all runs succeeded, 1 some failed (all recorded). Throws InputError for bad input (before any
/// results folder is created, or for an output folder that cannot be written).
int runSpec(const Spec& spec, const KindRegistry& kinds, const RunOptions& options, std::ostream& out);

/// The folder name of a case / variant / seed inside runs/: characters outside [A-Za-z0-9._-] become
/// '_', and "", "." and ".." become "_", "_." and "_.." (a name never leaves its parent folder).
std::string safeName(const std::string& s);

/// Version of the summary.json format (and of the `schema_version` context row) this leash writes.
inline constexpr int kSummarySchemaVersion = 1;

/// The runs of one (case, variant) of a results folder, in seed order.
struct CaseRuns {
  std::string case_name, variant;
  nlohmann::json params;               ///< the dotted paths the case, the variant and --set set (ResolvedCase::params)
  std::vector<const StoredRun*> runs;  ///< not owned
};

/// The registry entry of a metric by name, nullopt for a metric that is not registered.
using MetricLookup = std::function<std::optional<metrics::MetricInfo>(const std::string&)>;

/// Writes DIR/summary.json (atomically: temp file + rename) for `cases` in the given order, with the
/// statistics over seeds of every metric (metrics/seed_stats.h; Wilson's interval for rates), and adds
/// the entry of each metric `lookup` knows to summary.json's metrics_info and to `store`'s metric_info.
/// Metrics `lookup` does not know are summarised with Student's interval and named on stderr.
void writeSummary(const std::string& dir, const std::string& experiment, const nlohmann::json& resolved_spec,
                  const nlohmann::json& context, const std::vector<CaseRuns>& cases, const MetricLookup& lookup,
                  ResultsStore& store);

/// The rows of results.sqlite's `context` table: every field of `context` (strings as they are, other
/// values as JSON text), `experiment`, `spec_json` (the resolved spec) and `schema_version`.
std::map<std::string, std::string> contextRows(const nlohmann::json& context, const std::string& experiment,
                                               const nlohmann::json& resolved_spec);

/// Makes `dir` ready to receive a results folder: creates it, or empties an old results folder there
/// (summary.json first, so that an interrupted rewrite never looks complete). Throws InputError
/// "OPTION DIR: ..." for a file, a folder that cannot be written, or a non-empty folder that holds no
/// leash results (which it never deletes).
void prepareResultsFolder(const std::string& dir, const std::string& option);

/// Writes `content` to `path` through `path`.tmp and a rename, so that readers never see part of it.
/// Throws std::runtime_error when the file cannot be written.
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace leash::experiments
