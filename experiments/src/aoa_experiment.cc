#include "leash/experiments/aoa_experiment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "leash/aoa/estimator.h"
#include "leash/baselines/aoa/classic_estimators.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/stopwatch.h"
#include "leash/experiments/kind.h"
#include "leash/metrics/aoa_metrics.h"
#include "leash/metrics/runtime_metrics.h"
#include "leash/recorded/sigmf.h"
#include "leash/sim/rf_simulator.h"

namespace leash::experiments {

void AoaSourceParams::validate() const {
  params::checkFields(*this);
  if (type == Type::kRecorded && path.empty())
    throw ParamError("path", "required when type is recorded (a .sigmf-meta file)");
}

void AoaProtocolParams::validate() const {
  params::checkFields(*this);
  if (!(bearing_stop_deg > bearing_start_deg))
    throw ParamError("bearing_stop_deg", "expected a number > bearing_start_deg (" +
                                             params::formatNumber(bearing_start_deg) + "), got " +
                                             params::formatNumber(bearing_stop_deg));
  if (bearing_stop_deg - bearing_start_deg > 360.0 + 1e-9)
    throw ParamError("bearing_stop_deg", "bearings span more than 360 deg (start " +
                                             params::formatNumber(bearing_start_deg) + ", stop " +
                                             params::formatNumber(bearing_stop_deg) + ")");
}

namespace {

aoa::EstimatorRegistry estimatorRegistry() {
  aoa::EstimatorRegistry r;
  aoa::registerEstimators(r);
  baselines::aoa::registerBaselineEstimators(r);
  return r;
}

std::vector<double> protocolBearingsDeg(const AoaProtocolParams& p) {
  std::vector<double> out;
  for (int i = 0;; ++i) {
    const double b = p.bearing_start_deg + i * p.bearing_step_deg;
    if (b >= p.bearing_stop_deg - 1e-9) break;
    out.push_back(b);
  }
  return out;
}

/// Collects estimates, writes the CSV log, and turns them into metrics.
class Scorer {
 public:
  Scorer(const AoaProtocolParams& protocol, const std::string& run_dir) : protocol_(protocol) {
    if (protocol.write_estimates) {
      csv_.open(run_dir + "/aoa_estimates.csv");
      csv_ << "t_s,true_bearing_deg,estimate_deg,filtered_deg,error_deg,valid,runtime_ms\n";
    }
  }
  /// One estimate; `truth_rad` NaN when unknown. Returns nothing; the median filter is the caller's.
  void add(double t_s, double truth_rad, const aoa::Estimate& raw, double filtered_rad, bool have_filtered,
           double runtime_s) {
    ++calls_;
    runtimes_.push_back(runtime_s);
    if (raw.valid) ++valid_;
    const bool scored = have_filtered && std::isfinite(truth_rad);
    if (scored) {
      filtered_.push_back(filtered_rad);
      truth_.push_back(truth_rad);
    }
    if (csv_.is_open()) {
      char line[256];
      std::snprintf(line, sizeof line, "%.3f,%s,%.4f,%s,%s,%d,%.4f\n", t_s,
                    std::isfinite(truth_rad) ? fmt(rad2deg(truth_rad)).c_str() : "",
                    rad2deg(raw.bearing_rad), have_filtered ? fmt(rad2deg(filtered_rad)).c_str() : "",
                    scored ? fmt(rad2deg(angleDiff(filtered_rad, truth_rad))).c_str() : "", raw.valid ? 1 : 0,
                    runtime_s * 1e3);
      csv_ << line;
    }
  }
  MetricValues metrics() const {
    MetricValues m;
    m["aoa_estimates"] = static_cast<double>(calls_);
    m["aoa_valid_rate"] = calls_ ? static_cast<double>(valid_) / calls_ : 0.0;
    if (!filtered_.empty()) {
      const auto summary = metrics::aoaErrorSummary(filtered_, truth_, protocol_.outlier_threshold_deg);
      for (const auto& [k, v] : metrics::toNamedValues(summary)) m[k] = v;
    }
    if (!runtimes_.empty()) {
      const auto rt = metrics::runtimeSummary(runtimes_);
      m["runtime_aoa_p50_ms"] = rt.p50_ms;
      m["runtime_aoa_p95_ms"] = rt.p95_ms;
      m["runtime_aoa_max_ms"] = rt.max_ms;
    }
    return m;
  }
  double rmseDeg() const {
    if (filtered_.empty()) return NAN;
    double s = 0;
    for (std::size_t i = 0; i < filtered_.size(); ++i) s += std::pow(rad2deg(angleDiff(filtered_[i], truth_[i])), 2);
    return std::sqrt(s / filtered_.size());
  }

 private:
  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", x);
    return b;
  }
  const AoaProtocolParams& protocol_;
  std::ofstream csv_;
  std::vector<double> filtered_, truth_, runtimes_;
  std::size_t calls_ = 0, valid_ = 0;
};

class AoaKind final : public ExperimentKind {
 public:
  std::string name() const override { return "aoa"; }
  std::string description() const override {
    return "AoA estimator on fixed beacon positions, simulated (scenario) or recorded (SigMF), scored against the "
           "true bearing";
  }
  nlohmann::json validate(const YAML::Node& body, const Origins& origins) const override {
    const AoaExperimentParams p = parse(body, origins);
    // Checks that need the sensor (e.g. the phase-mode limits depend on k r) build the estimator; a
    // recording is opened, so a missing or corrupt file is bad input (exit 2), not a failed run.
    aoa::SensorSetup setup;
    if (p.source.type == AoaSourceParams::Type::kSim) {
      setup = setupOf(sim::RfSimulator(p.scenario, 0));
    } else {
      const recorded::SigmfAoaReader reader(resolveSpecPath(origins, "source.path", p.source.path));
      setup = setupOf(reader.info());
    }
    // Building the estimator (its bias table) takes tens of ms, and a sweep has the same estimator on
    // the same sensor in most cases: each distinct pair is built once per kind object.
    const std::string checked =
        toJson(p.estimator).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + setupKey(setup);
    if (checked_estimators_.count(checked) == 0) {
      try {
        (void)estimatorRegistry().make(p.estimator, setup);
      } catch (const ParamError& e) {
        const ParamError full = e.prefixed("estimator");
        throw InputError(formatError(origins.locate(full.field()), full.field(), full.message()));
      }
      checked_estimators_.insert(checked);
    }
    return toJson(p);
  }
  MetricValues run(const RunRequest& req) const override {
    const AoaExperimentParams p = parse(req.body, req.origins);
    if (p.source.type == AoaSourceParams::Type::kSim) return runSim(p, req);
    return runRecorded(p, req);
  }
  void record(const RunRequest& req, const std::string& out_dir) const override;
  std::vector<FieldDoc> fields() const override { return describeFields<AoaExperimentParams>(""); }

 private:
  static AoaExperimentParams parse(const YAML::Node& body, const Origins& origins) {
    AoaExperimentParams p;
    readParams(body, "", origins, p);
    return p;
  }
  static aoa::SensorSetup setupOf(const recorded::AoaRecordingInfo& info) {
    aoa::SensorSetup s;
    s.geometry = info.geometry;
    s.schedule = info.schedule;
    s.carrier_frequency_hz = info.captures.front().frequency_hz;  // the reader rejects files without captures
    return s;
  }
  static aoa::SensorSetup setupOf(const sim::RfSimulator& sim) {
    aoa::SensorSetup s;
    s.geometry = sim.nominalGeometry();
    s.schedule = sim.schedule();
    s.carrier_frequency_hz = sim.carrierFrequencyHz();
    return s;
  }
  /// Everything of `s` the estimator's construction depends on, as text.
  static std::string setupKey(const aoa::SensorSetup& s) {
    nlohmann::json elements = nlohmann::json::array();
    for (const auto& e : s.geometry.p_AE) elements.push_back({e.x(), e.y(), e.z()});
    return nlohmann::json{{"p_AE", elements},
                          {"reference_element", s.geometry.reference_element},
                          {"slot_samples", s.schedule.slot_samples},
                          {"settle_samples", s.schedule.settle_samples},
                          {"sequence", s.schedule.sequence},
                          {"schedule_reference", s.schedule.reference_element},
                          {"first_slot_start", s.schedule.first_slot_start},
                          {"carrier_frequency_hz", s.carrier_frequency_hz}}
        .dump();
  }
  MetricValues runSim(const AoaExperimentParams& p, const RunRequest& req) const;
  MetricValues runRecorded(const AoaExperimentParams& p, const RunRequest& req) const;
  /// (estimator params, setupKey) pairs whose estimator validate() has built without an error.
  mutable std::set<std::string> checked_estimators_;
};

MetricValues AoaKind::runSim(const AoaExperimentParams& p, const RunRequest& req) const {
  sim::RfSimulator sim(p.scenario, static_cast<std::uint64_t>(req.seed));
  const aoa::SensorSetup setup = setupOf(sim);
  auto estimator = estimatorRegistry().make(p.estimator, setup);
  aoa::CircularMedianFilter median(p.protocol.median_window);
  Scorer scorer(p.protocol, req.run_dir);
  const auto frames = static_cast<long>(std::floor(p.protocol.duration_s * p.protocol.rate_hz + 1e-9));
  const TimeNs period = periodNs(p.protocol.rate_hz);
  const std::vector<double> bearings = protocolBearingsDeg(p.protocol);
  double estimator_cpu_s = 0;
  TimeNs t = 0;
  for (const double bearing_deg : bearings) {
    const double truth = wrapToPi(deg2rad(bearing_deg));
    const Eigen::Vector3d p_AB = sim.beaconPosition(truth);
    median.reset();
    for (long k = 0; k < frames; ++k, t += period) {
      const AoaCycle cycle = sim.simulateCycle(p_AB, t);
      Stopwatch sw;
      const aoa::Estimate e = estimator->estimate(cycle);
      const double cpu = sw.elapsedCpuS();
      estimator_cpu_s += cpu;
      const double filtered = e.valid ? median.push(e.bearing_rad) : 0.0;
      scorer.add(nsToSeconds(t), truth, e, filtered, e.valid, cpu);
    }
  }
  MetricValues m = scorer.metrics();
  if (estimator_cpu_s > 0) m["aoa_realtime_factor"] = nsToSeconds(t) / estimator_cpu_s;

  // The bound of this configuration (direct-path SNR at the first position; the distance is the same for all).
  const double snr_db = sim.directPathSnrDb(sim.beaconPosition(deg2rad(bearings.front())));
  const auto bound = metrics::switchedArrayCrb(setup.geometry.ringElements(), setup.geometry.ringRadius(),
                                               setup.carrier_frequency_hz, snr_db, setup.schedule.usableSamples(),
                                               p.estimator.snapshots_per_slot, 1);
  const double crb_deg = rad2deg(std::sqrt(bound.crb_rad2));
  m["aoa_crb_deg"] = crb_deg;
  m["aoa_snapshots"] = bound.snapshots;
  m["aoa_snapshot_snr_db"] = bound.snapshot_snr_db;
  const double rmse = scorer.rmseDeg();
  if (std::isfinite(rmse) && crb_deg > 0) m["aoa_rmse_over_crb"] = rmse / crb_deg;

  // Noise-free bias floor over the full circle.
  if (p.protocol.bias_floor_step_deg > 0) {
    std::ofstream csv;
    if (p.protocol.write_estimates) {
      csv.open(req.run_dir + "/aoa_bias.csv");
      csv << "true_bearing_deg,error_deg\n";
    }
    double sum = 0, worst = 0;
    int n = 0;
    for (double b = 0; b < 360.0 - 1e-9; b += p.protocol.bias_floor_step_deg) {
      const double truth = wrapToPi(deg2rad(b));
      const aoa::Estimate e = estimator->estimate(sim.simulateCycleNoiseFree(sim.beaconPosition(truth)));
      const double err = e.valid ? rad2deg(angleDiff(e.bearing_rad, truth)) : 180.0;
      if (csv.is_open()) csv << b << "," << err << "\n";
      sum += std::fabs(err);
      worst = std::max(worst, std::fabs(err));
      ++n;
    }
    m["aoa_bias_floor_mean_deg"] = sum / n;
    m["aoa_bias_floor_max_deg"] = worst;
  }
  return m;
}

MetricValues AoaKind::runRecorded(const AoaExperimentParams& p, const RunRequest& req) const {
  Stopwatch total;
  const recorded::SigmfAoaReader reader(resolveSpecPath(req.origins, "source.path", p.source.path));
  const auto& info = reader.info();
  auto estimator = estimatorRegistry().make(p.estimator, setupOf(info));
  aoa::CircularMedianFilter median(p.protocol.median_window);
  Scorer scorer(p.protocol, req.run_dir);
  const double interval = info.effectiveCycleIntervalS();
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / (p.protocol.rate_hz * interval))));
  AoaCycle cycle;
  int capture = -1;
  std::size_t in_capture = 0, used = 0;
  for (std::size_t k = 0; k < reader.cycles().size(); ++k) {
    const auto& ref = reader.cycles()[k];
    if (ref.capture != capture) {
      capture = ref.capture;
      in_capture = 0;
      median.reset();
    }
    if (in_capture++ % stride != 0) continue;
    reader.readCycle(k, cycle);
    Stopwatch sw;
    const aoa::Estimate e = estimator->estimate(cycle);
    const double cpu = sw.elapsedCpuS();
    const auto& truth = info.captures[ref.capture].bearing_rad;
    const double filtered = e.valid ? median.push(e.bearing_rad) : 0.0;
    scorer.add(nsToSeconds(ref.t_ns), truth ? *truth : NAN, e, filtered, e.valid, cpu);
    ++used;
  }
  MetricValues m = scorer.metrics();
  const double cpu = total.elapsedCpuS();
  if (used > 0 && cpu > 0) m["aoa_realtime_factor"] = static_cast<double>(used * stride) * interval / cpu;
  return m;
}

void AoaKind::record(const RunRequest& req, const std::string& out_dir) const {
  const AoaExperimentParams p = parse(req.body, req.origins);
  if (p.source.type != AoaSourceParams::Type::kSim)
    throw InputError("leash record: case " + req.case_name + " reads a recording; only simulated sources can be recorded");
  sim::RfSimulator sim(p.scenario, static_cast<std::uint64_t>(req.seed));
  recorded::AoaRecordingInfo header;
  header.datatype = p.source.record_datatype == AoaSourceParams::Datatype::kCi16 ? recorded::SigmfDatatype::kCi16Le
                                                                                  : recorded::SigmfDatatype::kCf32Le;
  header.sample_rate_hz = p.scenario.receiver.sample_rate_hz;
  header.schedule = sim.schedule();
  header.geometry = sim.nominalGeometry();
  {
    // Samples are in units of the noise standard deviation; leave headroom for multipath (coherent sum of
    // up to ~2x the direct path), the interferer and 5 sigma of noise so ci16 never clips.
    const double snr_lin = std::pow(10.0, sim.directPathSnrDb(sim.beaconPosition(0.0)) / 10.0);
    const double inr_lin = p.scenario.interferer.enabled ? std::pow(10.0, p.scenario.interferer.inr_db / 10.0) : 0.0;
    const double peak = 2.5 * std::sqrt(snr_lin) + 4.0 * std::sqrt(inr_lin) + 5.0;
    header.ci16_scale = 32767.0 / peak;
  }
  header.cycle_interval_s = 1.0 / p.protocol.rate_hz;
  header.description = "leash record: experiment " + req.experiment + ", case " + req.case_name + ", seed " +
                       std::to_string(req.seed) + "; one TDM cycle per " + params::formatNumber(1.0 / p.protocol.rate_hz) +
                       " s frame, a capture per beacon position";
  header.author = "leash record";
  header.hw = "simulated 8+1 switched UCA (leash RfSimulator)";
  std::filesystem::create_directories(out_dir);
  recorded::SigmfAoaWriter writer(out_dir + "/" + req.case_name, header);
  const auto frames = static_cast<long>(std::floor(p.protocol.duration_s * p.protocol.rate_hz + 1e-9));
  const TimeNs period = periodNs(p.protocol.rate_hz);
  TimeNs t = 0;
  for (const double bearing_deg : protocolBearingsDeg(p.protocol)) {
    const double truth = wrapToPi(deg2rad(bearing_deg));
    const Eigen::Vector3d p_AB = sim.beaconPosition(truth);
    const double elevation = std::atan2(p_AB.z(), p_AB.head<2>().norm());
    writer.beginCapture(sim.carrierFrequencyHz(), truth, elevation);
    for (long k = 0; k < frames; ++k, t += period) writer.writeCycle(sim.simulateCycle(p_AB, t));
  }
  writer.finish();
}

}  // namespace

std::unique_ptr<ExperimentKind> makeAoaKind() { return std::make_unique<AoaKind>(); }

}  // namespace leash::experiments
