#pragma once
/// @file seed_stats.h
/// Aggregation of one metric over the seeds of a case: the statistics summary.json stores per
/// metric (DESIGN.md, "Results folder").
///
/// Choices (all fixed here so every consumer computes the same numbers):
/// - Undefined values (a failed run, or a metric that is undefined for a run, given as nullopt, NaN
///   or +-inf) are kept in `values` as nullopt but excluded from every statistic; `n` counts the
///   rest. Infinities are treated as undefined too, since JSON cannot hold them.
/// - std is the sample standard deviation (divisor n - 1), computed in two passes.
/// - median and p95 use `percentile` (linear interpolation between order statistics, numpy's
///   default "linear" method), so the median of an even count is the mid-point of the middle two.
/// - ci95 is the two-sided 95 % confidence interval of the mean over seeds. For most metrics
///   (Interval::kStudentT) under a normal model: mean +- t(0.975, n - 1) * std / sqrt(n), with the
///   Student-t quantile from Boost.Math. For rates (Interval::kWilson: values are shares in [0, 1],
///   registry unit "fraction") the Wilson score interval of the mean p over the n seeds,
///   (p + z^2 / 2n +- z sqrt(p (1 - p) / n + z^2 / 4n^2)) / (1 + z^2 / n), z = 1.959964, which stays
///   inside [0, 1]. The seed is the unit of replication in both: for per-seed 0/1 outcomes (success)
///   Wilson's interval is the textbook one; for per-seed shares of many events it is conservative.
/// - n = 0: every statistic is nullopt. n = 1: mean, median, p95, min and max equal the value;
///   std is nullopt; ci95 is nullopt under kStudentT (undefined with one sample) and Wilson's
///   interval for one trial under kWilson.

#include <optional>
#include <utility>
#include <vector>

#include "leash/metrics/registry.h"

namespace leash::metrics {

/// Which 95 % interval summarizeSeeds computes (see the file comment).
enum class Interval { kStudentT, kWilson };

/// The statistics of one metric over the seeds of one case (see the file comment for definitions).
struct SeedStats {
  std::optional<double> mean, std, median, p95, min, max;
  int n = 0;  ///< number of defined (non-null, finite) values
  /// One per seed in input order; nullopt = failed run / undefined (NaN or inf input becomes nullopt).
  std::vector<std::optional<double>> values;
  /// 95 % interval of the mean (Student t with n - 1 degrees of freedom, nullopt when n < 2; or
  /// Wilson's for rates).
  std::optional<double> ci95_lo, ci95_hi;
};

/// Summarises per-seed values; ignores nullopt, NaN and +-inf (they stay in `values` as nullopt).
/// Throws std::invalid_argument "summarizeSeeds: a rate must be in [0, 1], got X" when `interval` is
/// kWilson and a defined value lies outside [0, 1] (a defect of the metric that produced it).
SeedStats summarizeSeeds(const std::vector<std::optional<double>>& per_seed, Interval interval = Interval::kStudentT);

/// Wilson's 95 % score interval {lo, hi} for a proportion `p` in [0, 1] observed over `n` >= 1 trials.
/// Throws std::invalid_argument "wilsonInterval95: p must be in [0, 1], got P" or
/// "wilsonInterval95: n must be >= 1, got N".
std::pair<double, double> wilsonInterval95(double p, int n);

/// The interval summarizeSeeds should use for metric `info`: kWilson for rates, else kStudentT.
Interval intervalFor(const MetricInfo& info);

/// The q-th percentile (q in [0, 100]) of `v` with linear interpolation between order statistics,
/// as numpy.percentile's default: sort, h = (n - 1) q / 100, v[floor h] + (h - floor h) (v[floor h + 1]
/// - v[floor h]). Example: [1, 2, 3, 4] at q = 95 gives 3.85.
/// Throws std::invalid_argument with "percentile: empty input", "percentile: input contains NaN", or
/// "percentile: q must be in [0, 100], got Q".
double percentile(std::vector<double> v, double q);

/// The two-sided 95 % Student-t quantile t(0.975, dof) (e.g. 2.776445 for dof = 4).
/// Throws std::invalid_argument "studentT975: dof must be >= 1, got DOF".
double studentT975(int dof);

/// The headline value of `stats` under `aggregation` (registry.h): mean, median, max or min of the
/// defined values, or their sum (kSum). nullopt when n = 0.
std::optional<double> headline(const SeedStats& stats, Aggregation aggregation);

}  // namespace leash::metrics
