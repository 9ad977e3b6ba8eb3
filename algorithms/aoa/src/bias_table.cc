#include "leash/aoa/bias_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "leash/core/angles.h"

namespace leash::aoa {

BearingBiasTable::BearingBiasTable(const std::function<double(double)>& noise_free_estimate, double step_rad) {
  if (!(step_rad > 0)) throw std::invalid_argument("BearingBiasTable: step_rad must be > 0");
  const int n = std::max(4, static_cast<int>(std::lround(kTwoPi / step_rad)));
  step_ = kTwoPi / n;
  bias_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double phi = i * step_;
    const double est = noise_free_estimate(phi);
    if (!std::isfinite(est)) throw std::invalid_argument("BearingBiasTable: the noise-free estimate is not finite");
    bias_[i] = angleDiff(est, phi);
  }
}

double BearingBiasTable::biasAt(double phi_true) const {
  const int n = static_cast<int>(bias_.size());
  const double x = wrapTo2Pi(phi_true) / step_;
  int i = static_cast<int>(std::floor(x));
  const double f = x - i;
  i %= n;
  return (1.0 - f) * bias_[i] + f * bias_[(i + 1) % n];
}

double BearingBiasTable::correct(double phi_hat) const {
  double phi = phi_hat;
  for (int it = 0; it < 6; ++it) phi = phi_hat - biasAt(phi);
  return wrapToPi(phi);
}

double BearingBiasTable::maxAbsBias() const {
  double m = 0;
  for (double b : bias_) m = std::max(m, std::abs(b));
  return m;
}

double BearingBiasTable::meanAbsBias() const {
  double s = 0;
  for (double b : bias_) s += std::abs(b);
  return s / bias_.size();
}

}  // namespace leash::aoa
