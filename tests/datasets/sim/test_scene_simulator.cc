// The scene simulator: multi-rate scheduling with latencies on the simulated clock, ground truth,
// determinism per seed, independence of the sensors' random streams, and its parameter errors.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "leash/core/error.h"
#include "leash/sim/scene_simulator.h"

namespace leash::sim {
namespace {

/// A small scene: a wall, a chair leg, a leader walking a straight line, one standing person.
SceneParams smallScene(double duration_s = 2.0) {
  SceneParams p;
  p.duration_s = duration_s;
  p.geometry.boxes.push_back(BoxParams::standing(101, SemanticClass::kWall, 6.0, 0.0, 0.15, 8.0, 2.5));
  p.geometry.cylinders.push_back(CylinderParams::standing(102, SemanticClass::kFurniture, 3.0, -1.0, 0.0125, 0.45));
  PersonParams leader;
  leader.id = 1;
  leader.behaviour = PersonBehaviour::kPath;
  leader.x_m = 2.0;
  leader.y_m = 0.5;
  WaypointParams w;
  w.x_m = 5.0;
  w.y_m = 0.5;
  w.speed_mps = 1.0;
  leader.waypoints.push_back(w);
  PersonParams bystander;
  bystander.id = 2;
  bystander.behaviour = PersonBehaviour::kStand;
  bystander.x_m = 3.0;
  bystander.y_m = 1.5;
  p.people.people = {leader, bystander};
  p.people.leader_id = 1;
  return p;
}

/// Runs `sim` to the end with a constant command, calling `f(frame, truth)` after every step.
template <class F>
void runAll(SceneSimulator& sim, const VelocityCommand& cmd, F f) {
  SensorFrame frame;
  GroundTruth truth;
  while (!sim.done()) {
    sim.step(cmd, frame, &truth);
    f(frame, truth);
  }
}

TEST(SceneSimulator, SensorsFireAtTheirRatesAndArriveAfterTheirLatency) {
  const SceneParams p = smallScene(2.0);
  SceneSimulator sim(p, 7);
  const TimeNs step = sim.stepNs();
  ASSERT_EQ(step, 5'000'000);
  ASSERT_EQ(sim.totalSteps(), 400);
  const SensorSuite& s = sim.sensors();
  ASSERT_TRUE(s.has_lidar);
  ASSERT_TRUE(s.has_aoa);
  ASSERT_EQ(s.cameras.size(), 4u);
  int odometry = 0, scans = 0, depth = 0, detections = 0, aoa = 0;
  // Delivery: the first step end at or after capture + latency. Capture: a step end.
  auto checkDelivery = [&](TimeNs capture, TimeNs latency, TimeNs delivered) {
    EXPECT_EQ(capture % step, 0) << "captures happen at step ends";
    EXPECT_GE(delivered, capture + latency);
    EXPECT_LT(delivered - step, capture + latency);
  };
  runAll(sim, VelocityCommand{}, [&](const SensorFrame& f, const GroundTruth& g) {
    EXPECT_EQ(f.t_ns, g.t_ns);
    for (const auto& o : f.odometry) checkDelivery(o.t_ns, s.odometry_latency_ns, f.t_ns), ++odometry;
    for (const auto& l : f.lidar) checkDelivery(l.t_ns, s.lidar.latency_ns, f.t_ns), ++scans;
    for (const auto& d : f.depth)
      checkDelivery(d.image.t_ns, s.cameras[static_cast<std::size_t>(d.camera)].latency_ns, f.t_ns), ++depth;
    for (const auto& d : f.detections)
      checkDelivery(d.t_ns, s.cameras[static_cast<std::size_t>(d.camera)].detector_latency_ns, f.t_ns), ++detections;
    for (const auto& c : f.aoa) checkDelivery(c.t_ns, s.aoa.latency_ns, f.t_ns), ++aoa;
  });
  // Captures are due at k / rate for k = 0, 1, ...; the first happens at the first step end (5 ms), and
  // a message counts only if it was delivered before the end (2 s).
  auto expected = [&](double rate_hz, TimeNs latency) {
    int n = 0;
    for (int k = 0;; ++k) {
      const TimeNs due = static_cast<TimeNs>(std::llround(k * 1e9 / rate_hz));
      const TimeNs capture = std::max<TimeNs>(step, (due + step - 1) / step * step);
      const TimeNs delivered = (capture + latency + step - 1) / step * step;
      if (capture > 2'000'000'000 || delivered > 2'000'000'000) break;
      ++n;
    }
    return n;
  };
  EXPECT_EQ(odometry, expected(s.odometry_rate_hz, s.odometry_latency_ns));
  EXPECT_EQ(scans, expected(s.lidar.model.rate_hz, s.lidar.latency_ns));
  EXPECT_EQ(depth, 4 * expected(s.cameras[0].rate_hz, s.cameras[0].latency_ns));
  EXPECT_EQ(detections, 4 * expected(s.cameras[0].rate_hz, s.cameras[0].detector_latency_ns));
  EXPECT_EQ(aoa, expected(s.aoa.rate_hz, s.aoa.latency_ns));
  EXPECT_EQ(scans, 20);  // 10 Hz for 2 s; the last (captured at 1.9 s) arrives at 1.95 s
  EXPECT_EQ(sim.timings().lidar_s.size(), 21u);  // the scan due at 2.0 s is captured at the last step, never delivered
  EXPECT_EQ(sim.timings().physics_s.size(), 400u);
}

TEST(SceneSimulator, GroundTruthFollowsTheRobotThePeopleAndTheBeacon) {
  SceneParams p = smallScene(1.0);
  p.robot.max_accel_mps2 = 100.0;  // reach the command almost at once
  p.robot.time_constant_s = 0.0;
  SceneSimulator sim(p, 3);
  VelocityCommand cmd;
  cmd.vx_mps = 0.5;
  GroundTruth last;
  runAll(sim, cmd, [&](const SensorFrame&, const GroundTruth& g) { last = g; });
  EXPECT_NEAR(last.X_WR.x, 0.5, 0.01);  // 1 s at 0.5 m/s
  EXPECT_NEAR(last.X_WR.y, 0.0, 1e-12);
  EXPECT_EQ(last.X_WR.x, sim.robot().X_WR().x);
  ASSERT_EQ(last.people.size(), 2u);
  EXPECT_EQ(last.leader_id, 1);
  const PersonTruth& leader = last.people[0].id == 1 ? last.people[0] : last.people[1];
  EXPECT_TRUE(leader.is_leader);
  EXPECT_NEAR(leader.p_W.x(), 3.0, 1e-9);  // walks at 1 m/s from x = 2 for 1 s
  // The beacon: 0.3 m to the right of the leader walking along +x, 1 m high.
  EXPECT_NEAR(last.p_W_beacon.x(), leader.p_W.x(), 1e-9);
  EXPECT_NEAR(last.p_W_beacon.y(), leader.p_W.y() - 0.3, 1e-9);
  EXPECT_NEAR(last.p_W_beacon.z(), 1.0, 1e-12);
  // Clearance to the chair leg at (3, -1): the footprint (0.93 x 0.53) centred at (0.5, 0).
  // The nearest footprint point is its front right corner (0.5 + 0.465, -0.265).
  EXPECT_NEAR(last.clearance_static_m, std::hypot(3.0 - (last.X_WR.x + 0.465), 1.0 - 0.265) - 0.0125, 1e-6);
  EXPECT_FALSE(last.collision_static);
}

TEST(SceneSimulator, SameSeedSameEpisodeAndSensorStreamsAreIndependent) {
  const SceneParams p = smallScene(0.6);
  SceneSimulator a(p, 11), b(p, 11), c(p, 12);
  SceneParams no_cameras = p;
  no_cameras.depth_cameras.enabled = false;
  SceneSimulator d(no_cameras, 11);
  SensorFrame fa, fb, fc, fd;
  GroundTruth ga, gb, gc, gd;
  bool lidar_differs_with_seed = false;
  int compared_scans = 0, compared_cycles = 0;
  while (!a.done()) {
    a.step({}, fa, &ga);
    b.step({}, fb, &gb);
    c.step({}, fc, &gc);
    d.step({}, fd, &gd);
    ASSERT_EQ(fa.lidar.size(), fb.lidar.size());
    for (std::size_t i = 0; i < fa.lidar.size(); ++i) {
      ASSERT_EQ(fa.lidar[i].points.size(), fb.lidar[i].points.size());
      for (std::size_t k = 0; k < fa.lidar[i].points.size(); ++k) {
        ASSERT_EQ(fa.lidar[i].points[k].range_m, fb.lidar[i].points[k].range_m);
        ASSERT_EQ(fa.lidar[i].points[k].range_m, fd.lidar[i].points[k].range_m) << "cameras off changed the LiDAR";
        if (fa.lidar[i].points[k].range_m != fc.lidar[i].points[k].range_m) lidar_differs_with_seed = true;
      }
      ++compared_scans;
    }
    ASSERT_EQ(fa.depth.size(), fb.depth.size());
    for (std::size_t i = 0; i < fa.depth.size(); ++i) ASSERT_EQ(fa.depth[i].image.depth_m, fb.depth[i].image.depth_m);
    ASSERT_EQ(fa.detections.size(), fb.detections.size());
    for (std::size_t i = 0; i < fa.detections.size(); ++i) {
      ASSERT_EQ(fa.detections[i].detections.size(), fb.detections[i].detections.size());
      for (std::size_t k = 0; k < fa.detections[i].detections.size(); ++k)
        ASSERT_EQ(fa.detections[i].detections[k].u_min, fb.detections[i].detections[k].u_min);
    }
    ASSERT_EQ(fa.aoa.size(), fd.aoa.size());
    for (std::size_t i = 0; i < fa.aoa.size(); ++i) {
      ASSERT_EQ(fa.aoa[i].ch0, fb.aoa[i].ch0);
      ASSERT_EQ(fa.aoa[i].ch0, fd.aoa[i].ch0) << "cameras off changed the AoA sensor";
      ++compared_cycles;
    }
    ASSERT_EQ(fd.depth.size(), 0u);
    ASSERT_EQ(fd.detections.size(), 0u);
    ASSERT_EQ(ga.X_WR.x, gd.X_WR.x);
  }
  EXPECT_GT(compared_scans, 3);
  EXPECT_GT(compared_cycles, 1);
  EXPECT_TRUE(lidar_differs_with_seed);
}

TEST(SceneSimulator, StepAfterTheEndThrows) {
  SceneSimulator sim(smallScene(0.01), 1);
  SensorFrame f;
  sim.step({}, f, nullptr);
  sim.step({}, f, nullptr);
  ASSERT_TRUE(sim.done());
  try {
    sim.step({}, f, nullptr);
    FAIL() << "no throw";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "SceneSimulator::step: the episode has ended (duration_s reached)");
  }
}

TEST(SceneSimulator, ParameterErrorsNameTheField) {
  SceneParams no_leader = smallScene();
  no_leader.people.leader_id = -1;
  try {
    SceneSimulator sim(no_leader, 1);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "aoa.enabled");
    EXPECT_EQ(e.message(), "the AoA sensor needs a leader carrying the beacon: set people.leader_id, or aoa.enabled: "
                           "false");
  }
  SceneParams fast = smallScene();
  fast.aoa.rate_hz = 100;
  fast.aoa.rf.receiver.slot_samples = 2048;  // a cycle is 8 x 2048 samples at 1 MS/s = 16.384 ms
  try {
    SceneSimulator sim(fast, 1);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "aoa.rate_hz");
    EXPECT_EQ(e.message(), "expected at most 61.03515625 Hz (one TDM cycle takes 16.384 ms), got 100");
  }
  SceneParams clash = smallScene();
  clash.people.people[1].id = 102;  // the chair leg's id
  try {
    SceneSimulator sim(clash, 1);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "people.people");
    EXPECT_EQ(e.message(), "person id 102 is also the id of a cylinder in geometry.cylinders; ids are unique in the "
                           "world");
  }
  // The base's footprint reaches 0.265 m sideways from its centre (the default 0.53 m width) and a person's
  // radius is 0.25 m: a bystander 0.4 m to the side overlaps it, one 0.6 m away does not.
  SceneParams on_robot = smallScene();
  on_robot.people.people[1].x_m = 0.0;
  on_robot.people.people[1].y_m = -0.4;
  try {
    SceneSimulator sim(on_robot, 1);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "people.people");
    EXPECT_EQ(e.message(), "person id 2 starts on the robot's footprint (the robot starts at (0.00, 0.00) m); start "
                           "them clear of it");
  }
  on_robot.people.people[1].y_m = -0.6;
  EXPECT_NO_THROW(SceneSimulator(on_robot, 1));
}

}  // namespace
}  // namespace leash::sim
