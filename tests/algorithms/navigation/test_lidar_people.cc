// People near the base from the LiDAR (navigation/lidar_people.h): a person in the cameras' diagonal seam
// becomes a box of a person's size, a camera box explains its own person, static clusters (a chair, a
// mapped post, a post that stays put) become none, and in closed loop the RMP planner backs off from a
// person walking in along the seam only with the LiDAR source on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/navigation/lidar_people.h"
#include "leash/navigation/map_sources.h"
#include "leash/sim/collision.h"
#include "leash/sim/robot.h"
#include "leash/sim/world.h"
#include "synthetic_scene.h"

namespace leash::navigation {
namespace {

using mapping::testing::cameraPose;
using mapping::testing::defaultCamera;
using mapping::testing::render;
using MapScene = mapping::testing::Scene;
using mapping::testing::SceneCylinder;

constexpr TimeNs kOneMs = 1'000'000;

/// A VLP-16 at 1 deg steps (360 columns), 10 Hz, 0.6 m above the base's origin.
LidarInfo lidarInfo() {
  LidarInfo l;
  l.model.azimuth_step_deg = 1.0;
  l.X_RL.p = Eigen::Vector3d(0, 0, 0.6);
  l.latency_ns = 50 * kOneMs;
  return l;
}

/// The exact scan of `scene` from the base at X_OR (O = the scene's frame), stamped t_ns.
LidarScan scanOf(const MapScene& scene, const LidarInfo& info, const Pose2& X_OR, TimeNs t_ns) {
  LidarScan s;
  s.t_ns = t_ns;
  s.num_rings = info.model.num_rings;
  s.azimuth_steps = info.model.azimuthSteps();
  const Pose3 X_OL = X_OR.toPose3() * info.X_RL;
  for (int a = 0; a < s.azimuth_steps; ++a)
    for (int r = 0; r < s.num_rings; ++r) {
      const double az = info.model.azimuthRad(a), el = info.model.ringElevationRad(r);
      const Eigen::Vector3d d_L(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double t = scene.castRay(X_OL.p, X_OL.rotate(d_L));
      LidarPoint p;
      p.azimuth_rad = static_cast<float>(az);
      p.ring = static_cast<std::uint16_t>(r);
      p.valid = t >= info.model.min_range_m && t <= info.model.max_range_m;
      if (p.valid) {
        p.range_m = static_cast<float>(t);
        p.x = static_cast<float>(t * d_L.x());
        p.y = static_cast<float>(t * d_L.y());
        p.z = static_cast<float>(t * d_L.z());
      }
      s.points.push_back(p);
    }
  return s;
}

/// Runs one scan of `scene` from the base at rest at the origin through `lidar`.
std::vector<PersonBox> peopleIn(LidarPeople& lidar, const MapScene& scene, TimeNs t_ns,
                                const std::vector<TimedBox>& camera = {}, const mapping::OccupancyMap* map = nullptr,
                                bool has_leader = false, const Eigen::Vector2d& leader = Eigen::Vector2d::Zero()) {
  std::vector<PersonBox> out;
  const LidarInfo info = lidarInfo();
  lidar.update(scanOf(scene, info, Pose2{}, t_ns), info, Pose2{}, Pose2{}, camera, map, has_leader, leader, 1.0, out);
  return out;
}

MapScene withPerson(const Eigen::Vector2d& at) {
  MapScene s;
  s.ground = true;
  s.cylinders.push_back({at, 0.25, 0.0, 1.75});
  return s;
}

/// The obstacle course's chair on the ground: four 2.5 cm legs under a 0.44 m seat at 0.45 m, a back on its
/// far side (+y), centred at (2, 1).
MapScene obstacleCourseChair() {
  MapScene chair;
  chair.ground = true;
  for (const double x : {1.8, 2.2})
    for (const double y : {0.8, 1.2}) chair.boxes.push_back({{x - 0.0125, y - 0.0125, 0.0}, {x + 0.0125, y + 0.0125, 0.45}});
  chair.boxes.push_back({{1.78, 0.78, 0.45}, {2.22, 1.22, 0.49}});
  chair.boxes.push_back({{1.78, 1.185, 0.49}, {2.22, 1.215, 0.91}});
  return chair;
}

/// The map after the front camera has seen `scene` many times: 12 images from along y = 0 (x = -0.5 to 2.25
/// m), each looking at (2, 1).
mapping::OccupancyMap mappedFromAlongTheDrive(const MapScene& scene) {
  mapping::OccupancyMap map;
  const CameraInfo cam = defaultCamera();
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d at(0.25 * i - 0.5, 0.0, 0.45);
    const Pose3 X_MC = cameraPose(at, std::atan2(1.0 - at.y(), 2.0 - at.x()), 0.17);
    map.integrate(render(scene, cam, X_MC), cam, X_MC, {});
  }
  return map;
}

TEST(LidarPeople, APersonInTheSeamBecomesABoxOfAPersonsSize) {
  LidarPeople lidar(LidarPeopleParams{});
  const Eigen::Vector2d at(1.1, 1.1);  // 45 deg, 1.56 m from the base's centre
  const std::vector<PersonBox> boxes = peopleIn(lidar, withPerson(at), 0);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR((boxes[0].center.head<2>() - at).norm(), 0.0, 0.08);
  EXPECT_NEAR(boxes[0].center.z(), 0.9, 1e-9);
  EXPECT_NEAR(boxes[0].half_extents.x(), 0.25, 1e-9);
  EXPECT_NEAR(boxes[0].half_extents.z(), 0.9, 1e-9);
  EXPECT_FALSE(boxes[0].leader);
  EXPECT_GE(boxes[0].t_ns, 0);
  EXPECT_LE(boxes[0].t_ns, 100 * kOneMs);

  // A description without a rate (recorded data): every column at the scan's time.
  LidarInfo no_rate = lidarInfo();
  no_rate.model.rate_hz = 0.0;
  LidarPeople recorded(LidarPeopleParams{});
  std::vector<PersonBox> at_scan;
  recorded.update(scanOf(withPerson(at), no_rate, Pose2{}, 5 * kOneMs), no_rate, Pose2{}, Pose2{}, {}, nullptr, false,
                  Eigen::Vector2d::Zero(), 1.0, at_scan);
  ASSERT_EQ(at_scan.size(), 1u);
  EXPECT_EQ(at_scan[0].t_ns, 5 * kOneMs);

  // Beyond radius_m (3 m): none.
  LidarPeople far(LidarPeopleParams{});
  EXPECT_TRUE(peopleIn(far, withPerson({2.3, 2.3}), 0).empty());
  LidarPeople within(LidarPeopleParams{});
  EXPECT_EQ(peopleIn(within, withPerson({1.9, 1.9}), 0).size(), 1u);

  // The leader's estimate beside it: marked.
  LidarPeople with_leader(LidarPeopleParams{});
  const std::vector<PersonBox> led = peopleIn(with_leader, withPerson(at), 0, {}, nullptr, true, {1.3, 1.1});
  ASSERT_EQ(led.size(), 1u);
  EXPECT_TRUE(led[0].leader);

  // Off: the planner's source makes no LidarPeople.
  SensorSuite suite;
  suite.has_lidar = true;
  suite.lidar = lidarInfo();
  LidarPeopleParams off;
  off.enabled = false;
  const DepthPeopleSource camera_only(std::make_shared<DepthPerception>(suite, DepthPerceptionParams{}), off, nullptr, 1.0);
  EXPECT_EQ(camera_only.lidarPeople(), nullptr);
}

TEST(LidarPeople, ACameraBoxExplainsItsOwnPersonWhileItIsRecent) {
  const Eigen::Vector2d at(1.5, 0.2);
  const TimedBox box{0, {{1.3, 0.0, 0.0}, {1.8, 0.5, 1.75}}};
  LidarPeople recent(LidarPeopleParams{});
  EXPECT_TRUE(peopleIn(recent, withPerson(at), 200 * kOneMs, {box}).empty());
  ASSERT_EQ(recent.lastClusters().size(), 1u);
  EXPECT_TRUE(recent.lastClusters()[0].explained);
  LidarPeople old(LidarPeopleParams{});
  EXPECT_EQ(peopleIn(old, withPerson(at), 400 * kOneMs, {box}).size(), 1u);  // 0.4 s > camera_box_window_s 0.3
  LidarPeople elsewhere(LidarPeopleParams{});
  const TimedBox other{0, {{3.0, 2.0, 0.0}, {3.5, 2.5, 1.75}}};
  EXPECT_EQ(peopleIn(elsewhere, withPerson(at), 200 * kOneMs, {other}).size(), 1u);
}

/// The map of `scene` seen by a camera at the origin looking along `yaw` (three images).
mapping::OccupancyMap mapOf(const MapScene& scene, double yaw) {
  mapping::OccupancyMap map;
  CameraInfo cam = defaultCamera();
  const Pose3 X_MC = cameraPose({0, 0, 0.45}, yaw, 0.17);
  for (int i = 0; i < 3; ++i) map.integrate(render(scene, cam, X_MC), cam, X_MC, {});
  return map;
}

// Regression: a post as wide as a person is a planar person; on the map (or standing still for
// static_after_s) it is none, unless it moves.
TEST(LidarPeople, AStaticPersonSizedClusterIsNoPersonOnTheMapOrAfterStandingStill) {
  MapScene post;
  post.ground = true;
  post.cylinders.push_back({{1.4, 0.0}, 0.2, 0.0, 1.2});
  LidarPeopleParams no_time;
  no_time.static_after_s = 0.0;
  LidarPeople unmapped(no_time);
  EXPECT_EQ(peopleIn(unmapped, post, 0).size(), 1u);  // a person to the LiDAR alone

  const mapping::OccupancyMap map = mapOf(post, 0.0);
  LidarPeople mapped(no_time);
  EXPECT_TRUE(peopleIn(mapped, post, 0, {}, &map).empty());
  ASSERT_EQ(mapped.lastClusters().size(), 1u);
  EXPECT_TRUE(mapped.lastClusters()[0].on_map);

  // The same cluster walking through the mapped cells at 0.5 m/s is a person from its second scan.
  LidarPeople walking(no_time);
  int boxed = 0;
  for (int k = 0; k < 4; ++k) {
    MapScene s = post;
    s.cylinders[0].axis = Eigen::Vector2d(1.5 - 0.05 * k, 0.0);
    boxed += static_cast<int>(peopleIn(walking, s, k * 100 * kOneMs, {}, &map).size());
  }
  EXPECT_GE(boxed, 3);

  // Unmapped but standing still: a box until static_after_s (1.5 s), none after.
  LidarPeople still(LidarPeopleParams{});
  for (int k = 0; k <= 14; ++k) EXPECT_EQ(peopleIn(still, post, k * 100 * kOneMs).size(), 1u) << "scan " << k;
  EXPECT_TRUE(peopleIn(still, post, 1500 * kOneMs).empty());
}

TEST(LidarPeople, AChairLegIsNoPersonAndAMappedChairIsNone) {
  MapScene leg;
  leg.ground = true;
  leg.boxes.push_back({{1.2, 0.5, 0.0}, {1.225, 0.525, 0.45}});
  LidarPeople lone(LidarPeopleParams{});
  EXPECT_TRUE(peopleIn(lone, leg, 0).empty());  // 2.5 cm: narrower than min_leg_width_m

  MapScene chair;  // four 2.5 cm legs under a 0.45 m seat, a back
  chair.ground = true;
  for (const double x : {1.0, 1.425})
    for (const double y : {0.6, 1.025}) chair.boxes.push_back({{x, y, 0.0}, {x + 0.025, y + 0.025, 0.45}});
  chair.boxes.push_back({{1.0, 0.6, 0.42}, {1.45, 1.05, 0.47}});
  chair.boxes.push_back({{1.42, 0.6, 0.47}, {1.45, 1.05, 0.9}});
  LidarPeople unmapped(LidarPeopleParams{});
  EXPECT_EQ(peopleIn(unmapped, chair, 0).size(), 1u);  // the seat's corner with the back: person-like
  const mapping::OccupancyMap map = mapOf(chair, std::atan2(0.8, 1.2));
  LidarPeople mapped(LidarPeopleParams{});
  EXPECT_TRUE(peopleIn(mapped, chair, 0, {}, &map).empty());
}

// Regression (issue 10, paper_closed_loop between_chairs): as the base drives past a chair, the nearest
// return of each column falls on the seat's edge, the back or a leg in turn, so the chair's cluster
// centre jumps between scans and its track seems to move faster than moving_speed_mps; the map, which
// has seen the chair many times, must still make it static. Before static_map_sure_log_odds every such
// cluster became a person box beside the base and held it back from the set point.
TEST(LidarPeople, AWellMappedChairTheBaseDrivesPastIsNoPersonThoughItsClusterJumps) {
  const MapScene chair = obstacleCourseChair();
  const mapping::OccupancyMap map = mappedFromAlongTheDrive(chair);
  const LidarInfo info = lidarInfo();
  // The base drives along y = 0 from x = 0 to 3.6 m at 0.6 m/s, one scan per 0.1 s.
  const auto drivePast = [&](const LidarPeopleParams& params, double& fastest_mapped_mps) {
    LidarPeople lidar(params);
    int boxes = 0;
    fastest_mapped_mps = 0.0;
    for (int k = 0; k <= 60; ++k) {
      const Pose2 X_OR{0.06 * k, 0.0, 0.0};
      std::vector<PersonBox> out;
      lidar.update(scanOf(chair, info, X_OR, k * 100 * kOneMs), info, X_OR, X_OR, {}, &map, false,
                   Eigen::Vector2d::Zero(), 1.0, out);
      boxes += static_cast<int>(out.size());
      for (const LidarPeople::Cluster& c : lidar.lastClusters())
        if (c.on_map) fastest_mapped_mps = std::max(fastest_mapped_mps, c.speed_mps);
    }
    return boxes;
  };
  // The chair's returns kept in their columns (see_past_static off), so its cluster is there to judge.
  LidarPeopleParams nearest;
  nearest.see_past_static = false;
  double fastest_mps = 0.0;
  EXPECT_EQ(drivePast(nearest, fastest_mps), 0);
  EXPECT_GT(fastest_mps, LidarPeopleParams{}.moving_speed_mps);  // the chair's track did seem to move
  // Without the rule (sure cells above the map's clamp): the same drive makes boxes of the chair.
  LidarPeopleParams speed_only = nearest;
  speed_only.static_map_sure_log_odds = 100.0;
  EXPECT_GT(drivePast(speed_only, fastest_mps), 0);
  // The default passes over the chair's returns: no box either.
  EXPECT_EQ(drivePast(LidarPeopleParams{}, fastest_mps), 0);
}

// Regression (issue 10, nav_blocker course_blocked seeds 8 and 9): a bystander walking past the far side
// of a chair, seen from the base across the chair, was no cluster at all for 2 s before contact: in every
// column towards them the chair's seat, back or a leg was nearer and took the column. Returns inside sure
// static map leaves are now passed over (see_past_static), and the person above and around the chair is
// seen.
TEST(LidarPeople, APersonBehindAMappedChairIsSeenPastIt) {
  const MapScene chair = obstacleCourseChair();
  const mapping::OccupancyMap map = mappedFromAlongTheDrive(chair);
  MapScene scene = chair;
  const Eigen::Vector2d person(2.45, 1.45);  // beyond the back, on the line from the base across the chair
  scene.cylinders.push_back({person, 0.25, 0.0, 1.75});
  const auto nearestBox = [&](const LidarPeopleParams& params) {
    LidarPeople lidar(params);
    double best = std::numeric_limits<double>::infinity();
    for (const PersonBox& b : peopleIn(lidar, scene, 0, {}, &map)) best = std::min(best, (b.center.head<2>() - person).norm());
    return best;
  };
  LidarPeopleParams nearest;
  nearest.see_past_static = false;
  EXPECT_GT(nearestBox(nearest), 0.5);            // before: no box of the person
  EXPECT_LT(nearestBox(LidarPeopleParams{}), 0.25);  // now: one within their radius of their axis
  // Without a map nothing is passed over.
  LidarPeople no_map(LidarPeopleParams{});
  LidarPeople no_map_nearest(nearest);
  EXPECT_EQ(peopleIn(no_map, scene, 0).size(), peopleIn(no_map_nearest, scene, 0).size());
}

TEST(LidarPeople, BadParamsAreNamed) {
  RmpMapPlannerParams p;
  p.lidar_people.max_height_m = 0.1;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "lidar_people.max_height_m: expected a number > min_height_m = 0.2, got 0.1");
  }
  p = RmpMapPlannerParams{};
  p.lidar_people.clusters.max_person_width_m = 0.1;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()),
              "lidar_people.clusters.max_person_width_m: expected a number >= max_leg_width_m = 0.25, got 0.1");
  }
  p = RmpMapPlannerParams{};
  p.lidar_people.radius_m = 0.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "lidar_people.radius_m: expected a number in (0, 10], got 0");
  }
  p = RmpMapPlannerParams{};
  p.lidar_people.static_map_sure_log_odds = -1.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "lidar_people.static_map_sure_log_odds: expected a number in [0, 100], got -1");
  }
}

struct SeamOutcome {
  double min_people_m = std::numeric_limits<double>::infinity();
  bool collided = false;
};

// The base at its goal (the origin), a robot without cameras (so the detector gives no box, as in the
// seam) and with the LiDAR; a person walks in at 0.5 m/s along the 45 deg diagonal from 3 m and stops
// where the base's centre was. The planner is the registered `rmp` (makeRmpMapPlanner).
SeamOutcome walkInAlongTheSeam(bool lidar_on) {
  sim::RobotParams rp;
  rp.odometry.scale_error_std = 0;
  rp.odometry.yaw_drift_std_radps = 0;
  rp.odometry.position_noise_std_m_per_sqrt_m = 0;
  rp.odometry.yaw_noise_std_rad_per_sqrt_rad = 0;
  sim::RobotBase robot(rp, 1);
  SensorSuite suite;
  suite.footprint = {rp.length_m, rp.width_m, rp.height_m};
  suite.limits = {rp.max_vx_mps, rp.max_vy_mps, rp.max_yaw_rate_radps, rp.max_accel_mps2, rp.max_yaw_accel_radps2};
  suite.has_lidar = true;
  suite.lidar = lidarInfo();
  RmpMapPlannerParams params;
  params.lidar_people.enabled = lidar_on;
  const std::unique_ptr<RmpPlanner> planner = makeRmpMapPlanner(params, suite, MapQuery::kMultiResolution);

  const Eigen::Vector2d start = Eigen::Vector2d(1, 1).normalized() * 3.0;
  const Eigen::Vector2d v = -start.normalized() * 0.5;
  const double stop_s = start.norm() / 0.5;
  const auto person_at = [&](double t) { return start + std::min(t, stop_s) * v; };
  sim::World world{sim::SceneGeometryParams{}};
  world.addBody(sim::Body::standing(1, start.x(), start.y(), sim::BodyShape::kCylinder, 0.25, 1.75));
  sim::CollisionWorld collision(world, robot.footprint());

  FollowGoal goal;
  goal.valid = true;
  goal.p_OG = goal.p_OL = Eigen::Vector2d::Zero();
  const tracking::LeaderEstimate leader;
  SensorFrame inbox;
  std::vector<LidarScan> in_flight;  // scans not yet delivered
  SeamOutcome out;
  VelocityCommand cmd;
  const double step_s = 0.005;
  const TimeNs delay_ns = 100 * kOneMs + suite.lidar.latency_ns;
  for (long k = 0; k < 2400; ++k) {  // 12 s
    const double t = static_cast<double>(k) * step_s;
    const TimeNs t_ns = secondsToNs(t);
    if (k % 20 == 0) {  // a revolution starts every 0.1 s
      MapScene s = withPerson(person_at(t));
      in_flight.push_back(scanOf(s, suite.lidar, robot.X_WR(), t_ns));
    }
    if (k % 4 == 0) {  // the planner at 50 Hz
      inbox.t_ns = t_ns;
      inbox.odometry.push_back(robot.odometry(t_ns));
      while (!in_flight.empty() && in_flight.front().t_ns + delay_ns <= t_ns) {
        inbox.lidar.push_back(in_flight.front());
        in_flight.erase(in_flight.begin());
      }
      const Odometry& odo = inbox.odometry.back();
      cmd = planner->plan({t_ns, odo.X_OR, {odo.vx_mps, odo.vy_mps, odo.yaw_rate_radps}, goal, leader, inbox});
      inbox.clear();
    }
    robot.step(cmd, step_s);
    world.setBodyPosition(0, person_at(t + step_s));
    const sim::Clearance c = collision.query(robot.X_WR());
    out.min_people_m = std::min(out.min_people_m, c.people_m);
    out.collided |= c.collision_people;
  }
  return out;
}

TEST(LidarPeople, ThePlannerBacksOffFromAPersonInTheSeamOnlyWithTheLidarSource) {
  const SeamOutcome off = walkInAlongTheSeam(false);
  const SeamOutcome on = walkInAlongTheSeam(true);
  EXPECT_TRUE(off.collided);
  EXPECT_FALSE(on.collided);
  EXPECT_GT(on.min_people_m, 0.2);
}

}  // namespace
}  // namespace leash::navigation
