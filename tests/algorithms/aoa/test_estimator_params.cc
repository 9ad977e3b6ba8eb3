#include <gtest/gtest.h>

#include <string>

#include "leash/aoa/estimator.h"
#include "leash/core/error.h"
#include "synth.h"

namespace leash::aoa {
namespace {

std::string validateError(const EstimatorParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorParams, DefaultsAreThePaperMethodAndValid) {
  const EstimatorParams p;
  EXPECT_EQ(validateError(p), "");
  EXPECT_EQ(p.type, "music");
  EXPECT_EQ(p.front_end, FrontEnd::kTone);
  EXPECT_EQ(p.correlation, Correlation::kCyclic);
  EXPECT_EQ(p.smoothing, Smoothing::kPhaseModeFb);
  EXPECT_EQ(p.num_modes, 3);
  EXPECT_EQ(p.snapshots_per_slot, 8);
}

TEST(EstimatorParams, YamlSpellings) {
  EXPECT_STREQ(params::choiceName(frontEndChoices(), FrontEnd::kProduct), "product");
  EXPECT_STREQ(params::choiceName(frontEndChoices(), FrontEnd::kTone), "tone");
  EXPECT_STREQ(params::choiceName(correlationChoices(), Correlation::kSample), "sample");
  EXPECT_STREQ(params::choiceName(correlationChoices(), Correlation::kCyclic), "cyclic");
  EXPECT_STREQ(params::choiceName(smoothingChoices(), Smoothing::kNone), "none");
  EXPECT_STREQ(params::choiceName(smoothingChoices(), Smoothing::kPhaseModeFb), "phase_mode_fb");
}

TEST(EstimatorParams, RangeAndCrossFieldMessages) {
  EstimatorParams p;
  p.snapshots_per_slot = 0;
  EXPECT_EQ(validateError(p), "snapshots_per_slot: expected an integer >= 1, got 0");
  p = EstimatorParams();
  p.snapshots_per_slot = 1;
  EXPECT_EQ(validateError(p), "snapshots_per_slot: correlation cyclic needs snapshots_per_slot > cyclic_lag = 1, got 1");
  p.correlation = Correlation::kSample;
  EXPECT_EQ(validateError(p), "");
  p = EstimatorParams();
  p.tone_search_min_hz = 5e3;
  p.tone_search_max_hz = 1e3;
  EXPECT_EQ(validateError(p), "tone_search_max_hz: expected a number > tone_search_min_hz = 5000, got 1000");
  p = EstimatorParams();
  p.grid_step_deg = 0;
  EXPECT_EQ(validateError(p), "grid_step_deg: expected a number in [0.01, 10], got 0");
}

class CountFields {
 public:
  template <class T>
  void field(const char*, T&, const char* doc, params::FieldOpts = {}) {
    ++n;
    EXPECT_GT(std::string(doc).size(), 10u);
  }
  template <class E>
  void choice(const char*, E&, const params::Choices<E>&, const char* doc, params::FieldOpts = {}) {
    ++n;
    EXPECT_GT(std::string(doc).size(), 10u);
  }
  int n = 0;
};

TEST(EstimatorParams, EveryFieldIsVisitedWithADocLine) {
  EstimatorParams p;
  CountFields c;
  p.visit(c);
  EXPECT_EQ(c.n, 18);
}

TEST(EstimatorRegistry, MakesMusicAndNamesTheKnownOnesForAnUnknownType) {
  EstimatorRegistry r;
  registerEstimators(r);
  r.add("zeta", "test entry", [](const EstimatorParams& p, const SensorSetup& s) -> std::unique_ptr<Estimator> {
    EstimatorParams q = p;
    q.type = "music";
    EstimatorRegistry inner;
    registerEstimators(inner);
    return inner.make(q, s);
  });
  r.add("alpha", "test entry", [](const EstimatorParams&, const SensorSetup&) { return std::unique_ptr<Estimator>(); });
  EXPECT_EQ(r.names(), (std::vector<std::string>{"alpha", "music", "zeta"}));
  const SensorSetup setup = test::setupOf(test::paperConfig());
  EstimatorParams p;
  const auto est = r.make(p, setup);
  ASSERT_NE(est, nullptr);
  EXPECT_EQ(est->name(), "music");
  EXPECT_EQ(est->spectrumGridRad().size(), 360u);
  p.type = "x";
  try {
    r.make(p, setup);
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "type: unknown estimator 'x'; known: alpha, music, zeta");
    EXPECT_EQ(e.field(), "type");
  }
  EXPECT_THROW(r.add("music", "again", nullptr), std::invalid_argument);
  EXPECT_THROW(r.description("nope"), std::invalid_argument);
  EXPECT_FALSE(r.description("music").empty());
}

}  // namespace
}  // namespace leash::aoa
