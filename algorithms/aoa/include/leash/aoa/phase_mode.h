#pragma once
/// @file phase_mode.h
/// Phase-mode (beamspace) transform of a UCA and forward-backward spatial smoothing in beamspace
/// (Tewfik and Hong 1992; Wax and Sheinvald 1994; Mathews and Zoltowski, UCA-RB-MUSIC).
///
/// T = J^-1 F with F(m, n) = exp(j m gamma_n) / N and J = diag(j^m J_m(k r)), m = -M..M. By the
/// Jacobi-Anger expansion (T a(phi))_m = exp(j m phi) + aliasing from modes q = m (mod N), q != m,
/// scaled by J_q / J_m: the transformed manifold is (nearly) the Vandermonde vector of a virtual
/// uniform linear array, which allows spatial smoothing.

#include <Eigen/Core>

#include "leash/core/aoa_sensor.h"

namespace leash::aoa {

/// The L x N transform T (L = 2M + 1 modes, N ring elements) for one geometry and carrier.
class PhaseModeTransform {
 public:
  /// gamma_n = atan2 of ring element n relative to the reference element, r = the mean ring radius,
  /// k = 2 pi carrier / c. Throws ParamError("num_modes", ...) if 2M + 1 > N, if M > k r, or if
  /// |J_m(k r)| < min_bessel_magnitude for some |m| <= M (a mode near a Bessel zero, amplified by
  /// 1 / |J_m|); the message gives the numbers. Throws ParamError("num_modes", ...) for M < 1.
  PhaseModeTransform(const ArrayGeometry& geometry, double carrier_frequency_hz, int num_modes,
                     double min_bessel_magnitude);

  int numModes() const { return num_modes_; }  ///< M
  int size() const { return 2 * num_modes_ + 1; }  ///< L = 2M + 1
  double kr() const { return kr_; }              ///< k r of the ring
  /// T (L x N); row i is mode m = i - M.
  const Eigen::MatrixXcd& matrix() const { return t_; }
  /// J_m(k r) for row i (m = i - M).
  const Eigen::VectorXd& bessel() const { return bessel_; }

 private:
  int num_modes_ = 0;
  double kr_ = 0;
  Eigen::MatrixXcd t_;
  Eigen::VectorXd bessel_;
};

/// Forward-backward averaging of an L x L beamspace matrix over `L - S + 1` overlapping sub-arrays
/// of S modes: F = mean_p B[p : p + S, p : p + S], out = (F + X conj(F) X) / 2 with X the S x S
/// exchange matrix. The backward half is valid because the virtual ULA is centred (v_-m = conj(v_m)),
/// so X conj(v_sub) = v_sub up to a phase. Works for Hermitian and non-Hermitian (cyclic) B.
/// `out` must already be S x S.
void forwardBackwardSmooth(const Eigen::MatrixXcd& B, int subarray_size, Eigen::MatrixXcd& out);

}  // namespace leash::aoa
