#pragma once
/// @file music.h
/// MUSIC building blocks (Schmidt 1986): the bearing grid, steering vectors, the noise subspace of a
/// Hermitian (eigen-decomposition) or non-Hermitian (SVD, left singular vectors) correlation matrix,
/// the pseudo-spectrum P(phi) = ||a||^2 / ||E_n^H a||^2 on the grid, and the sub-grid peak search.

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "leash/core/aoa_sensor.h"

namespace leash::aoa {

/// The coarse bearing grid phi_i = i * 2 pi / G, i = 0..G-1, with G = round(360 / step_deg) so the
/// step divides the circle exactly. Throws std::invalid_argument if step_deg is not in (0, 180].
class BearingGrid {
 public:
  explicit BearingGrid(double step_deg);
  int size() const { return size_; }
  double stepRad() const { return step_rad_; }
  double angle(int i) const { return i * step_rad_; }
  /// All grid bearings [rad, 0..2 pi).
  std::vector<double> anglesRad() const;

 private:
  int size_ = 1;
  double step_rad_ = 0;
};

/// Element-space manifold of the ring for phase measured against the reference element (what the
/// product front ends deliver): a_n(phi) = exp(j k (p_n - p_ref) . (cos phi, sin phi, 0)), which for
/// an ideal UCA is exp(j k r cos(phi - gamma_n)). Uses the actual element positions (ring order:
/// all indices but the reference, ascending); elevation is assumed zero.
class UcaManifold {
 public:
  UcaManifold(const ArrayGeometry& geometry, double carrier_frequency_hz);
  int size() const { return static_cast<int>(kx_.size()); }
  /// Writes a(phi) into `a` (already size()).
  void steering(double phi, Eigen::VectorXcd& a) const;

 private:
  Eigen::VectorXd kx_, ky_;
};

/// Centred virtual ULA (the phase-mode sub-array): v_i(phi) = exp(j (i - (S - 1) / 2) phi),
/// i = 0..S-1. Writes into `v` (already S).
void ulaSteering(double phi, Eigen::VectorXcd& v);

/// Noise subspace of a dim x dim correlation matrix for K sources: the eigenvectors of the dim - K
/// smallest eigenvalues (Hermitian input, SelfAdjointEigenSolver) or the left singular vectors of the
/// dim - K smallest singular values (non-Hermitian input, JacobiSVD). Preallocated for `dim`.
class NoiseSubspace {
 public:
  /// Throws std::invalid_argument unless 1 <= num_sources < dim.
  NoiseSubspace(int dim, int num_sources, bool hermitian);
  /// Decomposes `m` (dim x dim). Returns false (subspace unchanged) if m has a non-finite entry or is zero.
  bool compute(const Eigen::MatrixXcd& m);
  /// dim x (dim - K), orthonormal columns.
  const Eigen::MatrixXcd& basis() const { return en_; }
  /// dim x K, orthonormal columns spanning the complement of basis() (the signal subspace), so that
  /// ||E_n^H a||^2 = ||a||^2 - ||E_s^H a||^2.
  const Eigen::MatrixXcd& signalBasis() const { return es_; }
  /// Eigenvalues (ascending) or singular values (descending) of the last compute().
  Eigen::VectorXd values() const;

 private:
  int dim_, k_;
  bool hermitian_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig_;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd_;
  Eigen::MatrixXcd en_, es_;
};

/// ||E^H a||^2 / ||a||^2: 0 on the signal subspace, 1 orthogonal to it. `work` has E.cols() entries.
double musicCost(const Eigen::MatrixXcd& en, const Eigen::VectorXcd& a, Eigen::VectorXcd& work);

/// The MUSIC pseudo-spectrum on a grid: out_db[i] = 10 log10(a_norm2[i] / ||E^H A.col(i)||^2)
/// with the denominator floored at 1e-30 * a_norm2[i]. A is dim x G (grid steering vectors), `work`
/// must be (dim - K) x G and `out_db` G long (neither is resized).
void musicSpectrumDb(const Eigen::MatrixXcd& en, const Eigen::MatrixXcd& a_grid, const Eigen::VectorXd& a_norm2,
                     Eigen::MatrixXcd& work, std::vector<double>& out_db);

/// Index of the largest entry (the first one on ties); -1 for an empty vector.
int argmax(const std::vector<double>& v);

/// Grid indices of the strongest separated peaks of a circular spectrum (index G wraps to 0): first the
/// global maximum (argmax), then, in decreasing value, the local maxima (s[i] > s[i - 1] and
/// s[i] >= s[i + 1]) whose circular distance to every index already taken is at least
/// `min_separation_bins`. Writes at most `max_peaks` indices to `out` (which holds that many) and
/// returns how many; 0 for an empty spectrum. O(max_peaks G), no allocation.
int strongestSeparatedPeaks(const std::vector<double>& spectrum, int min_separation_bins, int max_peaks, int* out);

/// Golden-section search for the maximum of a unimodal f on [lo, hi], to an interval below `tol`.
/// Returns the argument. Used to refine a grid peak between its two neighbours: with a 1 deg grid and
/// tol = 1e-7 rad it takes ~36 evaluations.
template <class F>
double goldenSectionMaximize(F&& f, double lo, double hi, double tol) {
  constexpr double kInvPhi = 0.6180339887498949;
  double a = lo, b = hi;
  double c = b - kInvPhi * (b - a), d = a + kInvPhi * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc >= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kInvPhi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kInvPhi * (b - a);
      fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace leash::aoa
