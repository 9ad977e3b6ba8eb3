#pragma once
/// @file runner.h
/// Runs a spec's sweep (cases x variants x seeds) in parallel worker processes and writes the
/// results folder: runs/<case>/<variant>/<seed>/ (run.json, log.txt and the kind's logs),
/// results.sqlite, and summary.json last, atomically.
///
/// Each run executes in its own forked process, so global state inside libraries cannot leak between
/// runs and a crashing run cannot take the sweep down; it is recorded as failed with its error. The
/// same spec and seeds give identical metrics whatever `jobs` is (runtime metrics aside).

#include <iosfwd>
#include <string>

#include "leash/experiments/kind.h"
#include "leash/experiments/spec.h"

namespace leash::experiments {

/// Options of `leash run`.
struct RunOptions {
  std::string out_dir;        ///< results folder; empty: results/<experiment>
  int jobs = 0;               ///< worker processes at once; 0: all online cores
  int shard_index = 1;        ///< K of --shard K/N (1-based)
  int shard_count = 1;        ///< N of --shard K/N
  std::string command_line;   ///< for the context
  int progress = -1;          ///< 1: progress bar, 0: none, -1: when stderr is a terminal
};

/// Parses "K/N" (1 <= K <= N); throws InputError("--shard X: expected K/N with 1 <= K <= N").
void parseShard(const std::string& text, int& index, int& count);

/// Validates every (case, variant) of `spec` with its kind; returns the resolved cases with their
/// typed params (JSON). Throws InputError on the first invalid one.
struct ValidatedCase {
  ResolvedCase resolved;
  nlohmann::json typed_params;
};
std::vector<ValidatedCase> validateSpec(const Spec& spec, const KindRegistry& kinds);

/// Runs the sweep. Prints progress to stderr and the summary path to `out`. Returns the exit code:
/// 0 all runs succeeded, 1 some failed (all recorded). Throws InputError for bad input (before any
/// results folder is created).
int runSpec(const Spec& spec, const KindRegistry& kinds, const RunOptions& options, std::ostream& out);

/// The folder name of a case / variant / seed inside runs/ (characters outside [A-Za-z0-9._-] -> '_').
std::string safeName(const std::string& s);

}  // namespace leash::experiments
