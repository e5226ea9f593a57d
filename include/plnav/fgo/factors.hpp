#pragma once
/// @file factors.hpp
/// Ceres residuals of the loosely coupled factor graph (DESIGN.md §4), all with analytic
/// Jacobians, whitened by the square-root information of their measurement.
///
/// Parameter blocks of one navigation state x_i:
///   pose   (7): [p_ecef_m (3), q_eb (4, Eigen order x y z w)]  on PoseManifold (tangent 6:
///               dp (m), dphi (rad) with R <- R Exp(dphi), a right perturbation in the body frame)
///   motion (9): [v_ecef_m_s (3), bg_rad_s (3), ba_m_s2 (3)]     Euclidean; biases FRD body.
/// Jacobians are returned w.r.t. the ambient parameters such that J_ambient * PlusJacobian equals
/// the Jacobian w.r.t. the tangent perturbation (what Ceres and ceres::GradientChecker use).

#include <memory>

#include <ceres/manifold.h>
#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "plnav/imu/preintegration.hpp"

namespace plnav::fgo {

inline constexpr int kPoseSize = 7;
inline constexpr int kPoseTangent = 6;
inline constexpr int kMotionSize = 9;

/// Position (Euclidean) x SO(3) unit quaternion with right perturbation:
/// Plus([p, q], [dp, dphi]) = [p + dp, q * Exp(dphi)].
class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// d(q * Exp(dphi))/d(dphi) at dphi = 0 (4x3, rows x y z w).
Eigen::Matrix<double, 4, 3> quat_plus_jacobian(const Eigen::Quaterniond& q);
/// Converts the Jacobian w.r.t. dphi (n x 3) to one w.r.t. the quaternion coefficients (n x 4)
/// with J4 * quat_plus_jacobian(q) = J3 (uses the pseudo-inverse 4 M^T of M).
template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, 4> quat_ambient_jacobian(
    const Eigen::MatrixBase<Derived>& J3, const Eigen::Quaterniond& q) {
  return 4.0 * J3 * quat_plus_jacobian(q).transpose();
}

/// Square-root information S (triangular, S^T S = cov^-1) of a symmetric positive-definite
/// covariance. Throws std::invalid_argument when cov is not positive definite or not finite.
Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& cov);

/// Preintegrated IMU factor between x_i and x_j, residual 9: (rotation, velocity, position) as
/// documented in preintegration.hpp, expressed in the body frame at t_i. Blocks: pose_i,
/// motion_i, pose_j, motion_j. gravity_ecef_m_s2 is normal gravity at (an estimate of) p_i;
/// omega_ie_ecef_rad_s the Earth rate, or zero to switch the Earth-rotation terms off.
class ImuFactor final : public ceres::SizedCostFunction<9, 7, 9, 7, 9> {
 public:
  ImuFactor(std::shared_ptr<const Preintegration> preint, const Eigen::Vector3d& gravity_ecef_m_s2,
            const Eigen::Vector3d& omega_ie_ecef_rad_s);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  const Preintegration& preintegration() const { return *pre_; }

 private:
  std::shared_ptr<const Preintegration> pre_;
  Eigen::Vector3d g_, omega_;
  Eigen::Matrix<double, 9, 9> sqrt_info_;
};

/// Bias random walk between x_i and x_j, residual 6: [bg_j - bg_i, ba_j - ba_i] with covariance
/// diag(sg^2, sa^2) * dt (densities rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz)). Blocks: motion_i, motion_j.
class BiasRandomWalkFactor final : public ceres::SizedCostFunction<6, 9, 9> {
 public:
  BiasRandomWalkFactor(double dt_s, double gyro_bias_rw_rad_s2_sqrt_hz,
                       double accel_bias_rw_m_s3_sqrt_hz);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double wg_, wa_;  // 1 / sigma
};

/// GNSS/PL antenna position, residual 3: S (p + R_eb l_ant^b - p_meas). Block: pose.
class PositionFactor final : public ceres::SizedCostFunction<3, 7> {
 public:
  PositionFactor(const Eigen::Vector3d& p_ant_ecef_m, const Eigen::Matrix3d& cov_ecef_m2,
                 const Eigen::Vector3d& lever_arm_frd_m);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d meas_, lever_;
  Eigen::Matrix3d sqrt_info_;
};

/// Antenna velocity (a per-epoch Doppler LS velocity, gnss/velocity_ls.hpp), residual 3:
/// S (v + R_eb (omega_b × l_ant^b) − v_meas), S^T S = cov^-1, with omega_b the body rate at the
/// epoch (data: the gyro minus the bias the preintegration started from, as the tightly coupled
/// range-rate factor, tc_factors.hpp). Blocks: pose (7), motion (9).
class VelocityFactor final : public ceres::SizedCostFunction<3, 7, 9> {
 public:
  VelocityFactor(const Eigen::Vector3d& v_ant_ecef_m_s, const Eigen::Matrix3d& cov_ecef_m2_s2,
                 const Eigen::Vector3d& lever_arm_frd_m, const Eigen::Vector3d& omega_b_rad_s);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d meas_, lever_velocity_b_;  // lever_velocity_b_ = omega_b × l_ant (FRD, m/s)
  Eigen::Matrix3d sqrt_info_;
};

/// Prior on one state, residual 15 in tangent order [dp, dphi, dv, dbg, dba]:
/// S [p - p0, Log(R0^T R), v - v0, bg - bg0, ba - ba0]. Blocks: pose, motion.
class PriorFactor final : public ceres::SizedCostFunction<15, 7, 9> {
 public:
  /// pose0, motion0: prior values in the block layouts above; cov: 15x15 in tangent order.
  PriorFactor(const double* pose0, const double* motion0, const Eigen::Matrix<double, 15, 15>& cov);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix<double, 7, 1> pose0_;
  Eigen::Matrix<double, 9, 1> motion0_;
  Eigen::Matrix<double, 15, 15> sqrt_info_;
};

}  // namespace plnav::fgo
