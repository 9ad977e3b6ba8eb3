// TrackingStatistics against hand-computed episodes: the leader (id 1) stands at the origin, a bystander
// (id 2) 2 m away on +x; the tracker updates every 0.1 s.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "expect_error.h"
#include "leash/metrics/tracking_metrics.h"

namespace leash::metrics {
namespace {

using test_util::expectInvalidArgument;

const Eigen::Vector2d kLeader(0.0, 0.0), kBystander(2.0, 0.0), kNobody(1.0, 5.0);

GroundTruth scene(bool with_leader = true) {
  GroundTruth g;
  PersonTruth leader;
  leader.id = 1;
  leader.is_leader = with_leader;
  leader.p_W = kLeader;
  PersonTruth bystander;
  bystander.id = 2;
  bystander.p_W = kBystander;
  g.people = {leader, bystander};
  g.leader_id = with_leader ? 1 : -1;
  return g;
}

TrackerUpdate at(int k, const Eigen::Vector2d& p_W, bool locked = true) {
  TrackerUpdate u;
  u.t_ns = static_cast<TimeNs>(k) * 100'000'000LL;
  u.locked = locked;
  u.has_position = true;
  u.p_W = p_W;
  return u;
}

TrackerUpdate without(int k, bool locked = false) {
  TrackerUpdate u;
  u.t_ns = static_cast<TimeNs>(k) * 100'000'000LL;
  u.locked = locked;
  return u;
}

std::map<std::string, double> asMap(const TrackingStatistics& s) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.toNamedValues()) m[k] = v;
  return m;
}

TEST(TrackingStatistics, OnTheLeaderThroughoutIsPerfect) {
  TrackingStatistics s{TrackingScoring{}};
  for (int k = 0; k < 20; ++k) s.addUpdate(at(k, kLeader), scene());
  const auto m = asMap(s);
  EXPECT_EQ(m.at("leader_id_accuracy"), 1.0);
  EXPECT_EQ(m.at("wrong_lock_events"), 0.0);
  EXPECT_EQ(m.at("wrong_lock_time_s"), 0.0);
  EXPECT_EQ(m.count("recovery_time_s"), 0u);  // no wrong lock
  EXPECT_EQ(m.at("leader_pos_rmse_m"), 0.0);
  EXPECT_EQ(m.at("track_loss_rate"), 0.0);
  EXPECT_EQ(m.at("time_to_lock_s"), 0.0);
  EXPECT_EQ(m.count("nees_mean"), 0u);  // no covariance
}

TEST(TrackingStatistics, LockTimeMissesAndPositionError) {
  TrackingStatistics s{TrackingScoring{}};
  // Searching for 0.3 s, then locked: one update without a position (a miss and a loss), one 0.5 m off
  // (still on the leader), eight exact.
  for (int k = 0; k < 3; ++k) s.addUpdate(without(k), scene());
  for (int k = 3; k < 13; ++k) {
    if (k == 5) s.addUpdate(without(k, true), scene());
    else s.addUpdate(at(k, k == 6 ? Eigen::Vector2d(0.0, 0.5) : kLeader), scene());
  }
  const auto m = asMap(s);
  EXPECT_NEAR(m.at("time_to_lock_s"), 0.3, 1e-12);
  EXPECT_NEAR(m.at("leader_id_accuracy"), 0.9, 1e-12);  // 9 of the 10 updates from the lock on
  EXPECT_NEAR(m.at("track_loss_rate"), 0.1, 1e-12);
  EXPECT_NEAR(m.at("leader_pos_rmse_m"), std::sqrt(0.25 / 9), 1e-12);
  EXPECT_EQ(m.at("wrong_lock_events"), 0.0);
}

TEST(TrackingStatistics, AWrongLockThatRecoversAndAShortVisitThatIsNone) {
  TrackingStatistics s{TrackingScoring{}};
  // Leader 0-0.9 s; the bystander 1.0-1.6 s (0.7 s); nobody at 1.7 s; leader 1.8-2.9 s; the bystander
  // again 3.0-3.3 s (0.4 s: shorter than 0.5 s, no wrong lock); leader 3.4-3.9 s.
  int k = 0;
  for (; k < 10; ++k) s.addUpdate(at(k, kLeader), scene());
  for (; k < 17; ++k) s.addUpdate(at(k, kBystander), scene());
  s.addUpdate(at(k++, kNobody), scene());
  for (; k < 30; ++k) s.addUpdate(at(k, kLeader), scene());
  for (; k < 34; ++k) s.addUpdate(at(k, kBystander), scene());
  for (; k < 40; ++k) s.addUpdate(at(k, kLeader), scene());
  const auto m = asMap(s);
  EXPECT_EQ(m.at("wrong_lock_events"), 1.0);
  EXPECT_NEAR(m.at("wrong_lock_time_s"), 1.1, 1e-12);  // 0.7 + 0.4 s on the bystander
  EXPECT_NEAR(m.at("recovery_time_s"), 0.8, 1e-12);    // from 1.0 s to the leader again at 1.8 s
  EXPECT_NEAR(m.at("leader_id_accuracy"), 28.0 / 40.0, 1e-12);
  EXPECT_NEAR(m.at("leader_pos_rmse_m"), std::sqrt((11 * 4.0 + 26.0) / 40.0), 1e-12);
  EXPECT_EQ(m.at("track_loss_rate"), 0.0);  // locked all along, if on the wrong person
}

TEST(TrackingStatistics, HalfASecondOnSomeoneElseIsAWrongLock) {
  TrackingStatistics s{TrackingScoring{}};
  int k = 0;
  for (; k < 5; ++k) s.addUpdate(at(k, kLeader), scene());
  for (; k < 10; ++k) s.addUpdate(at(k, kBystander), scene());  // exactly 0.5 s
  for (; k < 15; ++k) s.addUpdate(at(k, kLeader), scene());
  EXPECT_EQ(asMap(s).at("wrong_lock_events"), 1.0);
}

TEST(TrackingStatistics, AWrongLockThatNeverRecoversCountsWithTheRestOfTheEpisode) {
  TrackingStatistics s{TrackingScoring{}};
  for (int k = 0; k < 10; ++k) s.addUpdate(at(k, kLeader), scene());
  for (int k = 10; k < 20; ++k) s.addUpdate(at(k, kBystander), scene());
  const auto m = asMap(s);
  EXPECT_EQ(m.at("wrong_lock_events"), 1.0);
  EXPECT_NEAR(m.at("recovery_time_s"), 1.0, 1e-12);  // from 1.0 s to the end, 1.9 s + one period
  EXPECT_NEAR(m.at("wrong_lock_time_s"), 1.0, 1e-12);
  EXPECT_NEAR(m.at("leader_id_accuracy"), 0.5, 1e-12);
}

TEST(TrackingStatistics, ATrackerThatNeverLocksScoresZero) {
  TrackingStatistics s{TrackingScoring{}};
  for (int k = 0; k < 10; ++k) s.addUpdate(at(k, kLeader, false), scene());  // tentative, on the leader
  const auto m = asMap(s);
  EXPECT_EQ(m.at("leader_id_accuracy"), 0.0);
  EXPECT_EQ(m.at("track_loss_rate"), 1.0);
  EXPECT_NEAR(m.at("time_to_lock_s"), 1.0, 1e-12);  // censored at the episode's length
  EXPECT_EQ(m.at("wrong_lock_events"), 0.0);
  EXPECT_EQ(m.count("leader_pos_rmse_m"), 0u);
}

TEST(TrackingStatistics, NeesFromThePositionAndVelocityErrorSkippingUpdatesWithoutCovariance) {
  TrackingStatistics s{TrackingScoring{}};
  TrackerUpdate a = at(0, Eigen::Vector2d(0.5, 0.0));
  a.v_W = {0.0, 1.0};
  a.P_W = Eigen::Vector4d(0.25, 0.25, 1.0, 1.0).asDiagonal();  // (0.5/0.5)^2 + (1/1)^2 = 2
  s.addUpdate(a, scene());
  s.addUpdate(at(1, Eigen::Vector2d(3.0, 0.0)), scene());  // P zero: skipped
  TrackerUpdate singular = at(2, Eigen::Vector2d(3.0, 0.0));
  singular.P_W(0, 0) = singular.P_W(1, 1) = 1.0;  // no velocity variance: not positive definite, skipped
  s.addUpdate(singular, scene());
  TrackerUpdate c = at(3, Eigen::Vector2d(0.0, 2.0));
  c.P_W = 4.0 * Eigen::Matrix4d::Identity();  // 2^2 / 4 = 1
  s.addUpdate(c, scene());
  EXPECT_NEAR(asMap(s).at("nees_mean"), 1.5, 1e-12);
}

TEST(TrackingStatistics, UpdatesWithoutALeaderAreIgnored) {
  TrackingStatistics s{TrackingScoring{}};
  EXPECT_TRUE(s.toNamedValues().empty());
  s.addUpdate(at(0, kBystander), scene(false));
  EXPECT_TRUE(s.toNamedValues().empty());
  s.addUpdate(at(1, kLeader), scene());
  EXPECT_EQ(asMap(s).at("leader_id_accuracy"), 1.0);
}

TEST(TrackingStatistics, ThresholdsMoveTheMetrics) {
  TrackingScoring wide;
  wide.identity_radius_m = 3.0;
  wide.wrong_lock_min_s = 0.2;
  TrackingStatistics narrow{TrackingScoring{}}, s{wide};
  // 1.5 m from the leader (2.5 m from the bystander): on nobody within 1 m, on the leader within 3 m.
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d p = k < 3 ? kLeader : Eigen::Vector2d(0.0, 1.5);
    s.addUpdate(at(k, p), scene());
    narrow.addUpdate(at(k, p), scene());
  }
  EXPECT_NEAR(asMap(narrow).at("leader_id_accuracy"), 0.5, 1e-12);
  EXPECT_EQ(asMap(s).at("leader_id_accuracy"), 1.0);
  TrackingStatistics slow{TrackingScoring{}};
  for (int k = 0; k < 3; ++k) slow.addUpdate(at(k, kLeader), scene());
  for (int k = 3; k < 6; ++k) slow.addUpdate(at(k, kBystander), scene());  // 0.3 s
  TrackingStatistics quick{wide};
  for (int k = 0; k < 3; ++k) quick.addUpdate(at(k, kLeader), scene());
  for (int k = 3; k < 6; ++k) quick.addUpdate(at(k, kBystander), scene());
  EXPECT_EQ(asMap(slow).at("wrong_lock_events"), 0.0);
  EXPECT_EQ(asMap(quick).at("wrong_lock_events"), 1.0);  // 0.3 s >= 0.2 s
  TrackingScoring half_rate;
  half_rate.update_period_s = 0.2;
  TrackingStatistics half{half_rate};
  for (int k = 0; k < 3; ++k) half.addUpdate(at(k, kBystander), scene());
  EXPECT_NEAR(asMap(half).at("wrong_lock_time_s"), 0.6, 1e-12);
}

TEST(PersonOn, NearestWithinTheRadiusTiesToTheLeaderThenTheLowerId) {
  GroundTruth g = scene();
  EXPECT_EQ(personOn(Eigen::Vector2d(1.0, 0.0), g, 1.0), 1);  // equidistant: the leader
  EXPECT_EQ(personOn(Eigen::Vector2d(1.9, 0.0), g, 1.0), 2);
  EXPECT_FALSE(personOn(kNobody, g, 1.0));
  EXPECT_FALSE(personOn(Eigen::Vector2d(0.0, 1.01), g, 1.0));
  PersonTruth third;
  third.id = 3;
  third.p_W = {2.0, 2.0};
  g.people.insert(g.people.begin(), third);
  EXPECT_EQ(personOn(Eigen::Vector2d(2.0, 1.0), g, 1.0), 2);  // ids 2 and 3 equidistant: 2
  EXPECT_FALSE(personOn(kLeader, GroundTruth{}, 1.0));
}

TEST(TrackingStatistics, RejectsNonPositiveThresholds) {
  TrackingScoring s;
  s.update_period_s = 0;
  expectInvalidArgument([&] { TrackingStatistics t(s); }, "TrackingStatistics: update_period_s must be > 0");
  s = {};
  s.identity_radius_m = -1;
  expectInvalidArgument([&] { TrackingStatistics t(s); }, "TrackingStatistics: identity_radius_m must be > 0");
  s = {};
  s.wrong_lock_min_s = NAN;
  expectInvalidArgument([&] { TrackingStatistics t(s); }, "TrackingStatistics: wrong_lock_min_s must be > 0");
}

// Tracks without truth: a run of locked updates is a track, any other update ends it.
TEST(TrackSegments, TracksAreRunsOfLockedUpdates) {
  TrackSegments t(0.1);
  EXPECT_TRUE(t.toNamedValues().empty());
  EXPECT_EQ(t.addUpdate(false, false, {0, 0}), -1);  // searching
  for (int k = 0; k < 5; ++k) EXPECT_EQ(t.addUpdate(true, true, {0.5 * k, 0.0}), 0);  // 2 m walked
  EXPECT_EQ(t.addUpdate(false, true, {2.0, 0.0}), -1);  // lost: the last position, no track
  EXPECT_EQ(t.addUpdate(true, false, {0, 0}), -1);      // locked without a position: no track either
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t.addUpdate(true, true, {1.0, 0.1 * k}), 1);
  EXPECT_EQ(t.addUpdate(true, true, {NAN, 0.0}), -1);  // a non-finite position ends it
  std::map<std::string, double> m;
  for (const auto& [k, v] : t.toNamedValues()) m[k] = v;
  EXPECT_EQ(m.size(), TrackSegments::names().size());
  EXPECT_EQ(m.at("track_count"), 2.0);
  EXPECT_NEAR(m.at("track_length_mean_s"), 0.4, 1e-12);
  EXPECT_NEAR(m.at("track_length_max_s"), 0.5, 1e-12);
  EXPECT_NEAR(m.at("track_path_max_m"), 2.0, 1e-12);
  EXPECT_NEAR(m.at("locked_time_rate"), 8.0 / 12.0, 1e-12);

  TrackSegments never(0.1);
  never.addUpdate(false, false, {0, 0});
  m.clear();
  for (const auto& [k, v] : never.toNamedValues()) m[k] = v;
  EXPECT_EQ(m, (std::map<std::string, double>{{"track_count", 0.0}, {"locked_time_rate", 0.0}}));
  expectInvalidArgument([] { TrackSegments bad(0.0); }, "TrackSegments: update_period_s must be > 0");
}

}  // namespace
}  // namespace leash::metrics
