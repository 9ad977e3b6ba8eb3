// libFuzzer target: the ETH/UCY reader and replay. The input is a trajectory file, read with two
// parameter sets (the whole file at 0.4 s per step; the shipped crowd scene's 180-240 s window,
// rotated, shifted, with a gap limit); the tracks it accepts are replayed at their start, end and
// midpoint and per person.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "fuzz_support.h"
#include "leash/recorded/ethucy.h"

namespace {

void replay(const std::string& path, const leash::recorded::EthUcyParams& params) {
  leash::fuzz::expectOnlyProjectErrors([&] {
    const leash::recorded::EthUcyReplay r(leash::recorded::readEthUcy(path, params), params.max_gap_s);
    const leash::TimeNs mid = r.startTime() + (r.endTime() - r.startTime()) / 2;
    for (const leash::TimeNs t : {r.startTime(), mid, r.endTime()}) r.statesAt(t);
    for (const auto& track : r.tracks()) r.stateAt(track.id, track.points.back().t_ns - 1);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (leash::fuzz::scratchDir() / "input.txt").string();
  leash::fuzz::writeFile(path, data, size);
  leash::recorded::EthUcyParams whole;
  whole.frame_period_s = 0.4;
  replay(path, whole);
  leash::recorded::EthUcyParams window = whole;
  window.time_window_start_s = 180.0;
  window.time_window_end_s = 240.0;
  window.time_offset_s = 2.0;
  window.rotation_deg = 30.0;
  window.translation_x_m = -1.5;
  window.translation_y_m = -5.0;
  window.max_gap_s = 1.0;
  replay(path, window);
  return 0;
}
