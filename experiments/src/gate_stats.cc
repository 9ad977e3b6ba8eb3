#include "leash/experiments/gate_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>

namespace leash::experiments {

namespace {

/// Mid-ranks (1-based, ties averaged) of `v` and the sum of t^3 - t over its tie groups.
struct Ranked {
  std::vector<double> ranks;
  double tie_term = 0;
  bool ties = false;
};

Ranked midRanks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  Ranked r;
  r.ranks.assign(v.size(), 0.0);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && v[order[j]] == v[order[i]]) ++j;
    const double rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k < j; ++k) r.ranks[order[k]] = rank;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) {
      r.ties = true;
      r.tie_term += t * t * t - t;
    }
    i = j;
  }
  return r;
}

/// P(Z >= z) for the standard normal Z.
double normalSf(double z) {
  const boost::math::normal_distribution<double> standard;
  return boost::math::cdf(boost::math::complement(standard, z));
}

void requireFinite(double v, const char* who, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(who) + ": " + what + " " + std::to_string(v) + " is not finite");
}

}  // namespace

RankTestResult wilcoxonGreater(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double x : differences) {
    requireFinite(x, "wilcoxonGreater", "difference");
    if (x != 0) d.push_back(x);
  }
  RankTestResult out;
  out.n = static_cast<int>(d.size());
  if (d.empty()) return out;
  std::vector<double> abs_d(d.size());
  std::transform(d.begin(), d.end(), abs_d.begin(), [](double x) { return std::fabs(x); });
  const Ranked r = midRanks(abs_d);
  double t_plus = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) t_plus += r.ranks[i];
  out.statistic = t_plus;
  const auto n = static_cast<double>(d.size());
  if (!r.ties && out.n <= kExactRankLimit) {
    // Number of sign patterns per T+ value: subsets of {1..n} by their sum (exact in double up to 2^53).
    const std::size_t max_sum = d.size() * (d.size() + 1) / 2;
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1;
    for (std::size_t k = 1; k <= d.size(); ++k)
      for (std::size_t s = max_sum; s >= k; --s) count[s] += count[s - k];
    const auto observed = static_cast<std::size_t>(std::lround(t_plus));
    double tail = 0;
    for (std::size_t s = observed; s <= max_sum; ++s) tail += count[s];
    out.p_value = std::min(1.0, tail / std::ldexp(1.0, out.n));
    out.exact = true;
    return out;
  }
  const double var = n * (n + 1) * (2 * n + 1) / 24.0 - r.tie_term / 48.0;
  if (!(var > 0)) return out;
  out.p_value = normalSf((t_plus - n * (n + 1) / 4.0 - 0.5) / std::sqrt(var));
  return out;
}

RankTestResult mannWhitneyGreater(const std::vector<double>& x, const std::vector<double>& y) {
  for (double v : x) requireFinite(v, "mannWhitneyGreater", "value");
  for (double v : y) requireFinite(v, "mannWhitneyGreater", "value");
  RankTestResult out;
  out.n = static_cast<int>(x.size() + y.size());
  if (x.empty() || y.empty()) return out;
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  const Ranked r = midRanks(all);
  const auto m = static_cast<double>(x.size());
  const auto n = static_cast<double>(y.size());
  double rank_sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) rank_sum += r.ranks[i];
  const double u = rank_sum - m * (m + 1) / 2.0;
  out.statistic = u;
  if (!r.ties && static_cast<int>(x.size()) <= kExactRankLimit && static_cast<int>(y.size()) <= kExactRankLimit) {
    // P(U = u) for i x-values and j y-values, by the last (largest) value: an x above all j y-values
    // adds j to U. prev[j] holds the distribution for i - 1 x-values, cur[j] for i.
    const std::size_t nx = x.size(), ny = y.size();
    std::vector<std::vector<double>> prev(ny + 1), cur(ny + 1);
    for (std::size_t j = 0; j <= ny; ++j) prev[j] = {1.0};
    for (std::size_t i = 1; i <= nx; ++i) {
      cur[0] = {1.0};
      for (std::size_t j = 1; j <= ny; ++j) {
        std::vector<double> f(i * j + 1, 0.0);
        const double p_x = static_cast<double>(i) / static_cast<double>(i + j);
        for (std::size_t k = 0; k < prev[j].size(); ++k) f[k + j] += p_x * prev[j][k];
        for (std::size_t k = 0; k < cur[j - 1].size(); ++k) f[k] += (1 - p_x) * cur[j - 1][k];
        cur[j] = std::move(f);
      }
      std::swap(prev, cur);
    }
    const std::vector<double>& dist = prev[ny];
    double tail = 0;
    for (auto k = static_cast<std::size_t>(std::lround(u)); k < dist.size(); ++k) tail += dist[k];
    out.p_value = std::min(1.0, tail);
    out.exact = true;
    return out;
  }
  const double total = m + n;
  const double var = m * n / 12.0 * ((total + 1) - r.tie_term / (total * (total - 1)));
  if (!(var > 0)) return out;
  out.p_value = normalSf((u - m * n / 2.0 - 0.5) / std::sqrt(var));
  return out;
}

double fisherExactGreater(std::uint64_t events_a, std::uint64_t trials_a, std::uint64_t events_b,
                          std::uint64_t trials_b) {
  if (events_a > trials_a || events_b > trials_b)
    throw std::invalid_argument("fisherExactGreater: events exceed trials");
  if (trials_a > kMaxFisherTrials || trials_b > kMaxFisherTrials)
    throw std::invalid_argument("fisherExactGreater: more than " + std::to_string(kMaxFisherTrials) + " trials");
  const std::uint64_t total = trials_a + trials_b;
  const std::uint64_t events = events_a + events_b;
  if (trials_a == 0 || trials_b == 0 || events == 0 || events == total) return 1.0;
  // X = events in group a, hypergeometric: `events` marked among `total`, `trials_a` drawn.
  const std::uint64_t lowest = trials_a + events > total ? trials_a + events - total : 0;
  if (events_a <= lowest) return 1.0;
  const boost::math::hypergeometric_distribution<double> h(static_cast<unsigned>(events), static_cast<unsigned>(trials_a),
                                                           static_cast<unsigned>(total));
  return std::min(1.0, boost::math::cdf(boost::math::complement(h, static_cast<unsigned>(events_a - 1))));
}

}  // namespace leash::experiments
