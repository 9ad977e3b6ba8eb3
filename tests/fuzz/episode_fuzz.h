#pragma once
/// @file episode_fuzz.h
/// The episode fuzz targets (fuzz_episode_*.cc): the input replaces one file of the committed seed
/// episode (tests/fuzz/episode/, README.md there), whose episode.json then lists the input's size (so
/// that the file's own parser, not the size check, meets it); the folder is opened with
/// RecordedEpisode and every step replayed (PCD and depth files are read only then). The file is put
/// back after each input.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "leash/recorded/episode.h"

namespace leash::fuzz {

/// A copy of the seed episode in the scratch folder, made on first use.
inline const std::filesystem::path& episodeCopy() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = scratchDir() / "episode";
    std::filesystem::copy(std::filesystem::path(LEASH_SOURCE_DIR) / "tests/fuzz/episode", d,
                          std::filesystem::copy_options::recursive);
    return d;
  }();
  return dir;
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Replaces `rel` (a path inside the episode) by the input, lists its size in episode.json unless `rel`
/// is episode.json itself, replays the episode, restores both files.
inline void fuzzEpisodeFile(const std::string& rel, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = episodeCopy();
  static std::string original_json = readText(dir / "episode.json");
  static nlohmann::json listed = nlohmann::json::parse(original_json);
  const std::string original = readText(dir / rel);
  writeFile(dir / rel, data, size);
  if (rel != "episode.json") {
    nlohmann::json j = listed;
    j["files"][rel] = size;
    writeFile(dir / "episode.json", j.dump(1));
  }
  expectOnlyProjectErrors([&] {
    recorded::RecordedEpisode episode(dir.string());
    SensorFrame frame;
    GroundTruth truth;
    while (!episode.done()) episode.step({}, frame, &truth);
  });
  writeFile(dir / rel, original);
  writeFile(dir / "episode.json", original_json);
}

/// The first line of the input (to route it to the file whose header it carries).
inline std::string firstLine(const std::uint8_t* data, std::size_t size) {
  std::string s(reinterpret_cast<const char*>(data), size);
  return s.substr(0, s.find('\n'));
}

}  // namespace leash::fuzz
