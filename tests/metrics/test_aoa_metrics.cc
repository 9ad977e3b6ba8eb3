#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "expect_error.h"

#include "leash/core/angles.h"
#include "leash/metrics/aoa_metrics.h"

namespace leash::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> rad(const std::vector<double>& deg) {
  std::vector<double> out;
  for (double d : deg) out.push_back(deg2rad(d));
  return out;
}

using test_util::expectInvalidArgument;

TEST(AoaErrorSummary, ErrorsWrapAcrossPlusMinus180) {
  const AoaErrorSummary a = aoaErrorSummary(rad({179}), rad({-179}));
  EXPECT_NEAR(a.error_mean_deg, -2.0, 1e-9);
  const AoaErrorSummary b = aoaErrorSummary(rad({-179}), rad({179}));
  EXPECT_NEAR(b.error_mean_deg, 2.0, 1e-9);
  const AoaErrorSummary c = aoaErrorSummary(rad({350}), rad({10}));  // bearings beyond 180 wrap too
  EXPECT_NEAR(c.error_mean_deg, -20.0, 1e-9);
  const AoaErrorSummary d = aoaErrorSummary(rad({180}), rad({0}));  // [-180, 180): exactly opposite is -180
  EXPECT_NEAR(d.error_mean_deg, -180.0, 1e-9);
  EXPECT_NEAR(d.abs_error_mean_deg, 180.0, 1e-9);
}

// Errors {-2, 2, 10, 0, 45} deg: every statistic by hand.
TEST(AoaErrorSummary, StatisticsOfHandErrors) {
  const AoaErrorSummary s = aoaErrorSummary(rad({179, -179, 10, 0, 45}), rad({-179, 179, 0, 0, 0}));
  EXPECT_EQ(s.estimates, 5);
  EXPECT_DOUBLE_EQ(s.valid_rate, 1.0);
  EXPECT_NEAR(s.error_mean_deg, 55.0 / 5.0, 1e-9);
  // deviations from 11: -13, -9, -1, -11, 34 -> 1528 / 4 = 382.
  EXPECT_NEAR(s.error_std_deg, std::sqrt(382.0), 1e-9);
  EXPECT_NEAR(s.abs_error_mean_deg, 59.0 / 5.0, 1e-9);
  EXPECT_NEAR(s.abs_error_median_deg, 2.0, 1e-9);        // {0, 2, 2, 10, 45}
  EXPECT_NEAR(s.abs_error_p95_deg, 10.0 + 0.8 * 35.0, 1e-9);  // h = 3.8
  EXPECT_NEAR(s.rmse_deg, std::sqrt((4.0 + 4.0 + 100.0 + 0.0 + 2025.0) / 5.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.outlier_rate, 0.2);  // only 45 deg is above 20 deg
}

// (An error of exactly 20 deg is not testable: the radian round trip through wrapToPi moves it by ~1e-14.)
TEST(AoaErrorSummary, OutlierThresholdIsConfigurable) {
  const auto est = rad({19.999, -20.001, 5, 30});
  const auto truth = rad({0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(aoaErrorSummary(est, truth).outlier_rate, 0.5);  // 20.001 and 30
  EXPECT_DOUBLE_EQ(aoaErrorSummary(est, truth, 4.0).outlier_rate, 1.0);
  EXPECT_DOUBLE_EQ(aoaErrorSummary(est, truth, 25.0).outlier_rate, 0.25);
}

TEST(AoaErrorSummary, InvalidEstimatesLowerTheValidRateOnly) {
  const AoaErrorSummary s = aoaErrorSummary(rad({kNaN, 3, -3, kNaN}), rad({0, 0, 0, 0}));
  EXPECT_EQ(s.estimates, 4);
  EXPECT_DOUBLE_EQ(s.valid_rate, 0.5);
  EXPECT_NEAR(s.error_mean_deg, 0.0, 1e-12);
  EXPECT_NEAR(s.rmse_deg, 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.outlier_rate, 0.0);

  const AoaErrorSummary none = aoaErrorSummary({kNaN}, {0.0});
  EXPECT_DOUBLE_EQ(none.valid_rate, 0.0);
  EXPECT_TRUE(std::isnan(none.rmse_deg));
  EXPECT_TRUE(std::isnan(none.outlier_rate));
  const AoaErrorSummary one = aoaErrorSummary(rad({1}), rad({0}));
  EXPECT_TRUE(std::isnan(one.error_std_deg));  // sample std undefined for one value
  EXPECT_TRUE(std::isnan(aoaErrorSummary({}, {}).valid_rate));
}

TEST(AoaErrorSummary, RejectsBadInput) {
  expectInvalidArgument([] { aoaErrorSummary({0, 0, 0}, {0, 0, 0, 0}); },
                        "aoaErrorSummary: 3 estimates but 4 truth values");
  expectInvalidArgument([] { aoaErrorSummary({0, 0}, {0, kNaN}); }, "aoaErrorSummary: truth_rad[1] is not finite");
  expectInvalidArgument([] { aoaErrorSummary({0}, {0}, 0.0); },
                        "aoaErrorSummary: outlier_threshold_deg must be in (0, 180], got 0");
}

TEST(AoaErrorSummary, NamedValuesUseRegistryNames) {
  const AoaErrorSummary s = aoaErrorSummary(rad({1, 2}), rad({0, 0}));
  const auto named = toNamedValues(s);
  ASSERT_EQ(named.size(), 9u);
  EXPECT_EQ(named[0].first, "aoa_error_mean_deg");
  EXPECT_DOUBLE_EQ(named[0].second, s.error_mean_deg);
  EXPECT_EQ(named[5].first, "aoa_rmse_deg");
  EXPECT_DOUBLE_EQ(named[5].second, s.rmse_deg);
  EXPECT_EQ(named[8].first, "aoa_estimates");
  EXPECT_DOUBLE_EQ(named[8].second, 2.0);
}

TEST(AoaBiasFloor, MeanAndMaxOfAbsoluteErrorOverTheCircle) {
  const std::vector<double> truth = fullCircleBearingsRad(8);
  ASSERT_EQ(truth.size(), 8u);
  EXPECT_NEAR(truth[2], kPi / 2, 1e-15);
  // A bias repeating every 45 deg: +1, -1.5, +0.5, ... deg.
  const std::vector<double> bias_deg{1, -1.5, 0.5, 0, 1, -1.5, 0.5, 0};
  std::vector<double> est;
  for (std::size_t i = 0; i < truth.size(); ++i) est.push_back(truth[i] + deg2rad(bias_deg[i]));
  const AoaBiasFloor f = aoaBiasFloor(est, truth);
  EXPECT_NEAR(f.mean_deg, 6.0 / 8.0, 1e-9);
  EXPECT_NEAR(f.max_deg, 1.5, 1e-9);
  const auto named = toNamedValues(f);
  EXPECT_EQ(named[0].first, "aoa_bias_floor_mean_deg");
  EXPECT_EQ(named[1].first, "aoa_bias_floor_max_deg");
  expectInvalidArgument([] { fullCircleBearingsRad(0); }, "fullCircleBearingsRad: count must be >= 1, got 0");
}

}  // namespace
}  // namespace leash::metrics

namespace leash::metrics {
namespace {

// The regression: the aoa kind used to score only the valid estimates and then report the scored
// count as aoa_estimates and a valid rate of 1. Four calls, one invalid, one without truth.
TEST(AoaScore, InvalidEstimatesLowerTheValidRateAndAreNotScored) {
  AoaScore score(20.0);
  score.add(true, deg2rad(12), deg2rad(10));       // error 2
  score.add(false, deg2rad(100), deg2rad(10));     // invalid: its bearing is ignored
  score.add(true, deg2rad(40), deg2rad(10));       // error 30, an outlier
  score.add(true, deg2rad(10), kNaN);              // valid, truth unknown: not scored
  EXPECT_EQ(score.calls(), 4);
  EXPECT_EQ(score.scored(), 2);
  const auto values = score.toNamedValues();
  std::map<std::string, double> m(values.begin(), values.end());
  EXPECT_EQ(m.at("aoa_estimates"), 4.0);
  EXPECT_DOUBLE_EQ(m.at("aoa_valid_rate"), 0.75);
  EXPECT_DOUBLE_EQ(m.at("aoa_error_mean_deg"), 16.0);
  EXPECT_DOUBLE_EQ(m.at("aoa_outlier_rate"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("aoa_abs_error_p95_deg"), 2.0 + 0.95 * 28.0);
}

TEST(AoaScore, WithoutTruthOnlyCountsAreReported) {
  AoaScore score;
  score.add(true, 0.1, kNaN);
  score.add(false, 0.0, kNaN);
  const auto values = score.toNamedValues();
  std::map<std::string, double> m(values.begin(), values.end());
  EXPECT_EQ(m.size(), 2u);
  EXPECT_EQ(m.at("aoa_estimates"), 2.0);
  EXPECT_DOUBLE_EQ(m.at("aoa_valid_rate"), 0.5);
  EXPECT_EQ(AoaScore().toNamedValues().size(), 1u);  // no call: aoa_estimates 0 only
  expectInvalidArgument([] { AoaScore bad(0.0); }, "aoaErrorSummary: outlier_threshold_deg must be in (0, 180], got 0");
}

TEST(AoaCandidateScore, AHitOnAnyCandidateWithin10DegCountsAndMovingTheTruthOutMisses) {
  AoaCandidateScore s;
  EXPECT_TRUE(s.toNamedValues().empty());
  const std::vector<double> c = rad({40, -100, 175});
  s.add(c.data(), 3, deg2rad(-91));  // second candidate, 9 deg
  s.add(c.data(), 3, deg2rad(-174));  // third candidate across the wrap, 11 deg: miss
  s.add(c.data(), 3, deg2rad(-176));  // 9 deg across the wrap: hit
  s.add(c.data(), 1, deg2rad(-100));  // only the first candidate counts: miss
  s.add(c.data(), 3, kNaN);           // no truth: not scored
  s.add(c.data(), 0, deg2rad(40));    // a valid call without candidates: miss
  EXPECT_EQ(s.scored(), 5);
  EXPECT_NEAR(s.hitRate(), 2.0 / 5.0, 1e-12);
  const auto named = s.toNamedValues();
  ASSERT_EQ(named.size(), 1u);
  EXPECT_EQ(named[0].first, "aoa_candidate_hit_rate");
  EXPECT_NEAR(named[0].second, 0.4, 1e-12);
  AoaCandidateScore wide(12.0);
  wide.add(c.data(), 3, deg2rad(-174));
  EXPECT_EQ(wide.hitRate(), 1.0);
  const double nan_candidate[] = {kNaN};
  wide.add(nan_candidate, 1, 0.0);
  EXPECT_EQ(wide.hitRate(), 0.5);
  expectInvalidArgument([] { AoaCandidateScore bad(0.0); }, "AoaCandidateScore: hit_threshold_deg must be in (0, 180], got 0");
}

TEST(AoaElevationScore, MagnitudesAreComparedAndOnlyFinitePairsScored) {
  AoaElevationScore s;
  EXPECT_TRUE(s.toNamedValues().empty());
  s.add(deg2rad(12), deg2rad(10));   // 2
  s.add(deg2rad(18), deg2rad(-20));  // |18| - |-20|: 2
  s.add(deg2rad(0), deg2rad(6));     // 6
  s.add(kNaN, deg2rad(6));           // in-plane estimator: not scored
  s.add(deg2rad(3), kNaN);           // no truth: not scored
  s.add(deg2rad(30), deg2rad(10));   // 20
  EXPECT_EQ(s.scored(), 4);
  const auto named = s.toNamedValues();
  const std::map<std::string, double> m(named.begin(), named.end());
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m.at("aoa_elevation_abs_error_mean_deg"), 7.5, 1e-9);
  // {2, 2, 6, 20}: h = 3 * 0.95 = 2.85, 6 + 0.85 * 14 = 17.9
  EXPECT_NEAR(m.at("aoa_elevation_abs_error_p95_deg"), 17.9, 1e-9);
}

}  // namespace
}  // namespace leash::metrics
