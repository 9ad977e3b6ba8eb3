#pragma once
/// @file runtime_metrics.h
/// Runtime metrics of one component: per-call thread CPU time (leash::Stopwatch::elapsedCpuS)
/// summarised as percentiles, and the real-time factor. These are the only metrics (besides the
/// context) allowed to differ between two identical runs.

#include <string>
#include <utility>
#include <vector>

namespace leash::metrics {

/// Per-call runtime statistics in milliseconds; p50 / p95 use seed_stats.h `percentile` (linear
/// interpolation). With no calls, every time is NaN and calls = 0.
struct RuntimeSummary {
  double p50_ms, p95_ms, max_ms, mean_ms;
  int calls;
};

/// Summarises per-call durations given in seconds. Throws std::invalid_argument
/// "runtimeSummary: per_call_seconds[I] must be finite and >= 0, got X".
RuntimeSummary runtimeSummary(const std::vector<double>& per_call_seconds);

/// runtime_<component>_p50_ms, runtime_<component>_p95_ms, runtime_<component>_max_ms (the names
/// registry.h componentRuntimeMetric knows for any component).
std::vector<std::pair<std::string, double>> toNamedValues(const RuntimeSummary& summary,
                                                          const std::string& component);

/// aoa_realtime_factor: recorded (signal) seconds processed per CPU second spent, i.e.
/// processed_signal_s / cpu_s; above 1 keeps up with real time on one core. NaN when cpu_s = 0.
/// Throws std::invalid_argument "realtimeFactor: processed_signal_s must be finite and >= 0, got X"
/// (likewise for cpu_s).
double realtimeFactor(double processed_signal_s, double cpu_s);

}  // namespace leash::metrics
