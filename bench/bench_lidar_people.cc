// Benchmark of the RMP planner's LiDAR people source (algorithms/navigation/lidar_people.h): one VLP-16
// revolution (1800 columns x 16 rings, 0.6 m up) of the ground, a wall 3 m ahead and four people walking
// 0.8-1.8 m around the base, through LidarPeople::update (band projection, planar clustering, tracks,
// the check against an empty occupancy map). Ten scans are rendered up front and cycled.
// Release build, one core:
//   taskset -c 0 <build>/bin/leash_bench --benchmark_filter=LidarPeopleScan
// Counters: p50_ms / p95_ms / max_ms of the scans' thread CPU time (one scan every 0.1 s), boxes per scan.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "leash/core/stopwatch.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/navigation/lidar_people.h"

namespace leash::navigation {
namespace {

/// The range along unit direction d from o to the first of: the ground z = 0, the wall x = 3, vertical
/// cylinders of radius 0.25 m at `people` (infinity if none).
double castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::vector<Eigen::Vector2d>& people) {
  double best = std::numeric_limits<double>::infinity();
  if (d.z() < 0) best = std::min(best, -o.z() / d.z());
  if (d.x() > 0) best = std::min(best, (3.0 - o.x()) / d.x());
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12)
    for (const Eigen::Vector2d& c : people) {
      const Eigen::Vector2d oc(o.x() - c.x(), o.y() - c.y());
      const double b = oc.x() * d.x() + oc.y() * d.y(), disc = b * b - a * (oc.squaredNorm() - 0.0625);
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > 0 && o.z() + t * d.z() < 1.75) best = std::min(best, t);
    }
  return best;
}

LidarScan render(const LidarInfo& info, const std::vector<Eigen::Vector2d>& people, TimeNs t_ns) {
  LidarScan s;
  s.t_ns = t_ns;
  s.num_rings = info.model.num_rings;
  s.azimuth_steps = info.model.azimuthSteps();
  s.points.resize(static_cast<std::size_t>(s.num_rings) * static_cast<std::size_t>(s.azimuth_steps));
  for (int a = 0; a < s.azimuth_steps; ++a)
    for (int r = 0; r < s.num_rings; ++r) {
      const double az = info.model.azimuthRad(a), el = info.model.ringElevationRad(r);
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double t = castRay(info.X_RL.p, d, people);
      LidarPoint& p = s.points[static_cast<std::size_t>(a) * static_cast<std::size_t>(s.num_rings) + static_cast<std::size_t>(r)];
      p.azimuth_rad = static_cast<float>(az);
      p.ring = static_cast<std::uint16_t>(r);
      p.valid = t >= info.model.min_range_m && t <= info.model.max_range_m;
      if (p.valid) {
        p.range_m = static_cast<float>(t);
        p.x = static_cast<float>(t * d.x());
        p.y = static_cast<float>(t * d.y());
        p.z = static_cast<float>(t * d.z());
      }
    }
  return s;
}

void BM_LidarPeopleScan(benchmark::State& state) {
  LidarInfo info;
  info.X_RL.p = Eigen::Vector3d(0, 0, 0.6);
  std::vector<LidarScan> scans;
  for (int k = 0; k < 10; ++k) {
    std::vector<Eigen::Vector2d> people;
    for (int i = 0; i < 4; ++i) {
      const double phi = 0.785 + 1.571 * i + 0.05 * k, r = 0.8 + 0.25 * i;
      people.emplace_back(r * std::cos(phi), r * std::sin(phi));
    }
    scans.push_back(render(info, people, static_cast<TimeNs>(k) * 100'000'000));
  }
  LidarPeople lidar(LidarPeopleParams{});
  const mapping::OccupancyMap map;
  std::vector<PersonBox> out;
  std::vector<double> ms;
  double boxes = 0;
  long k = 0;
  for (auto _ : state) {
    LidarScan& scan = scans[static_cast<std::size_t>(k % 10)];
    scan.t_ns = static_cast<TimeNs>(k) * 100'000'000;
    out.clear();
    Stopwatch sw;
    lidar.update(scan, info, Pose2{}, Pose2{}, {}, &map, false, Eigen::Vector2d::Zero(), 1.0, out);
    ms.push_back(1e3 * sw.elapsedCpuS());
    benchmark::DoNotOptimize(out.data());
    boxes += static_cast<double>(out.size());
    ++k;
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p95_ms"] = at(0.95);
  state.counters["max_ms"] = ms.back();
  state.counters["boxes"] = boxes / static_cast<double>(k);
}
BENCHMARK(BM_LidarPeopleScan)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace leash::navigation
