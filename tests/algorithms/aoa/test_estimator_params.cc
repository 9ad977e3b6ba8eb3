#include <gtest/gtest.h>

#include <string>

#include "leash/aoa/music_estimator.h"
#include "leash/core/error.h"
#include "synth.h"

namespace leash::aoa {
namespace {

std::string validateError(const MusicParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(MusicParams, DefaultsAreThePaperMethodAndValid) {
  const MusicParams p;
  EXPECT_EQ(validateError(p), "");
  EXPECT_EQ(p.front_end, FrontEnd::kTone);
  EXPECT_EQ(p.correlation, Correlation::kCyclic);
  EXPECT_EQ(p.smoothing, Smoothing::kPhaseModeFb);
  EXPECT_EQ(p.num_modes, 3);
  EXPECT_EQ(p.snapshots_per_slot, 8);
}

TEST(MusicParams, YamlSpellings) {
  EXPECT_STREQ(params::choiceName(frontEndChoices(), FrontEnd::kProduct), "product");
  EXPECT_STREQ(params::choiceName(frontEndChoices(), FrontEnd::kTone), "tone");
  EXPECT_STREQ(params::choiceName(correlationChoices(), Correlation::kSample), "sample");
  EXPECT_STREQ(params::choiceName(correlationChoices(), Correlation::kCyclic), "cyclic");
  EXPECT_STREQ(params::choiceName(smoothingChoices(), Smoothing::kNone), "none");
  EXPECT_STREQ(params::choiceName(smoothingChoices(), Smoothing::kPhaseModeFb), "phase_mode_fb");
}

TEST(MusicParams, RangeAndCrossFieldMessages) {
  MusicParams p;
  p.snapshots_per_slot = 0;
  EXPECT_EQ(validateError(p), "snapshots_per_slot: expected an integer >= 1, got 0");
  p = MusicParams();
  p.snapshots_per_slot = 1;
  EXPECT_EQ(validateError(p), "snapshots_per_slot: correlation cyclic needs snapshots_per_slot > cyclic_lag = 1, got 1");
  p.correlation = Correlation::kSample;
  EXPECT_EQ(validateError(p), "");
  p = MusicParams();
  p.tone_search_min_hz = 5e3;
  p.tone_search_max_hz = 1e3;
  EXPECT_EQ(validateError(p), "tone_search_max_hz: expected a number > tone_search_min_hz = 5000, got 1000");
  p = MusicParams();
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

TEST(MusicParams, EveryFieldIsVisitedWithADocLine) {
  MusicParams p;
  CountFields c;
  p.visit(c);
  EXPECT_EQ(c.n, 22);
}

TEST(MusicEstimator, BuildsWithTheDefaultsAndSaysWhatItIs) {
  const SensorSetup setup = test::setupOf(test::paperConfig());
  const MusicEstimator est(MusicParams{}, setup);
  EXPECT_EQ(est.name(), "music");
  EXPECT_EQ(est.snapshotsPerSlot(), 8);
  EXPECT_EQ(est.spectrumGridRad().size(), 360u);
}

}  // namespace
}  // namespace leash::aoa
