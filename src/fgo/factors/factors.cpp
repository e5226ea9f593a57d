#include "plnav/fgo/factors.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "plnav/core/constants.hpp"

namespace plnav::fgo {

using Eigen::Map;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::RowMajor;
using Eigen::Vector3d;
using so3::hat;

Eigen::Matrix<double, 4, 3> quat_plus_jacobian(const Quaterniond& q) {
  Eigen::Matrix<double, 4, 3> M;
  M.topRows<3>() = 0.5 * (q.w() * Matrix3d::Identity() + hat(q.vec()));
  M.row(3) = -0.5 * q.vec().transpose();
  return M;
}

namespace {

/// Rotation vector phi with Exp(phi) == q exactly, also for w < 0 (|phi| in [pi, 2 pi]). Unlike
/// so3::log_quat it does not switch to the shorter equivalent quaternion, so that Minus inverts
/// Plus for every representative: Plus(x, Minus(y, x)) == y, not -y.
Vector3d log_quat_same_sheet(const Quaterniond& q) {
  const Vector3d u = q.vec();
  const double s = u.norm();
  if (s > 1e-12) return (2.0 * std::atan2(s, q.w()) / s) * u;
  if (q.w() > 0.0) return 2.0 * u / q.w();
  // q = -1: a full turn about any axis.
  return Vector3d(2.0 * kPi, 0.0, 0.0);
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* out) const {
  Map<const Vector3d> p(x), dp(delta), dphi(delta + 3);
  Map<const Quaterniond> q(x + 3);
  Map<Vector3d> o_p(out);
  Map<Quaterniond> o_q(out + 3);
  o_p = p + dp;
  // No hemisphere flip: q and -q are the same rotation, and keeping the representative the
  // solver gave makes Plus(x, 0) == x hold for both (every residual is sign-invariant in q).
  o_q = (q * so3::exp_quat(dphi)).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Map<Eigen::Matrix<double, 7, 6, RowMajor>> J(jacobian);
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<4, 3>(3, 3) = quat_plus_jacobian(Map<const Quaterniond>(x + 3));
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* out) const {
  Map<const Quaterniond> qx(x + 3), qy(y + 3);
  Map<Vector3d> o_p(out), o_phi(out + 3);
  o_p = Map<const Vector3d>(y) - Map<const Vector3d>(x);
  o_phi = log_quat_same_sheet(qx.conjugate() * qy);
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Map<Eigen::Matrix<double, 6, 7, RowMajor>> J(jacobian);
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 4>(3, 3) = 4.0 * quat_plus_jacobian(Map<const Quaterniond>(x + 3)).transpose();
  return true;
}

Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& cov) {
  if (!cov.allFinite()) throw std::invalid_argument("covariance is not finite");
  const Eigen::MatrixXd sym = 0.5 * (cov + cov.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(sym);
  if (llt.info() != Eigen::Success ||
      (llt.matrixL().toDenseMatrix().diagonal().array() <= 0.0).any())
    throw std::invalid_argument("covariance is not positive definite");
  const Eigen::MatrixXd Linv =
      llt.matrixL().solve(Eigen::MatrixXd::Identity(cov.rows(), cov.cols()));
  if (!Linv.allFinite()) throw std::invalid_argument("covariance is not positive definite");
  return Linv;  // S = L^-1: S^T S = (L L^T)^-1
}

// ---------------------------------------------------------------------------------------------
ImuFactor::ImuFactor(std::shared_ptr<const Preintegration> preint, const Vector3d& g,
                     const Vector3d& omega)
    : pre_(std::move(preint)), g_(g), omega_(omega) {
  if (!(pre_->dt_s() > 0.0)) throw std::invalid_argument("IMU factor over an empty interval");
  sqrt_info_ = sqrt_information(pre_->covariance());
}

bool ImuFactor::Evaluate(double const* const* x, double* residuals, double** jac) const {
  Map<const Vector3d> p_i(x[0]), v_i(x[1]), bg(x[1] + 3), ba(x[1] + 6);
  Map<const Vector3d> p_j(x[2]), v_j(x[3]);
  Map<const Quaterniond> q_i(x[0] + 3), q_j(x[2] + 3);
  const Preintegration& P = *pre_;
  const double T = P.dt_s();
  const Matrix3d Ri = q_i.toRotationMatrix(), Rj = q_j.toRotationMatrix();
  const Matrix3d RiT = Ri.transpose();

  const Vector3d dbg = bg - P.bg_lin_rad_s();
  const Matrix3d dR = P.corrected_delta_R(bg);
  const Vector3d dv = P.corrected_delta_v(bg, ba), dp = P.corrected_delta_p(bg, ba);
  const Matrix3d E = so3::exp(omega_ * T);
  const Matrix3d Rerr = dR.transpose() * RiT * E * Rj;
  const Vector3d rR = so3::log(Rerr);
  const Vector3d w_b = RiT * omega_;
  const Vector3d dpij = p_j - p_i;
  const Vector3d uv = v_j - v_i - g_ * T + 2.0 * omega_.cross(dpij);
  const Vector3d S1 = T * dv - dp;
  const Vector3d rv = RiT * uv - dv + w_b.cross(S1);
  const Vector3d up = dpij - v_i * T - 0.5 * g_ * T * T + T * omega_.cross(dpij);
  const Vector3d rp = RiT * up - dp + w_b.cross(P.t3_m_s());

  Eigen::Matrix<double, 9, 1> r;
  r << rR, rv, rp;
  Map<Eigen::Matrix<double, 9, 1>> res(residuals);
  res = sqrt_info_ * r;
  if (!jac) return true;

  const Matrix3d JrInv = so3::right_jacobian_inv(rR);
  const Matrix3d W = hat(omega_), Wb = hat(w_b);
  const Matrix3d I = Matrix3d::Identity();
  if (jac[0]) {
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    J.block<3, 3>(0, 3) = -JrInv * Rj.transpose() * E.transpose() * Ri;
    J.block<3, 3>(3, 0) = -2.0 * RiT * W;
    J.block<3, 3>(3, 3) = hat(RiT * uv) - hat(S1) * Wb;
    J.block<3, 3>(6, 0) = -RiT * (I + T * W);
    J.block<3, 3>(6, 3) = hat(RiT * up) - hat(P.t3_m_s()) * Wb;
    J = sqrt_info_ * J;
    Map<Eigen::Matrix<double, 9, 7, RowMajor>> Ja(jac[0]);
    Ja.leftCols<3>() = J.leftCols<3>();
    Ja.rightCols<4>() = quat_ambient_jacobian(J.rightCols<3>(), q_i);
  }
  if (jac[1]) {
    Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Zero();
    J.block<3, 3>(0, 3) =
        -JrInv * Rerr.transpose() * so3::right_jacobian(P.dR_dbg() * dbg) * P.dR_dbg();
    J.block<3, 3>(3, 0) = -RiT;
    J.block<3, 3>(3, 3) = -P.dv_dbg() + Wb * (T * P.dv_dbg() - P.dp_dbg());
    J.block<3, 3>(3, 6) = -P.dv_dba() + Wb * (T * P.dv_dba() - P.dp_dba());
    J.block<3, 3>(6, 0) = -RiT * T;
    J.block<3, 3>(6, 3) = -P.dp_dbg();
    J.block<3, 3>(6, 6) = -P.dp_dba();
    Map<Eigen::Matrix<double, 9, 9, RowMajor>> jac_out(jac[1]);
    jac_out = sqrt_info_ * J;
  }
  if (jac[2]) {
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    J.block<3, 3>(0, 3) = JrInv;
    J.block<3, 3>(3, 0) = 2.0 * RiT * W;
    J.block<3, 3>(6, 0) = RiT * (I + T * W);
    J = sqrt_info_ * J;
    Map<Eigen::Matrix<double, 9, 7, RowMajor>> Ja(jac[2]);
    Ja.leftCols<3>() = J.leftCols<3>();
    Ja.rightCols<4>() = quat_ambient_jacobian(J.rightCols<3>(), q_j);
  }
  if (jac[3]) {
    Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Zero();
    J.block<3, 3>(3, 0) = RiT;
    Map<Eigen::Matrix<double, 9, 9, RowMajor>> jac_out(jac[3]);
    jac_out = sqrt_info_ * J;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
BiasRandomWalkFactor::BiasRandomWalkFactor(double dt_s, double sg, double sa) {
  if (!(dt_s > 0.0) || !(sg > 0.0) || !(sa > 0.0) || !std::isfinite(dt_s * sg * sa))
    throw std::invalid_argument("bias random walk needs dt > 0 and densities > 0");
  wg_ = 1.0 / (sg * std::sqrt(dt_s));
  wa_ = 1.0 / (sa * std::sqrt(dt_s));
}

bool BiasRandomWalkFactor::Evaluate(double const* const* x, double* residuals, double** jac) const {
  Map<const Eigen::Matrix<double, 6, 1>> bi(x[0] + 3), bj(x[1] + 3);
  Eigen::Matrix<double, 6, 1> w;
  w << wg_, wg_, wg_, wa_, wa_, wa_;
  Map<Eigen::Matrix<double, 6, 1>> res(residuals);
  res = w.cwiseProduct(bj - bi);
  for (int k = 0; k < 2; ++k) {
    if (!jac || !jac[k]) continue;
    Map<Eigen::Matrix<double, 6, 9, RowMajor>> J(jac[k]);
    J.setZero();
    J.rightCols<6>() = (k == 0 ? -1.0 : 1.0) * w.asDiagonal();
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
PositionFactor::PositionFactor(const Vector3d& meas, const Matrix3d& cov, const Vector3d& lever)
    : meas_(meas), lever_(lever), sqrt_info_(sqrt_information(cov)) {
  if (!meas.allFinite() || !lever.allFinite())
    throw std::invalid_argument("position factor: non-finite input");
}

bool PositionFactor::Evaluate(double const* const* x, double* residuals, double** jac) const {
  Map<const Vector3d> p(x[0]);
  Map<const Quaterniond> q(x[0] + 3);
  const Matrix3d R = q.toRotationMatrix();
  Map<Vector3d> res(residuals);
  res = sqrt_info_ * (p + R * lever_ - meas_);
  if (jac && jac[0]) {
    Map<Eigen::Matrix<double, 3, 7, RowMajor>> J(jac[0]);
    J.leftCols<3>() = sqrt_info_;
    J.rightCols<4>() = quat_ambient_jacobian(-sqrt_info_ * R * hat(lever_), q);
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
VelocityFactor::VelocityFactor(const Vector3d& meas, const Matrix3d& cov, const Vector3d& lever,
                               const Vector3d& omega_b)
    : meas_(meas), lever_velocity_b_(omega_b.cross(lever)), sqrt_info_(sqrt_information(cov)) {
  if (!meas.allFinite() || !lever_velocity_b_.allFinite())
    throw std::invalid_argument("velocity factor: non-finite input");
}

bool VelocityFactor::Evaluate(double const* const* x, double* residuals, double** jac) const {
  Map<const Quaterniond> q(x[0] + 3);
  Map<const Vector3d> v(x[1]);
  const Matrix3d R = q.toRotationMatrix();
  Map<Vector3d> res(residuals);
  res = sqrt_info_ * (v + R * lever_velocity_b_ - meas_);
  if (!jac) return true;
  if (jac[0]) {
    // d(R a)/d(dphi) = −R hat(a) for R <- R Exp(dphi); no dependence on the position.
    Map<Eigen::Matrix<double, 3, 7, RowMajor>> J(jac[0]);
    J.leftCols<3>().setZero();
    J.rightCols<4>() = quat_ambient_jacobian(-sqrt_info_ * R * hat(lever_velocity_b_), q);
  }
  if (jac[1]) {
    Map<Eigen::Matrix<double, 3, 9, RowMajor>> J(jac[1]);
    J.setZero();
    J.leftCols<3>() = sqrt_info_;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
PriorFactor::PriorFactor(const double* pose0, const double* motion0,
                         const Eigen::Matrix<double, 15, 15>& cov)
    : pose0_(Map<const Eigen::Matrix<double, 7, 1>>(pose0)),
      motion0_(Map<const Eigen::Matrix<double, 9, 1>>(motion0)),
      sqrt_info_(sqrt_information(cov)) {}

bool PriorFactor::Evaluate(double const* const* x, double* residuals, double** jac) const {
  Map<const Vector3d> p(x[0]);
  Map<const Quaterniond> q(x[0] + 3);
  const Quaterniond q0(pose0_[6], pose0_[3], pose0_[4], pose0_[5]);
  const Vector3d rphi = so3::log_quat(q0.conjugate() * q);
  Eigen::Matrix<double, 15, 1> r;
  r.head<3>() = p - pose0_.head<3>();
  r.segment<3>(3) = rphi;
  r.tail<9>() = Map<const Eigen::Matrix<double, 9, 1>>(x[1]) - motion0_;
  Map<Eigen::Matrix<double, 15, 1>> res(residuals);
  res = sqrt_info_ * r;
  if (!jac) return true;
  if (jac[0]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(3, 3) = so3::right_jacobian_inv(rphi);
    J = sqrt_info_ * J;
    Map<Eigen::Matrix<double, 15, 7, RowMajor>> Ja(jac[0]);
    Ja.leftCols<3>() = J.leftCols<3>();
    Ja.rightCols<4>() = quat_ambient_jacobian(J.rightCols<3>(), q);
  }
  if (jac[1]) {
    Map<Eigen::Matrix<double, 15, 9, RowMajor>> jac_out(jac[1]);
    jac_out = sqrt_info_.rightCols<9>();
  }
  return true;
}

}  // namespace plnav::fgo
