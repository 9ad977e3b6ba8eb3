#include <algorithm>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "expect_error.h"

#include "leash/metrics/aoa_metrics.h"
#include "leash/metrics/follow_metrics.h"
#include "leash/metrics/registry.h"
#include "leash/metrics/scene_metrics.h"
#include "leash/metrics/runtime_metrics.h"
#include "leash/metrics/tracking_metrics.h"

namespace leash::metrics {
namespace {

using test_util::expectInvalidArgument;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

TEST(Registry, EveryNameIsSnakeCaseWithItsUnitLast) {
  const std::regex pattern("^[a-z][a-z0-9_]*$");
  // m/s^3: jerk_rms only, a name the navigation issue fixes without its unit.
  const std::set<std::string> units{"deg", "ratio", kFractionUnit, "ms", "count", "dB", "x", "m", "s", "cores", "m/s^3"};
  const MetricRegistry r = defaultRegistry();
  ASSERT_FALSE(r.all().empty());
  for (const MetricInfo& m : r.all()) {
    EXPECT_TRUE(std::regex_match(m.name, pattern)) << m.name;
    EXPECT_EQ(units.count(m.unit), 1u) << m.name << ": " << m.unit;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_FALSE(m.family.empty()) << m.name;
    EXPECT_GE(m.gate_tolerance, 0.0) << m.name;
    EXPECT_GE(m.gate_abs_tolerance, 0.0) << m.name;
    if (m.unit == "deg") {
      EXPECT_TRUE(endsWith(m.name, "_deg")) << m.name;
    }
    if (m.unit == "ms") {
      EXPECT_TRUE(endsWith(m.name, "_ms")) << m.name;
    }
    if (m.unit == "m") {
      EXPECT_TRUE(endsWith(m.name, "_m")) << m.name;
    }
    if (m.unit == "m/s^3") {
      EXPECT_EQ(m.name, "jerk_rms");
    }
    if (m.unit == "dB") {
      EXPECT_TRUE(endsWith(m.name, "_db")) << m.name;
    }
    EXPECT_EQ(m.runtime, m.family == "runtime") << m.name;
    // Every rate is a fraction (a share in [0, 1]); so is `success`, a per-seed 0/1 outcome.
    if (endsWith(m.name, "_rate")) {
      EXPECT_TRUE(m.isFraction()) << m.name << ": " << m.unit;
    }
    if (m.unit == "s") {
      EXPECT_TRUE(endsWith(m.name, "_s")) << m.name;
    }
    ASSERT_TRUE(r.find(m.name)) << m.name;
    EXPECT_EQ(r.find(m.name)->description, m.description);
  }
  EXPECT_FALSE(r.find("no_such_metric"));
}

TEST(Registry, HoldsExactlyTheAoaRuntimeAndSimMetrics) {
  std::vector<std::string> expected{
      "aoa_error_mean_deg",      "aoa_error_std_deg",      "aoa_abs_error_mean_deg", "aoa_abs_error_median_deg",
      "aoa_abs_error_p95_deg",   "aoa_rmse_deg",           "aoa_outlier_rate",       "aoa_valid_rate",
      "aoa_candidate_hit_rate",  "aoa_elevation_abs_error_mean_deg", "aoa_elevation_abs_error_p95_deg",
      "aoa_crb_deg",             "aoa_rmse_over_crb",      "aoa_bias_floor_mean_deg", "aoa_bias_floor_max_deg",
      "aoa_snapshots",           "aoa_snapshot_snr_db",    "aoa_estimates",          "aoa_realtime_factor"};
  expected.push_back("realtime_factor");
  expected.push_back("runtime_sim_step_mean_ms");
  for (const auto& n : SceneStatistics::names()) expected.push_back(n);
  for (const auto& n : FollowStatistics::names())
    if (std::find(expected.begin(), expected.end(), n) == expected.end()) expected.push_back(n);
  expected.push_back("runtime_pipeline_cores");
  expected.push_back("obstacle_cells_mean");
  expected.push_back("runtime_navigation_cores");
  for (const auto& n : TrackingStatistics::names()) expected.push_back(n);
  for (const auto& n : TrackSegments::names()) expected.push_back(n);
  const MetricRegistry r = defaultRegistry();
  std::vector<std::string> names;
  for (const MetricInfo& m : r.all()) names.push_back(m.name);
  EXPECT_EQ(names, expected);
}

// Everything the computing functions emit is registered, and every registered metric is emitted by one.
TEST(Registry, NamedValuesCoverTheRegistry) {
  std::set<std::string> emitted;
  for (const auto& kv : toNamedValues(AoaErrorSummary{}, AoaBound{1.0, 1.0, 0.0})) emitted.insert(kv.first);
  for (const auto& kv : toNamedValues(AoaBiasFloor{})) emitted.insert(kv.first);
  for (const auto& n : AoaCandidateScore::names()) emitted.insert(n);
  for (const auto& n : AoaElevationScore::names()) emitted.insert(n);
  emitted.insert("aoa_realtime_factor");  // a single value: realtimeFactor()
  emitted.insert("realtime_factor");           // single values computed by the scene kind
  emitted.insert("runtime_sim_step_mean_ms");
  for (const auto& n : SceneStatistics::names()) emitted.insert(n);
  for (const auto& n : FollowStatistics::names()) emitted.insert(n);
  emitted.insert("runtime_pipeline_cores");  // a single value computed by the follow kind
  emitted.insert("obstacle_cells_mean");     // likewise, from the planner's obstacleCellsUsed()
  for (const auto& n : TrackingStatistics::names()) emitted.insert(n);
  for (const auto& n : TrackSegments::names()) emitted.insert(n);
  emitted.insert("runtime_navigation_cores");  // likewise, from the planner's call times
  const MetricRegistry r = defaultRegistry();
  std::set<std::string> registered;
  for (const MetricInfo& m : r.all()) registered.insert(m.name);
  EXPECT_EQ(emitted, registered);
}

TEST(Registry, DirectionsAndAggregations) {
  const MetricRegistry r = defaultRegistry();
  EXPECT_EQ(r.find("aoa_abs_error_p95_deg")->better, Better::kLower);
  EXPECT_EQ(r.find("aoa_valid_rate")->better, Better::kHigher);
  EXPECT_EQ(r.find("aoa_realtime_factor")->better, Better::kHigher);
  EXPECT_EQ(r.find("aoa_error_mean_deg")->better, Better::kNone);  // signed: no preferred sign
  EXPECT_EQ(r.find("aoa_estimates")->aggregation, Aggregation::kSum);
  EXPECT_EQ(r.find("runtime_aoa_max_ms")->aggregation, Aggregation::kMax);
  EXPECT_EQ(r.find("leader_id_accuracy")->better, Better::kHigher);
  EXPECT_TRUE(r.find("leader_id_accuracy")->isFraction());
  EXPECT_EQ(r.find("wrong_lock_events")->better, Better::kLower);
  EXPECT_EQ(r.find("nees_mean")->better, Better::kNone);  // 4 (the dof) is right; neither direction is better
  // The tracker's per-update runtime: the pipeline's per-component timings, known by pattern.
  ASSERT_TRUE(r.find("runtime_tracker_p50_ms"));
  EXPECT_EQ(r.find("runtime_tracker_p95_ms")->family, "runtime");
  EXPECT_EQ(toString(Better::kLower), "lower");
  EXPECT_EQ(toString(Better::kHigher), "higher");
  EXPECT_EQ(toString(Better::kNone), "none");
  EXPECT_EQ(toString(Aggregation::kMean), "mean");
  EXPECT_EQ(toString(Aggregation::kMedian), "median");
  EXPECT_EQ(toString(Aggregation::kMax), "max");
  EXPECT_EQ(toString(Aggregation::kMin), "min");
  EXPECT_EQ(toString(Aggregation::kSum), "sum");
}

TEST(Registry, RejectsDuplicatesAndBadNames) {
  MetricRegistry r;
  registerAoaMetrics(r);
  expectInvalidArgument([&] { registerAoaMetrics(r); }, "metric \"aoa_error_mean_deg\" is already registered");
  MetricInfo m;
  m.unit = "deg";
  for (const std::string bad : {"AoaRmse", "1st_metric", "_x", "", "aoa-rmse", "aoa rmse"}) {
    m.name = bad;
    expectInvalidArgument([&] { r.add(m); },
                          "metric name \"" + bad + "\" is not snake_case (expected ^[a-z][a-z0-9_]*$)");
  }
  const std::size_t before = r.all().size();
  m.name = "planner_path_length_m";
  r.add(m);
  EXPECT_EQ(r.all().size(), before + 1);
  EXPECT_EQ(r.all().back().name, "planner_path_length_m");
}

// Per-call runtimes of any component are known without registration, under the names the
// runtime helpers build.
TEST(Registry, ComponentRuntimeMetricsAreKnownByPattern) {
  const MetricRegistry empty;
  for (const std::string component : {"aoa", "planner", "lidar", "oracle_path", "rf2"})
    for (const auto& [name, value] : toNamedValues(runtimeSummary({0.001, 0.002}), component)) {
      const auto info = empty.find(name);
      ASSERT_TRUE(info) << name;
      EXPECT_TRUE(info->runtime);
      EXPECT_EQ(info->unit, "ms");
      EXPECT_EQ(info->family, "runtime");
      EXPECT_EQ(info->better, Better::kLower);
      EXPECT_NE(info->description.find("per " + component + " call"), std::string::npos) << info->description;
    }
  EXPECT_EQ(empty.find("runtime_aoa_max_ms")->aggregation, Aggregation::kMax);
  EXPECT_EQ(empty.find("runtime_aoa_p95_ms")->aggregation, Aggregation::kMedian);
  for (const char* not_one : {"runtime_Bad_p50_ms", "runtime__p50_ms", "runtime_p50_ms", "runtime_x_p99_ms",
                              "runtime_x__p50_ms", "runtime_1x_p50_ms", "aoa_p50_ms", "runtime_x_p50_s"})
    EXPECT_FALSE(empty.find(not_one)) << not_one;
}

}  // namespace
}  // namespace leash::metrics
