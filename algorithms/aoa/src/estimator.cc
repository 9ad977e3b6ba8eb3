#include "leash/aoa/estimator.h"

#include <stdexcept>

#include "leash/aoa/music_estimator.h"
#include "leash/core/error.h"

namespace leash::aoa {

const params::Choices<FrontEnd>& frontEndChoices() {
  static const params::Choices<FrontEnd> c{{FrontEnd::kProduct, "product"}, {FrontEnd::kTone, "tone"}};
  return c;
}
const params::Choices<Correlation>& correlationChoices() {
  static const params::Choices<Correlation> c{{Correlation::kSample, "sample"}, {Correlation::kCyclic, "cyclic"}};
  return c;
}
const params::Choices<Smoothing>& smoothingChoices() {
  static const params::Choices<Smoothing> c{{Smoothing::kNone, "none"}, {Smoothing::kPhaseModeFb, "phase_mode_fb"}};
  return c;
}

void EstimatorParams::validate() const {
  params::checkFields(*this);
  if (!(tone_search_min_hz < tone_search_max_hz))
    throw ParamError("tone_search_max_hz", "expected a number > tone_search_min_hz = " +
                                               params::formatNumber(tone_search_min_hz) + ", got " +
                                               params::formatNumber(tone_search_max_hz));
  if (correlation == Correlation::kCyclic && snapshots_per_slot <= cyclic_lag)
    throw ParamError("snapshots_per_slot", "correlation cyclic needs snapshots_per_slot > cyclic_lag = " +
                                               std::to_string(cyclic_lag) + ", got " +
                                               std::to_string(snapshots_per_slot));
}

Estimator::~Estimator() = default;

void EstimatorRegistry::add(std::string name, std::string description, EstimatorFactory f) {
  if (name.empty()) throw std::invalid_argument("EstimatorRegistry: empty estimator name");
  if (entries_.count(name)) throw std::invalid_argument("EstimatorRegistry: estimator '" + name + "' is already registered");
  entries_.emplace(std::move(name), Entry{std::move(description), std::move(f)});
}

std::unique_ptr<Estimator> EstimatorRegistry::make(const EstimatorParams& p, const SensorSetup& s) const {
  const auto it = entries_.find(p.type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [name, entry] : entries_) known += (known.empty() ? "" : ", ") + name;
    throw ParamError("type", "unknown estimator '" + p.type + "'; known: " + known);
  }
  return it->second.factory(p, s);
}

std::vector<std::string> EstimatorRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

std::string EstimatorRegistry::description(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument("EstimatorRegistry: unknown estimator '" + name + "'");
  return it->second.description;
}

void registerEstimators(EstimatorRegistry& r) {
  r.add("music",
        "MUSIC pipeline chosen by front_end / correlation / smoothing; defaults = the paper's method "
        "(tone front end, dual-channel cyclic correlation, phase-mode forward-backward smoothing)",
        [](const EstimatorParams& p, const SensorSetup& s) -> std::unique_ptr<Estimator> {
          return std::make_unique<MusicEstimator>(p, s, "music");
        });
}

}  // namespace leash::aoa
