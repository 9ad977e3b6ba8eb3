#pragma once
/// @file estimator.h
/// The AoA estimator interface, its parameters (the `estimator:` section of a spec), the registry
/// that builds an estimator from its `type:` string, and the bearing median filter.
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

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "leash/aoa/median_filter.h"
#include "leash/core/aoa_sensor.h"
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

/// Parameters of an AoA estimator (YAML section `estimator:`; the keys are the field names).
///
/// Defaults of whiten and bias_correction, from the noise-free bias of the paper method over every
/// integer bearing 0..359 deg on the paper's array (8 + 1 UCA, lambda / 2 spacing, 2.4 GHz,
/// k r = 4.105, M = 3, phase_mode_fb), max / mean abs error:
///   whiten off, bias_correction off: 1.387 / 0.882 deg (the mode-aliasing bias, period 45 deg)
///   whiten on,  bias_correction off: 1.370 / 0.873 deg
///   bias_correction on (either whiten): < 1e-4 deg (the table is exact for the nominal model)
/// Whitening here is applied after smoothing (see MusicEstimator); on this array every smoothed
/// sub-array position averages over one of the modes +-1, so the smoothed beamspace noise is already
/// nearly white and whitening changed neither the bias (above) nor the RMSE in white noise by more
/// than 1 % (0.966 vs 0.973 deg at 0 dB per-sample SNR, 0.305 vs 0.307 deg at 10 dB, 300 trials).
/// Hence whiten = false (two fewer products, one less thing to explain) and bias_correction = true
/// (removes the ~1 deg bias for ~25 ms once at construction: 720 noise-free estimates). Element-space MUSIC
/// (`smoothing: none`) has no model bias; both flags are ignored there.
struct EstimatorParams {
  std::string type = "music";
  FrontEnd front_end = FrontEnd::kTone;
  Correlation correlation = Correlation::kCyclic;
  Smoothing smoothing = Smoothing::kPhaseModeFb;
  int snapshots_per_slot = 8;
  int num_sources = 1;
  int num_modes = 3;
  bool whiten = false;
  bool bias_correction = true;
  double grid_step_deg = 1.0;
  double tone_search_min_hz = 0.0;
  double tone_search_max_hz = 450e3;
  int cyclic_lag = 1;
  bool tone_slot_reference = true;
  int tone_fft_samples = 2048;
  double min_bessel_magnitude = 0.05;
  double bias_table_step_deg = 0.5;
  double diagonal_loading = 1e-3;

  template <class V>
  void visit(V& v) {
    v.field("type", type, "estimator registry key: music (paper pipeline), plain_music, bartlett, mvdr");
    v.choice("front_end", front_end, frontEndChoices(),
             "snapshot front end: product (mean of ch0 * conj(ch1), paper eq. 1) or tone (mix down by the "
             "beacon tone estimated on the reference channel, then z_A * conj(z_B))");
    v.choice("correlation", correlation, correlationChoices(),
             "sample (Hermitian covariance, eigen-decomposition) or cyclic (lag correlation of adjacent "
             "sub-blocks whose noise terms have zero mean, SVD): dual-channel cyclic MUSIC");
    v.choice("smoothing", smoothing, smoothingChoices(),
             "none (element-space MUSIC, UCA manifold) or phase_mode_fb (beamspace transform, "
             "forward-backward averaging over 3 sub-arrays of 2 num_modes - 1 modes)");
    v.field("snapshots_per_slot", snapshots_per_slot,
            "sub-blocks each slot's usable samples are split into = snapshots per element per cycle",
            params::atLeast(1));
    v.field("num_sources", num_sources, "signal subspace dimension K (coherent paths count as one)",
            params::atLeast(1));
    v.field("num_modes", num_modes, "phase modes -M..M of the beamspace transform (phase_mode_fb only)",
            params::atLeast(1));
    v.field("whiten", whiten,
            "whiten the smoothed beamspace matrix with the smoothed (T T^H)^-1/2 (phase_mode_fb only)");
    v.field("bias_correction", bias_correction,
            "invert the noise-free mode-aliasing bias, tabulated at construction (phase_mode_fb only)");
    v.field("grid_step_deg", grid_step_deg,
            "coarse spectrum grid over 0..360 deg (rounded to divide 360); the peak is refined below 1e-5 deg",
            params::inRange(0.01, 10));
    v.field("tone_search_min_hz", tone_search_min_hz,
            "lower end of the |offset from the LO| band searched for the beacon tone (tone front end) [Hz]",
            params::atLeast(0));
    v.field("tone_search_max_hz", tone_search_max_hz,
            "upper end of the |offset| band searched for the beacon tone, clipped to Nyquist [Hz]",
            params::greaterThan(0));
    v.field("tone_slot_reference", tone_slot_reference,
            "tone front end: one reference value per slot (mean over its usable samples) instead of one per "
            "sub-block; cuts the interferer term common to both channels and the reference noise by "
            "snapshots_per_slot");
    v.field("tone_fft_samples", tone_fft_samples,
            "tone front end: reference samples (from the cycle start; rounded down to a power of two, at most "
            "the cycle) whose FFT locates the tone; 2048 gives ~0.5 kHz bins at 1 MS/s, refined far below",
            params::atLeast(16));
    v.field("cyclic_lag", cyclic_lag, "lag of the cyclic correlation in sub-blocks (cyclic only)",
            params::atLeast(1));
    v.field("min_bessel_magnitude", min_bessel_magnitude,
            "smallest |J_m(k r)|, |m| <= num_modes, accepted (1 / it = the mode's noise gain; "
            "0.05 rejects the carrier 6 % below nominal where J_1 vanishes)",
            params::inHalfOpenRange(0, 1));
    v.field("bias_table_step_deg", bias_table_step_deg, "bearing step of the bias_correction table [deg]",
            params::inRange(0.01, 5));
    v.field("diagonal_loading", diagonal_loading,
            "mvdr only: loading added to the covariance diagonal, relative to trace / N", params::atLeast(0));
  }
  /// Field bounds, then: tone_search_min_hz < tone_search_max_hz; cyclic needs
  /// snapshots_per_slot > cyclic_lag. Throws ParamError naming the field.
  void validate() const;
};

/// What an estimator knows about the sensor: where the elements are, how the port is switched,
/// and the nominal carrier (wavenumber k = 2 pi f / c).
struct SensorSetup {
  ArrayGeometry geometry;
  TdmSchedule schedule;
  double carrier_frequency_hz = 2.4e9;
};

/// One bearing estimate.
struct Estimate {
  bool valid = false;           ///< false when the cycle carries no usable signal (e.g. all zeros)
  double bearing_rad = 0.0;     ///< CCW from +x_A, in [-pi, pi)
  double peak_db = 0.0;         ///< 10 log10 of the pseudo-spectrum at the refined peak
  double tone_offset_hz = 0.0;  ///< beacon tone offset from the LO found by the tone front end (0 otherwise)
};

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
};

/// Builds an estimator; throws ParamError / std::invalid_argument on invalid params or setup.
using EstimatorFactory = std::function<std::unique_ptr<Estimator>(const EstimatorParams&, const SensorSetup&)>;

/// Estimators by `type:` name.
class EstimatorRegistry {
 public:
  /// Registers `f` under `name`; throws std::invalid_argument if the name is taken or empty.
  void add(std::string name, std::string description, EstimatorFactory f);
  /// Builds the estimator `p.type`. Unknown type: ParamError("type", "unknown estimator 'x';
  /// known: a, b, c") (names sorted). Propagates the factory's errors.
  std::unique_ptr<Estimator> make(const EstimatorParams& p, const SensorSetup& s) const;
  /// Registered names, sorted.
  std::vector<std::string> names() const;
  /// One-line description of `name`; throws std::invalid_argument if unknown.
  std::string description(const std::string& name) const;

 private:
  struct Entry {
    std::string description;
    EstimatorFactory factory;
  };
  std::map<std::string, Entry> entries_;
};

/// Registers this library's estimators: "music" (MusicEstimator, the configurable paper pipeline).
void registerEstimators(EstimatorRegistry& r);

}  // namespace leash::aoa
