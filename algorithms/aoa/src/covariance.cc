#include "leash/aoa/covariance.h"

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

}  // namespace leash::aoa
