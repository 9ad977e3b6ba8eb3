#pragma once
/// @file cv_filter.h
/// The paper's EKF: a constant-velocity model of the leader's ground position in the odometry frame O
/// (the model is linear, so the EKF is the Kalman filter), state x = (p_x, p_y, v_x, v_y) [m, m/s].
/// Process noise: white acceleration of spectral density q per axis [m^2/s^3], discretised exactly,
/// Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] per axis. Measurement: the leader's centre, H = [I2 0],
/// R = sigma^2 I2.
///
/// Coasting model (optional, setCoast): once the filter has gone coast_after_s without a fused measurement
/// (initFromPair or update), the prediction switches to a velocity that decays towards zero with time
/// constant tau [s] (integrated Ornstein-Uhlenbeck velocity, per axis dv = -v / tau dt + w, w white with the
/// same density q), discretised exactly with a = dt / tau, e = exp(-a):
///   F = [[1, tau (1 - e)], [0, e]],
///   Q = q [[tau^3 (2a - 3 + 4e - e^2) / 2, tau^2 (1 - e)^2 / 2], [tau^2 (1 - e)^2 / 2, tau (1 - e^2) / 2]],
/// so a hidden leader's predicted position stops about v tau beyond where the constant-velocity part left it,
/// and the covariance is that model's (consistent on it); before coast_after_s, and with tau = 0, the
/// constant-velocity model alone.

#include <Eigen/Core>

#include "leash/core/time.h"

namespace leash::tracking {

/// The constant-velocity filter.
class ConstantVelocityFilter {
 public:
  /// The exact discretisation of white acceleration with density q [m^2/s^3] over dt [s].
  static Eigen::Matrix4d processNoise(double dt_s, double q);
  /// The transition over dt [s].
  static Eigen::Matrix4d transition(double dt_s);
  /// The coasting model's exact process noise over dt [s] for density q and time constant tau_s > 0.
  static Eigen::Matrix4d decayProcessNoise(double dt_s, double q, double tau_s);
  /// The coasting model's transition over dt [s] for time constant tau_s > 0.
  static Eigen::Matrix4d decayTransition(double dt_s, double tau_s);

  /// Sets the coasting model: after coast_after_s [s] without a measurement the velocity decays with
  /// time constant tau_s [s]; tau_s = 0 (the default) keeps constant velocity. Throws
  /// std::invalid_argument for a negative or non-finite value.
  void setCoast(double coast_after_s, double tau_s);

  /// Starts from two positions z1 (at t1) and z2 (at t2 > t1) of std sigma_m [m] per axis: p = z2,
  /// v = (z2 - z1) / dt with their exact covariance (R, R/dt, 2R/dt^2), plus the velocity change white
  /// acceleration of density q makes within dt (q dt / 3). Throws std::invalid_argument if t2 <= t1.
  void initFromPair(const Eigen::Vector2d& z1, TimeNs t1_ns, const Eigen::Vector2d& z2, TimeNs t2_ns, double sigma_m,
                    double q);
  /// Advances the state to t_ns (no change if t_ns <= time()).
  void predict(TimeNs t_ns, double q);
  /// The state and covariance the filter would have at t_ns, without changing it.
  void predicted(TimeNs t_ns, double q, Eigen::Vector4d& x, Eigen::Matrix4d& P) const;
  /// Normalised innovation squared of measurement z with std sigma_m, against the current state.
  double nis(const Eigen::Vector2d& z, double sigma_m) const;
  /// Fuses the measurement z with std sigma_m (Joseph form).
  void update(const Eigen::Vector2d& z, double sigma_m);

  bool initialised() const { return initialised_; }  ///< initFromPair was called (and not reset)
  void reset() { initialised_ = false; }              ///< forgets the state
  const Eigen::Vector4d& x() const { return x_; }     ///< state (p_x, p_y, v_x, v_y) [m, m/s]
  const Eigen::Matrix4d& P() const { return P_; }     ///< covariance
  TimeNs time() const { return t_ns_; }               ///< time of the state
  TimeNs measuredTime() const { return measured_ns_; }  ///< time of the last initFromPair or update

 private:
  bool initialised_ = false;
  TimeNs t_ns_ = 0;
  TimeNs measured_ns_ = 0;
  double coast_after_s_ = 0.0;
  double tau_s_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Zero();
};

}  // namespace leash::tracking
