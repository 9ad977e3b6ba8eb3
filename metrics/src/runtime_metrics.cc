#include "leash/metrics/runtime_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "format.h"
#include "leash/metrics/seed_stats.h"

namespace leash::metrics {

RuntimeSummary runtimeSummary(const std::vector<double>& per_call_seconds) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  RuntimeSummary r{kNaN, kNaN, kNaN, kNaN, static_cast<int>(per_call_seconds.size())};
  if (per_call_seconds.empty()) return r;
  std::vector<double> ms;
  ms.reserve(per_call_seconds.size());
  for (std::size_t i = 0; i < per_call_seconds.size(); ++i) {
    const double t = per_call_seconds[i];
    if (!std::isfinite(t) || t < 0.0) {
      throw std::invalid_argument("runtimeSummary: per_call_seconds[" + internal::str(i) +
                                  "] must be finite and >= 0, got " + internal::str(t));
    }
    ms.push_back(t * 1e3);
  }
  double sum = 0.0;
  for (double x : ms) sum += x;
  r.mean_ms = sum / static_cast<double>(ms.size());
  r.max_ms = *std::max_element(ms.begin(), ms.end());
  r.p50_ms = percentile(ms, 50.0);
  r.p95_ms = percentile(ms, 95.0);
  return r;
}

std::vector<std::pair<std::string, double>> toNamedValues(const RuntimeSummary& s, const std::string& component) {
  const std::string p = "runtime_" + component + "_";
  return {{p + "p50_ms", s.p50_ms}, {p + "p95_ms", s.p95_ms}, {p + "max_ms", s.max_ms}};
}

double realtimeFactor(double processed_signal_s, double cpu_s) {
  if (!std::isfinite(processed_signal_s) || processed_signal_s < 0.0) {
    throw std::invalid_argument("realtimeFactor: processed_signal_s must be finite and >= 0, got " +
                                internal::str(processed_signal_s));
  }
  if (!std::isfinite(cpu_s) || cpu_s < 0.0) {
    throw std::invalid_argument("realtimeFactor: cpu_s must be finite and >= 0, got " + internal::str(cpu_s));
  }
  if (cpu_s == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return processed_signal_s / cpu_s;
}

}  // namespace leash::metrics
