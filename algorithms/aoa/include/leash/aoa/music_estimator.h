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

namespace leash::aoa {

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
class MusicEstimator : public Estimator {
 public:
  /// Validates `params` and `setup` (ParamError naming the field, e.g. num_modes for a bad phase-mode
  /// configuration, num_sources >= the subspace dimension; std::invalid_argument for an inconsistent
  /// geometry / schedule / carrier). `name` is what name() reports.
  MusicEstimator(const EstimatorParams& params, const SensorSetup& setup, std::string name = "music");

  Estimate estimate(const AoaCycle& cycle) override;
  const std::vector<double>& lastSpectrumDb() const override { return spectrum_db_; }
  std::vector<double> spectrumGridRad() const override { return grid_.anglesRad(); }
  std::string name() const override { return name_; }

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
  /// The params as validated.
  const EstimatorParams& params() const { return params_; }
  /// The bias table, or nullptr when bias correction is off or not applicable (smoothing none).
  const BearingBiasTable* biasTable() const { return bias_ ? &*bias_ : nullptr; }
  /// The phase-mode transform, or nullptr for smoothing none.
  const PhaseModeTransform* transform() const { return transform_ ? &*transform_ : nullptr; }

 private:
  Estimate fromCorrelation(bool apply_bias_correction);
  double frontEnd(const AoaCycle& cycle);  // fills y_ and r_, returns the tone offset [Hz] (NaN: none)
  void steer(double phi, Eigen::VectorXcd& a);

  EstimatorParams params_;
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
};

}  // namespace leash::aoa
