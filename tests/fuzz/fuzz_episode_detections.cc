// libFuzzer target: the episode reader on detections.jsonl, one JSON object per detection frame: the input
// replaces detections.jsonl of the seed episode (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::fuzzEpisodeFile("detections.jsonl", data, size);
  return 0;
}
