#include "fixed_lag_check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "../graph/tc_graph.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/median.hpp"

namespace plnav::fgo::detail {

long window_dof(const SlidingWindow& w) {
  const auto& nodes = w.nodes();
  long rows = 0;
  for (const WindowFactor& f : w.prior())
    rows += f.cost->num_residuals();
  for (size_t i = 0; i < nodes.size(); ++i)
    for (const WindowFactor& f : nodes[i]->factors) {
      bool present = true;  // as SlidingWindow::linearise: links of the newest node wait
      for (const auto& b : f.blocks)
        present = present && i + static_cast<size_t>(b.first) < nodes.size();
      if (present) rows += f.cost->num_residuals();
    }
  return rows - static_cast<long>(nodes.size()) * w.dim();
}

double epoch_position_var_m2(const std::vector<PseudorangeRow>& prs, const TightOptions& tight,
                             const Eigen::Vector3d& p_ant_ecef_m) {
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  int used = 0;
  for (const PseudorangeRow& r : prs) {
    if (bias_estimated(r, tight)) continue;
    ++used;
    const Eigen::Vector3d los = p_ant_ecef_m - r.tx_ecef_m;
    const double range_m = los.norm(), sigma_m = r.sigma_m;
    if (!(range_m > 0.0) || !(sigma_m > 0.0)) return -1.0;
    Eigen::Vector4d h;
    h << los / range_m, 1.0;
    N += h * h.transpose() / (sigma_m * sigma_m);
  }
  if (used < 4) return -1.0;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return -1.0;
  const Eigen::Matrix4d C = ldlt.solve(Eigen::Matrix4d::Identity());
  const double var_m2 = C.topLeftCorner<3, 3>().trace() / 3.0;
  return std::isfinite(var_m2) && var_m2 > 0.0 ? var_m2 : -1.0;
}

void JumpReach::fix(double t_s, double var_m2) {
  started_ = true;
  t_fix_s_ = t_s;
  var_fix_m2_ = var_m2;
  var_imu_m2_ = 0.0;
}

void JumpReach::link(const Eigen::Matrix<double, 9, 9>& cov, const Eigen::Matrix3d& R_eb) {
  const Eigen::Matrix3d P = R_eb * cov.block<3, 3>(6, 6) * R_eb.transpose();
  var_imu_m2_ += P.trace() / 3.0;
}

double JumpReach::var_m2(double t_s, double var_new_m2, const FgoOptions& opt) const {
  if (!started_) return -1.0;
  const double T = std::max(0.0, t_s - t_fix_s_);
  const double v = opt.prior.velocity_m_s * T;
  const double a = 0.5 * opt.prior.accel_bias_m_s2 * T * T;
  return var_fix_m2_ + var_imu_m2_ + v * v + a * a + var_new_m2;
}

void WindowConsistency::jump(double t_s, const Eigen::Vector3d& move_m, double var_m2,
                             SmootherReport& report) {
  if (!(var_m2 > 0.0)) return;
  const double d_m = move_m.norm(), sigma = d_m / std::sqrt(var_m2);
  report.window_jump_max_sigma = std::max(report.window_jump_max_sigma, sigma);
  if (!(sigma > kJumpSigma && d_m > kMinJump_m)) return;
  ++report.window_jumps;
  warn(t_s,
       fmt::format("the newest node moved {:.3g} m from its IMU prediction in one update, {:.3g} "
                   "sigma of what the IMU and the fixes allow (limits {} sigma and {} m)",
                   d_m, sigma, kJumpSigma, kMinJump_m),
       report);
}

void WindowConsistency::warn(double t_s, const std::string& what, SmootherReport& report) {
  ++report.window_inconsistent;
  ++report.trust_warnings;
  if (report.window_inconsistent <= 5)
    report.warnings.push_back("not trustworthy: fixed lag: at " +
                              GpsTime::from_seconds(t_s).to_string(1) + " " + what +
                              ": the estimate no longer explains the data (a divergence, an "
                              "unrepaired clock jump, or sigmas far too small)");
}

void WindowConsistency::add(double t_s, double cost, long dof, SmootherReport& report) {
  if (dof <= 0) return;
  const double chi2 = 2.0 * cost / static_cast<double>(dof);
  chi2_.push_back(chi2);
  report.window_chi2_max = std::max(report.window_chi2_max, chi2);
  if (!(chi2 > kMaxNormalisedChi2)) {
    run_ = 0;
    run_warned_ = false;
    return;
  }
  ++report.window_chi2_above;
  if (run_ == 0) run_start_s_ = t_s;
  ++run_;
  report.window_chi2_longest_run = std::max(report.window_chi2_longest_run, run_);
  if (run_warned_) return;  // one warning per run of inconsistent updates
  if (chi2 > kAbsurdWindowChi2) {
    run_warned_ = true;
    warn(run_start_s_,
         fmt::format("the window's normalised chi-square is {:.3g} at update {} of a run above {} "
                     "(limit for one update {:.0e})",
                     chi2, run_, kMaxNormalisedChi2, kAbsurdWindowChi2),
         report);
  } else if (run_ > persist_) {
    run_warned_ = true;
    warn(run_start_s_,
         fmt::format("the window's normalised chi-square has been above {} for {} consecutive "
                     "updates from here (more than solver.window_nodes = {})",
                     kMaxNormalisedChi2, run_, persist_),
         report);
  }
}

void WindowConsistency::finish(SmootherReport& report) const {
  if (chi2_.empty()) return;
  report.window_chi2_median = upper_median(chi2_);
}

}  // namespace plnav::fgo::detail
