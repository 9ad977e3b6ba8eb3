// libFuzzer target: the SigMF AoA reader. The input is a NAME.sigmf-meta beside the shipped recording's
// data file (datasets/recorded/data/aoa_demo_open_space.sigmf-data, 491,520 ci16 sample pairs); a meta
// that the reader accepts has its cycles indexed and up to 64 of them read.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "fuzz_support.h"
#include "leash/recorded/sigmf.h"

namespace {

const std::filesystem::path& metaPath() {
  static const std::filesystem::path meta = [] {
    const std::filesystem::path dir = leash::fuzz::scratchDir();
    std::filesystem::create_symlink(
        std::filesystem::path(LEASH_SOURCE_DIR) / "datasets/recorded/data/aoa_demo_open_space.sigmf-data",
        dir / "input.sigmf-data");
    return dir / "input.sigmf-meta";
  }();
  return meta;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leash::fuzz::writeFile(metaPath(), data, size);
  leash::fuzz::expectOnlyProjectErrors([] {
    const leash::recorded::SigmfAoaReader reader(metaPath().string());
    leash::AoaCycle cycle;
    for (std::size_t k = 0; k < reader.cycles().size() && k < 64; ++k) reader.readCycle(k, cycle);
  });
  return 0;
}
