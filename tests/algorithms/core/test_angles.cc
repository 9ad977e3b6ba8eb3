#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/aoa_sensor.h"

namespace leash {
namespace {

TEST(Angles, WrapToPiRange) {
  EXPECT_DOUBLE_EQ(wrapToPi(0.0), 0.0);
  EXPECT_NEAR(wrapToPi(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrapToPi(-kPi / 2 - kTwoPi), -kPi / 2, 1e-12);
  EXPECT_NEAR(angleDiff(deg2rad(1), deg2rad(359)), deg2rad(2), 1e-12);
  EXPECT_NEAR(wrapTo2Pi(-kPi / 2), 1.5 * kPi, 1e-12);
  EXPECT_NEAR(wrapTo180(190.0), -170.0, 1e-9);
}

TEST(ArrayGeometry, PaperArrayRadiusFromHalfWavelengthSpacing) {
  const double lambda = kSpeedOfLight / 2.4e9;
  const double r = ArrayGeometry::ucaRadiusForSpacing(8, lambda / 2);
  EXPECT_NEAR(r, 0.0817, 5e-4);  // reference/aoa.md: r = 0.0817 m at 2.4 GHz
  const ArrayGeometry g = ArrayGeometry::uniformCircular(8, r);
  ASSERT_EQ(g.p_AE.size(), 9u);
  EXPECT_EQ(g.reference_element, 8);
  EXPECT_NEAR((g.p_AE[1] - g.p_AE[0]).norm(), lambda / 2, 1e-12);
  EXPECT_NEAR(g.ringRadius(), r, 1e-12);
  EXPECT_NEAR(g.p_AE[2].y(), r, 1e-12);  // element 2 at 90 deg: counter-clockwise order
  EXPECT_THROW(ArrayGeometry::uniformCircular(2, r), std::invalid_argument);
}

TEST(TdmSchedule, ValidateNamesTheField) {
  TdmSchedule s;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.cycleSamples(), 8192);
  s.settle_samples = 1024;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "settle_samples: expected an integer in [0, slot_samples), got 1024");
  }
}

}  // namespace
}  // namespace leash
