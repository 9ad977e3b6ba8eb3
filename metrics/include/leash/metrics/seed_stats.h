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
/// - ci95 is the two-sided 95 % confidence interval of the mean under a normal model:
///   mean +- t(0.975, n - 1) * std / sqrt(n), with the Student-t quantile from Boost.Math.
/// - n = 0: every statistic is nullopt. n = 1: mean, median, p95, min and max equal the value;
///   std and ci95 are nullopt (undefined with one sample).

#include <optional>
#include <vector>

#include "leash/metrics/registry.h"

namespace leash::metrics {

/// The statistics of one metric over the seeds of one case (see the file comment for definitions).
struct SeedStats {
  std::optional<double> mean, std, median, p95, min, max;
  int n = 0;  ///< number of defined (non-null, finite) values
  /// One per seed in input order; nullopt = failed run / undefined (NaN or inf input becomes nullopt).
  std::vector<std::optional<double>> values;
  /// 95 % interval of the mean: Student t with n - 1 degrees of freedom; nullopt when n < 2.
  std::optional<double> ci95_lo, ci95_hi;
};

/// Summarises per-seed values; ignores nullopt, NaN and +-inf (they stay in `values` as nullopt).
/// Never throws.
SeedStats summarizeSeeds(const std::vector<std::optional<double>>& per_seed);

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
