#pragma once
/// @file params_io.h
/// Reading Params structs from YAML, writing them to JSON, and listing their fields, all through the
/// structs' `visit` (leash/core/params.h): one field list, three uses.
///
/// Errors are InputError with the message `LOCATION: FIELD: what was expected`, where LOCATION is
/// `file:line` of the offending YAML node, or `--set` for a command-line override (then the message is
/// `--set FIELD: ...`), and FIELD is the dotted path from the spec's top level.

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "leash/core/component_choice.h"
#include "leash/core/error.h"
#include "leash/core/params.h"

namespace leash::experiments {

// The component registries (components.h, included at the end of this file) read, write and document
// ComponentChoice fields.
template <class I>
class ComponentRegistry;
template <class I>
ComponentRegistry<I>& registry();

/// Where each part of a resolved spec came from, so errors can point at the right file and line.
class Origins {
 public:
  /// `file` is the spec path used for nodes that carry a YAML mark.
  explicit Origins(std::string file = "") : file_(std::move(file)) {}
  /// Marks `dotted_path` (and everything below it) as coming from `label`, e.g. "--set" or
  /// "spec.yaml:40"; a later call for the same or a longer path takes precedence.
  void assign(const std::string& dotted_path, const std::string& label);
  /// Records the line of every node of `root` (the spec document as parsed from `file`), keyed by
  /// dotted path; cloned or overridden nodes lose their YAML marks, so locations come from here.
  /// Copies of this Origins share the index (resolving a case copies the labels only). The caller
  /// bounds `root` (every node is visited as often as aliases reach it).
  void indexLines(const YAML::Node& root);
  /// The location to report for `dotted_path`: the override label of the longest matching prefix if
  /// any, otherwise `file:line` of the longest prefix present in the parsed file, otherwise the file.
  std::string locate(const std::string& dotted_path) const;
  /// True if the longest matching override of `dotted_path` came from the command line.
  bool fromCommandLine(const std::string& dotted_path) const;
  /// The spec file path.
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, std::string> labels_;
  std::shared_ptr<const std::map<std::string, int>> lines_;
};

/// Formats an error at `location` for `field`: "loc: field: message", or "--set field: message".
std::string formatError(const std::string& location, const std::string& field, const std::string& message);

/// Levenshtein distance (for "did you mean" suggestions).
std::size_t editDistance(const std::string& a, const std::string& b);
/// The candidate closest to `word` if it is close enough to be a plausible typo, else "".
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

/// Visitor that reads a YAML map into a Params struct, checking types, unknown keys, required fields
/// and enum spellings. Bounds are checked afterwards by `validate()` (see readParams).
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string path, const Origins& origins,
             std::map<std::string, std::string>* locations);

  /// Reads key `name` into `value` if present (type-checked); absent keeps the default, or throws if
  /// `opts.required`.
  template <class T>
  void field(const char* name, T& value, const char* /*doc*/, params::FieldOpts opts = {}) {
    YAML::Node child;
    if (claim(name, opts, child)) read(child, join(name), value);
  }

  /// Reads key `name` as one of the enum's spellings (a typo gets a "did you mean").
  template <class E>
  void choice(const char* name, E& value, const params::Choices<E>& choices, const char* /*doc*/,
              params::FieldOpts opts = {}) {
    YAML::Node child;
    if (!claim(name, opts, child)) return;
    const std::string path = join(name);
    const std::string given = scalarText(child, path, "one of " + params::choiceList(choices));
    std::vector<std::string> spellings;
    for (const auto& [e, spelling] : choices) {
      if (given == spelling) {
        value = e;
        return;
      }
      spellings.push_back(spelling);
    }
    std::string msg = "expected one of " + params::choiceList(choices) + ", got '" + given + "'";
    const std::string near = closestMatch(given, spellings);
    if (!near.empty()) msg += "; did you mean " + near + "?";
    fail(path, child, msg);
  }

  /// Throws for any key of the map that no field claimed, suggesting the closest valid one.
  void finish() const;

 private:
  std::string join(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }
  /// Marks `name` as a known field and looks it up: true (with `child` set) if present; false if absent
  /// (throws if it is required).
  bool claim(const char* name, const params::FieldOpts& opts, YAML::Node& child);
  void record(const std::string& path, const YAML::Node& node);
  [[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& msg) const;
  std::string scalarText(const YAML::Node& node, const std::string& path, const std::string& expected) const;
  static std::string describeNode(const YAML::Node& node);

  void read(const YAML::Node& n, const std::string& path, bool& v);
  void read(const YAML::Node& n, const std::string& path, int& v);
  void read(const YAML::Node& n, const std::string& path, std::int64_t& v);
  void read(const YAML::Node& n, const std::string& path, double& v);
  void read(const YAML::Node& n, const std::string& path, std::string& v);
  template <class T>
  void read(const YAML::Node& n, const std::string& path, std::vector<T>& v) {
    if (!n.IsSequence()) fail(path, n, "expected a list, got " + describeNode(n));
    std::vector<T> out(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      record(p, n[i]);
      read(n[i], p, out[i]);
    }
    v = std::move(out);
  }
  template <class I>
  void read(const YAML::Node& n, const std::string& path, ComponentChoice<I>& v) {
    v = registry<I>().read(n, path, origins_, v.type);
  }
  template <class T, class = std::enable_if_t<params::IsParams<T>::value>>
  void read(const YAML::Node& n, const std::string& path, T& v) {
    if (!n.IsMap()) fail(path, n, "expected a map of fields, got " + describeNode(n));
    YamlReader sub(n, path, origins_, locations_);
    v.visit(sub);
    sub.finish();
  }

  YAML::Node node_;
  std::string path_;
  const Origins& origins_;
  std::map<std::string, std::string>* locations_;
  std::vector<std::string> names_;
};

/// Reads `node` (a map) into `p` under dotted prefix `path`, then runs `p.validate()`; a ParamError is
/// re-thrown as InputError at the location of the offending field. Throws InputError.
template <class P>
void readParams(const YAML::Node& node, const std::string& path, const Origins& origins, P& p) {
  std::map<std::string, std::string> locations;
  if (!node.IsDefined() || node.IsNull()) {
    // an absent section keeps all defaults; still check required fields by reading an empty map
    YAML::Node empty(YAML::NodeType::Map);
    YamlReader reader(empty, path, origins, &locations);
    p.visit(reader);
    reader.finish();
  } else {
    if (!node.IsMap())
      throw InputError(formatError(origins.locate(path), path, "expected a map of fields"));
    YamlReader reader(node, path, origins, &locations);
    p.visit(reader);
    reader.finish();
  }
  try {
    p.validate();
  } catch (const ParamError& e) {
    const ParamError full = e.prefixed(path);
    std::string key = full.field(), loc;
    while (true) {
      auto it = locations.find(key);
      if (it != locations.end()) {
        loc = it->second;
        break;
      }
      const auto cut = key.find_last_of(".[");
      if (cut == std::string::npos) break;
      key = key.substr(0, cut);
    }
    if (loc.empty()) loc = origins.locate(path);
    throw InputError(formatError(loc, full.field(), full.message()));
  }
}

/// Visitor writing a Params struct as a JSON object (enums as their spellings).
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& out) : out_(out) { out_ = nlohmann::json::object(); }
  template <class T>
  void field(const char* name, T& value, const char*, params::FieldOpts = {}) {
    out_[name] = toJson(value);
  }
  template <class E>
  void choice(const char* name, E& value, const params::Choices<E>& choices, const char*, params::FieldOpts = {}) {
    out_[name] = params::choiceName(choices, value);
  }

 private:
  template <class T>
  static nlohmann::json toJson(T& v) {
    if constexpr (IsComponentChoice<T>::value) {
      return registry<typename T::interface_type>().toJson(v);
    } else if constexpr (params::IsParams<T>::value) {
      nlohmann::json j;
      JsonWriter w(j);
      v.visit(w);
      return j;
    } else if constexpr (params::IsVector<T>::value) {
      nlohmann::json a = nlohmann::json::array();
      for (auto& e : v) a.push_back(toJson(e));
      return a;
    } else {
      return nlohmann::json(v);
    }
  }
  nlohmann::json& out_;
};

/// The Params struct `p` as JSON.
template <class P>
nlohmann::json toJson(const P& p) {
  nlohmann::json j;
  JsonWriter w(j);
  const_cast<P&>(p).visit(w);
  return j;
}

/// One documented field: dotted path, type in words, default, constraint, doc line.
struct FieldDoc {
  std::string path, type, default_value, constraint, doc;
};

/// Visitor listing every field (recursing into nested structs; list elements as `name[]`).
class DocWriter {
 public:
  DocWriter(std::vector<FieldDoc>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* name, T& value, const char* doc, params::FieldOpts opts = {}) {
    add(join(name), value, doc, opts);
  }
  template <class E>
  void choice(const char* name, E& value, const params::Choices<E>& choices, const char* doc,
              params::FieldOpts opts = {}) {
    out_.push_back({join(name), "one of " + params::choiceList(choices), params::choiceName(choices, value),
                    opts.required ? "required" : "", doc});
  }

 private:
  std::string join(const std::string& n) const { return prefix_.empty() ? n : prefix_ + "." + n; }
  template <class T>
  void add(const std::string& path, T& value, const char* doc, const params::FieldOpts& opts) {
    if constexpr (IsComponentChoice<T>::value) {
      for (auto& row : registry<typename T::interface_type>().fields(path, value.type, doc)) out_.push_back(std::move(row));
    } else if constexpr (params::IsParams<T>::value) {
      out_.push_back({path, "map", "", "", doc});
      DocWriter sub(out_, path);
      value.visit(sub);
    } else if constexpr (params::IsVector<T>::value) {
      using E = typename T::value_type;
      if constexpr (params::IsParams<E>::value) {
        out_.push_back({path, "list of maps", value.empty() ? "[]" : "(" + std::to_string(value.size()) + " items)",
                        "", doc});
        E proto{};
        DocWriter sub(out_, path + "[]");
        proto.visit(sub);
      } else {
        std::string def = "[";
        for (std::size_t i = 0; i < value.size(); ++i) def += (i ? ", " : "") + scalarText(value[i]);
        def += "]";
        out_.push_back({path, "list of " + typeName<E>(), def, constraint<E>(opts), doc});
      }
    } else {
      out_.push_back({path, typeName<T>(), scalarText(value), constraint<T>(opts), doc});
    }
  }
  template <class T>
  static std::string typeName() {
    if constexpr (std::is_same_v<T, bool>) return "boolean";
    else if constexpr (std::is_integral_v<T>) return "integer";
    else if constexpr (std::is_floating_point_v<T>) return "number";
    else return "string";
  }
  template <class T>
  static std::string constraint(const params::FieldOpts& o) {
    std::string c;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (std::isfinite(o.min) || std::isfinite(o.max)) c = o.describe(std::is_integral_v<T>);
    }
    if (o.required) c += std::string(c.empty() ? "" : ", ") + "required";
    return c;
  }
  template <class T>
  static std::string scalarText(const T& v) {
    if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
    else if constexpr (std::is_arithmetic_v<T>) return params::formatNumber(static_cast<double>(v));
    else return v.empty() ? "\"\"" : v;
  }
  std::vector<FieldDoc>& out_;
  std::string prefix_;
};

/// Every field of `P` (with its defaults) under `prefix`.
template <class P>
std::vector<FieldDoc> describeFields(const std::string& prefix) {
  std::vector<FieldDoc> out;
  P p{};
  DocWriter w(out, prefix);
  p.visit(w);
  return out;
}

}  // namespace leash::experiments

#include "leash/experiments/components.h"
