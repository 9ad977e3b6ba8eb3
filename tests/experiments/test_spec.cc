// Spec loading: framework keys, variants, cases, sweeps, seeds, and their error messages.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/experiments/spec.h"

namespace leash::experiments {
namespace {

class SpecTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / ("leash_spec_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    path_ = (dir / "spec.yaml").string();
    std::ofstream(path_) << text;
    return path_;
  }
  std::string loadError(const std::string& text, const std::vector<std::string>& sets = {},
                        const std::string& seeds = "") {
    try {
      loadSpec(write(text), sets, seeds);
    } catch (const InputError& e) {
      std::string msg = e.what();
      const auto pos = msg.find(path_);
      if (pos == 0) msg.replace(0, path_.size(), "SPEC");
      return msg;
    }
    return "";
  }
  std::string path_;
};

const char* kSpec =
    "experiment: demo\n"
    "kind: aoa\n"
    "seeds: {start: 5, count: 3}\n"
    "variants:\n"
    "  a: {set: {estimator.front_end: tone}}\n"
    "  b: {description: second, set: {estimator.front_end: product}}\n"
    "cases:\n"
    "  one: {set: {scenario.noise.snr_db: 10}, variants: [b]}\n"
    "  sw:\n"
    "    sweep: {path: scenario.noise.snr_db, values: [0, 5], name: 'snr_{value}db'}\n"
    "estimator: {num_modes: 3}\n";

TEST_F(SpecTest, ExpandsCasesVariantsAndSweeps) {
  const Spec spec = loadSpec(write(kSpec), {"estimator.num_modes=2"});
  EXPECT_EQ(spec.experiment, "demo");
  EXPECT_EQ(spec.seeds.start, 5);
  EXPECT_EQ(spec.seeds.count, 3);
  const auto cases = resolveCases(spec);
  ASSERT_EQ(cases.size(), 5u);  // one x [b] + 2 sweep cases x [a, b]
  EXPECT_EQ(cases[0].case_name, "one");
  EXPECT_EQ(cases[0].variant, "b");
  EXPECT_EQ(cases[1].case_name, "snr_0db");
  EXPECT_EQ(cases[4].case_name, "snr_5db");
  EXPECT_EQ(cases[4].variant, "b");
  EXPECT_EQ(cases[4].body["scenario"]["noise"]["snr_db"].as<double>(), 5);
  EXPECT_EQ(cases[4].body["estimator"]["front_end"].as<std::string>(), "product");
  EXPECT_EQ(cases[4].body["estimator"]["num_modes"].as<int>(), 2);  // --set wins
  EXPECT_EQ(cases[4].params["scenario.noise.snr_db"], 5);
  EXPECT_EQ(cases[4].params["estimator.num_modes"], 2);
  EXPECT_EQ(cases[1].origins.locate("scenario.noise.snr_db"), path_ + ":10");
  EXPECT_EQ(cases[1].origins.locate("estimator.num_modes"), "--set");
  EXPECT_EQ(cases[1].origins.locate("estimator"), path_ + ":11");
}

TEST_F(SpecTest, SeedsOverride) {
  EXPECT_EQ(loadSpec(write(kSpec), {}, "7").seeds.count, 7);
  const Spec s = loadSpec(write(kSpec), {}, "100:4");
  EXPECT_EQ(s.seeds.start, 100);
  EXPECT_EQ(s.seeds.count, 4);
  EXPECT_EQ(loadError(kSpec, {}, "x"), "--seeds x: expected N or START:COUNT (integers, COUNT >= 1)");
  EXPECT_EQ(loadError(kSpec, {}, "0"), "--seeds 0: expected N or START:COUNT (integers, COUNT >= 1)");
  EXPECT_EQ(loadSpec(write(kSpec), {"seeds.count=2"}).seeds.count, 2);
}

TEST_F(SpecTest, FrameworkErrors) {
  EXPECT_EQ(loadError("kind: aoa\n"), "SPEC: experiment: required field missing");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 1, count: 0}\n"),
            "SPEC:3: seeds.count: expected an integer >= 1, got 0");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 1, cont: 2}\n"),
            "SPEC:3: seeds.cont: unknown field; did you mean seeds.count?");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nvariants:\n  a: {}\ncases:\n  c: {variants: [aa]}\n"),
            "SPEC:6: cases.c.variants: unknown variant 'aa'; did you mean a?");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\ncases:\n  c: {sweep: {values: [1]}}\n"),
            "SPEC:4: cases.c.sweep.path: required field missing (the dotted path to sweep)");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\ncases:\n  c: {descripton: y}\n"),
            "SPEC:4: cases.c.descripton: unknown field; did you mean cases.c.description?");
  EXPECT_EQ(loadError("experiment: x\nkind: [aoa]\n"), "SPEC:2: kind: expected a non-empty string");
  EXPECT_EQ(loadError("- a\n- b\n"), "SPEC: expected a YAML map at the top level (experiment:, kind:, ...)");
  EXPECT_EQ(loadError(kSpec, {"cases.one.set.x=1"}),
            "--set cases.one.set.x: variants and cases cannot be overridden from the command line");
}

TEST_F(SpecTest, YamlSyntaxErrorHasLineAndColumn) {
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nscenario: {a: 1\n"),
            "SPEC:4:1: YAML syntax error: end of map flow not found");
}

TEST_F(SpecTest, UnreadableFile) {
  try {
    loadSpec("/nonexistent/spec.yaml", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/spec.yaml: cannot read the spec file");
  }
}

TEST(YamlToJson, TypesScalars) {
  const auto j = yamlToJson(YAML::Load("{a: 1, b: 2.5, c: true, d: null, e: text, f: '3', g: [1, x]}"));
  EXPECT_TRUE(j["a"].is_number_integer());
  EXPECT_TRUE(j["b"].is_number_float());
  EXPECT_TRUE(j["c"].is_boolean());
  EXPECT_TRUE(j["d"].is_null());
  EXPECT_EQ(j["e"], "text");
  EXPECT_EQ(j["f"], "3");
  EXPECT_EQ(j["g"][1], "x");
}

}  // namespace
}  // namespace leash::experiments
