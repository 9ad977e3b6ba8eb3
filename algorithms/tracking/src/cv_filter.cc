#include "leash/tracking/cv_filter.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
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

Eigen::Matrix4d ConstantVelocityFilter::decayTransition(double dt, double tau) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  const double e = std::exp(-dt / tau);
  F(0, 2) = F(1, 3) = tau * (1.0 - e);
  F(2, 2) = F(3, 3) = e;
  return F;
}

Eigen::Matrix4d ConstantVelocityFilter::decayProcessNoise(double dt, double q, double tau) {
  const double a = dt / tau;
  const double one_minus_e = -std::expm1(-a), e = 1.0 - one_minus_e;
  // 2a - 3 + 4e - e^2 = 2a - (1 - e)(3 - e) cancels for small a: its series there, 2a^3/3 - a^4/2 + a^5/5.
  const double pp = a < 1e-3 ? a * a * a * (2.0 / 3.0 - a / 2.0 + a * a / 5.0) : 2.0 * a - one_minus_e * (3.0 - e);
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = q * tau * tau * tau * pp / 2.0;
    Q(i, i + 2) = Q(i + 2, i) = q * tau * tau * one_minus_e * one_minus_e / 2.0;
    Q(i + 2, i + 2) = q * tau * one_minus_e * (1.0 + e) / 2.0;
  }
  return Q;
}

void ConstantVelocityFilter::setCoast(double coast_after_s, double tau_s) {
  if (!std::isfinite(coast_after_s) || !std::isfinite(tau_s) || coast_after_s < 0.0 || tau_s < 0.0)
    throw std::invalid_argument("ConstantVelocityFilter::setCoast: expected finite times >= 0");
  coast_after_s_ = coast_after_s;
  tau_s_ = tau_s;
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
  measured_ns_ = t2_ns;
  initialised_ = true;
}

void ConstantVelocityFilter::predicted(TimeNs t_ns, double q, Eigen::Vector4d& x, Eigen::Matrix4d& P) const {
  x = x_;
  P = P_;
  if (t_ns <= t_ns_) return;
  // Constant velocity up to coast_after_s after the last measurement, the decaying velocity after it.
  const TimeNs split = tau_s_ > 0.0 ? std::clamp(measured_ns_ + secondsToNs(coast_after_s_), t_ns_, t_ns) : t_ns;
  if (split > t_ns_) {
    const double dt = nsToSeconds(split - t_ns_);
    const Eigen::Matrix4d F = transition(dt);
    x = F * x;
    P = F * P * F.transpose() + processNoise(dt, q);
  }
  if (t_ns > split) {
    const double dt = nsToSeconds(t_ns - split);
    const Eigen::Matrix4d F = decayTransition(dt, tau_s_);
    x = F * x;
    P = F * P * F.transpose() + decayProcessNoise(dt, q, tau_s_);
  }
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
  measured_ns_ = t_ns_;
}

}  // namespace leash::tracking
