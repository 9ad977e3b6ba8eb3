#pragma once
/// @file context.h
/// The context every result carries: which code, built how, ran where and when.

#include <string>

#include <nlohmann/json.hpp>

namespace leash::experiments {

/// Run context of a results folder (summary.json "context", results.sqlite table `context`).
struct RunContext {
  std::string git_sha;      ///< commit of the source tree, "-dirty" appended if it had local changes
  std::string build_type;   ///< CMAKE_BUILD_TYPE the binary was built with
  std::string compiler;     ///< C++ compiler id and version the binary was built with ("GNU 12.2.0")
  std::string sanitizers;   ///< "none", or the sanitizers built in ("address,undefined", LEASH_SANITIZE)
  std::string host;         ///< hostname
  std::string started_at;   ///< ISO 8601 UTC time the sweep started
  std::string shard;        ///< "K/N" when sharded, else empty
  std::string cpu;          ///< CPU model (from /proc/cpuinfo)
  int cores = 0;            ///< online cores
  std::string command;      ///< the command line
  std::string leash_version;
  /// As a JSON object (shard omitted when empty).
  nlohmann::json toJson() const;
};

/// Reads the context of this process now (git is asked at run time, falling back to the sha the
/// build was configured at).
RunContext currentContext(const std::string& command_line, const std::string& shard);

/// Current UTC time as ISO 8601 ("2026-12-13T19:00:00Z").
std::string isoTimeNow();

/// Directory of the leash source tree this binary was built from (for reports/, shipped specs).
std::string sourceDir();

}  // namespace leash::experiments
