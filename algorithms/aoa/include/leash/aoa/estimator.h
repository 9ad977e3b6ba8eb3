#pragma once
/// @file estimator.h
/// The AoA estimator interface: one TDM cycle in, one bearing out. Each implementation owns its
/// Params (music_estimator.h MusicParams; the baselines' in classic_estimators.h); the experiments
/// layer's component registry builds one from `estimator: {type: NAME, NAME: {...}}`.
///
/// The paper's method ("AoA Sensor" / "Signal Processing"): a CW beacon, an 8 + 1 UCA whose ring is
/// switched (TDM) into channel 0 while the centre antenna stays on channel 1 as phase reference,
/// the pseudo-coherent product of both channels (eq. 1), dual-channel cyclic MUSIC (IEEE 8695705)
/// extended with phase-mode spatial smoothing (Tewfik and Hong 1992; Mathews and Zoltowski,
/// UCA-RB-MUSIC) into three sub-arrays, and a three-step median filter on the bearing.
/// Here that is `type: music` with `front_end: tone`, `correlation: cyclic`,
/// `smoothing: phase_mode_fb` (the defaults); the paper's baseline, plain element-space MUSIC, is
/// `front_end: product`, `correlation: sample`, `smoothing: none` (or `type: plain_music` from
/// leash_baselines_aoa).

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "leash/aoa/median_filter.h"
#include "leash/core/aoa_sensor.h"
#include "leash/core/messages.h"
#include "leash/core/params.h"

namespace leash::aoa {

/// How the per-element snapshots are formed from the two channels.
enum class FrontEnd {
  kProduct,  ///< y = mean over the sub-block of ch0 * conj(ch1) (the paper's eq. 1)
  kTone,     ///< mix both channels down by the estimated beacon tone, average, then z_A * conj(z_B)
};
/// Which correlation matrix of the snapshots feeds MUSIC.
enum class Correlation {
  kSample,  ///< R = (1/T) sum_j y[j] y[j]^H (Hermitian, eigen-decomposition)
  kCyclic,  ///< C = mean_j y[j] y[j+lag]^H (noise has zero mean, not Hermitian, SVD)
};
/// Spatial smoothing before MUSIC.
enum class Smoothing {
  kNone,         ///< element-space MUSIC with the UCA manifold
  kPhaseModeFb,  ///< phase-mode (beamspace) transform, forward-backward averaging of 3 sub-arrays
};

/// YAML spellings of the enums.
const params::Choices<FrontEnd>& frontEndChoices();
const params::Choices<Correlation>& correlationChoices();
const params::Choices<Smoothing>& smoothingChoices();

/// What an estimator knows about the sensor: where the elements are, how the port is switched,
/// and the nominal carrier (wavenumber k = 2 pi f / c).
struct SensorSetup {
  ArrayGeometry geometry;
  TdmSchedule schedule;
  double carrier_frequency_hz = 2.4e9;
};

/// One direction a cycle's spectrum supports: a refined peak of the estimator's (azimuth) spectrum.
struct BearingCandidate {
  double bearing_rad = 0.0;       ///< CCW from +x_A, in [-pi, pi) (bias-corrected like the estimate)
  double relative_power = 1.0;    ///< linear spectrum value at this peak / at the first candidate's (1 for it)
  double quality = 0.0;           ///< in [0, 1], 1 = a plane wave from here explains the signal; per family:
                                  ///< MUSIC 1 - ||E_n^H a||^2 / ||a||^2, beamformers a^H R a / (||a||^2 tr R)
  double elevation_rad = std::numeric_limits<double>::quiet_NaN();  ///< above the array plane; NaN: not estimated
};

/// Most candidates an Estimate carries (the capacity of Estimate::candidates; estimate() stays
/// allocation-free). Each estimator's Params choose how many it fills (max_candidates <= this).
inline constexpr int kMaxBearingCandidates = 8;

/// One bearing estimate and the candidates behind it.
struct Estimate {
  bool valid = false;           ///< false when the cycle carries no usable signal (e.g. all zeros)
  double bearing_rad = 0.0;     ///< CCW from +x_A, in [-pi, pi)
  double peak_db = 0.0;         ///< 10 log10 of the pseudo-spectrum at the refined peak
  double tone_offset_hz = 0.0;  ///< beacon tone offset from the LO found by the tone front end (0 otherwise)
  /// Elevation of the estimate above the array plane [rad]; NaN for estimators that assume the plane.
  /// A planar ring cannot tell above from below: azel_music reports the magnitude, in [0, pi / 2].
  double elevation_rad = std::numeric_limits<double>::quiet_NaN();
  /// The spectrum's strongest peaks separated by the estimator's candidate_separation_deg, strongest
  /// first; candidates[0] is the estimate itself (bearing_rad, elevation_rad). Valid entries: the first
  /// num_candidates (>= 1 when valid, 0 otherwise).
  std::array<BearingCandidate, kMaxBearingCandidates> candidates{};
  int num_candidates = 0;
};

/// Orders e.candidates[1 .. num_candidates) by decreasing relative_power (stable; candidates[0], the
/// estimate, stays first). No allocation.
void sortCandidatesAfterFirst(Estimate& e);

/// A known vertical wall in frame A: the plane at `distance_m` from the array centre along the
/// horizontal normal at `azimuth_deg` (CCW from +x_A); infinite when half_length_m is 0, else the
/// segment of that plane whose centre lies `offset_m` from the foot of the normal, along the tangent
/// (normal turned +90 deg), and which extends half_length_m either side.
struct KnownWall {
  double distance_m = 1.0;
  double azimuth_deg = 90.0;
  double half_length_m = 0.0;
  double offset_m = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("distance_m", distance_m, "perpendicular distance of the wall from the array centre [m]",
            params::greaterThan(0));
    v.field("azimuth_deg", azimuth_deg,
            "direction of the wall's normal seen from the array, CCW from +x_A [deg]; 90 = wall on the left",
            params::inRange(-360, 360));
    v.field("half_length_m", half_length_m, "half the wall's length; 0 = infinite [m]", params::atLeast(0));
    v.field("offset_m", offset_m,
            "centre of a finite wall along its tangent (the normal turned +90 deg), from the foot of the normal [m]");
  }
  void validate() const { params::checkFields(*this); }
  /// Distance along the horizontal ray at `bearing_rad` (frame A, from the array centre) to this wall,
  /// or +infinity if the ray does not meet it.
  double rayDistance(double bearing_rad) const;
};

/// The candidate fields every estimator's Params has (`max_candidates`, `candidate_separation_deg`).
template <class V>
void visitCandidateFields(V& v, int& max_candidates, double& candidate_separation_deg) {
  v.field("max_candidates", max_candidates,
          "bearing candidates reported per estimate K: the spectrum's strongest peaks, strongest first (the first "
          "is the estimate)",
          params::inRange(1, kMaxBearingCandidates));
  v.field("candidate_separation_deg", candidate_separation_deg,
          "a spectrum peak closer than this (in azimuth) to a stronger candidate is not a candidate [deg]",
          params::inRange(1, 180));
}

/// An AoA estimator: one TDM cycle in, one bearing out. Implementations preallocate in their
/// constructor (which validates the params and the setup, throwing ParamError or
/// std::invalid_argument) so `estimate` does not allocate.
class Estimator {
 public:
  virtual ~Estimator();
  /// Estimates the bearing from one cycle (ch0 and ch1 each `schedule.cycleSamples()` long).
  /// Throws std::invalid_argument if the channel lengths or the sample rate are wrong.
  virtual Estimate estimate(const AoaCycle& cycle) = 0;
  /// The pseudo-spectrum [dB] of the last `estimate` call on spectrumGridRad() (empty before).
  virtual const std::vector<double>& lastSpectrumDb() const = 0;
  /// Bearings [rad, 0..2 pi) of the spectrum grid.
  virtual std::vector<double> spectrumGridRad() const = 0;
  /// The registry key this estimator was built under.
  virtual std::string name() const = 0;
  /// Sub-blocks each slot's usable samples are split into (snapshots per element per cycle), what the
  /// Cramer-Rao bound of the configuration counts (metrics/aoa_metrics.h switchedArrayCrb).
  virtual int snapshotsPerSlot() const = 0;
  /// Walls around the array (frame A) that the caller knows, replacing those of the previous call:
  /// the aoa kind passes the scenario's walls, a tracker those its LiDAR sees. Estimators that use a
  /// map of reflectors (candidates) weigh directions with it; the default ignores it.
  virtual void setKnownWalls(const std::vector<KnownWall>& walls);
  /// Where the caller believes the beacon is, as a range window from the array [m] (a tracker's range
  /// to the leader, widened), until replaced; min_m >= max_m clears it. Estimators with a map use it
  /// to judge what lies behind a wall; the default ignores it.
  virtual void setRangeHint(double min_m, double max_m);
  /// True if setKnownWalls changes this estimator's output (callers may skip finding walls otherwise).
  virtual bool usesKnownWalls() const { return false; }
};

/// What an estimator knows of the sensor `info` describes (as the pipeline sees it).
SensorSetup setupOf(const AoaSensorInfo& info);

}  // namespace leash::aoa
