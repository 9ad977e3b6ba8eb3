#include "leash/experiments/context.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>
#include <vector>

#include "leash/experiments/process.h"

#ifndef LEASH_SOURCE_DIR
#define LEASH_SOURCE_DIR "."
#endif
#ifndef LEASH_BUILD_TYPE
#define LEASH_BUILD_TYPE "unknown"
#endif
#ifndef LEASH_CONFIGURE_GIT_SHA
#define LEASH_CONFIGURE_GIT_SHA "unknown"
#endif
#ifndef LEASH_VERSION
#define LEASH_VERSION "0.0.0"
#endif

namespace leash::experiments {
namespace {

/// stdout of git with `args` in the source tree, without the trailing newline; empty if git is missing
/// or fails (a source tree that is not a checkout).
std::string git(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"git", "-C", sourceDir()};
  argv.insert(argv.end(), args.begin(), args.end());
  ProcessOptions options;
  options.capture_stdout = true;
  options.discard_stderr = true;
  const ProcessResult r = runProcess(argv, options);
  if (!r.ok()) return "";
  std::string out = r.output;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

}  // namespace

nlohmann::json RunContext::toJson() const {
  nlohmann::json j{{"git_sha", git_sha},     {"build_type", build_type}, {"compiler", compiler},
                   {"sanitizers", sanitizers}, {"host", host},             {"started_at", started_at},
                   {"cpu", cpu}, {"cores", cores}, {"command", command}, {"leash_version", leash_version}};
  if (!shard.empty()) j["shard"] = shard;
  return j;
}

std::string isoTimeNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string sourceDir() { return LEASH_SOURCE_DIR; }

RunContext currentContext(const std::string& command_line, const std::string& shard) {
  RunContext c;
  c.git_sha = git({"rev-parse", "HEAD"});
  if (c.git_sha.empty()) {
    c.git_sha = LEASH_CONFIGURE_GIT_SHA;
  } else if (!git({"status", "--porcelain", "--untracked-files=no"}).empty()) {
    c.git_sha += "-dirty";
  }
  c.build_type = LEASH_BUILD_TYPE;
  c.compiler = LEASH_COMPILER;
  c.sanitizers = LEASH_SANITIZERS;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  c.host = host;
  c.started_at = isoTimeNow();
  c.shard = shard;
  c.cpu = cpuModel();
  c.cores = static_cast<int>(std::thread::hardware_concurrency());
  c.command = command_line;
  c.leash_version = LEASH_VERSION;
  return c;
}

}  // namespace leash::experiments
