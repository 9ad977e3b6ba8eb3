#include "leash/aoa/covariance.h"

#include <complex>

namespace leash::aoa {

void sampleCovariance(const Eigen::MatrixXcd& Y, Eigen::MatrixXcd& R) {
  const auto t = Y.cols();
  R.noalias() = Y * Y.adjoint();
  R *= 1.0 / static_cast<double>(t);
}

void cyclicCorrelation(const Eigen::MatrixXcd& Y, int lag, Eigen::MatrixXcd& C) {
  const auto t = Y.cols();
  if (t <= lag) {
    C.setZero();
    return;
  }
  const auto m = t - lag;
  C.noalias() = Y.leftCols(m) * Y.rightCols(m).adjoint();
  C *= 1.0 / static_cast<double>(m);
}

void maskedCorrelation(const Eigen::MatrixXcd& Y, const Eigen::MatrixXd& clean, int lag, Eigen::MatrixXcd& C) {
  const auto n = Y.rows(), t = Y.cols();
  if (t <= lag) {
    C.setZero();
    return;
  }
  const auto m = t - lag;
  for (Eigen::Index e = 0; e < n; ++e)
    for (Eigen::Index f = 0; f < n; ++f) {
      std::complex<double> sum = 0, all = 0;
      double pairs = 0;
      for (Eigen::Index j = 0; j < m; ++j) {
        const std::complex<double> p = Y(e, j) * std::conj(Y(f, j + lag));
        const double w = clean(e, j) * clean(f, j + lag);
        sum += w * p;
        pairs += w;
        all += p;
      }
      C(e, f) = pairs > 0 ? sum / pairs : all / static_cast<double>(m);
    }
  for (Eigen::Index e = 0; e < n; ++e)
    if (clean.row(e).sum() == 0) {
      C.row(e).setZero();
      C.col(e).setZero();
    }
}

}  // namespace leash::aoa
