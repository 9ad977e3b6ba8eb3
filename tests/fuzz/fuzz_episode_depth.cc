// libFuzzer target: the episode reader on depth.csv, the index of the depth images (camera, size, byte
// offset into depth/camera_C.f32): the input replaces depth.csv of the seed episode (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::fuzzEpisodeFile("depth.csv", data, size);
  return 0;
}
