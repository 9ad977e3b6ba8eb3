// libFuzzer target: the summary.json reader behind `leash gate` and `leash merge` (bounded_read.h,
// loadGateSummary), then the gate itself on the summary against itself: once with the rules of its own
// spec (when it has a gate: section) and once with a fixed set of threshold, rank, fisher and runtime
// ratio rules, so the evaluation's arithmetic meets whatever values and seeds the reader accepts.
#include <cstddef>
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "fuzz_support.h"
#include "leash/experiments/gate.h"
#include "leash/metrics/registry.h"

namespace {

leash::experiments::GateRules fixedRules(const leash::metrics::MetricRegistry& registry) {
  const YAML::Node doc = YAML::Load(
      "rules:\n"
      "  - {metric: aoa_rmse_deg}\n"
      "  - {metric: aoa_rmse_deg, test: rank}\n"
      "  - {metric: aoa_outlier_rate, test: fisher, trials: aoa_estimates}\n"
      "  - {metric: runtime_aoa_p50_ms, ratio_to: {variant: ref}}\n");
  return leash::experiments::parseGateRules(doc, [](const std::string&) { return std::string("fuzz"); }, registry);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (leash::fuzz::scratchDir() / "summary.json").string();
  static const leash::metrics::MetricRegistry registry = leash::metrics::defaultRegistry();
  static const leash::experiments::GateRules fixed = fixedRules(registry);
  leash::fuzz::writeFile(path, data, size);
  leash::fuzz::expectOnlyProjectErrors([&] {
    const leash::experiments::GateSummary s = leash::experiments::loadGateSummary(path);
    leash::fuzz::expectOnlyProjectErrors([&] {
      if (!s.spec.is_object() || !s.spec.contains("gate")) return;
      YAML::Node gate;
      try {  // as `leash gate` reads a spec's gate: section (a YAML error there is an InputError)
        gate = YAML::Load(s.spec["gate"].dump());
      } catch (const YAML::Exception&) {
        return;
      }
      const auto own = leash::experiments::parseGateRules(gate, [](const std::string&) { return std::string("spec"); },
                                                          registry);
      leash::experiments::evaluateGate(own, s, s).toText();
    });
    const leash::experiments::GateReport report = leash::experiments::evaluateGate(fixed, s, s);
    report.toJson().dump();
    report.toMarkdown();
  });
  return 0;
}
