// libFuzzer target of the spec reader and validator: parseSpec + validateSpec with the built-in
// kinds, as `leash validate` does. The input is a spec file's text; its lines "#set PATH=VALUE" (YAML
// comments) are also given as --set arguments and a line "#seeds N|START:COUNT" as --seeds, so the
// command line's overrides are fuzzed with the document they apply to. The input is named as if it
// were in experiments/specs/, so relative paths (scene_file: scenes/door.yaml) resolve as in the
// shipped specs. InputError and ParamError are the expected outcomes of bad input; any other
// exception is a finding and aborts. One registry serves every input: the aoa kind remembers which
// (estimator, sensor) pairs it has built, which only skips work that succeeded before.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/experiments/context.h"
#include "leash/experiments/runner.h"
#include "leash/experiments/spec.h"

namespace ex = leash::experiments;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::string seeds;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#set ", 0) == 0) sets.push_back(line.substr(5));
    if (line.rfind("#seeds ", 0) == 0) seeds = line.substr(7);
  }
  try {
    const ex::Spec spec = ex::parseSpec(text, ex::sourceDir() + "/experiments/specs/fuzz_input.yaml", sets, seeds);
    static const ex::KindRegistry kinds = ex::KindRegistry::builtin();
    (void)ex::validateSpec(spec, kinds);
  } catch (const leash::InputError&) {
  } catch (const leash::ParamError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_spec: an exception other than InputError / ParamError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
