#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "leash/core/rng.h"

namespace leash {
namespace {

TEST(Rng, SameSeedAndNameGiveSameStream) {
  Rng a(7, "rf/noise"), b(7, "rf/noise");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.nextU64(), b.nextU64());
}

TEST(Rng, DifferentNamesOrSeedsGiveDifferentStreams) {
  Rng a(7, "rf/noise"), b(7, "rf/hardware"), c(8, "rf/noise");
  EXPECT_NE(a.nextU64(), b.nextU64());
  Rng a2(7, "rf/noise");
  EXPECT_NE(a2.nextU64(), c.nextU64());
}

TEST(Rng, ChildIsTheNamedStream) {
  Rng parent(3, "people");
  Rng child = parent.child("4");
  Rng direct(3, "people/4");
  for (int i = 0; i < 10; ++i) ASSERT_EQ(child.nextU64(), direct.nextU64());
}

TEST(Rng, CopyContinuesTheSameStream) {
  Rng a(1, "x");
  a.normal();
  Rng b = a;
  for (int i = 0; i < 10; ++i) ASSERT_EQ(a.normal(), b.normal());
  EXPECT_EQ(b.name(), "x");
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(42, "moments");
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(Rng, ComplexNormalHasRequestedPower) {
  Rng r(5, "cn");
  double p = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) p += std::norm(r.complexNormal(4.0));
  EXPECT_NEAR(p / n, 4.0, 0.06);
}

TEST(Rng, UniformIntCoversInclusiveRange) {
  Rng r(9, "ints");
  std::set<std::int64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const auto v = r.uniformInt(-2, 2);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 2);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_THROW(r.uniformInt(3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace leash
