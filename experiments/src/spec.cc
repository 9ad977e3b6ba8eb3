#include "leash/experiments/spec.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <unordered_map>

#include "leash/core/error.h"
#include "leash/experiments/gate.h"
#include "leash/experiments/runner.h"

namespace leash::experiments {
namespace {

std::string lineOf(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

[[noreturn]] void failAt(const std::string& loc, const std::string& field, const std::string& msg) {
  throw InputError(formatError(loc, field, msg));
}

struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};

/// The segments of a dotted path: `name` or `name[i]`, joined by '.'. Throws InputError at `origin`.
std::vector<Segment> splitPath(const std::string& path, const std::string& origin) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    Segment seg;
    const auto br = part.find('[');
    seg.key = part.substr(0, br);
    if (seg.key.empty() || seg.key.find(']') != std::string::npos)
      failAt(origin, path,
             "expected field names joined by '.', each with at most one list index, e.g. scenario.walls[0].distance_m");
    if (br != std::string::npos) {
      const std::string inside = part.size() > br + 1 && part.back() == ']' ? part.substr(br + 1, part.size() - br - 2) : "";
      const bool digits = !inside.empty() && inside.size() <= 9 &&
                          std::all_of(inside.begin(), inside.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits)
        failAt(origin, path,
               "'" + part + "': a list index is a non-negative integer in brackets, e.g. " + seg.key + "[0]");
      seg.index = static_cast<std::size_t>(std::stoul(inside));
    }
    out.push_back(seg);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string scalarOr(const YAML::Node& n, const std::string& fallback) {
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : fallback;
}

std::vector<Override> readSetMap(const std::string& file, const YAML::Node& set, const std::string& where) {
  std::vector<Override> out;
  if (!set.IsDefined() || set.IsNull()) return out;
  if (!set.IsMap()) failAt(lineOf(file, set), where, "expected a map of dotted.path: value");
  for (const auto& kv : set) {
    Override o;
    o.path = kv.first.Scalar();
    o.value = kv.second;
    o.origin = lineOf(file, kv.first);
    splitPath(o.path, o.origin);
    out.push_back(o);
  }
  return out;
}

void checkKeys(const std::string& file, const YAML::Node& map, const std::string& where,
               const std::vector<std::string>& allowed) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string msg = "unknown field";
    const std::string near = closestMatch(key, allowed);
    const std::string prefix = where.empty() ? "" : where + ".";
    if (!near.empty()) msg += "; did you mean " + prefix + near + "?";
    else {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      msg += "; valid fields here: " + list;
    }
    failAt(lineOf(file, kv.first), prefix + key, msg);
  }
}

/// The name of sweep case `index` with `value`: `pattern` with {value} replaced by the value (a list
/// or map value by "v" and its index), or pattern + "_" + value without {value}.
std::string formatSweepName(const std::string& pattern, const YAML::Node& value, std::size_t index) {
  const std::string text = value.IsScalar() ? value.Scalar() : "v" + std::to_string(index);
  std::string out = pattern;
  const auto pos = out.find("{value}");
  if (pos == std::string::npos) return out + "_" + text;
  out.replace(pos, 7, text);
  return out;
}

/// Offset of the first byte of `s` that is not part of well-formed UTF-8 (no overlong forms,
/// surrogates or code points above U+10FFFF), or npos.
std::size_t firstInvalidUtf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
    if (b < 0x80) len = 1;
    else if (b >= 0xC2 && b <= 0xDF) len = 2;
    else if (b == 0xE0) len = 3, lo = 0xA0;
    else if (b == 0xED) len = 3, hi = 0x9F;
    else if (b >= 0xE1 && b <= 0xEF) len = 3;
    else if (b == 0xF0) len = 4, lo = 0x90;
    else if (b >= 0xF1 && b <= 0xF3) len = 4;
    else if (b == 0xF4) len = 4, hi = 0x8F;
    else return i;
    if (i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (c < lo || c > hi) : (c < 0x80 || c > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}

/// A decimal integer without sign, spaces or overflow.
bool parseInt64(const std::string& s, std::int64_t& out) {
  if (s.empty() || s.size() > 19 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || end != s.c_str() + s.size()) return false;
  out = v;
  return true;
}

constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

/// The file's text, at most kMaxSpecBytes. Throws InputError for a missing or unreadable file, a
/// folder, and a larger file (read no further than the limit, so /dev/zero is refused too).
std::string readSpecFile(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file + ": is a directory, not a spec file (YAML)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot read the spec file");
  std::string text(kMaxSpecBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(file + ": cannot read the spec file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSpecBytes)
    throw InputError(file + ": larger than " + std::to_string(kMaxSpecBytes) + " bytes, the limit for a spec file");
  return text;
}

/// Throws InputError at `where` if `node` has more than kMaxSpecNodes nodes with aliases expanded.
void checkNodeCount(const YAML::Node& node, const std::string& where) {
  if (countExpandedNodes(node, kMaxSpecNodes) > kMaxSpecNodes)
    throw InputError(where + ": more than " + std::to_string(kMaxSpecNodes) +
                     " YAML nodes with its aliases expanded, the limit for a spec");
}

std::string pairsText(std::size_t pairs) { return std::to_string(pairs) + " (case, variant) pairs"; }

/// Where a case or variant is defined: `loc` is "file:line", `field` its dotted path in the spec.
struct NameOrigin {
  std::string loc, field;
};

/// The folder names of cases (variants) must differ: the runs of two cases would share a folder.
template <class Named>
void checkUniqueNames(const std::vector<Named>& items, const std::vector<NameOrigin>& origins, const char* what) {
  std::unordered_map<std::string, std::size_t> seen;
  seen.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string folder = safeName(items[i].name);
    const auto [it, inserted] = seen.emplace(folder, i);
    if (inserted) continue;
    const std::string& first = items[it->second].name;
    const NameOrigin& o = origins[it->second];
    const auto colon = o.loc.rfind(':');
    const bool has_line = colon != std::string::npos && colon + 1 < o.loc.size() &&
                          std::isdigit(static_cast<unsigned char>(o.loc[colon + 1]));
    const std::string by = o.field + (has_line ? " (line " + o.loc.substr(colon + 1) + ")" : "");
    const std::string msg =
        first == items[i].name
            ? std::string(what) + " name '" + first + "' is already used by " + by + "; " + what +
                  " names must be distinct"
            : std::string(what) + " name '" + items[i].name + "' gives the results folder name '" + folder +
                  "', as '" + first + "' of " + by + " does; " + what +
                  " names must differ after characters outside [A-Za-z0-9._-] become '_'";
    failAt(origins[i].loc, origins[i].field, msg);
  }
}

/// The resolved-node message: `pairs` pairs of about `per_pair` nodes each exceed kMaxResolvedNodes.
std::string resolvedNodesText(std::size_t pairs, std::size_t per_pair) {
  return "resolving every case takes more than " + std::to_string(kMaxResolvedNodes) + " YAML nodes (" +
         pairsText(pairs) + " x about " + std::to_string(per_pair) +
         " nodes of the kind's sections and overrides each), the limit for a spec";
}

}  // namespace

const std::vector<std::string>& frameworkKeys() {
  static const std::vector<std::string> keys{"experiment", "kind", "description", "seeds", "variants", "cases", "gate"};
  return keys;
}

namespace {

/// Checks that every name of `wanted` is one of `known` (`option` and `what` name them in the message).
void checkSelected(const std::vector<std::string>& wanted, const std::vector<std::string>& known,
                   const std::string& option, const std::string& what) {
  for (const std::string& name : wanted) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    std::string msg = option + ": unknown " + what + " '" + name + "' (the spec's " + what + "s: " + list + ")";
    const std::string near = closestMatch(name, known);
    if (!near.empty()) msg += "; did you mean " + near + "?";
    throw InputError(msg);
  }
}

bool keeps(const std::vector<std::string>& wanted, const std::string& name) {
  return wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end();
}

}  // namespace

void selectRuns(Spec& spec, const std::vector<std::string>& variants, const std::vector<std::string>& cases) {
  std::vector<std::string> variant_names, case_names;
  for (const auto& v : spec.variants) variant_names.push_back(v.name);
  for (const auto& c : spec.cases) case_names.push_back(c.name);
  checkSelected(variants, variant_names, "--variants", "variant");
  checkSelected(cases, case_names, "--cases", "case");
  std::vector<VariantDef> kept_variants;
  for (const auto& v : spec.variants)
    if (keeps(variants, v.name)) kept_variants.push_back(v);
  std::vector<CaseDef> kept_cases;
  for (CaseDef c : spec.cases) {
    if (!keeps(cases, c.name)) continue;
    std::vector<std::string> runs;
    for (const std::string& v : c.variants)
      if (keeps(variants, v)) runs.push_back(v);
    c.variants = std::move(runs);
    if (!c.variants.empty()) kept_cases.push_back(std::move(c));
  }
  if (kept_cases.empty()) throw InputError("--variants / --cases: no selected case runs a selected variant");
  spec.variants = std::move(kept_variants);
  spec.cases = std::move(kept_cases);
  // The resolved document says what ran: unselected variants go, and so do unselected cases that
  // are not sweeps (a sweep's entry stands for all its cases).
  if (YAML::Node vars = spec.root["variants"]; vars.IsMap() && !variants.empty())
    for (const std::string& name : variant_names)
      if (!keeps(variants, name)) vars.remove(name);
  if (YAML::Node defs = spec.root["cases"]; defs.IsMap() && !cases.empty()) {
    std::vector<std::string> drop;
    for (const auto& kv : defs)
      if (!kv.second["sweep"].IsDefined() && !keeps(cases, kv.first.Scalar())) drop.push_back(kv.first.Scalar());
    for (const std::string& name : drop) defs.remove(name);
  }
}

std::size_t Spec::casePairs() const {
  std::size_t n = 0;
  for (const auto& c : cases) n += c.variants.size();
  return n;
}

std::size_t countExpandedNodes(const YAML::Node& node, std::size_t limit) {
  std::size_t count = 0;
  std::vector<YAML::Node> stack{node};
  while (!stack.empty()) {
    const YAML::Node n = stack.back();
    stack.pop_back();
    if (++count > limit) return count;
    if (n.IsSequence()) {
      for (const auto& e : n) stack.push_back(e);
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        ++count;  // the key
        stack.push_back(kv.second);
      }
    }
  }
  return count;
}

Override parseSetArgument(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--set " + text + ": expected dotted.path=value (e.g. --set scenario.noise.snr_db=10)");
  Override o;
  o.path = text.substr(0, eq);
  if (o.path.empty()) throw InputError("--set " + text + ": empty field path before '='");
  o.origin = "--set";
  if (firstInvalidUtf8(text) != std::string::npos)
    throw InputError("--set " + o.path + ": not valid UTF-8; a --set argument is UTF-8 text");
  splitPath(o.path, o.origin);
  const std::string value = text.substr(eq + 1);
  try {
    o.value = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + o.path + ": value '" + value + "' is not valid YAML: " + e.msg);
  }
  if (!o.value.IsDefined()) o.value = YAML::Node(YAML::NodeType::Null);
  checkNodeCount(o.value, "--set " + o.path);
  return o;
}

void applyOverride(YAML::Node& root, const Override& o) {
  const auto segments = splitPath(o.path, o.origin);
  // yaml-cpp nodes are handles; walk with a vector of handles to keep each level alive.
  std::vector<YAML::Node> chain{root};
  std::string walked;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    YAML::Node cur = chain.back();
    const std::string parent = walked;
    walked += (walked.empty() ? "" : ".") + seg.key;
    if (!(cur.IsMap() || cur.IsNull() || !cur.IsDefined()))
      failAt(o.origin, o.path, "cannot set a field inside '" + parent + "', which is not a map");
    const bool last = i + 1 == segments.size();
    if (!seg.index) {
      if (last) {
        cur[seg.key] = YAML::Clone(o.value);
        return;
      }
      YAML::Node next = cur[seg.key];
      if (!next.IsDefined() || next.IsNull()) {
        cur[seg.key] = YAML::Node(YAML::NodeType::Map);
        next = cur[seg.key];
      }
      chain.push_back(next);
    } else {
      YAML::Node list = cur[seg.key];
      if (!list.IsSequence() || *seg.index >= list.size())
        failAt(o.origin, o.path,
               "'" + walked + "' has no element " + std::to_string(*seg.index) +
                   (list.IsSequence() ? " (it has " + std::to_string(list.size()) + ")" : " (it is not a list)"));
      walked += "[" + std::to_string(*seg.index) + "]";
      if (last) {
        list[*seg.index] = YAML::Clone(o.value);
        return;
      }
      chain.push_back(list[*seg.index]);
    }
  }
}

nlohmann::json yamlToJson(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return nullptr;
  if (node.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : node) a.push_back(yamlToJson(e));
    return a;
  }
  if (node.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : node) o[kv.first.Scalar()] = yamlToJson(kv.second);
    return o;
  }
  const std::string& s = node.Scalar();
  if (node.Tag() == "!") return s;  // quoted: a string
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (s == "null" || s == "~") return nullptr;
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (!s.empty() && end == s.c_str() + s.size() && errno != ERANGE) return i;
  const double d = std::strtod(s.c_str(), &end);
  if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(d)) return d;
  return s;
}

Spec loadSpec(const std::string& file, const std::vector<std::string>& sets, const std::string& seeds_override) {
  return parseSpec(readSpecFile(file), file, sets, seeds_override);
}

Spec parseSpec(const std::string& text, const std::string& file, const std::vector<std::string>& sets,
               const std::string& seeds_override) {
  Spec spec;
  spec.file = file;
  const auto slash = file.find_last_of('/');
  spec.dir = slash == std::string::npos ? "." : file.substr(0, slash);
  if (text.size() > kMaxSpecBytes)
    throw InputError(file + ": larger than " + std::to_string(kMaxSpecBytes) + " bytes, the limit for a spec file");
  if (const std::size_t bad = firstInvalidUtf8(text); bad != std::string::npos) {
    const std::size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const std::size_t column = bad - (line_start == std::string::npos || bad == 0 ? 0 : line_start + 1) + 1;
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw InputError(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": not valid UTF-8 (byte " +
                     byte + "); a spec is UTF-8 text");
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": YAML error: " + e.msg);
  }
  if (!doc.IsMap()) throw InputError(file + ": expected a YAML map at the top level (experiment:, kind:, ...)");
  checkNodeCount(doc, file);
  spec.origins = Origins(file);
  spec.origins.indexLines(doc);

  // --set: framework keys apply to the document now; the kind's sections after case and variant.
  for (const auto& set_text : sets) {
    Override o = parseSetArgument(set_text);
    const std::string top = o.path.substr(0, o.path.find_first_of(".["));
    const auto& fw = frameworkKeys();
    if (std::find(fw.begin(), fw.end(), top) != fw.end()) {
      if (top == "variants" || top == "cases")
        throw InputError("--set " + o.path + ": variants and cases cannot be overridden from the command line");
      applyOverride(doc, o);
      spec.origins.assign(o.path, "--set");
    } else {
      spec.cli_sets.push_back(o);
    }
  }
  spec.root = doc;

  auto requireString = [&](const char* key) {
    const YAML::Node n = doc[key];
    if (!n.IsDefined()) throw InputError(file + ": " + key + ": required field missing");
    if (!n.IsScalar() || n.Scalar().empty())
      throw InputError(formatError(spec.origins.locate(key), key, "expected a non-empty string"));
    return n.Scalar();
  };
  spec.experiment = requireString("experiment");
  spec.kind = requireString("kind");
  spec.description = scalarOr(doc["description"], "");
  // The regression gate's rules (gate.h) are checked here so that `leash validate` and `leash run` name
  // a bad rule before the sweep; `leash gate` reads them from summary.json's copy of the spec.
  if (const YAML::Node gate = doc["gate"]; gate.IsDefined())
    parseGateRules(gate, [&](const std::string& p) { return spec.origins.locate(p); }, metrics::defaultRegistry());

  if (const YAML::Node seeds = doc["seeds"]; seeds.IsDefined()) {
    if (!seeds.IsMap()) failAt(spec.origins.locate("seeds"), "seeds", "expected a map {start: 1, count: 20}");
    checkKeys(file, seeds, "seeds", {"start", "count"});
    auto readInt = [&](const char* key, std::int64_t lo, std::int64_t hi) -> std::int64_t {
      const YAML::Node n = seeds[key];
      const std::string path = std::string("seeds.") + key;
      if (!n.IsDefined()) failAt(spec.origins.locate("seeds"), path, "required field missing");
      const std::string s = n.IsScalar() ? n.Scalar() : "";
      std::int64_t v = 0;
      const bool negative = !s.empty() && s[0] == '-';
      if (!parseInt64(negative ? s.substr(1) : s, v)) {
        const bool integral = !s.empty() && std::all_of(s.begin() + (negative ? 1 : 0), s.end(),
                                                        [](char c) { return c >= '0' && c <= '9'; });
        failAt(spec.origins.locate(path), path,
               integral ? "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + s
                        : "expected an integer, got '" + s + "'");
      }
      if (negative) v = -v;
      if (v < lo || v > hi)
        failAt(spec.origins.locate(path), path,
               hi == kMaxSeed ? "expected an integer >= " + std::to_string(lo) + ", got " + s
                              : "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                    "], got " + s);
      return v;
    };
    spec.seeds.start = readInt("start", 0, kMaxSeed);
    spec.seeds.count = readInt("count", 1, kMaxRuns);
    if (spec.seeds.count - 1 > kMaxSeed - spec.seeds.start)
      failAt(spec.origins.locate("seeds"), "seeds",
             "the last seed, start + count - 1, must be <= " + std::to_string(kMaxSeed));
  }
  if (!seeds_override.empty()) {
    const std::string usage = "--seeds " + seeds_override + ": expected N or START:COUNT (integers, COUNT >= 1)";
    const auto colon = seeds_override.find(':');
    std::int64_t start = spec.seeds.start, count = 0;
    if (colon == std::string::npos) {
      if (!parseInt64(seeds_override, count)) throw InputError(usage);
    } else if (!parseInt64(seeds_override.substr(0, colon), start) ||
               !parseInt64(seeds_override.substr(colon + 1), count)) {
      throw InputError(usage);
    }
    if (count < 1) throw InputError(usage);
    if (count > kMaxRuns)
      throw InputError("--seeds " + seeds_override + ": at most " + std::to_string(kMaxRuns) + " seeds, got " +
                       std::to_string(count));
    if (count - 1 > kMaxSeed - start)
      throw InputError("--seeds " + seeds_override + ": the last seed, START + COUNT - 1, must be <= " +
                       std::to_string(kMaxSeed));
    spec.seeds.start = start;
    spec.seeds.count = count;
  }

  // Variants.
  std::vector<NameOrigin> variant_origins;
  if (const YAML::Node vars = doc["variants"]; vars.IsDefined()) {
    if (!vars.IsMap() || vars.size() == 0)
      failAt(spec.origins.locate("variants"), "variants", "expected a map of variant name -> {description, set}");
    for (const auto& kv : vars) {
      VariantDef v;
      v.name = kv.first.Scalar();
      const std::string where = "variants." + v.name;
      if (!kv.second.IsMap()) failAt(lineOf(file, kv.first), where, "expected a map {description, set}");
      checkKeys(file, kv.second, where, {"description", "set"});
      v.description = scalarOr(kv.second["description"], "");
      v.set = readSetMap(file, kv.second["set"], where + ".set");
      spec.variants.push_back(v);
      variant_origins.push_back({lineOf(file, kv.first), where});
    }
  } else {
    spec.variants.push_back({"default", "the spec as written", {}});
    variant_origins.push_back({file, "variants"});
  }
  checkUniqueNames(spec.variants, variant_origins, "variant");
  std::vector<std::string> variant_names;
  for (const auto& v : spec.variants) variant_names.push_back(v.name);

  // Cases (a `sweep` entry expands into one case per value).
  std::vector<NameOrigin> case_origins;
  std::size_t pairs = 0;
  auto addPairs = [&](std::size_t n, const std::string& loc, const std::string& where) {
    if (n > kMaxCasePairs - pairs)
      failAt(loc, where,
             "more than " + pairsText(kMaxCasePairs) + ", the limit for a spec (split the sweep into several specs)");
    pairs += n;
  };
  if (const YAML::Node cases = doc["cases"]; cases.IsDefined()) {
    if (!cases.IsMap() || cases.size() == 0)
      failAt(spec.origins.locate("cases"), "cases", "expected a map of case name -> {description, set, variants}");
    for (const auto& kv : cases) {
      const std::string name = kv.first.Scalar();
      const std::string where = "cases." + name;
      if (!kv.second.IsMap()) failAt(lineOf(file, kv.first), where, "expected a map {description, set, variants}");
      checkKeys(file, kv.second, where, {"description", "set", "variants", "sweep"});
      CaseDef base;
      base.name = name;
      base.description = scalarOr(kv.second["description"], "");
      base.set = readSetMap(file, kv.second["set"], where + ".set");
      if (const YAML::Node vs = kv.second["variants"]; vs.IsDefined()) {
        if (!vs.IsSequence()) failAt(lineOf(file, vs), where + ".variants", "expected a list of variant names");
        for (const auto& v : vs) {
          const std::string vn = v.Scalar();
          if (std::find(variant_names.begin(), variant_names.end(), vn) == variant_names.end()) {
            std::string msg = "unknown variant '" + vn + "'";
            const std::string near = closestMatch(vn, variant_names);
            msg += near.empty() ? "" : "; did you mean " + near + "?";
            failAt(lineOf(file, v), where + ".variants", msg);
          }
          if (std::find(base.variants.begin(), base.variants.end(), vn) != base.variants.end())
            failAt(lineOf(file, v), where + ".variants", "variant '" + vn + "' is listed twice");
          base.variants.push_back(vn);
        }
      } else {
        base.variants = variant_names;
      }
      if (const YAML::Node sw = kv.second["sweep"]; sw.IsDefined()) {
        if (!sw.IsMap()) failAt(lineOf(file, sw), where + ".sweep", "expected a map {path, values, name}");
        checkKeys(file, sw, where + ".sweep", {"path", "values", "name"});
        const YAML::Node path = sw["path"], values = sw["values"];
        if (!path.IsDefined() || !path.IsScalar())
          failAt(lineOf(file, sw), where + ".sweep.path", "required field missing (the dotted path to sweep)");
        splitPath(path.Scalar(), lineOf(file, path));
        if (!values.IsDefined() || !values.IsSequence() || values.size() == 0)
          failAt(lineOf(file, sw), where + ".sweep.values", "expected a non-empty list of values");
        addPairs(values.size() * base.variants.size(), lineOf(file, values), where + ".sweep.values");
        const std::string pattern = scalarOr(sw["name"], name + "_{value}");
        std::size_t index = 0;
        for (const auto& value : values) {
          CaseDef c = base;
          c.name = formatSweepName(pattern, value, index);
          c.set.push_back({path.Scalar(), value, lineOf(file, value)});
          spec.cases.push_back(std::move(c));
          case_origins.push_back({lineOf(file, value), where + ".sweep.values[" + std::to_string(index) + "]"});
          ++index;
        }
      } else {
        addPairs(base.variants.size(), lineOf(file, kv.first), where);
        spec.cases.push_back(base);
        case_origins.push_back({lineOf(file, kv.first), where});
      }
    }
  } else {
    spec.cases.push_back({"default", "", {}, variant_names});
    case_origins.push_back({file, "cases"});
  }
  checkUniqueNames(spec.cases, case_origins, "case");

  if (static_cast<std::int64_t>(pairs) > kMaxRuns / spec.seeds.count)
    throw InputError(file + ": " + pairsText(pairs) + " x " + std::to_string(spec.seeds.count) +
                     " seeds is more than " + std::to_string(kMaxRuns) + " runs, the limit for a spec");

  // The kind's sections.
  spec.body = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : doc) {
    const std::string key = kv.first.Scalar();
    const auto& fw = frameworkKeys();
    if (std::find(fw.begin(), fw.end(), key) == fw.end()) spec.body[key] = kv.second;
  }
  std::size_t shared_nodes = countExpandedNodes(spec.body, kMaxSpecNodes);
  for (const auto& o : spec.cli_sets) shared_nodes += countExpandedNodes(o.value, kMaxSpecNodes);
  std::size_t variant_nodes = 0;
  for (const auto& v : spec.variants) {
    std::size_t n = 0;
    for (const auto& o : v.set) n += countExpandedNodes(o.value, kMaxSpecNodes);
    variant_nodes = std::max(variant_nodes, n);
  }
  std::size_t resolved = 0;
  for (const auto& c : spec.cases) {
    std::size_t per_pair = shared_nodes + variant_nodes;
    for (const auto& o : c.set) per_pair += countExpandedNodes(o.value, kMaxSpecNodes);
    resolved += per_pair * c.variants.size();
    if (resolved > kMaxResolvedNodes) throw InputError(file + ": " + resolvedNodesText(pairs, per_pair));
  }
  return spec;
}

ResolvedCase resolveCase(const Spec& spec, std::size_t case_index, const std::string& variant) {
  const CaseDef& c = spec.cases.at(case_index);
  const auto v = std::find_if(spec.variants.begin(), spec.variants.end(),
                              [&](const VariantDef& d) { return d.name == variant; });
  if (v == spec.variants.end()) throw std::out_of_range("resolveCase: no variant '" + variant + "'");
  ResolvedCase r;
  r.case_name = c.name;
  r.variant = variant;
  r.body = YAML::Clone(spec.body);
  r.origins = spec.origins;
  r.params = nlohmann::json::object();
  for (const auto* list : {&c.set, &v->set, &spec.cli_sets}) {
    for (const auto& o : *list) {
      applyOverride(r.body, o);
      r.origins.assign(o.path, o.origin);
      r.params[o.path] = yamlToJson(o.value);
    }
  }
  return r;
}

std::vector<ResolvedCase> resolveCases(const Spec& spec) {
  std::vector<ResolvedCase> out;
  for (std::size_t i = 0; i < spec.cases.size(); ++i)
    for (const auto& vname : spec.cases[i].variants) out.push_back(resolveCase(spec, i, vname));
  return out;
}

}  // namespace leash::experiments
