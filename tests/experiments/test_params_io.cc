// YAML -> Params reading: every bad-input message, exactly.
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "leash/experiments/params_io.h"
#include "leash/experiments/spec.h"

namespace leash::experiments {
namespace {

enum class Mode { kSnr, kLinkBudget };

struct Noise {
  Mode mode = Mode::kSnr;
  double snr_db = 20;
  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {{Mode::kSnr, "snr"}, {Mode::kLinkBudget, "link_budget"}}, "noise model");
    v.field("snr_db", snr_db, "per-sample SNR [dB]", params::inRange(-40, 80));
  }
  void validate() const { params::checkFields(*this); }
};

struct Wall {
  double distance_m = 1;
  template <class V>
  void visit(V& v) {
    v.field("distance_m", distance_m, "distance [m]", params::greaterThan(0));
  }
  void validate() const { params::checkFields(*this); }
};

struct Scenario {
  Noise noise;
  std::vector<Wall> walls;
  int count = 1;
  bool enabled = true;
  std::string path;
  template <class V>
  void visit(V& v) {
    v.field("noise", noise, "noise");
    v.field("walls", walls, "walls");
    v.field("count", count, "count", params::atLeast(1));
    v.field("enabled", enabled, "on/off");
    v.field("path", path, "a path", params::required());
  }
  void validate() const {
    params::checkFields(*this);
    if (walls.size() > 3) throw ParamError("walls", "at most 3 walls, got " + std::to_string(walls.size()));
  }
};

struct Body {
  Scenario scenario;
  template <class V>
  void visit(V& v) {
    v.field("scenario", scenario, "scene");
  }
  void validate() const { params::checkFields(*this); }
};

std::string readError(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  YAML::Node doc = YAML::Load(yaml);
  Origins origins("spec.yaml");
  origins.indexLines(doc);
  for (const auto& s : sets) {
    const Override o = parseSetArgument(s);
    applyOverride(doc, o);
    origins.assign(o.path, "--set");
  }
  Body b;
  try {
    readParams(doc, "", origins, b);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "scenario:\n"
    "  path: x\n"
    "  noise:\n"
    "    mode: snr\n"
    "    snr_db: 10\n"
    "  walls:\n"
    "    - distance_m: 0.5\n";

TEST(ParamsIo, ReadsValidDocument) {
  YAML::Node doc = YAML::Load(kGood);
  Origins origins("spec.yaml");
  origins.indexLines(doc);
  Body b;
  readParams(doc, "", origins, b);
  EXPECT_EQ(b.scenario.noise.snr_db, 10);
  ASSERT_EQ(b.scenario.walls.size(), 1u);
  EXPECT_EQ(b.scenario.walls[0].distance_m, 0.5);
  EXPECT_EQ(b.scenario.path, "x");
  EXPECT_EQ(toJson(b)["scenario"]["noise"]["mode"], "snr");
}

TEST(ParamsIo, UnknownKeySuggestsClosest) {
  EXPECT_EQ(readError("scenario:\n  path: x\n  noise:\n    snr: 3\n"),
            "spec.yaml:4: scenario.noise.snr: unknown field; did you mean scenario.noise.snr_db?");
  EXPECT_EQ(readError("scenario:\n  path: x\n  zzzzzz: 1\n"),
            "spec.yaml:3: scenario.zzzzzz: unknown field; valid fields here: noise, walls, count, enabled, path");
}

TEST(ParamsIo, WrongTypes) {
  EXPECT_EQ(readError("scenario:\n  path: x\n  count: 2.5\n"), "spec.yaml:3: scenario.count: expected an integer, got '2.5'");
  EXPECT_EQ(readError("scenario:\n  path: x\n  noise:\n    snr_db: loud\n"),
            "spec.yaml:4: scenario.noise.snr_db: expected a number, got 'loud'");
  EXPECT_EQ(readError("scenario:\n  path: x\n  enabled: 3\n"), "spec.yaml:3: scenario.enabled: expected true or false, got '3'");
  EXPECT_EQ(readError("scenario:\n  path: x\n  walls: 3\n"), "spec.yaml:3: scenario.walls: expected a list, got '3'");
  EXPECT_EQ(readError("scenario:\n  path: [a]\n"), "spec.yaml:2: scenario.path: expected a string, got a list");
  EXPECT_EQ(readError("scenario:\n  path: x\n  noise: 5\n"),
            "spec.yaml:3: scenario.noise: expected a map of fields, got '5'");
}

TEST(ParamsIo, OutOfRangeNamesLineFieldAndValue) {
  EXPECT_EQ(readError("scenario:\n  path: x\n  noise:\n    snr_db: 100\n"),
            "spec.yaml:4: scenario.noise.snr_db: expected a number in [-40, 80], got 100");
  EXPECT_EQ(readError("scenario:\n  path: x\n  walls:\n    - distance_m: 1\n    - distance_m: -2\n"),
            "spec.yaml:5: scenario.walls[1].distance_m: expected a number > 0, got -2");
  EXPECT_EQ(readError("scenario:\n  path: x\n  walls: [{}, {}, {}, {}]\n"),
            "spec.yaml:3: scenario.walls: at most 3 walls, got 4");
}

// No field takes an infinity, bounded above or not (it would overflow whatever multiplies it).
TEST(ParamsIo, InfinitiesAreOutOfRange) {
  EXPECT_EQ(readError("scenario:\n  path: x\n  walls:\n    - distance_m: .inf\n"),
            "spec.yaml:4: scenario.walls[0].distance_m: expected a number > 0, got inf");
  EXPECT_EQ(readError(kGood, {"scenario.walls[0].distance_m=+.inf"}),
            "--set scenario.walls[0].distance_m: expected a number > 0, got inf");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(params::any().admits(inf));
  EXPECT_FALSE(params::any().admits(-inf));
  EXPECT_FALSE(params::atMost(5).admits(-inf));
  EXPECT_TRUE(params::any().admits(1e300));
  EXPECT_EQ(params::any().describe(false), "a finite number");
}

TEST(ParamsIo, MissingRequiredField) {
  EXPECT_EQ(readError("scenario:\n  count: 2\n"), "spec.yaml:1: scenario.path: required field missing");
}

TEST(ParamsIo, ChoiceTypoSuggests) {
  EXPECT_EQ(readError("scenario:\n  path: x\n  noise:\n    mode: link_budgett\n"),
            "spec.yaml:4: scenario.noise.mode: expected one of snr|link_budget, got 'link_budgett'; did you mean "
            "link_budget?");
}

TEST(ParamsIo, CommandLineOverridesAreCheckedTheSameWay) {
  EXPECT_EQ(readError(kGood, {"scenario.noise.snr=5"}),
            "--set scenario.noise.snr: unknown field; did you mean scenario.noise.snr_db?");
  EXPECT_EQ(readError(kGood, {"scenario.noise.snr_db=abc"}),
            "--set scenario.noise.snr_db: expected a number, got 'abc'");
  EXPECT_EQ(readError(kGood, {"scenario.noise.snr_db=90"}),
            "--set scenario.noise.snr_db: expected a number in [-40, 80], got 90");
  EXPECT_EQ(readError(kGood, {"scenario.walls[0].distance_m=0"}),
            "--set scenario.walls[0].distance_m: expected a number > 0, got 0");
  EXPECT_EQ(readError(kGood, {"scenario.noise.snr_db=15"}), "");
}

TEST(ParamsIo, SetArgumentSyntax) {
  EXPECT_THROW(parseSetArgument("scenario.noise.snr_db"), InputError);
  try {
    parseSetArgument("=3");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set =3: empty field path before '='");
  }
  YAML::Node doc = YAML::Load(kGood);
  try {
    applyOverride(doc, parseSetArgument("scenario.path.x=1"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set scenario.path.x: cannot set a field inside 'scenario.path', which is not a map");
  }
  // Malformed paths: each part is a name with at most one index [i], i a non-negative integer.
  for (const auto& [arg, msg] : std::vector<std::pair<std::string, std::string>>{
           {"scenario.walls[x]=1", "--set scenario.walls[x]: 'walls[x]': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario.walls[-1]=1", "--set scenario.walls[-1]: 'walls[-1]': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario.walls[]=1", "--set scenario.walls[]: 'walls[]': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario.walls[0=1", "--set scenario.walls[0: 'walls[0': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario.walls[0][1]=1", "--set scenario.walls[0][1]: 'walls[0][1]': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario.walls[99999999999]=1", "--set scenario.walls[99999999999]: 'walls[99999999999]': a list index is a non-negative integer in brackets, e.g. walls[0]"},
           {"scenario..noise=1", "--set scenario..noise: expected field names joined by '.', each with at most one list index, e.g. scenario.walls[0].distance_m"},
           {"scenario.=1", "--set scenario.: expected field names joined by '.', each with at most one list index, e.g. scenario.walls[0].distance_m"},
           {"[0]=1", "--set [0]: expected field names joined by '.', each with at most one list index, e.g. scenario.walls[0].distance_m"},
       }) {
    try {
      parseSetArgument(arg);
      ADD_FAILURE() << arg;
    } catch (const InputError& e) {
      EXPECT_EQ(e.what(), msg);
    }
  }
  try {
    applyOverride(doc, parseSetArgument("scenario.noise[0]=1"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set scenario.noise[0]: 'scenario.noise' has no element 0 (it is not a list)");
  }
  try {
    applyOverride(doc, parseSetArgument("scenario.walls[3].distance_m=1"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set scenario.walls[3].distance_m: 'scenario.walls' has no element 3 (it has 1)");
  }
}

TEST(ParamsIo, ClosestMatch) {
  EXPECT_EQ(closestMatch("snr", {"snr_db", "mode"}), "snr_db");
  EXPECT_EQ(closestMatch("distnce_m", {"distance_m", "height_m"}), "distance_m");
  EXPECT_EQ(closestMatch("qqqq", {"distance_m", "height_m"}), "");
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
}

TEST(ParamsIo, DocsListEveryField) {
  const auto docs = describeFields<Body>("");
  std::vector<std::string> paths;
  for (const auto& d : docs) paths.push_back(d.path);
  const std::vector<std::string> expected{"scenario", "scenario.noise", "scenario.noise.mode", "scenario.noise.snr_db",
                                          "scenario.walls", "scenario.walls[].distance_m", "scenario.count",
                                          "scenario.enabled", "scenario.path"};
  EXPECT_EQ(paths, expected);
  EXPECT_EQ(docs[3].constraint, "a number in [-40, 80]");
  EXPECT_EQ(docs[3].default_value, "20");
}

}  // namespace
}  // namespace leash::experiments
