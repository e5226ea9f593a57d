#include "plnav/imu/preintegration.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace plnav {

namespace {

using Matrix3d = Eigen::Matrix3d;

/// S <- A S A^T for the symmetric 9x9 covariance S with the sparse transition
///   A = [ G          0    0 ]
///       [ Fv         I    0 ]      (3x3 blocks: rotation, velocity, position)
///       [ h/2 Fv     h I  I ]
/// written blockwise: 10 products of 3x3 blocks instead of two dense 9x9 products. Only the
/// upper block triangle is formed; the off-diagonal blocks below are copied as its transpose.
void propagate_covariance(Eigen::Matrix<double, 9, 9>& S, const Matrix3d& G, const Matrix3d& Fv,
                          double h) {
  const Matrix3d S00 = S.block<3, 3>(0, 0), S01 = S.block<3, 3>(0, 3);
  const Matrix3d S02 = S.block<3, 3>(0, 6), S11 = S.block<3, 3>(3, 3);
  const Matrix3d S12 = S.block<3, 3>(3, 6), S22 = S.block<3, 3>(6, 6);
  const double hh = 0.5 * h;
  // Block rows of A S: R0j = G S0j, R1j = Fv S0j + S1j, R2j = h/2 Fv S0j + h S1j + S2j.
  const Matrix3d R00 = G * S00, R01 = G * S01, R02 = G * S02;
  const Matrix3d U0 = Fv * S00, U1 = Fv * S01, U2 = Fv * S02;
  const Matrix3d R10 = U0 + S01.transpose(), R11 = U1 + S11, R12 = U2 + S12;
  const Matrix3d R20 = hh * U0 + h * S01.transpose() + S02.transpose();
  const Matrix3d R21 = hh * U1 + h * S11 + S12.transpose();
  const Matrix3d R22 = hh * U2 + h * S12 + S22;
  // (A S A^T)ij = Ri0 Aj0^T + Ri1 Aj1^T + Ri2 Aj2^T with the block rows of A above.
  const Matrix3d W0 = R00 * Fv.transpose(), W1 = R10 * Fv.transpose();
  const Matrix3d N00 = R00 * G.transpose();
  const Matrix3d N01 = W0 + R01;
  const Matrix3d N02 = hh * W0 + h * R01 + R02;
  const Matrix3d N11 = W1 + R11;
  const Matrix3d N12 = hh * W1 + h * R11 + R12;
  const Matrix3d N22 = hh * (R20 * Fv.transpose()) + h * R21 + R22;
  S.block<3, 3>(0, 0) = N00;
  S.block<3, 3>(0, 3) = N01;
  S.block<3, 3>(0, 6) = N02;
  S.block<3, 3>(3, 3) = N11;
  S.block<3, 3>(3, 6) = N12;
  S.block<3, 3>(6, 6) = N22;
  S.block<3, 3>(3, 0) = N01.transpose();
  S.block<3, 3>(6, 0) = N02.transpose();
  S.block<3, 3>(6, 3) = N12.transpose();
}

/// The four SO(3) matrices one step needs, Exp(phi), J_r(phi), Exp(phi/2) and J_r(phi/2), from
/// one sin/cos of |phi|/2 and one [phi]x^2 (the closed forms of so3::exp and
/// so3::right_jacobian with sin th = 2 s c, 1 - cos th = 2 s^2, 1 - c = s^2 / (1 + c)).
struct StepRotations {
  Matrix3d exp, jr, exp_half, jr_half;
};

StepRotations step_rotations(const Eigen::Vector3d& phi) {
  const double th2 = phi.squaredNorm();
  // Below this so3::right_jacobian(phi / 2) switches to its series: use the reference helpers
  // (rare: |phi| < 2e-6 rad).
  if (th2 < 4e-12)
    return {so3::exp(phi), so3::right_jacobian(phi), so3::exp(0.5 * phi),
            so3::right_jacobian(0.5 * phi)};
  const double th = std::sqrt(th2), th_h = 0.5 * th, th2_h = 0.25 * th2;
  const double s = std::sin(th_h), c = std::cos(th_h);
  const double sin_th = 2.0 * s * c, one_minus_cos = 2.0 * s * s;
  const double a = sin_th / th, b = one_minus_cos / th2, d = (th - sin_th) / (th2 * th);
  const double a_h = s / th_h, b_h = s * s / (1.0 + c) / th2_h, d_h = (th_h - s) / (th2_h * th_h);
  const Matrix3d K = so3::hat(phi);
  const Matrix3d K2 = K * K;
  const Matrix3d I = Matrix3d::Identity();
  return {I + a * K + b * K2, I - b * K + d * K2, I + (0.5 * a_h) * K + (0.25 * b_h) * K2,
          I - (0.5 * b_h) * K + (0.25 * d_h) * K2};
}

}  // namespace

Preintegration::Preintegration(const ImuNoise& noise, const Eigen::Vector3d& bg_lin_rad_s,
                               const Eigen::Vector3d& ba_lin_m_s2, bool keep_samples,
                               bool with_covariance)
    : gyro_var_(noise.gyro_noise_rad_s_sqrt_hz * noise.gyro_noise_rad_s_sqrt_hz),
      accel_var_(noise.accel_noise_m_s2_sqrt_hz * noise.accel_noise_m_s2_sqrt_hz),
      keep_samples_(keep_samples),
      with_covariance_(with_covariance),
      bg_lin_(bg_lin_rad_s),
      ba_lin_(ba_lin_m_s2) {
  reset();
}

void Preintegration::reset() {
  dt_ = 0.0;
  dR_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  t3_.setZero();
  s2_.setZero();
  dR_dbg_.setZero();
  dv_dbg_.setZero();
  dv_dba_.setZero();
  dp_dbg_.setZero();
  dp_dba_.setZero();
  cov_.setZero();
}

void Preintegration::integrate(double dt_s, const Eigen::Vector3d& gyro_rad_s,
                               const Eigen::Vector3d& accel_m_s2) {
  if (keep_samples_) samples_.push_back({dt_s, gyro_rad_s, accel_m_s2});
  step(dt_s, gyro_rad_s, accel_m_s2);
}

void Preintegration::repropagate(const Eigen::Vector3d& bg_lin_rad_s,
                                 const Eigen::Vector3d& ba_lin_m_s2) {
  if (samples_.empty()) return;
  bg_lin_ = bg_lin_rad_s;
  ba_lin_ = ba_lin_m_s2;
  reset();
  for (const Sample& s : samples_)
    step(s.dt, s.w, s.f);
}

void Preintegration::step(double h, const Eigen::Vector3d& w_raw, const Eigen::Vector3d& f_raw) {
  const Eigen::Vector3d w = w_raw - bg_lin_;
  const Eigen::Vector3d a = f_raw - ba_lin_;
  const Eigen::Vector3d phi = w * h;
  const StepRotations rot = step_rotations(phi);
  const Eigen::Matrix3d& dRk = rot.exp;
  const Eigen::Matrix3d& Jr = rot.jr;
  // The specific force is rotated with the attitude at the middle of the step: Forster's
  // start-of-step attitude leaves an O(h) error (a tilt of omega h / 2 while turning).
  const Eigen::Matrix3d& Eh = rot.exp_half;
  const Eigen::Matrix3d Rh = dR_ * Eh;
  const Eigen::Vector3d Ra = Rh * a;
  const Eigen::Matrix3d Ra_hat = Rh * so3::hat(a);
  const double h2 = h * h;

  // Covariance (Forster eq. 62), right-perturbation error state (dphi, dv, dp); the rotation
  // error at mid-step is Eh^T dphi.
  if (with_covariance_) {
    propagate_covariance(cov_, dRk.transpose(), -h * (Ra_hat * Eh.transpose()), h);
    // Discrete noise of one sample: variance = density^2 / h, times h^2 (h^3/2, h^4/4) from
    // the noise input matrix. dR is orthonormal, so the accel noise is isotropic in b_i.
    cov_.block<3, 3>(0, 0).noalias() += (gyro_var_ * h) * (Jr * Jr.transpose());
    const double qv = accel_var_ * h, qvp = 0.5 * h * qv, qp = 0.25 * h * h * qv;
    for (int i = 0; i < 3; ++i) {
      cov_(3 + i, 3 + i) += qv;
      cov_(3 + i, 6 + i) += qvp;
      cov_(6 + i, 3 + i) += qvp;
      cov_(6 + i, 6 + i) += qp;
    }
  }

  // Bias Jacobians (Forster appendix B, with the mid-step attitude), all from the previous step.
  const Eigen::Matrix3d dRh_dbg = Eh.transpose() * dR_dbg_ - 0.5 * h * rot.jr_half;
  const Eigen::Matrix3d dva_dbg = Ra_hat * dRh_dbg;
  dp_dba_ += dv_dba_ * h - 0.5 * Rh * h2;
  dp_dbg_ += dv_dbg_ * h - 0.5 * dva_dbg * h2;
  dv_dba_ -= Rh * h;
  dv_dbg_ -= dva_dbg * h;
  dR_dbg_ = dRk.transpose() * dR_dbg_ - Jr * h;

  // Increments; s2 = integral tau^2 dR f dtau for the Earth-rotation position term.
  const double t0 = dt_;
  s2_ += Ra * (t0 * t0 * h + t0 * h2 + h2 * h / 3.0);
  dp_ += dv_ * h + 0.5 * Ra * h2;
  dv_ += Ra * h;
  dR_ = dR_ * dRk;
  dt_ += h;
  // integral tau (T - tau) dR f = T * (T dv - dp) - s2   (T dv - dp = integral tau dR f).
  t3_ = dt_ * (dt_ * dv_ - dp_) - s2_;
}

Eigen::Matrix3d Preintegration::corrected_delta_R(const Eigen::Vector3d& bg) const {
  return dR_ * so3::exp(dR_dbg_ * (bg - bg_lin_));
}

Eigen::Vector3d Preintegration::corrected_delta_v(const Eigen::Vector3d& bg,
                                                  const Eigen::Vector3d& ba) const {
  return dv_ + dv_dbg_ * (bg - bg_lin_) + dv_dba_ * (ba - ba_lin_);
}

Eigen::Vector3d Preintegration::corrected_delta_p(const Eigen::Vector3d& bg,
                                                  const Eigen::Vector3d& ba) const {
  return dp_ + dp_dbg_ * (bg - bg_lin_) + dp_dba_ * (ba - ba_lin_);
}

EcefPva Preintegration::predict(const EcefPva& s, const Eigen::Vector3d& bg,
                                const Eigen::Vector3d& ba, const Eigen::Vector3d& g,
                                const Eigen::Vector3d& omega) const {
  const double T = dt_;
  const Eigen::Vector3d dv = corrected_delta_v(bg, ba);
  const Eigen::Vector3d dp = corrected_delta_p(bg, ba);
  EcefPva out;
  out.R_eb = so3::exp(-omega * T) * s.R_eb * corrected_delta_R(bg);
  // Position: (I + T [omega]x) d = k, d = p_j - p_i, solved exactly (3x3).
  const Eigen::Vector3d k =
      s.v_ecef_m_s * T + 0.5 * g * T * T + s.R_eb * dp - omega.cross(s.R_eb * t3_);
  const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() + T * so3::hat(omega);
  const Eigen::Vector3d d = M.lu().solve(k);
  out.p_ecef_m = s.p_ecef_m + d;
  out.v_ecef_m_s = s.v_ecef_m_s + g * T - 2.0 * omega.cross(d) + s.R_eb * dv -
                   omega.cross(s.R_eb * (T * dv - dp));
  return out;
}

}  // namespace plnav
