#pragma once
/// @file kind.h
/// Experiment kinds: what the sections of a spec mean and how one run executes. Each kind (e.g.
/// `aoa`) reads its typed Params from the resolved body, runs one (case, variant, seed) and returns
/// named metrics; the runner, results store and report are shared by all kinds.

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/experiments/params_io.h"
#include "leash/experiments/process.h"

namespace leash::experiments {

/// Thrown by ExperimentKind::record when the recording is written but an optional part of the output
/// (e.g. the scene picture) is not; `leash record` reports it and exits with code 1.
class IncompleteOutput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything one run needs.
struct RunRequest {
  std::string experiment;
  std::string case_name;
  std::string variant;
  std::int64_t seed = 0;
  YAML::Node body;          ///< resolved kind sections
  Origins origins;          ///< where each field came from (for errors and relative paths)
  std::string run_dir;      ///< where the run writes its logs (exists)
  /// Where warn() collects the run's warnings (the runner sets it; null: warnings go to the log only).
  std::vector<std::string>* warnings = nullptr;

  /// Records something the run skipped, could not score or had to assume, so that no result is
  /// silently partial: one line "warning: MESSAGE" on stderr (the run's log.txt in a worker) and an
  /// entry of run.json's and summary.json's `warnings`, which the report shows.
  void warn(const std::string& message) const;
};

/// The named metric values of one run (metrics that are undefined for the run are absent).
using MetricValues = std::map<std::string, double>;

/// One experiment kind. Implementations keep no state that changes a result (validate() may remember
/// which expensive checks passed); `run` executes in a worker process.
class ExperimentKind {
 public:
  virtual ~ExperimentKind() = default;
  /// The `kind:` spelling.
  virtual std::string name() const = 0;
  /// One line for `leash list`.
  virtual std::string description() const = 0;
  /// Parses and validates a resolved body; returns the typed params (all fields, defaults filled) as
  /// JSON. Throws InputError naming file:line / --set, the field, and what was expected.
  virtual nlohmann::json validate(const YAML::Node& body, const Origins& origins) const = 0;
  /// Executes one run and returns its metrics. Any exception marks the run failed.
  virtual MetricValues run(const RunRequest& request) const = 0;
  /// Writes what the run's sources produce in the recorded formats into `out_dir` (`leash record`).
  /// Throws IncompleteOutput if the recording is written but an optional extra is not. The default
  /// throws InputError ("kind X cannot record").
  virtual void record(const RunRequest& request, const std::string& out_dir) const;
  /// Every field of the kind's sections, for `leash list --fields KIND` and docs.
  virtual std::vector<FieldDoc> fields() const = 0;
};

/// The registered kinds, by name.
class KindRegistry {
 public:
  /// Every kind leash ships.
  static KindRegistry builtin();
  void add(std::unique_ptr<ExperimentKind> kind);
  /// The kind called `name`; throws InputError naming `location` and the known kinds if unknown.
  const ExperimentKind& get(const std::string& name, const std::string& location) const;
  std::vector<const ExperimentKind*> all() const;

 private:
  std::vector<std::shared_ptr<ExperimentKind>> kinds_;
};

/// Resolves `path` of field `dotted`: absolute paths as they are; relative ones against the current
/// directory if the value came from --set, else against the directory of the spec file (origins.file()).
std::string resolveSpecPath(const Origins& origins, const std::string& dotted, const std::string& path);

}  // namespace leash::experiments
