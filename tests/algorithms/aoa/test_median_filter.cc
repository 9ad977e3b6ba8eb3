#include <gtest/gtest.h>

#include "leash/aoa/median_filter.h"
#include "leash/core/angles.h"

namespace leash::aoa {
namespace {

double pushDeg(CircularMedianFilter& f, double deg) { return rad2deg(f.push(deg2rad(deg))); }

TEST(CircularMedianFilter, WorksAcrossTheWrap) {
  CircularMedianFilter f(3);
  pushDeg(f, 179);
  pushDeg(f, -179);
  EXPECT_NEAR(pushDeg(f, 178), 179.0, 1e-9);
  // A linear median of {-179, 178, -178} would give 178; on the circle the middle one is -179.
  EXPECT_NEAR(pushDeg(f, -178), -179.0, 1e-9);
}

TEST(CircularMedianFilter, RejectsASingleOutlierAndSlidesItsWindow) {
  CircularMedianFilter f(3);
  EXPECT_NEAR(pushDeg(f, 10), 10, 1e-9);
  pushDeg(f, 12);
  EXPECT_NEAR(pushDeg(f, -150), 10, 1e-9);  // {10, 12, -150}
  EXPECT_NEAR(pushDeg(f, 11), 11, 1e-9);    // {12, -150, 11}
  EXPECT_NEAR(pushDeg(f, 13), 11, 1e-9);    // {-150, 11, 13}
  EXPECT_NEAR(pushDeg(f, 14), 13, 1e-9);    // {11, 13, 14}
}

TEST(CircularMedianFilter, PartialWindowTiesAndReset) {
  CircularMedianFilter f(3);
  EXPECT_NEAR(pushDeg(f, 30), 30, 1e-9);
  EXPECT_NEAR(pushDeg(f, 40), 40, 1e-9);  // two samples tie: the most recent wins
  f.reset();
  EXPECT_NEAR(pushDeg(f, -90), -90, 1e-9);
  CircularMedianFilter one(1);
  EXPECT_NEAR(pushDeg(one, 200), -160, 1e-9);  // output wrapped to [-180, 180)
  EXPECT_THROW(CircularMedianFilter(0), std::invalid_argument);
  EXPECT_EQ(CircularMedianFilter().window(), 3);
}

}  // namespace
}  // namespace leash::aoa
