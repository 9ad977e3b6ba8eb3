#pragma once
/// @file components.h
/// The component registries: every implementation of an interface (AoA estimator, leader tracker,
/// follow set-point, local planner) is registered once under its `type:` name with its own Params type
/// and a factory; a spec chooses one with `ROLE: {type: NAME, NAME: {...}}` (core/component_choice.h).
///
/// What the registry enforces when it reads a choice (every error an InputError naming file:line or
/// --set, the dotted field and what was expected):
/// - an unknown type: "unknown tracker 'beacon_onl'; did you mean beacon_only? (known: ...)";
/// - a section for another registered type: "a section for tracker type X, but tracker.type is Y";
/// - any other key: "unknown field; did you mean ...?";
/// - inside the chosen section, the Params' own checks (unknown field, type, range, validate()).
///
/// Registering a component is one line, from anywhere that links leash_experiments (built-ins in
/// experiments/src/components.cc; a test or a user's library may add its own before the spec is read).
/// A namespace-scope initialiser may register: each registry is built on its first use, and add() reads
/// no other global, so the order of static initialisation does not matter. A user's repository links
/// such a file into its own `leash` with leash_add_executable (cmake/LeashExecutable.cmake,
/// examples/custom_planner/):
/// @code
///   registry<navigation::LocalPlanner>().add<MyPlannerParams>(
///       "my_planner", "what it does",
///       [](const MyPlannerParams& p, const ComponentContext& c) { return std::make_unique<MyPlanner>(p, c.suite); });
/// @endcode
/// A component that reads ground truth (implements TruthInput) must be named `oracle_*`: add() throws
/// std::invalid_argument otherwise, so truth cannot reach an algorithm under another name.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/core/component_choice.h"
#include "leash/core/error.h"
#include "leash/core/messages.h"
#include "leash/experiments/params_io.h"

namespace leash::experiments {

/// What a factory gets besides its Params.
struct ComponentContext {
  SensorSuite suite;       ///< the robot and sensors the component runs with (the AoA kind: only `aoa`)
  std::uint64_t seed = 0;  ///< the run's seed, for the component's named Rng streams
};

/// The implementations of interface I by name. Not thread-safe; registration happens before specs
/// are read.
template <class I>
class ComponentRegistry {
 public:
  /// `role` names the interface in messages ("estimator", "tracker", "follow set-point", "planner").
  explicit ComponentRegistry(std::string role) : role_(std::move(role)) {}

  /// Registers implementation `name` with Params type P and `factory(const P&, const ComponentContext&)`
  /// returning a std::unique_ptr to the implementation. Throws std::invalid_argument for an empty or
  /// taken name, and for a truth-reading product (TruthInput) whose name does not start with oracle_.
  template <class P, class Factory>
  void add(const std::string& name, const std::string& description, Factory factory);

  /// True if `name` is registered.
  bool has(const std::string& name) const { return entries_.count(name) > 0; }
  /// Registered names, sorted.
  std::vector<std::string> names() const;
  /// The description of `name`; throws std::invalid_argument if unknown.
  const std::string& description(const std::string& name) const { return entry(name).description; }
  /// True if `name`'s product reads ground truth.
  bool readsTruth(const std::string& name) const { return entry(name).reads_truth; }
  /// The interface's name in messages.
  const std::string& role() const { return role_; }

  /// Reads the choice at `node` (a map {type, TYPE: {...}}; absent or null: `default_type` with its
  /// defaults) for dotted field `path`. Throws InputError (see the file comment).
  ComponentChoice<I> read(const YAML::Node& node, const std::string& path, const Origins& origins,
                          const std::string& default_type) const;
  /// {"type": T, T: {params}} (defaults filled in).
  nlohmann::json toJson(const ComponentChoice<I>& choice) const;
  /// The documentation rows of a choice field at `path` defaulting to `default_type`: `path.type`,
  /// then for every registered type `path.TYPE` and its fields.
  std::vector<FieldDoc> fields(const std::string& path, const std::string& default_type, const std::string& doc) const;
  /// Builds the chosen implementation. Throws std::invalid_argument for an unknown type and whatever
  /// the factory throws (ParamError for a setup its params do not fit).
  std::unique_ptr<I> make(const ComponentChoice<I>& choice, const ComponentContext& context) const;

 private:
  struct Entry {
    std::string description;
    bool reads_truth = false;
    std::function<std::shared_ptr<const void>(const YAML::Node&, const std::string&, const Origins&)> read;
    std::function<nlohmann::json(const void*)> to_json;
    std::function<std::vector<FieldDoc>(const std::string&)> fields;
    std::function<std::unique_ptr<I>(const void*, const ComponentContext&)> make;
  };
  const Entry& entry(const std::string& name) const;

  std::string role_;
  std::map<std::string, Entry> entries_;
};

}  // namespace leash::experiments

namespace leash::aoa {
class Estimator;
}
namespace leash::tracking {
class LeaderTracker;
}
namespace leash::navigation {
class SetPoint;
class LocalPlanner;
}

namespace leash::experiments {

/// The registries, with the built-in components registered on first use (components.cc,
/// components_aoa.cc). Selected by the interface's pointer type; use registry<I>().
ComponentRegistry<aoa::Estimator>& registryOf(const aoa::Estimator*);
ComponentRegistry<tracking::LeaderTracker>& registryOf(const tracking::LeaderTracker*);
ComponentRegistry<navigation::SetPoint>& registryOf(const navigation::SetPoint*);
ComponentRegistry<navigation::LocalPlanner>& registryOf(const navigation::LocalPlanner*);

/// The registry of interface I (AoA estimators, leader trackers, follow set-points, local planners).
template <class I>
ComponentRegistry<I>& registry() {
  return registryOf(static_cast<const I*>(nullptr));
}

/// One registered component, for `leash list`.
struct ComponentListing {
  std::string role;         ///< "estimator", "tracker", "follow set-point", "planner"
  std::string spec_key;     ///< where a spec chooses it, e.g. "estimator.type", "pipeline.tracker.type"
  std::string name;         ///< its `type:` name
  std::string description;  ///< one line
  bool reads_truth = false; ///< an oracle_* component
};
/// Every registered component of every registry, by role then name.
std::vector<ComponentListing> listComponents();

// --- implementation ------------------------------------------------------------------------------

template <class I>
template <class P, class Factory>
void ComponentRegistry<I>::add(const std::string& name, const std::string& description, Factory factory) {
  using Made = typename std::invoke_result_t<Factory, const P&, const ComponentContext&>::element_type;
  static_assert(std::is_base_of_v<I, Made>, "the factory must return a std::unique_ptr to an implementation of I");
  if (name.empty()) throw std::invalid_argument(role_ + " registry: empty name");
  if (entries_.count(name)) throw std::invalid_argument(role_ + " registry: '" + name + "' is already registered");
  const bool truth = std::is_base_of_v<TruthInput, Made>;
  if (truth && name.rfind("oracle_", 0) != 0)
    throw std::invalid_argument(role_ + " registry: '" + name +
                                "' reads ground truth (TruthInput) and must be named oracle_*");
  Entry e;
  e.description = description;
  e.reads_truth = truth;
  e.read = [](const YAML::Node& node, const std::string& path, const Origins& origins) -> std::shared_ptr<const void> {
    auto p = std::make_shared<P>();
    readParams(node, path, origins, *p);
    return p;
  };
  e.to_json = [](const void* params) { return params ? experiments::toJson(*static_cast<const P*>(params)) : experiments::toJson(P{}); };
  e.fields = [](const std::string& prefix) { return describeFields<P>(prefix); };
  e.make = [factory](const void* params, const ComponentContext& context) -> std::unique_ptr<I> {
    if (params) return factory(*static_cast<const P*>(params), context);
    return factory(P{}, context);
  };
  entries_.emplace(name, std::move(e));
}

template <class I>
std::vector<std::string> ComponentRegistry<I>::names() const {
  std::vector<std::string> out;
  for (const auto& kv : entries_) out.push_back(kv.first);
  return out;
}

template <class I>
const typename ComponentRegistry<I>::Entry& ComponentRegistry<I>::entry(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument(role_ + " registry: unknown " + role_ + " '" + name + "'");
  return it->second;
}

/// Where the YAML under `node` (at dotted `path`) came from: the location of its first leaf, so that a
/// key set with --set is reported as --set and one from the file at its line.
inline std::string locateSubtree(const YAML::Node& node, const std::string& path, const Origins& origins) {
  if (node.IsMap() && node.size() > 0) {
    const auto first = node.begin();
    return locateSubtree(first->second, path + "." + first->first.Scalar(), origins);
  }
  return origins.locate(path);
}

template <class I>
ComponentChoice<I> ComponentRegistry<I>::read(const YAML::Node& node, const std::string& path, const Origins& origins,
                                              const std::string& default_type) const {
  ComponentChoice<I> choice(default_type);
  if (!node.IsDefined() || node.IsNull()) return choice;
  if (!node.IsMap())
    throw InputError(formatError(origins.locate(path), path, "expected a map {type: NAME, NAME: {...}} choosing a " + role_));
  const std::vector<std::string> known = names();
  std::string list;
  for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
  if (const YAML::Node type = node["type"]; type.IsDefined()) {
    if (!type.IsScalar() || type.Scalar().empty())
      throw InputError(formatError(origins.locate(path + ".type"), path + ".type", "expected the name of a " + role_ +
                                                                                     " (one of " + list + ")"));
    choice.type = type.Scalar();
  }
  if (!entries_.count(choice.type)) {
    std::string msg = "unknown " + role_ + " '" + choice.type + "'";
    const std::string near = closestMatch(choice.type, known);
    if (!near.empty()) msg += "; did you mean " + near + "?";
    throw InputError(formatError(origins.locate(path + ".type"), path + ".type", msg + " (known: " + list + ")"));
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (key == "type" || key == choice.type) continue;
    const std::string field = path + "." + key;
    const std::string where = locateSubtree(kv.second, field, origins);
    if (entries_.count(key))
      throw InputError(formatError(where, field,
                                   "a section for " + role_ + " type " + key + ", but " + path + ".type is " +
                                       choice.type + " (remove it, or set " + path + ".type: " + key + ")"));
    std::string msg = "unknown field";
    const std::string near = closestMatch(key, {"type", choice.type});
    msg += near.empty() ? "; a " + role_ + " choice has the keys type and " + choice.type
                        : "; did you mean " + path + "." + near + "?";
    throw InputError(formatError(where, field, msg));
  }
  choice.params = entry(choice.type).read(node[choice.type], path + "." + choice.type, origins);
  return choice;
}

template <class I>
nlohmann::json ComponentRegistry<I>::toJson(const ComponentChoice<I>& choice) const {
  nlohmann::json j;
  j["type"] = choice.type;
  j[choice.type] = entry(choice.type).to_json(choice.params.get());
  return j;
}

template <class I>
std::vector<FieldDoc> ComponentRegistry<I>::fields(const std::string& path, const std::string& default_type,
                                                   const std::string& doc) const {
  std::string list;
  for (const auto& kv : entries_) list += (list.empty() ? "" : "|") + kv.first;
  std::vector<FieldDoc> out{{path, "map", "", "", doc},
                            {path + ".type", "one of " + list, default_type, "", "which " + role_ + " (`leash list`)"}};
  for (const auto& [name, e] : entries_) {
    out.push_back({path + "." + name, "map", "", "", "parameters of " + role_ + " " + name + ": " + e.description});
    for (auto& row : e.fields(path + "." + name)) out.push_back(std::move(row));
  }
  return out;
}

template <class I>
std::unique_ptr<I> ComponentRegistry<I>::make(const ComponentChoice<I>& choice, const ComponentContext& context) const {
  return entry(choice.type).make(choice.params.get(), context);
}

}  // namespace leash::experiments
