#pragma once
/// @file bias_table.h
/// Removal of a deterministic, bearing-dependent estimator bias (the phase-mode aliasing bias of
/// UCA beamspace MUSIC, Belloni and Koivunen 2004, which repeats every 360 / N deg on an ideal ring).

#include <functional>
#include <vector>

namespace leash::aoa {

/// The bias b(phi) = wrap(estimate(phi) - phi) of a noise-free model, tabulated on a uniform grid
/// over the circle and inverted: given an estimate phi_hat, correct() solves phi + b(phi) = phi_hat
/// by fixed-point iteration with b linearly interpolated (it converges while |db/dphi| < 1, true for
/// biases of a degree that vary over tens of degrees).
class BearingBiasTable {
 public:
  /// Evaluates `noise_free_estimate(phi)` [rad] at phi = i * 2 pi / round(2 pi / step_rad).
  /// Throws std::invalid_argument if step_rad <= 0 or an estimate is not finite.
  BearingBiasTable(const std::function<double(double)>& noise_free_estimate, double step_rad);
  /// Interpolated bias at the true bearing phi [rad].
  double biasAt(double phi_true) const;
  /// The bearing whose noise-free estimate is phi_hat [rad, in [-pi, pi)].
  double correct(double phi_hat) const;
  /// Largest |b| in the table [rad].
  double maxAbsBias() const;
  /// Mean |b| over the table [rad].
  double meanAbsBias() const;

 private:
  std::vector<double> bias_;
  double step_ = 0;
};

}  // namespace leash::aoa
