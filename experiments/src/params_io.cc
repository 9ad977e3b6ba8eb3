#include "leash/experiments/params_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace leash::experiments {

void Origins::assign(const std::string& dotted_path, const std::string& label) { labels_[dotted_path] = label; }

namespace {
// Longest key of `labels` that is `path` or a prefix of it at a '.' or '[' boundary.
const std::string* longestPrefix(const std::map<std::string, std::string>& labels, const std::string& path) {
  std::string key = path;
  while (true) {
    auto it = labels.find(key);
    if (it != labels.end()) return &it->second;
    const auto cut = key.find_last_of(".[");
    if (cut == std::string::npos) return nullptr;
    key = key.substr(0, cut);
  }
}
}  // namespace

namespace {
void indexNode(const YAML::Node& node, const std::string& path, std::map<std::string, int>& lines) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string p = path.empty() ? key : path + "." + key;
      lines[p] = kv.first.Mark().line + 1;
      indexNode(kv.second, p, lines);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      lines[p] = node[i].Mark().line + 1;
      indexNode(node[i], p, lines);
    }
  }
}
}  // namespace

void Origins::indexLines(const YAML::Node& root) {
  auto lines = std::make_shared<std::map<std::string, int>>();
  indexNode(root, "", *lines);
  lines_ = std::move(lines);
}

std::string Origins::locate(const std::string& dotted_path) const {
  if (const std::string* label = longestPrefix(labels_, dotted_path)) return *label;
  if (!lines_) return file_;
  std::string key = dotted_path;
  while (!key.empty()) {
    auto it = lines_->find(key);
    if (it != lines_->end()) return file_ + ":" + std::to_string(it->second);
    const auto cut = key.find_last_of(".[");
    if (cut == std::string::npos) break;
    key = key.substr(0, cut);
  }
  return file_;
}

bool Origins::fromCommandLine(const std::string& dotted_path) const {
  const std::string* label = longestPrefix(labels_, dotted_path);
  return label != nullptr && *label == "--set";
}

std::string formatError(const std::string& location, const std::string& field, const std::string& message) {
  if (location == "--set") return "--set " + field + ": " + message;
  if (field.empty()) return location + ": " + message;
  return location + ": " + field + ": " + message;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  // Beyond this length a name is no typo of a field name (and the edit distance would cost |a| x |b|).
  constexpr std::size_t kMaxWord = 64;
  if (word.size() > kMaxWord) return "";
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    std::size_t d = 0;
    // a prefix ("snr" of "snr_db") is a plausible typo even when the edit distance is large
    if (c.rfind(word, 0) == 0 || word.rfind(c, 0) == 0) d = c == word ? 0 : 1;
    else if (std::max(c.size(), word.size()) - std::min(c.size(), word.size()) > limit) continue;
    else d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d <= limit ? best : "";
}

YamlReader::YamlReader(const YAML::Node& node, std::string path, const Origins& origins,
                       std::map<std::string, std::string>* locations)
    : node_(node), path_(std::move(path)), origins_(origins), locations_(locations) {}

bool YamlReader::claim(const char* name, const params::FieldOpts& opts, YAML::Node& child) {
  names_.push_back(name);
  const std::string path = join(name);
  child = node_[name];
  if (!child.IsDefined()) {
    if (opts.required) fail(path, node_, "required field missing");
    record(path, node_);
    return false;
  }
  record(path, child);
  return true;
}

void YamlReader::record(const std::string& path, const YAML::Node& node) {
  (void)node;
  if (locations_) (*locations_)[path] = origins_.locate(path);
}

void YamlReader::fail(const std::string& path, const YAML::Node& node, const std::string& msg) const {
  (void)node;
  throw InputError(formatError(origins_.locate(path), path, msg));
}

std::string YamlReader::describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "'" + node.Scalar() + "'";
}

std::string YamlReader::scalarText(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  if (!node.IsScalar()) fail(path, node, "expected " + expected + ", got " + describeNode(node));
  return node.Scalar();
}

void YamlReader::read(const YAML::Node& n, const std::string& path, bool& v) {
  const std::string s = scalarText(n, path, "true or false");
  if (s == "true" || s == "True" || s == "TRUE") v = true;
  else if (s == "false" || s == "False" || s == "FALSE") v = false;
  else fail(path, n, "expected true or false, got '" + s + "'");
}

namespace {
bool parseDouble(const std::string& s, double& out) {
  if (s.empty()) return false;
  std::string t = s;
  if (t == ".inf" || t == "+.inf") { out = std::numeric_limits<double>::infinity(); return true; }
  if (t == "-.inf") { out = -std::numeric_limits<double>::infinity(); return true; }
  if (t == ".nan" || t == ".NaN") { out = std::numeric_limits<double>::quiet_NaN(); return true; }
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}
}  // namespace

void YamlReader::read(const YAML::Node& n, const std::string& path, double& v) {
  const std::string s = scalarText(n, path, "a number");
  if (!parseDouble(s, v) || std::isnan(v)) fail(path, n, "expected a number, got '" + s + "'");
}

void YamlReader::read(const YAML::Node& n, const std::string& path, std::int64_t& v) {
  const std::string s = scalarText(n, path, "an integer");
  double d = 0;
  if (!parseDouble(s, d) || !std::isfinite(d) || std::floor(d) != d || std::fabs(d) > 9.0e15)
    fail(path, n, "expected an integer, got '" + s + "'");
  v = static_cast<std::int64_t>(d);
}

void YamlReader::read(const YAML::Node& n, const std::string& path, int& v) {
  std::int64_t w = 0;
  read(n, path, w);
  if (w < std::numeric_limits<int>::min() || w > std::numeric_limits<int>::max())
    fail(path, n, "expected an integer, got '" + n.Scalar() + "' (too large)");
  v = static_cast<int>(w);
}

void YamlReader::read(const YAML::Node& n, const std::string& path, std::string& v) {
  v = scalarText(n, path, "a string");
}

void YamlReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(names_.begin(), names_.end(), key) != names_.end()) continue;
    const std::string path = join(key);
    std::string msg = "unknown field";
    const std::string near = closestMatch(key, names_);
    if (!near.empty()) {
      msg += "; did you mean " + join(near) + "?";
    } else {
      std::string list;
      for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
      msg += "; valid fields here: " + list;
    }
    fail(path, kv.first, msg);
  }
}

}  // namespace leash::experiments
