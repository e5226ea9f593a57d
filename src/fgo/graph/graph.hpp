#pragma once
// Internal: graph assembly shared by the batch and fixed-lag smoothers (nodes, IMU
// preintegration between nodes, parameter blocks, factor construction).
#include <chrono>
#include <memory>
#include <unordered_map>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "plnav/fgo/factors.hpp"
#include "plnav/fgo/smoother.hpp"

namespace plnav::fgo::detail {

struct Node {
  double t_s = 0.0;
  int fix = -1;  // index into the measurement epochs (fixes or GNSS epochs), -1 = none
};

/// Parameter blocks of one state (layouts in factors.hpp). The pose block holds the position as
/// an offset from a local origin near the data (ECEF axes, m), so that Ceres' relative step
/// tolerances work (absolute ECEF coordinates are ~6e6 m).
struct StateBlocks {
  double pose[7];
  double motion[9];
};
StateBlocks blocks_from_state(const NavState& s, const Eigen::Vector3d& origin_ecef_m);
NavState state_from_blocks(const StateBlocks& b, double t_s, const Eigen::Vector3d& origin_ecef_m);

/// Checks the IMU stream (strictly increasing time, finite values, gaps); fills
/// report.imu_gaps_*. InputError.
void validate_imu(const std::vector<ImuSample>& imu, const FgoOptions& opt, SmootherReport& report);
/// validate_imu, and the fixes (strictly increasing, finite, positive-definite covariance).
void validate_inputs(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                     const FgoOptions& opt, SmootherReport& report);

/// Node times: measurement epochs inside the IMU span (others counted as skipped), plus extra
/// nodes so that no two consecutive nodes are more than max_node_interval_s apart.
std::vector<Node> make_nodes(const std::vector<ImuSample>& imu, const std::vector<double>& times_s,
                             const FgoOptions& opt, SmootherReport& report);
std::vector<double> fix_times(const std::vector<PositionFix>& fixes);

/// Walks the IMU stream forward and preintegrates between consecutive times. Samples are taken
/// as instantaneous: each sub-interval uses the mean of its end values (trapezoid), and node
/// times between samples get linearly interpolated values.
class ImuCursor {
 public:
  explicit ImuCursor(const std::vector<ImuSample>& imu) : imu_(imu) {}
  /// Preintegration over [t0, t1] (t0 >= the previous call's t1 is not required; calls in
  /// increasing t0 walk the stream, a jump is a binary search). keep_samples: store the samples
  /// in the result so that Preintegration::repropagate can run (FgoOptions::keep_imu_samples);
  /// the increments are the same either way. with_covariance: false for a caller that only
  /// predicts (Preintegration's constructor).
  std::shared_ptr<Preintegration> integrate(double t0, double t1, const Eigen::Vector3d& bg,
                                            const Eigen::Vector3d& ba, const ImuNoise& noise,
                                            bool keep_samples = false, bool with_covariance = true);
  ImuSample at(double t);

 private:
  size_t seek(double t);  // last index with imu[i].t_s <= t (0 when t is before the stream)
  const std::vector<ImuSample>& imu_;
  size_t idx_ = 0;
};

Eigen::Vector3d earth_rate(const FgoOptions& opt);
/// InputError "fuse: <what> at t = ...: ..." unless the state is finite and plausible (unit
/// quaternion, height, speed and biases inside limits.hpp).
void check_state(const NavState& s, const std::string& what);
/// The state s carried to t_s with the IMU, forwards or backwards (t_s before s.t_s: the state
/// whose forward prediction is s). t_s and s.t_s inside the IMU span. InputError naming the
/// span when the result is not finite.
NavState propagate_state(const NavState& s, double t_s, ImuCursor& cursor, const FgoOptions& opt);
/// InputError when the antenna of the state at the first node is more than
/// limits::kMaxInitOffset_m from the first node's measured antenna position.
void check_init_offset(const NavState& x0, const Eigen::Vector3d& p_ant_first_ecef_m,
                       const FgoOptions& opt);
/// The initial state at the first node's time t0 (check_state'd before and after): a state
/// outside the IMU span is first carried to its edge at constant velocity, then propagated
/// forwards or backwards with the IMU to t0 (propagate_state).
NavState state_at_first_node(const NavState& init, double t0_s, ImuCursor& cursor,
                             const std::vector<ImuSample>& imu, const FgoOptions& opt);
NavState predict(const NavState& s, const Preintegration& p, const FgoOptions& opt, double t_j);

/// Gross-outlier gate (src/fgo/graph/gate.cpp, docs/fgo.md "Outlier gate"): per fix, true when it
/// is rejected (height outside limits.hpp, or farther than opt.gate_sigma Mahalanobis sigma from an
/// IMU prediction started at init, unless two consecutive fixes agree with a constant-velocity
/// prediction and with each other; such a first fix is decided by the next one: one epoch of
/// look-ahead for those fixes only, the rest is causal); counts them in report.positions_rejected
/// and names them in report.warnings. Fixes outside the IMU span are left to make_nodes.
std::vector<bool> gate_fixes(const std::vector<ImuSample>& imu,
                             const std::vector<PositionFix>& fixes, const NavState& init,
                             const FgoOptions& opt, SmootherReport& report);

/// Factors of the graph (the caller owns them; the Problem must not take ownership).
std::unique_ptr<ImuFactor> make_imu_factor(std::shared_ptr<const Preintegration> p,
                                           const NavState& at_i, const FgoOptions& opt);
std::unique_ptr<BiasRandomWalkFactor> make_bias_factor(double dt_s, const FgoOptions& opt);
std::unique_ptr<PositionFactor> make_position_factor(const PositionFix& f, const FgoOptions& opt,
                                                     const Eigen::Vector3d& origin_ecef_m);
/// The fix's velocity factor (f.has_velocity); omega_b_rad_s: body rate at the epoch (FRD).
std::unique_ptr<VelocityFactor> make_velocity_factor(const PositionFix& f, const FgoOptions& opt,
                                                     const Eigen::Vector3d& omega_b_rad_s);
std::unique_ptr<PriorFactor> make_prior_factor(const NavState& s, const FgoOptions& opt,
                                               const Eigen::Vector3d& origin_ecef_m);
/// Robust loss on the position factors (nullptr for kNone).
std::unique_ptr<ceres::LossFunction> make_loss(const FgoOptions& opt);
std::unique_ptr<ceres::LossFunction> make_loss(RobustLoss loss, double scale);

/// An antenna position known at a measurement epoch (a fix, or an LS solution of a TC epoch),
/// used only to start the solver.
struct Anchor {
  double t_s = 0.0;
  bool valid = false;
  Eigen::Vector3d p_ant_ecef_m = Eigen::Vector3d::Zero();
};
std::vector<Anchor> anchors_of(const std::vector<PositionFix>& fixes);

/// Initial values of all node states: attitude by dead reckoning (gyro) from init, positions
/// from the anchors (lever arm removed) where valid, else IMU-predicted; velocities from the
/// anchors' central differences where possible. anchors: one per measurement epoch (Node::fix).
/// anchored (optional): per node, bit 1 = position from an anchor, bit 2 = velocity from them.
std::vector<NavState> initial_values(const std::vector<Node>& nodes,
                                     const std::vector<Anchor>& anchors,
                                     const std::vector<std::shared_ptr<Preintegration>>& pre,
                                     const NavState& init, const FgoOptions& opt,
                                     std::vector<unsigned char>* anchored = nullptr);

/// Ceres options shared by the smoothers; window = true for a fixed-lag update.
ceres::Solver::Options solver_options(const FgoOptions& opt, bool window);

/// The IMU chain of a batch problem, shared by the loosely and tightly coupled smoothers: node
/// times, preintegrations, initial values and the parameter blocks, with the prior, IMU and bias
/// factors already in the problem. The caller adds its measurement factors and solves.
struct BatchChain {
  std::vector<Node> nodes;
  NavState x0;  ///< Initial state propagated to the first node.
  Eigen::Vector3d origin_ecef_m = Eigen::Vector3d::Zero();  ///< Local origin of the positions.
  std::vector<std::shared_ptr<Preintegration>> pre;
  std::vector<NavState> x_init;
  /// Per node: the starting position (bit 1) / velocity (bit 2) came from the anchors, not
  /// from dead reckoning (initial_values).
  std::vector<unsigned char> anchored;
  std::vector<StateBlocks> blocks;
};
/// The first half of build_batch_chain: nodes, x0 and the preintegrations (about x0's biases).
BatchChain preintegrate_chain(const std::vector<ImuSample>& imu, const std::vector<double>& times_s,
                              const NavState& init, const FgoOptions& opt, SmootherReport& report);
/// The second half: initial values from the anchors, parameter blocks, prior, IMU and bias
/// factors in problem.
void complete_chain(BatchChain& chain, const std::vector<Anchor>& anchors, const FgoOptions& opt,
                    ceres::Problem& problem, PoseManifold& manifold);
/// gate_fixes predicting with a chain's preintegrations (preintegrate_chain over the fixes'
/// times) instead of its own IMU pass; only the fixes at nodes are judged (the others are not
/// used by the batch: outside the IMU span or duplicates).
std::vector<bool> gate_fixes(const BatchChain& chain, const std::vector<PositionFix>& fixes,
                             const FgoOptions& opt, SmootherReport& report);
/// Options of a batch chain's problem: it owns the cost functions, not the one shared manifold
/// and loss (which outlive it).
ceres::Problem::Options chain_problem_options();
/// Builds the chain over the measurement epochs at times_s (anchors: one per epoch, to start the
/// solver). problem must not own its manifolds (manifold outlives it): chain_problem_options().
BatchChain build_batch_chain(const std::vector<ImuSample>& imu, const std::vector<double>& times_s,
                             const std::vector<Anchor>& anchors, const NavState& init,
                             const FgoOptions& opt, SmootherReport& report, ceres::Problem& problem,
                             PoseManifold& manifold);
/// Parameter blocks of node k besides chain.blocks[k] (the TC clock and PL bias).
using NodeExtraBlocks = std::vector<std::vector<double*>>;
/// Node index of each node parameter block of the chain and of the caller's extra blocks.
std::unordered_map<const double*, int> node_of_blocks(const BatchChain& chain,
                                                      const NodeExtraBlocks& extras);
/// Minimises the residual blocks `ids` of problem over the non-constant blocks of nodes
/// [first, end) (node_of: node_of_blocks), all other blocks held: by BandLm (batch_band.hpp)
/// when opt.batch_band_solver, opt.batch_linear_solver is SPARSE_NORMAL_CHOLESKY and the blocks
/// have the band structure; else returns false and does nothing (the caller uses ceres::Solve).
/// globals: variable blocks of no node (the carrier-phase arc ambiguities) are BandLm's border
/// (batch_band.hpp) instead of a reason to return false.
bool band_solve(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
                const std::unordered_map<const double*, int>& node_of, int first, int end,
                const FgoOptions& opt, const ceres::Solver::Options& so,
                ceres::Solver::Summary* summary, bool globals = false);
/// Solves the batch problem (band_solve over all nodes, else ceres::Solve), fills the report
/// (timings from t_start) and the states; throws std::runtime_error when the solver has no
/// usable solution. extras: as for warm_start.
void solve_batch(ceres::Problem& problem, const BatchChain& chain, const FgoOptions& opt,
                 std::chrono::steady_clock::time_point t_start, SmootherResult& res,
                 const NodeExtraBlocks& extras = {});
/// Batch warm start (FgoOptions::warm_start_chunk_s, src/fgo/batch/batch_warm_start.cpp): solves
/// consecutive chunks of the chain's nodes in their own problems (the residual blocks of
/// `problem` whose node blocks all lie in the chunk and the node before it, which is held
/// constant), re-predicting each chunk's attitudes and biases from the solved node before it.
/// Leaves the solved values in chain.blocks; counts in report.warm_start_*. A chunk whose solve
/// Ceres reports not usable keeps its predicted start values, is counted in
/// report.warm_start_chunks_failed and makes one trust warning. extras[k]: parameter blocks of
/// node k besides chain.blocks[k] (the TC clock and PL bias), chunked and held constant with
/// the node; residual blocks that touch no node or extra block are left to the full solve.
void warm_start(ceres::Problem& problem, BatchChain& chain, const FgoOptions& opt,
                SmootherReport& report, const NodeExtraBlocks& extras = {});
/// Trust warnings of a solve (docs/fgo.md "Warnings"), each counted in report.trust_warnings:
/// iteration cap hit (NO_CONVERGENCE), normalised chi-square 2 * cost / (residuals -
/// parameters) above kMaxNormalisedChi2, horizontal motion below opt.heading_min_motion_m.
inline constexpr double kMaxNormalisedChi2 = 5.0;
void trust_checks(const ceres::Solver::Summary& summary, const FgoOptions& opt,
                  SmootherResult& res);
/// Antenna position std per node (res.p_ant_std_enu_m) via ceres::Covariance, or a warning.
/// With extras (the TC's clock blocks) the band recursion band_pose_covariances is tried first.
/// pose_cov (optional, one per node): the pose covariances at the problem's current values
/// already computed by the caller (the carrier-phase labels, batch_phase.hpp): used as they are.
void batch_covariance(ceres::Problem& problem, const BatchChain& chain, const FgoOptions& opt,
                      SmootherResult& res, const NodeExtraBlocks* extras = nullptr,
                      const std::vector<Eigen::Matrix<double, 6, 6>>* pose_cov = nullptr);
/// The 6x6 tangent covariance of every node's pose block, (J^T J)^-1 of the whole problem (loss
/// applied, as ceres::Covariance), by the block-tridiagonal recursion
/// (src/fgo/band/band_covariance.cpp). Parameter blocks of no node (not constant) are
/// marginalised as band_arrow_covariances' globals. False (out unspecified) when such a block is
/// constant, a residual couples nodes more than one apart, or a Schur complement is not
/// positive definite: the caller then uses ceres::Covariance.
bool band_pose_covariances(ceres::Problem& problem, const BatchChain& chain,
                           const NodeExtraBlocks& extras,
                           std::vector<Eigen::Matrix<double, 6, 6>>& out);
/// The same recursion with global blocks (each may couple to any node: the carrier-phase arc
/// ambiguities) as the border of an arrowhead information matrix: the node pose covariances
/// (poses, optional) with the globals marginalised, and the tangent covariance of the globals
/// in the order given (global_cov, optional). Every parameter block must be a node's (chain,
/// extras) or one of globals; false otherwise, or as band_pose_covariances.
bool band_arrow_covariances(ceres::Problem& problem, const BatchChain& chain,
                            const NodeExtraBlocks& extras, const std::vector<double*>& globals,
                            std::vector<Eigen::Matrix<double, 6, 6>>* poses,
                            Eigen::MatrixXd* global_cov);

/// Sum over ids of the squared residual (whitened, without the robust loss) at the current
/// parameter values, divided by ids.size(); NaN for no ids or a block that does not evaluate.
double chi2_per_factor(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids);

/// ENU covariance (m², at the antenna) of the antenna position from the pose's 6x6 tangent
/// covariance [dp, dphi]; antenna_std_enu is the square root of its diagonal.
Eigen::Matrix3d antenna_cov_enu(const NavState& s, const Eigen::Matrix<double, 6, 6>& cov_pose,
                                const Eigen::Vector3d& lever_arm_frd_m);
/// ENU position std (m) at the antenna from the 6x6 pose tangent covariance.
Eigen::Vector3d antenna_std_enu(const NavState& s, const Eigen::Matrix<double, 6, 6>& cov_pose,
                                const Eigen::Vector3d& lever);

}  // namespace plnav::fgo::detail
