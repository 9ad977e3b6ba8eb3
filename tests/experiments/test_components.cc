// The component registries: per-type Params read from `{type: NAME, NAME: {...}}`, the exact error of
// each mistake, JSON and docs of a choice, the oracle naming rule, and registration from outside.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/experiments/components.h"
#include "leash/navigation/local_planner.h"
#include "leash/tracking/leader_tracker.h"

namespace leash::experiments {
namespace {

using navigation::LocalPlanner;
using tracking::LeaderTracker;

/// A struct holding one choice, as a kind's section would.
struct Holder {
  ComponentChoice<LeaderTracker> tracker{"beacon_only"};
  template <class V>
  void visit(V& v) {
    v.field("tracker", tracker, "the tracker");
  }
  void validate() const { params::checkFields(*this); }
};

std::string errorOf(const std::string& yaml) {
  const YAML::Node node = YAML::Load(yaml);
  Origins origins("spec.yaml");
  origins.indexLines(node);
  Holder h;
  try {
    readParams(node, "", origins, h);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Components, ReadsTheChosenTypesOwnSection) {
  const YAML::Node node = YAML::Load("tracker:\n  type: oracle_leader\n  oracle_leader: {position_noise_std_m: 0.2}\n");
  Holder h;
  readParams(node, "", Origins("spec.yaml"), h);
  EXPECT_EQ(h.tracker.type, "oracle_leader");
  ASSERT_NE(h.tracker.params, nullptr);
  const nlohmann::json j = toJson(h);
  EXPECT_EQ(j["tracker"]["type"], "oracle_leader");
  EXPECT_EQ(j["tracker"]["oracle_leader"]["position_noise_std_m"], 0.2);
  EXPECT_EQ(j["tracker"]["oracle_leader"]["latency_s"], 0.0);
  // A nested choice inside a type's params: the beacon-only tracker's estimator, defaults filled in.
  Holder d;
  readParams(YAML::Load("tracker: {type: beacon_only}"), "", Origins("spec.yaml"), d);
  EXPECT_EQ(toJson(d)["tracker"]["beacon_only"]["estimator"]["type"], "plain_music");
  EXPECT_EQ(toJson(d)["tracker"]["beacon_only"]["estimator"]["plain_music"]["snapshots_per_slot"], 8);
}

TEST(Components, EveryMistakeHasItsMessage) {
  // The registered trackers (other test files of this executable register their own).
  std::string known;
  for (const std::string& n : registry<tracking::LeaderTracker>().names()) known += (known.empty() ? "" : ", ") + n;
  ASSERT_EQ(known.rfind("beacon_only, nearest_person, no_aoa, oracle_leader, paper", 0), 0u) << known;
  EXPECT_EQ(errorOf("tracker: {type: beacon_onl}"),
            "spec.yaml:1: tracker.type: unknown tracker 'beacon_onl'; did you mean beacon_only? (known: " + known + ")");
  EXPECT_EQ(errorOf("tracker:\n  type: beacon_only\n  oracle_leader: {latency_s: 1}\n"),
            "spec.yaml:3: tracker.oracle_leader: a section for tracker type oracle_leader, but tracker.type is "
            "beacon_only (remove it, or set tracker.type: oracle_leader)");
  EXPECT_EQ(errorOf("tracker:\n  type: beacon_only\n  beacon_onyl: {}\n"),
            "spec.yaml:3: tracker.beacon_onyl: unknown field; did you mean tracker.beacon_only?");
  EXPECT_EQ(errorOf("tracker:\n  type: beacon_only\n  beacon_only: {median_windw: 3}\n"),
            "spec.yaml:3: tracker.beacon_only.median_windw: unknown field; did you mean "
            "tracker.beacon_only.median_window?");
  EXPECT_EQ(errorOf("tracker:\n  type: beacon_only\n  beacon_only: {median_window: 0}\n"),
            "spec.yaml:3: tracker.beacon_only.median_window: expected an integer in [1, 99], got 0");
  EXPECT_EQ(errorOf("tracker:\n  beacon_only:\n    estimator: {type: music, music: {num_modes: 0}}\n"),
            "spec.yaml:3: tracker.beacon_only.estimator.music.num_modes: expected an integer >= 1, got 0");
  EXPECT_EQ(errorOf("tracker: [1, 2]"),
            "spec.yaml:1: tracker: expected a map {type: NAME, NAME: {...}} choosing a tracker");
  EXPECT_EQ(errorOf("tracker: {type: [x]}"),
            "spec.yaml:1: tracker.type: expected the name of a tracker (one of " + known + ")");
}

TEST(Components, DocumentsEveryTypesFields) {
  const auto rows = describeFields<Holder>("");
  auto has = [&](const std::string& path) {
    for (const auto& r : rows)
      if (r.path == path) return true;
    return false;
  };
  EXPECT_TRUE(has("tracker.type"));
  EXPECT_TRUE(has("tracker.beacon_only.median_window"));
  EXPECT_TRUE(has("tracker.beacon_only.estimator.type"));
  EXPECT_TRUE(has("tracker.beacon_only.estimator.music.num_modes"));
  EXPECT_TRUE(has("tracker.oracle_leader.latency_s"));
}

class TruthReadingPlanner final : public LocalPlanner, public TruthInput {
 public:
  void setTruth(const GroundTruth&) override {}
  VelocityCommand plan(const navigation::PlannerInput&) override { return {}; }
};
struct NoParams {
  template <class V>
  void visit(V&) {}
  void validate() const {}
};

// Ground truth reaches only components named oracle_*: the registry refuses any other name.
TEST(Components, OnlyOraclesMayReadTruth) {
  ComponentRegistry<LocalPlanner> r("planner");
  auto make = [](const NoParams&, const ComponentContext&) { return std::make_unique<TruthReadingPlanner>(); };
  try {
    r.add<NoParams>("sneaky", "reads truth", make);
    FAIL() << "registered a truth-reading planner under a non-oracle name";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "planner registry: 'sneaky' reads ground truth (TruthInput) and must be named oracle_*");
  }
  r.add<NoParams>("oracle_ok", "reads truth", make);
  EXPECT_TRUE(r.readsTruth("oracle_ok"));
  EXPECT_THROW(r.add<NoParams>("oracle_ok", "again", make), std::invalid_argument);
  for (const auto& c : listComponents()) {
    if (c.reads_truth) {
      EXPECT_EQ(c.name.rfind("oracle_", 0), 0u) << c.role << " " << c.name;
    }
  }
}

}  // namespace
}  // namespace leash::experiments
