#pragma once
/// @file aoa_metrics.h
/// AoA accuracy metrics: error statistics of bearing estimates against ground truth, the
/// estimator's noise-free bias floor, and the Cramer-Rao bound (CRB) of the array configuration
/// that `aoa_rmse_over_crb` compares against (reference/aoa.md, "The physical limit").
///
/// Errors are `wrap(estimate - truth)` in degrees in [-180, 180), so an estimate of 179 deg for a
/// truth of -179 deg is an error of -2 deg. Statistics are linear (not circular) over these wrapped
/// errors (the same as circular statistics while errors stay well inside +-180 deg; an outlier near
/// 180 deg counts with its wrapped sign).

#include <string>
#include <utility>
#include <vector>

namespace leash::metrics {

/// Error statistics of one run's bearing estimates. Every angle member is in degrees; a member
/// that is undefined for the input (no valid estimate; std with fewer than two) is NaN, which
/// summarizeSeeds turns into a null value.
struct AoaErrorSummary {
  int estimates = 0;                ///< aoa_estimates: estimates requested (valid or not)
  double valid_rate = 0;            ///< aoa_valid_rate: share of estimates that are finite (NaN if none requested)
  double error_mean_deg = 0;        ///< aoa_error_mean_deg: mean of the signed wrapped error
  double error_std_deg = 0;         ///< aoa_error_std_deg: sample std (n - 1) of the signed error
  double abs_error_mean_deg = 0;    ///< aoa_abs_error_mean_deg: mean |error|
  double abs_error_median_deg = 0;  ///< aoa_abs_error_median_deg: median |error| (seed_stats.h percentile)
  double abs_error_p95_deg = 0;     ///< aoa_abs_error_p95_deg: 95th percentile of |error| (linear interpolation)
  double rmse_deg = 0;              ///< aoa_rmse_deg: sqrt(mean(error^2))
  double outlier_rate = 0;          ///< aoa_outlier_rate: share of valid estimates with |error| > threshold
  double outlier_threshold_deg = 20;  ///< the threshold used (not a metric)
};

/// Error statistics of `estimate_rad` against `truth_rad` (bearings in radians, same frame, pairwise).
/// A non-finite estimate (NaN: the estimator returned no bearing) counts as invalid: it lowers
/// `valid_rate` and is excluded from every error statistic, including the outlier rate.
/// Throws std::invalid_argument with
/// "aoaErrorSummary: 3 estimates but 4 truth values" on a size mismatch,
/// "aoaErrorSummary: truth_rad[I] is not finite" for a non-finite truth, and
/// "aoaErrorSummary: outlier_threshold_deg must be in (0, 180], got X".
AoaErrorSummary aoaErrorSummary(const std::vector<double>& estimate_rad, const std::vector<double>& truth_rad,
                                double outlier_threshold_deg = 20.0);

/// The AoA error metrics by registry name, in registry order: aoa_error_mean_deg, aoa_error_std_deg,
/// aoa_abs_error_mean_deg, aoa_abs_error_median_deg, aoa_abs_error_p95_deg, aoa_rmse_deg,
/// aoa_outlier_rate, aoa_valid_rate, aoa_estimates. Undefined values are NaN.
std::vector<std::pair<std::string, double>> toNamedValues(const AoaErrorSummary& summary);

/// The bearing estimates of one run as the experiment kinds score them, one estimator call at a time.
/// Every call counts towards aoa_estimates and aoa_valid_rate (share of calls that returned a
/// bearing), whether or not its truth is known; the error statistics (aoaErrorSummary) are over the
/// valid calls whose truth is known, on the bearing the caller scores (after its median filter).
class AoaScore {
 public:
  /// Throws as aoaErrorSummary for a bad `outlier_threshold_deg`.
  explicit AoaScore(double outlier_threshold_deg = 20.0);
  /// One estimator call: `valid` if it returned a bearing, `scored_rad` the bearing to score (ignored
  /// when not valid), `truth_rad` the true bearing in the same frame (NaN: unknown, not scored).
  void add(bool valid, double scored_rad, double truth_rad);
  /// Estimator calls so far.
  int calls() const { return calls_; }
  /// Calls that were valid and had a known truth.
  int scored() const { return static_cast<int>(scored_rad_.size()); }
  /// The error statistics of the scored calls (aoaErrorSummary), with `estimates` and `valid_rate`
  /// over all calls.
  AoaErrorSummary summary() const;
  /// toNamedValues(summary()) without the undefined values: aoa_estimates always, aoa_valid_rate once
  /// a call was made, the error statistics once one call was scored.
  std::vector<std::pair<std::string, double>> toNamedValues() const;

 private:
  double outlier_threshold_deg_;
  int calls_ = 0, valid_ = 0;
  std::vector<double> scored_rad_, truth_rad_;
};

/// How often one of an estimator's bearing candidates (its spectrum's strongest separated peaks, the
/// estimate first) is near the truth: aoa_candidate_hit_rate, the share of scored calls with the truth
/// within `hit_threshold_deg` (10 deg) of any candidate. Candidates are the raw ones of each call (no
/// median filter); a call without a truth is not scored; a valid call without candidates is a miss.
class AoaCandidateScore {
 public:
  /// Throws std::invalid_argument "AoaCandidateScore: hit_threshold_deg must be in (0, 180], got X".
  explicit AoaCandidateScore(double hit_threshold_deg = 10.0);
  /// One valid estimator call: `count` candidate bearings at `candidates_rad` (count >= 0), `truth_rad`
  /// the true bearing in the same frame (NaN: unknown, not scored). Non-finite candidates never hit.
  void add(const double* candidates_rad, int count, double truth_rad);
  /// Calls scored so far.
  int scored() const { return scored_; }
  /// Share of scored calls with a hit; NaN before the first.
  double hitRate() const;
  /// aoa_candidate_hit_rate once a call was scored, else nothing.
  std::vector<std::pair<std::string, double>> toNamedValues() const;
  /// The names toNamedValues emits: aoa_candidate_hit_rate.
  static std::vector<std::string> names();

 private:
  double threshold_rad_;
  int scored_ = 0, hits_ = 0;
};

/// Elevation error of the estimators that estimate one, where the truth has one. A planar ring sees a
/// source at +e and -e alike, so magnitudes are compared: error = |estimate| - |truth| [deg].
/// aoa_elevation_abs_error_mean_deg and aoa_elevation_abs_error_p95_deg (linear interpolation, as
/// seed_stats.h `percentile`) are over the calls where both are finite.
class AoaElevationScore {
 public:
  /// One valid estimator call: `estimate_rad` NaN when the estimator reports no elevation,
  /// `truth_rad` NaN when unknown; scored only when both are finite.
  void add(double estimate_rad, double truth_rad);
  /// Calls scored so far.
  int scored() const { return static_cast<int>(abs_error_deg_.size()); }
  /// The two metrics above once a call was scored, else nothing.
  std::vector<std::pair<std::string, double>> toNamedValues() const;
  /// The names toNamedValues emits, in its order.
  static std::vector<std::string> names();

 private:
  std::vector<double> abs_error_deg_;
};

/// The noise-free bias floor of an estimator: |error| statistics of noise-free estimates over the
/// full circle of true bearings (e.g. at `fullCircleBearingsRad`). For phase-mode smoothing with
/// M = 3 on the paper's array, about 0.9 deg mean and 1.4 deg max (reference/aoa.md).
struct AoaBiasFloor {
  double mean_deg = 0;  ///< aoa_bias_floor_mean_deg: mean |error| over the valid estimates
  double max_deg = 0;   ///< aoa_bias_floor_max_deg: max |error| over the valid estimates
};

/// The bias floor from noise-free estimates and their truths (radians); invalid (NaN) estimates are
/// excluded; both members NaN if none is valid. Throws as aoaErrorSummary on size or truth errors.
AoaBiasFloor aoaBiasFloor(const std::vector<double>& estimate_rad, const std::vector<double>& truth_rad);
/// `count` bearings 2 pi k / count, k = 0..count-1 [rad]. Throws std::invalid_argument
/// "fullCircleBearingsRad: count must be >= 1, got C".
std::vector<double> fullCircleBearingsRad(int count);
/// aoa_bias_floor_mean_deg, aoa_bias_floor_max_deg.
std::vector<std::pair<std::string, double>> toNamedValues(const AoaBiasFloor& floor);

// ---------------------------------------------------------------------------------------------
// Cramer-Rao bound
//
// Model: one far-field narrowband source in the plane of an ideal uniform circular array of N >= 3
// elements (no mutual coupling, no gain/phase errors, no multipath), T independent snapshots
// x(t) = a(phi) s(t) + n(t), a_n = exp(j k r cos(phi - gamma_n)), gamma_n = 2 pi n / N, noise
// spatially and temporally white circular complex Gaussian of variance sigma^2 per element,
// SNR = |s|^2 / sigma^2 per element per snapshot. With d = da/dphi, ||d||^2 = (k r)^2 sum_n
// sin^2(phi - gamma_n) = N (k r)^2 / 2 and a^H d = 0 (both exact for N >= 3, any phi), so
// - deterministic (conditional) CRB, s(t) unknown deterministic (Stoica and Nehorai 1989):
//   CRB_det = sigma^2 / (2 T |s|^2 d^H P_a^perp d) = 1 / (T N (k r)^2 SNR)   [rad^2]
// - stochastic (unconditional) CRB, s(t) circular Gaussian of power |s|^2:
//   CRB_sto = (1 + 1 / (N SNR)) / (T N (k r)^2 SNR)                      [rad^2]
// Neither depends on the azimuth. For the paper's array N (k r)^2 = 8 * 4.105^2 = 134.8. A source
// at elevation el above the plane scales k r by cos(el). Both bound the variance of unbiased
// estimators only: a biased estimator (phase-mode smoothing's aliasing bias) can have an RMSE below
// them at high SNR in principle, and an RMSE far above them in multipath, which the model excludes.
//
// Note: reference/aoa.md's "sqrt(CRB)" column (T = 100, N = 8: 0.049, 0.157, 0.52, 1.04, 2.3 deg at
// +20, +10, 0, -5, -10 dB) is the stochastic bound; the deterministic bound is 0.049, 0.156, 0.49,
// 0.88, 1.56 deg. The two agree when N SNR >> 1.
// ---------------------------------------------------------------------------------------------

/// CRB_det above [rad^2], `kr` = 2 pi r / lambda, `snapshot_snr_lin` linear (not dB).
/// Throws std::invalid_argument "crbDeterministicRad2: ring_elements must be >= 3, got N" (likewise
/// "kr must be > 0", "snapshots must be > 0", "snapshot_snr_lin must be > 0", each with the value).
double crbDeterministicRad2(int ring_elements, double kr, double snapshots, double snapshot_snr_lin);
/// CRB_sto above [rad^2]; arguments and errors as crbDeterministicRad2 (prefix "crbStochasticRad2").
double crbStochasticRad2(int ring_elements, double kr, double snapshots, double snapshot_snr_lin);

/// Effective SNR of one pseudo-coherent snapshot of the switched array (paper eq. 1):
/// y = (1/B) sum_{b=1..B} (a_b + n_A,b) conj(c_b + n_B,b), where a_b, c_b are the ring element's and the
/// reference's signal samples with |a_b|^2 = |c_b|^2 = s sigma^2, the same tone on both channels (so
/// a_b conj(c_b) is constant over the block), and n_A, n_B independent white circular noise of
/// variance sigma^2. The signal term a conj(c) has power s^2 sigma^4. The noise terms
/// a conj(n_B), n_A conj(c) and n_A conj(n_B) are zero-mean and mutually uncorrelated, with powers
/// s sigma^4, s sigma^4 and sigma^4, so the per-sample noise power is (2 s + 1) sigma^4; they are
/// independent from sample to sample, so averaging B samples divides it by B:
///   SNR_y = B s^2 / (2 s + 1).
/// Limits: B s / 2 at high SNR (the two channels' noise adds), B s^2 at low SNR (the noise x noise
/// term dominates: the squaring loss). `per_sample_snr_lin` is s, linear, per sample per channel.
/// Throws std::invalid_argument "productSnapshotSnr: per_sample_snr_lin must be > 0, got S" or
/// "productSnapshotSnr: block_samples must be >= 1, got B".
double productSnapshotSnr(double per_sample_snr_lin, int block_samples);

/// The bound of one AoA estimate of a configuration, with what it was computed from.
struct AoaBound {
  double crb_rad2 = 0;         ///< deterministic CRB of the effective snapshots [rad^2]
  double snapshots = 0;        ///< aoa_snapshots: effective snapshots T per estimate
  double snapshot_snr_db = 0;  ///< aoa_snapshot_snr_db: per-element SNR of one effective snapshot [dB]
};

/// Effective SNR of one sub-block of B samples of the raw two-channel data about the ring element's
/// phase relative to the reference, when the common phase of each slot is unknown (LO phase noise,
/// switching jitter: the reason the paper needs the reference channel). The ring and the reference
/// channel each measure a phase with variance 1 / (2 B s) (deterministic CRB of the phase of a tone
/// of known amplitude in white noise); their difference has variance 1 / (B s), i.e. the information
/// of a coherent snapshot of SNR B s / 2. This is no larger than productSnapshotSnr (equal in the
/// high-SNR limit), because it bounds every front end, including those that filter at the tone
/// before multiplying (which avoid the product's squaring loss at low SNR).
/// Throws std::invalid_argument "rawSnapshotSnr: per_sample_snr_lin must be > 0, got S" or
/// "rawSnapshotSnr: block_samples must be >= 1, got B".
double rawSnapshotSnr(double per_sample_snr_lin, int block_samples);

/// The CRB of one estimate of the switched 8+1 array (reference/aoa.md): each TDM slot keeps
/// `usable_samples_per_slot` samples (after the settle time), split into `snapshots_per_slot`
/// consecutive sub-blocks of B = floor(usable_samples_per_slot / snapshots_per_slot) samples (the
/// remainder is unused); each sub-block is one element of one snapshot. One cycle visits every ring
/// element once, so an estimate over `cycles_per_estimate` cycles has T = snapshots_per_slot *
/// cycles_per_estimate snapshots, each of the effective SNR rawSnapshotSnr(s, B) = B s / 2.
/// Returned is the deterministic CRB of those T snapshots on an ideal coherent UCA with
/// k r = 2 pi radius_m carrier_hz / c: CRB = 2 / (N (k r)^2 L s) with L = T B the samples of each
/// element used.
///
/// Why deterministic: a CW beacon's snapshot amplitude is a fixed (unknown) constant, not a
/// Gaussian process, so the conditional model is the matching one; it is also the smaller bound,
/// so `aoa_rmse_over_crb` is never flattered. Why the raw-data SNR and not productSnapshotSnr: the
/// bound must hold for every front end (the tone front end beats the product's bound below 0 dB).
/// Assumptions: in-plane source, equal per-sample SNR `per_sample_snr_db` on the ring and the
/// reference channel, an unknown common phase per slot, known tone frequency, no multipath.
/// Throws std::invalid_argument naming the argument ("switchedArrayCrb: snapshots_per_slot must be in
/// [1, usable_samples_per_slot = U], got K", "radius_m must be > 0", "carrier_hz must be > 0",
/// "cycles_per_estimate must be >= 1", "usable_samples_per_slot must be >= 1"), and as
/// crbDeterministicRad2 for ring_elements.
AoaBound switchedArrayCrb(int ring_elements, double radius_m, double carrier_hz, double per_sample_snr_db,
                          int usable_samples_per_slot, int snapshots_per_slot, int cycles_per_estimate);

/// sqrt(crb_rad2) in degrees (aoa_crb_deg).
double crbDeg(const AoaBound& bound);
/// aoa_crb_deg, aoa_snapshots, aoa_snapshot_snr_db.
std::vector<std::pair<std::string, double>> toNamedValues(const AoaBound& bound);
/// The error metrics, then the bound's, then aoa_rmse_over_crb = rmse_deg / crbDeg(bound).
std::vector<std::pair<std::string, double>> toNamedValues(const AoaErrorSummary& summary, const AoaBound& bound);

}  // namespace leash::metrics
