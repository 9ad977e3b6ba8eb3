#pragma once
/// @file azel_music.h
/// Azimuth-elevation MUSIC (`type: azel_music`): element-space MUSIC over both angles with the
/// manifold of the actual element positions, a_n(az, el) = exp(j k (p_n - p_ref) . u(az, el)),
/// u = (cos el cos az, cos el sin az, sin el). Beyond the paper: the paper's phase-mode transform and
/// the in-plane manifold of plain MUSIC both assume the beacon in the array plane, and at following
/// distance it is 5-20 deg above it (reference/aoa.md, "Elevation"). Searching the elevation too keeps
/// the direct path's peak where the manifold expects it, and the search's elevation band keeps the
/// steep ground image (about 50 deg below the plane at 1.2 m) out.
///
/// Pipeline: the front end and correlation of MusicEstimator (snapshots.h, covariance.h; by default the
/// tone front end with the cyclic correlation, which rejects a wideband interferer) -> noise subspace ->
/// joint coarse grid (azimuth_step_deg x the elevation band in elevation_step_deg) -> per azimuth the
/// largest value over elevation (the azimuth spectrum, lastSpectrumDb) -> its strongest separated peaks
/// -> each refined jointly (alternating golden-section searches in azimuth and elevation, one grid step
/// either side, three rounds with the interval halved each round) -> candidates.
///
/// Burst rejection (burst_rejection, off by default, since on aoa_paper's interferer it did not help:
/// algorithms/aoa/README.md, "Burst rejection (s21)"; snapshots.h BurstRejection): the front end leaves
/// out the sub-blocks a wideband burst corrupts, seen on the reference channel. Elements whose whole slot
/// lies inside a burst keep their sub-blocks unless burst_max_left_out_elements > 0 (default 0: leaving
/// out the two or three adjacent ring elements a 2 ms burst covers shrinks the aperture, and on
/// aoa_paper's interferer case, seeds 1-5, that was worse: algorithms/aoa/README.md, "Burst rejection
/// (s21)").
///
/// A planar ring sees +el and -el alike (the manifold depends on el through cos el only), so with the
/// default band [0, 40] deg it reports the magnitude of the elevation.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/aoa/estimator.h"
#include "leash/aoa/music.h"
#include "leash/aoa/music_estimator.h"
#include "leash/core/params.h"

namespace leash::aoa {

/// `estimator: {type: azel_music, azel_music: {...}}`.
struct AzelMusicParams {
  FrontEnd front_end = FrontEnd::kTone;
  Correlation correlation = Correlation::kCyclic;
  int snapshots_per_slot = 8;
  int num_sources = 1;
  double azimuth_step_deg = 2.0;
  double elevation_min_deg = 0.0;
  double elevation_max_deg = 40.0;
  double elevation_step_deg = 2.0;
  double tone_search_min_hz = 0.0;
  double tone_search_max_hz = 450e3;
  int cyclic_lag = 1;
  bool tone_slot_reference = true;
  int tone_fft_samples = 2048;
  int max_candidates = 3;
  double candidate_separation_deg = 20.0;
  bool burst_rejection = false;
  double burst_threshold_db = 20.0;
  int burst_min_clean_subblocks = 2;
  int burst_max_left_out_elements = 0;

  template <class V>
  void visit(V& v) {
    visitFrontEndChoices(v, front_end, correlation);
    v.field("snapshots_per_slot", snapshots_per_slot,
            "sub-blocks each slot's usable samples are split into = snapshots per element per cycle",
            params::atLeast(1));
    v.field("num_sources", num_sources, "signal subspace dimension K (coherent paths count as one)",
            params::atLeast(1));
    v.field("azimuth_step_deg", azimuth_step_deg,
            "azimuth step of the coarse joint grid over 0..360 deg (rounded to divide 360) [deg]",
            params::inRange(0.1, 10));
    v.field("elevation_min_deg", elevation_min_deg,
            "lower end of the elevation band searched, above the array plane [deg]", params::inRange(-89, 89));
    v.field("elevation_max_deg", elevation_max_deg,
            "upper end of the elevation band searched; 40 keeps the ground image of a following distance "
            "(about 50 deg off the plane) out [deg]",
            params::inRange(-89, 89));
    v.field("elevation_step_deg", elevation_step_deg,
            "elevation step of the coarse joint grid (the band is split into equal steps no larger) [deg]",
            params::inRange(0.1, 30));
    visitToneFields(v, tone_search_min_hz, tone_search_max_hz, tone_slot_reference, tone_fft_samples, cyclic_lag);
    visitCandidateFields(v, max_candidates, candidate_separation_deg);
    visitBurstFields(v, burst_rejection, burst_threshold_db, burst_min_clean_subblocks, burst_max_left_out_elements);
  }
  /// Field bounds, then: elevation_min_deg < elevation_max_deg, tone_search_min_hz <
  /// tone_search_max_hz, cyclic needs snapshots_per_slot > cyclic_lag, with burst_rejection and the tone
  /// front end burst_min_clean_subblocks <= snapshots_per_slot. Throws ParamError naming the field.
  void validate() const;
};

/// Azimuth-elevation MUSIC (see the file comment). All buffers are allocated in the constructor;
/// estimate() does not allocate.
class AzelMusicEstimator : public Estimator {
 public:
  /// Validates `params` and `setup` (ParamError naming the field, e.g. num_sources >= the ring
  /// elements; std::invalid_argument for an inconsistent geometry / schedule / carrier).
  AzelMusicEstimator(const AzelMusicParams& params, const SensorSetup& setup);

  /// Candidates carry their elevation; Estimate::elevation_rad is the first candidate's.
  Estimate estimate(const AoaCycle& cycle) override;
  /// Per azimuth of the coarse grid, the largest MUSIC pseudo-spectrum over the elevation band [dB].
  const std::vector<double>& lastSpectrumDb() const override { return spectrum_db_; }
  std::vector<double> spectrumGridRad() const override { return azimuth_.anglesRad(); }
  std::string name() const override { return "azel_music"; }
  int snapshotsPerSlot() const override { return params_.snapshots_per_slot; }

  /// The estimate from an N x N element-space correlation matrix (skips the front end).
  /// Throws std::invalid_argument if `r` is not N x N.
  Estimate estimateFromCorrelation(const Eigen::MatrixXcd& r);
  /// The largest signal fraction ||E_s^H a(az, e)||^2 / ||a||^2 over the elevation band at azimuth
  /// `az_rad` (grid, then golden section) with the last estimate's subspace; its elevation in
  /// `elevation_rad`. 0 before any estimate.
  double bestFractionAt(double az_rad, double& elevation_rad);
  /// The elevations of the coarse grid [rad], ascending.
  const std::vector<double>& elevationGridRad() const { return elevations_; }

 private:
  Estimate fromCorrelation();
  void steer(double az, double el, Eigen::VectorXcd& a) const;
  // ||E_s^H a(az, el)||^2 / ||a||^2 with the current signal subspace (1 - the MUSIC cost).
  double signalFraction(double az, double el);

  AzelMusicParams params_;
  MusicEstimator front_;  // front end and correlation only (smoothing none)
  BearingGrid azimuth_;
  std::vector<double> elevations_;
  Eigen::VectorXd kx_, ky_, kz_;
  std::optional<NoiseSubspace> subspace_;
  int n_ = 0;
  int separation_bins_ = 1;
  Eigen::MatrixXcd r_;        // N x N correlation
  Eigen::MatrixXcd a_grid_;   // N x (azimuths x elevations), column = el_index * azimuths + az_index
  Eigen::VectorXd a_norm2_;   // per grid column
  Eigen::MatrixXcd work_;     // K x grid columns
  Eigen::VectorXcd a_, proj_s_, proj_n_;
  std::vector<double> spectrum_db_;
  std::vector<int> best_elevation_;  // per azimuth: elevation index of the largest value
  bool have_subspace_ = false;
  // N / (N - elements the front end left out): rescales signal fractions to those of the kept array.
  double fraction_scale_ = 1.0;
};

}  // namespace leash::aoa
