#pragma once
/// @file spec.h
/// Experiment specs: loading a YAML file, `--set` overrides, and the expansion into runs
/// (cases x variants x seeds).
///
/// A spec has framework keys and the sections of its experiment kind:
/// @code
/// experiment: aoa_paper            # required: name of the experiment (summary.json "experiment")
/// kind: aoa                        # required: which experiment kind runs it (`leash list`)
/// description: ...                 # free text, shown in the report
/// seeds: {start: 1, count: 20}     # seeds start, start+1, ... (override: --seeds N or START:COUNT)
/// variants:                        # algorithm choices, each a set of dotted overrides
///   paper: {description: ..., set: {estimator.front_end: tone}}
/// cases:                           # conditions, each a set of dotted overrides (+ which variants)
///   open_space: {description: ..., set: {scenario.walls: []}, variants: [paper]}
///   snr: {sweep: {path: scenario.noise.snr_db, values: [0, 10], name: "snr_{value}db"}}
/// scenario: ...                    # the kind's own sections (typed, validated)
/// @endcode
/// A run's body is the kind sections with, in order, the case's `set`, the variant's `set` and the
/// command line's `--set` applied. Missing `variants` means one variant "default"; missing `cases`
/// one case "default".

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/experiments/params_io.h"

namespace leash::experiments {

/// One dotted-path override, e.g. scenario.noise.snr_db = 10, with where it came from.
struct Override {
  std::string path;
  YAML::Node value;
  std::string origin;  ///< "file:line" or "--set"
};

/// Parses "a.b.c=value" (value as YAML: 10, tone, [1, 2], {x: 1}) into an Override; throws
/// InputError for a missing '=' or an empty path.
Override parseSetArgument(const std::string& text);

/// Applies `o` to `root` (creating intermediate maps; `name[i]` indexes an existing list).
/// Throws InputError if the path runs through a scalar or an index is out of range.
void applyOverride(YAML::Node& root, const Override& o);

/// A named variant: algorithm choices.
struct VariantDef {
  std::string name;
  std::string description;
  std::vector<Override> set;
};

/// A named case: a condition, and the variants it runs.
struct CaseDef {
  std::string name;
  std::string description;
  std::vector<Override> set;
  std::vector<std::string> variants;
};

/// First seed and number of seeds.
struct SeedRange {
  std::int64_t start = 1;
  int count = 1;
};

/// A loaded spec. `root` is the document with command-line overrides of framework keys applied.
struct Spec {
  std::string file;         ///< path as given
  std::string dir;          ///< directory of the file (relative spec paths resolve against it)
  std::string experiment;
  std::string kind;
  std::string description;
  SeedRange seeds;
  YAML::Node root;
  YAML::Node body;          ///< the kind's sections
  std::vector<VariantDef> variants;
  std::vector<CaseDef> cases;
  std::vector<Override> cli_sets;  ///< --set overrides of the kind's sections
  Origins origins;          ///< line index of the file + --set labels
};

/// Framework keys of a spec (everything else belongs to the kind).
const std::vector<std::string>& frameworkKeys();

/// Loads `file`, applying `sets` ("path=value") and an optional seeds override ("N" or "START:COUNT",
/// empty: none). Throws InputError for an unreadable file, a YAML syntax error (with line and column),
/// missing or malformed framework keys, unknown variants, and malformed overrides.
Spec loadSpec(const std::string& file, const std::vector<std::string>& sets, const std::string& seeds_override = "");

/// One (case, variant): the resolved body and where each part came from.
struct ResolvedCase {
  std::string case_name;
  std::string variant;
  YAML::Node body;
  Origins origins;
  nlohmann::json params;  ///< the dotted paths the case, the variant and --set set, with their values
};

/// Every (case, variant) of the spec, in spec order.
std::vector<ResolvedCase> resolveCases(const Spec& spec);

/// A YAML node as JSON (scalars typed as YAML 1.2 core schema would: int, float, bool, null, string).
nlohmann::json yamlToJson(const YAML::Node& node);

}  // namespace leash::experiments
