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
/// gate:                            # regression-gate rules for `leash gate` (gate.h, docs/gate.md)
///   rules: [{metric: aoa_abs_error_median_deg, test: rank}]
/// scenario: ...                    # the kind's own sections (typed, validated)
/// @endcode
/// A run's body is the kind sections with, in order, the case's `set`, the variant's `set` and the
/// command line's `--set` applied. Missing `variants` means one variant "default"; missing `cases`
/// one case "default".

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/experiments/params_io.h"

namespace leash::experiments {

/// Limits of the spec layer. Input beyond them is bad input (InputError naming the limit), found in
/// time and memory bounded by the limits themselves, before anything is expanded.
/// Largest spec file (also a `scene_file`) [bytes].
inline constexpr std::size_t kMaxSpecBytes = 1 << 20;
/// Most YAML nodes of one document (a spec file or a --set value) counted with its aliases expanded,
/// i.e. as often as each node is reached ("billion laughs" documents stop here).
inline constexpr std::size_t kMaxSpecNodes = 500'000;
/// Most (case, variant) pairs of a spec, sweeps expanded.
inline constexpr std::size_t kMaxCasePairs = 100'000;
/// Most resolved nodes: (case, variant) pairs x nodes of the kind's sections and overrides of a case
/// (the work of resolving every case).
inline constexpr std::size_t kMaxResolvedNodes = 20'000'000;
/// Most runs of a spec: (case, variant) pairs x seeds (before --shard picks its part).
inline constexpr std::int64_t kMaxRuns = 1'000'000;

/// One dotted-path override, e.g. scenario.noise.snr_db = 10, with where it came from.
struct Override {
  std::string path;
  YAML::Node value;
  std::string origin;  ///< "file:line" or "--set"
};

/// Parses "a.b.c=value" (value as YAML: 10, tone, [1, 2], {x: 1}) into an Override; throws
/// InputError for a missing '=', a malformed path (see applyOverride) or a value that is not YAML or
/// has more than kMaxSpecNodes nodes.
Override parseSetArgument(const std::string& text);

/// Applies `o` to `root`. The path is field names joined by '.', each optionally followed by one list
/// index `[i]` (a non-negative integer) of an existing list: `scenario.walls[1].distance_m`.
/// Intermediate maps are created. Throws InputError (at `o.origin`) for a malformed path, a path that
/// runs through a scalar or a list, and an index out of range.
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

/// First seed and number of seeds: seeds start .. start + count - 1, all in [0, INT64_MAX].
struct SeedRange {
  std::int64_t start = 1;
  std::int64_t count = 1;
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
  std::vector<CaseDef> cases;     ///< sweeps expanded; names (and their folder names) are unique
  std::vector<Override> cli_sets;  ///< --set overrides of the kind's sections
  Origins origins;          ///< line index of the file + --set labels
  /// Number of (case, variant) pairs.
  std::size_t casePairs() const;
};

/// Framework keys of a spec (everything else belongs to the kind).
const std::vector<std::string>& frameworkKeys();

/// Loads `file`, applying `sets` ("path=value") and an optional seeds override ("N" or "START:COUNT",
/// empty: none). Throws InputError for an unreadable file, a folder, a file beyond kMaxSpecBytes, a
/// YAML syntax error (with line and column), a document beyond kMaxSpecNodes, missing or malformed
/// framework keys, a bad `gate:` section (parseGateRules), unknown variants, duplicate case names, more than kMaxCasePairs pairs or kMaxRuns
/// runs, and malformed overrides.
Spec loadSpec(const std::string& file, const std::vector<std::string>& sets, const std::string& seeds_override = "");

/// Keeps only the named variants and cases of `spec` (`leash run --variants a,b --cases c,d`; an empty
/// list keeps all), in the spec's order: a case keeps the selected variants it runs, and a case left
/// with none is dropped. The resolved document (`spec.root`, written as spec.resolved.json) loses the
/// unselected variants and the unselected cases that are not sweeps. Throws InputError for a name the
/// spec does not have (`--variants: unknown variant 'x' (the spec's variants: a, b); did you mean a?`)
/// and for a selection in which no case runs any selected variant.
void selectRuns(Spec& spec, const std::vector<std::string>& variants, const std::vector<std::string>& cases);

/// loadSpec on the text of a spec file; `file` names it in messages and resolves relative paths.
Spec parseSpec(const std::string& text, const std::string& file, const std::vector<std::string>& sets,
               const std::string& seeds_override = "");

/// One (case, variant): the resolved body and where each part came from.
struct ResolvedCase {
  std::string case_name;
  std::string variant;
  YAML::Node body;
  Origins origins;
  nlohmann::json params;  ///< the dotted paths the case, the variant and --set set, with their values
};

/// The (case, variant) of `spec.cases[case_index]` and variant `variant`: the kind's sections with the
/// case's, the variant's and the command line's overrides applied. Throws InputError for an override
/// that does not apply (see applyOverride), std::out_of_range for an index or variant not in the spec.
ResolvedCase resolveCase(const Spec& spec, std::size_t case_index, const std::string& variant);

/// Every (case, variant) of the spec, in spec order (resolveCase of each; memory grows with the
/// number of cases: large sweeps resolve one case at a time).
std::vector<ResolvedCase> resolveCases(const Spec& spec);

/// A YAML node as JSON (scalars typed as YAML 1.2 core schema would: int, float, bool, null, string).
nlohmann::json yamlToJson(const YAML::Node& node);

/// Number of nodes of `node` counted with aliases expanded, stopping once it exceeds `limit` (so the
/// work is bounded by `limit`): a result > `limit` means "more than `limit`".
std::size_t countExpandedNodes(const YAML::Node& node, std::size_t limit);

}  // namespace leash::experiments
