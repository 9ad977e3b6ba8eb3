#pragma once
/// @file merge.h
/// Reading a complete results folder back (summary.json + results.sqlite), and `leash merge OUT DIR...`:
/// the folders of one sweep run as shards (`leash run --shard K/N`) joined into one results folder whose
/// summary.json and results.sqlite equal those of the unsharded run, runtime metrics and context aside.
///
/// Sharding rule this relies on (runner.h): the sweep's runs are numbered pair * seeds + seed offset,
/// pairs in spec order, and shard K of N runs the runs whose number is K - 1 modulo N.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/experiments/results_store.h"

namespace leash::experiments {

/// Most rows of results.sqlite's `metrics` table a reader accepts.
inline constexpr std::int64_t kMaxMetricRows = 50'000'000;

/// One (case, variant) of a results folder as its summary.json lists it.
struct FolderCase {
  std::string case_name, variant;
  nlohmann::json params;           ///< summary.json cases[].params
  std::vector<std::size_t> runs;   ///< indices into ResultsFolder::runs, in seed order
};

/// A complete results folder read back.
struct ResultsFolder {
  std::string dir;
  nlohmann::json summary;          ///< summary.json as parsed (its fields checked as listed below)
  std::vector<FolderCase> cases;   ///< in summary.json order
  std::vector<StoredRun> runs;     ///< every row of results.sqlite's `runs`, with its metrics and, from
                                   ///< summary.json, its warnings
};

/// Reads DIR/summary.json and DIR/results.sqlite. Checks the summary's size (kMaxSummaryBytes), that it is
/// JSON with schema_version kSummarySchemaVersion, experiment, spec, context (git_sha, build_type strings),
/// cases (case, variant, params, seed_values, warnings) and metrics_info of the expected types; that the
/// database has the tables and columns of results_store.h, at most kMaxRuns runs and kMaxMetricRows metrics,
/// each run once, statuses ok / failed, finite metric values of known runs; and that the summary's seeds are
/// exactly the database's runs. Throws InputError naming the file, the field and what was expected.
ResultsFolder readResultsFolder(const std::string& dir);

/// What `leash merge` does.
struct MergeOptions {
  std::string out_dir;                  ///< the merged results folder (created; an old results folder is replaced)
  std::vector<std::string> shard_dirs;  ///< every shard of one sweep, in any order
  std::string command_line;             ///< for the merged context
};

/// Merges the shards: checks that they are the shards 1..N of one split (each once), of the same experiment,
/// resolved spec, build (git_sha, build_type, compiler, sanitizers, leash_version), per-case overrides and
/// run configurations and seeds, and that each run lies in the shard the sharding rule gives it; then writes OUT with
/// spec.resolved.json, results.sqlite (runs in sweep order, run_dir inside OUT), summary.json (statistics
/// recomputed over all seeds, metrics_info of the shards) and runs/ copied from the shards. The context is
/// the first shard's with started_at the earliest, command this merge, no shard, and `merged_shards` (each
/// shard's folder and context). Prints the summary's path to `out`. Returns 0, or 1 when some merged runs
/// had failed (they are merged as they are). Throws InputError, before OUT is touched, for bad input (exit 2).
int mergeShards(const MergeOptions& options, std::ostream& out);

}  // namespace leash::experiments
