// The paper's tracker: EKF consistency (NEES), selection by the AoA gate, tracking a walking leader,
// the divergence restart and the no_aoa ablation, the defined state after bad inputs, selection from
// the people of a planar scan (no camera, no AoA: the imported ROS1 laser bag's setting), and
// paper_candidates' gate and monitor on several bearing candidates.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/tracking/cv_filter.h"
#include "leash/tracking/fusion_tracker.h"
#include "planar_scan.h"
#include "fixtures/synthetic_people.h"

namespace leash::tracking {
namespace {

using test::Cylinder;
using test::SyntheticWorld;

// Average NEES at step `k` over `runs` independent Monte Carlo runs of a leader whose motion follows the
// filter's model (white acceleration of density q_true), measured with std sigma at 10 Hz; the filter
// uses q_filter. Independent runs at one step: N * mean ~ chi2(4 N) when the filter is consistent.
double meanNees(double q_true, double q_filter, int runs, int k) {
  const double sigma = 0.08, dt = 0.1;
  const TimeNs step = secondsToNs(dt);
  double sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    Rng rng(static_cast<std::uint64_t>(1000 + run), "test/nees");
    Eigen::Vector4d x(0.0, 0.0, 1.2, -0.4);
    const Eigen::Matrix4d F = ConstantVelocityFilter::transition(dt);
    const Eigen::Matrix4d Lq = ConstantVelocityFilter::processNoise(dt, q_true).llt().matrixL();
    const auto measure = [&] { return Eigen::Vector2d(x.head<2>() + sigma * Eigen::Vector2d(rng.normal(), rng.normal())); };
    const auto advance = [&] { x = F * x + Lq * Eigen::Vector4d(rng.normal(), rng.normal(), rng.normal(), rng.normal()); };
    ConstantVelocityFilter f;
    const Eigen::Vector2d z1 = measure();
    advance();
    f.initFromPair(z1, 0, measure(), step, sigma, q_filter);
    for (int i = 2; i <= k; ++i) {
      advance();
      f.predict(step * i, q_filter);
      f.update(measure(), sigma);
    }
    const Eigen::Vector4d e = x - f.x();
    sum += e.dot(f.P().ldlt().solve(e));
  }
  return sum / runs;
}

// Bounds from ../shared/reference/tracking.md: n = 4, N = 100 independent runs: [3.465, 4.573].
TEST(ConstantVelocityFilter, AverageNeesIsWithinTheChiSquareBounds) {
  const double q = 0.5;
  for (int k : {2, 10, 50}) {
    const double nees = meanNees(q, q, 100, k);
    EXPECT_GT(nees, 3.465) << "step " << k;
    EXPECT_LT(nees, 4.573) << "step " << k;
  }
}

// The same test sees an overconfident filter (process noise 100x too small).
TEST(ConstantVelocityFilter, TheNeesTestDetectsAnOverconfidentFilter) {
  EXPECT_GT(meanNees(0.5, 0.005, 100, 50), 4.573);
}

// The tracker's default model on a leader at exactly constant velocity is not overconfident.
TEST(ConstantVelocityFilter, TheDefaultNoiseIsNotOverconfidentForAConstantVelocity) {
  const double nees = meanNees(0.0, FusionTrackerParams{}.accel_psd, 100, 50);
  EXPECT_LT(nees, 4.573);
}

// The coasting model on its own: truth moving with the filter's model (constant velocity with white
// acceleration, then after coast_after_s without measurements the decaying velocity with the same noise),
// measured at 10 Hz for 10 steps, then `gap` steps without a measurement, then `after` measured steps:
// the average NEES over N independent runs at the last step.
double meanCoastNees(double q, double coast_after_s, double tau_s, int gap, int after, int runs) {
  const double sigma = 0.08, dt = 0.1;
  const TimeNs step = secondsToNs(dt);
  double sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    Rng rng(static_cast<std::uint64_t>(5000 + run), "test/coast_nees");
    Eigen::Vector4d x(0.0, 0.0, 0.8, 0.5);
    const auto noise = [&] { return Eigen::Vector4d(rng.normal(), rng.normal(), rng.normal(), rng.normal()); };
    const auto measure = [&] { return Eigen::Vector2d(x.head<2>() + sigma * Eigen::Vector2d(rng.normal(), rng.normal())); };
    ConstantVelocityFilter f;
    f.setCoast(coast_after_s, tau_s);
    // The truth's own model over [t0, t1] given the last measurement at tm (the filter's split).
    const auto advance = [&](double t0, double t1, double tm) {
      const double split = std::clamp(tm + coast_after_s, t0, t1);
      if (split > t0) {
        const double h = split - t0;
        x = ConstantVelocityFilter::transition(h) * x +
            Eigen::Matrix4d(ConstantVelocityFilter::processNoise(h, q).llt().matrixL()) * noise();
      }
      if (t1 > split) {
        const double h = t1 - split;
        x = ConstantVelocityFilter::decayTransition(h, tau_s) * x +
            Eigen::Matrix4d(ConstantVelocityFilter::decayProcessNoise(h, q, tau_s).llt().matrixL()) * noise();
      }
    };
    const Eigen::Vector2d z1 = measure();
    advance(0.0, dt, 0.0);
    f.initFromPair(z1, 0, measure(), step, sigma, q);
    int i = 1;
    double tm = dt;
    for (; i < 10; ++i) {
      advance(i * dt, (i + 1) * dt, tm);
      f.predict(step * (i + 1), q);
      f.update(measure(), sigma);
      tm = (i + 1) * dt;
    }
    for (int k = 0; k < gap; ++k, ++i) {
      advance(i * dt, (i + 1) * dt, tm);
      f.predict(step * (i + 1), q);
    }
    for (int k = 0; k < after; ++k, ++i) {
      advance(i * dt, (i + 1) * dt, tm);
      f.predict(step * (i + 1), q);
      f.update(measure(), sigma);
      tm = (i + 1) * dt;
    }
    const Eigen::Vector4d e = x - f.x();
    sum += e.dot(f.P().ldlt().solve(e));
  }
  return sum / runs;
}

// Consistent on its own model: after 3 s of coasting (0.5 s constant velocity, then the decay) and 1 and
// 5 measured steps after it, the average NEES lies within the 99.9 % bounds (4 dof, 100 runs: chi2(400) /
// 100, [3.134, 4.997]). Not the 95 % bounds: a consistent filter leaves them in 1 case of 20, and GCC and
// clang draw these runs' noise in different orders (the order of a call's arguments is unspecified), so
// each build is its own sample; clang's (CI's sanitizer build) drew 3.417 in the case (30, 1).
TEST(ConstantVelocityFilter, TheCoastingModelIsConsistentOnItsOwnModel) {
  for (const auto& [gap, after] : {std::pair{30, 0}, std::pair{30, 1}, std::pair{30, 5}}) {
    const double nees = meanCoastNees(0.5, 0.5, 0.5, gap, after, 100);
    EXPECT_GT(nees, 3.134) << gap << " " << after;
    EXPECT_LT(nees, 4.997) << gap << " " << after;
  }
}

// The decay's discretisation: two half steps compose to one step, and a very long time constant gives
// the constant-velocity model; the predicted position stops about v tau beyond the constant-velocity part.
TEST(ConstantVelocityFilter, TheCoastingModelStopsThePrediction) {
  const double q = 0.5, tau = 0.5;
  for (double dt : {1e-4, 0.1, 2.0}) {
    const Eigen::Matrix4d F1 = ConstantVelocityFilter::decayTransition(dt / 2, tau);
    const Eigen::Matrix4d Q1 = ConstantVelocityFilter::decayProcessNoise(dt / 2, q, tau);
    const Eigen::Matrix4d Q2 = F1 * Q1 * F1.transpose() + Q1;
    EXPECT_LT((ConstantVelocityFilter::decayTransition(dt, tau) - F1 * F1).norm(), 1e-12) << dt;
    EXPECT_LT((ConstantVelocityFilter::decayProcessNoise(dt, q, tau) - Q2).norm(), 1e-9 * Q2.norm()) << dt;
    const Eigen::Matrix4d Qcv = ConstantVelocityFilter::processNoise(dt, q);
    EXPECT_LT((ConstantVelocityFilter::decayProcessNoise(dt, q, 1e5) - Qcv).norm(), 1e-4 * Qcv.norm()) << dt;
  }
  ConstantVelocityFilter f;
  f.setCoast(0.5, tau);
  f.initFromPair({0.0, 0.0}, 0, {0.07, 0.0}, secondsToNs(0.1), 0.08, q);  // 0.7 m/s along x
  f.predict(secondsToNs(10.1), q);
  EXPECT_NEAR(f.x()(0), 0.07 + 0.7 * (0.5 + tau), 1e-6);
  EXPECT_LT(f.x().tail<2>().norm(), 1e-6);
  ConstantVelocityFilter cv;  // the default: constant velocity throughout
  cv.initFromPair({0.0, 0.0}, 0, {0.07, 0.0}, secondsToNs(0.1), 0.08, q);
  cv.predict(secondsToNs(10.1), q);
  EXPECT_NEAR(cv.x()(0), 0.07 + 0.7 * 10.0, 1e-6);
  EXPECT_THROW(f.setCoast(-1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(f.setCoast(0.5, std::nan("")), std::invalid_argument);
}

TEST(ConstantVelocityFilter, InitialisationNeedsTwoTimes) {
  ConstantVelocityFilter f;
  EXPECT_THROW(f.initFromPair({0, 0}, 5, {1, 0}, 5, 0.1, 0.5), std::invalid_argument);
}

// A tracker on the synthetic world with a stand-in estimator whose bearing the test sets.
struct Rig {
  SyntheticWorld world;
  SensorSuite suite;
  std::shared_ptr<std::optional<double>> bearing = std::make_shared<std::optional<double>>();
  std::unique_ptr<FusionTracker> tracker;
  TimeNs t = 0;

  explicit Rig(const FusionTrackerParams& p, std::vector<Cylinder> people, bool with_aoa = true) {
    world.people = std::move(people);
    world.wall_x_m = 8.0;
    world.azimuth_step_deg = 0.4;
    suite = test::syntheticSuite(world, with_aoa);
    tracker = std::make_unique<FusionTracker>(
        p, suite, with_aoa ? std::make_unique<test::FixedBearingEstimator>(bearing) : nullptr);
  }
  // The bearing from the array (at the origin) to person i.
  void pointAt(std::size_t i) { *bearing = std::atan2(world.people[i].p.y(), world.people[i].p.x()); }
  LeaderEstimate step(bool detections = true, bool aoa = true) {
    t += secondsToNs(0.1);
    return tracker->update(test::syntheticFrame(world, suite, t, detections, aoa));
  }
};

std::vector<Cylinder> threeInARow() {
  return {Cylinder{{3.0, -1.2}}, Cylinder{{3.0, 0.0}}, Cylinder{{3.0, 1.2}}};
}

TEST(FusionTracker, TheGatePicksThePersonTheBearingPointsAt) {
  for (std::size_t target : {0u, 1u, 2u}) {
    Rig rig(FusionTrackerParams{}, threeInARow());
    rig.pointAt(target);
    LeaderEstimate e;
    for (int i = 0; i < 10; ++i) e = rig.step();
    ASSERT_EQ(e.state, TrackState::kLocked) << target;
    EXPECT_LT((e.p_OL - rig.world.people[target].p).norm(), 0.2) << target;
    EXPECT_EQ(rig.tracker->stats().locks, 1);
  }
}

TEST(FusionTracker, FollowsAWalkingLeaderBesideOthers) {
  Rig rig(FusionTrackerParams{}, threeInARow());
  const Eigen::Vector2d v(0.6, 0.3);
  LeaderEstimate e;
  for (int i = 0; i < 60; ++i) {
    if (i >= 10) rig.world.people[1].p += 0.1 * v;
    rig.pointAt(1);
    e = rig.step();
  }
  ASSERT_EQ(e.state, TrackState::kLocked);
  EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
  EXPECT_LT((e.v_OL - v).norm(), 0.25);
  EXPECT_EQ(rig.tracker->stats().restarts, 0);
  EXPECT_GT(rig.tracker->stats().measurements, 45);
}

TEST(FusionTracker, KeepsTheLeaderWithoutDetectionsForALongTime) {
  Rig rig(FusionTrackerParams{}, threeInARow());
  rig.pointAt(1);
  for (int i = 0; i < 10; ++i) rig.step();
  LeaderEstimate e;
  for (int i = 0; i < 200; ++i) {  // 20 s, LiDAR only, off to (6, 2)
    rig.world.people[1].p += Eigen::Vector2d(0.015, 0.01);
    rig.pointAt(1);
    e = rig.step(/*detections=*/false);
  }
  ASSERT_EQ(e.state, TrackState::kLocked);
  EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.25);
}

TEST(FusionTracker, ABearingThatNeverMatchesLeavesItSearching) {
  Rig rig(FusionTrackerParams{}, threeInARow());
  *rig.bearing = deg2rad(90.0);  // to the left, where nobody stands
  LeaderEstimate e;
  for (int i = 0; i < 50; ++i) e = rig.step();
  EXPECT_EQ(e.state, TrackState::kSearching);
  EXPECT_FALSE(e.has_position);
  EXPECT_EQ(rig.tracker->stats().hypotheses, 0);
}

TEST(FusionTracker, WithoutAnAoaStreamItWaitsOrTakesTheNearestWhenAllowed) {
  {
    Rig rig(FusionTrackerParams{}, threeInARow());  // an AoA sensor that delivers nothing
    LeaderEstimate e;
    for (int i = 0; i < 30; ++i) e = rig.step(true, /*aoa=*/false);
    EXPECT_EQ(e.state, TrackState::kSearching);
    EXPECT_TRUE(rig.tracker->lastBearings().empty());
  }
  {
    FusionTrackerParams p;
    p.select_without_aoa = true;
    std::vector<Cylinder> people = threeInARow();
    people[2].p = {2.0, 0.8};  // the nearest
    Rig rig(p, people, /*with_aoa=*/false);
    LeaderEstimate e;
    for (int i = 0; i < 10; ++i) e = rig.step(true, false);
    ASSERT_EQ(e.state, TrackState::kLocked);
    EXPECT_LT((e.p_OL - people[2].p).norm(), 0.2);
  }
}

TEST(FusionTracker, EmptyScansCoastThenLoseTheTrackAtItsLastPosition) {
  FusionTrackerParams p;
  Rig rig(p, threeInARow());
  rig.pointAt(1);
  for (int i = 0; i < 10; ++i) rig.step();
  ASSERT_EQ(rig.tracker->stats().locks, 1);
  SensorFrame f;
  LeaderEstimate e;
  bool saw_lost = false;
  for (int i = 0; i < static_cast<int>((p.max_coast_s + p.lost_hold_s + 1.0) * 10); ++i) {
    rig.t += secondsToNs(0.1);
    f = SensorFrame{};
    f.t_ns = rig.t;
    f.odometry.push_back(Odometry{rig.t, {}, 0, 0, 0});
    LidarScan empty;
    empty.t_ns = rig.t;
    f.lidar.push_back(empty);
    e = rig.tracker->update(f);
    if (e.state == TrackState::kLost) {
      saw_lost = true;
      EXPECT_TRUE(e.has_position);
      EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
    }
  }
  EXPECT_TRUE(saw_lost);
  EXPECT_EQ(e.state, TrackState::kSearching);
  EXPECT_FALSE(e.has_position);
  EXPECT_EQ(rig.tracker->stats().restarts, 1);
}

TEST(FusionTracker, NanPointsAndBoxesAreSkipped) {
  Rig rig(FusionTrackerParams{}, threeInARow());
  rig.pointAt(1);
  LeaderEstimate e;
  for (int i = 0; i < 20; ++i) {
    rig.t += secondsToNs(0.1);
    SensorFrame f = test::syntheticFrame(rig.world, rig.suite, rig.t);
    for (std::size_t k = 0; k < f.lidar[0].points.size(); k += 3) {
      f.lidar[0].points[k].valid = true;
      f.lidar[0].points[k].x = std::numeric_limits<float>::quiet_NaN();
    }
    Detection2D bad;
    bad.u_min = std::numeric_limits<float>::quiet_NaN();
    bad.u_max = 100;
    bad.v_max = 100;
    bad.score = 1.0f;
    f.detections[0].detections.insert(f.detections[0].detections.begin(), bad);
    f.odometry.push_back(Odometry{rig.t, {std::nan(""), 0.0, 0.0}, 0, 0, 0});
    e = rig.tracker->update(f);
  }
  ASSERT_EQ(e.state, TrackState::kLocked);
  EXPECT_TRUE(e.p_OL.allFinite() && e.v_OL.allFinite() && e.P.allFinite());
  EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
}

// The leader walks off to the left while the bearing points at the person on the right: the track and
// the bearing disagree, the paper's tracker (with the switch off: switch_time_s 0) gives the track up after
// divergence_time_s and locks the person the bearing points at; the no_aoa ablation keeps its first lock.
TEST(FusionTracker, APersistentDivergenceRestartsSelectionButNotInTheAblation) {
  for (bool ablation : {false, true}) {
    FusionTrackerParams p = ablation ? NoAoaTrackerParams{} : FusionTrackerParams{};
    p.switch_time_s = 0.0;
    Rig rig(p, threeInARow());
    rig.pointAt(1);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1);
    rig.pointAt(0);
    bool saw_lost = false;
    LeaderEstimate e;
    for (int i = 0; i < 60; ++i) {
      e = rig.step();
      saw_lost |= e.state == TrackState::kLost;
    }
    if (ablation) {
      EXPECT_FALSE(saw_lost);
      EXPECT_EQ(rig.tracker->stats().restarts, 0);
      EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
    } else {
      EXPECT_TRUE(saw_lost);
      EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1);
      ASSERT_EQ(e.state, TrackState::kLocked);
      EXPECT_LT((e.p_OL - rig.world.people[0].p).norm(), 0.2);
    }
  }
}

// A planar laser (no camera, no AoA, no odometry): a static leg-sized post nearer than a person walking
// across in front of a wall. `init_min_speed_mps` decides which one the first lock takes.
struct PlanarRig {
  SensorSuite suite;
  std::unique_ptr<FusionTracker> tracker;
  TimeNs t = 0;
  static constexpr double kPostX = 1.5, kPostY = -1.0;

  explicit PlanarRig(double init_min_speed_mps) {
    suite.has_lidar = true;
    suite.has_aoa = false;
    suite.lidar.model.num_rings = 1;
    suite.lidar.model.rate_hz = 10.0;
    FusionTrackerParams p;
    p.select_from_scan = true;
    p.planes.max_planes = 0;
    p.min_points = 3;
    p.surface_to_centre_m = 0.05;
    p.init_min_speed_mps = init_min_speed_mps;
    tracker = std::make_unique<FusionTracker>(p, suite, nullptr);
  }
  static Eigen::Vector2d walker(TimeNs t) { return {3.0, 1.5 - 0.8 * nsToSeconds(t)}; }
  LeaderEstimate step() {
    t += secondsToNs(0.1);
    std::vector<test::Circle> legs = test::legsAt(walker(t), 0.25);
    legs.push_back(test::Circle{{kPostX, kPostY}, 0.05});
    SensorFrame f;
    f.t_ns = t;
    f.lidar.push_back(test::planarScan(legs, {test::Segment{{4.5, -3.0}, {4.5, 3.0}}}));
    f.lidar.back().t_ns = t;
    return tracker->update(f);
  }
};

TEST(FusionTracker, SelectsFromAPlanarScanTheFirstMovingPerson) {
  PlanarRig rig(0.3);
  LeaderEstimate e;
  for (int k = 0; k < 30; ++k) e = rig.step();
  ASSERT_EQ(e.state, TrackState::kLocked);
  EXPECT_EQ(rig.tracker->stats().locks, 1);
  EXPECT_LT((e.p_OL - PlanarRig::walker(rig.t)).norm(), 0.1) << e.p_OL.transpose();
  EXPECT_LT((e.v_OL - Eigen::Vector2d(0.0, -0.8)).norm(), 0.15) << e.v_OL.transpose();
  EXPECT_GT(rig.tracker->stats().measurements, 20);
  EXPECT_EQ(rig.tracker->stats().coasted, 0);
}

TEST(FusionTracker, SelectsFromAPlanarScanTheNearestPersonWithoutASpeedCondition) {
  PlanarRig rig(0.0);
  LeaderEstimate e;
  for (int k = 0; k < 30; ++k) e = rig.step();
  ASSERT_EQ(e.state, TrackState::kLocked);
  EXPECT_LT((e.p_OL - Eigen::Vector2d(PlanarRig::kPostX, PlanarRig::kPostY)).norm(), 0.1) << e.p_OL.transpose();
  EXPECT_LT(e.v_OL.norm(), 0.1);
}

// A bearing that points at nobody for longer than divergence_time_s (the leader's direct path blocked by
// the person it hides behind: the walls give a confident wrong bearing) is no evidence against the track:
// the lock is kept; with divergence_needs_person off, the old rule gives the correct track up.
TEST(FusionTracker, ABearingThatPointsAtNobodyDoesNotGiveTheTrackUp) {
  for (bool needs_person : {true, false}) {
    FusionTrackerParams p;
    p.divergence_needs_person = needs_person;
    Rig rig(p, threeInARow());
    rig.pointAt(1);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1);
    *rig.bearing = deg2rad(70.0);  // nobody stands there
    LeaderEstimate e;
    for (int i = 0; i < static_cast<int>((p.divergence_time_s + 2.0) * 10); ++i) e = rig.step();
    if (needs_person) {
      EXPECT_EQ(rig.tracker->stats().divergence_restarts, 0);
      ASSERT_EQ(e.state, TrackState::kLocked);
      EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
    } else {
      EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1);
      EXPECT_NE(e.state, TrackState::kLocked);
    }
  }
}

// Once a bearing at another person has started the count, bearings at nobody do not stop it: a track
// on the wrong person is given up after divergence_time_s even if the leader's bearing flickers.
TEST(FusionTracker, TheDivergenceCountRunsThroughBearingsAtNobody) {
  Rig rig(FusionTrackerParams{}, threeInARow());
  rig.pointAt(1);
  for (int i = 0; i < 10; ++i) rig.step();
  ASSERT_EQ(rig.tracker->stats().locks, 1);
  LeaderEstimate e;
  for (int i = 0; i < 50; ++i) {
    if (i % 2 == 0)
      rig.pointAt(0);
    else
      *rig.bearing = deg2rad(70.0);
    e = rig.step();
  }
  EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1);
}

// Two people 0.8 m apart at 3.5 m (13 deg: closer than divergence_deg): a lock on the wrong one is given
// up once the bearing is nearer to the other's box than to the track's, inside that box or between the
// two boxes (7.5 deg: 1.3 deg from the other's box, 3.4 deg from the track's), and the person the
// bearing points at is locked; with divergence_nearest_box off the wrong lock stays. The switch is off
// here (switch_time_s 0): this is the give-up path.
TEST(FusionTrackerLong, ABearingNearerToAnotherPersonsBoxGivesUpAWrongLockCloserThanTheGate) {
  for (bool nearest_box : {true, false}) {
    for (bool inside : {true, false}) {
      FusionTrackerParams p;
      p.divergence_nearest_box = nearest_box;
      p.switch_time_s = 0.0;
      Rig rig(p, {Cylinder{{3.5, 0.0}}, Cylinder{{3.5, 0.8}}, Cylinder{{3.0, -1.5}}});
      rig.pointAt(0);
      for (int i = 0; i < 10; ++i) rig.step();
      ASSERT_EQ(rig.tracker->stats().locks, 1);
      if (inside)
        rig.pointAt(1);
      else
        *rig.bearing = deg2rad(7.5);
      LeaderEstimate e;
      for (int i = 0; i < static_cast<int>((p.divergence_time_s + 2.0) * 10); ++i) e = rig.step();
      ASSERT_EQ(e.state, TrackState::kLocked) << nearest_box << inside;
      if (nearest_box) {
        EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1) << inside;
        EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2) << inside;
      } else {
        EXPECT_EQ(rig.tracker->stats().divergence_restarts, 0) << inside;
        EXPECT_LT((e.p_OL - rig.world.people[0].p).norm(), 0.2) << inside;
      }
    }
  }
}

// The steps after which the tracker's filtered bearing first points at person `i` (the median needs 2
// of 3 cycles to turn), stepping the rig with the bearing at i; -1 if not within `max_steps`.
int stepsUntilTheBearingTurns(Rig& rig, std::size_t i, int max_steps, std::vector<LeaderEstimate>& seen) {
  rig.pointAt(i);
  for (int k = 1; k <= max_steps; ++k) {
    seen.push_back(rig.step());
    const auto& b = rig.tracker->lastBearings();
    if (!b.empty() && b.back().valid && std::abs(angleDiff(b.back().used_A_rad, **rig.bearing)) < 1e-9) return k;
  }
  return -1;
}

// Locked on a bystander 13 deg (0.8 m at 3.5 m) from the leader, the bearing then points inside the
// leader's box: with the switch (switch_time_s 1 s) the track moves to the leader within switch_time_s +
// 0.2 s of the first such bearing and never leaves the locked state; with the switch off (0) the old path:
// given up after divergence_time_s (state lost), then the leader is selected. Also with
// paper_candidates (the first candidate decides).
TEST(FusionTrackerLong, ABearingInsideAnotherPersonsBoxSwitchesTheTrackWithoutGivingItUp) {
  for (const bool candidates : {false, true}) {
    for (const double switch_s : {1.0, 0.0}) {
      const std::string what = std::string(candidates ? "paper_candidates" : "paper") + " switch " + std::to_string(switch_s);
      PaperCandidatesTrackerParams pc;
      pc.estimator = ComponentChoice<aoa::Estimator>("plain_music");
      FusionTrackerParams p;
      p.switch_time_s = pc.switch_time_s = switch_s;
      Rig rig(p, {Cylinder{{3.5, 0.0}}, Cylinder{{3.5, 0.8}}, Cylinder{{3.0, -1.5}}});
      if (candidates)
        rig.tracker = std::make_unique<FusionTracker>(pc, rig.suite, std::make_unique<test::FixedBearingEstimator>(rig.bearing));
      rig.pointAt(0);  // the bystander
      for (int i = 0; i < 10; ++i) rig.step();
      ASSERT_EQ(rig.tracker->stats().locks, 1) << what;
      std::vector<LeaderEstimate> seen;
      const int turned = stepsUntilTheBearingTurns(rig, 1, 5, seen);
      ASSERT_GT(turned, 0) << what;
      int on_leader = -1;  // steps after the first bearing at the leader until the estimate is on it
      bool saw_lost = false;
      for (int k = 0; k < static_cast<int>((p.divergence_time_s + 2.0) * 10); ++k) {
        const LeaderEstimate e = rig.step();
        saw_lost |= e.state != TrackState::kLocked;
        if (on_leader < 0 && e.state == TrackState::kLocked && (e.p_OL - rig.world.people[1].p).norm() < 0.2)
          on_leader = k + 1;
      }
      const FusionTrackerStats& st = rig.tracker->stats();
      ASSERT_GT(on_leader, 0) << what;
      if (switch_s > 0) {
        EXPECT_LE(on_leader * 0.1, switch_s + 0.2 + 1e-9) << what;
        EXPECT_FALSE(saw_lost) << what;
        EXPECT_EQ(st.switches, 1) << what;
        EXPECT_EQ(st.restarts, 0) << what;
        EXPECT_EQ(st.locks, 2) << what;
      } else {
        EXPECT_GT(on_leader * 0.1, p.divergence_time_s) << what;
        EXPECT_TRUE(saw_lost) << what;
        EXPECT_EQ(st.switches, 0) << what;
        EXPECT_EQ(st.divergence_restarts, 1) << what;
      }
    }
  }
}

// Locked on a bystander, the bearing points 4 deg beyond the far edge of the leader's box 13 deg away (the
// beacon in the hand beside the body, plus the estimator's error): with the default switch_margin_deg (6)
// the track moves to the leader within switch_time_s + 0.2 s, staying locked; with 0 (the margin before)
// no cycle counts for the switch and the track is given up after divergence_time_s instead.
TEST(FusionTracker, ABearingJustOutsideTheOtherPersonsBoxStillSwitches) {
  for (const double margin : {FusionTrackerParams{}.switch_margin_deg, 0.0}) {
    FusionTrackerParams p;
    p.switch_margin_deg = margin;
    Rig rig(p, {Cylinder{{3.5, 0.0}}, Cylinder{{3.5, 0.8}}, Cylinder{{3.0, -1.5}}});
    rig.pointAt(0);  // the bystander
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1) << margin;
    const Eigen::Vector2d leader = rig.world.people[1].p;
    const double half_width = std::asin(rig.world.people[1].radius_m / leader.norm());
    *rig.bearing = std::atan2(leader.y(), leader.x()) + half_width + deg2rad(4.0);
    int on_leader = -1;
    bool saw_lost = false;
    for (int k = 0; k < static_cast<int>((p.divergence_time_s + 2.0) * 10); ++k) {
      const LeaderEstimate e = rig.step();
      saw_lost |= e.state != TrackState::kLocked;
      if (on_leader < 0 && e.state == TrackState::kLocked && (e.p_OL - leader).norm() < 0.2) on_leader = k + 1;
    }
    const FusionTrackerStats& st = rig.tracker->stats();
    if (margin > 0.0) {
      ASSERT_GT(on_leader, 0);
      // the median needs 2 of 3 cycles (5 Hz) to turn, then switch_time_s
      EXPECT_LE(on_leader * 0.1, 0.4 + p.switch_time_s + 0.2 + 1e-9);
      EXPECT_FALSE(saw_lost);
      EXPECT_EQ(st.switches, 1);
      EXPECT_EQ(st.restarts, 0);
    } else {
      EXPECT_EQ(st.switches, 0);
      EXPECT_TRUE(saw_lost);
      EXPECT_EQ(st.divergence_restarts, 1);
    }
  }
}

// Locked on the leader (switch_time_s 1 s), the bearing flickers onto a passer-by 13 deg beside it for
// 0.7 s (less than switch_time_s) and back for 2 s, five times: no switch and no give-up, the track stays on
// the leader. The same flicker lasting 1.5 s switches to the passer-by and back in every round.
TEST(FusionTrackerLong, ABearingThatFlickersOntoAPasserByForLessThanTheSwitchTimeDoesNotSwitch) {
  for (const double flicker_s : {0.7, 1.5}) {
    FusionTrackerParams p;
    p.switch_time_s = 1.0;
    Rig rig(p, {Cylinder{{3.5, 0.0}}, Cylinder{{3.5, 0.8}}, Cylinder{{3.0, -1.5}}});
    rig.pointAt(0);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1);
    LeaderEstimate e;
    for (int round = 0; round < 5; ++round) {
      rig.pointAt(1);
      for (int k = 0; k < static_cast<int>(flicker_s * 10); ++k) e = rig.step();
      rig.pointAt(0);
      for (int k = 0; k < 20; ++k) e = rig.step();
    }
    ASSERT_EQ(e.state, TrackState::kLocked) << flicker_s;
    EXPECT_EQ(rig.tracker->stats().restarts, 0) << flicker_s;
    EXPECT_EQ(rig.tracker->stats().switches, flicker_s < p.switch_time_s ? 0 : 10) << flicker_s;
    EXPECT_LT((e.p_OL - rig.world.people[0].p).norm(), 0.2) << flicker_s;
  }
}

// A bearing that disagrees without pointing at a person (70 deg, nobody there) after one at the bystander
// started the count keeps the old path: no switch, given up after divergence_time_s.
TEST(FusionTracker, ADisagreeingBearingAtNobodyDoesNotSwitch) {
  Rig rig(FusionTrackerParams{}, {Cylinder{{3.5, 0.0}}, Cylinder{{3.5, 0.8}}, Cylinder{{3.0, -1.5}}});
  rig.pointAt(0);
  for (int i = 0; i < 10; ++i) rig.step();
  ASSERT_EQ(rig.tracker->stats().locks, 1);
  rig.pointAt(1);
  for (int i = 0; i < 5; ++i) rig.step();  // starts the divergence count, shorter than switch_time_s
  *rig.bearing = deg2rad(70.0);
  bool saw_lost = false;
  for (int i = 0; i < 40; ++i) saw_lost |= rig.step().state == TrackState::kLost;
  EXPECT_TRUE(saw_lost);
  EXPECT_EQ(rig.tracker->stats().switches, 0);
  EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1);
}

// The leader steps out 0.7 m beside the person who hid it and the bearing moves from that person to the
// leader between the two hypotheses of a selection: the pair passes the distance test (0.7 m in 0.3 s) but
// the first body is still standing where it was, so it is two people, not one walking at 2.3 m/s; the lock
// comes from the next pair, on the leader, standing. With the check off (share 1) the pair of two
// people starts the filter with their distance as a velocity.
TEST(FusionTracker, APairOfTwoPeopleDoesNotStartTheFilter) {
  for (double share : {FusionTrackerParams{}.init_max_occupied_share, 1.0}) {
    FusionTrackerParams p;
    p.init_max_occupied_share = share;
    Rig rig(p, {Cylinder{{3.0, 0.6}}, Cylinder{{3.0, 1.3}}, Cylinder{{3.0, -1.5}}});
    rig.pointAt(0);
    rig.step();  // the first hypothesis: the person who hid the leader
    rig.pointAt(1);
    LeaderEstimate e, first_lock;
    for (int i = 0; i < 15; ++i) {
      e = rig.step();
      if (e.state == TrackState::kLocked && first_lock.state != TrackState::kLocked) first_lock = e;
    }
    ASSERT_EQ(e.state, TrackState::kLocked) << share;
    EXPECT_EQ(rig.tracker->stats().locks, 1);
    if (share < 1.0) {
      EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2);
      EXPECT_LT(first_lock.v_OL.norm(), 0.3);
    } else {
      EXPECT_GT(first_lock.v_OL.norm(), 1.0);
    }
  }
}

// The other way round: the first hypothesis is a person who then walks off, the second the person who
// already stood 0.7 m beside it in the first's scan; that pair is two people too.
TEST(FusionTracker, APairWhoseSecondBodyWasAlreadyThereDoesNotStartTheFilter) {
  for (double share : {FusionTrackerParams{}.init_max_occupied_share, 1.0}) {
    FusionTrackerParams p;
    p.init_max_occupied_share = share;
    Rig rig(p, {Cylinder{{3.0, 1.3}}, Cylinder{{3.0, 0.6}}, Cylinder{{3.0, -1.5}}});
    rig.pointAt(0);
    rig.step();  // the first hypothesis
    rig.world.people[0].p = {4.5, 2.5};  // walks off
    rig.pointAt(1);
    LeaderEstimate e, first_lock;
    for (int i = 0; i < 15; ++i) {
      e = rig.step();
      if (e.state == TrackState::kLocked && first_lock.state != TrackState::kLocked) first_lock = e;
    }
    ASSERT_EQ(e.state, TrackState::kLocked) << share;
    EXPECT_EQ(rig.tracker->stats().locks, 1);
    if (share < 1.0)
      EXPECT_LT(first_lock.v_OL.norm(), 0.3);
    else
      EXPECT_GT(first_lock.v_OL.norm(), 1.0);
  }
}

// A tracker on the synthetic world whose estimator returns the candidate list the test sets.
struct CandidateRig {
  SyntheticWorld world;
  SensorSuite suite;
  std::shared_ptr<test::CandidateListEstimator::List> candidates = std::make_shared<test::CandidateListEstimator::List>();
  std::unique_ptr<FusionTracker> tracker;
  TimeNs t = 0;

  // `candidates_on`: paper_candidates with `p`; else the paper's tracker with p's FusionTrackerParams.
  test::CandidateListEstimator* estimator_view = nullptr;  // owned by the tracker

  CandidateRig(const PaperCandidatesTrackerParams& p, bool candidates_on, std::vector<Cylinder> people,
               bool estimator_uses_walls = false) {
    world.people = std::move(people);
    world.wall_x_m = 8.0;
    world.azimuth_step_deg = 0.4;
    suite = test::syntheticSuite(world);
    auto estimator = std::make_unique<test::CandidateListEstimator>(candidates);
    estimator->uses_walls = estimator_uses_walls;
    estimator_view = estimator.get();
    tracker = candidates_on ? std::make_unique<FusionTracker>(p, suite, std::move(estimator))
                            : std::make_unique<FusionTracker>(static_cast<const FusionTrackerParams&>(p), suite,
                                                              std::move(estimator));
  }
  double bearingOf(std::size_t i) const { return std::atan2(world.people[i].p.y(), world.people[i].p.x()); }
  LeaderEstimate step() {
    t += secondsToNs(0.1);
    return tracker->update(test::syntheticFrame(world, suite, t));
  }
};

// A bystander at -21.8 deg, the leader at +21.8 deg (3 m ahead, 2.4 m apart).
std::vector<Cylinder> bystanderAndLeader() { return {Cylinder{{3.0, -1.2}}, Cylinder{{3.0, 1.2}}}; }

// The first candidate is wrong, a weaker second (relative power 0.5) points at the leader and only the
// leader's box is near it. First candidate where nobody stands: the paper's tracker waits, and with
// candidates the leader is locked. First candidate 13.8 deg beside the bystander (within the gate of its
// box, 25 deg from the leader's): the paper's tracker locks the bystander; with candidates the leader's
// score (0 + 20 * 0.5 = 10 deg) beats the bystander's (13.8 deg). The paper's gate alone here
// (select_margin_deg = gate_deg; the default 3 deg margin would keep the paper's tracker off the bystander).
TEST(PaperCandidates, AWeakerSecondCandidateFindsTheLeaderTheFirstMisses) {
  for (const double first_deg : {-60.0, -8.0}) {
    for (const bool candidates_on : {false, true}) {
      PaperCandidatesTrackerParams p;
      p.select_margin_deg = p.gate_deg;
      CandidateRig rig(p, candidates_on, bystanderAndLeader());
      *rig.candidates = {{deg2rad(first_deg), 1.0}, {rig.bearingOf(1), 0.5}};
      LeaderEstimate e;
      for (int i = 0; i < 15; ++i) e = rig.step();
      const std::string what = "first " + std::to_string(first_deg) + (candidates_on ? " paper_candidates" : " paper");
      ASSERT_EQ(rig.tracker->lastBearings().size(), 1u) << what;
      const std::vector<double>& more = rig.tracker->lastBearings()[0].more_A_rad;
      EXPECT_EQ(more, candidates_on ? std::vector<double>{rig.bearingOf(1)} : std::vector<double>{}) << what;
      if (!candidates_on && first_deg < -30) {
        EXPECT_EQ(e.state, TrackState::kSearching) << what;
        EXPECT_EQ(rig.tracker->stats().hypotheses, 0) << what;
        continue;
      }
      ASSERT_EQ(e.state, TrackState::kLocked) << what;
      const std::size_t expected = candidates_on ? 1 : 0;
      EXPECT_LT((e.p_OL - rig.world.people[expected].p).norm(), 0.2) << what;
      EXPECT_GE(rig.tracker->stats().hypotheses, 2) << what;
      EXPECT_EQ(rig.tracker->stats().later_candidate_selections, candidates_on ? rig.tracker->stats().hypotheses : 0)
          << what;
    }
  }
}

// A second candidate weaker than min_relative_power is not used: the tracker waits like the paper's.
TEST(PaperCandidates, CandidatesBelowTheMinimumPowerAreIgnored) {
  PaperCandidatesTrackerParams p;
  p.min_relative_power = 0.6;
  CandidateRig rig(p, true, bystanderAndLeader());
  *rig.candidates = {{deg2rad(-60.0), 1.0}, {rig.bearingOf(1), 0.5}};
  LeaderEstimate e;
  for (int i = 0; i < 15; ++i) e = rig.step();
  EXPECT_EQ(e.state, TrackState::kSearching);
  EXPECT_EQ(rig.tracker->stats().hypotheses, 0);
}

// Locked on the leader, the first candidate then points at the bystander (43.6 deg from the track) for 6 s
// (twice divergence_time_s). A second candidate on the leader keeps the track (the paper's tracker,
// seeing only the first, restarts); when no candidate agrees, the track is given up after
// divergence_time_s, not before, and selection locks the person the first candidate points at (the
// switch off, switch_time_s 0: the give-up path).
TEST(PaperCandidatesLong, TheMonitorTakesTheNearestCandidate) {
  for (const bool second_agrees : {true, false}) {
    for (const bool candidates_on : {false, true}) {
      const std::string what = std::string(second_agrees ? "second agrees" : "none agrees") +
                               (candidates_on ? " paper_candidates" : " paper");
      PaperCandidatesTrackerParams p;
      p.switch_time_s = 0.0;
      CandidateRig rig(p, candidates_on, bystanderAndLeader());
      *rig.candidates = {{rig.bearingOf(1), 1.0}};
      for (int i = 0; i < 10; ++i) rig.step();
      ASSERT_EQ(rig.tracker->stats().locks, 1) << what;
      *rig.candidates = {{rig.bearingOf(0), 1.0}, {second_agrees ? rig.bearingOf(1) : deg2rad(-60.0), 0.5}};
      LeaderEstimate e;
      int first_lost_step = -1;
      for (int i = 0; i < 60; ++i) {
        e = rig.step();
        if (e.state == TrackState::kLost && first_lost_step < 0) first_lost_step = i;
      }
      if (second_agrees && candidates_on) {
        EXPECT_EQ(first_lost_step, -1) << what;
        EXPECT_EQ(rig.tracker->stats().restarts, 0) << what;
        EXPECT_GE(rig.tracker->stats().later_candidate_agreements, 55) << what;
        ASSERT_EQ(e.state, TrackState::kLocked) << what;
        EXPECT_LT((e.p_OL - rig.world.people[1].p).norm(), 0.2) << what;
      } else {
        // The median needs 2 of 3 cycles to turn, then more than divergence_time_s (3 s) pass.
        EXPECT_GE(first_lost_step, static_cast<int>(p.divergence_time_s * 10)) << what;
        EXPECT_LE(first_lost_step, static_cast<int>(p.divergence_time_s * 10) + 3) << what;
        EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1) << what;
        ASSERT_EQ(e.state, TrackState::kLocked) << what;
        EXPECT_LT((e.p_OL - rig.world.people[0].p).norm(), 0.2) << what;
      }
    }
  }
}

// The first candidate on the bystander, the second on the leader only in every other cycle (nobody in
// between): a later candidate's agreement holds the disagreement time, so it takes twice
// divergence_time_s to give the track up; with later_agreement_resets it never is.
TEST(PaperCandidatesLong, ALaterCandidatesAgreementHoldsTheDisagreementTime) {
  for (const bool resets : {false, true}) {
    PaperCandidatesTrackerParams p;
    p.later_agreement_resets = resets;
    CandidateRig rig(p, true, bystanderAndLeader());
    *rig.candidates = {{rig.bearingOf(1), 1.0}};
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1) << resets;
    int first_lost_step = -1;
    for (int i = 0; i < 100; ++i) {
      *rig.candidates = {{rig.bearingOf(0), 1.0}, {i % 2 ? rig.bearingOf(1) : deg2rad(-60.0), 0.5}};
      if (rig.step().state == TrackState::kLost && first_lost_step < 0) first_lost_step = i;
    }
    if (resets) {
      EXPECT_EQ(first_lost_step, -1);
      EXPECT_EQ(rig.tracker->stats().restarts, 0);
    } else {
      EXPECT_GE(first_lost_step, static_cast<int>(2 * p.divergence_time_s * 10)) << first_lost_step;
      EXPECT_LE(first_lost_step, static_cast<int>(2 * p.divergence_time_s * 10) + 4) << first_lost_step;
      EXPECT_EQ(rig.tracker->stats().divergence_restarts, 1);
    }
  }
}

// paper_candidates hands the wall its LiDAR sees (x = 8 m ahead) to an estimator that uses a map, and once
// locked the track's range +- wall_range_margin_m; the paper's tracker, lidar_walls off, or an estimator
// without a map get none.
TEST(PaperCandidates, TheLidarsWallsReachAnEstimatorThatUsesAMap) {
  struct Setup {
    bool candidates_on, lidar_walls, uses_walls;
  };
  for (const Setup s : {Setup{true, true, true}, Setup{false, true, true}, Setup{true, false, true}, Setup{true, true, false}}) {
    PaperCandidatesTrackerParams p;
    p.lidar_walls = s.lidar_walls;
    CandidateRig rig(p, s.candidates_on, bystanderAndLeader(), s.uses_walls);
    *rig.candidates = {{rig.bearingOf(1), 1.0}};
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1);
    const test::CandidateListEstimator& est = *rig.estimator_view;
    if (!(s.candidates_on && s.lidar_walls && s.uses_walls)) {
      EXPECT_EQ(est.wall_calls_, 0) << s.candidates_on << s.lidar_walls << s.uses_walls;
      continue;
    }
    EXPECT_EQ(est.wall_calls_, 10);
    ASSERT_FALSE(est.walls_.empty());
    EXPECT_NEAR(est.walls_[0].distance_m, 8.0, 0.05);
    EXPECT_NEAR(std::abs(angleDiff(deg2rad(est.walls_[0].azimuth_deg), 0.0)), 0.0, deg2rad(1.0));
    const double range = rig.world.people[1].p.norm();
    EXPECT_NEAR(est.hint_min_m_, range - p.wall_range_margin_m, 0.2);
    EXPECT_NEAR(est.hint_max_m_, range + p.wall_range_margin_m, 0.2);
  }
}

TEST(PaperCandidates, DefaultsAndParamErrors) {
  const PaperCandidatesTrackerParams p;
  EXPECT_EQ(p.estimator.type, "candidates");
  EXPECT_EQ(FusionTrackerParams{}.estimator.type, "plain_music");
  PaperCandidatesTrackerParams bad;
  bad.max_candidates = 0;
  try {
    bad.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "max_candidates");
    EXPECT_STREQ(e.what(), "max_candidates: expected an integer in [1, 8], got 0");
  }
  bad = PaperCandidatesTrackerParams{};
  bad.init_max_gap_s = 0.2;  // the paper tracker's own checks run too
  EXPECT_THROW(bad.validate(), ParamError);
  SensorSuite suite;
  suite.has_aoa = true;
  bad = PaperCandidatesTrackerParams{};
  bad.walls.max_height_m = 0.1;  // the wall search's own check
  try {
    bad.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "walls.max_height_m: expected a number > min_height_m = 0.3, got 0.1");
  }
  EXPECT_THROW(FusionTracker(PaperCandidatesTrackerParams{}, suite, nullptr), std::invalid_argument);
}


// The leader walks at 0.7 m/s behind a nearer bystander and stands there hidden, the bearing on it, until
// it has gone more than 4 s (the old max_coast_s) without a return: with the coasting model (the default)
// the estimate stays by the hidden leader (within 0.7 m, nearer to it than to the bystander), still locked
// (max_coast_s 6); with constant velocity throughout (coast_velocity_tau_s 0, the paper) the prediction
// walks on, more than 1.5 m past it.
TEST(FusionTracker, TheCoastingPredictionStopsWithAHiddenLeader) {
  for (const double tau : {FusionTrackerParams{}.coast_velocity_tau_s, 0.0}) {
    FusionTrackerParams p;
    p.coast_velocity_tau_s = tau;
    Rig rig(p, {Cylinder{{3.66, 0.0}}, Cylinder{{3.0, 1.0}}, Cylinder{{3.0, -1.2}}});
    rig.pointAt(0);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1);
    LeaderEstimate e;
    for (int i = 0; i < 60; ++i) {  // 1.22 m in 1.8 s, then standing at (3.66, 1.22), behind the bystander
      Eigen::Vector2d& leader = rig.world.people[0].p;
      leader.y() = std::min(1.22, leader.y() + 0.07);
      rig.pointAt(0);
      e = rig.step(/*detections=*/false);
    }
    ASSERT_GT(rig.tracker->stats().coasted, 40) << tau;  // hidden from about y = 0.8
    ASSERT_EQ(rig.tracker->stats().restarts, 0) << tau;
    ASSERT_EQ(e.state, TrackState::kLocked) << tau;
    const double to_leader = (e.p_OL - rig.world.people[0].p).norm();
    if (tau > 0.0) {
      EXPECT_LT(to_leader, 0.7);
      EXPECT_LT(to_leader, (e.p_OL - rig.world.people[1].p).norm());
    } else {
      EXPECT_GT(to_leader, 1.5);
    }
  }
}

// The locked leader is hidden (no LiDAR return, no box) for longer than divergence_time_s but less than
// max_coast_s while the bearing, passing its occluder, lies inside another person's box (28 deg off the
// track, 1.6 m away: beyond the re-acquisition's reach). By default (monitor_while_coasting off) the
// coasting track is not given up and measures the leader again when it reappears; with the paper's
// monitor the divergence count gives it up. The switch is off here (switch_time_s 0): it still runs
// while coasting (a bearing inside another person's box may be the leader that walked away).
TEST(FusionTracker, BearingsWhileTheTrackCoastsDoNotGiveItUp) {
  for (const bool while_coasting : {false, true}) {
    FusionTrackerParams p;
    p.monitor_while_coasting = while_coasting;
    p.switch_time_s = 0.0;
    Rig rig(p, {Cylinder{{3.0, -1.6}}, Cylinder{{3.0, 0.0}}, Cylinder{{3.0, 1.6}}});
    rig.pointAt(1);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1) << while_coasting;
    const std::vector<Cylinder> all = rig.world.people;
    rig.world.people = {all[0], all[2]};
    *rig.bearing = std::atan2(all[2].p.y(), all[2].p.x());
    LeaderEstimate e;
    for (int i = 0; i < static_cast<int>((p.divergence_time_s + 1.0) * 10); ++i) e = rig.step();
    const FusionTrackerStats hidden = rig.tracker->stats();
    rig.world.people = all;
    rig.pointAt(1);
    for (int i = 0; i < 10; ++i) e = rig.step();
    if (!while_coasting) {
      ASSERT_GT(hidden.coasted, 30);
      EXPECT_EQ(hidden.restarts, 0);
      EXPECT_GT(hidden.coasting_disagreements, 30);
      ASSERT_EQ(e.state, TrackState::kLocked);
      EXPECT_EQ(rig.tracker->stats().locks, 1);
      EXPECT_LT((e.p_OL - all[1].p).norm(), 0.2);
    } else {
      EXPECT_EQ(hidden.coasting_disagreements, 0);
      EXPECT_EQ(hidden.divergence_restarts, 1);
    }
  }
}

// The locked leader walks behind a nearer bystander and stands there hidden (tracking_occlusion walk_around
// seeds 9 and 17) while the bearing, its direct path blocked, lies 3 deg beyond the far edge of the OTHER
// bystander's box (within switch_margin_deg) for 3 s. With switch_clear_path (the default) the LiDAR sees
// the first bystander between the array and the track (inside the box around the track), no cycle counts
// for the switch, and the track stays locked by the hidden leader; with false the switch moves it to the
// other bystander (2.7 m away). A bearing inside the other bystander's box still switches.
TEST(FusionTracker, NoSwitchOnABearingBesideABoxWhileAPersonBlocksTheTrack) {
  struct Case {
    bool clear_path;
    double beyond_edge_deg;  // > 0: beside the box, < 0: inside it
    bool switches;
  };
  for (const Case c : {Case{true, 3.0, false}, Case{false, 3.0, true}, Case{true, -1.0, true}}) {
    const std::string what = std::to_string(c.clear_path) + " " + std::to_string(c.beyond_edge_deg);
    FusionTrackerParams p;
    p.switch_clear_path = c.clear_path;
    Rig rig(p, {Cylinder{{3.66, 0.0}}, Cylinder{{3.0, 1.0}}, Cylinder{{3.0, -1.2}}});
    rig.pointAt(0);
    for (int i = 0; i < 10; ++i) rig.step();
    ASSERT_EQ(rig.tracker->stats().locks, 1) << what;
    Eigen::Vector2d& leader = rig.world.people[0].p;
    for (int i = 0; i < 18; ++i) {  // 1.22 m at 0.7 m/s, then standing at (3.66, 1.22) behind the bystander
      leader.y() = std::min(1.22, leader.y() + 0.07);
      rig.pointAt(0);
      rig.step();
    }
    ASSERT_EQ(rig.tracker->stats().switches, 0) << what;
    const Cylinder& other = rig.world.people[2];
    *rig.bearing = std::atan2(other.p.y(), other.p.x()) - std::asin(other.radius_m / other.p.norm()) -
                   deg2rad(c.beyond_edge_deg);
    LeaderEstimate e;
    for (int i = 0; i < 30; ++i) e = rig.step();
    const FusionTrackerStats& st = rig.tracker->stats();
    ASSERT_EQ(e.state, TrackState::kLocked) << what;
    EXPECT_EQ(st.restarts, 0) << what;
    if (!c.switches) {
      EXPECT_EQ(st.switches, 0);
      EXPECT_GT(st.blocked_switch_cycles, 5);
      EXPECT_LT((e.p_OL - leader).norm(), 0.7);
      EXPECT_LT((e.p_OL - leader).norm(), (e.p_OL - other.p).norm());
    } else {
      EXPECT_EQ(st.switches, 1) << what;
      EXPECT_EQ(st.blocked_switch_cycles, 0) << what;
      EXPECT_LT((e.p_OL - other.p).norm(), 0.3) << what;
    }
  }
}

// Selection: the bearing points at a person half hidden behind a nearer one (their boxes overlap; the
// first mass in its box is the occluder's). With select_wait_overlap (the default) the selection waits
// until the person has stepped out and locks it; without, it locks while the boxes overlap.
TEST(FusionTracker, TheSelectionWaitsWhileTheBoxOverlapsAnotherPersonsBox) {
  for (const bool wait : {true, false}) {
    FusionTrackerParams p;
    p.select_wait_overlap = wait;
    Rig rig(p, {Cylinder{{4.0, 0.35}}, Cylinder{{3.0, 0.0}}, Cylinder{{3.0, -1.5}}});
    rig.pointAt(0);
    for (int i = 0; i < 10; ++i) rig.step();
    EXPECT_EQ(rig.tracker->stats().locks, wait ? 0 : 1) << wait;
    LeaderEstimate e;
    for (int i = 0; i < 10; ++i) {  // steps out to the left: (4.0, 1.05)
      rig.world.people[0].p.y() += 0.07;
      rig.pointAt(0);
      e = rig.step();
    }
    for (int i = 0; i < 10; ++i) e = rig.step();
    if (wait) {
      ASSERT_EQ(e.state, TrackState::kLocked);
      EXPECT_EQ(rig.tracker->stats().locks, 1);
      EXPECT_LT((e.p_OL - rig.world.people[0].p).norm(), 0.2);
    }
  }
}

// Selection: the bearing 12 deg beside the only box in the gate (a bystander; the leader's box not
// detected, 7.9 deg from its box): the paper's gate (select_margin_deg = gate_deg) locks the bystander, the
// default margin (3 deg) waits.
TEST(FusionTracker, TheSelectionMarginKeepsABearingBesideTheOnlyBoxFromSelectingIt) {
  for (const double margin : {20.0, FusionTrackerParams{}.select_margin_deg}) {
    FusionTrackerParams p;
    p.select_margin_deg = margin;
    Rig rig(p, {Cylinder{{3.5, 0.0}}, Cylinder{{3.0, -1.5}}});
    *rig.bearing = deg2rad(12.0);
    LeaderEstimate e;
    for (int i = 0; i < 20; ++i) e = rig.step();
    EXPECT_EQ(rig.tracker->stats().locks, margin > 10.0 ? 1 : 0) << margin;
  }
}

TEST(FusionTracker, ParamErrorsNameTheField) {
  FusionTrackerParams p;
  p.init_max_gap_s = 0.2;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "init_max_gap_s");
    EXPECT_STREQ(e.what(), "init_max_gap_s: expected a number > init_min_gap_s = 0.3, got 0.2");
  }
  p = FusionTrackerParams{};
  p.max_association_radius_m = 0.1;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "max_association_radius_m: expected a number >= association_radius_m = 0.2, got 0.1");
  }
  p = FusionTrackerParams{};
  p.switch_time_s = -1.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "switch_time_s");
  }
  p = FusionTrackerParams{};
  p.blocked_half_width_m = 0.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "blocked_half_width_m");
  }
  SensorSuite suite;
  suite.has_aoa = true;
  EXPECT_THROW(FusionTracker(FusionTrackerParams{}, suite, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace leash::tracking
