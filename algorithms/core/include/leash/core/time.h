#pragma once
/// @file time.h
/// Simulated time: int64 nanoseconds since the start of an episode. Nothing in leash reads the wall
/// clock except runtime measurement (see stopwatch.h).

#include <cmath>
#include <cstdint>

namespace leash {

/// A point in simulated time or a duration, in nanoseconds.
using TimeNs = std::int64_t;

/// Seconds -> nanoseconds, rounded to the nearest nanosecond.
inline TimeNs secondsToNs(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }
/// Nanoseconds -> seconds.
inline double nsToSeconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
/// The period of a rate in Hz, in nanoseconds (rounded).
inline TimeNs periodNs(double rate_hz) { return secondsToNs(1.0 / rate_hz); }

}  // namespace leash
