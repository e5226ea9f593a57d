#pragma once
/// @file velocity_ls.hpp
/// Per-epoch least-squares antenna velocity from range rates, single-differenced (rover − base)
/// or undifferenced (docs/fgo.md "Ablations": the LC baseline that uses the same Doppler as the
/// tight coupling).
///
/// Model of one range rate (m/s), the same as the tightly coupled range-rate factor
/// (RangeRateRow, tc_factors.hpp):
///   observed = u·(v_tx − v_ant) − constant + ḋ + e,   e ~ N(0, sigma²),
/// u the unit vector from the antenna position (fixed: the epoch's LS position) to the
/// transmitter (ECEF), v_tx the transmitter velocity (ECEF; 0 for a pseudolite), constant the
/// base side u_b·v_tx (static base) or c·(satellite clock drift) (undifferenced), ḋ the
/// (relative) receiver clock drift (m/s).
/// Unknowns: v_ant (ECEF, 3) and ḋ (1); one weighted linear least-squares solve.

#include <vector>

#include <Eigen/Core>

#include "plnav/gnss/signal_rows.hpp"

namespace plnav {

enum class VelocityStatus {
  kOk,
  kTooFew,  ///< Fewer than four range rates (no redundancy-free solution).
  kFailed,  ///< Non-finite input, a sigma <= 0, a transmitter at the antenna, or singular geometry.
};

/// The fit of one epoch.
struct VelocityFit {
  VelocityStatus status = VelocityStatus::kFailed;
  Eigen::Vector3d v_ant_ecef_m_s = Eigen::Vector3d::Zero();  ///< Antenna velocity, ECEF (m/s).
  /// Covariance of v_ant_ecef_m_s (m²/s²): the velocity block of (Hᵀ W H)⁻¹, W = diag(1/sigma²).
  Eigen::Matrix3d cov_v_ecef_m2_s2 = Eigen::Matrix3d::Identity();
  double clock_drift_m_s = 0.0;  ///< ḋ (m/s).
  int used = 0;                  ///< Range rates in the fit.
  /// Sum of squared whitened post-fit residuals; χ² with used − 4 degrees of freedom when the
  /// sigmas are right.
  double chi2 = 0.0;
  bool ok() const { return status == VelocityStatus::kOk; }
};

/// Solves v_ant and ḋ from obs at the antenna position p_ant_ecef_m (ECEF, m). The geometry is
/// singular when its reciprocal condition number (of the whitened normal matrix) is below 1e-12.
///
/// cov_p_ant_ecef_m2 (optional, ECEF m²): the covariance of p_ant_ecef_m. A position error δp
/// turns the line of sight and changes each modelled range rate by g·δp,
/// g = −(I − u uᵀ)(v_tx − v_ant)/range: negligible for satellites (range ~2e7 m), but for a
/// pseudolite 40 m away, 3 m/s and a 5 m position error it is ~0.4 m/s, ten times a Doppler sigma.
/// With it, the observations get the full covariance diag(sigma²) + G P Gᵀ (correlated through
/// the common δp), with g evaluated at the velocity of a first, diagonal-weight fit; the
/// returned covariance and χ² are those of that generalised least squares.
VelocityFit solve_velocity(const std::vector<RangeRateRow>& obs,
                           const Eigen::Vector3d& p_ant_ecef_m,
                           const Eigen::Matrix3d* cov_p_ant_ecef_m2 = nullptr);

/// "ok", "too_few", "failed": for counts and messages.
const char* to_string(VelocityStatus s);

}  // namespace plnav
