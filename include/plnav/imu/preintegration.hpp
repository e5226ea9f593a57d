#pragma once
/// @file preintegration.hpp
/// On-manifold IMU preintegration (Forster et al., IEEE T-RO 2017) for navigation states in
/// ECEF (WGS84), free of any solver type so it can be tested alone and reused by the batch and
/// fixed-lag smoothers (plnav/fgo).
///
/// Frames: b = FRD body at the start time t_i of the interval, e = ECEF. Samples are omega_ib^b
/// (rad/s) and specific force f^b (m/s^2). Preintegrated quantities (bias-corrected with the
/// linearisation biases bg_lin, ba_lin):
///   dR = prod Exp((w_k - bg) dt_k)                        (body b_j -> body b_i)
///   dv = sum dR_k (f_k - ba) dt_k                         (m/s, in b_i)
///   dp = sum dv_k dt_k + 1/2 dR_k (f_k - ba) dt_k^2       (m,   in b_i)
///   t3 = integral tau (T - tau) dR(tau) f(tau) dtau        (m s, in b_i; Earth-rotation term)
/// Navigation model in ECEF (rotating frame, omega = omega_ie e_z, g = normal gravity including
/// the centrifugal term, evaluated at p_i and held constant over the interval):
///   R_j = Exp(-omega T) R_i dR                                       (exact for constant omega)
///   v_j = v_i + g T - 2 omega x (p_j - p_i) + R_i dv - omega x R_i (T dv - dp)
///   p_j = p_i + v_i T + g T^2/2 - T omega x (p_j - p_i) + R_i dp - omega x R_i t3
/// i.e. Coriolis to first order in T (the mean velocity (p_j - p_i)/T) and the rotation of the
/// frame under the integrated specific force to first order in omega. The centrifugal term is
/// inside g, so it must not be added again. With omega = 0 this is Forster's model.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plnav/imu/imu_data.hpp"

namespace plnav {

namespace so3 {
/// Skew-symmetric matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d hat(const Eigen::Vector3d& v);
/// Exponential map: rotation vector (rad) -> rotation matrix.
Eigen::Matrix3d exp(const Eigen::Vector3d& phi_rad);
/// Logarithm: rotation matrix -> rotation vector (rad), |phi| <= pi.
Eigen::Vector3d log(const Eigen::Matrix3d& R);
/// Right Jacobian J_r(phi) of SO(3) and its inverse.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi_rad);
Eigen::Matrix3d right_jacobian_inv(const Eigen::Vector3d& phi_rad);
/// Rotation vector of a unit quaternion (rad), |phi| <= pi.
Eigen::Vector3d log_quat(const Eigen::Quaterniond& q);
/// Unit quaternion of a rotation vector (rad).
Eigen::Quaterniond exp_quat(const Eigen::Vector3d& phi_rad);
}  // namespace so3

/// Position, velocity and attitude of the body in ECEF.
struct EcefPva {
  Eigen::Matrix3d R_eb = Eigen::Matrix3d::Identity();  ///< FRD body -> ECEF.
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ecef_m_s = Eigen::Vector3d::Zero();
};

/// Preintegrated IMU measurements between two instants, with first-order bias Jacobians and the
/// propagated 9x9 covariance of the increments (order: rotation, velocity, position).
class Preintegration {
 public:
  /// noise: continuous-time white-noise densities (only gyro/accel noise are used here; the bias
  /// random walk belongs to the bias factor). bg_lin_rad_s, ba_lin_m_s2: bias linearisation
  /// point (FRD body). keep_samples: store the samples so repropagate() can run.
  /// with_covariance: propagate the 9x9 covariance (false: covariance() stays zero, for a caller
  /// that only predicts with the increments; a third less work per sample).
  Preintegration(const ImuNoise& noise, const Eigen::Vector3d& bg_lin_rad_s,
                 const Eigen::Vector3d& ba_lin_m_s2, bool keep_samples = true,
                 bool with_covariance = true);

  /// Adds one interval of dt_s (> 0) seconds over which angular rate gyro_rad_s (omega_ib^b)
  /// and specific force accel_m_s2 (FRD body) are held constant.
  void integrate(double dt_s, const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2);

  /// Re-integrates the stored samples about a new bias linearisation point (do this when the
  /// bias estimate moved too far for the first-order correction). No-op without kept samples.
  void repropagate(const Eigen::Vector3d& bg_lin_rad_s, const Eigen::Vector3d& ba_lin_m_s2);
  bool has_samples() const { return !samples_.empty(); }

  double dt_s() const { return dt_; }
  const Eigen::Matrix3d& delta_R() const { return dR_; }
  const Eigen::Vector3d& delta_v_m_s() const { return dv_; }
  const Eigen::Vector3d& delta_p_m() const { return dp_; }
  const Eigen::Vector3d& t3_m_s() const { return t3_; }
  const Eigen::Vector3d& bg_lin_rad_s() const { return bg_lin_; }
  const Eigen::Vector3d& ba_lin_m_s2() const { return ba_lin_; }
  /// Bias Jacobians d(dR)/d(bg) (rotation-vector units), d(dv)/d(bg, ba), d(dp)/d(bg, ba).
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  /// Covariance of (dphi [rad], dv [m/s], dp [m]) in b_i.
  const Eigen::Matrix<double, 9, 9>& covariance() const { return cov_; }

  /// First-order bias-corrected increments for biases bg, ba.
  Eigen::Matrix3d corrected_delta_R(const Eigen::Vector3d& bg_rad_s) const;
  Eigen::Vector3d corrected_delta_v(const Eigen::Vector3d& bg_rad_s,
                                    const Eigen::Vector3d& ba_m_s2) const;
  Eigen::Vector3d corrected_delta_p(const Eigen::Vector3d& bg_rad_s,
                                    const Eigen::Vector3d& ba_m_s2) const;

  /// State at t_j from the state at t_i by the navigation model above.
  /// gravity_ecef_m_s2: normal gravity at p_i; omega_ie_ecef_rad_s: Earth rate (zero to switch
  /// the Earth-rotation terms off).
  EcefPva predict(const EcefPva& at_i, const Eigen::Vector3d& bg_rad_s,
                  const Eigen::Vector3d& ba_m_s2, const Eigen::Vector3d& gravity_ecef_m_s2,
                  const Eigen::Vector3d& omega_ie_ecef_rad_s) const;

 private:
  struct Sample {
    double dt;
    Eigen::Vector3d w, f;
  };
  void reset();
  void step(double dt, const Eigen::Vector3d& w_raw, const Eigen::Vector3d& f_raw);

  double gyro_var_, accel_var_;  // continuous densities squared
  bool keep_samples_;
  bool with_covariance_;
  std::vector<Sample> samples_;
  Eigen::Vector3d bg_lin_, ba_lin_;
  double dt_ = 0.0;
  Eigen::Matrix3d dR_;
  Eigen::Vector3d dv_, dp_, t3_, s2_;
  Eigen::Matrix3d dR_dbg_, dv_dbg_, dv_dba_, dp_dbg_, dp_dba_;
  Eigen::Matrix<double, 9, 9> cov_;
};

}  // namespace plnav
