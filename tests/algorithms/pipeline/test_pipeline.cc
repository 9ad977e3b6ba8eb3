// The pipeline's scheduling contract: each component at its rate on the frame times, the tracker before
// the planner, the command held between planner calls, truth only to TruthInput components, inboxes
// scrubbed and emptied after each call.
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "leash/pipeline/oracles.h"
#include "leash/pipeline/pipeline.h"

namespace leash::pipeline {
namespace {

/// Records every call it gets.
class CountingTracker final : public tracking::LeaderTracker {
 public:
  std::vector<TimeNs>* calls;
  std::vector<std::size_t>* lidar_seen;
  CountingTracker(std::vector<TimeNs>* c, std::vector<std::size_t>* l) : calls(c), lidar_seen(l) {}
  tracking::LeaderEstimate update(const SensorFrame& messages) override {
    calls->push_back(messages.t_ns);
    lidar_seen->push_back(messages.lidar.size());
    for (const auto& scan : messages.lidar)
      for (const auto& pt : scan.points) EXPECT_EQ(pt.hit_id, -1);
    tracking::LeaderEstimate e;
    e.t_ns = messages.t_ns;
    e.has_position = true;
    e.p_OL = {static_cast<double>(calls->size()), 0.0};
    return e;
  }
};

class EchoPlanner final : public navigation::LocalPlanner, public TruthInput {
 public:
  std::vector<TimeNs>* calls;
  int truths = 0;
  explicit EchoPlanner(std::vector<TimeNs>* c) : calls(c) {}
  void setTruth(const GroundTruth&) override { ++truths; }
  VelocityCommand plan(const navigation::PlannerInput& in) override {
    calls->push_back(in.t_ns);
    return {in.leader.p_OL.x(), 0.0, 0.0};  // shows which estimate it saw
  }
};

SensorFrame frameAt(TimeNs t, bool with_scan) {
  SensorFrame f;
  f.t_ns = t;
  if (with_scan) {
    LidarScan scan;
    scan.points.resize(3);
    for (auto& p : scan.points) p.hit_id = 42;
    f.lidar.push_back(scan);
  }
  return f;
}

TEST(Pipeline, EachComponentAtItsRateAndTheCommandHeld) {
  std::vector<TimeNs> tracker_calls, planner_calls;
  std::vector<std::size_t> lidar_seen;
  auto planner = std::make_unique<EchoPlanner>(&planner_calls);
  EchoPlanner* planner_ptr = planner.get();
  PipelineRates rates;
  rates.tracker_hz = 10;
  rates.planner_hz = 50;
  Pipeline p(std::make_unique<CountingTracker>(&tracker_calls, &lidar_seen),
             std::make_unique<navigation::FollowSetPoint>(navigation::FollowSetPointParams{}), std::move(planner), rates);
  const TimeNs step = 5'000'000;  // 200 Hz
  std::vector<double> commands;
  GroundTruth truth;
  for (int k = 0; k <= 40; ++k) {  // 0 .. 200 ms; a scan every 50 ms
    const VelocityCommand& c = p.step(frameAt(k * step, k % 10 == 0), &truth);
    commands.push_back(c.vx_mps);
  }
  EXPECT_EQ(tracker_calls, (std::vector<TimeNs>{0, 100'000'000, 200'000'000}));
  EXPECT_EQ(lidar_seen, (std::vector<std::size_t>{1, 2, 2}));  // every scan since the previous call, once
  ASSERT_EQ(planner_calls.size(), 11u);                          // 0, 20, ..., 200 ms
  EXPECT_EQ(planner_calls[1], 20'000'000);
  EXPECT_EQ(planner_ptr->truths, 11);  // truth before every planner call, the tracker gets none (no TruthInput)
  // The planner sees the tracker's estimate of the same step (tracker first) and its command is held.
  EXPECT_EQ(commands[0], 1.0);
  EXPECT_EQ(commands[19], 1.0);
  EXPECT_EQ(commands[20], 2.0);
  EXPECT_EQ(commands[21], 2.0);
  EXPECT_EQ(p.timings().tracker_s.size(), 3u);
  EXPECT_EQ(p.timings().planner_s.size(), 11u);
  EXPECT_EQ(p.timings().follow_s.size(), 11u);
}

TEST(Pipeline, WithoutComponentsTheCommandIsZeroAndWithoutTruthOraclesGetNone) {
  Pipeline empty(nullptr, nullptr, nullptr, PipelineRates{});
  EXPECT_EQ(empty.step(frameAt(0, true), nullptr).vx_mps, 0.0);
  EXPECT_FALSE(empty.estimate().has_position);
  EXPECT_FALSE(empty.goal().valid);
  std::vector<TimeNs> calls;
  auto planner = std::make_unique<EchoPlanner>(&calls);
  EchoPlanner* ptr = planner.get();
  Pipeline p(nullptr, nullptr, std::move(planner), PipelineRates{});
  p.step(frameAt(0, false), nullptr);
  EXPECT_EQ(ptr->truths, 0);
  EXPECT_EQ(calls.size(), 1u);
  PipelineRates bad;
  bad.planner_hz = 0;
  EXPECT_THROW(Pipeline(nullptr, nullptr, nullptr, bad), ParamError);
}

TEST(Pipeline, TheLatestOdometryIsThePlannersPose) {
  std::vector<TimeNs> calls;
  Pipeline p(nullptr, nullptr, std::make_unique<EchoPlanner>(&calls), PipelineRates{});
  SensorFrame f = frameAt(0, false);
  Odometry a, b;
  a.X_OR = {1.0, 0.0, 0.0};
  b.X_OR = {2.0, 1.0, 0.5};
  b.vx_mps = 0.3;
  f.odometry = {a, b};
  p.step(f, nullptr);
  EXPECT_EQ(p.X_OR().x, 2.0);
  EXPECT_EQ(p.X_OR().yaw, 0.5);
}

}  // namespace
}  // namespace leash::pipeline
