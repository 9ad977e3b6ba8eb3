#include "leash/experiments/spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "leash/core/error.h"

namespace leash::experiments {
namespace {

std::string lineOf(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

struct Segment {
  std::string key;
  int index = -1;
};

std::vector<Segment> splitPath(const std::string& path) {
  std::vector<Segment> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    Segment seg;
    const auto br = part.find('[');
    if (br != std::string::npos && part.back() == ']') {
      seg.key = part.substr(0, br);
      seg.index = std::stoi(part.substr(br + 1, part.size() - br - 2));
    } else {
      seg.key = part;
    }
    out.push_back(seg);
  }
  return out;
}

std::string scalarOr(const YAML::Node& n, const std::string& fallback) {
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : fallback;
}

[[noreturn]] void failAt(const std::string& loc, const std::string& field, const std::string& msg) {
  throw InputError(formatError(loc, field, msg));
}

std::vector<Override> readSetMap(const std::string& file, const YAML::Node& set, const std::string& where) {
  std::vector<Override> out;
  if (!set.IsDefined() || set.IsNull()) return out;
  if (!set.IsMap()) failAt(lineOf(file, set), where, "expected a map of dotted.path: value");
  for (const auto& kv : set) {
    Override o;
    o.path = kv.first.Scalar();
    o.value = YAML::Clone(kv.second);
    o.origin = lineOf(file, kv.first);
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

std::string formatSweepName(const std::string& pattern, const YAML::Node& value) {
  std::string text = value.IsScalar() ? value.Scalar() : "v";
  std::string out = pattern;
  const auto pos = out.find("{value}");
  if (pos == std::string::npos) return out + "_" + text;
  out.replace(pos, 7, text);
  return out;
}

}  // namespace

const std::vector<std::string>& frameworkKeys() {
  static const std::vector<std::string> keys{"experiment", "kind", "description", "seeds", "variants", "cases"};
  return keys;
}

Override parseSetArgument(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--set " + text + ": expected dotted.path=value (e.g. --set scenario.noise.snr_db=10)");
  Override o;
  o.path = text.substr(0, eq);
  if (o.path.empty()) throw InputError("--set " + text + ": empty field path before '='");
  const std::string value = text.substr(eq + 1);
  try {
    o.value = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + o.path + ": value '" + value + "' is not valid YAML: " + e.msg);
  }
  if (!o.value.IsDefined()) o.value = YAML::Node(YAML::NodeType::Null);
  o.origin = "--set";
  return o;
}

void applyOverride(YAML::Node& root, const Override& o) {
  const auto segments = splitPath(o.path);
  // yaml-cpp nodes are handles; walk with a vector of handles to keep each level alive.
  std::vector<YAML::Node> chain{root};
  std::string walked;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    YAML::Node cur = chain.back();
    walked += (walked.empty() ? "" : ".") + seg.key;
    if (!(cur.IsMap() || cur.IsNull() || !cur.IsDefined()))
      failAt(o.origin, o.path, "cannot set a field inside '" + walked.substr(0, walked.rfind('.')) + "', which is not a map");
    const bool last = i + 1 == segments.size();
    if (seg.index < 0) {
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
      if (!list.IsSequence() || seg.index >= static_cast<int>(list.size()))
        failAt(o.origin, o.path, "'" + walked + "' has no element " + std::to_string(seg.index));
      walked += "[" + std::to_string(seg.index) + "]";
      if (last) {
        list[seg.index] = YAML::Clone(o.value);
        return;
      }
      chain.push_back(list[seg.index]);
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
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (!s.empty() && end == s.c_str() + s.size()) return i;
  const double d = std::strtod(s.c_str(), &end);
  if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(d)) return d;
  return s;
}

Spec loadSpec(const std::string& file, const std::vector<std::string>& sets, const std::string& seeds_override) {
  Spec spec;
  spec.file = file;
  const auto slash = file.find_last_of('/');
  spec.dir = slash == std::string::npos ? "." : file.substr(0, slash);
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot read the spec file");
  std::stringstream buf;
  buf << in.rdbuf();
  YAML::Node doc;
  try {
    doc = YAML::Load(buf.str());
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!doc.IsMap()) throw InputError(file + ": expected a YAML map at the top level (experiment:, kind:, ...)");
  spec.origins = Origins(file);
  spec.origins.indexLines(doc);

  // --set: framework keys apply to the document now; the kind's sections after case and variant.
  for (const auto& text : sets) {
    Override o = parseSetArgument(text);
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

  if (const YAML::Node seeds = doc["seeds"]; seeds.IsDefined()) {
    if (!seeds.IsMap()) failAt(spec.origins.locate("seeds"), "seeds", "expected a map {start: 1, count: 20}");
    checkKeys(file, seeds, "seeds", {"start", "count"});
    auto readInt = [&](const char* key, std::int64_t lo) -> std::int64_t {
      const YAML::Node n = seeds[key];
      const std::string path = std::string("seeds.") + key;
      if (!n.IsDefined()) failAt(spec.origins.locate("seeds"), path, "required field missing");
      char* end = nullptr;
      const std::string s = n.IsScalar() ? n.Scalar() : "";
      const long long v = std::strtoll(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size()) failAt(spec.origins.locate(path), path, "expected an integer, got '" + s + "'");
      if (v < lo) failAt(spec.origins.locate(path), path, "expected an integer >= " + std::to_string(lo) + ", got " + s);
      return v;
    };
    spec.seeds.start = readInt("start", 0);
    spec.seeds.count = static_cast<int>(readInt("count", 1));
  }
  if (!seeds_override.empty()) {
    const auto colon = seeds_override.find(':');
    try {
      std::size_t used = 0;
      if (colon == std::string::npos) {
        spec.seeds.count = std::stoi(seeds_override, &used);
        if (used != seeds_override.size()) throw std::invalid_argument("trailing");
      } else {
        spec.seeds.start = std::stoll(seeds_override.substr(0, colon), &used);
        if (used != colon) throw std::invalid_argument("trailing");
        const std::string count = seeds_override.substr(colon + 1);
        spec.seeds.count = std::stoi(count, &used);
        if (used != count.size()) throw std::invalid_argument("trailing");
      }
    } catch (const std::exception&) {
      throw InputError("--seeds " + seeds_override + ": expected N or START:COUNT (integers, COUNT >= 1)");
    }
    if (spec.seeds.count < 1 || spec.seeds.start < 0)
      throw InputError("--seeds " + seeds_override + ": expected N or START:COUNT (integers, COUNT >= 1)");
  }

  // Variants.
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
    }
  } else {
    spec.variants.push_back({"default", "the spec as written", {}});
  }
  std::vector<std::string> variant_names;
  for (const auto& v : spec.variants) variant_names.push_back(v.name);

  // Cases (a `sweep` entry expands into one case per value).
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
        if (!values.IsDefined() || !values.IsSequence() || values.size() == 0)
          failAt(lineOf(file, sw), where + ".sweep.values", "expected a non-empty list of values");
        const std::string pattern = scalarOr(sw["name"], name + "_{value}");
        for (const auto& value : values) {
          CaseDef c = base;
          c.name = formatSweepName(pattern, value);
          c.set.push_back({path.Scalar(), YAML::Clone(value), lineOf(file, value)});
          spec.cases.push_back(c);
        }
      } else {
        spec.cases.push_back(base);
      }
    }
  } else {
    spec.cases.push_back({"default", "", {}, variant_names});
  }

  // The kind's sections.
  spec.body = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : doc) {
    const std::string key = kv.first.Scalar();
    const auto& fw = frameworkKeys();
    if (std::find(fw.begin(), fw.end(), key) == fw.end()) spec.body[key] = YAML::Clone(kv.second);
  }
  return spec;
}

std::vector<ResolvedCase> resolveCases(const Spec& spec) {
  std::vector<ResolvedCase> out;
  for (const auto& c : spec.cases) {
    for (const auto& vname : c.variants) {
      const auto& v = *std::find_if(spec.variants.begin(), spec.variants.end(),
                                    [&](const VariantDef& d) { return d.name == vname; });
      ResolvedCase r;
      r.case_name = c.name;
      r.variant = vname;
      r.body = YAML::Clone(spec.body);
      r.origins = spec.origins;
      r.params = nlohmann::json::object();
      for (const auto* list : {&c.set, &v.set, &spec.cli_sets}) {
        for (const auto& o : *list) {
          applyOverride(r.body, o);
          r.origins.assign(o.path, o.origin);
          r.params[o.path] = yamlToJson(o.value);
        }
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

}  // namespace leash::experiments
