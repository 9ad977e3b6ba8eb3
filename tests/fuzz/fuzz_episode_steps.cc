// libFuzzer target: the episode reader on steps.csv, the step index (times, commands, message counts): the
// input replaces steps.csv of the seed episode (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::fuzzEpisodeFile("steps.csv", data, size);
  return 0;
}
