#pragma once
/// @file fuzz_support.h
/// Shared pieces of the libFuzzer targets (tests/fuzz/fuzz_<name>.cc): a per-process scratch folder
/// for readers that take a path, and the rule of what counts as a finding. The project's own error
/// types (InputError, ParamError) are expected outcomes of hostile input; any other exception escaping
/// a reader is a finding (it would end in "internal error", exit 3): it is printed with its type and
/// the process aborts, so libFuzzer saves the input. Crashes, sanitizer reports, timeouts and memory
/// beyond -rss_limit_mb are findings through libFuzzer itself.

#include <cxxabi.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "leash/core/error.h"

namespace leash::fuzz {

/// A folder of this process for the target's files, removed at exit: under /dev/shm when it exists
/// (no disk writes per input), else the system's temporary folder.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    std::string pattern = (base / "leash_fuzz_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
      std::perror("leash fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `size` bytes to `path` (replacing it); aborts if that fails (a harness problem, not a finding
/// in the reader, but it must not pass silently).
inline void writeFile(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "leash fuzz: cannot write %s\n", path.string().c_str());
    std::abort();
  }
}
inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  writeFile(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// Runs `fn`; InputError and ParamError are expected outcomes, any other exception is a finding:
/// printed (type and message) and the process aborts.
template <class Fn>
void expectOnlyProjectErrors(Fn&& fn) {
  try {
    fn();
  } catch (const InputError&) {
  } catch (const ParamError&) {
  } catch (const std::exception& e) {
    int status = 0;
    char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
    std::fprintf(stderr, "leash fuzz: FINDING: %s escaped a reader: %s\n", status == 0 ? name : typeid(e).name(),
                 e.what());
    std::free(name);
    std::abort();
  }
}

}  // namespace leash::fuzz
