// The whole simulator on the shipped scenes: one benchmark iteration = one simulated second (200
// physics steps with the people, LiDAR 10 Hz, four 160x120 depth cameras at 15 Hz with the person
// detector, AoA at 5 Hz, odometry and FCL clearance), robot driven along the scene's path.
// Counter `realtime_factor` = simulated seconds per CPU second (target >= 20 on one core for the
// indoor scene with ten people).
#include <string>

#include <benchmark/benchmark.h>

#include "leash/core/stopwatch.h"
#include "leash/experiments/scene_experiment.h"
#include "leash/sim/scene_simulator.h"

namespace {

void runScene(benchmark::State& state, const std::string& scene) {
  const std::string spec = std::string(LEASH_SOURCE_DIR) + "/experiments/specs/scenes/" + scene + ".yaml";
  leash::experiments::SceneExperimentParams p;
  try {
    p = leash::experiments::readSceneSpec(spec, "", {"scene.duration_s=1000"});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  leash::sim::SceneSimulator sim(p.scene, 1);
  leash::pipeline::PathDrive drive(p.drive);
  leash::SensorFrame frame;
  leash::GroundTruth truth;
  const std::int64_t steps_per_second = static_cast<std::int64_t>(p.scene.physics_rate_hz);
  // Warm up one second so the people and sensors reach their steady state.
  for (std::int64_t k = 0; k < steps_per_second; ++k) sim.step(drive.command(sim.robot().X_WR(), sim.now()), frame, &truth);
  double cpu_s = 0.0, sim_s = 0.0;
  for (auto _ : state) {
    leash::Stopwatch sw;
    for (std::int64_t k = 0; k < steps_per_second && !sim.done(); ++k)
      sim.step(drive.command(sim.robot().X_WR(), sim.now()), frame, &truth);
    cpu_s += sw.elapsedCpuS();
    sim_s += 1.0;
    benchmark::DoNotOptimize(truth.X_WR.x);
  }
  state.counters["realtime_factor"] = cpu_s > 0 ? sim_s / cpu_s : 0.0;
  state.counters["people"] = static_cast<double>(truth.people.size());
}

void BM_SceneSecondIndoorPassersby(benchmark::State& state) { runScene(state, "indoor_passersby"); }
void BM_SceneSecondObstacleCourse(benchmark::State& state) { runScene(state, "obstacle_course"); }
void BM_SceneSecondCrowdEthUcy(benchmark::State& state) { runScene(state, "crowd_ethucy"); }

}  // namespace

BENCHMARK(BM_SceneSecondIndoorPassersby)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_SceneSecondObstacleCourse)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_SceneSecondCrowdEthUcy)->Unit(benchmark::kMillisecond)->Iterations(10);
