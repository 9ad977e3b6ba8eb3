#pragma once
/// @file synth.h
/// A small, exact signal synthesizer for the AoA tests, independent of datasets/: per-path complex
/// amplitudes with the exact spherical phase k |p_e - p_src| at every element, a CW tone offset from
/// the LO, a common LO phase and per-slot common phase jitter (what the reference channel removes),
/// a switch transient in the settle samples, complex Gaussian noise at a per-sample per-channel SNR,
/// and an optional wideband (white, full-band) interferer.

#include <complex>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "leash/aoa/estimator.h"
#include "leash/core/aoa_sensor.h"
#include "leash/core/rng.h"

namespace leash::aoa::test {

/// One propagation path of the beacon: a (real or image) source position and its complex gain.
struct Path {
  Eigen::Vector3d p_A_source{1000.0, 0.0, 0.0};  ///< source (or image source) position in frame A [m]
  std::complex<double> gain{1.0, 0.0};           ///< amplitude relative to a unit direct path
};

/// A white complex Gaussian interferer occupying the whole band.
struct Interferer {
  bool enabled = false;
  Eigen::Vector3d p_A_source{1000.0, 0.0, 0.0};
  double power_db = 0.0;  ///< per-sample power relative to a unit-amplitude beacon [dB]
  /// A burst: the interferer transmits in cycle samples [on_begin, on_end) only (default: always).
  int on_begin = 0;
  int on_end = std::numeric_limits<int>::max();
};

struct SynthConfig {
  ArrayGeometry geometry = ArrayGeometry::uniformCircular(8, 0.0817);
  TdmSchedule schedule;
  double carrier_hz = 2.4e9;
  double sample_rate_hz = 1e6;
  double tone_offset_hz = 123.4e3;
  std::vector<Path> paths{Path{}};
  double snr_db = std::numeric_limits<double>::infinity();  ///< unit amplitude vs per-channel noise
  double lo_phase_rad = 0.7;
  double slot_phase_jitter_rad = 0.0;  ///< std of a common phase jump per slot (both channels)
  double settle_transient_power = 10.0;  ///< power of the garbage ch0 carries in the settle samples
  Interferer interferer;
};

/// The paper's array and schedule: 8 + 1 UCA with lambda / 2 spacing at 2.4 GHz, 8 slots of 1024.
SynthConfig paperConfig();
/// The sensor setup matching a config.
SensorSetup setupOf(const SynthConfig& c);
/// A source at `bearing_rad` in the array plane, `distance_m` away.
Eigen::Vector3d sourceAt(double bearing_rad, double distance_m = 1000.0);
/// One cycle; `cycle_index` offsets the sample clock (so consecutive cycles continue the tone).
AoaCycle synthesize(const SynthConfig& c, Rng& rng, std::int64_t cycle_index = 0);

}  // namespace leash::aoa::test
