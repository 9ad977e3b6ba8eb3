#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "leash/metrics/runtime_metrics.h"

namespace leash::metrics {
namespace {

TEST(RuntimeSummary, PercentilesInMilliseconds) {
  const RuntimeSummary s = runtimeSummary({0.004, 0.001, 0.003, 0.002});
  EXPECT_EQ(s.calls, 4);
  EXPECT_NEAR(s.p50_ms, 2.5, 1e-12);
  EXPECT_NEAR(s.p95_ms, 3.85, 1e-12);
  EXPECT_NEAR(s.max_ms, 4.0, 1e-12);
  EXPECT_NEAR(s.mean_ms, 2.5, 1e-12);
  const auto named = toNamedValues(s, "aoa");
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named[0].first, "runtime_aoa_p50_ms");
  EXPECT_EQ(named[1].first, "runtime_aoa_p95_ms");
  EXPECT_EQ(named[2].first, "runtime_aoa_max_ms");
  EXPECT_NEAR(named[1].second, 3.85, 1e-12);
}

TEST(RuntimeSummary, NoCallsAndBadInput) {
  const RuntimeSummary s = runtimeSummary({});
  EXPECT_EQ(s.calls, 0);
  EXPECT_TRUE(std::isnan(s.p50_ms) && std::isnan(s.p95_ms) && std::isnan(s.max_ms) && std::isnan(s.mean_ms));
  try {
    runtimeSummary({0.1, -0.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "runtimeSummary: per_call_seconds[1] must be finite and >= 0, got -0.5");
  }
}

TEST(RealtimeFactor, RecordedSecondsPerCpuSecond) {
  EXPECT_DOUBLE_EQ(realtimeFactor(60.0, 1.5), 40.0);
  EXPECT_TRUE(std::isnan(realtimeFactor(60.0, 0.0)));
  try {
    realtimeFactor(1.0, -1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "realtimeFactor: cpu_s must be finite and >= 0, got -1");
  }
}

}  // namespace
}  // namespace leash::metrics
