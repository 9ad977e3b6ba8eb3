#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "expect_error.h"

#include "leash/metrics/seed_stats.h"

namespace leash::metrics {
namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

using test_util::expectInvalidArgument;

// Expected values are numpy.percentile(v, q) (method "linear"), worked out by hand:
// h = (n - 1) q / 100, v[floor h] + frac(h) (v[floor h + 1] - v[floor h]).
TEST(Percentile, MatchesNumpyLinearOnHandArrays) {
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(percentile(v, 95), 3.85);  // h = 2.85
  EXPECT_DOUBLE_EQ(percentile(v, 50), 2.5);   // h = 1.5
  EXPECT_DOUBLE_EQ(percentile(v, 25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2}, 50), 2.0);                 // sorted first
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2}, 90), 2.8);                 // h = 1.8
  EXPECT_DOUBLE_EQ(percentile({10, 20, 30, 40, 50}, 95), 48.0);     // h = 3.8
  EXPECT_DOUBLE_EQ(percentile({-5, 7, 7, 100}, 10), -5 + 0.3 * 12);  // h = 0.3
  EXPECT_DOUBLE_EQ(percentile({5}, 37), 5.0);
}

TEST(Percentile, RejectsBadInput) {
  expectInvalidArgument([] { percentile({}, 50); }, "percentile: empty input");
  expectInvalidArgument([] { percentile({1, kNoValue}, 50); }, "percentile: input contains NaN");
  expectInvalidArgument([] { percentile({1, 2}, 101); }, "percentile: q must be in [0, 100], got 101");
  expectInvalidArgument([] { percentile({1, 2}, -0.5); }, "percentile: q must be in [0, 100], got -0.5");
}

TEST(StudentT, QuantilesMatchTables) {
  EXPECT_NEAR(studentT975(1), 12.706205, 1e-6);
  EXPECT_NEAR(studentT975(4), 2.776445, 1e-6);
  EXPECT_NEAR(studentT975(30), 2.042272, 1e-6);
  expectInvalidArgument([] { studentT975(0); }, "studentT975: dof must be >= 1, got 0");
}

TEST(SummarizeSeeds, FiveSeeds) {
  const SeedStats s = summarizeSeeds({1.0, 2.0, 3.0, 4.0, 5.0});
  ASSERT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(*s.mean, 3.0);
  EXPECT_DOUBLE_EQ(*s.std, std::sqrt(10.0 / 4.0));  // sample std, n - 1
  EXPECT_DOUBLE_EQ(*s.median, 3.0);
  EXPECT_DOUBLE_EQ(*s.p95, 4.8);
  EXPECT_DOUBLE_EQ(*s.min, 1.0);
  EXPECT_DOUBLE_EQ(*s.max, 5.0);
  // mean +- t(0.975, 4) std / sqrt(5) = 3 +- 2.776445 * 1.5811388 / 2.2360680 = 3 +- 1.963243.
  EXPECT_NEAR(*s.ci95_lo, 3.0 - 1.963243, 2e-6);
  EXPECT_NEAR(*s.ci95_hi, 3.0 + 1.963243, 2e-6);
  ASSERT_EQ(s.values.size(), 5u);
  EXPECT_EQ(*s.values[3], 4.0);
}

TEST(SummarizeSeeds, EvenCountMedianAndUnsortedInput) {
  const SeedStats s = summarizeSeeds({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(*s.median, 2.5);
  EXPECT_DOUBLE_EQ(*s.p95, 3.85);
  EXPECT_EQ(*s.values[0], 4.0);  // input order is kept
}

TEST(SummarizeSeeds, FailedAndUndefinedSeedsAreSkippedButKeptInPlace) {
  const double inf = std::numeric_limits<double>::infinity();
  const SeedStats s = summarizeSeeds({2.0, std::nullopt, kNoValue, 4.0, inf});
  ASSERT_EQ(s.n, 2);
  ASSERT_EQ(s.values.size(), 5u);
  EXPECT_EQ(s.values[0], std::optional<double>(2.0));
  EXPECT_FALSE(s.values[1].has_value());
  EXPECT_FALSE(s.values[2].has_value());
  EXPECT_EQ(s.values[3], std::optional<double>(4.0));
  EXPECT_FALSE(s.values[4].has_value());
  EXPECT_DOUBLE_EQ(*s.mean, 3.0);
  EXPECT_DOUBLE_EQ(*s.std, std::sqrt(2.0));
  // t(0.975, 1) = 12.706205; half width = 12.706205 * sqrt(2) / sqrt(2).
  EXPECT_NEAR(*s.ci95_lo, 3.0 - 12.706205, 1e-6);
  EXPECT_NEAR(*s.ci95_hi, 3.0 + 12.706205, 1e-6);
}

TEST(SummarizeSeeds, NoDefinedValue) {
  const SeedStats empty = summarizeSeeds({});
  EXPECT_EQ(empty.n, 0);
  EXPECT_TRUE(empty.values.empty());
  const SeedStats s = summarizeSeeds({std::nullopt, kNoValue});
  EXPECT_EQ(s.n, 0);
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_FALSE(s.values[0] || s.values[1]);
  for (const auto& stat : {s.mean, s.std, s.median, s.p95, s.min, s.max, s.ci95_lo, s.ci95_hi}) {
    EXPECT_FALSE(stat.has_value());
  }
  EXPECT_FALSE(headline(s, Aggregation::kSum).has_value());
}

TEST(SummarizeSeeds, OneValue) {
  const SeedStats s = summarizeSeeds({std::nullopt, 7.5});
  EXPECT_EQ(s.n, 1);
  EXPECT_EQ(*s.mean, 7.5);
  EXPECT_EQ(*s.median, 7.5);
  EXPECT_EQ(*s.p95, 7.5);
  EXPECT_EQ(*s.min, 7.5);
  EXPECT_EQ(*s.max, 7.5);
  EXPECT_FALSE(s.std.has_value());
  EXPECT_FALSE(s.ci95_lo.has_value());
  EXPECT_FALSE(s.ci95_hi.has_value());
}

TEST(SummarizeSeeds, ConstantValuesGiveZeroWidthInterval) {
  const SeedStats s = summarizeSeeds({0.25, 0.25, 0.25});
  EXPECT_EQ(*s.std, 0.0);
  EXPECT_EQ(*s.ci95_lo, 0.25);
  EXPECT_EQ(*s.ci95_hi, 0.25);
}

// Wilson's score interval against published values: 5 of 10 gives [0.2366, 0.7634] (Newcombe 1998,
// table I), 0 of 20 an upper limit of z^2 / (n + z^2) = 0.16113; the others from the closed form.
TEST(Wilson, MatchesPublishedValues) {
  auto expectInterval = [](double p, int n, double lo, double hi) {
    const auto [l, h] = wilsonInterval95(p, n);
    EXPECT_NEAR(l, lo, 1e-6) << p << " of " << n;
    EXPECT_NEAR(h, hi, 1e-6) << p << " of " << n;
  };
  expectInterval(0.5, 10, 0.2365931, 0.7634069);
  expectInterval(0.0, 20, 0.0, 0.1611252);
  expectInterval(1.0, 1, 0.2065493, 1.0);
  expectInterval(0.9, 20, 0.6989664, 0.9721335);
  expectInvalidArgument([] { wilsonInterval95(1.5, 3); }, "wilsonInterval95: p must be in [0, 1], got 1.5");
  expectInvalidArgument([] { wilsonInterval95(0.5, 0); }, "wilsonInterval95: n must be >= 1, got 0");
}

// The regression of the Student-t interval on rates: an outlier rate of 1.25 % over 20 seeds, mostly 0,
// gave [-0.179, 2.68] %; Wilson's stays in [0, 1].
TEST(SummarizeSeeds, RatesGetWilsonsIntervalInsideZeroOne) {
  std::vector<std::optional<double>> rates(20, 0.0);
  rates[3] = 0.15;
  rates[7] = 0.10;
  const SeedStats t = summarizeSeeds(rates);
  ASSERT_TRUE(t.ci95_lo);
  EXPECT_LT(*t.ci95_lo, 0.0);  // the normal model leaves [0, 1]
  const SeedStats w = summarizeSeeds(rates, Interval::kWilson);
  EXPECT_DOUBLE_EQ(*w.mean, 0.0125);
  EXPECT_NEAR(*w.ci95_lo, 0.0007227, 1e-6);
  EXPECT_NEAR(*w.ci95_hi, 0.1813744, 1e-6);
  EXPECT_EQ(*w.std, *t.std);  // only the interval differs
  const SeedStats one = summarizeSeeds({1.0}, Interval::kWilson);
  EXPECT_NEAR(*one.ci95_lo, 0.2065493, 1e-6);  // defined with one seed, unlike Student t
  expectInvalidArgument([] { summarizeSeeds({0.5, 1.2}, Interval::kWilson); },
                        "summarizeSeeds: a rate must be in [0, 1], got 1.2");
}

TEST(SummarizeSeeds, IntervalForFollowsTheRegistryUnit) {
  MetricInfo rate;
  rate.unit = kFractionUnit;
  MetricInfo ratio;
  ratio.unit = "ratio";
  EXPECT_EQ(intervalFor(rate), Interval::kWilson);
  EXPECT_EQ(intervalFor(ratio), Interval::kStudentT);
}

TEST(Headline, EachAggregation) {
  const SeedStats s = summarizeSeeds({3.0, std::nullopt, 1.0, 8.0});
  EXPECT_DOUBLE_EQ(*headline(s, Aggregation::kMean), 4.0);
  EXPECT_DOUBLE_EQ(*headline(s, Aggregation::kMedian), 3.0);
  EXPECT_DOUBLE_EQ(*headline(s, Aggregation::kMax), 8.0);
  EXPECT_DOUBLE_EQ(*headline(s, Aggregation::kMin), 1.0);
  EXPECT_DOUBLE_EQ(*headline(s, Aggregation::kSum), 12.0);
}

}  // namespace
}  // namespace leash::metrics
