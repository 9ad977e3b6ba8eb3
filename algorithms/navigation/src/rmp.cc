#include "leash/navigation/rmp.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace leash::navigation {

template <int N>
Eigen::Matrix<double, N, N> pseudoInverse(const Eigen::Matrix<double, N, N>& A, double relative_tolerance) {
  using Matrix = Eigen::Matrix<double, N, N>;
  if constexpr (N == 1) {
    Matrix out;
    out(0, 0) = A(0, 0) > 0.0 ? 1.0 / A(0, 0) : 0.0;
    return out;
  } else {
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(A);
    const auto& lambda = eig.eigenvalues();  // ascending
    const double largest = lambda(N - 1);
    Matrix out = Matrix::Zero();
    if (!(largest > 0.0)) return out;
    const double threshold = relative_tolerance * largest;
    for (int i = 0; i < N; ++i)
      if (lambda(i) > threshold) out += (1.0 / lambda(i)) * eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
    return out;
  }
}

template Eigen::Matrix<double, 1, 1> pseudoInverse<1>(const Eigen::Matrix<double, 1, 1>&, double);
template Eigen::Matrix<double, 2, 2> pseudoInverse<2>(const Eigen::Matrix<double, 2, 2>&, double);
template Eigen::Matrix<double, 3, 3> pseudoInverse<3>(const Eigen::Matrix<double, 3, 3>&, double);

double softNorm(double z, double c) { return z + c * std::log1p(std::exp(-2.0 * c * z)); }

}  // namespace leash::navigation
