// libFuzzer target: the episode reader on the ground truth CSVs: an input starting with truth_people.csv's
// header replaces truth_people.csv of the seed episode, any other input truth.csv (episode_fuzz.h).
#include <cstddef>
#include <cstdint>

#include "episode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool people = leash::fuzz::firstLine(data, size).rfind("step,id,", 0) == 0;
  leash::fuzz::fuzzEpisodeFile(people ? "truth_people.csv" : "truth.csv", data, size);
  return 0;
}
