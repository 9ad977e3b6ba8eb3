#include <cmath>
#include <gtest/gtest.h>

#include "leash/core/params.h"

namespace leash {
namespace {

struct Inner {
  double gain_db = 0.0;
  std::vector<double> taps{0.5};
  template <class V>
  void visit(V& v) {
    v.field("gain_db", gain_db, "gain [dB]", params::inRange(-10, 10));
    v.field("taps", taps, "filter taps", params::inRange(0, 1));
  }
  void validate() const { params::checkFields(*this); }
};

struct Outer {
  int count = 3;
  double rate_hz = 5.0;
  Inner inner;
  std::vector<Inner> list{Inner{}, Inner{}};
  template <class V>
  void visit(V& v) {
    v.field("count", count, "how many", params::atLeast(1));
    v.field("rate_hz", rate_hz, "rate [Hz]", params::greaterThan(0));
    v.field("inner", inner, "nested");
    v.field("list", list, "nested list");
  }
  void validate() const { params::checkFields(*this); }
};

std::string errorOf(const Outer& o) {
  try {
    o.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, DefaultsAreValid) {
  const Outer o;
  EXPECT_EQ(errorOf(o), "");
}

TEST(Params, BoundsMessagesNameFieldAndValue) {
  Outer o;
  o.count = 0;
  EXPECT_EQ(errorOf(o), "count: expected an integer >= 1, got 0");
  o = Outer();
  o.rate_hz = 0;
  EXPECT_EQ(errorOf(o), "rate_hz: expected a number > 0, got 0");
  o = Outer();
  o.inner.gain_db = 12.5;
  EXPECT_EQ(errorOf(o), "inner.gain_db: expected a number in [-10, 10], got 12.5");
  o = Outer();
  o.list[1].taps = {0.2, 1.5};
  EXPECT_EQ(errorOf(o), "list[1].taps[1]: expected a number in [0, 1], got 1.5");
}

TEST(Params, NanIsRejected) {
  Outer o;
  o.rate_hz = std::nan("");
  EXPECT_EQ(errorOf(o), "rate_hz: expected a number > 0, got nan");
}

TEST(Params, FormatNumberRoundTrips) {
  EXPECT_EQ(params::formatNumber(0.1), "0.1");
  EXPECT_EQ(params::formatNumber(2.44e9), "2.44e+09");
  EXPECT_EQ(params::formatNumber(-3), "-3");
}

}  // namespace
}  // namespace leash
