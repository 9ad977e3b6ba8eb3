// Benchmarks of the simulated world's sensors (datasets/sim: ray caster, LiDAR, depth cameras).
// Run in a Release build, one core:
//   <build>/bin/leash_bench --benchmark_filter='LidarScan|DepthCameras'
// Target (issue 3): one VLP-16 scan (28,800 rays) with 20 obstacles and 10 people <= 2 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "leash/core/pose.h"
#include "leash/core/rng.h"
#include "leash/sim/depth_camera.h"
#include "leash/sim/lidar.h"
#include "leash/sim/ray_caster.h"
#include "leash/sim/world.h"

namespace {

using namespace leash;
using namespace leash::sim;

// A 16 m x 12 m room: 4 walls, 6 boxes (two yawed), 2 pillars, 2 chairs of 4 legs each (2.5 cm
// legs) = 20 static obstacles; the robot near the middle.
SceneGeometryParams roomWith20Obstacles() {
  SceneGeometryParams g;
  int id = 1;
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kWall, 8.1, 0, 0.2, 12.4, 2.5, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kWall, -8.1, 0, 0.2, 12.4, 2.5, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kWall, 0, 6.1, 16.4, 0.2, 2.5, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kWall, 0, -6.1, 16.4, 0.2, 2.5, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kObstacle, 4, 3, 1.2, 0.8, 0.9, 25));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kObstacle, -5, 2, 0.6, 0.6, 1.2, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kFurniture, 3, -4, 2.0, 1.0, 0.75, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kObstacle, -3, -3.5, 0.5, 2.5, 1.0, -40));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kObstacle, 6.5, -1, 0.4, 0.4, 2.0, 0));
  g.boxes.push_back(BoxParams::standing(id++, SemanticClass::kFurniture, -6.5, -5, 1.5, 0.6, 0.8, 0));
  g.cylinders.push_back(CylinderParams::standing(id++, SemanticClass::kObstacle, 2, 1.5, 0.2, 2.5));
  g.cylinders.push_back(CylinderParams::standing(id++, SemanticClass::kObstacle, -2, 4, 0.2, 2.5));
  for (const double cx : {3.0, -3.0})
    for (const double dx : {-0.2, 0.2})
      for (const double dy : {-0.2, 0.2})
        g.cylinders.push_back(CylinderParams::standing(id++, SemanticClass::kFurniture, cx + dx, 0.5 + dy, 0.0125, 0.45));
  return g;
}

// The room plus 10 people (capsules) at fixed random spots; `step` moves them a few cm per call.
struct Scene {
  World world{roomWith20Obstacles()};
  std::vector<Eigen::Vector2d> people;
  Scene() {
    Rng rng(7, "bench/people");
    for (int i = 0; i < 10; ++i) {
      Body b;
      b.id = 100 + i;
      b.p_W = Eigen::Vector2d(rng.uniform(-7, 7), rng.uniform(-5, 5));
      if (b.p_W.norm() < 1.0) b.p_W *= 2.0 / b.p_W.norm();
      people.push_back(b.p_W);
      world.addBody(b);
    }
  }
  void step(int k) {
    for (int i = 0; i < 10; ++i)
      world.setBodyPosition(i, people[static_cast<std::size_t>(i)] + 0.05 * std::sin(0.1 * k + i) *
                                                                        Eigen::Vector2d(1, 0.5));
  }
};

const Pose3 kRobot = Pose2{0.3, -0.2, 0.4}.toPose3();

void BM_LidarScan20Obstacles10People(benchmark::State& state) {
  Scene scene;
  RayCaster caster(scene.world);
  Lidar lidar(LidarParams{}, 1);
  LidarScan scan;
  int k = 0;
  for (auto _ : state) {
    scene.step(k++);
    lidar.scan(caster, kRobot, 0, scan);
    benchmark::DoNotOptimize(scan.points.data());
  }
  int valid = 0;
  for (const LidarPoint& p : scan.points) valid += p.valid;
  state.counters["valid_returns"] = valid;
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scan.points.size()));
}
BENCHMARK(BM_LidarScan20Obstacles10People)->Unit(benchmark::kMillisecond);

void BM_DepthCameras4x160x120(benchmark::State& state) {
  Scene scene;
  RayCaster caster(scene.world);
  std::vector<DepthCamera> cameras = makeDepthCameraRig(DepthCameraRigParams{}, 1);
  std::vector<DepthImage> images(cameras.size());
  int k = 0;
  for (auto _ : state) {
    scene.step(k++);
    for (std::size_t c = 0; c < cameras.size(); ++c) cameras[c].render(caster, kRobot, 0, images[c]);
    benchmark::DoNotOptimize(images[0].depth_m.data());
  }
  state.SetItemsProcessed(state.iterations() * 4 * 160 * 120);
}
BENCHMARK(BM_DepthCameras4x160x120)->Unit(benchmark::kMillisecond);

}  // namespace
