// The multi-resolution occupancy map (algorithms/mapping) beside OctoMap 1.9 (Debian liboctomap-dev) on
// the same depth stream, in the same run. Run in a Release build, one core:
//   taskset -c 0 <build>/bin/leash_bench --benchmark_filter='Map|Octomap'
// The stream: the robot's four depth cameras (simulator noise, 0.0014 z^2) along a path through the
// furnished bench room (walls, boxes, pillars, two chairs of four 2.5 cm legs) with 6 standing people,
// whose true boxes are removed from the images for both maps (OctoMap gets the same points). Each
// benchmark iteration integrates the whole stream into a fresh map; the time is the thread CPU time
// of the integration calls only (the machine is shared), and the counters are per image:
//   per_image_ms      integration time per depth image
//   memory_MB         the map's heap after the stream (OccupancyMap::memoryBytes, OcTree::memoryUsage)
//   precision         share of occupied finest cells whose centre lies within one cell edge of a true
//                     static surface (ground included; a cell on a person counts as wrong)
//   recall            share of the true static non-ground surface points the stream saw (noise-free
//                     renders of the same poses, outside the people's boxes) whose finest cell is occupied
//   legs_found        chair legs with an occupied cell above the ground cut within a cell of their axis,
//                     out of legs_seen (legs at least 10 pixels of the noise-free stream saw above the
//                     0.1 m ground cut, outside the people's boxes)
// Targets (issue 10): integration on par with wavemap 2.2 (2.9 ms at 160 x 120 / 0.1 m, 13.7 ms at
// 640 x 480 / 0.05 m on a machine like this) and far ahead of OctoMap (21 / 517 ms there).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <octomap/OcTree.h>

#include "leash/core/pose.h"
#include "leash/core/stopwatch.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/mapping/person_boxes.h"
#include "leash/sim/depth_camera.h"
#include "leash/sim/ray_caster.h"
#include "leash/sim/world.h"

#include "bench_room.h"

namespace {

using namespace leash;
using leash::mapping::Box3;
using leash::mapping::MapParams;
using leash::mapping::ObstacleCell;
using leash::mapping::OccupancyMap;

constexpr double kPi = 3.14159265358979323846;
constexpr double kPaddingM = 0.1;  // around the true person boxes

/// One image of the stream with what both maps need and the truth that scores them.
struct Frame {
  DepthImage image;              // noisy, as the camera delivers it
  DepthImage truth;              // noise-free render of the same pose
  std::vector<std::int32_t> ids;  // surface id per pixel of `truth`
  int camera = 0;
  Pose3 X_WC;
};

/// The stream of one configuration (resolution of the cameras, number of poses).
struct Stream {
  sim::World world{leash::bench::benchRoom()};
  std::vector<Box3> people;
  std::vector<CameraInfo> cameras;
  std::vector<Frame> frames;
  std::vector<int> leg_ids;

  Stream(int width, int height, int poses, double spacing_m) {
    for (const Eigen::Vector2d& p : leash::bench::addBenchPeople(world, 6, "bench/mapping/people")) {
      const sim::Body& b = world.bodies().back();
      Box3 box;
      box.min_M = Eigen::Vector3d(p.x() - b.radius_m - kPaddingM, p.y() - b.radius_m - kPaddingM, -kPaddingM);
      box.max_M = Eigen::Vector3d(p.x() + b.radius_m + kPaddingM, p.y() + b.radius_m + kPaddingM, b.height_m + kPaddingM);
      people.push_back(box);
    }
    for (const sim::Cylinder& c : world.cylinders())
      if (c.radius_m < 0.02) leg_ids.push_back(c.id);
    sim::DepthCameraRigParams rig;
    for (sim::CameraPlacement placement : {sim::CameraPlacement::kFront, sim::CameraPlacement::kLeft,
                                           sim::CameraPlacement::kRight, sim::CameraPlacement::kBack}) {
      sim::DepthCameraParams& c = rig.at(placement);
      c.intrinsics.width = width;
      c.intrinsics.height = height;
      c.intrinsics.fx = c.intrinsics.fy = 88.0 * width / 160.0;
      c.intrinsics.cx = (width - 1) / 2.0;
      c.intrinsics.cy = (height - 1) / 2.0;
    }
    sim::DepthCameraRigParams exact = rig;
    for (sim::CameraPlacement placement : {sim::CameraPlacement::kFront, sim::CameraPlacement::kLeft,
                                           sim::CameraPlacement::kRight, sim::CameraPlacement::kBack})
      exact.at(placement).depth_noise_per_m = 0.0;
    std::vector<sim::DepthCamera> noisy = sim::makeDepthCameraRig(rig, 1, "bench/mapping/depth");
    std::vector<sim::DepthCamera> clean = sim::makeDepthCameraRig(exact, 1, "bench/mapping/truth");
    for (const sim::DepthCamera& c : noisy) {
      CameraInfo info;
      info.intrinsics = c.params().intrinsics;
      info.X_RC = c.X_RC();
      info.min_range_m = c.params().min_range_m;
      info.max_range_m = c.params().max_range_m;
      cameras.push_back(info);
    }
    sim::RayCaster caster(world);
    // An ellipse between the chairs and the pillars (bench_collision's path), walked at spacing_m per pose.
    double a = 0.0;
    for (int k = 0; k < poses; ++k) {
      const Pose2 X_WR{1.6 * std::cos(a), -1.0 + 1.0 * std::sin(a), a + 0.5 * kPi};
      a += spacing_m / std::hypot(1.6 * std::sin(a), 1.0 * std::cos(a));
      for (std::size_t c = 0; c < noisy.size(); ++c) {
        Frame f;
        f.camera = static_cast<int>(c);
        f.X_WC = X_WR.toPose3() * noisy[c].X_RC();
        noisy[c].render(caster, X_WR.toPose3(), 0, f.image);
        clean[c].render(caster, X_WR.toPose3(), 0, f.truth, &f.ids);
        frames.push_back(std::move(f));
      }
    }
  }

  /// Distance from p to the nearest static surface (the ground plane, boxes, cylinders) [m].
  double surfaceDistance(const Eigen::Vector3d& p) const {
    double best = std::abs(p.z());
    for (const sim::Box& b : world.boxes()) {
      const Eigen::Vector3d d = p - b.center_W;
      const Eigen::Vector3d local(b.cos_yaw * d.x() + b.sin_yaw * d.y(), -b.sin_yaw * d.x() + b.cos_yaw * d.y(), d.z());
      const Eigen::Vector3d q = local.cwiseAbs() - b.half_size;
      best = std::min(best, q.cwiseMax(0.0).norm());  // 0 inside
    }
    for (const sim::Cylinder& c : world.cylinders()) {
      const double radial = std::max(0.0, (p.head<2>() - c.p_W).norm() - c.radius_m);
      const double axial = std::max({0.0, c.z_min_m - p.z(), p.z() - c.z_max_m});
      best = std::min(best, std::hypot(radial, axial));
    }
    return best;
  }

  /// The noise-free static non-ground surface points of the stream outside the people's boxes (what
  /// the maps were given), in W.
  std::vector<Eigen::Vector3d> truthPoints(std::vector<int>* point_ids) const {
    std::vector<Eigen::Vector3d> points;
    for (const Frame& f : frames) {
      const CameraIntrinsics& in = cameras[static_cast<std::size_t>(f.camera)].intrinsics;
      for (int v = 0; v < in.height; ++v)
        for (int u = 0; u < in.width; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(u);
          const int id = f.ids[i];
          const sim::SemanticClass cls = world.classOf(id);
          if (f.truth.depth_m[i] <= 0 || id == sim::kGroundId || cls == sim::SemanticClass::kPerson) continue;
          const Eigen::Vector3d p = f.X_WC * (in.pixelRay(u, v) * f.truth.depth_m[i]);
          if (std::any_of(people.begin(), people.end(), [&](const Box3& b) { return b.contains(p); })) continue;
          points.push_back(p);
          point_ids->push_back(id);
        }
    }
    return points;
  }
};

/// The streams are built once per configuration and shared by both maps' benchmarks.
const Stream& streamFor(int width) {
  static std::unique_ptr<Stream> small, large;
  if (width == 160) {
    if (!small) small = std::make_unique<Stream>(160, 120, 60, 0.1);
    return *small;
  }
  if (!large) large = std::make_unique<Stream>(640, 480, 10, 0.6);
  return *large;
}

/// Scores occupied finest cells (centres from `cells`) and point lookups (`occupied`) against the truth.
template <class ForEachOccupiedCell, class Occupied>
void scoreAgreement(benchmark::State& state, const Stream& s, double res, ForEachOccupiedCell&& forEachOccupiedCell,
                    Occupied&& occupied) {
  std::size_t cells = 0, correct = 0;
  std::vector<Eigen::Vector3d> obstacle_cells;
  forEachOccupiedCell([&](const Eigen::Vector3d& c) {
    ++cells;
    correct += s.surfaceDistance(c) <= res;
    if (c.z() >= 0.1) obstacle_cells.push_back(c);
  });
  std::vector<int> ids;
  const std::vector<Eigen::Vector3d> points = s.truthPoints(&ids);
  std::size_t hit = 0;
  std::vector<int> leg_points(s.leg_ids.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    hit += occupied(points[i]);
    const auto leg = std::find(s.leg_ids.begin(), s.leg_ids.end(), ids[i]);
    if (leg != s.leg_ids.end() && points[i].z() >= 0.1) ++leg_points[static_cast<std::size_t>(leg - s.leg_ids.begin())];
  }
  std::vector<int> legs_seen;  // at least 10 pixels above the ground cut
  for (std::size_t k = 0; k < s.leg_ids.size(); ++k)
    if (leg_points[k] >= 10) legs_seen.push_back(s.leg_ids[k]);
  int found = 0;
  for (const int id : legs_seen) {
    const auto it = std::find_if(s.world.cylinders().begin(), s.world.cylinders().end(),
                                 [&](const sim::Cylinder& c) { return c.id == id; });
    found += std::any_of(obstacle_cells.begin(), obstacle_cells.end(), [&](const Eigen::Vector3d& c) {
      return (c.head<2>() - it->p_W).norm() <= it->radius_m + res && c.z() <= it->z_max_m + res;
    });
  }
  state.counters["occupied_cells"] = static_cast<double>(cells);
  state.counters["precision"] = cells ? static_cast<double>(correct) / static_cast<double>(cells) : 0.0;
  state.counters["recall"] = points.empty() ? 0.0 : static_cast<double>(hit) / static_cast<double>(points.size());
  state.counters["legs_seen"] = static_cast<double>(legs_seen.size());
  state.counters["legs_found"] = found;
}

double perImageMs(double total_s, const benchmark::State& state, const Stream& s) {
  return 1e3 * total_s / static_cast<double>(state.iterations()) / static_cast<double>(s.frames.size());
}

MapParams mapParams(double res) {
  MapParams p;
  p.resolution_m = res;
  return p;
}

void integrateStream(const Stream& s, OccupancyMap& map) {
  for (const Frame& f : s.frames)
    map.integrate(f.image, s.cameras[static_cast<std::size_t>(f.camera)], f.X_WC, s.people);
}

/// Args: image width (160 or 640), resolution [mm].
void BM_MapIntegrate(benchmark::State& state) {
  const Stream& s = streamFor(static_cast<int>(state.range(0)));
  const double res = static_cast<double>(state.range(1)) * 1e-3;
  std::unique_ptr<OccupancyMap> map;
  double total_s = 0.0;
  for (auto _ : state) {
    map = std::make_unique<OccupancyMap>(mapParams(res));
    Stopwatch watch;
    integrateStream(s, *map);
    total_s += watch.elapsedCpuS();
    state.SetIterationTime(watch.elapsedCpuS());
  }
  state.counters["per_image_ms"] = perImageMs(total_s, state, s);
  state.counters["memory_MB"] = static_cast<double>(map->memoryBytes()) / 1e6;
  scoreAgreement(
      state, s, res,
      [&](const auto& fn) {
        map->forEachLeaf([&](const Eigen::Vector3i& i, double l) {
          if (l > map->params().occupied_threshold_log_odds) fn((i.cast<double>().array() + 0.5) * res);
        });
      },
      [&](const Eigen::Vector3d& p) { return map->isOccupied(p); });
}
BENCHMARK(BM_MapIntegrate)->Args({160, 100})->Args({640, 50})->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

std::unique_ptr<octomap::OcTree> newOctree(double res) {
  auto tree = std::make_unique<octomap::OcTree>(res);
  // The same clamps as the map (log-odds -2 and 4); hit 0.7 / miss 0.4 are OctoMap's defaults.
  tree->setClampingThresMin(1.0 / (1.0 + std::exp(2.0)));
  tree->setClampingThresMax(1.0 / (1.0 + std::exp(-4.0)));
  return tree;
}

/// The stream as OctoMap point clouds: every valid pixel outside the people's boxes, in W.
std::vector<octomap::Pointcloud> pointClouds(const Stream& s) {
  std::vector<octomap::Pointcloud> clouds;
  for (const Frame& f : s.frames) {
    const CameraInfo& cam = s.cameras[static_cast<std::size_t>(f.camera)];
    DepthImage image = f.image;
    leash::mapping::maskBoxes(image, cam.intrinsics, f.X_WC, s.people);
    octomap::Pointcloud cloud;
    for (int v = 0; v < image.height; ++v)
      for (int u = 0; u < image.width; ++u) {
        const float d = image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width) +
                                      static_cast<std::size_t>(u)];
        if (!(d >= cam.min_range_m && d <= cam.max_range_m)) continue;
        const Eigen::Vector3d p = f.X_WC * (cam.intrinsics.pixelRay(u, v) * d);
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
    clouds.push_back(std::move(cloud));
  }
  return clouds;
}

void BM_OctomapIntegrate(benchmark::State& state) {
  const Stream& s = streamFor(static_cast<int>(state.range(0)));
  const double res = static_cast<double>(state.range(1)) * 1e-3;
  const std::vector<octomap::Pointcloud> clouds = pointClouds(s);
  std::unique_ptr<octomap::OcTree> tree;
  double total_s = 0.0;
  for (auto _ : state) {
    tree = newOctree(res);
    Stopwatch watch;
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const Eigen::Vector3d& o = s.frames[i].X_WC.p;
      tree->insertPointCloud(clouds[i], octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                         static_cast<float>(o.z())));
    }
    total_s += watch.elapsedCpuS();
    state.SetIterationTime(watch.elapsedCpuS());
  }
  state.counters["per_image_ms"] = perImageMs(total_s, state, s);
  state.counters["memory_MB"] = static_cast<double>(tree->memoryUsage()) / 1e6;
  scoreAgreement(
      state, s, res,
      [&](const auto& fn) {
        for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
          if (!tree->isNodeOccupied(*it)) continue;
          // A pruned leaf stands for (size / res)^3 finest cells.
          const double size = it.getSize();
          const int n = static_cast<int>(std::lround(size / res));
          const octomap::point3d c = it.getCoordinate();
          for (int x = 0; x < n; ++x)
            for (int y = 0; y < n; ++y)
              for (int z = 0; z < n; ++z)
                fn(Eigen::Vector3d(c.x() - 0.5 * size + (x + 0.5) * res, c.y() - 0.5 * size + (y + 0.5) * res,
                                   c.z() - 0.5 * size + (z + 0.5) * res));
        }
      },
      [&](const Eigen::Vector3d& p) {
        const octomap::OcTreeNode* node = tree->search(p.x(), p.y(), p.z());
        return node != nullptr && tree->isNodeOccupied(node);
      });
}
BENCHMARK(BM_OctomapIntegrate)->Args({160, 100})->Args({640, 50})->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

/// Query points: the robot's positions along the small stream (base centre, 0.45 m up).
std::vector<Eigen::Vector3d> queryPoints(const Stream& s) {
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < s.frames.size(); i += 4) {
    const Frame& f = s.frames[i];
    const Pose3 X_WR = f.X_WC * s.cameras[0].X_RC.inverse();
    points.push_back(X_WR.p + Eigen::Vector3d(0, 0, 0.45));
  }
  return points;
}

const OccupancyMap& smallMap() {
  static std::unique_ptr<OccupancyMap> map;
  if (!map) {
    map = std::make_unique<OccupancyMap>(mapParams(0.1));
    integrateStream(streamFor(160), *map);
  }
  return *map;
}

void BM_MapObstacleCells(benchmark::State& state) {
  const OccupancyMap& map = smallMap();
  const std::vector<Eigen::Vector3d> points = queryPoints(streamFor(160));
  std::vector<ObstacleCell> cells;
  std::size_t k = 0, total = 0;
  for (auto _ : state) {
    map.obstacleCells(points[k++ % points.size()], cells);
    total += cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells"] = static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MapObstacleCells)->Unit(benchmark::kMicrosecond);

void BM_MapFlatObstacleCells3m(benchmark::State& state) {
  const OccupancyMap& map = smallMap();
  const std::vector<Eigen::Vector3d> points = queryPoints(streamFor(160));
  std::vector<ObstacleCell> cells;
  std::size_t k = 0, total = 0;
  for (auto _ : state) {
    map.flatObstacleCells(points[k++ % points.size()], cells);
    total += cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells"] = static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MapFlatObstacleCells3m)->Unit(benchmark::kMicrosecond);

/// OctoMap's equivalent of the flat query: every occupied leaf above the ground cut within 3 m.
void BM_OctomapOccupiedLeaves3m(benchmark::State& state) {
  static std::unique_ptr<octomap::OcTree> tree;
  const Stream& s = streamFor(160);
  if (!tree) {
    tree = newOctree(0.1);
    const std::vector<octomap::Pointcloud> clouds = pointClouds(s);
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const Eigen::Vector3d& o = s.frames[i].X_WC.p;
      tree->insertPointCloud(clouds[i], octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                         static_cast<float>(o.z())));
    }
  }
  const std::vector<Eigen::Vector3d> points = queryPoints(s);
  std::vector<ObstacleCell> cells;
  std::size_t k = 0, total = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = points[k++ % points.size()];
    cells.clear();
    const octomap::point3d lo(static_cast<float>(p.x() - 3), static_cast<float>(p.y() - 3), static_cast<float>(p.z() - 3));
    const octomap::point3d hi(static_cast<float>(p.x() + 3), static_cast<float>(p.y() + 3), static_cast<float>(p.z() + 3));
    for (auto it = tree->begin_leafs_bbx(lo, hi); it != tree->end_leafs_bbx(); ++it) {
      const octomap::point3d c = it.getCoordinate();
      const Eigen::Vector3d centre(c.x(), c.y(), c.z());
      if (tree->isNodeOccupied(*it) && centre.z() >= 0.1 && (centre - p).norm() <= 3.0)
        cells.push_back({centre, it.getSize()});
    }
    total += cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells"] = static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OctomapOccupiedLeaves3m)->Unit(benchmark::kMicrosecond);

}  // namespace
