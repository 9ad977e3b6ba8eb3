#pragma once
/// @file stopwatch.h
/// Runtime measurement: the only place leash reads clocks. Thread CPU time (CLOCK_THREAD_CPUTIME_ID)
/// is what runtime metrics report, since wall time on a shared machine includes other processes.

#include <cstdint>
#include <ctime>

namespace leash {

/// Measures thread CPU time and wall time of a section; `elapsed*` may be read repeatedly.
class Stopwatch {
 public:
  Stopwatch() { restart(); }
  /// Starts measuring from now.
  void restart() {
    cpu_start_ = now(CLOCK_THREAD_CPUTIME_ID);
    wall_start_ = now(CLOCK_MONOTONIC);
  }
  /// Thread CPU seconds since the start.
  double elapsedCpuS() const { return (now(CLOCK_THREAD_CPUTIME_ID) - cpu_start_) * 1e-9; }
  /// Wall seconds since the start.
  double elapsedWallS() const { return (now(CLOCK_MONOTONIC) - wall_start_) * 1e-9; }

 private:
  static double now(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
  }
  double cpu_start_ = 0;
  double wall_start_ = 0;
};

}  // namespace leash
