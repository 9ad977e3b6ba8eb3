#include "leash/aoa/music.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"

namespace leash::aoa {

BearingGrid::BearingGrid(double step_deg) {
  if (!(step_deg > 0) || step_deg > 180)
    throw std::invalid_argument("BearingGrid: step_deg must be in (0, 180], got " + std::to_string(step_deg));
  size_ = std::max(2, static_cast<int>(std::lround(360.0 / step_deg)));
  step_rad_ = kTwoPi / size_;
}

std::vector<double> BearingGrid::anglesRad() const {
  std::vector<double> out(size_);
  for (int i = 0; i < size_; ++i) out[i] = angle(i);
  return out;
}

UcaManifold::UcaManifold(const ArrayGeometry& geometry, double carrier_frequency_hz) {
  const int ne = static_cast<int>(geometry.p_AE.size());
  const int ref = geometry.reference_element;
  if (ref < 0 || ref >= ne) throw std::invalid_argument("UcaManifold: reference_element is not an element index");
  const double k = kTwoPi * carrier_frequency_hz / kSpeedOfLight;
  kx_.resize(ne - 1);
  ky_.resize(ne - 1);
  int row = 0;
  for (int e = 0; e < ne; ++e) {
    if (e == ref) continue;
    const Eigen::Vector3d d = geometry.p_AE[e] - geometry.p_AE[ref];
    kx_(row) = k * d.x();
    ky_(row) = k * d.y();
    ++row;
  }
}

void UcaManifold::steering(double phi, Eigen::VectorXcd& a) const {
  const double c = std::cos(phi), s = std::sin(phi);
  for (int n = 0; n < kx_.size(); ++n) a(n) = std::polar(1.0, kx_(n) * c + ky_(n) * s);
}

void ulaSteering(double phi, Eigen::VectorXcd& v) {
  const int s = static_cast<int>(v.size());
  const double c0 = -0.5 * (s - 1);
  for (int i = 0; i < s; ++i) v(i) = std::polar(1.0, (c0 + i) * phi);
}

// The solvers are built in place (not assigned: Eigen's solvers leave their status uninitialised
// until the first compute(), and copying it is undefined behaviour); the unused one is 1 x 1.
NoiseSubspace::NoiseSubspace(int dim, int num_sources, bool hermitian)
    : dim_(dim),
      k_(num_sources),
      hermitian_(hermitian),
      eig_(hermitian ? std::max(dim, 1) : 1),
      svd_(hermitian ? 1 : std::max(dim, 1), hermitian ? 1 : std::max(dim, 1), Eigen::ComputeFullU) {
  if (num_sources < 1 || num_sources >= dim)
    throw std::invalid_argument("NoiseSubspace: need 1 <= num_sources < " + std::to_string(dim) + ", got " +
                                std::to_string(num_sources));
  en_ = Eigen::MatrixXcd::Zero(dim, dim - num_sources);
  for (int i = 0; i < dim - num_sources; ++i) en_(num_sources + i, i) = 1.0;
  es_ = Eigen::MatrixXcd::Zero(dim, num_sources);
  for (int i = 0; i < num_sources; ++i) es_(i, i) = 1.0;
}

bool NoiseSubspace::compute(const Eigen::MatrixXcd& m) {
  if (!m.allFinite()) return false;
  if (m.cwiseAbs2().sum() <= 0) return false;
  if (hermitian_) {
    eig_.compute(m, Eigen::ComputeEigenvectors);
    if (eig_.info() != Eigen::Success) return false;
    en_ = eig_.eigenvectors().leftCols(dim_ - k_);
    es_ = eig_.eigenvectors().rightCols(k_);
  } else {
    svd_.compute(m, Eigen::ComputeFullU);
    en_ = svd_.matrixU().rightCols(dim_ - k_);
    es_ = svd_.matrixU().leftCols(k_);
  }
  return true;
}

Eigen::VectorXd NoiseSubspace::values() const {
  return hermitian_ ? Eigen::VectorXd(eig_.eigenvalues()) : Eigen::VectorXd(svd_.singularValues());
}

double musicCost(const Eigen::MatrixXcd& en, const Eigen::VectorXcd& a, Eigen::VectorXcd& work) {
  work.noalias() = en.adjoint() * a;
  return work.squaredNorm() / a.squaredNorm();
}

void musicSpectrumDb(const Eigen::MatrixXcd& en, const Eigen::MatrixXcd& a_grid, const Eigen::VectorXd& a_norm2,
                     Eigen::MatrixXcd& work, std::vector<double>& out_db) {
  work.noalias() = en.adjoint() * a_grid;
  const int g = static_cast<int>(a_grid.cols());
  for (int i = 0; i < g; ++i) {
    const double den = std::max(work.col(i).squaredNorm(), 1e-30 * a_norm2(i));
    out_db[i] = 10.0 * std::log10(a_norm2(i) / den);
  }
}

int argmax(const std::vector<double>& v) {
  if (v.empty()) return -1;
  return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
}

int strongestSeparatedPeaks(const std::vector<double>& spectrum, int min_separation_bins, int max_peaks, int* out) {
  const int g = static_cast<int>(spectrum.size());
  if (g == 0 || max_peaks < 1) return 0;
  out[0] = argmax(spectrum);
  int count = 1;
  auto far_enough = [&](int i) {
    for (int k = 0; k < count; ++k) {
      const int d = std::abs(i - out[k]);
      if (std::min(d, g - d) < min_separation_bins) return false;
    }
    return true;
  };
  while (count < max_peaks) {
    int best = -1;
    for (int i = 0; i < g; ++i) {
      const double s = spectrum[i];
      if (!(s > spectrum[(i + g - 1) % g] && s >= spectrum[(i + 1) % g])) continue;
      if (best >= 0 && !(s > spectrum[best])) continue;
      if (far_enough(i)) best = i;
    }
    if (best < 0) break;
    out[count++] = best;
  }
  return count;
}

}  // namespace leash::aoa
