// Micro-benchmarks of the AoA hot path: the paper's estimator, azimuth-elevation MUSIC and the baselines
// on one TDM cycle (8 slots x 1024 samples, both channels), and each building block on its own.
// Issue 12's targets: azel_music at most 0.5 ms and candidates at most 0.7 ms per cycle on one core
// (compare with AoaPaperEstimate of the same run:
// `taskset -c 0 build/bin/leash_bench --benchmark_filter='AoaPaperEstimate|AoaAzelMusic|AoaCandidates'`).
// Run in a Release build: `build/bin/leash_bench --benchmark_filter=Aoa`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <memory>

#include "leash/aoa/azel_music.h"
#include "leash/aoa/candidates.h"
#include "leash/aoa/covariance.h"
#include "leash/aoa/estimator.h"
#include "leash/aoa/median_filter.h"
#include "leash/aoa/music.h"
#include "leash/aoa/music_estimator.h"
#include "leash/aoa/phase_mode.h"
#include "leash/aoa/snapshots.h"
#include "leash/aoa/tone.h"
#include "leash/baselines/aoa/classic_estimators.h"
#include "leash/core/angles.h"
#include "leash/core/rng.h"

namespace {

using namespace leash;
using namespace leash::aoa;

// The paper's sensor: 8 + 1 UCA with lambda / 2 spacing at 2.4 GHz, the default TDM schedule.
SensorSetup paperSetup() {
  SensorSetup s;
  s.carrier_frequency_hz = 2.4e9;
  s.geometry = ArrayGeometry::uniformCircular(8, ArrayGeometry::ucaRadiusForSpacing(8, kSpeedOfLight / 2.4e9 / 2));
  return s;
}

// One cycle of a far-field CW beacon at 37 deg, 100 kHz above the LO, 5 dB per-sample SNR,
// with a random common phase per slot (what the reference channel removes).
AoaCycle syntheticCycle(const SensorSetup& s) {
  Rng rng(42, "bench_aoa");
  const double k = kTwoPi * s.carrier_frequency_hz / kSpeedOfLight;
  const double phi = deg2rad(37.0);
  const Eigen::Vector3d u(std::cos(phi), std::sin(phi), 0.0);
  const int n_total = s.schedule.cycleSamples();
  const double noise_var = std::pow(10.0, -0.5);
  AoaCycle c;
  c.sample_rate_hz = 1e6;
  c.ch0.resize(n_total);
  c.ch1.resize(n_total);
  double slot_phase = 0;
  for (int n = 0; n < n_total; ++n) {
    const int slot = n / s.schedule.slot_samples;
    if (n % s.schedule.slot_samples == 0) slot_phase = rng.uniform(-kPi, kPi);
    const int e = s.schedule.sequence[slot];
    const double tone = kTwoPi * 0.1 * n + slot_phase;
    const std::complex<double> x0 = std::polar(1.0, tone + k * s.geometry.p_AE[e].dot(u)) + rng.complexNormal(noise_var);
    const std::complex<double> x1 = std::polar(1.0, tone) + rng.complexNormal(noise_var);
    c.ch0[n] = std::complex<float>(x0);
    c.ch1[n] = std::complex<float>(x1);
  }
  return c;
}

std::unique_ptr<Estimator> makeEstimator(const std::string& type) {
  if (type == "music") return std::make_unique<MusicEstimator>(MusicParams{}, paperSetup());
  if (type == "plain_music") return baselines::aoa::makePlainMusic({}, paperSetup());
  if (type == "azel_music") return std::make_unique<AzelMusicEstimator>(AzelMusicParams{}, paperSetup());
  if (type == "candidates") return std::make_unique<CandidatesEstimator>(CandidatesParams{}, paperSetup());
  if (type == "bartlett") return baselines::aoa::makeBartlett({}, paperSetup());
  return baselines::aoa::makeMvdr({}, paperSetup());
}

void runEstimator(benchmark::State& state, const std::string& type) {
  const auto est = makeEstimator(type);
  const AoaCycle cycle = syntheticCycle(paperSetup());
  for (auto _ : state) {
    Estimate e = est->estimate(cycle);
    benchmark::DoNotOptimize(e);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_AoaPaperEstimate(benchmark::State& state) { runEstimator(state, "music"); }
void BM_AoaPlainMusicEstimate(benchmark::State& state) { runEstimator(state, "plain_music"); }
void BM_AoaAzelMusicEstimate(benchmark::State& state) { runEstimator(state, "azel_music"); }
void BM_AoaCandidatesEstimate(benchmark::State& state) { runEstimator(state, "candidates"); }
void BM_AoaBartlettEstimate(benchmark::State& state) { runEstimator(state, "bartlett"); }
void BM_AoaMvdrEstimate(benchmark::State& state) { runEstimator(state, "mvdr"); }
BENCHMARK(BM_AoaPaperEstimate);
BENCHMARK(BM_AoaPlainMusicEstimate);
BENCHMARK(BM_AoaAzelMusicEstimate);
BENCHMARK(BM_AoaCandidatesEstimate);
BENCHMARK(BM_AoaBartlettEstimate);
BENCHMARK(BM_AoaMvdrEstimate);

void BM_AoaPaperConstruct(benchmark::State& state) {  // includes the 720-entry bias table
  const SensorSetup s = paperSetup();
  for (auto _ : state) {
    MusicEstimator est(MusicParams{}, s);
    benchmark::DoNotOptimize(est.biasTable());
  }
}
BENCHMARK(BM_AoaPaperConstruct)->Unit(benchmark::kMillisecond);

void BM_AoaToneOffset(benchmark::State& state) {
  const AoaCycle cycle = syntheticCycle(paperSetup());
  ToneOffsetEstimator tone(static_cast<int>(cycle.ch1.size()), MusicParams{}.tone_fft_samples);
  for (auto _ : state) benchmark::DoNotOptimize(tone.estimateCyclesPerSample(cycle.ch1, 0.0, 0.45));
}
BENCHMARK(BM_AoaToneOffset);

void BM_AoaToneSnapshots(benchmark::State& state) {
  const SensorSetup s = paperSetup();
  const AoaCycle cycle = syntheticCycle(s);
  const SnapshotLayout layout(s.geometry, s.schedule, 8);
  Eigen::MatrixXcd y(8, 8), z(8, 8);
  for (auto _ : state) {
    toneSnapshots(cycle, layout, 0.1, true, y, z);
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_AoaToneSnapshots);

void BM_AoaProductSnapshots(benchmark::State& state) {
  const SensorSetup s = paperSetup();
  const AoaCycle cycle = syntheticCycle(s);
  const SnapshotLayout layout(s.geometry, s.schedule, 8);
  Eigen::MatrixXcd y(8, 8);
  for (auto _ : state) {
    productSnapshots(cycle, layout, y);
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_AoaProductSnapshots);

Eigen::MatrixXcd snapshots() {
  const SensorSetup s = paperSetup();
  const AoaCycle cycle = syntheticCycle(s);
  const SnapshotLayout layout(s.geometry, s.schedule, 8);
  Eigen::MatrixXcd y(8, 8), z(8, 8);
  toneSnapshots(cycle, layout, 0.1, true, y, z);
  return y;
}

void BM_AoaCyclicCorrelation(benchmark::State& state) {
  const Eigen::MatrixXcd y = snapshots();
  Eigen::MatrixXcd c(8, 8);
  for (auto _ : state) {
    cyclicCorrelation(y, 1, c);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_AoaCyclicCorrelation);

void BM_AoaSampleCovariance(benchmark::State& state) {
  const Eigen::MatrixXcd y = snapshots();
  Eigen::MatrixXcd r(8, 8);
  for (auto _ : state) {
    sampleCovariance(y, r);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_AoaSampleCovariance);

void BM_AoaPhaseModeFbSmoothing(benchmark::State& state) {  // B = T C T^H, then FB over 3 x 5 modes
  const SensorSetup s = paperSetup();
  const PhaseModeTransform t(s.geometry, s.carrier_frequency_hz, 3, 0.05);
  const Eigen::MatrixXcd y = snapshots();
  Eigen::MatrixXcd c(8, 8), tc(7, 8), b(7, 7), out(5, 5);
  cyclicCorrelation(y, 1, c);
  for (auto _ : state) {
    tc.noalias() = t.matrix() * c;
    b.noalias() = tc * t.matrix().adjoint();
    forwardBackwardSmooth(b, 5, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_AoaPhaseModeFbSmoothing);

Eigen::MatrixXcd smoothedCyclic() {
  const SensorSetup s = paperSetup();
  const PhaseModeTransform t(s.geometry, s.carrier_frequency_hz, 3, 0.05);
  const Eigen::MatrixXcd y = snapshots();
  Eigen::MatrixXcd c(8, 8), out(5, 5);
  cyclicCorrelation(y, 1, c);
  const Eigen::MatrixXcd b = t.matrix() * c * t.matrix().adjoint();
  forwardBackwardSmooth(b, 5, out);
  return out;
}

void BM_AoaNoiseSubspaceSvd5(benchmark::State& state) {
  const Eigen::MatrixXcd m = smoothedCyclic();
  NoiseSubspace ns(5, 1, false);
  for (auto _ : state) benchmark::DoNotOptimize(ns.compute(m));
}
BENCHMARK(BM_AoaNoiseSubspaceSvd5);

void BM_AoaNoiseSubspaceEig8(benchmark::State& state) {
  const Eigen::MatrixXcd y = snapshots();
  Eigen::MatrixXcd r(8, 8);
  sampleCovariance(y, r);
  NoiseSubspace ns(8, 1, true);
  for (auto _ : state) benchmark::DoNotOptimize(ns.compute(r));
}
BENCHMARK(BM_AoaNoiseSubspaceEig8);

void BM_AoaMusicGridSpectrum(benchmark::State& state) {  // 360-point spectrum of the 5-mode virtual ULA
  NoiseSubspace ns(5, 1, false);
  ns.compute(smoothedCyclic());
  const BearingGrid grid(1.0);
  Eigen::MatrixXcd a_grid(5, grid.size()), work(4, grid.size());
  Eigen::VectorXd norm2(grid.size());
  Eigen::VectorXcd v(5);
  for (int i = 0; i < grid.size(); ++i) {
    ulaSteering(grid.angle(i), v);
    a_grid.col(i) = v;
    norm2(i) = v.squaredNorm();
  }
  std::vector<double> out(grid.size());
  for (auto _ : state) {
    musicSpectrumDb(ns.basis(), a_grid, norm2, work, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_AoaMusicGridSpectrum);

void BM_AoaPeakRefine(benchmark::State& state) {  // golden section to 1e-7 rad between grid neighbours
  NoiseSubspace ns(5, 1, false);
  ns.compute(smoothedCyclic());
  Eigen::VectorXcd v(5), work(4);
  const double step = deg2rad(1.0), center = deg2rad(37.0);
  for (auto _ : state) {
    const double phi = goldenSectionMaximize(
        [&](double x) {
          ulaSteering(x, v);
          return -musicCost(ns.basis(), v, work);
        },
        center - step, center + step, 1e-7);
    benchmark::DoNotOptimize(phi);
  }
}
BENCHMARK(BM_AoaPeakRefine);

void BM_AoaMedianFilter(benchmark::State& state) {
  CircularMedianFilter f(3);
  double x = 0;
  for (auto _ : state) {
    x += 0.1;
    benchmark::DoNotOptimize(f.push(x));
  }
}
BENCHMARK(BM_AoaMedianFilter);

}  // namespace
