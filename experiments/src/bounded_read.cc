#include "leash/experiments/bounded_read.h"

#include <filesystem>
#include <fstream>

#include "leash/core/error.h"
#include "leash/experiments/results_store.h"

namespace leash::experiments {

std::string readFileLimited(const std::string& file, std::uintmax_t limit, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(file + ": is a directory, not " + what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot read " + what + " (no such file or no permission)");
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit)
      throw InputError(file + ": larger than " + std::to_string(limit) + " bytes, the limit for " + what);
  }
  if (in.bad()) throw InputError(file + ": cannot read " + what);
  return text;
}

nlohmann::json parseJsonLimited(const std::string& text, const std::string& file, int max_depth) {
  try {
    return nlohmann::json::parse(text, [max_depth](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
      if (depth > max_depth) throw InputError("nested deeper than " + std::to_string(max_depth) + " levels");
      return true;
    });
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    throw InputError(file + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
}

nlohmann::json readSummaryFile(const std::string& file) {
  return parseJsonLimited(readFileLimited(file, kMaxSummaryBytes, "a summary.json"), file, kMaxSummaryDepth);
}

}  // namespace leash::experiments
