// libFuzzer target: the episode reader on the first LiDAR scan's PCD file (header compared byte for byte,
// then PCL): the input replaces lidar/scan_000000.pcd of the seed episode (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::fuzzEpisodeFile("lidar/scan_000000.pcd", data, size);
  return 0;
}
