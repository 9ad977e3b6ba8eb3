// The paper's leader tracker (algorithms/tracking) on a full VLP-16 scan: 16 rings x 1800 firings =
// 28,800 points per revolution, of a floor, a wall 6 m ahead and three people 1.2 m apart 3 m ahead,
// the leader (the middle one) walking. Run in a Release build, one core:
//   taskset -c 0 <build>/bin/leash_bench --benchmark_filter=Tracker
//   TrackerUpdate   one 10 Hz update of a locked track: the scan placed in O, the crop, plane removal
//                   (last planes, then RANSAC), the KD-tree association, the box bound, the EKF
//                   (target: 2 ms, 1/50 of the 10 Hz budget)
//   TrackerReinit   selection from scratch: the AoA gate and the box's frustum, RANSAC and Euclidean
//                   clustering on the frustum's points, twice (two consistent hypotheses start the filter)
// The scans are built before the timed loop; the stand-in AoA estimator returns the true bearing.
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>
#include <vector>

#include "leash/tracking/fusion_tracker.h"

#include "fixtures/synthetic_people.h"

namespace {

using leash::SensorFrame;
using leash::TimeNs;
using leash::secondsToNs;

struct TrackingStream {
  leash::test::SyntheticWorld world;
  leash::SensorSuite suite;
  std::vector<SensorFrame> frames;
  std::vector<double> bearings;
};

const TrackingStream& stream() {
  static const TrackingStream s = [] {
    TrackingStream st;
    st.world.people = {leash::test::Cylinder{{3.0, -1.2}}, leash::test::Cylinder{{3.0, 0.0}},
                       leash::test::Cylinder{{3.0, 1.2}}};
    st.world.wall_x_m = 6.0;
    st.world.azimuth_step_deg = 0.2;
    st.suite = leash::test::syntheticSuite(st.world);
    for (int i = 1; i <= 100; ++i) {
      if (i > 10) st.world.people[1].p += Eigen::Vector2d(0.05, (i / 30) % 2 ? -0.03 : 0.03);
      st.frames.push_back(leash::test::syntheticFrame(st.world, st.suite, secondsToNs(0.1 * i)));
      st.bearings.push_back(std::atan2(st.world.people[1].p.y(), st.world.people[1].p.x()));
    }
    return st;
  }();
  return s;
}

void BM_TrackerUpdate(benchmark::State& state) {
  const TrackingStream& s = stream();
  auto bearing = std::make_shared<std::optional<double>>();
  std::unique_ptr<leash::tracking::FusionTracker> tracker;
  std::size_t next = s.frames.size();
  std::size_t points = 0;
  for (auto _ : state) {
    if (next == s.frames.size()) {
      state.PauseTiming();
      tracker = std::make_unique<leash::tracking::FusionTracker>(
          leash::tracking::FusionTrackerParams{}, s.suite, std::make_unique<leash::test::FixedBearingEstimator>(bearing));
      for (next = 0; next < 10; ++next) {
        *bearing = s.bearings[next];
        tracker->update(s.frames[next]);
      }
      state.ResumeTiming();
    }
    *bearing = s.bearings[next];
    benchmark::DoNotOptimize(tracker->update(s.frames[next]));
    points = s.frames[next].lidar[0].points.size();
    ++next;
  }
  state.counters["scan_points"] = static_cast<double>(points);
  state.counters["measurements"] = tracker ? tracker->stats().measurements : 0;
}
BENCHMARK(BM_TrackerUpdate)->Unit(benchmark::kMillisecond);

void BM_TrackerReinit(benchmark::State& state) {
  const TrackingStream& s = stream();
  auto bearing = std::make_shared<std::optional<double>>(s.bearings[0]);
  int locks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    leash::tracking::FusionTracker tracker(leash::tracking::FusionTrackerParams{}, s.suite,
                                           std::make_unique<leash::test::FixedBearingEstimator>(bearing));
    state.ResumeTiming();
    // Frames 0 and 3 are 0.3 s apart: the pair that starts the filter.
    tracker.update(s.frames[0]);
    benchmark::DoNotOptimize(tracker.update(s.frames[3]));
    locks += tracker.stats().locks;
  }
  state.counters["locked"] = benchmark::Counter(static_cast<double>(locks), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_TrackerReinit)->Unit(benchmark::kMillisecond);

}  // namespace
