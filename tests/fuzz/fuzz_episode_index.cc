// libFuzzer target: the episode reader on the message index CSVs: an input starting with lidar.csv's header
// ("scan,") replaces lidar.csv of the seed episode, one starting with aoa.csv's ("cycle,") aoa.csv, any
// other odometry.csv (episode_fuzz.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string first = leash::fuzz::firstLine(data, size);
  const char* file = first.rfind("scan,", 0) == 0    ? "lidar.csv"
                     : first.rfind("cycle,", 0) == 0 ? "aoa.csv"
                                                     : "odometry.csv";
  leash::fuzz::fuzzEpisodeFile(file, data, size);
  return 0;
}
