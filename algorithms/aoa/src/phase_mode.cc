#include "leash/aoa/phase_mode.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "leash/core/error.h"

namespace leash::aoa {
namespace {

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

PhaseModeTransform::PhaseModeTransform(const ArrayGeometry& geometry, double carrier_frequency_hz, int num_modes,
                                       double min_bessel_magnitude)
    : num_modes_(num_modes) {
  const int num_elements = static_cast<int>(geometry.p_AE.size());
  const int ref = geometry.reference_element;
  const int n_ring = num_elements - 1;
  if (num_modes < 1) throw ParamError("num_modes", "expected an integer >= 1, got " + std::to_string(num_modes));
  const int l = 2 * num_modes + 1;
  if (l > n_ring)
    throw ParamError("num_modes", "2 * num_modes + 1 = " + std::to_string(l) + " modes exceed the " +
                                      std::to_string(n_ring) + " ring elements (num_modes = " +
                                      std::to_string(num_modes) + ")");
  const double k = 2.0 * 3.14159265358979323846 * carrier_frequency_hz / kSpeedOfLight;
  kr_ = k * geometry.ringRadius();
  if (num_modes > kr_)
    throw ParamError("num_modes", "num_modes = " + std::to_string(num_modes) + " exceeds k r = " + fmt(kr_) +
                                      " (modes above k r are not excited)");
  bessel_.resize(l);
  for (int i = 0; i < l; ++i) {
    const int m = i - num_modes;
    const double jm = std::cyl_bessel_j(static_cast<double>(std::abs(m)), kr_);
    bessel_(i) = (m < 0 && (m % 2 != 0)) ? -jm : jm;  // J_-m = (-1)^m J_m
  }
  for (int m = 0; m <= num_modes; ++m) {
    const double jm = std::abs(bessel_(m + num_modes));
    if (jm < min_bessel_magnitude)
      throw ParamError("num_modes", "|J_" + std::to_string(m) + "(k r)| = " + fmt(jm) + " at k r = " + fmt(kr_) +
                                        " is below min_bessel_magnitude = " + fmt(min_bessel_magnitude) +
                                        " (a Bessel zero: mode " + std::to_string(m) +
                                        " would amplify noise " + fmt(1.0 / jm) + "x)");
  }
  t_.resize(l, n_ring);
  const Eigen::Vector3d c = geometry.p_AE[ref];
  int col = 0;
  for (int e = 0; e < num_elements; ++e) {
    if (e == ref) continue;
    const Eigen::Vector3d d = geometry.p_AE[e] - c;
    const double gamma = std::atan2(d.y(), d.x());
    for (int i = 0; i < l; ++i) {
      const int m = i - num_modes;
      // j^m J_m: j^m = exp(j pi m / 2).
      const std::complex<double> jm = std::polar(1.0, 0.5 * 3.14159265358979323846 * m) * bessel_(i);
      t_(i, col) = std::polar(1.0 / n_ring, m * gamma) / jm;
    }
    ++col;
  }
}

void forwardBackwardSmooth(const Eigen::MatrixXcd& B, int subarray_size, Eigen::MatrixXcd& out) {
  const int l = static_cast<int>(B.rows());
  const int s = subarray_size;
  const int p = l - s + 1;
  out.setZero();
  for (int q = 0; q < p; ++q) out += B.block(q, q, s, s);
  out *= 1.0 / p;
  // Backward: (X conj(F) X)(a, b) = conj(F(s-1-a, s-1-b)). Add in place over the upper triangle in
  // pairs so no temporary is needed.
  for (int a = 0; a < s; ++a) {
    for (int b = 0; b < s; ++b) {
      const int ra = s - 1 - a, rb = s - 1 - b;
      if (a * s + b > ra * s + rb) continue;  // handle each pair once
      const std::complex<double> f_ab = out(a, b), f_r = out(ra, rb);
      out(a, b) = 0.5 * (f_ab + std::conj(f_r));
      out(ra, rb) = 0.5 * (f_r + std::conj(f_ab));
    }
  }
}

}  // namespace leash::aoa
