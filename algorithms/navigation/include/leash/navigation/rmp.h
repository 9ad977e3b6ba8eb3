#pragma once
/// @file rmp.h
/// Riemannian Motion Policies (Ratliff et al. 2018, "Riemannian Motion Policies"; the paper's "Local
/// Navigation" combines its four policies with them): a policy is a desired acceleration f with a
/// Riemannian metric A (symmetric positive semi-definite) that says in which directions f matters and
/// how much.
///
/// Operations (../shared/reference/rmp.md, "RMP algebra"):
/// - resolve (metric-weighted sum): A = sum A_i, f = pinv(A) sum A_i f_i;
/// - pull-back through a task map x = phi(q) with Jacobian J = dphi/dq and curvature term Jdot qdot:
///   A_q = J^T A J, f_q = pinv(A_q) J^T A (f - Jdot qdot).
/// Both are linear in the natural form (M = A, h = A f), so RmpSum adds policies (pulled back or not)
/// in that form and inverts once. Pseudo-inverses are of symmetric PSD matrices (pseudoInverse), so a
/// metric that ignores a direction leaves that direction's acceleration 0.
///
/// pseudoInverse (and so resolve) exists for dimensions 1, 2 and 3 (explicit instantiations in rmp.cc),
/// the spaces the planner uses: SO(2), R^2, R^3 and SE(2) as (x, y, yaw).

#include <vector>

#include <Eigen/Core>

namespace leash::navigation {

/// A policy on an N-dimensional space: acceleration f and metric A (symmetric PSD). Units are the
/// space's: [m/s^2] and [rad/s^2] for accelerations; A is a dimensionless weight.
template <int N>
struct Rmp {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  Vector f = Vector::Zero();  ///< desired acceleration
  Matrix A = Matrix::Zero();  ///< metric
};

/// Moore-Penrose pseudo-inverse of a symmetric PSD matrix, from its eigen-decomposition: eigenvalues at
/// or below `relative_tolerance` times the largest one (all of them when the largest is <= 0) count
/// as zero.
template <int N>
Eigen::Matrix<double, N, N> pseudoInverse(const Eigen::Matrix<double, N, N>& A, double relative_tolerance = 1e-12);

/// Policies accumulated in natural form (M = sum of metrics, h = sum of metric * acceleration), each
/// either on the space itself or pulled back from a task space; resolve() gives their metric-weighted
/// combination.
template <int N>
class RmpSum {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  /// Adds a policy on this space.
  void add(const Rmp<N>& rmp);
  /// Adds the pull-back of `rmp`, a policy on an M-dimensional task space x = phi(q), through the
  /// Jacobian J_x_q (M x N) with curvature term `Jdot_qdot` (dJ/dt * qdot, M-vector; zero for a
  /// constant Jacobian): M += J^T A J, h += J^T A (f - Jdot qdot).
  template <int M>
  void addPulledBack(const Rmp<M>& rmp, const Eigen::Matrix<double, M, N>& J_x_q,
                     const Eigen::Matrix<double, M, 1>& Jdot_qdot = Eigen::Matrix<double, M, 1>::Zero());
  /// Adds everything `other` holds.
  RmpSum& operator+=(const RmpSum& other) {
    M_ += other.M_;
    h_ += other.h_;
    return *this;
  }
  /// The combination: A = M, f = pinv(M) h.
  Rmp<N> resolve() const;
  /// Sum of the metrics so far.
  const Matrix& metric() const { return M_; }
  /// Sum of metric * acceleration so far.
  const Vector& force() const { return h_; }

 private:
  Matrix M_ = Matrix::Zero();
  Vector h_ = Vector::Zero();
};

/// The metric-weighted combination of `rmps` (A = sum A_i, f = pinv(A) sum A_i f_i); zero for none.
template <int N>
Rmp<N> resolve(const std::vector<Rmp<N>>& rmps);

/// The pull-back of a task-space policy through J_x_q with curvature term Jdot_qdot:
/// A_q = J^T A J, f_q = pinv(A_q) J^T A (f - Jdot qdot).
template <int M, int N>
Rmp<N> pullback(const Rmp<M>& rmp, const Eigen::Matrix<double, M, N>& J_x_q,
                const Eigen::Matrix<double, M, 1>& Jdot_qdot = Eigen::Matrix<double, M, 1>::Zero());

/// Soft normalisation s(v) = v / h(|v|) with h(z) = z + c log(1 + exp(-2 c z)): about v / |v| for
/// |v| >> c, linear (v / (c log 2)) near 0. `c` > 0 [the unit of v].
template <int N>
Eigen::Matrix<double, N, 1> softNormalize(const Eigen::Matrix<double, N, 1>& v, double c);

/// h(z) of softNormalize for z >= 0.
double softNorm(double z, double c);


template <int N>
void RmpSum<N>::add(const Rmp<N>& rmp) {
  M_ += rmp.A;
  h_ += rmp.A * rmp.f;
}

template <int N>
template <int M>
void RmpSum<N>::addPulledBack(const Rmp<M>& rmp, const Eigen::Matrix<double, M, N>& J_x_q,
                              const Eigen::Matrix<double, M, 1>& Jdot_qdot) {
  const Eigen::Matrix<double, N, M> JtA = J_x_q.transpose() * rmp.A;
  M_ += JtA * J_x_q;
  h_ += JtA * (rmp.f - Jdot_qdot);
}

template <int N>
Rmp<N> RmpSum<N>::resolve() const {
  Rmp<N> out;
  out.A = M_;
  out.f = pseudoInverse<N>(M_) * h_;
  return out;
}

template <int N>
Rmp<N> resolve(const std::vector<Rmp<N>>& rmps) {
  RmpSum<N> sum;
  for (const Rmp<N>& r : rmps) sum.add(r);
  return sum.resolve();
}

template <int M, int N>
Rmp<N> pullback(const Rmp<M>& rmp, const Eigen::Matrix<double, M, N>& J_x_q, const Eigen::Matrix<double, M, 1>& Jdot_qdot) {
  RmpSum<N> sum;
  sum.addPulledBack(rmp, J_x_q, Jdot_qdot);
  return sum.resolve();
}

template <int N>
Eigen::Matrix<double, N, 1> softNormalize(const Eigen::Matrix<double, N, 1>& v, double c) {
  return v / softNorm(v.norm(), c);
}

extern template Eigen::Matrix<double, 1, 1> pseudoInverse<1>(const Eigen::Matrix<double, 1, 1>&, double);
extern template Eigen::Matrix<double, 2, 2> pseudoInverse<2>(const Eigen::Matrix<double, 2, 2>&, double);
extern template Eigen::Matrix<double, 3, 3> pseudoInverse<3>(const Eigen::Matrix<double, 3, 3>&, double);

}  // namespace leash::navigation
