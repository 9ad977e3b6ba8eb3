// Benchmark of one OMPL baseline cycle (baselines/navigation/ompl_planner.h) beside one RMP planner
// cycle on the same input: 30 static obstacles (cubes of 0.3-0.8 m, 1.2-6 m from the base) and 15
// people walking slowly on circles 1.5-5 m from the base, the goal 4.5 m away in a direction that
// turns with every cycle. The OMPL planner replans at every cycle (replan_period_s 0): RRTConnect,
// two simplification rounds and every FCL footprint check, then pure pursuit. The RMP cycle is the
// paper planner's (the four policies, 4 sub-steps) on the same cubes and people.
// Run in the same benchmark process as the RMP bench's 200-cell cycle, Release build, one core:
//   taskset -c 0 <build>/bin/leash_bench --benchmark_filter='RmpPlannerCycle|NavSceneCycle'
// Counters: p50_ms / p95_ms / max_ms of the cycles' thread CPU time; for OMPL also no_path (the share
// of cycles without a path within the budget) and states (mean path states).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "leash/baselines/navigation/ompl_planner.h"
#include "leash/core/rng.h"
#include "leash/core/stopwatch.h"
#include "leash/core/time.h"
#include "leash/navigation/rmp_planner.h"

namespace {

using namespace leash;
using leash::navigation::FixedObstacleSource;
using leash::navigation::FollowGoal;
using leash::navigation::LocalPlanner;
using leash::navigation::Obstacle;
using leash::navigation::PersonBox;
using leash::navigation::PlannerInput;

/// 15 people on circles 1.5-5 m from the base: one fresh box each per cycle.
class WalkingPeople final : public leash::navigation::PeopleSource {
 public:
  WalkingPeople() {
    Rng rng(1, "bench/nav_ompl/people");
    for (int i = 0; i < 15; ++i) circles_.push_back({rng.uniform(1.5, 5.0), rng.uniform(-3.14, 3.14)});
  }
  void boxes(const PlannerInput& in, std::vector<PersonBox>& out) override {
    const double t = nsToSeconds(in.t_ns);
    for (std::size_t i = 0; i < circles_.size(); ++i) {
      const double a = circles_[i].y() + 0.2 * t;
      const double r = circles_[i].x();
      out.push_back({Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.875), Eigen::Vector3d(0.25, 0.25, 0.875),
                     in.t_ns});
    }
  }

 private:
  std::vector<Eigen::Vector2d> circles_;
};

/// 30 cubes of 0.3-0.8 m standing on the ground 1.2-6 m from the origin.
std::vector<Obstacle> thirtyObstacles() {
  Rng rng(2, "bench/nav_ompl/obstacles");
  std::vector<Obstacle> cubes;
  for (int i = 0; i < 30; ++i) {
    const double r = rng.uniform(1.2, 6.0), a = rng.uniform(-3.14, 3.14), s = rng.uniform(0.3, 0.8);
    cubes.push_back({Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.5 * s), s});
  }
  return cubes;
}

SensorSuite anymal() {
  SensorSuite suite;
  suite.footprint = {0.93, 0.53, 0.7};
  suite.limits = {1.0, 0.5, 1.0, 1.0, 2.0};
  return suite;
}

/// Runs `planner` for the benchmark's iterations on the scene; fills the timing counters.
template <class Record>
void runCycles(benchmark::State& state, LocalPlanner& planner, Record record) {
  FollowGoal goal;
  goal.valid = true;
  const tracking::LeaderEstimate leader;
  const SensorFrame frame;
  std::vector<double> ms;
  long k = 0;
  for (auto _ : state) {
    const double t = 0.02 * static_cast<double>(k);
    const double a = 0.37 * static_cast<double>(k);
    const Pose2 X_OR{0.0, 0.0, 0.5 * a};
    goal.p_OG = {4.5 * std::cos(a), 4.5 * std::sin(a)};
    goal.yaw_OG = a;
    Stopwatch sw;
    const VelocityCommand cmd = planner.plan({secondsToNs(t), X_OR, VelocityCommand{0.4, 0.1, 0.3}, goal, leader, frame});
    ms.push_back(1e3 * sw.elapsedCpuS());
    benchmark::DoNotOptimize(cmd);
    record();
    ++k;
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p95_ms"] = at(0.95);
  state.counters["max_ms"] = ms.back();
}

void BM_OmplNavSceneCycle(benchmark::State& state) {
  baselines::navigation::OmplPlannerParams p;
  p.replan_period_s = 0.0;
  baselines::navigation::OmplPlanner planner(p, anymal(), std::make_unique<FixedObstacleSource>(thirtyObstacles()),
                                             std::make_unique<WalkingPeople>(), 1);
  double no_path = 0, states = 0, cycles = 0;
  runCycles(state, planner, [&] {
    cycles += 1;
    if (planner.lastCycle().status == baselines::navigation::OmplStatus::kNoPath) no_path += 1;
    states += static_cast<double>(planner.path().size());
  });
  state.counters["no_path"] = no_path / cycles;
  state.counters["states"] = states / cycles;
}
BENCHMARK(BM_OmplNavSceneCycle)->Unit(benchmark::kMicrosecond);

void BM_RmpNavSceneCycle(benchmark::State& state) {
  leash::navigation::RmpPlanner planner(leash::navigation::RmpPlannerParams{}, anymal(),
                                        std::make_unique<FixedObstacleSource>(thirtyObstacles()),
                                        std::make_unique<WalkingPeople>());
  runCycles(state, planner, [] {});
}
BENCHMARK(BM_RmpNavSceneCycle)->Unit(benchmark::kMicrosecond);

}  // namespace
