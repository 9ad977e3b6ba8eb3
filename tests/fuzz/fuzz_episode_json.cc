// libFuzzer target: the episode reader on episode.json, the metadata (info, sensor suite, counts, file
// sizes): the input replaces episode.json of the seed episode (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::fuzzEpisodeFile("episode.json", data, size);
  return 0;
}
