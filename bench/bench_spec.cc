// Benchmarks of the spec layer at scale: loading a spec with one sweep of N values and validating
// every case with the `aoa` kind, as `leash validate` does (README: 10,000 cases in a few seconds;
// the time per case must not grow with N). Run in a Release build:
//   <build>/bin/leash_bench --benchmark_filter=SpecValidate
#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

#include "leash/experiments/runner.h"
#include "leash/experiments/spec.h"

namespace {

namespace ex = leash::experiments;

/// An `aoa` spec whose one case sweeps scenario.noise.snr_db over `n` distinct values in [-100, 200).
std::string sweepSpec(int n) {
  std::string s =
      "experiment: bench_sweep\nkind: aoa\nseeds: {start: 1, count: 1}\n"
      "protocol: {bearing_step_deg: 180, duration_s: 0.2, bias_floor_step_deg: 0}\n"
      "cases:\n  s:\n    sweep:\n      path: scenario.noise.snr_db\n      values: [";
  char value[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(value, sizeof value, "%s%.6f", i ? ", " : "", -100.0 + 300.0 * i / n);
    s += value;
  }
  return s + "]\n";
}

/// Load + validate of a sweep of range(0) cases; a fresh registry each time, as a new `leash` process.
void BM_SpecValidateSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string text = sweepSpec(n);
  for (auto _ : state) {
    const ex::Spec spec = ex::parseSpec(text, "bench_sweep.yaml", {});
    const auto cases = ex::validateSpec(spec, ex::KindRegistry::builtin());
    benchmark::DoNotOptimize(cases.data());
    if (cases.size() != static_cast<std::size_t>(n)) state.SkipWithError("wrong number of cases");
  }
  state.SetItemsProcessed(state.iterations() * n);  // items_per_second: cases validated per second
}
BENCHMARK(BM_SpecValidateSweep)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
