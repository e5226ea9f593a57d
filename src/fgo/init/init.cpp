// Automatic initialisation (docs/fgo.md "Initialisation"): standstill leveling, or velocity,
// heading and tilt from a fit over the first fixes when the start is in motion.
#include "plnav/fgo/init.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>

#include "init_detail.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/rotation.hpp"

namespace plnav::fgo {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Eigen::Quaterniond q_eb_from_rpy(const Eigen::Vector3d& rpy_deg, const Eigen::Vector3d& p) {
  const Eigen::Matrix3d R_en = rot_ned_from_ecef(llh_from_ecef(p)).transpose();
  return Eigen::Quaterniond(R_en * rotation_from_rpy_deg(rpy_deg)).normalized();
}

Eigen::Vector3d rpy_deg_from_q_eb(const Eigen::Quaterniond& q, const Eigen::Vector3d& p) {
  return rpy_deg_from_rotation(rot_ned_from_ecef(llh_from_ecef(p)) * q.toRotationMatrix());
}

namespace {

/// Weighted least-squares polynomial (degree 1 or 2) per ENU axis over the first fixes, about t0.
struct MotionFit {
  int n = 0;
  int left_out = 0;  ///< fixes left out as position jumps (kJumpChi2Drop)
  double span_s = 0.0;
  Vector3d p_enu_m = Vector3d::Zero(), v_enu_m_s = Vector3d::Zero(),
           a_enu_m_s2 = Vector3d::Zero();  // at t0
  Vector3d sigma_p_m = Vector3d::Zero(), sigma_v_m_s = Vector3d::Zero(),
           sigma_a_m_s2 = Vector3d::Zero();
};

/// A fix is a position jump when leaving it out lowers the horizontal chi-square of the fit by
/// more than this (times the reduced chi-square of the rest, when above 1): 16.2 is the
/// chi-square (2 dof) exceeded with probability 3e-4, a "4 sigma" 2-D point. It is left out and
/// the test repeated. Trying each fix (not the largest residual) keeps a jump from hiding by
/// pulling the fit towards itself, which it does with the few fixes of a start.
constexpr double kJumpChi2Drop = 16.2;
/// Prior sigma of a heading nothing observes (static start without init.heading_deg): 60 deg
/// puts every heading within 3 sigma, yet keeps the batch well conditioned: with 180 deg the
/// LM crawled along the free yaw (a 60 s static record: 37 iterations, 14 with 60 deg).
constexpr double kLooseHeadingSigma_deg = 60.0;
/// Heading candidates whose robust spread exceeds this disagree: a warning.
constexpr double kHeadingSpreadWarn_rad = 10.0 * kDegToRad;

/// Weighted polynomial fit per ENU axis of the fixes use[] about t0 (p = 2 or 3 parameters).
/// Returns the horizontal chi-square of the residuals.
double solve_fit(const std::vector<PositionFix>& fixes, const std::vector<size_t>& use, double t0,
                 const EnuFrame& enu, int p, MotionFit& m) {
  const Matrix3d R = enu.rot_enu_ecef();
  const int n = static_cast<int>(use.size());
  double chi2_h = 0.0;
  for (int ax = 0; ax < 3; ++ax) {
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd y(n), w(n);
    for (int k = 0; k < n; ++k) {
      const PositionFix& f = fixes[use[k]];
      for (int j = 0; j < p; ++j)
        A(k, j) = std::pow(f.t_s - t0, j);
      y[k] = enu.enu_from_ecef(f.p_ant_ecef_m)[ax];
      w[k] = 1.0 / (R * f.cov_ecef_m2 * R.transpose())(ax, ax);
    }
    const Eigen::MatrixXd N_inv = (A.transpose() * w.asDiagonal() * A).inverse();
    const Eigen::VectorXd x = N_inv * A.transpose() * w.asDiagonal() * y;
    const double chi2 = (y - A * x).cwiseAbs2().dot(w);
    if (ax < 2) chi2_h += chi2;
    // chi2/dof, but never below 1: few degrees of freedom make the residual estimate itself
    // noisy; a model misfit (a turn) makes it larger.
    const double scale = n > p ? std::max(chi2 / (n - p), 1.0) : 1.0;
    m.p_enu_m[ax] = x[0];
    m.v_enu_m_s[ax] = x[1];
    m.sigma_p_m[ax] = std::sqrt(scale * N_inv(0, 0));
    m.sigma_v_m_s[ax] = std::sqrt(scale * N_inv(1, 1));
    m.a_enu_m_s2[ax] = p == 3 ? 2.0 * x[2] : 0.0;
    m.sigma_a_m_s2[ax] = p == 3 ? 2.0 * std::sqrt(scale * N_inv(2, 2)) : 0.0;
  }
  return chi2_h;
}

/// Fits the fixes within window_s of fix f0 (at least min_fixes of them); a quadratic when
/// quadratic is set and there are >= 4 fixes (one spare degree of freedom), else a line. Each
/// fix weighs 1/(its stated variance per ENU axis), so a down-weighted (chi2-flagged) fix counts
/// with its weight; the parameter covariance is scaled by the residual chi2/dof when above 1.
/// Position jumps (kJumpChi2Drop) are left out while a spare degree of freedom remains.
MotionFit fit_motion(const std::vector<PositionFix>& fixes, size_t f0, const EnuFrame& enu,
                     double window_s, size_t min_fixes, bool quadratic) {
  size_t end = f0;
  while (end < fixes.size() &&
         (fixes[end].t_s <= fixes[f0].t_s + window_s + 1e-6 || end < f0 + min_fixes))
    ++end;
  const double t0 = fixes[f0].t_s;
  std::vector<size_t> use;
  for (size_t k = f0; k < end; ++k)
    use.push_back(k);
  const int p = quadratic && use.size() >= 4 ? 3 : 2;
  MotionFit m;
  double chi2 = solve_fit(fixes, use, t0, enu, p, m);
  int left_out = 0;
  // At most a quarter of the fixes: beyond that there is no consensus to keep.
  const int max_left_out = static_cast<int>(use.size()) / 4;
  while (static_cast<int>(use.size()) >= p + 2 && left_out < max_left_out) {
    size_t best = 0;
    double best_chi2 = std::numeric_limits<double>::infinity();
    MotionFit best_fit, trial;
    for (size_t k = 0; k < use.size(); ++k) {
      std::vector<size_t> rest = use;
      rest.erase(rest.begin() + static_cast<long>(k));
      const double c = solve_fit(fixes, rest, t0, enu, p, trial);
      if (c < best_chi2) {
        best_chi2 = c;
        best = k;
        best_fit = trial;
      }
    }
    const int dof = 2 * (static_cast<int>(use.size()) - 1 - p);
    if (chi2 - best_chi2 <= kJumpChi2Drop * std::max(1.0, best_chi2 / dof)) break;
    use.erase(use.begin() + static_cast<long>(best));
    m = best_fit;
    chi2 = best_chi2;
    ++left_out;
  }
  m.left_out = left_out;
  m.n = static_cast<int>(use.size());
  m.span_s = fixes[use.back()].t_s - t0;
  return m;
}

Vector3d ned_from_enu(const Vector3d& e) {
  return Vector3d(e.y(), e.x(), -e.z());
}

}  // namespace

AutoInit auto_initialise(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                         const Vector3d& lever, const AutoInitOptions& opt,
                         const PriorSigmas& defaults) {
  if (imu.empty()) throw InputError("fuse: cannot initialise: no IMU samples");
  size_t f0 = 0;
  while (f0 < fixes.size() && fixes[f0].t_s < imu.front().t_s)
    ++f0;
  if (f0 + 1 >= fixes.size() || fixes[f0 + 1].t_s > imu.back().t_s)
    throw InputError("fuse: cannot initialise: fewer than two position epochs in the IMU span");
  const double t0 = fixes[f0].t_s;
  const detail::ImuWindowStats st = detail::imu_window_stats(imu, t0, opt.static_window_s);
  if (st.n == 0) throw InputError("fuse: cannot initialise: no IMU samples near the first fix");
  detail::check_gravity_direction(st.mean_accel_m_s2, opt);
  detail::check_yaw_mounting(imu, fixes, f0, opt);

  // A quiet IMU means constant velocity (or rest) for as long as it stays quiet: fit a line over
  // that span. Otherwise a quadratic over fit_window_s (the vehicle accelerates).
  const bool quiet = st.quiet(opt);
  double quiet_s = 0.0;
  while (quiet && quiet_s + opt.static_window_s <= opt.fit_window_s + 1e-9 &&
         detail::imu_window_stats(imu, t0 + quiet_s, opt.static_window_s).quiet(opt))
    quiet_s += opt.static_window_s;
  const EnuFrame enu(fixes[f0].p_ant_ecef_m);
  const MotionFit fit = quiet ? fit_motion(fixes, f0, enu, quiet_s, 2, false)
                              : fit_motion(fixes, f0, enu, opt.fit_window_s, 4, true);
  const Vector3d p_ant = enu.ecef_from_enu(fit.p_enu_m);
  const double g = normal_gravity_ecef(p_ant).norm();
  const double speed_h = fit.v_enu_m_s.head<2>().norm();
  const double sigma_vh = fit.sigma_v_m_s.head<2>().norm() / std::sqrt(2.0);
  const bool moving = speed_h > std::max(3.0 * sigma_vh, 0.5);

  AutoInit out;
  out.prior = defaults;
  out.prior.position_m = std::max(fit.sigma_p_m.maxCoeff(), 0.01);
  const Vector3d f_b = st.mean_accel_m_s2;
  Matrix3d R_nb;
  Vector3d v_ned = Vector3d::Zero();
  std::ostringstream d;
  d.precision(3);
  if (moving) {
    out.path = InitPath::kMoving;
    v_ned = ned_from_enu(fit.v_enu_m_s);
    const Vector3d f_n = ned_from_enu(fit.a_enu_m_s2) - Vector3d(0.0, 0.0, g);
    R_nb = detail::triad(f_b, f_n, v_ned);
    out.prior.velocity_m_s = std::max(fit.sigma_v_m_s.maxCoeff(), 0.02);
    out.prior.yaw_rad = std::max(2.0 * kDegToRad, std::atan2(sigma_vh, speed_h));
    const double sigma_a = fit.sigma_a_m_s2.head<2>().norm() / std::sqrt(2.0);
    out.prior.roll_pitch_rad = std::max(defaults.roll_pitch_rad, std::atan2(sigma_a, g));
    d << "moving start: velocity and heading from a " << (quiet ? "line" : "quadratic")
      << " fit of " << fit.n << " fixes over " << fit.span_s << " s (speed " << speed_h
      << " m/s, velocity sigma " << out.prior.velocity_m_s << " m/s, heading sigma "
      << out.prior.yaw_rad * kRadToDeg
      << " deg); roll/pitch from the specific force corrected for the fitted acceleration";
  } else {
    // No significant motion in the first fixes: level from the IMU; the heading from the later
    // fixes against the IMU dead-reckoned from rest (init_heading.cpp).
    const detail::StartHeading h =
        detail::start_heading(imu, fixes, f0, opt, quiet, quiet ? 0.0 : speed_h + 3.0 * sigma_vh);
    const double yaw = h.observable                     ? h.yaw_rad
                       : std::isfinite(opt.heading_deg) ? opt.heading_deg * kDegToRad
                                                        : 0.0;
    const Vector3d fwd(std::cos(yaw), std::sin(yaw), 0.0);
    R_nb = detail::triad(f_b, Vector3d(0.0, 0.0, -g), fwd);
    std::ostringstream hd;
    hd.precision(3);
    if (h.observable) {
      out.prior.yaw_rad = h.sigma_rad;
      hd << "heading from " << h.candidates
         << " fixes beyond init.min_displacement_m = " << opt.min_displacement_m << " m"
         << (h.imu_checked ? " checked against the IMU dead-reckoned from rest"
                           : " (displacement direction only: none agreed with the IMU dead "
                             "reckoning within 30 s of the rest)")
         << " (sigma " << h.sigma_rad * kRadToDeg << " deg, spread " << h.spread_rad * kRadToDeg
         << " deg";
      if (h.rejected > 0) hd << ", " << h.rejected << " fixes inconsistent with the IMU left out";
      hd << ")";
    } else {
      out.heading_observed = false;
      out.prior.yaw_rad =
          std::isfinite(opt.heading_deg) ? defaults.yaw_rad : kLooseHeadingSigma_deg * kDegToRad;
      hd << "heading not observable: the fixes never move init.min_displacement_m = "
         << opt.min_displacement_m << " m from the start (largest " << h.largest_move_m << " m";
      if (h.rejected > 0) hd << ", " << h.rejected << " jumps the IMU does not confirm";
      hd << "); heading "
         << (std::isfinite(opt.heading_deg)
                 ? "init.heading_deg = " + std::to_string(std::lround(opt.heading_deg)) +
                       " deg (sigma prior.yaw_deg)"
                 : "left loose (sigma " + std::to_string(std::lround(kLooseHeadingSigma_deg)) +
                       " deg; give init.heading_deg)");
      if (quiet) out.warnings.push_back("initialisation: " + hd.str());  // else: the one below
    }
    if (quiet) {
      out.path = h.observable ? InitPath::kStandstill : InitPath::kStatic;
      out.prior.velocity_m_s = std::max(0.1, speed_h);
      d << (h.observable ? "standstill" : "static start") << ": IMU quiet over "
        << std::max(h.rest_s, opt.static_window_s) << " s, leveled; zero velocity; " << hd.str();
    } else {
      out.path = InitPath::kUncertain;
      v_ned = ned_from_enu(fit.v_enu_m_s);
      out.prior.velocity_m_s = std::max(fit.sigma_v_m_s.maxCoeff(), speed_h) + 0.1;
      out.prior.roll_pitch_rad = std::max(defaults.roll_pitch_rad, 5.0 * kDegToRad);
      d << "uncertain start: the IMU is not at rest but the fixes show no significant motion "
           "(speed "
        << speed_h << " m/s, sigma " << sigma_vh << " m/s); leveled with a "
        << out.prior.roll_pitch_rad * kRadToDeg << " deg sigma; " << hd.str();
      out.warnings.push_back("initialisation: " + d.str());
    }
    // Candidates that disagree: a heading to check (the sigma already says so).
    if (h.observable && (h.spread_rad > kHeadingSpreadWarn_rad || h.rejected > h.candidates))
      out.warnings.push_back("initialisation: the heading candidates disagree: " + hd.str());
  }
  if (fit.left_out > 0) {
    std::ostringstream w;
    w << "initialisation: " << fit.left_out << " of the first " << fit.n + fit.left_out
      << " fixes do not fit the motion of the others (more than 4 sigma) and were left out "
         "(position jumps?)";
    out.warnings.push_back(w.str());
    d << "; " << fit.left_out << " fixes off the fit left out";
  }
  out.description = d.str();
  const Matrix3d R_en = rot_ned_from_ecef(llh_from_ecef(p_ant)).transpose();
  NavState& s = out.state;
  s.t_s = t0;
  s.q_eb = Eigen::Quaterniond(R_en * R_nb).normalized();
  s.p_ecef_m = p_ant - s.q_eb.toRotationMatrix() * lever;
  s.v_ecef_m_s = R_en * v_ned;
  return out;
}

NavState auto_initial_state(const std::vector<ImuSample>& imu,
                            const std::vector<PositionFix>& fixes, const Vector3d& lever,
                            const AutoInitOptions& opt) {
  return auto_initialise(imu, fixes, lever, opt).state;
}

}  // namespace plnav::fgo
