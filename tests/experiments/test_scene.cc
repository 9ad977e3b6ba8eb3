// The `scene` kind end to end: `leash record` writes an episode that RecordedEpisode replays frame
// for frame identical to the simulation, the same seed gives the same episode, `scene_file` merging,
// and the exact messages of a scene spec's errors.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>
#include <cmath>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/experiments/process.h"
#include "leash/experiments/scene_experiment.h"
#include "leash/recorded/episode.h"
#include "leash/sim/scene_simulator.h"
#include "../support/expect_same.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

struct SceneCliResult {
  int code;
  std::string out;
};

// Runs the leash executable with `args` split at spaces (the arguments here hold none).
SceneCliResult leashCli(const std::string& args) {
  std::vector<std::string> argv{LEASH_EXE};
  std::istringstream in(args);
  for (std::string a; in >> a;) argv.push_back(a);
  ProcessOptions o;
  o.capture_stdout = true;
  o.merge_stderr = true;
  const ProcessResult r = runProcess(argv, o);
  return {r.started && r.signal == 0 ? r.exit_code : -1, r.output};
}

fs::path sceneTempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("leash_scene_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

std::string specPath(const std::string& name) {
  return std::string(LEASH_SOURCE_DIR) + "/experiments/specs/scenes/" + name + ".yaml";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kShort = "--set scene.duration_s=1.2 --set output.picture=false";

TEST(SceneRecord, ReplayIsFrameForFrameTheSimulationAndTheSameSeedGivesTheSameEpisode) {
  const fs::path out1 = sceneTempDir("rec1"), out2 = sceneTempDir("rec2");
  const std::string spec = specPath("door");
  SceneCliResult r = leashCli("record " + spec + " --case doorway " + kShort + " --out " + out1.string());
  ASSERT_EQ(r.code, 0) << r.out;
  r = leashCli("record " + spec + " --case doorway " + kShort + " --out " + out2.string());
  ASSERT_EQ(r.code, 0) << r.out;
  // Same seed, same episode: every file byte for byte.
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out1 / "doorway")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), out1);
    EXPECT_EQ(readFile(e.path()), readFile(out2 / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 20u);  // the episode files, the scans, the depth files, truth_world.json

  // Replay against a fresh simulation with the same seed (the spec's first seed) and the same drive.
  const SceneExperimentParams p =
      readSceneSpec(spec, "doorway", {"scene.duration_s=1.2", "output.picture=false"});
  sim::SceneSimulator sim(p.scene, 1);
  pipeline::PathDrive drive(p.drive);
  recorded::RecordedEpisode replay((out1 / "doorway").string());
  ASSERT_EQ(replay.numSteps(), sim.totalSteps());
  ASSERT_EQ(replay.stepNs(), sim.stepNs());
  ASSERT_TRUE(replay.hasGroundTruth());
  ASSERT_FALSE(replay.closedLoop());
  EXPECT_EQ(replay.sensors().cameras.size(), 4u);
  EXPECT_TRUE(replay.sensors().has_aoa);
  leash::testing::expectSuite(sim.sensors(), replay.sensors());
  SensorFrame fs_, fr;
  GroundTruth gs, gr;
  std::int64_t k = 0, messages = 0;
  while (!sim.done()) {
    const VelocityCommand cmd = drive.command(sim.robot().X_WR(), sim.now());
    sim.step(cmd, fs_, &gs);
    ASSERT_FALSE(replay.done());
    replay.step(VelocityCommand{}, fr, &gr);
    EXPECT_EQ(replay.recordedCommand(k).vx_mps, cmd.vx_mps);
    SCOPED_TRACE("step " + std::to_string(k));
    leash::testing::expectFrame(fs_, fr);
    leash::testing::expectTruth(gs, gr);
    if (::testing::Test::HasFatalFailure()) return;
    messages += static_cast<std::int64_t>(fr.lidar.size() + fr.depth.size() + fr.detections.size() + fr.aoa.size());
    ++k;
  }
  EXPECT_TRUE(replay.done());
  EXPECT_GT(messages, 12 + 4 * 17 + 5);  // 12 scans, 4 x 18 images and detections, 6 AoA cycles in 1.2 s
}

TEST(SceneRecord, WithoutDepthTheEpisodeHasNoImagesButTheSameScans) {
  const fs::path with = sceneTempDir("with_depth"), without = sceneTempDir("without_depth");
  const std::string spec = specPath("door");
  ASSERT_EQ(leashCli("record " + spec + " --case doorway " + kShort + " --out " + with.string()).code, 0);
  const SceneCliResult r = leashCli("record " + spec + " --case doorway " + kShort + " --set output.record_depth=false --out " +
                            without.string());
  ASSERT_EQ(r.code, 0) << r.out;
  recorded::RecordedEpisode a((with / "doorway").string()), b((without / "doorway").string());
  SensorFrame fa, fb;
  std::size_t depth_a = 0, depth_b = 0, scans = 0;
  while (!a.done()) {
    a.step({}, fa, nullptr);
    b.step({}, fb, nullptr);
    depth_a += fa.depth.size();
    depth_b += fb.depth.size();
    fa.depth.clear();
    fb.depth.clear();
    scans += fa.lidar.size();
    leash::testing::expectFrame(fa, fb);  // everything but the depth images is identical
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(depth_a, 60u);
  EXPECT_EQ(depth_b, 0u);
  EXPECT_GT(scans, 10u);
}

TEST(SceneRecord, PictureIsDrawn) {
  const fs::path out = sceneTempDir("pic");
  const SceneCliResult r = leashCli("record " + specPath("obstacle_course") + " --case clear --set scene.duration_s=2 --out " +
                            out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path png = out / "clear" / "scene.png";
  ASSERT_TRUE(fs::exists(png)) << r.out;
  EXPECT_GT(fs::file_size(png), 20000u);
  EXPECT_EQ(readFile(png).substr(1, 3), "PNG");
}

TEST(SceneSpec, SceneFileIsTheBaseAndTheSpecOverridesIt) {
  const fs::path dir = sceneTempDir("specs");
  fs::create_directories(dir);
  const fs::path spec = dir / "over.yaml";
  std::ofstream(spec) << "experiment: over\nkind: scene\nseeds: {start: 1, count: 1}\n"
                      << "scene_file: " << specPath("door") << "\n"
                      << "scene:\n  duration_s: 3\n  lidar: {enabled: false}\n";
  const SceneExperimentParams p = readSceneSpec(spec.string());
  EXPECT_EQ(p.scene.duration_s, 3.0);
  EXPECT_FALSE(p.scene.lidar.enabled);
  ASSERT_EQ(p.scene.geometry.boxes.size(), 3u);  // the door's walls, from the base
  EXPECT_EQ(p.scene.geometry.boxes[0].id, 201);
  EXPECT_EQ(p.drive.waypoints.size(), 3u);       // the base's drive
  EXPECT_TRUE(p.scene.depth_cameras.enabled);
}

TEST(SceneSpec, ErrorsNameTheFileLineAndField) {
  const fs::path dir = sceneTempDir("bad");
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& body) {
    const fs::path f = dir / name;
    std::ofstream(f) << "experiment: bad\nkind: scene\nseeds: {start: 1, count: 1}\n" << body;
    return f.string();
  };
  auto validate = [](const std::string& f) { return leashCli("validate " + f); };

  const std::string missing = write("missing.yaml", "scene_file: no_such_scene.yaml\n");
  SceneCliResult r = validate(missing);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + missing + ":4: scene_file: " + dir.string() +
                       "/no_such_scene.yaml: cannot read the spec file\n");

  const std::string no_leader = write("noleader.yaml", "scene:\n  people:\n    leader_id: -1\n");
  r = validate(no_leader);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + no_leader +
                       ":4: scene.aoa.enabled: the AoA sensor needs a leader carrying the beacon: set "
                       "people.leader_id, or aoa.enabled: false\n");

  const std::string no_path = write("nopath.yaml", "scene:\n  aoa: {enabled: false}\ndrive:\n  type: path\n");
  r = validate(no_path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: " + no_path +
                       ":6: drive.waypoints: a path drive needs at least one waypoint (or type: stand)\n");
}

TEST(ImportRos1Cli, ImportsTheRealBagAndRejectsBadOptions) {
  const fs::path out = sceneTempDir("bag");
  SceneCliResult r = leashCli("import-ros1 /no/such.bag --out " + out.string() + " --set step_n=5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "leash: --set step_n: unknown field; did you mean step_ns?\n");
  const std::string bag =
      std::string(LEASH_SOURCE_DIR) + "/../shared/datasets/ros1_laser_people/demo_stationary_simple_environment.bag";
  if (!fs::exists(bag)) GTEST_SKIP() << "../shared/datasets/ros1_laser_people absent (fresh clone): real bag not tested";
  r = leashCli("import-ros1 " + bag + " --out " + out.string() + " --set step_ns=20000000");
  ASSERT_EQ(r.code, 0) << r.out;
  recorded::RecordedEpisode episode(out.string());
  EXPECT_EQ(episode.stepNs(), 20'000'000);
  EXPECT_FALSE(episode.hasGroundTruth());
  std::size_t scans = 0;
  SensorFrame f;
  while (!episode.done()) {
    episode.step({}, f, nullptr);
    scans += f.lidar.size();
  }
  EXPECT_EQ(scans, 1265u);  // every /scan message of the bag
}

}  // namespace
}  // namespace leash::experiments
