// Benchmark of one RMP planner cycle (algorithms/navigation/rmp_planner.h): the cell query of a fixed
// source, the people buffer, the four policies at each of the 4 sub-steps and the integration, with
// 200 obstacle cells around the base (multi-resolution: 0.1 / 0.2 / 0.4 m) and 15 people.
// Release build, one core:
//   taskset -c 0 <build>/bin/leash_bench --benchmark_filter=RmpPlannerCycle
// Counters: p50_ms / p95_ms / max_ms of the cycles' thread CPU time (the target: p95 <= 0.5 ms),
// cells_active (cells within reach of their activation radius, per cycle) and people.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "leash/core/rng.h"
#include "leash/core/stopwatch.h"
#include "leash/core/time.h"
#include "leash/navigation/rmp_planner.h"

namespace {

using namespace leash;
using namespace leash::navigation;

/// 15 people walking slowly on circles 1.5-5 m from the base: one fresh box each per cycle.
class CirclingPeople final : public PeopleSource {
 public:
  CirclingPeople() {
    Rng rng(1, "bench/rmp/people");
    for (int i = 0; i < 15; ++i) centres_.push_back({rng.uniform(1.5, 5.0), rng.uniform(-3.14, 3.14)});
  }
  void boxes(const PlannerInput& in, std::vector<PersonBox>& out) override {
    const double t = nsToSeconds(in.t_ns);
    for (std::size_t i = 0; i < centres_.size(); ++i) {
      const double a = centres_[i].y() + 0.2 * t + 0.3 * static_cast<double>(i);
      const double r = centres_[i].x();
      out.push_back({Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.875), Eigen::Vector3d(0.25, 0.25, 0.875),
                     in.t_ns});
    }
  }

 private:
  std::vector<Eigen::Vector2d> centres_;
};

/// 120 cells of 0.1 m within 0.7-1.5 m of the origin, 60 of 0.2 m within 1.5-2.5 m, 20 of 0.4 m
/// within 2.5-4 m, 0.1-1.2 m above the ground.
std::vector<Obstacle> cellsAroundTheBase() {
  Rng rng(2, "bench/rmp/cells");
  std::vector<Obstacle> cells;
  const struct {
    int count;
    double size, r_min, r_max;
  } rings[] = {{120, 0.1, 0.7, 1.5}, {60, 0.2, 1.5, 2.5}, {20, 0.4, 2.5, 4.0}};
  for (const auto& ring : rings)
    for (int i = 0; i < ring.count; ++i) {
      const double r = rng.uniform(ring.r_min, ring.r_max), a = rng.uniform(-3.14, 3.14);
      cells.push_back({Eigen::Vector3d(r * std::cos(a), r * std::sin(a), rng.uniform(0.1, 1.2)), ring.size});
    }
  return cells;
}

/// guard:0 = the paper's planner, guard:1 = with the clearance guard (clearance_guard.h).
void BM_RmpPlannerCycle(benchmark::State& state) {
  SensorSuite suite;
  suite.footprint = {0.93, 0.53, 0.7};
  suite.limits = {1.0, 0.5, 1.0, 1.0, 2.0};
  RmpPlannerParams params;
  params.guard.enabled = state.range(0) != 0;
  RmpPlanner planner(params, suite, std::make_unique<FixedObstacleSource>(cellsAroundTheBase()),
                     std::make_unique<CirclingPeople>());
  FollowGoal goal;
  goal.valid = true;
  const tracking::LeaderEstimate leader;
  const SensorFrame frame;
  std::vector<double> ms;
  double active = 0, conditions = 0;
  long k = 0;
  for (auto _ : state) {
    const double t = 0.02 * static_cast<double>(k);
    const Pose2 X_OR{0.3 * std::cos(0.5 * t), 0.3 * std::sin(0.5 * t), 0.5 * t + 1.6};
    goal.p_OG = {3.0 * std::cos(0.1 * t), 3.0 * std::sin(0.1 * t)};
    const VelocityCommand v{0.4, 0.1, 0.3};
    Stopwatch sw;
    const VelocityCommand cmd = planner.plan({secondsToNs(t), X_OR, v, goal, leader, frame});
    ms.push_back(1e3 * sw.elapsedCpuS());
    benchmark::DoNotOptimize(cmd);
    active += planner.lastCycle().static_cells_active;
    conditions += planner.lastCycle().guard_conditions;
    ++k;
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p95_ms"] = at(0.95);
  state.counters["max_ms"] = ms.back();
  state.counters["cells_active"] = active / static_cast<double>(k);
  state.counters["people"] = planner.lastCycle().people_boxes;
  state.counters["guard_conditions"] = conditions / static_cast<double>(k);
}
BENCHMARK(BM_RmpPlannerCycle)->ArgName("guard")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
