#pragma once
// Internal: the sliding window shared by the loosely and tightly coupled fixed-lag smoothers.
// Each node owns its parameter blocks and the factors that start at it (measurements on it,
// links to the next node); the front node carries the prior terms. Marginalising the front node
// linearises every factor touching it and eliminates its blocks by the Schur complement into one
// LinearPrior on the next node's blocks.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <Eigen/Cholesky>

#include "../graph/attached_factor.hpp"
#include "../graph/graph.hpp"
#include "plnav/core/error.hpp"

namespace plnav::fgo::detail {

/// A factor of the window: its blocks as (node offset from the owning node: 0 or 1, kind).
using WindowFactor = AttachedFactor;

struct WindowNode {
  double t_s = 0.0;
  StateBlocks x{};
  double clock[2] = {0.0, 0.0};  // c·dt_rb or c·dt_r (m), drift (m/s)
  std::vector<double> bias;      // the run's bias states (m), kind kBiasBlock + i
  std::vector<WindowFactor> factors;
  double* block(int kind);
};

/// Which optional blocks every node has: the clock, and biases scalar bias states.
struct WindowLayout {
  bool clock = false;
  int biases = 0;
  /// Block kinds 0 .. kinds() - 1 (those a node does not have: has() false).
  int kinds() const { return kBiasBlock + biases; }
  bool has(int kind) const {
    return kind < kClockBlock || (kind == kClockBlock && clock) ||
           (kind >= kBiasBlock && kind < kinds());
  }
};

/// Linear prior on a set of blocks: r = S (x [-] x0) + r0, with [-] the tangent difference
/// (pose: [p - p0, Log(R0^T R)]; others: x - x0). Blocks in the order given.
class LinearPrior final : public ceres::CostFunction {
 public:
  LinearPrior(std::vector<int> kinds, const std::vector<const double*>& x0, Eigen::MatrixXd S,
              Eigen::VectorXd r0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<int> kinds_;
  std::vector<std::vector<double>> x0_;
  Eigen::MatrixXd S_;
  Eigen::VectorXd r0_;
};

/// The window's nodes, their factors and prior, and a Levenberg-Marquardt solve on the band
/// structure (src/fgo/band/window_solve.cpp): every factor touches one node or two consecutive
/// ones, so the normal equations are block tridiagonal (one dim() x dim() block per node) and a
/// block Cholesky solves them in O(window) with no per-update setup. The marginalisation linearises
/// the front node's factors only (a Schur complement of two nodes' blocks), so an update costs
/// O(window) in all.
class SlidingWindow {
 public:
  SlidingWindow(const FgoOptions& opt, WindowLayout layout);
  std::deque<std::unique_ptr<WindowNode>>& nodes() { return win_; }
  const std::deque<std::unique_ptr<WindowNode>>& nodes() const { return win_; }
  const WindowLayout& layout() const { return layout_; }
  /// Tangent dimension of one node (15 loosely coupled; + 2 clock, + 1 per bias state).
  int dim() const { return dim_; }
  /// Prior terms on the front node (offset 0).
  void add_prior(WindowFactor f) { prior_.push_back(std::move(f)); }
  /// The prior terms on the front node (after a marginalisation: one LinearPrior).
  const std::vector<WindowFactor>& prior() const { return prior_; }
  /// At most opt.window_iterations Levenberg-Marquardt steps from the current states (the new
  /// node starts at its IMU prediction), plus up to 8 rejected ones while none has been
  /// accepted; the trust-region radius starts where the previous solve left it. Stops early
  /// when a step lowers the cost by less than window_function_tolerance (relative), the
  /// gradient's max-norm is below gradient_tolerance or the step is below parameter_tolerance.
  /// Adds the steps to report.iterations, sets final_cost. Returns false (states unchanged,
  /// *message says why) when a factor cannot be evaluated or is not finite at the start, or
  /// when every step was rejected; the caller counts and reports it (count_unusable).
  bool solve(SmootherReport& report, std::string* message = nullptr);
  /// Eliminates the front node into a LinearPrior on the next; returns the removed node.
  /// InputError (marginalisation_error) when a factor on it cannot be evaluated or is not
  /// finite, or the prior would not be finite.
  std::unique_ptr<WindowNode> marginalise_front();
  /// Covariance (tangent coordinates of the newest node, dim() x dim(), kinds at
  /// tangent_offset) of the newest node's states given every factor of the window and its
  /// prior, linearised at the current states (robust losses as in the solve): the last Schur
  /// complement of the forward block elimination, inverted (window_covariance.cpp). False when
  /// a factor cannot be evaluated or that block is not positive definite.
  bool newest_covariance(Eigen::MatrixXd& cov);
  /// Tangent offset of a block kind within a node.
  int tangent_offset(int kind) const { return kind_offset_.at(static_cast<size_t>(kind)); }

 private:
  struct Snapshot {
    StateBlocks x;
    double clock[2];
    std::vector<double> bias;
  };
  double* block_of(size_t node, const std::pair<int, int>& b);
  void init_layout();
  /// Cost (0.5 sum of robust-corrected squares) at the current states; with_jacobians also the
  /// block-tridiagonal normal equations (diag_, off_, grad_). False when a factor fails.
  bool linearise(bool with_jacobians, double* cost);
  /// LM step (tangent, per node) for the trust-region radius; false when not positive definite.
  bool banded_step(double radius, std::vector<Eigen::VectorXd>& step);
  double model_decrease(const std::vector<Eigen::VectorXd>& step) const;
  void apply_step(const std::vector<Eigen::VectorXd>& step);

  FgoOptions opt_;
  WindowLayout layout_;
  PoseManifold manifold_;
  std::deque<std::unique_ptr<WindowNode>> win_;
  std::vector<WindowFactor> prior_;
  int dim_ = 0;
  double radius_ = 0.0;  // trust-region radius carried from the previous solve (0 = none yet)
  std::vector<int> kind_offset_;  // tangent offset of each kind within a node
  // Normal equations of the window: diag_[i] = H_ii, off_[i] = H_i,i+1, grad_[i] = g_i; and
  // scratch reused across factors, iterations and updates.
  std::vector<Eigen::MatrixXd> diag_, off_, w_;
  std::vector<Eigen::VectorXd> grad_, scale_, step_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> schur_;
  std::vector<const double*> params_;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac_;
  std::vector<double*> jac_ptr_;
  Eigen::VectorXd res_;
  Eigen::MatrixXd jt_, a_, b_;
};

/// The error of a marginalisation that would give a non-finite prior: names the node time t_s,
/// what failed, and the config keys that govern the prior's information.
InputError marginalisation_error(double t_s, const std::string& what);

/// Counts a fixed-lag update without a usable solution (report.updates_unusable) and warns:
/// one warning each for the first kUnusableWarnings, then one saying the rest are only counted.
inline constexpr long kUnusableWarnings = 5;
void count_unusable(double t_s, const std::string& ceres_message, SmootherReport& report);

/// Per-update latency figures (median, p99, max of durations_s) into report; nothing if empty.
void latency_stats(std::vector<double> durations_s, SmootherReport& report);

/// The prior of the first node (pose, motion) as a window prior term.
void add_nav_prior(SlidingWindow& w, const NavState& x0, const FgoOptions& opt,
                   const Eigen::Vector3d& origin_ecef_m);
/// The IMU and bias factors from `last` (state xl) to the next node, owned by `last`.
void add_imu_link(WindowNode& last, std::shared_ptr<const Preintegration> pre, const NavState& xl,
                  const FgoOptions& opt);

}  // namespace plnav::fgo::detail
