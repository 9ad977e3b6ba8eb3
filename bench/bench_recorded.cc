// Benchmarks of the recorded-data readers. Run in a Release build:
//   <build>/bin/leash_bench --benchmark_filter=Sigmf
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "leash/core/aoa_sensor.h"
#include "leash/recorded/sigmf.h"

namespace {

using leash::AoaCycle;
using leash::recorded::AoaRecordingInfo;
using leash::recorded::SigmfAoaReader;
using leash::recorded::SigmfAoaWriter;
using leash::recorded::SigmfDatatype;

/// Writes a 64-cycle recording with the default schedule (8 slots x 1024 samples) and returns its base name.
std::string writeRecording(SigmfDatatype datatype) {
  const std::string name = (std::filesystem::temp_directory_path() /
                            ("leash_bench_recorded_" + std::to_string(::getpid()) + "_" +
                             leash::recorded::sigmfDatatypeName(datatype)))
                               .string();
  AoaRecordingInfo h;
  h.datatype = datatype;
  h.sample_rate_hz = 1e6;
  h.geometry = leash::ArrayGeometry::uniformCircular(8, 0.0817);
  SigmfAoaWriter w(name, h);
  w.beginCapture(2.44e9, 0.5, 0.0);
  AoaCycle c;
  c.sample_rate_hz = h.sample_rate_hz;
  c.center_frequency_hz = 2.44e9;
  const int cs = h.schedule.cycleSamples();
  c.ch0.resize(cs);
  c.ch1.resize(cs);
  for (int k = 0; k < 64; ++k) {
    for (int i = 0; i < cs; ++i) {
      c.ch0[i] = std::polar(0.7f, 0.001f * static_cast<float>(i + k));
      c.ch1[i] = std::polar(0.5f, -0.002f * static_cast<float>(i));
    }
    w.writeCycle(c);
  }
  w.finish();
  return name;
}

/// Reads one cycle (8192 sample pairs) from a memory-mapped file, cycling through the file.
void BM_SigmfReadCycle(benchmark::State& state) {
  const auto datatype = state.range(0) == 0 ? SigmfDatatype::kCf32Le : SigmfDatatype::kCi16Le;
  const std::string name = writeRecording(datatype);
  {
    const SigmfAoaReader reader(name + ".sigmf-meta");
    AoaCycle out;
    std::size_t k = 0;
    for (auto _ : state) {
      reader.readCycle(k, out);
      benchmark::DoNotOptimize(out.ch0.data());
      benchmark::DoNotOptimize(out.ch1.data());
      k = (k + 1) % reader.cycles().size();
    }
    const auto cs = static_cast<std::int64_t>(reader.info().schedule.cycleSamples());
    state.SetItemsProcessed(state.iterations() * cs);
    state.SetBytesProcessed(state.iterations() * cs * 2 *
                            static_cast<std::int64_t>(leash::recorded::sigmfSampleBytes(datatype)));
    state.SetLabel(leash::recorded::sigmfDatatypeName(datatype));
  }
  std::remove((name + ".sigmf-meta").c_str());
  std::remove((name + ".sigmf-data").c_str());
}
BENCHMARK(BM_SigmfReadCycle)->Arg(0)->Arg(1);

}  // namespace
