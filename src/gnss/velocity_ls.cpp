/// @file velocity_ls.cpp
/// (Generalised) linear least squares for the antenna velocity and the relative clock drift.

#include "plnav/gnss/velocity_ls.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace plnav {
namespace {

/// Unwhitened rows y = H x + e, x = [v_ant, ḋ]: y_i = observed + constant − u·v_tx,
/// H_i = [−uᵀ, 1]; with the unit lines of sight and ranges. False on invalid input.
struct Rows {
  Eigen::MatrixXd H;
  Eigen::VectorXd y, sigma, range;
  Eigen::MatrixXd u;  // n x 3
};

bool make_rows(const std::vector<RangeRateRow>& obs, const Eigen::Vector3d& p, Rows& r) {
  const int n = static_cast<int>(obs.size());
  r.H.resize(n, 4), r.y.resize(n), r.sigma.resize(n), r.range.resize(n), r.u.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const RangeRateRow& o = obs[static_cast<size_t>(i)];
    const Eigen::Vector3d los = o.tx_ecef_m - p;
    const double range = los.norm();
    if (!(o.sigma_m_s > 0.0) || !std::isfinite(o.sigma_m_s) || !(range > 1e-3) ||
        !std::isfinite(range) || !o.tx_vel_m_s.allFinite() || !std::isfinite(o.observed_m_s) ||
        !std::isfinite(o.constant_m_s))
      return false;
    const Eigen::Vector3d u = los / range;
    r.u.row(i) = u.transpose();
    r.range[i] = range;
    r.sigma[i] = o.sigma_m_s;
    r.H.row(i) << -u.transpose(), 1.0;
    r.y[i] = o.observed_m_s + o.constant_m_s - u.dot(o.tx_vel_m_s);
  }
  return true;
}

/// GLS with the observation covariance C = L Lᵀ; false when singular.
bool solve_gls(const Rows& r, const Eigen::MatrixXd& C, VelocityFit& fit) {
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd Hw = llt.matrixL().solve(r.H);
  const Eigen::VectorXd yw = llt.matrixL().solve(r.y);
  const Eigen::Matrix4d N = Hw.transpose() * Hw;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
  const Eigen::Vector4d x = ldlt.solve(Hw.transpose() * yw);
  const Eigen::Matrix4d Q = ldlt.solve(Eigen::Matrix4d::Identity());
  if (!x.allFinite() || !Q.allFinite()) return false;
  fit.v_ant_ecef_m_s = x.head<3>();
  fit.clock_drift_m_s = x[3];
  fit.cov_v_ecef_m2_s2 = 0.5 * (Q.topLeftCorner<3, 3>() + Q.topLeftCorner<3, 3>().transpose());
  fit.chi2 = (Hw * x - yw).squaredNorm();
  return true;
}

}  // namespace

VelocityFit solve_velocity(const std::vector<RangeRateRow>& obs,
                           const Eigen::Vector3d& p_ant_ecef_m,
                           const Eigen::Matrix3d* cov_p_ant_ecef_m2) {
  VelocityFit fit;
  const int n = static_cast<int>(obs.size());
  if (n < 4) {
    fit.status = VelocityStatus::kTooFew;
    return fit;
  }
  Rows r;
  if (!p_ant_ecef_m.allFinite() || !make_rows(obs, p_ant_ecef_m, r)) return fit;
  Eigen::MatrixXd C = r.sigma.array().square().matrix().asDiagonal();
  if (!solve_gls(r, C, fit)) return fit;
  if (cov_p_ant_ecef_m2) {
    const Eigen::Matrix3d& P = *cov_p_ant_ecef_m2;
    if (!P.allFinite()) return fit;
    // g_i = −(I − u uᵀ)(v_tx − v_ant) / range at the first fit's velocity.
    Eigen::MatrixXd G(n, 3);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d u = r.u.row(i).transpose();
      const Eigen::Vector3d dv = obs[static_cast<size_t>(i)].tx_vel_m_s - fit.v_ant_ecef_m_s;
      G.row(i) = (-(dv - u * u.dot(dv)) / r.range[i]).transpose();
    }
    C += G * (0.5 * (P + P.transpose())) * G.transpose();
    if (!solve_gls(r, C, fit)) return fit;
  }
  fit.status = VelocityStatus::kOk;
  fit.used = n;
  return fit;
}

const char* to_string(VelocityStatus s) {
  switch (s) {
    case VelocityStatus::kOk:
      return "ok";
    case VelocityStatus::kTooFew:
      return "too_few";
    case VelocityStatus::kFailed:
      break;
  }
  return "failed";
}

}  // namespace plnav
