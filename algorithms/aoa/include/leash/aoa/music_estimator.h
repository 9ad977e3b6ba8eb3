#pragma once
/// @file music_estimator.h
/// The configurable MUSIC pipeline behind `type: music` (and `plain_music` in the baselines):
/// front end (product | tone) -> correlation (sample | cyclic) -> smoothing (none | phase_mode_fb,
/// optional whitening) -> noise subspace -> grid spectrum -> golden-section refinement -> optional
/// bias correction. With the defaults this is the paper's method: dual-channel cyclic MUSIC with
/// phase-mode forward-backward smoothing over three sub-arrays.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/aoa/bias_table.h"
#include "leash/aoa/estimator.h"
#include "leash/aoa/music.h"
#include "leash/aoa/phase_mode.h"
#include "leash/aoa/snapshots.h"
#include "leash/aoa/tone.h"
#include "leash/core/params.h"

namespace leash::aoa {

/// The front end's `front_end` and `correlation` fields, shared by every MUSIC-family Params (one
/// definition of their keys and docs).
template <class V>
void visitFrontEndChoices(V& v, FrontEnd& front_end, Correlation& correlation) {
  v.choice("front_end", front_end, frontEndChoices(),
           "snapshot front end: product (mean of ch0 * conj(ch1), paper eq. 1) or tone (mix down by the "
           "beacon tone estimated on the reference channel, then z_A * conj(z_B); rejects a wideband interferer)");
  v.choice("correlation", correlation, correlationChoices(),
           "sample (Hermitian covariance, eigen-decomposition) or cyclic (lag correlation of adjacent "
           "sub-blocks whose noise terms have zero mean, SVD): dual-channel cyclic MUSIC");
}

/// The tone front end's and the cyclic correlation's fields, shared like visitFrontEndChoices.
template <class V>
void visitToneFields(V& v, double& tone_search_min_hz, double& tone_search_max_hz, bool& tone_slot_reference,
                     int& tone_fft_samples, int& cyclic_lag) {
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
  v.field("cyclic_lag", cyclic_lag, "lag of the cyclic correlation in sub-blocks (cyclic only)", params::atLeast(1));
}

/// The burst rejection fields (snapshots.h, BurstRejection), shared like visitFrontEndChoices.
template <class V>
void visitBurstFields(V& v, bool& burst_rejection, double& burst_threshold_db, int& burst_min_clean_subblocks,
                      int& burst_max_left_out_elements) {
  v.field("burst_rejection", burst_rejection,
          "tone front end (ignored with product): leave out of the correlation the sub-blocks a wideband burst "
          "corrupts, detected on the reference channel (its power outside the tone per sub-block against the cycle's "
          "median); off: as before");
  v.field("burst_threshold_db", burst_threshold_db,
          "burst_rejection: a sub-block whose reference power outside the tone exceeds the cycle's median by more "
          "than this is corrupt [dB]",
          params::inRange(1, 60));
  v.field("burst_min_clean_subblocks", burst_min_clean_subblocks,
          "burst_rejection: an element whose slot keeps fewer clean sub-blocks than this lies inside a burst",
          params::atLeast(1));
  v.field("burst_max_left_out_elements", burst_max_left_out_elements,
          "burst_rejection, element space only: up to this many elements inside a burst are left out of the "
          "correlation whole (MUSIC on the others); more, or with phase_mode_fb smoothing: they keep all sub-blocks",
          params::atLeast(0));
}

/// With burst_rejection on and the tone front end: burst_min_clean_subblocks <= snapshots_per_slot.
/// Throws ParamError naming the field. (The product front end ignores burst_rejection: the detector
/// needs the sub-block means at the tone, which only the tone front end computes.) (burst_max_left_out_elements is checked against the array by
/// the estimator: it must leave more elements than num_sources.)
void validateBurstFields(FrontEnd front_end, bool burst_rejection, int burst_min_clean_subblocks,
                         int snapshots_per_slot);

/// The cross-field checks of those fields: tone_search_min_hz < tone_search_max_hz, and the cyclic
/// correlation needs snapshots_per_slot > cyclic_lag. Throws ParamError naming the field.
void validateFrontEndFields(Correlation correlation, int snapshots_per_slot, int cyclic_lag, double tone_search_min_hz,
                            double tone_search_max_hz);

/// Parameters of the MUSIC pipeline (`estimator: {type: music, music: {...}}`; the keys are the field names).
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
///
/// burst_rejection (off by default: the paper's method has none):
/// the tone front end leaves out of the correlation the sub-blocks a wideband burst corrupts
/// (snapshots.h, BurstRejection; covariance.h, maskedCorrelation). With phase_mode_fb no element is ever
/// left out whole (the transform mixes all elements); with smoothing none up to
/// burst_max_left_out_elements are. A cycle in which nothing is flagged gives bit for bit the estimate
/// without rejection.
struct MusicParams {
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
  int max_candidates = 3;
  double candidate_separation_deg = 20.0;
  bool burst_rejection = false;  // the paper's method has none
  double burst_threshold_db = 20.0;
  int burst_min_clean_subblocks = 2;
  int burst_max_left_out_elements = 0;

  template <class V>
  void visit(V& v) {
    visitFrontEndChoices(v, front_end, correlation);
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
    visitToneFields(v, tone_search_min_hz, tone_search_max_hz, tone_slot_reference, tone_fft_samples, cyclic_lag);
    v.field("min_bessel_magnitude", min_bessel_magnitude,
            "smallest |J_m(k r)|, |m| <= num_modes, accepted (1 / it = the mode's noise gain; "
            "0.05 rejects the carrier 6 % below nominal where J_1 vanishes)",
            params::inHalfOpenRange(0, 1));
    v.field("bias_table_step_deg", bias_table_step_deg, "bearing step of the bias_correction table [deg]",
            params::inRange(0.01, 5));
    visitCandidateFields(v, max_candidates, candidate_separation_deg);
    visitBurstFields(v, burst_rejection, burst_threshold_db, burst_min_clean_subblocks, burst_max_left_out_elements);
  }
  /// Field bounds, then: tone_search_min_hz < tone_search_max_hz; cyclic needs
  /// snapshots_per_slot > cyclic_lag; with burst_rejection and the tone front end,
  /// burst_min_clean_subblocks <= snapshots_per_slot. Throws ParamError naming the field.
  void validate() const;
};

/// MUSIC on the TDM snapshots of one cycle. All buffers are allocated in the constructor.
///
/// - phase_mode_fb: B = T R T^H (L = 2M + 1 modes), forward-backward averaging over the three
///   overlapping sub-arrays of S = L - 2 modes (the paper's "three sub-arrays"; K <= S - 1 sources),
///   MUSIC on the centred virtual ULA v_m(phi) = exp(j m phi). With `whiten`, the smoothed matrix is
///   whitened by W = Q_s^-1/2 where Q_s is the same smoothing applied to T T^H (the beamspace image of
///   white element noise), and the manifold becomes W v (whitening before smoothing would break the
///   shift invariance the smoothing relies on).
/// - none: element-space MUSIC with the UCA manifold of the actual element positions.
/// - bias_correction (phase_mode_fb only): the noise-free estimate of the model R = a(phi) a(phi)^H
///   is tabulated every bias_table_step_deg at construction and inverted (BearingBiasTable).
/// - candidates: strongestSeparatedPeaks of the grid spectrum (max_candidates, candidate_separation_deg
///   rounded to grid steps), each refined like the estimate (golden section within one grid step) and
///   bias-corrected; quality = 1 - the MUSIC cost ||E_n^H a||^2 / ||a||^2 at the refined peak,
///   relative_power = cost of the first / cost of this one. The first candidate is the estimate; the
///   others follow in decreasing refined power.
class MusicEstimator : public Estimator {
 public:
  /// Validates `params` and `setup` (ParamError naming the field, e.g. num_modes for a bad phase-mode
  /// configuration, num_sources >= the subspace dimension; std::invalid_argument for an inconsistent
  /// geometry / schedule / carrier). `name` is what name() reports.
  MusicEstimator(const MusicParams& params, const SensorSetup& setup, std::string name = "music");

  Estimate estimate(const AoaCycle& cycle) override;
  const std::vector<double>& lastSpectrumDb() const override { return spectrum_db_; }
  std::vector<double> spectrumGridRad() const override { return grid_.anglesRad(); }
  std::string name() const override { return name_; }
  int snapshotsPerSlot() const override { return params_.snapshots_per_slot; }

  /// The front end and correlation of one cycle: writes the N x N element-space correlation matrix
  /// (sample or cyclic, as configured) into `r` (resized if needed) and returns the tone offset [Hz]
  /// (0 for the product front end, NaN if no tone was found, `r` then unchanged). Averaging `r` over
  /// several cycles and calling estimateFromCorrelation() integrates longer than one cycle.
  /// Throws std::invalid_argument like estimate().
  double correlationOf(const AoaCycle& cycle, Eigen::MatrixXcd& r);
  /// The bearing from an N x N element-space correlation matrix (skips the front end; tone_offset_hz 0).
  /// Throws std::invalid_argument if `r` is not N x N.
  Estimate estimateFromCorrelation(const Eigen::MatrixXcd& r);
  /// The N x T snapshot matrix of the last estimate() call.
  const Eigen::MatrixXcd& lastSnapshots() const { return y_; }
  /// burst_rejection: the N x T mask of the last cycle (1 = used, 0 = left out); all ones otherwise.
  const Eigen::MatrixXd& lastCleanSubBlocks() const { return clean_; }
  /// burst_rejection: the sub-blocks the last cycle left out (0 otherwise).
  int lastLeftOutSubBlocks() const { return left_out_; }
  /// burst_rejection: the elements the last cycle left out whole (0 otherwise; see BurstRejection).
  int lastLeftOutElements() const { return left_out_elements_; }
  /// The params as validated.
  const MusicParams& params() const { return params_; }
  /// The bias table, or nullptr when bias correction is off or not applicable (smoothing none).
  const BearingBiasTable* biasTable() const { return bias_ ? &*bias_ : nullptr; }
  /// The phase-mode transform, or nullptr for smoothing none.
  const PhaseModeTransform* transform() const { return transform_ ? &*transform_ : nullptr; }

 private:
  // The bias table's noise-free estimates (apply_bias_correction false) skip the candidates.
  Estimate fromCorrelation(bool apply_bias_correction);
  double frontEnd(const AoaCycle& cycle);  // fills y_ and r_, returns the tone offset [Hz] (NaN: none)
  void steer(double phi, Eigen::VectorXcd& a);

  MusicParams params_;
  std::string name_;
  SnapshotLayout layout_;
  BearingGrid grid_;
  UcaManifold uca_;
  std::optional<PhaseModeTransform> transform_;
  std::optional<ToneOffsetEstimator> tone_;
  std::optional<NoiseSubspace> subspace_;
  std::optional<BearingBiasTable> bias_;
  bool fb_ = false;
  int dim_ = 0;           // dimension MUSIC works in: N or S
  Eigen::MatrixXcd y_;    // N x T snapshots
  Eigen::MatrixXcd z_ref_;  // N x T reference sub-block values (tone front end)
  Eigen::MatrixXcd r_;    // N x N correlation
  Eigen::MatrixXd ref_power_;  // N x T mean |ch1|^2 per sub-block (burst_rejection)
  Eigen::MatrixXd clean_;      // N x T burst mask (1 = used)
  std::vector<double> median_scratch_;
  int left_out_ = 0;
  int left_out_elements_ = 0;
  Eigen::MatrixXcd tr_;   // L x N: T R
  Eigen::MatrixXcd b_;    // L x L beamspace
  Eigen::MatrixXcd bs_;   // S x S smoothed
  Eigen::MatrixXcd bw_;   // S x S whitened
  Eigen::MatrixXcd tmp_;  // S x S
  Eigen::MatrixXcd w_;    // S x S whitening (identity if off)
  Eigen::MatrixXcd a_grid_;   // dim x G
  Eigen::VectorXd a_norm2_;   // G
  Eigen::MatrixXcd work_;     // (dim - K) x G
  Eigen::VectorXcd v_, a_, proj_;
  std::vector<double> spectrum_db_;
  int separation_bins_ = 1;  // candidate_separation_deg in grid steps
};

}  // namespace leash::aoa
