#include "leash/tracking/cv_filter.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace leash::tracking {

Eigen::Matrix4d ConstantVelocityFilter::processNoise(double dt, double q) {
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  const double a = q * dt * dt * dt / 3.0, b = q * dt * dt / 2.0, c = q * dt;
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = a;
    Q(i, i + 2) = Q(i + 2, i) = b;
    Q(i + 2, i + 2) = c;
  }
  return Q;
}

Eigen::Matrix4d ConstantVelocityFilter::transition(double dt) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  return F;
}

void ConstantVelocityFilter::initFromPair(const Eigen::Vector2d& z1, TimeNs t1_ns, const Eigen::Vector2d& z2,
                                          TimeNs t2_ns, double sigma_m, double q) {
  if (t2_ns <= t1_ns) throw std::invalid_argument("ConstantVelocityFilter::initFromPair: t2 must be after t1");
  const double dt = nsToSeconds(t2_ns - t1_ns);
  const double r = sigma_m * sigma_m;
  x_ << z2, (z2 - z1) / dt;
  P_.setZero();
  for (int i = 0; i < 2; ++i) {
    P_(i, i) = r;
    P_(i, i + 2) = P_(i + 2, i) = r / dt;
    P_(i + 2, i + 2) = 2.0 * r / (dt * dt) + q * dt / 3.0;
  }
  t_ns_ = t2_ns;
  initialised_ = true;
}

void ConstantVelocityFilter::predicted(TimeNs t_ns, double q, Eigen::Vector4d& x, Eigen::Matrix4d& P) const {
  x = x_;
  P = P_;
  if (t_ns <= t_ns_) return;
  const double dt = nsToSeconds(t_ns - t_ns_);
  const Eigen::Matrix4d F = transition(dt);
  x = F * x_;
  P = F * P_ * F.transpose() + processNoise(dt, q);
}

void ConstantVelocityFilter::predict(TimeNs t_ns, double q) {
  if (t_ns <= t_ns_) return;
  predicted(t_ns, q, x_, P_);
  t_ns_ = t_ns;
}

double ConstantVelocityFilter::nis(const Eigen::Vector2d& z, double sigma_m) const {
  const Eigen::Vector2d nu = z - x_.head<2>();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + sigma_m * sigma_m * Eigen::Matrix2d::Identity();
  return nu.dot(S.ldlt().solve(nu));
}

void ConstantVelocityFilter::update(const Eigen::Vector2d& z, double sigma_m) {
  const Eigen::Matrix2d R = sigma_m * sigma_m * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
  x_ += K * (z - x_.head<2>());
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace leash::tracking
