// Spec loading: framework keys, variants, cases, sweeps, seeds, and their error messages.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  std::string parseError(const std::string& text) {
    try {
      parseSpec(text, "SPEC", {});
    } catch (const InputError& e) {
      return e.what();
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
            "SPEC:3: seeds.count: expected an integer in [1, 1000000], got 0");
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

TEST_F(SpecTest, SeedsStayInRange) {
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 1, count: 1000000000000}\n"),
            "SPEC:3: seeds.count: expected an integer in [1, 1000000], got 1000000000000");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 1, count: 99999999999999999999}\n"),
            "SPEC:3: seeds.count: expected an integer in [1, 1000000], got 99999999999999999999");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: -1, count: 2}\n"),
            "SPEC:3: seeds.start: expected an integer >= 0, got -1");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 9223372036854775807, count: 2}\n"),
            "SPEC:3: seeds: the last seed, start + count - 1, must be <= 9223372036854775807");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nseeds: {start: 1.5, count: 2}\n"),
            "SPEC:3: seeds.start: expected an integer, got '1.5'");
  const Spec last = loadSpec(write("experiment: x\nkind: aoa\nseeds: {start: 9223372036854775806, count: 2}\n"), {});
  EXPECT_EQ(last.seeds.start + (last.seeds.count - 1), INT64_MAX);
  EXPECT_EQ(loadError(kSpec, {}, "9223372036854775807:2"),
            "--seeds 9223372036854775807:2: the last seed, START + COUNT - 1, must be <= 9223372036854775807");
  EXPECT_EQ(loadError(kSpec, {}, "2000000"), "--seeds 2000000: at most 1000000 seeds, got 2000000");
  EXPECT_EQ(loadError(kSpec, {}, "-3:2"), "--seeds -3:2: expected N or START:COUNT (integers, COUNT >= 1)");
  EXPECT_EQ(loadError(kSpec, {}, "99999999999999999999"),
            "--seeds 99999999999999999999: expected N or START:COUNT (integers, COUNT >= 1)");
  // 5 (case, variant) pairs x 200001 seeds
  EXPECT_EQ(loadError(kSpec, {}, "200001"), "SPEC: 5 (case, variant) pairs x 200001 seeds is more than 1000000 runs, the limit for a spec");
}

// Case names (and their folder names under runs/) are unique: two cases would write the same runs.
TEST_F(SpecTest, CaseAndVariantNamesAreDistinct) {
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\ncases:\n  s: {sweep: {path: a.b, values: [1, 2, 1]}}\n"),
            "SPEC:4: cases.s.sweep.values[2]: case name 's_1' is already used by cases.s.sweep.values[0] (line 4); "
            "case names must be distinct");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\ncases:\n  a b: {}\n  a_b: {}\n"),
            "SPEC:5: cases.a_b: case name 'a_b' gives the results folder name 'a_b', as 'a b' of cases.a b (line 4) "
            "does; case names must differ after characters outside [A-Za-z0-9._-] become '_'");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\ncases:\n  s_2: {}\n  s: {sweep: {path: a.b, values: [1, 2]}}\n"),
            "SPEC:5: cases.s.sweep.values[1]: case name 's_2' is already used by cases.s_2 (line 4); case names must be "
            "distinct");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nvariants:\n  v: {}\n  v: {}\n"),
            "SPEC:5: variants.v: variant name 'v' is already used by variants.v (line 4); variant names must be distinct");
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nvariants:\n  v: {}\ncases:\n  c: {variants: [v, v]}\n"),
            "SPEC:6: cases.c.variants: variant 'v' is listed twice");
  // List and map values are named by their index.
  const Spec s = loadSpec(write("experiment: x\nkind: aoa\ncases:\n  w: {sweep: {path: a, values: [[1], {b: 2}, 3]}}\n"), {});
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[0].name, "w_v0");
  EXPECT_EQ(s.cases[1].name, "w_v1");
  EXPECT_EQ(s.cases[2].name, "w_3");
}

// Limits: file size, nodes with aliases expanded, (case, variant) pairs, resolved nodes. Each is
// found before anything is expanded.
TEST_F(SpecTest, LimitsOfTheSpecLayer) {
  // 9 x 9 x ... aliases: 9^7 = 4.8 million nodes once expanded, from 500 bytes
  std::string bomb = "experiment: x\nkind: aoa\nl0: &l0 [a, a, a, a, a, a, a, a, a]\n";
  for (int i = 1; i < 7; ++i) {
    const std::string p = "*l" + std::to_string(i - 1);
    bomb += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 9; ++k) bomb += ", " + p;
    bomb += "]\n";
  }
  EXPECT_EQ(loadError(bomb), "SPEC: more than 500000 YAML nodes with its aliases expanded, the limit for a spec");
  EXPECT_EQ(loadError(kSpec, {"scenario.x=[&a [1, 1, 1, 1, 1, 1, 1, 1], &b [*a, *a, *a, *a, *a, *a, *a, *a], "
                              "&c [*b, *b, *b, *b, *b, *b, *b, *b], &d [*c, *c, *c, *c, *c, *c, *c, *c], "
                              "&e [*d, *d, *d, *d, *d, *d, *d, *d], &f [*e, *e, *e, *e, *e, *e, *e, *e], "
                              "&g [*f, *f, *f, *f, *f, *f, *f, *f]]"}),
            "--set scenario.x: more than 500000 YAML nodes with its aliases expanded, the limit for a spec");
  EXPECT_EQ(parseError(std::string(kMaxSpecBytes + 1, '#')),
            "SPEC: larger than 1048576 bytes, the limit for a spec file");
  std::string sweep = "experiment: x\nkind: aoa\ncases:\n  s:\n    sweep:\n      path: a\n      values: [0";
  for (int i = 1; i <= 100000; ++i) sweep += "," + std::to_string(i);
  EXPECT_EQ(loadError(sweep + "]\n"),
            "SPEC:7: cases.s.sweep.values: more than 100000 (case, variant) pairs, the limit for a spec (split the "
            "sweep into several specs)");
  // 50000 cases x (a 400-node body + the swept value)
  std::string wide = "experiment: x\nkind: aoa\nscenario: {walls: [0";
  for (int i = 1; i < 400; ++i) wide += ",0";
  wide += "]}\ncases:\n  s:\n    sweep:\n      path: a\n      values: [0";
  for (int i = 1; i < 50000; ++i) wide += "," + std::to_string(i);
  EXPECT_EQ(loadError(wide + "]\n"),
            "SPEC: resolving every case takes more than 20000000 YAML nodes (50000 (case, variant) pairs x about 406 "
            "nodes of the kind's sections and overrides each), the limit for a spec");
}

// A spec and a --set argument are UTF-8 text (they end up in JSON); the fuzzer's input had an
// estimator.type of 0xE8 bytes, which ended in "internal error: [json.exception.type_error.316]".
TEST_F(SpecTest, InvalidUtf8IsBadInput) {
  EXPECT_EQ(loadError("experiment: x\nkind: aoa\nestimator: {type: plain\xe8\xe8}\n"),
            "SPEC:3:24: not valid UTF-8 (byte 0xE8); a spec is UTF-8 text");
  EXPECT_EQ(loadError("\xff"), "SPEC:1:1: not valid UTF-8 (byte 0xFF); a spec is UTF-8 text");
  EXPECT_EQ(loadError("a: \xed\xa0\x80\n"), "SPEC:1:4: not valid UTF-8 (byte 0xED); a spec is UTF-8 text");  // a surrogate
  EXPECT_EQ(loadError("a: \xc0\xaf\n"), "SPEC:1:4: not valid UTF-8 (byte 0xC0); a spec is UTF-8 text");  // overlong
  EXPECT_EQ(loadError("experiment: na\xc3\xafve \xe7\xb5\x90\xe6\x9e\x9c \xf0\x9f\x90\x95\nkind: aoa\n"), "");
  EXPECT_EQ(loadError(kSpec, {"estimator.type=plain\xe8"}), "--set estimator.type: not valid UTF-8; a --set argument is UTF-8 text");
  std::ifstream in(std::string(LEASH_SOURCE_DIR) + "/tests/experiments/fixtures/fuzz_spec_invalid_utf8.yaml", std::ios::binary);
  std::stringstream found;
  found << in.rdbuf();
  EXPECT_EQ(loadError(found.str()), "SPEC:8:44: not valid UTF-8 (byte 0xE8); a spec is UTF-8 text");
}

TEST_F(SpecTest, AFolderIsNotASpec) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  try {
    loadSpec(dir, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory, not a spec file (YAML)");
  }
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
