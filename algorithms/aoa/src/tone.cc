#include "leash/aoa/tone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/FFT>

namespace leash::aoa {

struct ToneOffsetEstimator::Impl {
  Eigen::FFT<float> fft;
  std::vector<std::complex<float>> in;
  std::vector<std::complex<float>> out;
};

ToneOffsetEstimator::ToneOffsetEstimator(int samples_available, int max_fft_size)
    : impl_(std::make_unique<Impl>()) {
  const int limit = std::min(samples_available, max_fft_size);
  if (limit < 4) throw std::invalid_argument("ToneOffsetEstimator: need at least 4 samples, got " + std::to_string(limit));
  fft_size_ = 1;
  while (fft_size_ * 2 <= limit) fft_size_ *= 2;
  impl_->in.assign(fft_size_, {});
  impl_->out.assign(fft_size_, {});
  impl_->fft.fwd(impl_->out, impl_->in);  // builds and caches the plan
}

ToneOffsetEstimator::~ToneOffsetEstimator() = default;
ToneOffsetEstimator::ToneOffsetEstimator(ToneOffsetEstimator&&) noexcept = default;
ToneOffsetEstimator& ToneOffsetEstimator::operator=(ToneOffsetEstimator&&) noexcept = default;

double ToneOffsetEstimator::estimateCyclesPerSample(const std::vector<std::complex<float>>& reference,
                                                     double min_cycles, double max_cycles) {
  const int n = fft_size_;
  if (static_cast<int>(reference.size()) < n)
    throw std::invalid_argument("ToneOffsetEstimator: expected at least " + std::to_string(n) +
                                " reference samples, got " + std::to_string(reference.size()));
  std::copy(reference.begin(), reference.begin() + n, impl_->in.begin());
  impl_->fft.fwd(impl_->out, impl_->in);
  const auto& X = impl_->out;
  int best = -1;
  float best_pow = 0.0f;
  for (int k = 0; k < n; ++k) {
    const int signed_k = k <= n / 2 ? k : k - n;
    const double f = std::abs(static_cast<double>(signed_k)) / n;
    if (f < min_cycles || f > max_cycles) continue;
    const float p = std::norm(X[k]);
    if (p > best_pow) {
      best_pow = p;
      best = k;
    }
  }
  if (best < 0 || !(best_pow > 0) || !std::isfinite(best_pow)) return std::numeric_limits<double>::quiet_NaN();
  const std::complex<double> xm(X[(best + n - 1) % n]), x0(X[best]), xp(X[(best + 1) % n]);
  const std::complex<double> den = 2.0 * x0 - xm - xp;
  double delta = 0.0;
  if (std::abs(den) > 0) {
    const double c = std::tan(3.14159265358979323846 / n) / (3.14159265358979323846 / n);
    delta = c * ((xm - xp) / den).real();
    if (!(std::abs(delta) <= 0.5)) delta = 0.0;
  }
  double f = (best + delta) / n;
  if (f > 0.5) f -= 1.0;
  return f;
}

}  // namespace leash::aoa
