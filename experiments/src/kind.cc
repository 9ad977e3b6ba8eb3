#include "leash/experiments/kind.h"

#include <cstdio>

#include "leash/core/error.h"

namespace leash::experiments {

std::unique_ptr<ExperimentKind> makeAoaKind();
std::unique_ptr<ExperimentKind> makeSceneKind();
std::unique_ptr<ExperimentKind> makeFollowKind();

void RunRequest::warn(const std::string& message) const {
  std::fprintf(stderr, "warning: %s\n", message.c_str());
  if (warnings) warnings->push_back(message);
}

void ExperimentKind::record(const RunRequest&, const std::string&) const {
  throw InputError("kind " + name() + " cannot record (no source that writes a recording)");
}

KindRegistry KindRegistry::builtin() {
  KindRegistry r;
  r.add(makeAoaKind());
  r.add(makeSceneKind());
  r.add(makeFollowKind());
  return r;
}

void KindRegistry::add(std::unique_ptr<ExperimentKind> kind) { kinds_.push_back(std::move(kind)); }

const ExperimentKind& KindRegistry::get(const std::string& name, const std::string& location) const {
  std::vector<std::string> names;
  for (const auto& k : kinds_) {
    if (k->name() == name) return *k;
    names.push_back(k->name());
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string msg = "unknown experiment kind '" + name + "'";
  const std::string near = closestMatch(name, names);
  if (!near.empty()) msg += "; did you mean " + near + "?";
  msg += " (known: " + list + ")";
  throw InputError(formatError(location, "kind", msg));
}

std::vector<const ExperimentKind*> KindRegistry::all() const {
  std::vector<const ExperimentKind*> out;
  for (const auto& k : kinds_) out.push_back(k.get());
  return out;
}

std::string resolveSpecPath(const Origins& origins, const std::string& dotted, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  if (origins.fromCommandLine(dotted)) return path;
  const auto slash = origins.file().find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : origins.file().substr(0, slash);
  return dir + "/" + path;
}

}  // namespace leash::experiments
