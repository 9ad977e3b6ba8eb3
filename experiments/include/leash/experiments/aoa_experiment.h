#pragma once
/// @file aoa_experiment.h
/// The `aoa` experiment kind: one AoA estimator on a sequence of fixed beacon positions, from the RF
/// simulator or from a SigMF recording, scored against the true bearing (paper, "Results / AoA Sensor").
///
/// A run is (case, variant, seed). With the simulator, the beacon stands at each protocol bearing for
/// `duration_s`; the sensor produces one estimate per TDM cycle at `rate_hz`; the estimates pass the
/// circular median filter (reset at each new position) and are pooled over all bearings. With a
/// recording, each capture segment is one position and `spatial:emitter_bearing` is the truth.

#include <cmath>
#include <string>

#include "leash/aoa/estimator.h"
#include "leash/core/component_choice.h"
#include "leash/core/params.h"
#include "leash/sim/rf_params.h"

namespace leash::experiments {

/// Where the IQ comes from (YAML `source:`).
struct AoaSourceParams {
  enum class Type { kSim, kRecorded };
  enum class Datatype { kCf32, kCi16 };
  Type type = Type::kSim;
  std::string path;                     ///< .sigmf-meta of a recording (type recorded)
  Datatype record_datatype = Datatype::kCi16;

  template <class V>
  void visit(V& v) {
    v.choice("type", type, {{Type::kSim, "sim"}, {Type::kRecorded, "recorded"}},
             "sim: the RF simulator with `scenario`; recorded: the SigMF recording at `path` (scenario ignored)");
    v.field("path", path,
            "path of a .sigmf-meta file (type recorded); relative paths resolve against the spec's folder, or the "
            "current folder when given with --set");
    v.choice("record_datatype", record_datatype, {{Datatype::kCf32, "cf32_le"}, {Datatype::kCi16, "ci16_le"}},
             "sample format `leash record` writes (ci16_le is a quarter of the size, as UHD's sc16)");
  }
  void validate() const;
};

/// The measurement protocol (YAML `protocol:`).
struct AoaProtocolParams {
  double bearing_start_deg = -180.0;    ///< first beacon bearing (robot frame, CCW from forward) [deg]
  double bearing_stop_deg = 180.0;      ///< bearings run up to, excluding, this [deg]
  double bearing_step_deg = 30.0;       ///< spacing of the beacon bearings [deg]
  double duration_s = 60.0;             ///< time the beacon stays at each bearing [s]
  double rate_hz = 5.0;                 ///< AoA update rate (one TDM cycle per update) [Hz]
  int median_window = 3;                ///< circular median filter length (1 disables)
  double outlier_threshold_deg = 20.0;  ///< |error| above this counts as an outlier [deg]
  double bias_floor_step_deg = 1.0;     ///< noise-free sweep step for the bias floor metrics; 0 disables [deg]
  bool write_estimates = true;          ///< write runs/.../aoa_estimates.csv and aoa_bias.csv
  bool scenario_walls_known = true;     ///< pass the scenario's walls to the estimator as its map

  template <class V>
  void visit(V& v) {
    v.field("bearing_start_deg", bearing_start_deg, "first beacon bearing, robot frame, CCW from forward [deg]",
            params::inRange(-360, 360));
    v.field("bearing_stop_deg", bearing_stop_deg, "bearings run up to, excluding, this bearing [deg]",
            params::inRange(-360, 720));
    v.field("bearing_step_deg", bearing_step_deg, "spacing of the beacon bearings [deg]",
            params::inHalfOpenRange(0, 360));
    v.field("duration_s", duration_s, "time the beacon stays at each bearing (paper: one minute) [s]",
            params::greaterThan(0));
    v.field("rate_hz", rate_hz, "AoA update rate, one TDM cycle per update (paper: 5 Hz) [Hz]",
            params::inHalfOpenRange(0, 1000));
    v.field("median_window", median_window, "circular median filter length in estimates (paper: 3; 1 disables)",
            params::inRange(1, 99));
    v.field("outlier_threshold_deg", outlier_threshold_deg, "|error| above this counts as an outlier [deg]",
            params::inHalfOpenRange(0, 180));
    v.field("bias_floor_step_deg", bias_floor_step_deg,
            "step of the noise-free sweep over the full circle for aoa_bias_floor_*; 0 disables [deg]",
            params::inRange(0, 90));
    v.field("write_estimates", write_estimates, "write per-estimate CSV logs for the report");
    v.field("scenario_walls_known", scenario_walls_known,
            "source sim: pass scenario.walls to the estimator as the known map of reflectors (used by estimators "
            "with a map, e.g. candidates; the others ignore it)");
  }
  void validate() const;
};

/// Most AoA cycles one run simulates: beacon positions x floor(duration_s x rate_hz). A run of 1e7
/// cycles takes about an hour; beyond it a spec is a typo (duration_s: 1e300), not an experiment.
inline constexpr double kMaxAoaCyclesPerRun = 1e7;
/// Most beacon positions of a protocol (bearing_step_deg down to 0.01 deg over the full circle).
inline constexpr double kMaxAoaPositions = 36000;
/// Most points of the noise-free bias-floor sweep (bias_floor_step_deg down to 0.001 deg).
inline constexpr double kMaxAoaBiasFloorPoints = 360000;

/// All sections of an `aoa` spec.
struct AoaExperimentParams {
  AoaSourceParams source;
  sim::RfScenarioParams scenario;
  ComponentChoice<aoa::Estimator> estimator{"music"};  ///< `estimator: {type: NAME, NAME: {...}}`
  AoaProtocolParams protocol;

  template <class V>
  void visit(V& v) {
    v.field("source", source, "where the IQ comes from");
    v.field("scenario", scenario, "the simulated RF scene (source type sim)");
    v.field("estimator", estimator, "the AoA estimator, chosen by name, with its own parameters");
    v.field("protocol", protocol, "beacon positions, durations, rates and scoring");
  }
  /// Field bounds, then the size of a run: at most kMaxAoaPositions positions, kMaxAoaCyclesPerRun
  /// cycles and kMaxAoaBiasFloorPoints bias-floor points (ParamError on the protocol field).
  void validate() const {
    params::checkFields(*this);
    const AoaProtocolParams& q = protocol;
    const double positions = std::ceil((q.bearing_stop_deg - 1e-9 - q.bearing_start_deg) / q.bearing_step_deg);
    if (positions > kMaxAoaPositions)
      throw ParamError("protocol.bearing_step_deg",
                       "expected at most " + params::formatNumber(kMaxAoaPositions) + " beacon positions, got " +
                           params::formatNumber(positions) + " (bearing_step_deg " +
                           params::formatNumber(q.bearing_step_deg) + ")");
    const double per_position = std::floor(q.duration_s * q.rate_hz + 1e-9);
    if (positions * per_position > kMaxAoaCyclesPerRun)
      throw ParamError("protocol.duration_s",
                       params::formatNumber(positions) + " positions x " + params::formatNumber(per_position) +
                           " cycles each (duration_s x rate_hz) is more than " +
                           params::formatNumber(kMaxAoaCyclesPerRun) + " AoA cycles, the limit for one run");
    if (q.bias_floor_step_deg > 0 && 360.0 / q.bias_floor_step_deg > kMaxAoaBiasFloorPoints)
      throw ParamError("protocol.bias_floor_step_deg",
                       "expected 0 (off) or a step of at least " + params::formatNumber(360.0 / kMaxAoaBiasFloorPoints) +
                           " deg, got " + params::formatNumber(q.bias_floor_step_deg));
  }
};

}  // namespace leash::experiments
