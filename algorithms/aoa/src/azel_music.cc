#include "leash/aoa/azel_music.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::aoa {
namespace {

// Golden-section tolerance of the joint refinement [rad] (~6e-6 deg).
constexpr double kAzelRefineTolRad = 1e-7;
// Alternating azimuth / elevation searches; each round halves the interval around the current point.
constexpr int kRefineRounds = 3;

const AzelMusicParams& validated(const AzelMusicParams& p) {
  p.validate();
  return p;
}

// The front end and correlation of `p` as a MusicEstimator configuration (element space, no bias table,
// a coarse grid it never searches).
MusicParams frontEndParams(const AzelMusicParams& p) {
  MusicParams m;
  m.front_end = p.front_end;
  m.correlation = p.correlation;
  m.smoothing = Smoothing::kNone;
  m.snapshots_per_slot = p.snapshots_per_slot;
  m.num_sources = 1;
  m.bias_correction = false;
  m.grid_step_deg = 10.0;
  m.tone_search_min_hz = p.tone_search_min_hz;
  m.tone_search_max_hz = p.tone_search_max_hz;
  m.cyclic_lag = p.cyclic_lag;
  m.tone_slot_reference = p.tone_slot_reference;
  m.tone_fft_samples = p.tone_fft_samples;
  m.max_candidates = 1;
  m.burst_rejection = p.burst_rejection;
  m.burst_threshold_db = p.burst_threshold_db;
  m.burst_min_clean_subblocks = p.burst_min_clean_subblocks;
  m.burst_max_left_out_elements = p.burst_max_left_out_elements;
  return m;
}

}  // namespace

void AzelMusicParams::validate() const {
  params::checkFields(*this);
  if (!(elevation_min_deg < elevation_max_deg))
    throw ParamError("elevation_max_deg", "expected a number > elevation_min_deg = " +
                                              params::formatNumber(elevation_min_deg) + ", got " +
                                              params::formatNumber(elevation_max_deg));
  validateFrontEndFields(correlation, snapshots_per_slot, cyclic_lag, tone_search_min_hz, tone_search_max_hz);
  validateBurstFields(front_end, burst_rejection, burst_min_clean_subblocks, snapshots_per_slot);
}

AzelMusicEstimator::AzelMusicEstimator(const AzelMusicParams& params, const SensorSetup& setup)
    : params_(validated(params)),
      front_(frontEndParams(params), setup, "azel_music"),
      azimuth_(params.azimuth_step_deg) {
  const ArrayGeometry& g = setup.geometry;
  const int ne = static_cast<int>(g.p_AE.size());
  const int ref = g.reference_element;
  n_ = ne - 1;  // MusicEstimator's SnapshotLayout has checked the geometry and the reference
  if (params_.num_sources >= n_)
    throw ParamError("num_sources", "expected num_sources < " + std::to_string(n_) + " (the ring elements), got " +
                                        std::to_string(params_.num_sources));
  checkBurstLeftOut(params_.burst_rejection && params_.front_end == FrontEnd::kTone, params_.num_sources, n_,
                    params_.burst_max_left_out_elements);
  const double k = kTwoPi * setup.carrier_frequency_hz / kSpeedOfLight;
  kx_.resize(n_);
  ky_.resize(n_);
  kz_.resize(n_);
  for (int e = 0, row = 0; e < ne; ++e) {
    if (e == ref) continue;
    const Eigen::Vector3d d = g.p_AE[e] - g.p_AE[ref];
    kx_(row) = k * d.x();
    ky_(row) = k * d.y();
    kz_(row) = k * d.z();
    ++row;
  }
  const double band = params_.elevation_max_deg - params_.elevation_min_deg;
  const int steps = std::max(1, static_cast<int>(std::ceil(band / params_.elevation_step_deg - 1e-9)));
  for (int i = 0; i <= steps; ++i) elevations_.push_back(deg2rad(params_.elevation_min_deg + band * i / steps));

  const int na = azimuth_.size(), nel = static_cast<int>(elevations_.size());
  a_.resize(n_);
  a_grid_.resize(n_, na * nel);
  a_norm2_.resize(na * nel);
  for (int j = 0; j < nel; ++j)
    for (int i = 0; i < na; ++i) {
      steer(azimuth_.angle(i), elevations_[j], a_);
      a_grid_.col(j * na + i) = a_;
      a_norm2_(j * na + i) = a_.squaredNorm();
    }
  subspace_.emplace(n_, params_.num_sources, params_.correlation == Correlation::kSample);
  r_ = Eigen::MatrixXcd::Zero(n_, n_);
  work_.resize(params_.num_sources, na * nel);
  proj_s_.resize(params_.num_sources);
  proj_n_.resize(n_ - params_.num_sources);
  spectrum_db_.assign(na, 0.0);
  best_elevation_.assign(na, 0);
  separation_bins_ =
      std::max(1, static_cast<int>(std::lround(deg2rad(params_.candidate_separation_deg) / azimuth_.stepRad())));
}

void AzelMusicEstimator::steer(double az, double el, Eigen::VectorXcd& a) const {
  const double ce = std::cos(el);
  const double ux = ce * std::cos(az), uy = ce * std::sin(az), uz = std::sin(el);
  for (int n = 0; n < n_; ++n) a(n) = std::polar(1.0, kx_(n) * ux + ky_(n) * uy + kz_(n) * uz);
}

double AzelMusicEstimator::signalFraction(double az, double el) {
  steer(az, el, a_);
  proj_s_.noalias() = subspace_->signalBasis().adjoint() * a_;
  return proj_s_.squaredNorm() / a_.squaredNorm() * fraction_scale_;  // x * 1.0 is x: exact without rejection
}

Estimate AzelMusicEstimator::estimate(const AoaCycle& cycle) {
  const double tone_hz = front_.correlationOf(cycle, r_);
  if (!std::isfinite(tone_hz)) return Estimate{};
  fraction_scale_ = static_cast<double>(n_) / (n_ - front_.lastLeftOutElements());
  Estimate e = fromCorrelation();
  e.tone_offset_hz = tone_hz;
  return e;
}

Estimate AzelMusicEstimator::estimateFromCorrelation(const Eigen::MatrixXcd& r) {
  if (r.rows() != n_ || r.cols() != n_)
    throw std::invalid_argument("AzelMusicEstimator: expected a " + std::to_string(n_) + " x " + std::to_string(n_) +
                                " correlation matrix, got " + std::to_string(r.rows()) + " x " +
                                std::to_string(r.cols()));
  r_ = r;
  fraction_scale_ = 1.0;
  return fromCorrelation();
}

double AzelMusicEstimator::bestFractionAt(double az_rad, double& elevation_rad) {
  elevation_rad = 0.0;
  if (!have_subspace_) return 0.0;
  double best = -1.0;
  for (double el : elevations_) {
    const double f = signalFraction(az_rad, el);
    if (f > best) {
      best = f;
      elevation_rad = el;
    }
  }
  const double step = elevations_.size() > 1 ? elevations_[1] - elevations_[0] : 0.0;
  const double lo = std::max(elevations_.front(), elevation_rad - step);
  const double hi = std::min(elevations_.back(), elevation_rad + step);
  if (hi > lo) {
    elevation_rad = goldenSectionMaximize([&](double x) { return signalFraction(az_rad, x); }, lo, hi, kAzelRefineTolRad);
    best = signalFraction(az_rad, elevation_rad);
  }
  return best;
}

Estimate AzelMusicEstimator::fromCorrelation() {
  have_subspace_ = false;
  if (!subspace_->compute(r_)) return Estimate{};
  have_subspace_ = true;
  // Coarse grid through the signal subspace (K x N times N x G instead of (N - K) x N): the MUSIC cost
  // is 1 - ||E_s^H a||^2 / ||a||^2.
  work_.noalias() = subspace_->signalBasis().adjoint() * a_grid_;
  const int na = azimuth_.size(), nel = static_cast<int>(elevations_.size());
  for (int i = 0; i < na; ++i) {
    double best = -1.0;
    int best_j = 0;
    for (int j = 0; j < nel; ++j) {
      const int col = j * na + i;
      const double f = work_.col(col).squaredNorm() / a_norm2_(col) * fraction_scale_;
      if (f > best) {
        best = f;
        best_j = j;
      }
    }
    best_elevation_[i] = best_j;
    spectrum_db_[i] = -10.0 * std::log10(std::max(1.0 - best, 1e-30));
  }
  int peaks[kMaxBearingCandidates];
  const int num_peaks = strongestSeparatedPeaks(spectrum_db_, separation_bins_, params_.max_candidates, peaks);
  const double el_lo = elevations_.front(), el_hi = elevations_.back();
  const double el_step = nel > 1 ? elevations_[1] - elevations_[0] : 0.0;
  Estimate e;
  double first_cost = 1.0;
  for (int k = 0; k < num_peaks; ++k) {
    double az = azimuth_.angle(peaks[k]);
    double el = elevations_[best_elevation_[peaks[k]]];
    double daz = azimuth_.stepRad(), del = el_step;
    for (int round = 0; round < kRefineRounds; ++round) {
      const double az0 = az;
      az = goldenSectionMaximize([&](double x) { return signalFraction(x, el); }, az0 - daz, az0 + daz,
                                 kAzelRefineTolRad);
      const double lo = std::max(el_lo, el - del), hi = std::min(el_hi, el + del);
      if (hi > lo) el = goldenSectionMaximize([&](double x) { return signalFraction(az, x); }, lo, hi, kAzelRefineTolRad);
      daz *= 0.5;
      del *= 0.5;
    }
    double cost;
    if (fraction_scale_ == 1.0) {
      steer(az, el, a_);
      cost = std::max(musicCost(subspace_->basis(), a_, proj_n_), 1e-30);
    } else {  // the kept array's cost (the left-out elements' unit vectors are in the noise basis)
      cost = std::max(1.0 - signalFraction(az, el), 1e-30);
    }
    BearingCandidate& c = e.candidates[k];
    c.bearing_rad = wrapToPi(az);
    c.elevation_rad = el;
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
  e.elevation_rad = e.candidates[0].elevation_rad;
  return e;
}

}  // namespace leash::aoa
