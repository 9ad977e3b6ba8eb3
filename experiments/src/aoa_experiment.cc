#include "leash/experiments/aoa_experiment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "leash/aoa/estimator.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/stopwatch.h"
#include "leash/experiments/components.h"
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

/// The estimator of `p` for the sensor `setup` describes (ParamError / std::invalid_argument if its
/// params do not fit the sensor).
std::unique_ptr<aoa::Estimator> makeEstimator(const AoaExperimentParams& p, const aoa::SensorSetup& setup) {
  ComponentContext context;
  context.suite.has_aoa = true;
  context.suite.aoa.geometry = setup.geometry;
  context.suite.aoa.schedule = setup.schedule;
  context.suite.aoa.carrier_frequency_hz = setup.carrier_frequency_hz;
  return registry<aoa::Estimator>().make(p.estimator, context);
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

/// What of the scenario the noise-only Cramer-Rao bound (metrics/aoa_metrics.h: an ideal coherent
/// UCA, an in-plane source, white noise, nothing else) does not model; empty: the bound applies and
/// aoa_rmse_over_crb means something.
std::vector<std::string> outsideBoundModel(const sim::RfScenarioParams& s) {
  std::vector<std::string> out;
  if (s.beacon.height_m != s.array.height_m) out.push_back("the beacon is outside the array plane");
  if (s.ground.enabled && s.ground.reflection_magnitude > 0) out.push_back("ground reflection");
  if (!s.walls.empty()) out.push_back("walls");
  if (s.scatterers.count > 0) out.push_back("diffuse scatterers");
  if (s.interferer.enabled) out.push_back("an interferer");
  if (s.hardware.gain_error_std_db != 0 || s.hardware.phase_error_std_deg != 0 || s.hardware.position_error_std_m != 0)
    out.push_back("calibration errors");
  if (s.hardware.coupling_db > -200 || s.hardware.reference_coupling_db > -200) out.push_back("mutual coupling");
  if (s.receiver.switch_jitter_std_samples != 0) out.push_back("switch jitter");
  if (s.receiver.phase_noise_linewidth_hz != 0) out.push_back("LO phase noise");
  if (s.receiver.cfo_hz != 0 || s.receiver.cfo_std_hz != 0) out.push_back("a carrier frequency offset");
  return out;
}

/// Scores the estimates of one run (metrics::AoaScore) and writes the per-estimate CSV log.
class Scorer {
 public:
  Scorer(const AoaProtocolParams& protocol, const std::string& run_dir)
      : score_(protocol.outlier_threshold_deg) {
    if (protocol.write_estimates) {
      csv_.open(run_dir + "/aoa_estimates.csv");
      csv_ << "t_s,true_bearing_deg,estimate_deg,filtered_deg,error_deg,valid,runtime_ms,elevation_deg,candidates_deg\n";
    }
  }
  /// One estimate; `truth_rad` NaN when unknown; `filtered_rad` the median filter's output (ignored
  /// when the estimate is invalid); `truth_elevation_rad` the true elevation above the array plane (NaN
  /// when unknown). The candidates and the elevation are scored raw (no median filter).
  void add(double t_s, double truth_rad, double truth_elevation_rad, const aoa::Estimate& raw, double filtered_rad,
           double runtime_s) {
    runtimes_.push_back(runtime_s);
    score_.add(raw.valid, filtered_rad, truth_rad);
    if (raw.valid) {
      double bearings[aoa::kMaxBearingCandidates];
      for (int k = 0; k < raw.num_candidates; ++k) bearings[k] = raw.candidates[k].bearing_rad;
      candidates_.add(bearings, raw.num_candidates, truth_rad);
      elevation_.add(raw.elevation_rad, truth_elevation_rad);
    }
    const bool scored = raw.valid && std::isfinite(truth_rad);
    if (scored) squared_error_deg2_ += std::pow(rad2deg(angleDiff(filtered_rad, truth_rad)), 2);
    if (csv_.is_open()) {
      char line[256];
      std::snprintf(line, sizeof line, "%.3f,%s,%.4f,%s,%s,%d,%.4f,%s,", t_s,
                    std::isfinite(truth_rad) ? fmt(rad2deg(truth_rad)).c_str() : "",
                    rad2deg(raw.bearing_rad), raw.valid ? fmt(rad2deg(filtered_rad)).c_str() : "",
                    scored ? fmt(rad2deg(angleDiff(filtered_rad, truth_rad))).c_str() : "", raw.valid ? 1 : 0,
                    runtime_s * 1e3,
                    raw.valid && std::isfinite(raw.elevation_rad) ? fmt(rad2deg(raw.elevation_rad)).c_str() : "");
      csv_ << line;
      for (int k = 0; raw.valid && k < raw.num_candidates; ++k)
        csv_ << (k > 0 ? ";" : "") << fmt(rad2deg(raw.candidates[k].bearing_rad));
      csv_ << "\n";
    }
  }
  MetricValues metrics() const {
    MetricValues m;
    for (const auto& [k, v] : score_.toNamedValues()) m[k] = v;
    for (const auto& [k, v] : candidates_.toNamedValues()) m[k] = v;
    for (const auto& [k, v] : elevation_.toNamedValues()) m[k] = v;
    if (!runtimes_.empty())
      for (const auto& [k, v] : metrics::toNamedValues(metrics::runtimeSummary(runtimes_), "aoa")) m[k] = v;
    return m;
  }
  int scored() const { return score_.scored(); }
  double rmseDeg() const { return score_.scored() > 0 ? std::sqrt(squared_error_deg2_ / score_.scored()) : NAN; }

 private:
  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", x);
    return b;
  }
  metrics::AoaScore score_;
  metrics::AoaCandidateScore candidates_;
  metrics::AoaElevationScore elevation_;
  std::ofstream csv_;
  std::vector<double> runtimes_;
  double squared_error_deg2_ = 0;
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
        registry<aoa::Estimator>().toJson(p.estimator).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
        setupKey(setup);
    if (checked_estimators_.count(checked) == 0) {
      try {
        (void)makeEstimator(p, setup);
      } catch (const ParamError& e) {
        const ParamError full = e.prefixed("estimator." + p.estimator.type);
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
  auto estimator = makeEstimator(p, setup);
  if (p.protocol.scenario_walls_known) {
    std::vector<aoa::KnownWall> walls;
    for (const sim::RfWallParams& w : p.scenario.walls)  // robot frame -> frame A (turned by the mount's yaw)
      walls.push_back({w.distance_m, w.azimuth_deg - p.scenario.array.yaw_offset_deg});
    estimator->setKnownWalls(walls);
  }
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
    const double truth_elevation = std::atan2(p_AB.z(), p_AB.head<2>().norm());
    median.reset();
    for (long k = 0; k < frames; ++k, t += period) {
      const AoaCycle cycle = sim.simulateCycle(p_AB, t);
      Stopwatch sw;
      const aoa::Estimate e = estimator->estimate(cycle);
      const double cpu = sw.elapsedCpuS();
      estimator_cpu_s += cpu;
      const double filtered = e.valid ? median.push(e.bearing_rad) : 0.0;
      scorer.add(nsToSeconds(t), truth, truth_elevation, e, filtered, cpu);
    }
  }
  MetricValues m = scorer.metrics();
  if (estimator_cpu_s > 0) m["aoa_realtime_factor"] = nsToSeconds(t) / estimator_cpu_s;

  // The bound of this configuration (direct-path SNR at the first position; the distance is the same for
  // all). Its inputs are always reported; the bound itself only where its model holds.
  const double snr_db = sim.directPathSnrDb(sim.beaconPosition(deg2rad(bearings.front())));
  const auto bound = metrics::switchedArrayCrb(setup.geometry.ringElements(), setup.geometry.ringRadius(),
                                               setup.carrier_frequency_hz, snr_db, setup.schedule.usableSamples(),
                                               estimator->snapshotsPerSlot(), 1);
  m["aoa_snapshots"] = bound.snapshots;
  m["aoa_snapshot_snr_db"] = bound.snapshot_snr_db;
  const std::vector<std::string> unmodelled = outsideBoundModel(p.scenario);
  if (unmodelled.empty()) {
    const double crb_deg = metrics::crbDeg(bound);
    m["aoa_crb_deg"] = crb_deg;
    const double rmse = scorer.rmseDeg();
    if (std::isfinite(rmse) && crb_deg > 0) m["aoa_rmse_over_crb"] = rmse / crb_deg;
  } else {
    std::string what;
    for (const auto& u : unmodelled) what += (what.empty() ? "" : ", ") + u;
    std::printf("aoa_crb_deg and aoa_rmse_over_crb are not reported: the noise-only bound does not model %s\n",
                what.c_str());
  }

  // Noise-free bias floor over the full circle.
  if (p.protocol.bias_floor_step_deg > 0) {
    std::ofstream csv;
    if (p.protocol.write_estimates) {
      csv.open(req.run_dir + "/aoa_bias.csv");
      csv << "true_bearing_deg,error_deg\n";
    }
    std::vector<double> estimates, truths;
    for (double b = 0; b < 360.0 - 1e-9; b += p.protocol.bias_floor_step_deg) {
      const double truth = wrapToPi(deg2rad(b));
      const aoa::Estimate e = estimator->estimate(sim.simulateCycleNoiseFree(sim.beaconPosition(truth)));
      estimates.push_back(e.valid ? e.bearing_rad : NAN);
      truths.push_back(truth);
      if (csv.is_open()) csv << b << "," << (e.valid ? rad2deg(angleDiff(e.bearing_rad, truth)) : NAN) << "\n";
    }
    for (const auto& [k, v] : metrics::toNamedValues(metrics::aoaBiasFloor(estimates, truths)))
      if (std::isfinite(v)) m[k] = v;
  }
  return m;
}

MetricValues AoaKind::runRecorded(const AoaExperimentParams& p, const RunRequest& req) const {
  Stopwatch total;
  const recorded::SigmfAoaReader reader(resolveSpecPath(req.origins, "source.path", p.source.path));
  const auto& info = reader.info();
  auto estimator = makeEstimator(p, setupOf(info));
  aoa::CircularMedianFilter median(p.protocol.median_window);
  Scorer scorer(p.protocol, req.run_dir);
  const double interval = info.effectiveCycleIntervalS();
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / (p.protocol.rate_hz * interval))));
  if (stride > 1)
    req.warn("the recording holds a cycle every " + params::formatNumber(interval * 1e3) + " ms; protocol.rate_hz " +
             params::formatNumber(p.protocol.rate_hz) + " estimates every " + std::to_string(stride) +
             "th cycle and skips the rest (set protocol.rate_hz to " + params::formatNumber(1.0 / interval) +
             " to use every cycle)");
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
    const auto& truth_elevation = info.captures[ref.capture].elevation_rad;
    const double filtered = e.valid ? median.push(e.bearing_rad) : 0.0;
    scorer.add(nsToSeconds(ref.t_ns), truth ? *truth : NAN, truth_elevation ? *truth_elevation : NAN, e, filtered,
               cpu);
    ++used;
  }
  if (used > 0 && scorer.scored() == 0)
    req.warn("no estimate could be scored: no capture of the recording carries spatial:emitter_bearing (the "
             "truth); only aoa_estimates, aoa_valid_rate and the runtime are reported");
  else if (used > 0 && scorer.scored() < static_cast<int>(used))
    req.warn(std::to_string(used - static_cast<std::size_t>(scorer.scored())) + " of " + std::to_string(used) +
             " estimates were not scored (invalid, or in captures without spatial:emitter_bearing)");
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
