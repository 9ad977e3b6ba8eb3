#include "leash/metrics/seed_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/students_t.hpp>

#include "format.h"

namespace leash::metrics {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("percentile: empty input");
  if (!(q >= 0.0 && q <= 100.0)) {
    throw std::invalid_argument("percentile: q must be in [0, 100], got " + internal::str(q));
  }
  for (double x : v) {
    if (std::isnan(x)) throw std::invalid_argument("percentile: input contains NaN");
  }
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * q / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  const double frac = h - static_cast<double>(lo);
  return v[lo] + frac * (v[lo + 1] - v[lo]);
}

double studentT975(int dof) {
  if (dof < 1) throw std::invalid_argument("studentT975: dof must be >= 1, got " + internal::str(dof));
  const boost::math::students_t dist(static_cast<double>(dof));
  return boost::math::quantile(dist, 0.975);
}

std::pair<double, double> wilsonInterval95(double p, int n) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("wilsonInterval95: p must be in [0, 1], got " + internal::str(p));
  if (n < 1) throw std::invalid_argument("wilsonInterval95: n must be >= 1, got " + internal::str(n));
  constexpr double z = 1.959963984540054;  // standard normal quantile at 0.975
  const double nn = static_cast<double>(n);
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Interval intervalFor(const MetricInfo& info) { return info.isFraction() ? Interval::kWilson : Interval::kStudentT; }

SeedStats summarizeSeeds(const std::vector<std::optional<double>>& per_seed, Interval interval) {
  SeedStats s;
  s.values.reserve(per_seed.size());
  std::vector<double> defined;
  defined.reserve(per_seed.size());
  for (const auto& v : per_seed) {
    if (v.has_value() && std::isfinite(*v)) {
      s.values.push_back(*v);
      defined.push_back(*v);
    } else {
      s.values.push_back(std::nullopt);
    }
  }
  s.n = static_cast<int>(defined.size());
  if (s.n == 0) return s;
  if (interval == Interval::kWilson)
    for (double x : defined)
      if (!(x >= 0.0 && x <= 1.0))
        throw std::invalid_argument("summarizeSeeds: a rate must be in [0, 1], got " + internal::str(x));

  const double n = static_cast<double>(s.n);
  const double mean = std::accumulate(defined.begin(), defined.end(), 0.0) / n;
  s.mean = mean;
  s.min = *std::min_element(defined.begin(), defined.end());
  s.max = *std::max_element(defined.begin(), defined.end());
  s.median = percentile(defined, 50.0);
  s.p95 = percentile(defined, 95.0);
  if (s.n >= 2) {
    double ss = 0.0;
    for (double x : defined) ss += (x - mean) * (x - mean);
    const double sd = std::sqrt(ss / (n - 1.0));
    s.std = sd;
    if (interval == Interval::kStudentT) {
      const double half = studentT975(s.n - 1) * sd / std::sqrt(n);
      s.ci95_lo = mean - half;
      s.ci95_hi = mean + half;
    }
  }
  if (interval == Interval::kWilson) {
    // The mean of shares in [0, 1] lies in [0, 1] up to rounding.
    const auto [lo, hi] = wilsonInterval95(std::clamp(mean, 0.0, 1.0), s.n);
    s.ci95_lo = lo;
    s.ci95_hi = hi;
  }
  return s;
}

std::optional<double> headline(const SeedStats& stats, Aggregation aggregation) {
  if (stats.n == 0) return std::nullopt;
  switch (aggregation) {
    case Aggregation::kMean:
      return stats.mean;
    case Aggregation::kMedian:
      return stats.median;
    case Aggregation::kMax:
      return stats.max;
    case Aggregation::kMin:
      return stats.min;
    case Aggregation::kSum: {
      double sum = 0.0;
      for (const auto& v : stats.values) {
        if (v.has_value()) sum += *v;
      }
      return sum;
    }
  }
  return std::nullopt;
}

}  // namespace leash::metrics
