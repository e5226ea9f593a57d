#pragma once
// Internal: the fixed-lag analogue of the batch's cost check (docs/fgo.md "Warnings"), shared by
// the loosely and tightly coupled fixed-lag smoothers. After each update the window's normalised
// chi-square 2·cost / (residuals − parameters) should be ~1 when the stated noise is right; a
// window that stays above kMaxNormalisedChi2 for longer than it holds nodes is not one bad epoch
// passing through (that leaves after window_nodes updates) but a state that no longer explains
// the data: a divergence. The second check (jump) compares each update's move of the newest
// node away from its IMU prediction with what the IMU and the fixes allow (docs/fgo.md
// "Fixed-lag consistency").
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/tight.hpp"
#include "window.hpp"

namespace plnav::fgo::detail {

/// One update far beyond any noise mismatch: a normalised chi-square of 1e4 is a 100-sigma
/// residual on every row of the window (a 1 ms clock jump left in the data gives ~1e5).
inline constexpr double kAbsurdWindowChi2 = 1e4;

/// The jump check: a move of the newest node from its IMU prediction beyond kJumpSigma of the
/// reach (JumpReach) and beyond kMinJump_m. A consistent move is at most the innovation, so
/// 5 sigma is a 3-D Gaussian tail of 1.7e-5 per update, and the reach overstates the
/// prediction's variance (clean runs: largest move 1.4 sigma, docs/fgo.md); a step that passes
/// the gate is pulled in partly by the robust loss (a 50 m step: 21 m, 7 sigma, in its first
/// update). 10 m so that centimetre fixes (RTK) whose sigma is too small by a factor of a few
/// do not make every decimetre a "jump".
inline constexpr double kJumpSigma = 5.0;
inline constexpr double kMinJump_m = 10.0;

/// How far the newest node may move from its IMU prediction in a consistent update (per-axis
/// variance, m^2). The move is K·(innovation), never more than the innovation, whose variance is
/// that of the prediction plus the new measurement's. The prediction's: the last fix's
/// variance (the window's position there is no worse), the IMU increments' position noise
/// since that fix (Preintegration::covariance, from solver noise densities), and a velocity
/// and an accelerometer-bias error of the prior's sigmas (solver.prior: the estimator's stated
/// uncertainty of a fresh state, an upper bound for a state the window has been estimating)
/// carried over the time T since the last fix: (sigma_v T)^2 + (sigma_ba T^2 / 2)^2.
class JumpReach {
 public:
  /// A node with a measurement at t_s of per-axis variance var_m2 (m^2).
  void fix(double t_s, double var_m2);
  /// An IMU link into the newest node: the position block (rows 6..8) of the increments'
  /// covariance rotated to ECEF by R_eb of the node it starts at.
  void link(const Eigen::Matrix<double, 9, 9>& cov, const Eigen::Matrix3d& R_eb);
  /// Variance of a consistent move at t_s, the new node's measurement variance var_new_m2
  /// included; < 0 before the first fix.
  double var_m2(double t_s, double var_new_m2, const FgoOptions& opt) const;

 private:
  bool started_ = false;
  double t_fix_s_ = 0.0, var_fix_m2_ = 0.0, var_imu_m2_ = 0.0;
};

/// Per-axis position variance (m^2) an LS fix from a tightly coupled epoch's pseudoranges would
/// have at p_ant_ecef_m (position + clock, the rows' sigma_m as the factors weight them): the
/// new node's measurement variance of the jump check. Rows with an estimated bias state
/// (bias_estimated: a system bias, a PL clock) are left out, conservatively: a PL row with its
/// own clock carries no position information within the epoch. < 0 with fewer than 4 such
/// pseudoranges or a singular geometry.
double epoch_position_var_m2(const std::vector<PseudorangeRow>& prs, const TightOptions& tight,
                             const Eigen::Vector3d& p_ant_ecef_m);

/// Residual rows (factors whose nodes are all in the window, and the prior terms) minus the
/// tangent parameters of the window's nodes: the degrees of freedom solve() saw.
long window_dof(const SlidingWindow& w);

/// Per-update check; fills the window_chi2_* fields and the trust warnings of report.
class WindowConsistency {
 public:
  explicit WindowConsistency(int window_nodes) : persist_(window_nodes) {}
  /// After a solved update at t_s: cost = report.final_cost, dof = window_dof().
  void add(double t_s, double cost, long dof, SmootherReport& report);
  /// After a solved update at t_s: the newest node's move from its IMU prediction (ECEF, m)
  /// against the reach variance (JumpReach::var_m2; no check when < 0).
  void jump(double t_s, const Eigen::Vector3d& move_m, double var_m2, SmootherReport& report);
  /// Median into the report.
  void finish(SmootherReport& report) const;

 private:
  void warn(double t_s, const std::string& what, SmootherReport& report);
  int persist_;
  long run_ = 0;
  double run_start_s_ = 0.0;  // the first update of the current run above the limit
  bool run_warned_ = false;
  std::vector<double> chi2_;
};

}  // namespace plnav::fgo::detail
