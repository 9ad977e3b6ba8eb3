#include "leash/aoa/music_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "leash/aoa/covariance.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::aoa {
namespace {

// Golden-section tolerance of the peak refinement [rad] (~6e-6 deg).
constexpr double kRefineTolRad = 1e-7;

const MusicParams& validated(const MusicParams& p) {
  p.validate();
  return p;
}

const SensorSetup& checkedSetup(const SensorSetup& s) {
  if (!(s.carrier_frequency_hz > 0) || !std::isfinite(s.carrier_frequency_hz))
    throw std::invalid_argument("SensorSetup: carrier_frequency_hz must be > 0");
  return s;
}

}  // namespace

MusicEstimator::MusicEstimator(const MusicParams& params, const SensorSetup& setup, std::string name)
    : params_(validated(params)),
      name_(std::move(name)),
      layout_(checkedSetup(setup).geometry, setup.schedule, params.snapshots_per_slot),
      grid_(params.grid_step_deg),
      uca_(setup.geometry, setup.carrier_frequency_hz) {
  const int n = layout_.ringElements();
  const int t = params_.snapshots_per_slot;
  fb_ = params_.smoothing == Smoothing::kPhaseModeFb;
  if (fb_) {
    if (params_.num_modes < 2)
      throw ParamError("num_modes", "phase_mode_fb needs num_modes >= 2 (three sub-arrays of 2 num_modes - 1 modes), "
                                    "got " + std::to_string(params_.num_modes));
    transform_.emplace(setup.geometry, setup.carrier_frequency_hz, params_.num_modes, params_.min_bessel_magnitude);
    const int l = transform_->size();
    dim_ = l - 2;
    if (params_.num_sources >= dim_)
      throw ParamError("num_sources", "expected num_sources < " + std::to_string(dim_) +
                                          " (the smoothed sub-array size 2 num_modes - 1), got " +
                                          std::to_string(params_.num_sources));
    tr_.resize(l, n);
    b_.resize(l, l);
    bs_.resize(dim_, dim_);
    bw_.resize(dim_, dim_);
    tmp_.resize(dim_, dim_);
    w_ = Eigen::MatrixXcd::Identity(dim_, dim_);
    if (params_.whiten) {
      const Eigen::MatrixXcd& tm = transform_->matrix();
      const Eigen::MatrixXcd q = tm * tm.adjoint();
      Eigen::MatrixXcd qs(dim_, dim_);
      forwardBackwardSmooth(q, dim_, qs);
      const Eigen::MatrixXcd qh = 0.5 * (qs + qs.adjoint());
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(qh);
      w_ = es.operatorInverseSqrt();
    }
  } else {
    dim_ = n;
    if (params_.num_sources >= dim_)
      throw ParamError("num_sources", "expected num_sources < " + std::to_string(dim_) + " (the ring elements), got " +
                                          std::to_string(params_.num_sources));
    checkBurstLeftOut(params_.burst_rejection && params_.front_end == FrontEnd::kTone, params_.num_sources, n,
                      params_.burst_max_left_out_elements);
  }
  if (params_.front_end == FrontEnd::kTone) tone_.emplace(layout_.cycleSamples(), params_.tone_fft_samples);
  subspace_.emplace(dim_, params_.num_sources, params_.correlation == Correlation::kSample);
  y_ = Eigen::MatrixXcd::Zero(n, t);
  z_ref_ = Eigen::MatrixXcd::Zero(n, t);
  ref_power_ = Eigen::MatrixXd::Zero(n, t);
  clean_ = Eigen::MatrixXd::Ones(n, t);
  median_scratch_.reserve(static_cast<std::size_t>(n * t));
  r_ = Eigen::MatrixXcd::Zero(n, n);
  v_.resize(dim_);
  a_.resize(fb_ ? dim_ : n);
  proj_.resize(dim_ - params_.num_sources);
  const int g = grid_.size();
  a_grid_.resize(dim_, g);
  a_norm2_.resize(g);
  for (int i = 0; i < g; ++i) {
    steer(grid_.angle(i), a_);
    a_grid_.col(i) = a_;
    a_norm2_(i) = a_.squaredNorm();
  }
  work_.resize(dim_ - params_.num_sources, g);
  spectrum_db_.assign(g, 0.0);
  separation_bins_ =
      std::max(1, static_cast<int>(std::lround(deg2rad(params_.candidate_separation_deg) / grid_.stepRad())));

  if (fb_ && params_.bias_correction) {
    Eigen::VectorXcd a_el(n);
    auto noise_free = [&](double phi) {
      uca_.steering(phi, a_el);
      r_.noalias() = a_el * a_el.adjoint();
      const Estimate e = fromCorrelation(false);
      return e.valid ? e.bearing_rad : std::nan("");
    };
    bias_.emplace(noise_free, deg2rad(params_.bias_table_step_deg));
  }
  spectrum_db_.assign(g, 0.0);
}

void MusicEstimator::steer(double phi, Eigen::VectorXcd& a) {
  if (fb_) {
    ulaSteering(phi, v_);
    a.noalias() = w_ * v_;
  } else {
    uca_.steering(phi, a);
  }
}

double MusicEstimator::frontEnd(const AoaCycle& cycle) {
  checkCycle(cycle, layout_);
  left_out_ = 0;
  left_out_elements_ = 0;
  double tone_hz = 0.0;
  if (tone_) {
    const double fs = cycle.sample_rate_hz;
    const double f = tone_->estimateCyclesPerSample(cycle.ch1, params_.tone_search_min_hz / fs,
                                                    std::min(0.5, params_.tone_search_max_hz / fs));
    if (!std::isfinite(f)) return f;
    tone_hz = f * fs;
    if (params_.burst_rejection) {
      // The phase-mode transform mixes every element: no element is left out whole there.
      const BurstRejection burst{params_.burst_threshold_db, params_.burst_min_clean_subblocks,
                                 fb_ ? 0 : params_.burst_max_left_out_elements};
      left_out_ = toneSnapshotsRejectingBursts(cycle, layout_, f, params_.tone_slot_reference, burst, y_, z_ref_,
                                               ref_power_, clean_, median_scratch_);
      for (int e = 0; e < layout_.ringElements() && left_out_ > 0; ++e)
        if (clean_.row(e).sum() == 0) ++left_out_elements_;
    } else {
      toneSnapshots(cycle, layout_, f, params_.tone_slot_reference, y_, z_ref_);
    }
  } else {
    productSnapshots(cycle, layout_, y_);
  }
  if (left_out_ > 0)  // nothing left out: the unmasked correlation, bit for bit as without rejection
    maskedCorrelation(y_, clean_, params_.correlation == Correlation::kSample ? 0 : params_.cyclic_lag, r_);
  else if (params_.correlation == Correlation::kSample)
    sampleCovariance(y_, r_);
  else
    cyclicCorrelation(y_, params_.cyclic_lag, r_);
  return tone_hz;
}

Estimate MusicEstimator::estimate(const AoaCycle& cycle) {
  const double tone_hz = frontEnd(cycle);
  if (!std::isfinite(tone_hz)) return Estimate{};
  Estimate e = fromCorrelation(true);
  e.tone_offset_hz = tone_hz;
  return e;
}

double MusicEstimator::correlationOf(const AoaCycle& cycle, Eigen::MatrixXcd& r) {
  const double tone_hz = frontEnd(cycle);
  if (std::isfinite(tone_hz)) r = r_;
  return tone_hz;
}

Estimate MusicEstimator::estimateFromCorrelation(const Eigen::MatrixXcd& r) {
  if (r.rows() != r_.rows() || r.cols() != r_.cols())
    throw std::invalid_argument("MusicEstimator: expected a " + std::to_string(r_.rows()) + " x " +
                                std::to_string(r_.cols()) + " correlation matrix, got " + std::to_string(r.rows()) +
                                " x " + std::to_string(r.cols()));
  r_ = r;
  return fromCorrelation(true);
}

Estimate MusicEstimator::fromCorrelation(bool apply_bias_correction) {
  const Eigen::MatrixXcd* m = &r_;
  if (fb_) {
    const Eigen::MatrixXcd& tm = transform_->matrix();
    tr_.noalias() = tm * r_;
    b_.noalias() = tr_ * tm.adjoint();
    forwardBackwardSmooth(b_, dim_, bs_);
    if (params_.whiten) {
      tmp_.noalias() = w_ * bs_;
      bw_.noalias() = tmp_ * w_;  // W is Hermitian
      m = &bw_;
    } else {
      m = &bs_;
    }
  }
  if (!subspace_->compute(*m)) return Estimate{};
  const Eigen::MatrixXcd& en = subspace_->basis();
  musicSpectrumDb(en, a_grid_, a_norm2_, work_, spectrum_db_);
  int peaks[kMaxBearingCandidates];
  const int num_peaks = strongestSeparatedPeaks(spectrum_db_, separation_bins_,
                                                apply_bias_correction ? params_.max_candidates : 1, peaks);
  const double step = grid_.stepRad();
  auto score = [&](double phi) {
    steer(phi, a_);
    return -musicCost(en, a_, proj_);
  };
  Estimate e;
  double first_cost = 1.0;
  for (int k = 0; k < num_peaks; ++k) {
    const double center = grid_.angle(peaks[k]);
    const double phi = goldenSectionMaximize(score, center - step, center + step, kRefineTolRad);
    const double cost = std::max(-score(phi), 1e-30);
    BearingCandidate& c = e.candidates[k];
    c.bearing_rad = wrapToPi(phi);
    if (apply_bias_correction && bias_) c.bearing_rad = bias_->correct(c.bearing_rad);
    c.quality = std::max(0.0, 1.0 - cost);
    if (k == 0) {
      first_cost = cost;
      e.peak_db = -10.0 * std::log10(cost);
    }
    c.relative_power = first_cost / cost;
  }
  e.num_candidates = num_peaks;
  sortCandidatesAfterFirst(e);
  e.valid = true;
  e.bearing_rad = e.candidates[0].bearing_rad;
  return e;
}

}  // namespace leash::aoa
