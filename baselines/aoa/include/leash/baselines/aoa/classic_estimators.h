#pragma once
/// @file classic_estimators.h
/// Classic AoA estimators the paper's method is compared against, on the same snapshots: the
/// product front end (paper eq. 1: per sub-block mean of ch0 * conj(ch1)), the sample covariance R,
/// and the element-space UCA manifold a(phi) of leash_aoa. Each has its own Params.
///
/// - `plain_music`: the paper's baseline, element-space MUSIC (Schmidt 1986) on R. It is
///   leash::aoa::MusicEstimator with front_end = product, correlation = sample, smoothing = none.
/// - `bartlett`: delay-and-sum beamformer, P(phi) = a^H R a / (a^H a).
/// - `mvdr`: Capon's minimum-variance distortionless response, P(phi) = a^H a / (a^H (R + d I)^-1 a)
///   with d = diagonal_loading * trace(R) / N.
/// Both spectra use the unit-norm steering vector a / ||a||, so for R = P a0 a0^H the peaks are P N
/// (Bartlett) and P N + d (MVDR); peak_db = 10 log10 of the refined peak.
/// Candidates (every estimator): the strongest separated peaks of the grid spectrum, each refined;
/// plain_music's as leash::aoa::MusicEstimator's; the beamformers' quality is a^H R a / (||a||^2 tr R)
/// (R before loading), the share of the received power a plane wave from there explains, and their
/// relative_power the refined spectrum ratio to the first candidate.

#include <memory>

#include "leash/aoa/estimator.h"
#include "leash/core/params.h"

namespace leash::baselines::aoa {

/// The two fields every classic estimator has: how the snapshots are cut and the spectrum grid.
template <class V>
void visitSnapshotFields(V& v, int& snapshots_per_slot, double& grid_step_deg) {
  v.field("snapshots_per_slot", snapshots_per_slot,
          "sub-blocks each slot's usable samples are split into = snapshots per element per cycle", params::atLeast(1));
  v.field("grid_step_deg", grid_step_deg,
          "coarse spectrum grid over 0..360 deg (rounded to divide 360); the peak is refined below 1e-5 deg",
          params::inRange(0.01, 10));
}

/// `estimator: {type: plain_music, plain_music: {...}}`.
struct PlainMusicParams {
  int snapshots_per_slot = 8;   ///< sub-blocks per slot = snapshots per element per cycle
  int num_sources = 1;          ///< signal subspace dimension K
  double grid_step_deg = 1.0;   ///< coarse spectrum grid [deg], refined below 1e-5 deg
  int max_candidates = 3;                  ///< bearing candidates per estimate (aoa::visitCandidateFields)
  double candidate_separation_deg = 20.0;  ///< least azimuth between two candidates [deg]

  template <class V>
  void visit(V& v) {
    visitSnapshotFields(v, snapshots_per_slot, grid_step_deg);
    v.field("num_sources", num_sources, "signal subspace dimension K (coherent paths count as one)",
            params::atLeast(1));
    leash::aoa::visitCandidateFields(v, max_candidates, candidate_separation_deg);
  }
  void validate() const { params::checkFields(*this); }
};

/// `estimator: {type: bartlett, bartlett: {...}}`.
struct BartlettParams {
  int snapshots_per_slot = 8;  ///< sub-blocks per slot = snapshots per element per cycle
  double grid_step_deg = 1.0;  ///< coarse spectrum grid [deg]
  int max_candidates = 3;                  ///< bearing candidates per estimate (aoa::visitCandidateFields)
  double candidate_separation_deg = 20.0;  ///< least azimuth between two candidates [deg]

  template <class V>
  void visit(V& v) {
    visitSnapshotFields(v, snapshots_per_slot, grid_step_deg);
    leash::aoa::visitCandidateFields(v, max_candidates, candidate_separation_deg);
  }
  void validate() const { params::checkFields(*this); }
};

/// `estimator: {type: mvdr, mvdr: {...}}`.
struct MvdrParams {
  int snapshots_per_slot = 8;     ///< sub-blocks per slot = snapshots per element per cycle
  double grid_step_deg = 1.0;     ///< coarse spectrum grid [deg]
  double diagonal_loading = 1e-3; ///< loading added to the covariance diagonal, relative to trace / N
  int max_candidates = 3;                  ///< bearing candidates per estimate (aoa::visitCandidateFields)
  double candidate_separation_deg = 20.0;  ///< least azimuth between two candidates [deg]

  template <class V>
  void visit(V& v) {
    visitSnapshotFields(v, snapshots_per_slot, grid_step_deg);
    leash::aoa::visitCandidateFields(v, max_candidates, candidate_separation_deg);
    v.field("diagonal_loading", diagonal_loading, "loading added to the covariance diagonal, relative to trace / N",
            params::atLeast(0));
  }
  void validate() const { params::checkFields(*this); }
};

/// The paper's baseline (see the file comment). Throws ParamError / std::invalid_argument as
/// leash::aoa::MusicEstimator.
std::unique_ptr<leash::aoa::Estimator> makePlainMusic(const PlainMusicParams& params, const leash::aoa::SensorSetup& setup);
/// Bartlett's beamformer. Throws ParamError for invalid params, std::invalid_argument for a bad setup.
std::unique_ptr<leash::aoa::Estimator> makeBartlett(const BartlettParams& params, const leash::aoa::SensorSetup& setup);
/// Capon / MVDR. Throws as makeBartlett.
std::unique_ptr<leash::aoa::Estimator> makeMvdr(const MvdrParams& params, const leash::aoa::SensorSetup& setup);

}  // namespace leash::baselines::aoa
