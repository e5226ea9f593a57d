#pragma once
/// @file fgo_stage.hpp
/// The runner's bridge to the fgo module: LS positions (with their covariances) and the IMU
/// samples of the recording in, the batch-smoothed antenna trajectory out.

#include <string>
#include <vector>

#include "plnav/exp/runner.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/io/flagged_epochs.hpp"

namespace plnav::exp {

/// The IMU's state at one truth point: its time (continuous GPS s), the IMU position and
/// velocity (ECEF, m, m/s) and the body attitude from its roll/pitch/yaw (deg, local level);
/// the start of `fgo.init: truth` and of tests that start from the truth.
fgo::NavState truth_nav_state(const TruthPoint& p);

/// True when e asks for FGO and the recording has what it needs (IMU samples).
bool fgo_available(const Experiment& e, const LoadedRecording& rec);

/// Runs the batch smoother on the LS positions (chi2_flagged epochs as e.chi2_flagged says);
/// returns antenna positions at every state epoch (including epochs without an LS position,
/// e.g. in a GNSS outage). summary gets one log line.
std::vector<TrajectoryPoint> run_fgo_stage(const Experiment& e, const LoadedRecording& rec,
                                           const LsRun& ls, std::string& summary);

/// The LS epochs with a position as position fixes (antenna, LS covariance); epochs flagged by
/// the χ² test used, skipped or down-weighted by `flagged` (counted into *counts when given),
/// exactly as read_positions treats the chi2_flagged rows of the same run's `plnav ls` CSV.
std::vector<fgo::PositionFix> ls_fixes(const LsRun& ls,
                                       FlaggedEpochs flagged = kDefaultFlaggedEpochs,
                                       FlaggedEpochCounts* counts = nullptr);

/// What the Doppler LS velocities of an LC+D run (run_lc_doppler_stage) gave.
struct VelocityCounts {
  long fixes = 0;       ///< Position fixes of the run.
  long velocities = 0;  ///< Fixes that got a velocity factor.
  long too_few = 0;     ///< Fixes whose epoch has fewer than four range rates.
  long failed = 0;      ///< Fixes whose velocity fit failed (VelocityStatus::kFailed).
};

/// The loosely coupled smoother of run_fgo_stage plus one velocity factor per fix whose epoch
/// has at least four single-differenced range rates (the TC's own measurement assembly,
/// tc_epochs with use_doppler on, sigma e.fgo.tight.doppler_sigma_m_s): the antenna velocity and
/// its covariance from plnav::solve_velocity at the fix's LS position (gnss/velocity_ls.hpp).
/// ls must come from run_least_squares(in, lo) with lo.keep_rows and a base. The results key
/// "lc_doppler" (docs/run.md "Ablations"). counts (optional) gets the velocity counts.
std::vector<TrajectoryPoint> run_lc_doppler_stage(const Experiment& e, const LoadedRecording& rec,
                                                  const LsInputs& in, const LsRunOptions& lo,
                                                  const LsRun& ls, std::string& summary,
                                                  VelocityCounts* counts = nullptr);

/// Post-fit consistency figures of a TC batch run (docs/fgo.md "Consistency checks").
struct TcDiagnostics {
  double pseudorange_chi2_per_factor = Metrics::kNaN;  ///< Σ r² / count, whitened, no loss.
  double range_rate_chi2_per_factor = Metrics::kNaN;
  long pseudorange_factors = 0, range_rate_factors = 0;
  /// Antenna position covariance (ENU at the antenna, m²) per returned trajectory point, from
  /// the batch covariance (FgoOptions::compute_covariance); empty when it failed.
  std::vector<Eigen::Matrix3d> p_ant_cov_enu_m2;
  /// The bias states of the run (fgo::TightResult::bias_names / bias_kinds) and, per node, its
  /// time (continuous GPS s) and clock/bias estimates (TightNodeInfo::bias_m in that order).
  std::vector<std::string> bias_names;
  std::vector<RowBias> bias_kinds;
  std::vector<double> node_t_s;
  std::vector<fgo::TightNodeInfo> nodes;
};

/// Warning text ("" when none) for a factor type whose χ²/dof exceeds kMaxConsistencyChi2:
/// its sigmas are over-confident.
inline constexpr double kMaxConsistencyChi2 = 5.0;
std::string consistency_warnings(const TcDiagnostics& d);

/// True when the tightly coupled smoother can run too (e.fgo.tc): single differences with a
/// base, undifferenced (TC-UD) without one.
bool tc_available(const Experiment& e, const LoadedRecording& rec);
/// The LS inputs of the recording (rover, base, nav, PL config).
LsInputs ls_inputs(const LoadedRecording& rec);
/// Runs the tightly coupled batch smoother on the pseudoranges the LS run (made with lo,
/// keep_rows) selected; same initialisation as run_fgo_stage. Antenna positions at every node.
/// below_4 (optional) gets the number of epochs with fewer than four signals. diagnostics
/// (optional): the batch covariance is computed and the consistency figures filled; their χ²/dof
/// and any consistency_warnings are appended to summary.
std::vector<TrajectoryPoint> run_tc_stage(const Experiment& e, const LoadedRecording& rec,
                                          const LsInputs& in, const LsRunOptions& lo,
                                          const LsRun& ls, std::string& summary,
                                          long* below_4 = nullptr,
                                          TcDiagnostics* diagnostics = nullptr);

}  // namespace plnav::exp
