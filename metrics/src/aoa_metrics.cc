#include "leash/metrics/aoa_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "format.h"
#include "leash/core/angles.h"
#include "leash/core/aoa_sensor.h"
#include "leash/metrics/seed_stats.h"

namespace leash::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Wrapped errors in degrees of the valid (finite) estimates; checks sizes and truths.
std::vector<double> wrappedErrorsDeg(const char* who, const std::vector<double>& estimate_rad,
                                     const std::vector<double>& truth_rad) {
  if (estimate_rad.size() != truth_rad.size()) {
    throw std::invalid_argument(std::string(who) + ": " + internal::str(estimate_rad.size()) + " estimates but " +
                                internal::str(truth_rad.size()) + " truth values");
  }
  std::vector<double> errors;
  errors.reserve(estimate_rad.size());
  for (std::size_t i = 0; i < estimate_rad.size(); ++i) {
    if (!std::isfinite(truth_rad[i])) {
      throw std::invalid_argument(std::string(who) + ": truth_rad[" + internal::str(i) + "] is not finite");
    }
    if (!std::isfinite(estimate_rad[i])) continue;
    errors.push_back(rad2deg(angleDiff(estimate_rad[i], truth_rad[i])));
  }
  return errors;
}

void checkCrbArgs(const char* who, int ring_elements, double kr, double snapshots, double snr) {
  const std::string w(who);
  if (ring_elements < 3) {
    throw std::invalid_argument(w + ": ring_elements must be >= 3, got " + internal::str(ring_elements));
  }
  if (!(kr > 0.0) || !std::isfinite(kr)) throw std::invalid_argument(w + ": kr must be > 0, got " + internal::str(kr));
  if (!(snapshots > 0.0) || !std::isfinite(snapshots)) {
    throw std::invalid_argument(w + ": snapshots must be > 0, got " + internal::str(snapshots));
  }
  if (!(snr > 0.0) || !std::isfinite(snr)) {
    throw std::invalid_argument(w + ": snapshot_snr_lin must be > 0, got " + internal::str(snr));
  }
}

}  // namespace

AoaErrorSummary aoaErrorSummary(const std::vector<double>& estimate_rad, const std::vector<double>& truth_rad,
                                double outlier_threshold_deg) {
  if (!(outlier_threshold_deg > 0.0 && outlier_threshold_deg <= 180.0)) {
    throw std::invalid_argument("aoaErrorSummary: outlier_threshold_deg must be in (0, 180], got " +
                                internal::str(outlier_threshold_deg));
  }
  const std::vector<double> e = wrappedErrorsDeg("aoaErrorSummary", estimate_rad, truth_rad);
  AoaErrorSummary s;
  s.outlier_threshold_deg = outlier_threshold_deg;
  s.estimates = static_cast<int>(estimate_rad.size());
  s.valid_rate = estimate_rad.empty() ? kNaN : static_cast<double>(e.size()) / static_cast<double>(estimate_rad.size());
  if (e.empty()) {
    s.error_mean_deg = s.error_std_deg = s.abs_error_mean_deg = s.abs_error_median_deg = s.abs_error_p95_deg =
        s.rmse_deg = s.outlier_rate = kNaN;
    return s;
  }
  const double n = static_cast<double>(e.size());
  std::vector<double> abs_e(e.size());
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0;
  int outliers = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    abs_e[i] = std::abs(e[i]);
    sum += e[i];
    sum_abs += abs_e[i];
    sum_sq += e[i] * e[i];
    if (abs_e[i] > outlier_threshold_deg) ++outliers;
  }
  s.error_mean_deg = sum / n;
  if (e.size() >= 2) {
    double ss = 0.0;
    for (double x : e) ss += (x - s.error_mean_deg) * (x - s.error_mean_deg);
    s.error_std_deg = std::sqrt(ss / (n - 1.0));
  } else {
    s.error_std_deg = kNaN;
  }
  s.abs_error_mean_deg = sum_abs / n;
  s.abs_error_median_deg = percentile(abs_e, 50.0);
  s.abs_error_p95_deg = percentile(abs_e, 95.0);
  s.rmse_deg = std::sqrt(sum_sq / n);
  s.outlier_rate = outliers / n;
  return s;
}

std::vector<std::pair<std::string, double>> toNamedValues(const AoaErrorSummary& s) {
  return {{"aoa_error_mean_deg", s.error_mean_deg},
          {"aoa_error_std_deg", s.error_std_deg},
          {"aoa_abs_error_mean_deg", s.abs_error_mean_deg},
          {"aoa_abs_error_median_deg", s.abs_error_median_deg},
          {"aoa_abs_error_p95_deg", s.abs_error_p95_deg},
          {"aoa_rmse_deg", s.rmse_deg},
          {"aoa_outlier_rate", s.outlier_rate},
          {"aoa_valid_rate", s.valid_rate},
          {"aoa_estimates", static_cast<double>(s.estimates)}};
}

AoaScore::AoaScore(double outlier_threshold_deg) : outlier_threshold_deg_(outlier_threshold_deg) {
  (void)aoaErrorSummary({}, {}, outlier_threshold_deg);  // checks the threshold
}

void AoaScore::add(bool valid, double scored_rad, double truth_rad) {
  ++calls_;
  if (!valid) return;
  ++valid_;
  if (!std::isfinite(truth_rad) || !std::isfinite(scored_rad)) return;
  scored_rad_.push_back(scored_rad);
  truth_rad_.push_back(truth_rad);
}

AoaErrorSummary AoaScore::summary() const {
  AoaErrorSummary s = aoaErrorSummary(scored_rad_, truth_rad_, outlier_threshold_deg_);
  s.estimates = calls_;
  s.valid_rate = calls_ > 0 ? static_cast<double>(valid_) / calls_ : kNaN;
  return s;
}

std::vector<std::pair<std::string, double>> AoaScore::toNamedValues() const {
  std::vector<std::pair<std::string, double>> out;
  for (auto& kv : metrics::toNamedValues(summary()))
    if (std::isfinite(kv.second)) out.push_back(std::move(kv));
  return out;
}

AoaCandidateScore::AoaCandidateScore(double hit_threshold_deg) {
  if (!(hit_threshold_deg > 0 && hit_threshold_deg <= 180))
    throw std::invalid_argument("AoaCandidateScore: hit_threshold_deg must be in (0, 180], got " +
                                internal::str(hit_threshold_deg));
  threshold_rad_ = hit_threshold_deg * kPi / 180.0;
}

void AoaCandidateScore::add(const double* candidates_rad, int count, double truth_rad) {
  if (!std::isfinite(truth_rad)) return;
  ++scored_;
  for (int k = 0; k < count; ++k) {
    const double c = candidates_rad[k];
    if (!std::isfinite(c)) continue;
    const double d = std::remainder(c - truth_rad, 2.0 * kPi);
    if (std::abs(d) <= threshold_rad_) {
      ++hits_;
      return;
    }
  }
}

double AoaCandidateScore::hitRate() const { return scored_ > 0 ? static_cast<double>(hits_) / scored_ : kNaN; }

std::vector<std::pair<std::string, double>> AoaCandidateScore::toNamedValues() const {
  if (scored_ == 0) return {};
  return {{names()[0], hitRate()}};
}

std::vector<std::string> AoaCandidateScore::names() { return {"aoa_candidate_hit_rate"}; }

std::vector<std::string> AoaElevationScore::names() {
  return {"aoa_elevation_abs_error_mean_deg", "aoa_elevation_abs_error_p95_deg"};
}

void AoaElevationScore::add(double estimate_rad, double truth_rad) {
  if (!std::isfinite(estimate_rad) || !std::isfinite(truth_rad)) return;
  abs_error_deg_.push_back(std::abs(std::abs(estimate_rad) - std::abs(truth_rad)) * 180.0 / kPi);
}

std::vector<std::pair<std::string, double>> AoaElevationScore::toNamedValues() const {
  if (abs_error_deg_.empty()) return {};
  double sum = 0;
  for (double e : abs_error_deg_) sum += e;
  const std::vector<std::string> n = names();
  return {{n[0], sum / abs_error_deg_.size()}, {n[1], percentile(abs_error_deg_, 95.0)}};
}

AoaBiasFloor aoaBiasFloor(const std::vector<double>& estimate_rad, const std::vector<double>& truth_rad) {
  const std::vector<double> e = wrappedErrorsDeg("aoaBiasFloor", estimate_rad, truth_rad);
  AoaBiasFloor f;
  if (e.empty()) {
    f.mean_deg = f.max_deg = kNaN;
    return f;
  }
  double sum = 0.0, mx = 0.0;
  for (double x : e) {
    sum += std::abs(x);
    mx = std::max(mx, std::abs(x));
  }
  f.mean_deg = sum / static_cast<double>(e.size());
  f.max_deg = mx;
  return f;
}

std::vector<double> fullCircleBearingsRad(int count) {
  if (count < 1) throw std::invalid_argument("fullCircleBearingsRad: count must be >= 1, got " + internal::str(count));
  std::vector<double> b(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) b[static_cast<std::size_t>(k)] = kTwoPi * k / count;
  return b;
}

std::vector<std::pair<std::string, double>> toNamedValues(const AoaBiasFloor& f) {
  return {{"aoa_bias_floor_mean_deg", f.mean_deg}, {"aoa_bias_floor_max_deg", f.max_deg}};
}

double crbDeterministicRad2(int ring_elements, double kr, double snapshots, double snapshot_snr_lin) {
  checkCrbArgs("crbDeterministicRad2", ring_elements, kr, snapshots, snapshot_snr_lin);
  return 1.0 / (snapshots * ring_elements * kr * kr * snapshot_snr_lin);
}

double crbStochasticRad2(int ring_elements, double kr, double snapshots, double snapshot_snr_lin) {
  checkCrbArgs("crbStochasticRad2", ring_elements, kr, snapshots, snapshot_snr_lin);
  return (1.0 + 1.0 / (ring_elements * snapshot_snr_lin)) / (snapshots * ring_elements * kr * kr * snapshot_snr_lin);
}

double productSnapshotSnr(double per_sample_snr_lin, int block_samples) {
  if (!(per_sample_snr_lin > 0.0) || !std::isfinite(per_sample_snr_lin)) {
    throw std::invalid_argument("productSnapshotSnr: per_sample_snr_lin must be > 0, got " +
                                internal::str(per_sample_snr_lin));
  }
  if (block_samples < 1) {
    throw std::invalid_argument("productSnapshotSnr: block_samples must be >= 1, got " + internal::str(block_samples));
  }
  const double s = per_sample_snr_lin;
  return block_samples * s * s / (2.0 * s + 1.0);
}

double rawSnapshotSnr(double per_sample_snr_lin, int block_samples) {
  if (!(per_sample_snr_lin > 0.0) || !std::isfinite(per_sample_snr_lin))
    throw std::invalid_argument("rawSnapshotSnr: per_sample_snr_lin must be > 0, got " + internal::str(per_sample_snr_lin));
  if (block_samples < 1)
    throw std::invalid_argument("rawSnapshotSnr: block_samples must be >= 1, got " + internal::str(block_samples));
  return 0.5 * block_samples * per_sample_snr_lin;
}

AoaBound switchedArrayCrb(int ring_elements, double radius_m, double carrier_hz, double per_sample_snr_db,
                          int usable_samples_per_slot, int snapshots_per_slot, int cycles_per_estimate) {
  const std::string w = "switchedArrayCrb: ";
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument(w + "radius_m must be > 0, got " + internal::str(radius_m));
  }
  if (!(carrier_hz > 0.0) || !std::isfinite(carrier_hz)) {
    throw std::invalid_argument(w + "carrier_hz must be > 0, got " + internal::str(carrier_hz));
  }
  if (!std::isfinite(per_sample_snr_db)) {
    throw std::invalid_argument(w + "per_sample_snr_db must be finite, got " + internal::str(per_sample_snr_db));
  }
  if (usable_samples_per_slot < 1) {
    throw std::invalid_argument(w + "usable_samples_per_slot must be >= 1, got " +
                                internal::str(usable_samples_per_slot));
  }
  if (snapshots_per_slot < 1 || snapshots_per_slot > usable_samples_per_slot) {
    throw std::invalid_argument(w + "snapshots_per_slot must be in [1, usable_samples_per_slot = " +
                                internal::str(usable_samples_per_slot) + "], got " + internal::str(snapshots_per_slot));
  }
  if (cycles_per_estimate < 1) {
    throw std::invalid_argument(w + "cycles_per_estimate must be >= 1, got " + internal::str(cycles_per_estimate));
  }
  const double kr = kTwoPi * radius_m * carrier_hz / kSpeedOfLight;
  const int block = usable_samples_per_slot / snapshots_per_slot;
  const double s = std::pow(10.0, per_sample_snr_db / 10.0);
  const double snr = rawSnapshotSnr(s, block);
  AoaBound b;
  b.snapshots = static_cast<double>(snapshots_per_slot) * cycles_per_estimate;
  b.snapshot_snr_db = 10.0 * std::log10(snr);
  b.crb_rad2 = crbDeterministicRad2(ring_elements, kr, b.snapshots, snr);
  return b;
}

double crbDeg(const AoaBound& bound) { return rad2deg(std::sqrt(bound.crb_rad2)); }

std::vector<std::pair<std::string, double>> toNamedValues(const AoaBound& b) {
  return {{"aoa_crb_deg", crbDeg(b)}, {"aoa_snapshots", b.snapshots}, {"aoa_snapshot_snr_db", b.snapshot_snr_db}};
}

std::vector<std::pair<std::string, double>> toNamedValues(const AoaErrorSummary& summary, const AoaBound& bound) {
  auto out = toNamedValues(summary);
  for (auto& kv : toNamedValues(bound)) out.push_back(std::move(kv));
  out.emplace_back("aoa_rmse_over_crb", summary.rmse_deg / crbDeg(bound));
  return out;
}

}  // namespace leash::metrics
