// The gate's tests against reference values computed once by test_gate_stats_reference.py and written
// here: exact enumeration, the normal approximations' textbook formulas and exact hypergeometric sums
// (Python's standard library), and SciPy 1.10.1's scipy.stats.wilcoxon / mannwhitneyu / fisher_exact
// (alternative="greater"), which agree with those to 6e-17; plus the published critical-value tables.
// Agreement to 1e-9 or better.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "leash/experiments/gate_stats.h"

namespace leash::experiments {
namespace {

TEST(GateStats, WilcoxonExactMatchesEnumeration) {
  const RankTestResult r = wilcoxonGreater({1.83, -0.42, 0.97, 2.61, 0.35, 1.12, -0.08, 0.77, 1.49, 0.21});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n, 10);
  EXPECT_DOUBLE_EQ(r.statistic, 50.0);
  EXPECT_NEAR(r.p_value, 0.009765625, 1e-12);  // 5/512
}

TEST(GateStats, WilcoxonMatchesThePublishedTable) {
  // n = 10, one-sided 5 %: critical T = 10. By symmetry P(T+ >= 55 - t) = P(T+ <= t); negative ranks
  // {1, 2, 3, 4} give T+ = 45, {1, 2, 3, 5} give T+ = 44.
  const double p10 = wilcoxonGreater({-1, -2, -3, -4, 5, 6, 7, 8, 9, 10}).p_value;
  const double p11 = wilcoxonGreater({-1, -2, -3, 4, -5, 6, 7, 8, 9, 10}).p_value;
  EXPECT_NEAR(p10, 43.0 / 1024.0, 1e-12);
  EXPECT_NEAR(p11, 27.0 / 512.0, 1e-12);
  EXPECT_LE(p10, 0.05);
  EXPECT_GT(p11, 0.05);
}

TEST(GateStats, WilcoxonWithTiesAndZerosUsesTheCorrectedNormalApproximation) {
  const RankTestResult r = wilcoxonGreater({0.5, 0.5, -0.5, 1.0, 1.0, 1.5, -1.5, 2.0, 0.0, 2.5, 0.5, 3.0});
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.n, 11);  // the zero is dropped
  EXPECT_DOUBLE_EQ(r.statistic, 56.0);
  EXPECT_NEAR(r.p_value, 0.022085672454221321, 1e-9);
}

TEST(GateStats, WilcoxonWithoutInformationHasPOne) {
  EXPECT_DOUBLE_EQ(wilcoxonGreater({0, 0, 0}).p_value, 1.0);
  EXPECT_DOUBLE_EQ(wilcoxonGreater({}).p_value, 1.0);
  EXPECT_THROW(wilcoxonGreater({1.0, std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
}

TEST(GateStats, MannWhitneyExactMatchesEnumeration) {
  const RankTestResult r =
      mannWhitneyGreater({3.1, 2.7, 4.4, 3.9, 5.2, 2.2, 4.8, 3.5, 4.1}, {2.0, 2.9, 1.6, 3.3, 2.4, 1.9, 3.0, 2.6, 1.2, 3.7});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 77.0);
  EXPECT_NEAR(r.p_value, 16.0 / 4199.0, 1e-12);
}

TEST(GateStats, MannWhitneyMatchesThePublishedTable) {
  // n1 = n2 = 9, one-sided 5 %: critical U = 21. P(U_x >= 81 - u) = P(U <= u); x's ranks sum to
  // 105 (U_x = 60) and 104 (U_x = 59).
  const double p21 = mannWhitneyGreater({7, 8, 9, 10, 11, 12, 13, 17, 18}, {1, 2, 3, 4, 5, 6, 14, 15, 16}).p_value;
  const double p22 = mannWhitneyGreater({7, 8, 9, 10, 11, 12, 13, 16, 18}, {1, 2, 3, 4, 5, 6, 14, 15, 17}).p_value;
  EXPECT_NEAR(p21, 0.046955985191279311, 1e-12);
  EXPECT_NEAR(p22, 0.056746194981489098, 1e-12);
  EXPECT_LE(p21, 0.05);
  EXPECT_GT(p22, 0.05);
}

TEST(GateStats, MannWhitneyWithTiesUsesTheCorrectedNormalApproximation) {
  const RankTestResult r = mannWhitneyGreater({1, 2, 2, 3, 3, 3, 4, 5, 5, 6}, {1, 1, 2, 2, 3, 3, 4, 4, 4});
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 56.5);
  EXPECT_NEAR(r.p_value, 0.17972450678697749, 1e-9);
  EXPECT_DOUBLE_EQ(mannWhitneyGreater({2, 2}, {2, 2}).p_value, 1.0);
  EXPECT_DOUBLE_EQ(mannWhitneyGreater({}, {1}).p_value, 1.0);
}

TEST(GateStats, FisherMatchesExactHypergeometricSums) {
  EXPECT_NEAR(fisherExactGreater(7, 20, 2, 22), 0.046752193093656511, 1e-10);
  EXPECT_NEAR(fisherExactGreater(3, 240, 0, 240), 0.12421711899791232, 1e-10);
  EXPECT_NEAR(fisherExactGreater(40, 240, 4, 240), 1.9951046165424601e-09, 1e-15);
  EXPECT_DOUBLE_EQ(fisherExactGreater(0, 10, 5, 10), 1.0);
  EXPECT_DOUBLE_EQ(fisherExactGreater(10, 10, 10, 10), 1.0);
  EXPECT_THROW(fisherExactGreater(11, 10, 0, 10), std::invalid_argument);
  EXPECT_THROW(fisherExactGreater(1, kMaxFisherTrials + 1, 0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace leash::experiments
