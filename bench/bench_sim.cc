// Benchmarks of the RF simulator (datasets/sim). Run in a Release build:
//   <build>/bin/leash_bench --benchmark_filter=Rf
#include <benchmark/benchmark.h>

#include "leash/sim/rf_simulator.h"

namespace {

using leash::sim::RfScenarioParams;
using leash::sim::RfSimulator;

// Simulates one cycle per iteration for a static beacon (the gains are cached after the first).
void simulateStaticBeacon(benchmark::State& state, RfSimulator& sim) {
  const Eigen::Vector3d p_AB = sim.beaconPosition(0.5);
  leash::TimeNs t = 0;
  for (auto _ : state) {
    leash::AoaCycle c = sim.simulateCycle(p_AB, t);
    benchmark::DoNotOptimize(c.ch0.data());
    t += 8192000;  // one 8 x 1024-sample cycle at 1 MS/s
  }
  state.SetItemsProcessed(state.iterations() * 8192);
}

// One full TDM cycle (8 slots x 1024 samples x 2 channels) with the default scenario: noise, phase
// noise, CFO, jitter, switch transient, ground, 8 scatterers, hardware errors; static beacon (cached gains).
void BM_RfSimulateCycle(benchmark::State& state) {
  RfSimulator sim(RfScenarioParams{}, 1);
  simulateStaticBeacon(state, sim);
}
BENCHMARK(BM_RfSimulateCycle)->Unit(benchmark::kMicrosecond);

// The same with the wideband bursty interferer on (low-pass FIR on fresh noise every cycle).
void BM_RfSimulateCycleInterferer(benchmark::State& state) {
  RfScenarioParams p;
  p.interferer.enabled = true;
  RfSimulator sim(p, 1);
  simulateStaticBeacon(state, sim);
}
BENCHMARK(BM_RfSimulateCycleInterferer)->Unit(benchmark::kMicrosecond);

// A moving beacon: the channel gains are recomputed every cycle (a corridor with two walls:
// direct, ground, 2 walls, 2 wall-ground, 2 wall-wall, 8 scatterers per element).
void BM_RfSimulateCycleMovingBeacon(benchmark::State& state) {
  RfScenarioParams p;
  p.walls.resize(2);
  p.walls[1].azimuth_deg = -90.0;
  RfSimulator sim(p, 1);
  leash::TimeNs t = 0;
  double bearing = 0.0;
  for (auto _ : state) {
    leash::AoaCycle c = sim.simulateCycle(sim.beaconPosition(bearing), t);
    benchmark::DoNotOptimize(c.ch0.data());
    t += 8192000;
    bearing += 0.001;
  }
}
BENCHMARK(BM_RfSimulateCycleMovingBeacon)->Unit(benchmark::kMicrosecond);

// Channel gains alone for a new beacon position (same corridor).
void BM_RfChannelGains(benchmark::State& state) {
  RfScenarioParams p;
  p.walls.resize(2);
  p.walls[1].azimuth_deg = -90.0;
  RfSimulator sim(p, 1);
  double bearing = 0.0;
  for (auto _ : state) {
    auto h = sim.channelGains(sim.beaconPosition(bearing));
    benchmark::DoNotOptimize(h.data());
    bearing += 0.001;
  }
}
BENCHMARK(BM_RfChannelGains)->Unit(benchmark::kMicrosecond);

}  // namespace
