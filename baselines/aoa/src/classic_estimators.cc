#include "leash/baselines/aoa/classic_estimators.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Cholesky>

#include "leash/aoa/covariance.h"
#include "leash/aoa/music.h"
#include "leash/aoa/music_estimator.h"
#include "leash/aoa/snapshots.h"
#include "leash/core/angles.h"

namespace leash::baselines::aoa {
namespace {

using leash::aoa::Estimate;
using leash::aoa::SensorSetup;

// Golden-section tolerance of the peak refinement [rad].
constexpr double kRefineTolRad = 1e-7;

/// Bartlett or MVDR on the product-front-end sample covariance.
class BeamformerEstimator : public leash::aoa::Estimator {
 public:
  enum class Kind { kBartlett, kMvdr };

  BeamformerEstimator(const MvdrParams& params, const SensorSetup& setup, Kind kind)
      : params_((params.validate(), params)),
        kind_(kind),
        layout_(setup.geometry, setup.schedule, params.snapshots_per_slot),
        grid_(params.grid_step_deg),
        uca_(setup.geometry, setup.carrier_frequency_hz),
        ldlt_(layout_.ringElements()) {
    if (!(setup.carrier_frequency_hz > 0) || !std::isfinite(setup.carrier_frequency_hz))
      throw std::invalid_argument("SensorSetup: carrier_frequency_hz must be > 0");
    const int n = layout_.ringElements();
    y_ = Eigen::MatrixXcd::Zero(n, params.snapshots_per_slot);
    r_ = Eigen::MatrixXcd::Zero(n, n);
    a_.resize(n);
    x_.resize(n);
    m_.resize(n, n);
    r_unloaded_.resize(n, n);
    separation_bins_ = std::max(
        1, static_cast<int>(std::lround(leash::deg2rad(params.candidate_separation_deg) / grid_.stepRad())));
    work_.resize(n, grid_.size());
    a_grid_.resize(n, grid_.size());
    for (int i = 0; i < grid_.size(); ++i) {
      uca_.steering(grid_.angle(i), a_);
      a_grid_.col(i) = a_;
    }
    spectrum_db_.assign(grid_.size(), 0.0);
  }

  Estimate estimate(const AoaCycle& cycle) override {
    leash::aoa::checkCycle(cycle, layout_);
    leash::aoa::productSnapshots(cycle, layout_, y_);
    leash::aoa::sampleCovariance(y_, r_);
    if (!r_.allFinite() || !(r_.trace().real() > 0)) return Estimate{};
    r_unloaded_ = r_;
    const double power_total = r_.trace().real();
    if (kind_ == Kind::kMvdr) {
      const double load = params_.diagonal_loading * r_.trace().real() / r_.rows();
      r_.diagonal().array() += load;
      ldlt_.compute(r_);
      if (ldlt_.info() != Eigen::Success) return Estimate{};
    }
    // Grid: M = R (Bartlett) or (R + d I)^-1 (MVDR), then a^H M a for all grid vectors in one product.
    if (kind_ == Kind::kMvdr) {
      m_.setIdentity();
      ldlt_.solveInPlace(m_);
    } else {
      m_ = r_;
    }
    work_.noalias() = m_ * a_grid_;
    for (int i = 0; i < grid_.size(); ++i) {
      const double q = a_grid_.col(i).dot(work_.col(i)).real();
      const double n2 = a_grid_.col(i).squaredNorm();
      const double p = kind_ == Kind::kBartlett ? q / n2 : n2 / std::max(q, 1e-300);
      spectrum_db_[i] = 10.0 * std::log10(std::max(p, 1e-300));
    }
    int peaks[leash::aoa::kMaxBearingCandidates];
    const int num_peaks = leash::aoa::strongestSeparatedPeaks(spectrum_db_, separation_bins_, params_.max_candidates,
                                                              peaks);
    const double step = grid_.stepRad();
    auto f = [&](double phi) {
      uca_.steering(phi, a_);
      return power();
    };
    Estimate e;
    double first_power = 1.0;
    for (int k = 0; k < num_peaks; ++k) {
      const double center = grid_.angle(peaks[k]);
      const double phi = leash::aoa::goldenSectionMaximize(f, center - step, center + step, kRefineTolRad);
      const double p = std::max(f(phi), 1e-300);
      leash::aoa::BearingCandidate& c = e.candidates[k];
      c.bearing_rad = wrapToPi(phi);
      x_.noalias() = r_unloaded_ * a_;
      c.quality = std::clamp(a_.dot(x_).real() / (a_.squaredNorm() * power_total), 0.0, 1.0);
      if (k == 0) {
        first_power = p;
        e.peak_db = 10.0 * std::log10(p);
      }
      c.relative_power = p / first_power;
    }
    e.num_candidates = num_peaks;
    leash::aoa::sortCandidatesAfterFirst(e);
    e.valid = true;
    e.bearing_rad = e.candidates[0].bearing_rad;
    return e;
  }

  const std::vector<double>& lastSpectrumDb() const override { return spectrum_db_; }
  std::vector<double> spectrumGridRad() const override { return grid_.anglesRad(); }
  std::string name() const override { return kind_ == Kind::kBartlett ? "bartlett" : "mvdr"; }
  int snapshotsPerSlot() const override { return params_.snapshots_per_slot; }

 private:
  // Spectrum at the steering vector in a_ (linear power), with m_ set by estimate().
  double power() {
    const double norm2 = a_.squaredNorm();
    x_.noalias() = m_ * a_;
    const double q = a_.dot(x_).real();
    return kind_ == Kind::kBartlett ? q / norm2 : norm2 / std::max(q, 1e-300);
  }

  MvdrParams params_;
  Kind kind_;
  leash::aoa::SnapshotLayout layout_;
  leash::aoa::BearingGrid grid_;
  leash::aoa::UcaManifold uca_;
  Eigen::LDLT<Eigen::MatrixXcd> ldlt_;
  Eigen::MatrixXcd y_, r_, r_unloaded_, m_, work_, a_grid_;
  int separation_bins_ = 1;
  Eigen::VectorXcd a_, x_;
  std::vector<double> spectrum_db_;
};

}  // namespace

std::unique_ptr<leash::aoa::Estimator> makePlainMusic(const PlainMusicParams& params, const SensorSetup& setup) {
  params.validate();
  leash::aoa::MusicParams music;
  music.front_end = leash::aoa::FrontEnd::kProduct;
  music.correlation = leash::aoa::Correlation::kSample;
  music.smoothing = leash::aoa::Smoothing::kNone;
  music.bias_correction = false;
  music.snapshots_per_slot = params.snapshots_per_slot;
  music.num_sources = params.num_sources;
  music.grid_step_deg = params.grid_step_deg;
  music.max_candidates = params.max_candidates;
  music.candidate_separation_deg = params.candidate_separation_deg;
  return std::make_unique<leash::aoa::MusicEstimator>(music, setup, "plain_music");
}

std::unique_ptr<leash::aoa::Estimator> makeBartlett(const BartlettParams& params, const SensorSetup& setup) {
  params.validate();
  MvdrParams shared;
  shared.snapshots_per_slot = params.snapshots_per_slot;
  shared.grid_step_deg = params.grid_step_deg;
  shared.max_candidates = params.max_candidates;
  shared.candidate_separation_deg = params.candidate_separation_deg;
  return std::make_unique<BeamformerEstimator>(shared, setup, BeamformerEstimator::Kind::kBartlett);
}

std::unique_ptr<leash::aoa::Estimator> makeMvdr(const MvdrParams& params, const SensorSetup& setup) {
  return std::make_unique<BeamformerEstimator>(params, setup, BeamformerEstimator::Kind::kMvdr);
}

}  // namespace leash::baselines::aoa
