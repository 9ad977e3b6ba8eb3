#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/sim/rf_params.h"
#include "leash/sim/rf_simulator.h"

namespace leash::sim {
namespace {

std::string errorOf(const RfScenarioParams& p) {
  try {
    RfSimulator sim(p, 1);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(RfParams, DefaultsAndIdealAreValid) {
  EXPECT_EQ(errorOf(RfScenarioParams{}), "");
  EXPECT_EQ(errorOf(RfScenarioParams::ideal()), "");
}

TEST(RfParams, SwitchStrideMustVisitEveryRingElement) {
  RfScenarioParams p;
  p.receiver.switch_stride = 2;
  EXPECT_EQ(errorOf(p), "receiver.switch_stride: expected an integer sharing no factor with ring_elements (8), got 2");
  p.receiver.switch_stride = 0;
  EXPECT_EQ(errorOf(p), "receiver.switch_stride: expected an integer >= 1, got 0");
  p.receiver.switch_stride = 3;
  EXPECT_EQ(errorOf(p), "");
}

TEST(RfParams, PaperGeometry) {
  const RfScenarioParams p;
  EXPECT_NEAR(p.wavelengthM(), 0.12287, 1e-5);
  EXPECT_NEAR(p.ringRadiusM(), 0.0803, 1e-4);  // lambda / 2 spacing at 2.44 GHz (0.0817 m at 2.4 GHz)
  RfScenarioParams q;
  q.beacon.frequency_hz = 2.4e9;
  EXPECT_NEAR(q.ringRadiusM(), 0.0817, 1e-4);
}

// The ring radius quoted in the field documentation (and so in docs/spec_fields_*.md) is the one the
// code computes: one source, checked here.
struct DocOf {
  std::string name, doc;
  template <class T>
  void field(const char* n, const T&, const char* d, params::FieldOpts = {}) {
    if (name == n) doc = d;
  }
  template <class E>
  void choice(const char*, const E&, const params::Choices<E>&, const char*, params::FieldOpts = {}) {}
};

TEST(RfParams, DocumentedRingRadiusIsTheComputedOne) {
  RfScenarioParams p;
  DocOf doc{"spacing_wavelengths", ""};
  p.array.visit(doc);
  char expected[64];
  std::snprintf(expected, sizeof expected, "r = %.4f m with %d elements at %.2f GHz", p.ringRadiusM(),
                p.array.ring_elements, p.beacon.frequency_hz / 1e9);
  EXPECT_NE(doc.doc.find(expected), std::string::npos) << doc.doc << " lacks '" << expected << "'";
}

TEST(RfParams, NegativeDistance) {
  RfScenarioParams p;
  p.beacon.distance_m = -1.0;
  EXPECT_EQ(errorOf(p), "beacon.distance_m: expected a number > 0, got -1");
}

TEST(RfParams, SettleMustBeShorterThanSlot) {
  RfScenarioParams p;
  p.receiver.settle_samples = 1024;
  EXPECT_EQ(errorOf(p), "receiver.settle_samples: expected an integer < slot_samples (1024), got 1024");
}

TEST(RfParams, JitterBoundedBySlot) {
  RfScenarioParams p;
  p.receiver.slot_samples = 160;
  p.receiver.settle_samples = 16;
  p.receiver.switch_jitter_std_samples = 11;
  EXPECT_EQ(errorOf(p), "receiver.switch_jitter_std_samples: expected a number <= slot_samples / 16 (10), got 11");
}

TEST(RfParams, WallInsideTheRing) {
  RfScenarioParams p;
  p.walls.push_back(RfWallParams{});
  p.walls.push_back(RfWallParams{});
  p.walls[1].distance_m = 0.05;
  EXPECT_EQ(errorOf(p), "walls[1].distance_m: expected a number > the ring radius (0.0803 m), got 0.05");
  p.walls[1].distance_m = -0.5;
  EXPECT_EQ(errorOf(p), "walls[1].distance_m: expected a number > 0, got -0.5");
}

TEST(RfParams, ScattererRangeOrdered) {
  RfScenarioParams p;
  p.scatterers.min_distance_m = 9.0;
  EXPECT_EQ(errorOf(p), "scatterers.min_distance_m: expected a number <= max_distance_m (8), got 9");
}

TEST(RfParams, ToneInsideNyquist) {
  RfScenarioParams p;
  p.beacon.tone_offset_hz = 400e3;
  p.receiver.cfo_hz = 150e3;
  EXPECT_EQ(errorOf(p),
            "beacon.tone_offset_hz: expected |tone_offset_hz + receiver.cfo_hz| < sample_rate_hz / 2 (500000), got "
            "550000");
}

TEST(RfParams, RangeMessages) {
  RfScenarioParams p;
  p.interferer.duty_cycle = 0.0;
  EXPECT_EQ(errorOf(p), "interferer.duty_cycle: expected a number in (0, 1], got 0");
  p = RfScenarioParams{};
  p.ground.reflection_magnitude = 1.5;
  EXPECT_EQ(errorOf(p), "ground.reflection_magnitude: expected a number in [0, 1], got 1.5");
  p = RfScenarioParams{};
  p.array.ring_elements = 2;
  EXPECT_EQ(errorOf(p), "array.ring_elements: expected an integer in [3, 64], got 2");
  p = RfScenarioParams{};
  p.hardware.coupling_db = 3.0;
  EXPECT_EQ(errorOf(p), "hardware.coupling_db: expected a number in [-200, 0], got 3");
}

TEST(RfParams, NoiseModeSpellings) {
  EXPECT_STREQ(params::choiceName(rfNoiseModeChoices(), RfNoiseMode::kSnr), "snr");
  EXPECT_STREQ(params::choiceName(rfNoiseModeChoices(), RfNoiseMode::kLinkBudget), "link_budget");
}

// Every field carries a non-empty doc line (the spec documentation and `leash list` print them).
struct DocChecker {
  std::string missing;
  template <class T>
  void field(const char* name, T& value, const char* doc, params::FieldOpts = {}) {
    if (doc == nullptr || std::string(doc).size() < 10) missing += std::string(name) + " ";
    if constexpr (params::IsParams<T>::value) value.visit(*this);
  }
  template <class E>
  void choice(const char* name, E&, const params::Choices<E>&, const char* doc, params::FieldOpts = {}) {
    if (doc == nullptr || std::string(doc).size() < 10) missing += std::string(name) + " ";
  }
};

TEST(RfParams, EveryFieldDocumented) {
  RfScenarioParams p;
  p.walls.push_back(RfWallParams{});
  DocChecker d;
  p.visit(d);
  RfWallParams w;
  w.visit(d);
  EXPECT_EQ(d.missing, "");
}

}  // namespace
}  // namespace leash::sim
