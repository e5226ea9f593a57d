#pragma once
/// @file smoother.hpp
/// Loosely coupled GNSS/PL + IMU factor-graph smoothers (DESIGN.md §4), GTSAM-like separation:
/// the inputs (IMU samples, antenna position fixes, an initial state, options) are plain data,
/// graph assembly (nodes, preintegration, factors) is shared, and two solvers run it:
///  - run_batch():     one Ceres problem over the whole recording (the paper's evaluation);
///  - FixedLagSmoother / run_fixed_lag(): a sliding window of the last N nodes; the oldest node
///    is marginalised into a linear prior (Schur complement), giving a causal estimate at each
///    node as a real-time system would.
/// Nodes sit at every position epoch inside the IMU span, plus extra nodes (without a position
/// factor) where two epochs are more than max_node_interval_s apart, so outages get states too.
///
/// Frames: states in ECEF (WGS84), body FRD, R_eb body -> ECEF; the state position is the IMU
/// (body origin); the antenna is at p + R_eb * lever_arm_frd_m. Time: continuous GPS seconds.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ceres/types.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plnav/core/constants.hpp"
#include "plnav/imu/imu_data.hpp"
#include "plnav/imu/preintegration.hpp"

namespace plnav::fgo {

/// One GNSS/PL antenna position with its covariance (ECEF, m^2).
struct PositionFix {
  double t_s = 0.0;  ///< Continuous GPS seconds.
  Eigen::Vector3d p_ant_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_ecef_m2 = Eigen::Matrix3d::Identity();
  /// Optional antenna velocity of the same epoch (e.g. a Doppler LS velocity,
  /// gnss/velocity_ls.hpp) with its covariance: a VelocityFactor on the node (fgo/factors.hpp).
  /// Used by run_batch; run_fixed_lag ignores it (docs/fgo.md "Velocity factors").
  bool has_velocity = false;
  Eigen::Vector3d v_ant_ecef_m_s = Eigen::Vector3d::Zero();        ///< ECEF (m/s).
  Eigen::Matrix3d cov_v_ecef_m2_s2 = Eigen::Matrix3d::Identity();  ///< ECEF (m²/s²).
};

/// Navigation state of the body (IMU) at one instant.
struct NavState {
  double t_s = 0.0;                                          ///< Continuous GPS seconds.
  Eigen::Quaterniond q_eb = Eigen::Quaterniond::Identity();  ///< FRD body -> ECEF.
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();        ///< IMU position, ECEF (m).
  Eigen::Vector3d v_ecef_m_s = Eigen::Vector3d::Zero();      ///< ECEF velocity (m/s).
  Eigen::Vector3d bg_rad_s = Eigen::Vector3d::Zero();        ///< Gyro bias, FRD (rad/s).
  Eigen::Vector3d ba_m_s2 = Eigen::Vector3d::Zero();         ///< Accel bias, FRD (m/s^2).
};

/// 1-sigma uncertainties of the initial state (the prior factor on x0). All must be > 0.
/// The docs/fgo.md defaults of the noise and prior keys, in the documented (data-sheet) unit
/// of the key: the one place they are written. documented_fuse_defaults() converts them to SI
/// once, so `plnav fuse` prints 2 deg for roll_pitch_deg, not a rounded SI literal's 1.99962.
struct FuseDefaults {
  static constexpr double kGyroArw_deg_sqrt_h = 0.3;
  static constexpr double kAccelVrw_m_s_sqrt_h = 0.1;
  static constexpr double kGyroBiasRw_deg_h_sqrt_h = 10.0;
  static constexpr double kAccelBiasRw_mg_sqrt_h = 0.1;
  static constexpr double kPriorPosition_m = 1.0;
  static constexpr double kPriorVelocity_m_s = 0.5;
  static constexpr double kPriorRollPitch_deg = 2.0;
  static constexpr double kPriorYaw_deg = 10.0;
  static constexpr double kPriorGyroBias_deg_h = 50.0;
  static constexpr double kPriorAccelBias_mg = 5.0;
};

/// Prior sigmas of the first state; the defaults are FuseDefaults' converted to SI.
struct PriorSigmas {
  double position_m = FuseDefaults::kPriorPosition_m;      ///< Each ECEF axis (m).
  double velocity_m_s = FuseDefaults::kPriorVelocity_m_s;  ///< Each ECEF axis (m/s).
  /// Body-frame tilt about x and y (rad).
  double roll_pitch_rad = FuseDefaults::kPriorRollPitch_deg * kDegToRad;
  double yaw_rad = FuseDefaults::kPriorYaw_deg * kDegToRad;  ///< About body z (rad).
  /// Each axis (rad/s).
  double gyro_bias_rad_s = imu_units::rad_s_from_deg_h(FuseDefaults::kPriorGyroBias_deg_h);
  /// Each axis (m/s^2).
  double accel_bias_m_s2 = imu_units::m_s2_from_mg(FuseDefaults::kPriorAccelBias_mg);
};

enum class RobustLoss { kNone, kHuber, kCauchy };

/// Everything the smoothers need besides the data. Validated by validate() (InputError).
struct FgoOptions {
  ImuNoise noise;                                             ///< SI densities, all > 0.
  Eigen::Vector3d lever_arm_frd_m = Eigen::Vector3d::Zero();  ///< IMU -> antenna, FRD (m).
  PriorSigmas prior;
  bool earth_rotation = true;  ///< false: drop the Earth-rotation terms from the IMU factor.
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 3.0;  ///< Robust-loss threshold on the whitened residual (sigma).
  /// Robust loss of the velocity factors (PositionFix::has_velocity) and its threshold on the
  /// norm of the whitened 3-vector residual; not a run-file key (plnav run's lc_doppler sets the
  /// TC's range-rate loss, docs/fgo.md "Velocity factors").
  RobustLoss velocity_loss = RobustLoss::kNone;
  double velocity_loss_scale = 3.0;
  /// Gross-outlier gate (docs/fgo.md "Outlier gate"): a fix whose Mahalanobis distance from the
  /// IMU prediction exceeds gate_sigma is not used (counted, warned). 0 disables the gate (the
  /// height plausibility check stays). The prediction's covariance grows with
  /// gate_accel_sigma_m_s2 (white acceleration error, m/s^2) over the time since the last fix.
  double gate_sigma = 10.0;
  double gate_accel_sigma_m_s2 = 1.0;
  double position_cov_scale = 1.0;   ///< Multiplies every position covariance (> 0).
  double max_node_interval_s = 1.0;  ///< Extra nodes where position epochs are further apart.
  double max_imu_gap_s = 0.05;       ///< IMU sample gaps above this are bridged and reported.
  double max_imu_gap_error_s = 5.0;  ///< IMU gaps above this are an error (InputError).
  int max_iterations = 30;           ///< Levenberg-Marquardt iterations (batch).
  /// LM stops when the relative cost decrease of a step is below this (batch / fixed-lag).
  double function_tolerance = 1e-10;
  double window_function_tolerance = 1e-8;
  double gradient_tolerance = 1e-12;  ///< LM stops at this max-norm of the projected gradient.
  /// LM stops when a step is below parameter_tolerance * (|x| + parameter_tolerance). States
  /// hold positions relative to a local origin near the data (m), so this is a step of well
  /// under a micrometre on a drive of kilometres.
  double parameter_tolerance = 1e-10;
  /// The information spans ~13 decades; LM's default start (radius 1e4) then crawls, tripling
  /// its step per iteration. Start nearly Gauss-Newton; LM shrinks the region when needed.
  double initial_trust_region_radius = 1e10;
  bool compute_covariance = false;  ///< Position std via ceres::Covariance.
  /// Heading check after a batch solve: a trajectory that never moves this far (m, horizontal,
  /// from its first state) has no observable heading (a trust warning). plnav fuse sets it to
  /// init.min_displacement_m, the distance the initialisation takes a heading from.
  double heading_min_motion_m = 5.0;
  int window_nodes = 10;  ///< Fixed-lag window length (nodes, >= 2).
  /// LM iterations per fixed-lag update (rejected steps before the first accepted one do not
  /// count, up to 8 more; docs/fgo.md "Fixed lag").
  int window_iterations = 4;
  int num_threads = 1;
  /// Keep the raw IMU samples inside each preintegrated increment (Preintegration::repropagate
  /// needs them). No smoother re-integrates today (a bias update uses the first-order bias
  /// Jacobians), so the default drops them: ~11 kB per 1 s node at 200 Hz (docs/fgo.md "Batch
  /// scale"). The increments, Jacobians and covariance are the same either way.
  bool keep_imu_samples = false;
  /// Threads of the batch preintegration build (chunks of consecutive node intervals, each its
  /// own IMU cursor); 0 = std::thread::hardware_concurrency(). The result is the same bytes as
  /// one thread (each interval is integrated by the same code from the same samples).
  int build_threads = 1;
  /// Upper end of build_threads (validate(), run-file key solver.build_threads): far above any
  /// core count; a larger value is a typing error.
  static constexpr int kMaxBuildThreads = 1024;
  /// Batch warm start (docs/fgo.md "Batch scale"): before the full solve, the recording is
  /// solved in consecutive chunks of this length (s), each started from the previous chunk's
  /// solution (its last state held fixed, the chunk's attitudes and biases re-predicted from
  /// it). Without it the starting attitudes are gyro dead reckoning from the initial state,
  /// whose heading drifts by (gyro bias x duration): tens of degrees per hour on MEMS, beyond
  /// Levenberg-Marquardt's reach on runs of hours. 0 = off; recordings no longer than one chunk
  /// are solved directly.
  double warm_start_chunk_s = 600.0;
  /// LM iterations per warm-start chunk (>= 1): a chunk only starts the full solve, which then
  /// converges in the same 2 iterations as after fully solved chunks (docs/fgo.md "Batch scale").
  int warm_start_max_iterations = 2;
  /// Batch linear solver (bench/fgo_bench.cpp measures the choices; sparse Cholesky wins).
  ceres::LinearSolverType batch_linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  /// Batch and warm-start solves by Levenberg-Marquardt on the chain's band structure (block
  /// tridiagonal Cholesky node by node, Ceres' LM step control: the same optimum;
  /// src/fgo/band/batch_band.hpp, docs/fgo.md "Batch scale") instead of ceres::Solve. It is
  /// single-threaded and ignores batch_linear_solver and num_threads; false: ceres::Solve.
  bool batch_band_solver = true;
  /// Throws InputError naming the offending option (zero/negative/non-finite sigmas, ...).
  void validate() const;
};

/// Counts of what the smoother used, skipped and why (reported, never silent).
struct SmootherReport {
  /// Position epochs used (a tightly coupled run: epochs with at least one pseudorange used).
  long positions_used = 0;
  /// Fixes not used as gross outliers (height outside limits.hpp, or failing the innovation
  /// gate against the IMU prediction, docs/fgo.md "Outlier gate"); each named in warnings.
  long positions_rejected = 0;
  /// Velocity factors added (PositionFix::has_velocity, batch only; a rejected fix adds none).
  long velocities_used = 0;
  /// How the initial state was found (the caller sets it: AutoInit::description, "config",
  /// "reference", "truth"); empty when not told.
  std::string init_path;
  /// Warnings that say the answer may not be trustworthy (no convergence, cost far above its
  /// expectation, heading not observable); also in warnings. `plnav fuse --strict` fails on them.
  long trust_warnings = 0;
  long positions_outside_imu = 0;  ///< Epochs before the first / after the last IMU sample.
  long positions_duplicate = 0;    ///< Epochs closer than 1 ms to the previous one.
  long extra_nodes = 0;            ///< Nodes without a position factor (inside outages).
  long imu_gaps_bridged = 0;       ///< IMU gaps longer than max_imu_gap_s (bridged).
  double longest_imu_gap_s = 0.0;
  /// Fixed lag: updates predicted without a solve because the window cannot be solved yet (LC:
  /// before two position epochs are in; TC: before the first epoch with signals): expected at
  /// the start of a run, not a failure.
  long updates_skipped = 0;
  int iterations = 0;  ///< Batch: LM iterations; fixed lag: total.
  /// Batch warm start (FgoOptions::warm_start_chunk_s): chunks solved, their LM iterations.
  int warm_start_chunks = 0;
  int warm_start_iterations = 0;
  /// Warm-start chunks whose solve Ceres reported not usable (they keep their predicted start
  /// values); any makes one trust warning, so `plnav fuse --strict` fails.
  int warm_start_chunks_failed = 0;
  double warm_start_s = 0.0;  ///< Wall time of the warm start (s), included in solve_s.
  double build_s = 0.0;       ///< Batch: wall time of preintegration + graph construction (s).
  double solve_s = 0.0;       ///< Batch: wall time of the Ceres solve (s).
  double final_cost = 0.0;
  std::string solver_summary;  ///< Ceres' brief report (batch).
  std::vector<std::string> warnings;
  /// Fixed lag: updates without a usable solution (a factor not evaluable or not finite at the
  /// start, or every LM step rejected): the states keep their values from before that solve;
  /// each one is also a trust warning, the first few with the reason.
  long updates_unusable = 0;
  /// Fixed lag: wall time per update (solve + marginalisation, s): median, 99th percentile, max.
  double update_median_s = 0.0;
  double update_p99_s = 0.0;
  double update_max_s = 0.0;
  /// Fixed lag: consistency of the window after each update (docs/fgo.md "Warnings"): its
  /// normalised chi-square 2·cost / (residuals − parameters) (robust cost, the marginalisation
  /// prior included), median and max over the updates that solved, how many exceeded
  /// kMaxNormalisedChi2 and the longest run of consecutive ones. A run longer than window_nodes
  /// updates, or one update above kAbsurdWindowChi2, is a trust warning (window_inconsistent).
  double window_chi2_median = 0.0;
  double window_chi2_max = 0.0;
  long window_chi2_above = 0;
  long window_chi2_longest_run = 0;
  /// Fixed lag: the newest node's move from its IMU prediction per update, in sigma of what the
  /// IMU and the fixes allow (docs/fgo.md "Fixed-lag consistency"): the largest, and the updates
  /// beyond kJumpSigma and kMinJump_m (each one also counted in window_inconsistent).
  double window_jump_max_sigma = 0.0;
  long window_jumps = 0;
  /// Trust warnings of the window checks (chi-square runs and jumps), each naming the GPS time
  /// of the first bad update.
  long window_inconsistent = 0;
};

/// States at the nodes; antenna position std (ENU at the point, m) when computed.
struct SmootherResult {
  std::vector<NavState> states;
  std::vector<bool> has_position;                ///< Node carried a position factor.
  std::vector<Eigen::Vector3d> p_ant_std_enu_m;  ///< Empty unless compute_covariance.
  /// Full antenna position covariance (ENU at the antenna, m²) per node, the matrix whose
  /// diagonal's square root is p_ant_std_enu_m; empty unless compute_covariance (batch).
  std::vector<Eigen::Matrix3d> p_ant_cov_enu_m2;
  SmootherReport report;
  /// Fixed lag only: lagged[k] is node k's estimate when it left the window (smoothed with the
  /// window_nodes nodes after it); the nodes still in the window at the end are smoothed
  /// over that last window. Same nodes and order as states (empty for the batch).
  std::vector<NavState> lagged;
  /// Fixed lag only: the largest delay (s) between a node's time and the time its lagged
  /// estimate was final (the newest node's time when it left the window; the last node's time
  /// for the last window), i.e. the latency a lagged consumer waits for.
  double lagged_delay_s = 0.0;
};

/// Batch smoother over the whole recording. imu: strictly increasing time (InputError
/// otherwise), finite values; fixes: strictly increasing time; init: state at (or before) the
/// first usable position epoch (it is propagated to it when earlier). Throws InputError for
/// fewer than two usable position epochs or any invalid input.
SmootherResult run_batch(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                         const NavState& init, const FgoOptions& options);

/// Fixed-lag (sliding-window) smoother, fed node by node in time order. The window holds the
/// last window_nodes nodes; when a node leaves it, its factors (prior, position, IMU and bias
/// factors to the next node) are linearised at the current estimate and the node is eliminated
/// by the Schur complement into a linear prior on the next node (LinearPrior,
/// src/fgo/fixed_lag/window.hpp).
class FixedLagSmoother {
 public:
  /// init: prior mean of the first node (its time is ignored: the first node's time is used).
  FixedLagSmoother(const FgoOptions& options, const NavState& init);
  ~FixedLagSmoother();
  FixedLagSmoother(const FixedLagSmoother&) = delete;
  FixedLagSmoother& operator=(const FixedLagSmoother&) = delete;

  /// Adds a node at t_s. pre: IMU preintegration from the previous node's time to t_s about the
  /// latest bias estimate (see bias_estimate(); ignored for the first node); fix: position at
  /// t_s or nullptr. Returns the causal estimate at t_s. Until two position epochs are in, no
  /// solve runs (counted in report().updates_skipped) and the prediction is returned.
  NavState add_node(double t_s, std::shared_ptr<Preintegration> pre, const PositionFix* fix);
  /// Latest state estimate (the newest node).
  NavState latest() const;
  /// Estimates of the nodes that left the window, in order (each smoothed over the window).
  const std::vector<NavState>& marginalised() const;
  /// States currently in the window, oldest first.
  std::vector<NavState> window() const;
  const SmootherReport& report() const;
  /// Duration (s) of the last add_node call's solve + marginalisation (for latency figures).
  double last_update_s() const;
  /// Largest delay (s) so far between a node's time and the newest node's time when it left
  /// the window (the latency of marginalised()).
  double lagged_delay_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Fixed-lag smoother run over the recording: result.states[k] is the causal estimate at node k
/// (using data up to t_k only); result.lagged[k] the estimate of node k when it left the window
/// (smoothed with the window_nodes later nodes; the last window smoothed at the end), with
/// result.lagged_delay_s its latency. lagged (optional, kept for old callers) gets a copy of
/// result.lagged. Updates without a usable solution are counted (report.updates_unusable) and
/// warned about.
SmootherResult run_fixed_lag(const std::vector<ImuSample>& imu,
                             const std::vector<PositionFix>& fixes, const NavState& init,
                             const FgoOptions& options, std::vector<NavState>* lagged = nullptr);

/// States at every IMU sample time inside [states.front().t_s, states.back().t_s], propagated
/// from the preceding node with the node's biases (IMU-rate output).
std::vector<NavState> propagate_imu_rate(const std::vector<ImuSample>& imu,
                                         const std::vector<NavState>& states,
                                         const FgoOptions& options);
/// States at the given times (sorted), propagated from the preceding node; times outside the
/// node span are skipped.
std::vector<NavState> propagate_to_times(const std::vector<ImuSample>& imu,
                                         const std::vector<NavState>& states,
                                         const std::vector<double>& times_s,
                                         const FgoOptions& options);

/// Antenna position of a state: p + R_eb * lever_arm_frd_m.
Eigen::Vector3d antenna_position(const NavState& s, const Eigen::Vector3d& lever_arm_frd_m);

}  // namespace plnav::fgo
