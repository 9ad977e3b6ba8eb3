// ETH/UCY reader and replay: exact reproduction at the file's own rows, interpolation, the transform,
// the error messages, and the real files of ../shared/datasets/ethucy (skipped when absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/recorded/ethucy.h"

namespace leash::recorded {
namespace {

namespace fs = std::filesystem;

/// A fresh temporary folder per test, removed afterwards.
class EthUcyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("leash_ethucy_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  static EthUcyParams params(double period_s = 0.4) {
    EthUcyParams p;
    p.frame_period_s = period_s;
    return p;
  }
  template <class Fn>
  static std::string inputErrorOf(Fn&& fn) {
    try {
      fn();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  }
  fs::path dir_;
};

// Two people; person 2 enters late and leaves early; person 1 turns at frame 20.
const char* kSmall =
    "0\t1.0\t0.0\t0.0\n"
    "10\t1.0\t1.0\t0.0\n"
    "10\t2.0\t5.0\t5.0\n"
    "20\t1.0\t2.0\t0.0\n"
    "20\t2.0\t5.0\t6.0\n"
    "30\t1.0\t2.0\t2.0\n";

TEST_F(EthUcyTest, ReadsTracksSortedById) {
  const auto tracks = readEthUcy(write("a.txt", kSmall), params());
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  EXPECT_EQ(tracks[1].id, 2);
  ASSERT_EQ(tracks[0].points.size(), 4u);
  EXPECT_EQ(tracks[0].points[3].frame, 30);
  EXPECT_EQ(tracks[0].points[3].t_ns, 1'200'000'000);  // 30 / 10 * 0.4 s
  EXPECT_EQ(tracks[1].points[0].t_ns, 400'000'000);
}

TEST_F(EthUcyTest, ReplayReproducesRowsExactlyAndInterpolatesMidway) {
  const auto tracks = readEthUcy(write("a.txt", kSmall), params());
  const EthUcyReplay replay(tracks);
  EXPECT_EQ(replay.startTime(), 0);
  EXPECT_EQ(replay.endTime(), 1'200'000'000);
  for (const auto& track : tracks)
    for (const auto& p : track.points) {
      const auto st = replay.stateAt(track.id, p.t_ns);
      ASSERT_TRUE(st.has_value());
      EXPECT_EQ(st->x_m, p.x_m);  // exact, not approximately
      EXPECT_EQ(st->y_m, p.y_m);
    }
  // Midway between frames 10 and 20 person 1 walks +x at 1 m / 0.4 s.
  const auto mid = replay.stateAt(1, 600'000'000);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->x_m, 1.5);
  EXPECT_DOUBLE_EQ(mid->y_m, 0.0);
  EXPECT_DOUBLE_EQ(mid->vx_mps, 2.5);
  EXPECT_DOUBLE_EQ(mid->vy_mps, 0.0);
  // A quarter into the last segment (turned to +y).
  const auto q = replay.stateAt(1, 900'000'000);
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ(q->x_m, 2.0);
  EXPECT_DOUBLE_EQ(q->y_m, 0.5);
  EXPECT_DOUBLE_EQ(q->vy_mps, 5.0);
  // At a row's time the velocity is that of the segment starting there; at the last row, the one ending there.
  EXPECT_DOUBLE_EQ(replay.stateAt(1, 800'000'000)->vy_mps, 5.0);
  EXPECT_DOUBLE_EQ(replay.stateAt(1, 1'200'000'000)->vy_mps, 5.0);
  EXPECT_DOUBLE_EQ(replay.stateAt(2, 800'000'000)->vy_mps, 2.5);
}

TEST_F(EthUcyTest, PeopleAppearAndDisappearAtTheirFirstAndLastRow) {
  const EthUcyReplay replay(readEthUcy(write("a.txt", kSmall), params()));
  EXPECT_FALSE(replay.stateAt(2, 399'999'999).has_value());
  EXPECT_TRUE(replay.stateAt(2, 400'000'000).has_value());
  EXPECT_TRUE(replay.stateAt(2, 800'000'000).has_value());
  EXPECT_FALSE(replay.stateAt(2, 800'000'001).has_value());
  EXPECT_FALSE(replay.stateAt(1, -1).has_value());
  EXPECT_FALSE(replay.stateAt(1, 1'200'000'001).has_value());
  EXPECT_FALSE(replay.stateAt(7, 0).has_value());  // unknown id
  EXPECT_EQ(replay.statesAt(0).size(), 1u);
  const auto both = replay.statesAt(600'000'000);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].id, 1);
  EXPECT_EQ(both[1].id, 2);
  EXPECT_DOUBLE_EQ(both[1].y_m, 5.5);
  EXPECT_TRUE(replay.statesAt(1'300'000'000).empty());
}

TEST_F(EthUcyTest, GapsLongerThanMaxGapAreNotInterpolated) {
  // Person 1 is annotated at frames 0, 10, then again at 50 (a 1.6 s gap at 0.4 s per step).
  const std::string path = write("gap.txt", "0 1.0 0 0\n10 1.0 1 0\n50 1.0 5 0\n60 1.0 6 0\n");
  const auto tracks = readEthUcy(path, params());
  const EthUcyReplay bridged(tracks);
  ASSERT_TRUE(bridged.stateAt(1, 1'200'000'000).has_value());
  EXPECT_DOUBLE_EQ(bridged.stateAt(1, 1'200'000'000)->x_m, 3.0);
  const EthUcyReplay strict(tracks, 0.5);
  EXPECT_FALSE(strict.stateAt(1, 1'200'000'000).has_value());
  EXPECT_FALSE(strict.stateAt(1, 400'000'001).has_value());
  ASSERT_TRUE(strict.stateAt(1, 400'000'000).has_value());
  EXPECT_DOUBLE_EQ(strict.stateAt(1, 400'000'000)->vx_mps, 2.5);  // segment ending there
  ASSERT_TRUE(strict.stateAt(1, 2'000'000'000).has_value());
  EXPECT_DOUBLE_EQ(strict.stateAt(1, 2'000'000'000)->vx_mps, 2.5);  // segment starting there
}

TEST_F(EthUcyTest, TransformRotatesTranslatesOffsetsAndWindows) {
  EthUcyParams p = params(0.5);
  p.rotation_deg = 90.0;
  p.translation_x_m = 10.0;
  p.translation_y_m = -2.0;
  p.time_window_start_s = 0.5;  // frame 10
  p.time_window_end_s = 1.0;    // frame 20
  p.time_offset_s = 3.0;
  const auto tracks = readEthUcy(write("a.txt", kSmall), p);
  ASSERT_EQ(tracks.size(), 2u);
  ASSERT_EQ(tracks[0].points.size(), 2u);  // frames 10 and 20 of person 1
  EXPECT_EQ(tracks[0].points[0].frame, 10);
  EXPECT_EQ(tracks[0].points[0].t_ns, 3'000'000'000);
  EXPECT_EQ(tracks[0].points[1].t_ns, 3'500'000'000);
  // (1, 0) rotated by +90 deg is (0, 1), then translated.
  EXPECT_NEAR(tracks[0].points[0].x_m, 10.0, 1e-12);
  EXPECT_NEAR(tracks[0].points[0].y_m, -1.0, 1e-12);
  EXPECT_NEAR(tracks[0].points[1].x_m, 10.0, 1e-12);
  EXPECT_NEAR(tracks[0].points[1].y_m, 0.0, 1e-12);
  // (5, 6) -> (-6, 5) -> (4, 3).
  EXPECT_NEAR(tracks[1].points[1].x_m, 4.0, 1e-12);
  EXPECT_NEAR(tracks[1].points[1].y_m, 3.0, 1e-12);
  // Velocity rotates with the positions: person 1 walked +x in the file, so +y in the world.
  const EthUcyReplay replay(tracks);
  const auto st = replay.stateAt(1, 3'250'000'000);
  ASSERT_TRUE(st.has_value());
  EXPECT_NEAR(st->vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(st->vy_mps, 2.0, 1e-12);
  // A window that keeps no row of person 1 after frame 20 and none at all of frame 30.
  EXPECT_FALSE(replay.stateAt(1, 4'000'000'000).has_value());
}

TEST_F(EthUcyTest, FramePeriodHasNoDefault) {
  EthUcyParams p;  // frame_period_s left unset
  try {
    p.validate();
    FAIL() << "validated without a frame period";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "frame_period_s");
    EXPECT_STREQ(e.what(), "frame_period_s: expected a number > 0, got 0");
  }
  EXPECT_THROW(readEthUcy(write("a.txt", kSmall), p), ParamError);
  p.frame_period_s = 0.4;
  p.time_window_start_s = 5.0;
  p.time_window_end_s = 4.0;
  try {
    p.validate();
    FAIL() << "validated an inverted window";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(),
                 "time_window_end_s: expected a negative value (no end) or a time >= "
                 "time_window_start_s (5), got 4");
  }
}

TEST_F(EthUcyTest, ErrorsNameFileLineAndExpectation) {
  const std::string missing = (dir_ / "nope.txt").string();
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(missing, params()); }),
            missing + ": cannot open ETH/UCY trajectory file");
  const std::string bad = write("bad.txt", "0 1.0 0 0\n\n10 1.0 abc 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(bad, params()); }),
            bad + ":3: expected 4 numbers 'frame ped_id x y', got '10 1.0 abc 0'");
  const std::string few = write("few.txt", "0 1.0 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(few, params()); }),
            few + ":1: expected 4 numbers 'frame ped_id x y', got '0 1.0 0'");
  const std::string many = write("many.txt", "0 1.0 0 0 7\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(many, params()); }),
            many + ":1: expected 4 numbers 'frame ped_id x y', got '0 1.0 0 0 7'");
  const std::string nan = write("nan.txt", "0 1.0 0 0\n10 1.0 nan 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(nan, params()); }),
            nan + ":2: non-finite number in '10 1.0 nan 0'");
  const std::string inf = write("inf.txt", "0 1.0 inf 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(inf, params()); }), inf + ":1: non-finite number in '0 1.0 inf 0'");
  const std::string frac = write("frac.txt", "0 1.5 0 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(frac, params()); }),
            frac + ":1: expected an integer frame and ped_id, got '0 1.5 0 0'");
  const std::string back = write("back.txt", "10 1.0 0 0\n10 2.0 0 0\n0 1.0 1 1\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(back, params()); }),
            back + ":3: person 1 frame 0 is not after its previous frame 10 (line 1)");
  const std::string dup = write("dup.txt", "10 1.0 0 0\n10 1.0 1 1\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(dup, params()); }),
            dup + ":2: person 1 frame 10 is not after its previous frame 10 (line 1)");
  const std::string empty = write("empty.txt", "\n  \n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(empty, params()); }), empty + ": no trajectory rows");
}

// The time window must hold rows, and may not end after the file does (a replay that silently thins
// out to nobody). The messages name the window and the file's time range.
TEST_F(EthUcyTest, EmptyWindowIsBadInputNamingWindowAndFileRange) {
  EthUcyParams p = params();  // kSmall spans file times 0 - 1.2 s
  p.time_window_start_s = 5.0;
  const std::string path = write("a.txt", kSmall);
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, p); }),
            path + ": no row in the time window [5 s, end of file] (file time = frame / frame_step * "
                   "frame_period_s); the file's rows span file times [0, 1.2] s");
  p.time_window_start_s = 0.45;  // between frames 10 (0.4 s) and 20 (0.8 s)
  p.time_window_end_s = 0.5;
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, p); }),
            path + ": no row in the time window [0.45, 0.5] s (file time = frame / frame_step * "
                   "frame_period_s); the file's rows span file times [0, 1.2] s");
}

TEST_F(EthUcyTest, WindowRunningPastTheEndOfTheFileIsBadInput) {
  EthUcyParams p = params();
  p.time_window_start_s = 0.8;
  p.time_window_end_s = 2.0;
  const std::string path = write("a.txt", kSmall);
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, p); }),
            path + ": the time window [0.8, 2] s runs past the end of the file, whose rows span file times "
                   "[0, 1.2] s; set time_window_end_s to at most 1.2, or to -1 to replay to the end");
  p.time_window_end_s = 1.2;  // the last row's time as printed (30 / 10 * 0.4 = 1.2000000000000002) is fine
  EXPECT_EQ(readEthUcy(path, p).size(), 2u);
  p.time_window_end_s = -1.0;
  EXPECT_EQ(readEthUcy(path, p).size(), 2u);
}

// Times beyond the simulated clock: a row's file time, or the offset, past 1e9 s (the int64 ns clock
// overflows at 9.2e9 s, and llround before it stops being exact). Found by fuzzing (reproducers
// ethucy_far_future.txt, ethucy_fuzz_minimized.txt).
TEST_F(EthUcyTest, TimesBeyondTheSimulatedClockAreBadInput) {
  const std::string far = write("far.txt", "300000000000 1.0 1.0 1.0\n300000000010 1.0 2.0 2.0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(far, params()); }),
            far + ":1: frame 300000000000 is at file time 12000000000 s (frame / frame_step * frame_period_s), "
                  "beyond the 1e9 s (about 31 years) a replay can place on the simulated clock");
  const std::string fuzz = write("fuzz.txt", "70\t36\t1\t5\n214748364780\t36\t8\t8");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(fuzz, params()); }),
            fuzz + ":2: frame 214748364780 is at file time 8589934591.2 s (frame / frame_step * frame_period_s), "
                   "beyond the 1e9 s (about 31 years) a replay can place on the simulated clock");
  EthUcyParams p = params();
  p.time_offset_s = 1e10;
  try {
    readEthUcy(write("a.txt", kSmall), p);
    FAIL() << "read with a time offset of 1e10 s";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "time_offset_s: expected a number in [-1e+09, 1e+09], got 1e+10");
  }
  p = params();
  p.max_gap_s = 1e300;
  EXPECT_THROW(p.validate(), ParamError);
}

TEST_F(EthUcyTest, FramesThatLandOnTheSameNanosecondAreBadInput) {
  const std::string path = write("a.txt", "0 1.0 0 0\n1 1.0 1 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, params(1e-12)); }),
            path + ":2: person 1 frame 1 lands on the same simulated nanosecond as its previous frame 0 "
                   "(line 1): frame_period_s 1e-12 is too small");
}

TEST_F(EthUcyTest, PositionsBeyondAMillionMetresAreBadInput) {
  const std::string path = write("a.txt", "0 1.0 0 0\n10 1.0 1e300 0\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, params()); }),
            path + ":2: position (1e+300, 0) is beyond 1e6 m of the file origin");
}

// File content quoted in a message is cut and escaped, so a binary file cannot flood the terminal.
TEST_F(EthUcyTest, BinaryContentIsQuotedEscapedAndCut) {
  std::string garbage = "\x1b[2J";
  garbage += std::string(200, 'x');
  const std::string path = write("bin.txt", garbage + "\n");
  EXPECT_EQ(inputErrorOf([&] { readEthUcy(path, params()); }),
            path + ":1: expected 4 numbers 'frame ped_id x y', got '\\x1b[2J" + std::string(73, 'x') + "...'");
}

// ---- the real files -------------------------------------------------------------------------------

const std::string kEthUcyDir = std::string(LEASH_SHARED_DIR) + "/datasets/ethucy";

struct RealFile {
  const char* name;
  double period_s;
  std::size_t people;
};

/// Median over all consecutive-step segments of the per-segment speed [m/s].
double medianSpeed(const std::vector<PersonTrack>& tracks, int frame_step, double period_s) {
  std::vector<double> speeds;
  for (const auto& t : tracks)
    for (std::size_t i = 1; i < t.points.size(); ++i) {
      if (t.points[i].frame - t.points[i - 1].frame != frame_step) continue;
      speeds.push_back(std::hypot(t.points[i].x_m - t.points[i - 1].x_m, t.points[i].y_m - t.points[i - 1].y_m) /
                       period_s);
    }
  std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
  return speeds[speeds.size() / 2];
}

TEST(EthUcyRealFiles, PersonCountsSpeedsAndExactReplay) {
  if (!fs::is_directory(kEthUcyDir))
    GTEST_SKIP() << "ETH/UCY data folder " << kEthUcyDir << " is absent; real-file checks skipped";
  const RealFile files[] = {{"biwi_hotel.txt", 0.4, 389}, {"crowds_zara01.txt", 0.4, 148},
                            {"biwi_eth.txt", 0.4 * 5.0 / 3.0, 360}};
  for (const RealFile& f : files) {
    SCOPED_TRACE(f.name);
    const std::string path = kEthUcyDir + "/" + f.name;
    EthUcyParams p;
    p.frame_period_s = f.period_s;
    const auto tracks = readEthUcy(path, p);
    EXPECT_EQ(tracks.size(), f.people);
    const double v50 = medianSpeed(tracks, p.frame_step, p.frame_period_s);
    std::printf("%s: %zu people, median walking speed %.3f m/s at %.4f s per step\n", f.name, tracks.size(),
                v50, f.period_s);
    EXPECT_GT(v50, 0.8);
    EXPECT_LT(v50, 1.8);

    // Every row of the file, read independently, is reproduced exactly at its own timestamp.
    const EthUcyReplay replay(tracks);
    std::ifstream in(path);
    std::string line;
    std::size_t rows = 0, exact = 0;
    while (std::getline(in, line)) {
      std::istringstream ss(line);
      double frame, id, x, y;
      if (!(ss >> frame >> id >> x >> y)) continue;
      ++rows;
      const auto st = replay.stateAt(static_cast<int>(id), secondsToNs(frame / 10.0 * f.period_s));
      if (st && st->x_m == x && st->y_m == y) ++exact;
    }
    EXPECT_GT(rows, 1000u);
    EXPECT_EQ(exact, rows);
  }
}

}  // namespace
}  // namespace leash::recorded
