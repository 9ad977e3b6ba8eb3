// Recorded episodes: record -> replay is exact field by field (Rng-filled frames of every message
// kind, ground truth with people), the same seed writes byte-identical folders, the Source contract,
// and every missing / truncated / corrupt file is an InputError naming it (fuzzed), never a crash.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/recorded/episode.h"
#include "../../support/expect_same.h"

namespace leash::recorded {
namespace {

namespace fs = std::filesystem;

constexpr TimeNs kStepNs = 5'000'000;
constexpr TimeNs kStartNs = 1'000'000'000;

// ---- synthetic data -----------------------------------------------------------------------------

SensorSuite makeSuite() {
  SensorSuite s;
  s.odometry_rate_hz = 50.0;
  s.odometry_latency_ns = 1'000'000;
  s.has_lidar = true;
  s.lidar.model.num_rings = 4;
  s.lidar.model.min_elevation_deg = -3.0;
  s.lidar.model.max_elevation_deg = 3.0;
  s.lidar.model.azimuth_step_deg = 4.0;
  s.lidar.X_RL = Pose3::fromXyzRpy(0.1, -0.02, 0.5, 0.01, -0.03, 0.3);
  s.lidar.range_noise_std_m = 0.01;
  s.lidar.latency_ns = 2'000'000;
  for (const char* name : {"front", "left"}) {
    CameraInfo c;
    c.name = name;
    c.intrinsics.width = 8;
    c.intrinsics.height = 6;
    c.intrinsics.fx = c.intrinsics.fy = 5.1;
    c.intrinsics.cx = 3.5;
    c.intrinsics.cy = 2.5;
    c.X_RC = Pose3::fromXyzRpy(0.3, 0.0, 0.4, -1.5707963267948966, 0.0, -1.5707963267948966 + 0.7);
    c.min_range_m = 0.1;
    c.max_range_m = 10.0;
    c.latency_ns = 3'000'000;
    c.has_detector = true;
    c.detector_latency_ns = 30'000'000;
    s.cameras.push_back(c);
  }
  s.has_aoa = true;
  s.aoa.geometry = ArrayGeometry::uniformCircular(8, 0.0817);
  s.aoa.schedule.slot_samples = 16;
  s.aoa.schedule.settle_samples = 2;
  s.aoa.schedule.first_slot_start = 7;  // kept in episode.json; the SigMF file starts cycles at 0
  s.aoa.X_RA = Pose3::fromXyzRpy(0.0, 0.0, 0.8, 0.0, 0.0, 0.1);
  s.aoa.sample_rate_hz = 1e6;
  s.aoa.center_frequency_hz = 2.44e9;
  s.aoa.carrier_frequency_hz = 2.4400001e9;
  s.footprint = {0.93, 0.53, 0.7};
  s.limits = {1.0 / 3.0, 0.0, 1.7e-3, 2.5, 4.9e-324};
  return s;
}

float rf(Rng& rng, double scale) { return static_cast<float>(rng.normal() * scale); }

/// Step k of a synthetic episode: every message kind, at irregular times, with awkward numbers.
SensorFrame makeFrame(Rng& rng, std::int64_t k, const SensorSuite& suite) {
  SensorFrame f;
  f.t_ns = kStartNs + (k + 1) * kStepNs;
  const int n_odo = static_cast<int>(rng.uniformInt(0, 2));
  for (int i = 0; i < n_odo; ++i) {
    Odometry o;
    o.t_ns = f.t_ns - rng.uniformInt(0, kStepNs);
    o.X_OR = {rng.normal() * 1e3, rng.normal() * 1e-7, rng.uniform(-3.2, 3.2)};
    o.vx_mps = k == 3 ? -0.0 : rng.normal();
    o.vy_mps = k == 4 ? DBL_MAX : (k == 5 ? 4.9e-324 : rng.normal());
    o.yaw_rate_radps = 1.0 / 3.0 + rng.normal();
    f.odometry.push_back(o);
  }
  if (k % 3 == 1) {
    LidarScan s;
    s.t_ns = f.t_ns - 2 * kStepNs + rng.uniformInt(0, 99);
    s.num_rings = suite.lidar.model.num_rings;
    s.azimuth_steps = 90;
    for (int a = 0; a < s.azimuth_steps; ++a)
      for (int r = 0; r < s.num_rings; ++r) {
        LidarPoint p;
        p.azimuth_rad = static_cast<float>(a * 4.0 * M_PI / 180.0);
        p.ring = static_cast<std::uint16_t>(r);
        p.valid = rng.bernoulli(0.7);
        if (p.valid) {
          p.range_m = static_cast<float>(rng.uniform(0.4, 100.0));
          p.x = rf(rng, 10);
          p.y = rf(rng, 10);
          p.z = rf(rng, 1);
          p.hit_id = static_cast<std::int32_t>(rng.uniformInt(-1, 40));
        }
        s.points.push_back(p);
      }
    f.lidar.push_back(std::move(s));
  }
  for (int c = 0; c < 2; ++c)
    if (rng.bernoulli(0.4)) {
      CameraDepthFrame d;
      d.camera = c;
      d.image.t_ns = f.t_ns - rng.uniformInt(kStepNs, 3 * kStepNs);
      d.image.width = 8;
      d.image.height = 6;
      for (int i = 0; i < 48; ++i)
        d.image.depth_m.push_back(rng.bernoulli(0.2) ? 0.0f : static_cast<float>(rng.uniform(0.1, 10.0)));
      f.depth.push_back(std::move(d));
    }
  const int n_det = static_cast<int>(rng.uniformInt(0, 2));
  for (int i = 0; i < n_det; ++i) {
    DetectionFrame d;
    d.t_ns = f.t_ns - 30'000'000 + i;
    d.camera = static_cast<int>(rng.uniformInt(0, 1));
    const int boxes = static_cast<int>(rng.uniformInt(0, 3));
    for (int b = 0; b < boxes; ++b) {
      Detection2D box;
      box.u_min = static_cast<float>(rng.uniform(0, 8));
      box.v_min = static_cast<float>(rng.uniform(0, 6));
      box.u_max = box.u_min + static_cast<float>(rng.uniform(0, 3));
      box.v_max = box.v_min + static_cast<float>(rng.uniform(0, 3));
      box.score = static_cast<float>(rng.uniform());
      box.class_id = b == 2 ? 56 : kPersonClassId;
      box.truth_id = static_cast<int>(rng.uniformInt(-1, 5));
      d.detections.push_back(box);
    }
    f.detections.push_back(std::move(d));
  }
  if (k % 4 == 2) {
    AoaCycle c;
    c.t_ns = f.t_ns - rng.uniformInt(0, kStepNs);
    c.sample_rate_hz = suite.aoa.sample_rate_hz;
    c.center_frequency_hz = k < 20 ? 2.44e9 : 2.4123456789e9;  // the second half in another capture
    const int n = suite.aoa.schedule.cycleSamples();
    for (int i = 0; i < n; ++i) {
      c.ch0.emplace_back(rf(rng, 1), rf(rng, 1));
      c.ch1.emplace_back(rf(rng, 1e-3), rf(rng, 1e3));
    }
    f.aoa.push_back(std::move(c));
  }
  return f;
}

GroundTruth makeTruth(Rng& rng, std::int64_t k) {
  GroundTruth g;
  g.t_ns = kStartNs + (k + 1) * kStepNs;
  g.X_WR = {rng.normal(), rng.normal(), rng.uniform(-3.1, 3.1)};
  g.X_WO = {-1.0 / 3.0, 2.0e7, 3.0};  // constant over the episode
  g.v_R = {rng.normal(), rng.normal(), rng.normal()};
  const int people = static_cast<int>(rng.uniformInt(0, 3));
  for (int i = 0; i < people; ++i) {
    PersonTruth p;
    p.id = 100 + i;
    p.p_W = {rng.normal() * 5, rng.normal() * 5};
    p.v_W = {rng.normal(), rng.normal()};
    p.radius_m = rng.uniform(0.2, 0.3);
    p.height_m = rng.uniform(1.5, 1.9);
    p.is_leader = i == 0;
    g.people.push_back(p);
  }
  g.leader_id = people > 0 ? 100 : -1;
  g.p_W_beacon = {rng.normal(), rng.normal(), 1.1};
  g.clearance_static_m = k % 5 == 0 ? std::numeric_limits<double>::infinity() : rng.uniform(0, 3);
  g.clearance_people_m = rng.uniform(0, 3);
  g.collision_static = rng.bernoulli(0.1);
  g.collision_people = rng.bernoulli(0.1);
  return g;
}

struct Recorded {
  std::vector<VelocityCommand> commands;
  std::vector<SensorFrame> frames;
  std::vector<GroundTruth> truths;
};

Recorded writeEpisode(const std::string& dir, std::uint64_t seed, std::int64_t steps, bool with_truth,
                      const SensorSuite& suite = makeSuite()) {
  Rng rng(seed, "test_episode");
  EpisodeInfo info;
  info.name = "synthetic";
  info.source = "test_episode.cc";
  info.seed = seed;
  info.step_ns = kStepNs;
  info.start_ns = kStartNs;
  info.spec = "scene: synthetic\nseed: " + std::to_string(seed) + "\n";
  EpisodeWriter w(dir, suite, info);
  Recorded r;
  for (std::int64_t k = 0; k < steps; ++k) {
    r.commands.push_back({rng.normal(), rng.normal(), rng.normal()});
    r.frames.push_back(makeFrame(rng, k, suite));
    if (with_truth) r.truths.push_back(makeTruth(rng, k));
    w.write(r.commands.back(), r.frames.back(), with_truth ? &r.truths.back() : nullptr);
  }
  w.finish();
  return r;
}

// ---- exact comparison: tests/support/expect_same.h ----------------------------------------------

using leash::testing::expectFrame;
using leash::testing::expectSuite;
using leash::testing::expectTruth;
using leash::testing::sameBits;

// ---- file helpers -------------------------------------------------------------------------------

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeFile(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// Drops `rel` from episode.json's size list, so the reader's parser (not the size check) meets a
/// damaged file.
void unlistFile(const fs::path& dir, const std::string& rel) {
  nlohmann::json j = nlohmann::json::parse(readFile(dir / "episode.json"));
  j["files"].erase(rel);
  writeFile(dir / "episode.json", j.dump(2) + "\n");
}

/// Opens the episode and replays every step; returns the InputError message, "" if it all worked.
/// Any other exception fails the test.
std::string replayAll(const std::string& dir) {
  try {
    RecordedEpisode ep(dir);
    SensorFrame frame;
    GroundTruth truth;
    while (!ep.done()) ep.step({}, frame, &truth);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string errorOf(const std::string& dir) {
  const std::string e = replayAll(dir);
  EXPECT_NE(e, "") << "expected an InputError for " << dir;
  return e;
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

class EpisodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / (std::string("leash_episode_") + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string dir(const std::string& name) const { return (root_ / name).string(); }
  fs::path root_;
};

// ---- tests --------------------------------------------------------------------------------------

TEST_F(EpisodeTest, RoundTripIsExactFieldByField) {
  const std::string d = dir("ep");
  const SensorSuite suite = makeSuite();
  const Recorded r = writeEpisode(d, 42, 40, true, suite);

  RecordedEpisode ep(d);
  EXPECT_FALSE(ep.closedLoop());
  EXPECT_TRUE(ep.hasGroundTruth());
  EXPECT_EQ(ep.numSteps(), 40);
  EXPECT_EQ(ep.stepNs(), kStepNs);
  EXPECT_EQ(ep.now(), kStartNs);
  EXPECT_EQ(ep.info().name, "synthetic");
  EXPECT_EQ(ep.info().source, "test_episode.cc");
  EXPECT_EQ(ep.info().seed, 42u);
  EXPECT_EQ(ep.info().start_ns, kStartNs);
  ASSERT_TRUE(ep.info().spec.has_value());
  EXPECT_EQ(*ep.info().spec, "scene: synthetic\nseed: 42\n");
  expectSuite(ep.sensors(), suite);

  std::size_t lidar = 0, depth = 0, det = 0, aoa = 0, people = 0;
  SensorFrame frame;
  GroundTruth truth;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    ASSERT_FALSE(ep.done());
    const VelocityCommand c = ep.recordedCommand(static_cast<std::int64_t>(k));
    EXPECT_BITS(c.vx_mps, r.commands[k].vx_mps);
    EXPECT_BITS(c.vy_mps, r.commands[k].vy_mps);
    EXPECT_BITS(c.yaw_rate_radps, r.commands[k].yaw_rate_radps);
    ep.step({9.0, 9.0, 9.0}, frame, &truth);  // open loop: the command changes nothing
    EXPECT_EQ(ep.now(), r.frames[k].t_ns);
    expectFrame(frame, r.frames[k]);
    expectTruth(truth, r.truths[k]);
    lidar += frame.lidar.size();
    depth += frame.depth.size();
    det += frame.detections.size();
    aoa += frame.aoa.size();
    people += truth.people.size();
  }
  EXPECT_TRUE(ep.done());
  // The synthetic episode really exercises every kind (including two AoA capture segments).
  EXPECT_GT(lidar, 10u);
  EXPECT_GT(depth, 10u);
  EXPECT_GT(det, 10u);
  EXPECT_EQ(aoa, 10u);
  EXPECT_GT(people, 20u);
  EXPECT_THROW(ep.step({}, frame, &truth), std::logic_error);
  EXPECT_THROW(ep.recordedCommand(40), std::out_of_range);

  ep.rewind();
  EXPECT_EQ(ep.now(), kStartNs);
  ep.step({}, frame, nullptr);
  expectFrame(frame, r.frames[0]);
}

TEST_F(EpisodeTest, WithoutGroundTruthTheTruthIsLeftAlone) {
  const std::string d = dir("ep");
  const Recorded r = writeEpisode(d, 3, 8, false);
  EXPECT_FALSE(fs::exists(fs::path(d) / "truth.csv"));
  RecordedEpisode ep(d);
  EXPECT_FALSE(ep.hasGroundTruth());
  SensorFrame frame;
  GroundTruth truth;
  truth.leader_id = 77;
  for (const SensorFrame& f : r.frames) {
    ep.step({}, frame, &truth);
    expectFrame(frame, f);
  }
  EXPECT_EQ(truth.leader_id, 77);
}

TEST_F(EpisodeTest, SuiteWithoutSensorsAndEmptyStepsRoundTrips) {
  SensorSuite bare;
  bare.footprint = {1.0, 0.5, 0.25};
  EpisodeInfo info;
  info.step_ns = 10;
  info.start_ns = -20;
  {
    EpisodeWriter w(dir("ep"), bare, info);
    SensorFrame f;
    for (int k = 0; k < 3; ++k) {
      f.t_ns = -20 + (k + 1) * 10;
      w.write({}, f, nullptr);
    }
    w.finish();
  }
  RecordedEpisode ep(dir("ep"));
  expectSuite(ep.sensors(), bare);
  EXPECT_FALSE(ep.info().spec.has_value());
  SensorFrame frame;
  int steps = 0;
  while (!ep.done()) {
    ep.step({}, frame, nullptr);
    EXPECT_TRUE(frame.empty());
    ++steps;
  }
  EXPECT_EQ(steps, 3);
  EXPECT_EQ(ep.now(), 10);
}

TEST_F(EpisodeTest, HasAoaWithoutCyclesReadsBack) {
  SensorSuite s = makeSuite();
  EpisodeInfo info;
  info.step_ns = kStepNs;
  {
    EpisodeWriter w(dir("ep"), s, info);
    SensorFrame f;
    f.t_ns = kStepNs;
    w.write({}, f, nullptr);
    w.finish();
  }
  EXPECT_EQ(replayAll(dir("ep")), "");
}

TEST_F(EpisodeTest, SameSeedWritesByteIdenticalEpisodes) {
  writeEpisode(dir("a"), 11, 25, true);
  writeEpisode(dir("b"), 11, 25, true);
  writeEpisode(dir("c"), 12, 25, true);
  std::size_t files = 0;
  bool any_difference_to_c = false;
  for (const auto& e : fs::recursive_directory_iterator(dir("a"))) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir("a"));
    EXPECT_EQ(readFile(e.path()), readFile(fs::path(dir("b")) / rel)) << rel;
    if (fs::exists(fs::path(dir("c")) / rel) && readFile(e.path()) != readFile(fs::path(dir("c")) / rel))
      any_difference_to_c = true;
    ++files;
  }
  EXPECT_GT(files, 15u);
  EXPECT_TRUE(any_difference_to_c);
}

TEST_F(EpisodeTest, OverwritesAnEpisodeButRefusesOtherFolders) {
  const std::string d = dir("ep");
  writeEpisode(d, 1, 30, true);
  writeFile(fs::path(d) / "notes.txt", "mine");
  const Recorded r = writeEpisode(d, 2, 5, false);  // fewer scans, no truth: old files must be gone
  EXPECT_FALSE(fs::exists(fs::path(d) / "truth.csv"));
  EXPECT_FALSE(fs::exists(fs::path(d) / "lidar" / "scan_000005.pcd"));
  EXPECT_EQ(readFile(fs::path(d) / "notes.txt"), "mine");
  RecordedEpisode ep(d);
  EXPECT_EQ(ep.numSteps(), 5);
  EXPECT_EQ(ep.info().seed, 2u);

  const std::string other = dir("other");
  fs::create_directories(other);
  writeFile(fs::path(other) / "data.bin", "x");
  EpisodeInfo info;
  info.step_ns = 1;
  try {
    EpisodeWriter w(other, makeSuite(), info);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), other + ": exists, is not empty and is not an episode folder; refusing to "
                                             "overwrite it");
  }
  EXPECT_EQ(readFile(fs::path(other) / "data.bin"), "x");
}

TEST_F(EpisodeTest, WriterRejectsInconsistentSteps) {
  EpisodeInfo info;
  info.step_ns = kStepNs;
  info.start_ns = kStartNs;
  const SensorSuite suite = makeSuite();
  {
    EpisodeWriter w(dir("t"), suite, info);
    SensorFrame f;
    f.t_ns = kStartNs + 2 * kStepNs;
    try {
      w.write({}, f, nullptr);
      FAIL() << "expected invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                "EpisodeWriter::write: step 0 frame t_ns 1010000000 is not start_ns + (step + 1) * step_ns = "
                "1005000000");
    }
    EXPECT_THROW(w.finish(), std::logic_error);
  }
  EXPECT_NE(errorOf(dir("t")).find("episode.json is missing"), std::string::npos);
  {
    EpisodeWriter w(dir("g"), suite, info);
    SensorFrame f;
    GroundTruth g;
    f.t_ns = kStartNs + kStepNs;
    w.write({}, f, &g);
    f.t_ns += kStepNs;
    try {
      w.write({}, f, nullptr);
      FAIL() << "expected invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                "EpisodeWriter::write: step 1 has no ground truth but earlier steps had it");
    }
  }
  {
    EpisodeWriter w(dir("o"), suite, info);
    SensorFrame f;
    GroundTruth g;
    f.t_ns = kStartNs + kStepNs;
    w.write({}, f, &g);
    f.t_ns += kStepNs;
    g.X_WO.yaw = 0.5;
    try {
      w.write({}, f, &g);
      FAIL() << "expected invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "EpisodeWriter::write: step 1 ground truth X_WO differs from the first step's "
                                       "(the format holds one odometry frame per episode)");
    }
  }
  {
    EpisodeWriter w(dir("c"), suite, info);
    SensorFrame f;
    f.t_ns = kStartNs + kStepNs;
    f.depth.push_back({});
    f.depth.back().camera = 2;
    try {
      w.write({}, f, nullptr);
      FAIL() << "expected invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "EpisodeWriter::write: depth image of camera 2, but the suite has 2 cameras");
    }
  }
  EXPECT_THROW(EpisodeWriter(dir("z"), suite, EpisodeInfo{}), std::invalid_argument);  // step_ns 0
}

TEST_F(EpisodeTest, MissingEpisodeJsonIsAnIncompleteEpisode) {
  const std::string d = dir("ep");
  writeEpisode(d, 5, 6, true);
  fs::remove(fs::path(d) / "episode.json");
  EXPECT_EQ(errorOf(d), d + ": not a complete episode: episode.json is missing (the writer did not finish)");
  EXPECT_EQ(errorOf(dir("nothing")), dir("nothing") + ": not an episode folder (no such folder)");

  // A writer that is destroyed without finish() leaves the same incomplete folder.
  const std::string u = dir("unfinished");
  {
    EpisodeInfo info;
    info.step_ns = kStepNs;
    EpisodeWriter w(u, makeSuite(), info);
  }
  EXPECT_EQ(errorOf(u), u + ": not a complete episode: episode.json is missing (the writer did not finish)");
}

// episode.json and the files it does not list are read whole, so each must be a regular file: a folder
// as episode.json escaped as std::ios_base::failure ("internal error" on the command line), a FIFO
// blocked the reader and /dev/zero filled memory.
TEST_F(EpisodeTest, FilesThatAreNotRegularAreBadInput) {
  const std::string d = dir("ep");
  writeEpisode(d, 5, 6, true);
  const fs::path json = fs::path(d) / "episode.json";
  const fs::path steps = fs::path(d) / "steps.csv";
  const std::string saved_json = readFile(json);
  fs::remove(json);
  fs::create_directory(json);
  EXPECT_EQ(errorOf(d), json.string() + ": is a folder, expected a regular file");
  fs::remove(json);
  writeFile(json, saved_json);

  unlistFile(d, "steps.csv");
  fs::remove(steps);
  fs::create_directory(steps);
  EXPECT_EQ(errorOf(d), steps.string() + ": is a folder, expected a regular file");
  fs::remove(steps);
  ASSERT_EQ(::mkfifo(steps.c_str(), 0600), 0);
  EXPECT_EQ(errorOf(d), steps.string() + ": is a FIFO, expected a regular file");
  fs::remove(steps);
  fs::create_symlink("/dev/zero", steps);
  EXPECT_EQ(errorOf(d), steps.string() + ": is a device, expected a regular file");
  fs::remove(steps);
  fs::create_symlink("no_such_file.csv", steps);
  EXPECT_EQ(errorOf(d), steps.string() + ": cannot open: No such file or directory");
}

TEST_F(EpisodeTest, TruncatedFilesAreNamedBySizeCheck) {
  const std::string d = dir("ep");
  writeEpisode(d, 6, 30, true);
  for (const std::string rel : {"steps.csv", "odometry.csv", "lidar.csv", "depth.csv", "detections.jsonl",
                                "aoa.csv", "truth.csv", "truth_people.csv", "lidar/scan_000002.pcd",
                                "depth/camera_1.f32", "aoa.sigmf-meta", "aoa.sigmf-data"}) {
    const fs::path p = fs::path(d) / rel;
    const std::string saved = readFile(p);
    writeFile(p, saved.substr(0, saved.size() / 2));
    EXPECT_EQ(errorOf(d), p.string() + ": truncated or changed: " + std::to_string(saved.size() / 2) +
                              " bytes, episode.json says " + std::to_string(saved.size()));
    writeFile(p, saved);
  }
  EXPECT_EQ(replayAll(d), "");
}

TEST_F(EpisodeTest, ParserErrorsNameFileAndLine) {
  const std::string d = dir("ep");
  writeEpisode(d, 7, 30, true);
  const fs::path root(d);
  auto expectError = [&](const std::string& rel, const std::string& content, const std::string& message) {
    const std::string saved = readFile(root / rel);
    const std::string saved_json = readFile(root / "episode.json");
    unlistFile(root, rel);
    writeFile(root / rel, content);
    EXPECT_EQ(errorOf(d), (root / rel).string() + message) << rel;
    writeFile(root / rel, saved);
    writeFile(root / "episode.json", saved_json);
  };
  const std::string steps = readFile(root / "steps.csv");
  const std::string odo = readFile(root / "odometry.csv");
  const std::size_t odo_line2 = odo.find('\n') + 1;
  expectError("steps.csv", steps.substr(0, steps.size() - 1), ":31: truncated: the last line has no line end");
  expectError("steps.csv", steps.substr(0, steps.rfind('\n', steps.size() - 2) + 1), ": 29 steps, episode.json says 30");
  expectError("steps.csv", "step,t_ns\n", ":1: expected the header '"
                                          "step,t_ns,vx_mps,vy_mps,yaw_rate_radps,odometry,lidar,depth,detections,aoa', "
                                          "got 'step,t_ns'");
  expectError("odometry.csv", odo.substr(0, odo_line2) + "0,12x" + odo.substr(odo.find(',', odo_line2 + 2)),
              ":2: column 't_ns': expected an integer, got '12x'");
  expectError("odometry.csv", odo.substr(0, odo_line2) + "0,1,2\n", ":2: expected 8 columns, got 3");
  expectError("odometry.csv", odo.substr(0, odo_line2),
              ": 0 rows, steps.csv announces " + std::to_string(std::count(odo.begin(), odo.end(), '\n') - 1));
  const std::string det = readFile(root / "detections.jsonl");
  expectError("detections.jsonl", "{\"step\": 0, \"t_ns\": 1}\n", ":1: field 'camera': missing");
  expectError("detections.jsonl", "{oops\n" + det.substr(det.find('\n') + 1),
              std::string(":1: invalid JSON: ") +
                  [] {
                    try {
                      const nlohmann::json j = nlohmann::json::parse("{oops");
                      return j.dump();
                    } catch (const nlohmann::json::exception& e) {
                      return std::string(e.what());
                    }
                    return std::string();
                  }());
  const std::string truth = readFile(root / "truth.csv");
  const std::size_t t2 = truth.find('\n') + 1;
  const std::string row = truth.substr(t2, truth.find('\n', t2) - t2);
  std::string bad = row;
  bad[bad.rfind(',') - 1] = '7';  // collision_people
  expectError("truth.csv", truth.substr(0, t2) + bad + truth.substr(truth.find('\n', t2)),
              ":2: column 'collision_people': expected 0 or 1, got '7'");

  // A corrupt PCD header is found when its step is replayed.
  const fs::path pcd = root / "lidar" / "scan_000000.pcd";
  std::string bytes = readFile(pcd);
  bytes[bytes.find("WIDTH 4") + 6] = '5';
  writeFile(pcd, bytes);
  EXPECT_EQ(errorOf(d), pcd.string() + ": not the PCD header lidar.csv implies (binary x y z range azimuth ring "
                                       "valid hit_id, WIDTH 4, HEIGHT 90)");
}

// The last step's time start_ns + num_steps * step_ns must fit the int64 ns clock; INT64_MAX
// overflowed while steps.csv was checked (reproducer episode_start_ns_overflow.episode.json).
TEST_F(EpisodeTest, StepTimesBeyondTheClockAreBadInput) {
  const std::string d = dir("ep");
  writeEpisode(d, 7, 30, true);
  const fs::path json = fs::path(d) / "episode.json";
  nlohmann::json j = nlohmann::json::parse(readFile(json));
  j["info"]["start_ns"] = std::numeric_limits<std::int64_t>::max();
  writeFile(json, j.dump(2) + "\n");
  EXPECT_EQ(errorOf(d), json.string() + ": field 'info.start_ns': start_ns 9223372036854775807 + num_steps 30 x "
                                        "step_ns 5000000 is beyond the int64 nanosecond clock");
  j["info"]["start_ns"] = std::numeric_limits<std::int64_t>::max() - 30 * kStepNs;  // the last step fits exactly
  writeFile(json, j.dump(2) + "\n");
  EXPECT_NE(errorOf(d).find("steps.csv:2: t_ns"), std::string::npos);  // then steps.csv's times disagree
  j["info"]["start_ns"] = kStartNs;
  j["info"]["step_ns"] = std::numeric_limits<std::int64_t>::max() / 2;
  writeFile(json, j.dump(2) + "\n");
  EXPECT_EQ(errorOf(d), json.string() + ": field 'info.start_ns': start_ns 1000000000 + num_steps 30 x step_ns "
                                        "4611686018427387903 is beyond the int64 nanosecond clock");
}

// Version 2 holds the base's limits and X_WO; version 1 episodes read as before (no limits, X_WO the
// identity); other versions and bad values are named.
TEST_F(EpisodeTest, FormatVersionsAndTheFieldsVersionTwoAdded) {
  const std::string d = dir("ep");
  writeEpisode(d, 7, 30, true);
  const fs::path json = fs::path(d) / "episode.json";
  const nlohmann::json saved = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(saved["format_version"], 2);
  auto withJson = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = saved;
    change(j);
    writeFile(json, j.dump(2) + "\n");
    return errorOf(d);
  };
  const std::string at = json.string() + ": field ";
  EXPECT_EQ(withJson([](nlohmann::json& j) { j["format_version"] = 3; }),
            at + "'format_version': version 3 is not supported (this leash reads 1 to 2)");
  EXPECT_EQ(withJson([](nlohmann::json& j) { j["format_version"] = 0; }),
            at + "'format_version': version 0 is not supported (this leash reads 1 to 2)");
  EXPECT_EQ(withJson([](nlohmann::json& j) { j["sensors"]["limits"]["max_accel_mps2"] = -0.5; }),
            at + "'sensors.limits.max_accel_mps2': expected a number >= 0, got -0.5");
  EXPECT_EQ(withJson([](nlohmann::json& j) { j["sensors"].erase("limits"); }), at + "'sensors.limits': missing");
  EXPECT_EQ(withJson([](nlohmann::json& j) { j.erase("truth_X_WO"); }), at + "'truth_X_WO': missing");
  EXPECT_EQ(withJson([](nlohmann::json& j) { j["truth_X_WO"]["yaw_rad"] = "north"; }),
            at + "'truth_X_WO.yaw_rad': expected a number, got \"north\"");
  // The same episode as version 1, without the new fields, replays with unknown limits and X_WO = identity.
  nlohmann::json v1 = saved;
  v1["format_version"] = 1;
  v1["sensors"].erase("limits");
  v1.erase("truth_X_WO");
  writeFile(json, v1.dump(2) + "\n");
  RecordedEpisode ep(d);
  EXPECT_EQ(ep.sensors().limits.max_vx_mps, 0.0);
  SensorFrame frame;
  GroundTruth truth;
  truth.X_WO = {5.0, 5.0, 1.0};
  ep.step({}, frame, &truth);
  EXPECT_EQ(truth.X_WO.x, 0.0);
  EXPECT_EQ(truth.X_WO.yaw, 0.0);
}

// The shared reproducers of the episode format (tests/datasets/recorded/reproducers/*.episode.json),
// each as the episode.json of a folder: an InputError naming it, no crash (the CLI walk,
// test_reproducers_cli.py, checks the same files through `leash validate`, exit 2).
TEST_F(EpisodeTest, ReproducersAreInputErrors) {
  const fs::path folder = fs::path(LEASH_SOURCE_DIR) / "tests/datasets/recorded/reproducers";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = ".episode.json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    SCOPED_TRACE(name);
    const std::string d = dir(name);
    writeEpisode(d, 7, 120, true);
    fs::copy_file(entry.path(), fs::path(d) / "episode.json", fs::copy_options::overwrite_existing);
    EXPECT_TRUE(startsWith(errorOf(d), (fs::path(d) / "episode.json").string() + ": "));
    ++seen;
  }
  EXPECT_GT(seen, 0);
}

// The fuzz targets mutate one file of this committed episode at a time; it must replay cleanly, or
// they would fuzz an error path only.
TEST(EpisodeFuzzSeed, TheSeedEpisodeReplaysEveryStep) {
  RecordedEpisode ep(std::string(LEASH_SOURCE_DIR) + "/tests/fuzz/episode");
  EXPECT_EQ(ep.numSteps(), 120);
  // It is a format_version 1 episode: no limits (unknown, 0) and X_WO the identity.
  EXPECT_EQ(ep.sensors().limits.max_vx_mps, 0.0);
  EXPECT_EQ(ep.sensors().limits.max_yaw_accel_radps2, 0.0);
  SensorFrame frame;
  GroundTruth truth;
  std::size_t scans = 0, images = 0, detections = 0, cycles = 0, people = 0;
  while (!ep.done()) {
    ep.step({}, frame, &truth);
    scans += frame.lidar.size();
    images += frame.depth.size();
    detections += frame.detections.size();
    cycles += frame.aoa.size();
    people += truth.people.size();
  }
  // Every file kind holds data for the targets to start from.
  EXPECT_GT(scans, 0u);
  EXPECT_GT(images, 0u);
  EXPECT_GT(detections, 0u);
  EXPECT_GT(cycles, 0u);
  EXPECT_GT(people, 0u);
  EXPECT_EQ(truth.X_WO.x, 0.0);
  EXPECT_EQ(truth.X_WO.y, 0.0);
  EXPECT_EQ(truth.X_WO.yaw, 0.0);
}

// PCD files found by fuzz_episode_pcd (tests/datasets/recorded/reproducers/*.pcd), each as the first
// scan of the fuzz seed episode: PCL's header parser read one line past "DATA binary" and threw
// std::out_of_range on point data starting with "DATA"; the reader now reads the points itself.
TEST_F(EpisodeTest, FuzzedPcdFilesAreReadByTheReaderNotPcl) {
  const fs::path folder = fs::path(LEASH_SOURCE_DIR) / "tests/datasets/recorded/reproducers";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".pcd") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const fs::path d = root_ / entry.path().filename();
    fs::copy(fs::path(LEASH_SOURCE_DIR) / "tests/fuzz/episode", d, fs::copy_options::recursive);
    const fs::path pcd = d / "lidar" / "scan_000000.pcd";
    unlistFile(d, "lidar/scan_000000.pcd");
    fs::copy_file(entry.path(), pcd, fs::copy_options::overwrite_existing);
    EXPECT_TRUE(startsWith(errorOf(d.string()), pcd.string() + ": ")) << errorOf(d.string());
    ++seen;
  }
  EXPECT_GT(seen, 0);
  // A valid scan whose first point's x has the bytes "DATA" (13.27 m) replays exactly.
  const std::string d = dir("data_x");
  fs::copy(fs::path(LEASH_SOURCE_DIR) / "tests/fuzz/episode", d, fs::copy_options::recursive);
  const fs::path pcd = fs::path(d) / "lidar" / "scan_000000.pcd";
  std::string bytes = readFile(pcd);
  const std::size_t data = bytes.find("DATA binary\n") + 12;
  bytes.replace(data, 4, "DATA");
  writeFile(pcd, bytes);
  RecordedEpisode ep(d);
  SensorFrame frame;
  while (frame.lidar.empty()) ep.step({}, frame, nullptr);
  float x = 0.0f;
  std::memcpy(&x, "DATA", 4);
  EXPECT_EQ(frame.lidar[0].points[0].x, x);
}

// A number beyond double range in the episode's SigMF metadata is the SigMF reader's InputError.
TEST_F(EpisodeTest, AoaMetaNumberBeyondDoubleRangeIsBadInput) {
  const std::string d = dir("ep");
  writeEpisode(d, 7, 30, true);
  const fs::path meta = fs::path(d) / "aoa.sigmf-meta";
  unlistFile(d, "aoa.sigmf-meta");
  std::string text = readFile(meta);
  const std::string key = "\"core:sample_rate\":";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t value = text.find_first_not_of(' ', at + key.size());
  text.replace(value, text.find_first_of(",\n}", value) - value, "0.0567E2455");
  writeFile(meta, text);
  EXPECT_EQ(errorOf(d), meta.string() + ": invalid JSON: number overflow parsing '0.0567E2455'");
}

/// Damages each kind of file at many offsets (truncation, and byte flips with the size check out of
/// the way): every copy either replays or gives an InputError naming the damaged file; nothing crashes.
TEST_F(EpisodeTest, FuzzedFilesGiveInputErrorsNeverCrashes) {
  const std::string d = dir("ep");
  writeEpisode(d, 8, 24, true);
  const fs::path root(d);
  Rng rng(99, "fuzz");
  int errors = 0, clean = 0;
  for (const std::string rel : {"episode.json", "steps.csv", "odometry.csv", "lidar.csv", "depth.csv",
                                "detections.jsonl", "aoa.csv", "truth.csv", "truth_people.csv",
                                "lidar/scan_000001.pcd", "depth/camera_0.f32", "aoa.sigmf-meta", "aoa.sigmf-data"}) {
    const std::string saved_json = readFile(root / "episode.json");
    if (rel != "episode.json") unlistFile(root, rel);
    const std::string unlisted_json = readFile(root / "episode.json");
    const fs::path p = root / rel;
    const std::string saved = readFile(p);
    for (int trial = 0; trial < 40; ++trial) {
      std::string damaged = saved;
      if (trial < 15) {
        damaged.resize(static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(saved.size()) - 1)));
      } else {
        const int flips = static_cast<int>(rng.uniformInt(1, 6));
        for (int i = 0; i < flips; ++i) {
          const auto at = static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(saved.size()) - 1));
          damaged[at] = static_cast<char>(rng.uniformInt(0, 255));
        }
      }
      writeFile(p, damaged);
      const std::string e = replayAll(d);
      if (e.empty()) {
        ++clean;
      } else {
        ++errors;
        // The message names the damaged file (the SigMF pair may name its partner).
        const std::string named = rel.rfind("aoa.sigmf", 0) == 0 ? (root / "aoa.sigmf").string() : p.string();
        EXPECT_TRUE(startsWith(e, named) || rel == "episode.json") << rel << " trial " << trial << ": " << e;
      }
      if (rel == "episode.json") writeFile(root / "episode.json", unlisted_json);
    }
    writeFile(p, saved);
    writeFile(root / "episode.json", saved_json);
  }
  EXPECT_GT(errors, 300);
  EXPECT_EQ(replayAll(d), "");
  std::printf("fuzz: %d copies rejected with InputError, %d replayed\n", errors, clean);
}

}  // namespace
}  // namespace leash::recorded
