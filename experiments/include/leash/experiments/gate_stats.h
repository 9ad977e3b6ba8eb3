#pragma once
/// @file gate_stats.h
/// The one-sided tests of the regression gate (gate.h): Wilcoxon signed-rank for paired seeds,
/// Mann-Whitney U for unpaired ones, Fisher's exact test for pooled event counts. Distributions come
/// from Boost.Math; exact null distributions are counted here.
///
/// Conventions (those of SciPy's wilcoxon / mannwhitneyu with alternative="greater", so that its
/// numbers can be checked against SciPy's):
/// - Wilcoxon (zero_method "wilcox"): zero differences are dropped; ranks of |d| with ties averaged;
///   the statistic is T+ (sum of the ranks of positive differences). Exact null distribution (all 2^n
///   sign patterns equally likely) when n <= kExactRankLimit and no |d| ties; otherwise the normal
///   approximation with tie correction, var = n(n+1)(2n+1)/24 - sum(t^3 - t)/48, and continuity
///   correction, z = (T+ - n(n+1)/4 - 0.5) / sqrt(var) (SciPy's correction=True).
/// - Mann-Whitney: the statistic is U of x, R_x - n_x(n_x+1)/2 with mid-ranks over both samples.
///   Exact null distribution (all C(n_x + n_y, n_x) arrangements equally likely) when both sizes are
///   <= kExactRankLimit and there are no ties; otherwise the normal approximation with tie correction,
///   var = n_x n_y / 12 ((N + 1) - sum(t^3 - t) / (N (N - 1))), and continuity correction,
///   z = (U - n_x n_y / 2 - 0.5) / sqrt(var) (SciPy's use_continuity=True, method "asymptotic").
/// - A test with no information (no non-zero difference, an empty sample, zero variance) has p = 1.

#include <cstdint>
#include <vector>

namespace leash::experiments {

/// Largest sample size (Wilcoxon: non-zero differences; Mann-Whitney: each sample) for which the
/// exact null distribution is used when there are no ties.
inline constexpr int kExactRankLimit = 50;

/// Most trials of either group of fisherExactGreater (bounds its time: it sums one term per
/// possible count).
inline constexpr std::uint64_t kMaxFisherTrials = 10'000'000;

/// Result of a one-sided rank test.
struct RankTestResult {
  double statistic = 0;  ///< T+ (Wilcoxon) or U of x (Mann-Whitney)
  double p_value = 1;    ///< one-sided: P(statistic >= observed) under the null hypothesis
  bool exact = false;    ///< true: exact null distribution; false: normal approximation
  int n = 0;             ///< Wilcoxon: non-zero differences used; Mann-Whitney: n_x + n_y
};

/// One-sided Wilcoxon signed-rank test of H1 "the differences tend to be positive". Differences
/// must be finite (throws std::invalid_argument "wilcoxonGreater: difference D is not finite").
RankTestResult wilcoxonGreater(const std::vector<double>& differences);

/// One-sided Mann-Whitney U test of H1 "x tends to be greater than y". Values must be finite
/// (throws std::invalid_argument "mannWhitneyGreater: value V is not finite").
RankTestResult mannWhitneyGreater(const std::vector<double>& x, const std::vector<double>& y);

/// One-sided Fisher exact test of H1 "the event rate of group a exceeds that of group b": the
/// hypergeometric P(X >= events_a) of the 2x2 table with the margins held fixed. Throws
/// std::invalid_argument when events exceed trials or a group has more than kMaxFisherTrials trials.
double fisherExactGreater(std::uint64_t events_a, std::uint64_t trials_a, std::uint64_t events_b,
                          std::uint64_t trials_b);

}  // namespace leash::experiments
