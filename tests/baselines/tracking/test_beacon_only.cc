// The beacon-only tracker: the range in the corridor along the bearing, the placement through the
// mounts and the odometry, the median filter, and its states.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "leash/baselines/tracking/beacon_only.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::baselines::tracking {
namespace {

using leash::tracking::TrackState;

/// Returns the bearings it is given, one per call (the last one repeats); `valid` false after `invalid_from`.
class ScriptedEstimator final : public aoa::Estimator {
 public:
  std::vector<double> bearings;
  std::vector<double> seconds;  ///< a second candidate per call when not empty
  std::size_t next = 0, invalid_from = 1000;
  bool uses_walls = false;
  int wall_calls = 0;
  std::vector<aoa::KnownWall> walls;
  void setKnownWalls(const std::vector<aoa::KnownWall>& w) override {
    ++wall_calls;
    walls = w;
  }
  bool usesKnownWalls() const override { return uses_walls; }
  double hint_min = -1, hint_max = -1;
  void setRangeHint(double lo, double hi) override {
    hint_min = lo;
    hint_max = hi;
  }
  aoa::Estimate estimate(const AoaCycle&) override {
    aoa::Estimate e;
    e.valid = next < invalid_from;
    e.bearing_rad = bearings[std::min(next, bearings.size() - 1)];
    e.candidates[0].bearing_rad = e.bearing_rad;
    e.num_candidates = 1;
    if (!seconds.empty()) {
      e.candidates[1].bearing_rad = seconds[std::min(next, seconds.size() - 1)];
      e.candidates[1].relative_power = 0.5;
      e.num_candidates = 2;
    }
    ++next;
    return e;
  }
  const std::vector<double>& lastSpectrumDb() const override { return none_; }
  std::vector<double> spectrumGridRad() const override { return {}; }
  std::string name() const override { return "scripted"; }
  int snapshotsPerSlot() const override { return 1; }

 private:
  std::vector<double> none_;
};

SensorSuite suite() {
  SensorSuite s;
  s.has_lidar = true;
  s.lidar.X_RL = Pose3::fromXyzRpy(0.0, 0.0, 0.5, 0, 0, 0);
  s.has_aoa = true;
  s.aoa.X_RA = Pose3::fromXyzRpy(0.2, 0.0, 0.7, 0, 0, deg2rad(90));  // array turned 90 deg left
  return s;
}

LidarPoint at(double x_R, double y_R, double height) {
  LidarPoint p;
  p.valid = true;
  p.x = static_cast<float>(x_R);
  p.y = static_cast<float>(y_R);
  p.z = static_cast<float>(height - 0.5);
  return p;
}

// A body 3 m ahead of the array (4 returns spread over 10 cm of depth), two stray returns nearer but
// apart from each other, the ground, a return behind, a wall further on the ray and a post beside it.
LidarScan scene() {
  LidarScan s;
  for (double dx : {0.0, 0.03, 0.06, 0.1}) s.points.push_back(at(3.2 + dx, 0.1, 1.0));
  s.points.push_back(at(1.0, 0.0, 1.0));
  s.points.push_back(at(1.6, 0.0, 1.0));
  for (int k = 0; k < 5; ++k) s.points.push_back(at(2.0 + 0.02 * k, 0.0, 0.05));  // ground
  for (int k = 0; k < 5; ++k) s.points.push_back(at(-2.0 - 0.02 * k, 0.0, 1.0));  // behind
  for (int k = 0; k < 5; ++k) s.points.push_back(at(6.0 + 0.02 * k, 0.0, 1.0));   // wall
  for (int k = 0; k < 5; ++k) s.points.push_back(at(2.0 + 0.02 * k, 0.6, 1.0));   // post beside the corridor
  return s;
}

std::unique_ptr<BeaconOnlyTracker> tracker(ScriptedEstimator** out, BeaconOnlyParams p = {}) {
  auto est = std::make_unique<ScriptedEstimator>();
  *out = est.get();
  return std::make_unique<BeaconOnlyTracker>(p, suite(), std::move(est));
}

TEST(BeaconOnly, TheRangeOfTheNearestBodyInTheCorridor) {
  ScriptedEstimator* est = nullptr;
  auto t = tracker(&est);
  const auto r = t->sectorRange(scene(), 0.0);
  ASSERT_TRUE(r);
  // Group {3.0, 3.03, 3.06, 3.1} from the array (x - 0.2, y 0.1): median element index 2, plus 0.15.
  EXPECT_NEAR(*r, std::hypot(3.06, 0.1) + 0.15, 1e-6);
  EXPECT_FALSE(t->sectorRange(scene(), kPi / 2));  // nothing to the left
  BeaconOnlyParams wide;
  wide.corridor_half_width_m = 0.7;
  auto w = tracker(&est, wide);
  EXPECT_NEAR(*w->sectorRange(scene(), 0.0), std::hypot(1.84, 0.6) + 0.15, 1e-6);  // now the post is nearest
}

TEST(BeaconOnly, PlacesTheLeaderThroughTheMountsAndTheOdometryAndGoesThroughItsStates) {
  ScriptedEstimator* est = nullptr;
  BeaconOnlyParams p;
  p.median_window = 1;
  p.lost_after_s = 1.0;
  auto t = tracker(&est, p);
  est->bearings = {deg2rad(-90)};  // -90 deg in A = straight ahead of the base
  SensorFrame f;
  f.t_ns = 0;
  EXPECT_EQ(t->update(f).state, TrackState::kSearching);
  f.aoa.resize(1);
  f.t_ns = 100'000'000;
  EXPECT_EQ(t->update(f).state, TrackState::kTentative);  // a bearing, no range yet
  ASSERT_EQ(t->lastBearings().size(), 1u);
  EXPECT_NEAR(t->lastBearings()[0].used_A_rad, deg2rad(-90), 1e-12);
  f.lidar = {scene()};
  Odometry odo;
  odo.X_OR = {10.0, 0.0, kPi / 2};  // the base at (10, 0) in O, facing +y_O
  f.odometry = {odo};
  f.t_ns = 200'000'000;
  const auto e = t->update(f);
  EXPECT_EQ(e.state, TrackState::kLocked);
  ASSERT_TRUE(e.has_position);
  const double r = std::hypot(3.06, 0.1) + 0.15;
  EXPECT_NEAR(e.p_OL.x(), 10.0, 1e-6);
  EXPECT_NEAR(e.p_OL.y(), 0.2 + r, 1e-6);
  // No valid bearing for longer than lost_after_s: lost, at the last position.
  est->invalid_from = 0;
  f.lidar.clear();
  f.t_ns = 1'300'000'000;
  const auto lost = t->update(f);
  EXPECT_EQ(lost.state, TrackState::kLost);
  EXPECT_NEAR(lost.p_OL.y(), 0.2 + r, 1e-6);
  EXPECT_FALSE(t->lastBearings()[0].valid);
}

TEST(BeaconOnly, PassesTheScansWallsOnlyToAnEstimatorThatUsesThem) {
  for (const bool uses : {false, true}) {
    ScriptedEstimator* est = nullptr;
    auto t = tracker(&est);
    est->bearings = {deg2rad(-90)};
    est->uses_walls = uses;
    SensorFrame f;
    f.aoa.resize(1);
    LidarScan scan = scene();
    for (double x = -1.0; x <= 3.0 + 1e-9; x += 0.02) scan.points.push_back(at(x, 2.0, 1.0));  // a 4 m wall
    f.lidar = {scan};
    f.t_ns = 100'000'000;
    t->update(f);
    EXPECT_EQ(est->wall_calls, uses ? 1 : 0);
    EXPECT_EQ(est->hint_min, -1);  // no range before the first scan's group
    if (uses) {
      ASSERT_EQ(est->walls.size(), 1u);  // the body and the short strays are no walls
      EXPECT_NEAR(est->walls[0].distance_m, 2.0, 0.01);  // y_R = 2 seen from the array at y_R = 0
      // The next update knows the leader's range: the wall test looks within 1 m of it.
      f.t_ns = 200'000'000;
      t->update(f);
      const double r = std::hypot(3.06, 0.1) + 0.15;
      EXPECT_NEAR(est->hint_min, r - 1.0, 1e-6);
      EXPECT_NEAR(est->hint_max, r + 1.0, 1e-6);
    }
  }
}

// Once the leader's range is known, a wall the line from the array to the leader crosses (a block the
// leader stands behind) is not passed: it cannot reflect the beacon. A wall beside the line still is.
TEST(BeaconOnly, DropsTheWallsThatStandBetweenTheArrayAndTheLeader) {
  ScriptedEstimator* est = nullptr;
  auto t = tracker(&est);
  est->bearings = {deg2rad(-90)};  // straight ahead of the base, where scene()'s body stands
  est->uses_walls = true;
  SensorFrame f;
  f.aoa.resize(1);
  f.lidar = {scene()};
  f.t_ns = 100'000'000;
  t->update(f);  // the leader's range from the body
  LidarScan scan = scene();
  for (double x = -1.0; x <= 3.0 + 1e-9; x += 0.02) scan.points.push_back(at(x, 2.0, 1.0));  // beside the line
  for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.02) scan.points.push_back(at(2.5, y, 1.0));  // across it, 2.3 m
  f.lidar = {scan};
  f.t_ns = 200'000'000;
  t->update(f);
  ASSERT_EQ(est->walls.size(), 1u);
  EXPECT_NEAR(est->walls[0].distance_m, 2.0, 0.01);  // the wall at y_R = 2
}

// Something that steps between the robot and the leader is not taken for the leader: a group far from
// the last position's range is rejected until the gate, widening with time, reaches it.
TEST(BeaconOnly, AGroupThatAppearsNearerThanTheLeaderIsAnOccluderUntilTheGateReachesIt) {
  ScriptedEstimator* est = nullptr;
  BeaconOnlyParams p;
  p.median_window = 1;
  auto t = tracker(&est, p);
  est->bearings = {deg2rad(-90)};  // straight ahead of the base
  SensorFrame f;
  f.aoa.resize(1);
  f.lidar = {scene()};
  f.t_ns = 0;
  const double leader = std::hypot(3.06, 0.1) + 0.15;
  EXPECT_NEAR(t->update(f).p_OL.x(), 0.2 + leader, 1e-6);
  // An occluder 1.5 m ahead of the array: the leader's returns are behind it, then hidden.
  LidarScan occluded = scene();
  for (double dx : {0.0, 0.04, 0.08}) occluded.points.push_back(at(1.7 + dx, -0.05, 1.2));
  EXPECT_NEAR(*t->sectorRange(occluded, 0.0), std::hypot(1.54, 0.05) + 0.15, 1e-6);  // nearest group without a prior
  f.lidar = {occluded};
  f.t_ns = 100'000'000;
  EXPECT_NEAR(t->update(f).p_OL.x(), 0.2 + leader, 1e-6);  // the leader's group, not the nearer one
  LidarScan hidden;
  for (double dx : {0.0, 0.04, 0.08}) hidden.points.push_back(at(1.7 + dx, -0.05, 1.2));
  f.lidar = {hidden};
  f.t_ns = 200'000'000;
  EXPECT_NEAR(t->update(f).p_OL.x(), 0.2 + leader, 1e-6);  // kept: 1.69 m is outside 0.5 + 3 * 0.1 m
  f.t_ns = 800'000'000;  // 0.7 s after the last accepted range: the gate is 2.6 m wide
  EXPECT_NEAR(t->update(f).p_OL.x(), 0.2 + std::hypot(1.54, 0.05) + 0.15, 1e-6);
}

TEST(BeaconOnly, ACandidateNearTheFilteredBearingReplacesAFarFirstForAFewCycles) {
  // No median (window 1), so each cycle's choice is the used bearing. Continuity 30 deg, 2 cycles.
  const std::vector<double> firsts{0.0, 1.5, 1.5, 1.5, 1.5, 1.5, -1.5};
  const std::vector<double> seconds{0.9, 0.05, 0.1, 0.15, 0.2, 0.2, 1.45};
  BeaconOnlyParams p;
  p.median_window = 1;
  SensorFrame f;
  f.aoa.resize(firsts.size());
  {  // off (the default): the firsts, and the other candidate logged
    ScriptedEstimator* est = nullptr;
    auto t = tracker(&est, p);
    est->bearings = firsts;
    est->seconds = seconds;
    t->update(f);
    for (std::size_t k = 0; k < firsts.size(); ++k) {
      EXPECT_NEAR(t->lastBearings()[k].used_A_rad, firsts[k], 1e-12) << k;
      ASSERT_EQ(t->lastBearings()[k].more_A_rad.size(), 1u);
      EXPECT_DOUBLE_EQ(t->lastBearings()[k].more_A_rad[0], seconds[k]);
    }
  }
  p.candidate_continuity_deg = 30.0;
  p.candidate_continuity_cycles = 2;
  ScriptedEstimator* est = nullptr;
  auto t = tracker(&est, p);
  est->bearings = firsts;
  est->seconds = seconds;
  t->update(f);
  // 0: no filtered bearing yet, the first. 1, 2: the first 86 deg off, the second within 30 deg: the
  // second. 3: a third far first in a row: the first (the bearing may really have moved). 4, 5: the
  // first near the filtered bearing (1.5) again. 6: far (172 deg), the second is near: replaced.
  const std::vector<double> used{0.0, 0.05, 0.1, 1.5, 1.5, 1.5, 1.45};
  for (std::size_t k = 0; k < used.size(); ++k) {
    EXPECT_NEAR(t->lastBearings()[k].used_A_rad, used[k], 1e-12) << k;
    EXPECT_DOUBLE_EQ(t->lastBearings()[k].raw_A_rad, firsts[k]) << k;  // raw stays the estimator's first
    ASSERT_EQ(t->lastBearings()[k].more_A_rad.size(), 1u);
    EXPECT_DOUBLE_EQ(t->lastBearings()[k].more_A_rad[0], used[k] == firsts[k] ? seconds[k] : firsts[k]) << k;
  }
}

TEST(BeaconOnly, TheMedianFilterAndBadSetups) {
  ScriptedEstimator* est = nullptr;
  auto t = tracker(&est);  // median of 3
  est->bearings = {0.10, 0.12, 2.5};
  SensorFrame f;
  f.aoa.resize(3);
  t->update(f);
  ASSERT_EQ(t->lastBearings().size(), 3u);
  EXPECT_NEAR(t->lastBearings()[2].raw_A_rad, 2.5, 1e-12);
  EXPECT_NEAR(t->lastBearings()[2].used_A_rad, 0.12, 1e-12);  // the outlier is filtered
  SensorSuite none;
  EXPECT_THROW(BeaconOnlyTracker(BeaconOnlyParams{}, none, std::make_unique<ScriptedEstimator>()), std::invalid_argument);
  EXPECT_THROW(BeaconOnlyTracker(BeaconOnlyParams{}, suite(), nullptr), std::invalid_argument);
  BeaconOnlyParams bad;
  bad.min_height_m = 3.0;
  EXPECT_THROW(BeaconOnlyTracker(bad, suite(), std::make_unique<ScriptedEstimator>()), ParamError);
}

}  // namespace
}  // namespace leash::baselines::tracking
