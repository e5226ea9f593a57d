#pragma once
// Internal: Levenberg-Marquardt for the batch (and its warm-start chunks) on the chain's band
// structure (src/fgo/band/batch_band.cpp, docs/fgo.md "Batch scale").
#include <unordered_map>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace plnav::fgo::detail {

/// Information (J^T J) of a chain problem as an arrowhead: its block-tridiagonal node part
/// (D_k = H_kk, B_k = H_k,k+1), the node-to-global columns (X_k = H_k,g over at least the
/// global columns [0, xcols_k): the columns beyond X_k's are zero) and the global block H_gg
/// (both triangles of D_k and H_gg).
struct BandArrow {
  std::vector<int> start;    // first column of node k; start[n]: first global column (optional)
  std::vector<int> pose_at;  // per node: the first of its 6 pose tangent columns in D_k
  std::vector<Eigen::MatrixXd> D, B, X;
  std::vector<int> xcols;  // per node: 1 + the last global column of X_k that a residual sets
  Eigen::MatrixXd Hgg;
};

/// The 6x6 pose blocks of H^-1 per node with the globals marginalised (poses) and the globals'
/// covariance (global_cov, optional, in a's global order): the forward Schur complements and
/// the backward recursion of band_arrow_covariances (band_covariance.cpp). Overwrites a.X.
/// False when a Schur complement is not positive definite.
bool arrow_covariances(BandArrow& a, std::vector<Eigen::Matrix<double, 6, 6>>& poses,
                       Eigen::MatrixXd* global_cov = nullptr);

/// Parameter blocks of a chain problem by node: every residual block of the batch touches the
/// blocks of one node or of two consecutive nodes, so the normal equations are block
/// tridiagonal with one block per node (15 tangent dimensions loosely coupled, + 2 clock + 1 PL
/// bias tightly coupled). BandLm solves them by a block Cholesky node by node: O(nodes * dim^3),
/// no symbolic analysis, no Jacobian matrix and no J^T J product as ceres::Solve builds them.
///
/// With globals, the variable blocks that belong to no node (the carrier-phase arc ambiguities)
/// are the border of an arrowhead matrix: their rows X_k = H_k,g per node and H_gg. The step
/// eliminates the nodes forward, accumulating the globals' Schur complement H_gg − Σ Y_kᵀ S_k⁻¹
/// Y_k (Y_k: X_k after the elimination of the nodes before k, nonzero only in the columns of the
/// globals met up to node k), solves it for the globals' step, then the nodes' band with that
/// step moved to the right-hand side: O(nodes · (dim³ + dim²·g + dim·g²)) for g global columns.
///
/// The step control is Ceres 2.1's Levenberg-Marquardt (TrustRegionMinimizer with
/// LevenbergMarquardtStrategy, the options' defaults otherwise): Jacobi scaling computed once from
/// the first Jacobian, the damped diagonal diag(J^T J) clamped to [min_lm_diagonal,
/// max_lm_diagonal] over the radius, the radius update from the step quality, the gradient,
/// parameter and function tolerances checked where Ceres checks them (a step meeting the
/// function or parameter tolerance is not taken), max_num_consecutive_invalid_steps. So from the
/// same start it takes the same steps as ceres::Solve with SPARSE_NORMAL_CHOLESKY, up to the
/// rounding of the two factorisations, and stops at the same point.
class BandLm {
 public:
  /// Collects the residual blocks `ids` of `problem`. node_of: node index of each parameter
  /// block that belongs to a node; the blocks of nodes [first, end) that are not constant in
  /// `problem` are the variables, all others are held at their values. Returns false when the
  /// residual blocks do not have the band structure (a variable block of no node, variables of
  /// nodes more than one apart, more than kMaxParams blocks or a node of more than kMaxNodeDim
  /// tangent dimensions): the caller then uses ceres::Solve. globals: a variable block of no
  /// node is a global (border) block instead (at most kMaxGlobalDim tangent dimensions in all).
  bool build(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
             const std::unordered_map<const double*, int>& node_of, int first, int end,
             bool globals = false);
  /// Minimises from the current parameter values, which it leaves at the last accepted point
  /// (Ceres' behaviour). Fills the summary fields the smoothers read: termination_type, message,
  /// initial_cost, final_cost, iterations (one per step tried, plus iteration 0),
  /// num_successful_steps, num_unsuccessful_steps, num_residuals(_reduced),
  /// num_effective_parameters(_reduced), linear_solver_type_used.
  void solve(const ceres::Solver::Options& options, ceres::Solver::Summary* summary);

  /// After solve(): the tangent covariance (J^T J)^-1 of the given global blocks (in that order)
  /// with the nodes marginalised, from the normal equations of the last accepted point (those
  /// solve() leaves: the final point's, robust loss applied as Ceres' Problem::Evaluate): the
  /// undamped forward sweep with every global kept to the end. False when a block is not a
  /// global of this build or a Schur complement is not positive definite.
  bool global_covariance(const std::vector<double*>& globals, Eigen::MatrixXd* cov) const;
  /// After solve(): the normal equations of the last accepted point (as global_covariance uses
  /// them), unscaled, moved into a as an arrowhead (globals in this build's order; X_k only
  /// over its columns [0, xcols_k)); the solver keeps none (global_covariance and take_arrow
  /// then refuse until the next build and solve). pose_blocks[k]: the pose block (6 tangent
  /// dimensions) of node first + k, one per node. False (nothing moved) when a pose block is
  /// not a variable of its node in this build, or before a solve().
  bool take_arrow(const std::vector<const double*>& pose_blocks, BandArrow& a);

  static constexpr int kMaxParams = 6;
  static constexpr int kMaxDim = 32;  ///< Of one parameter block (Plus buffers).
  /// Of one node's tangent vector: 18 + biases, plus the carrier-multipath states of the arcs
  /// spanning the node with tight.phase_mp_tau_s (dense per-node algebra, no fixed buffers).
  static constexpr int kMaxNodeDim = 96;
  static constexpr int kMaxGlobalDim = 2000;

 private:
  struct Block {
    double* x;
    int size;
    int tangent;
    const ceres::Manifold* manifold;  // nullptr: Euclidean
    int node;                         // relative to first_; n_: a global (border) block
    int offset;                       // in the node's tangent vector
  };
  struct Term {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    int node;  // relative index of the oldest variable node
    int params;
    double* x[kMaxParams];
    int block[kMaxParams];  // index into blocks_, -1: held constant
  };
  bool evaluate(bool with_jacobians, double* cost);
  /// evaluate()'s normal-equation update for a term of one residual: j its tangent Jacobian
  /// row (the columns of parameter i from col[i]), r its residual (both loss-corrected).
  void accumulate_row(const Term& t, const double* j, double r, const int* col);
  void scale_system();
  /// m = diag(s_row) m diag(s_col) in place (scale_system's node blocks).
  static void scale_block(Eigen::MatrixXd& m, const Eigen::VectorXd& s_row,
                          const Eigen::VectorXd& s_col);
  bool step(double radius, std::vector<Eigen::VectorXd>& dx);
  double model_decrease() const;  // of the last step()
  double gradient_max_norm() const;

  std::vector<Block> blocks_;
  std::vector<Term> terms_;
  int n_ = 0;             // nodes; index n_ of dim_, diag_, grad_, scale_, y_: the globals
  int g_ = 0;             // global tangent dimensions (0: a plain band)
  std::vector<int> dim_;  // tangent dimension per node, then the globals'
  // Border: X_[k] = H_k,g over the global columns [0, xcols_[k]); xglob_[k]: the global
  // columns of node k's terms (sorted); glast_[c]: the last node whose terms touch global column
  // c (-1: none). The step (batch_band_step.cpp) keeps per node the coupling Y_k of node k with
  // the live globals yk_[k] over the columns fk_[k], and per global eliminated inside the sweep
  // its pivot record.
  std::vector<Eigen::MatrixXd> X_;
  std::vector<int> xcols_, glast_;
  std::vector<std::vector<int>> xglob_;
  struct Eliminated {
    int column;         // global column
    int before_node;    // eliminated after node before_node - 1, before node before_node
    double pivot, rhs;  // G_jj and z_j at its elimination
    Eigen::VectorXd u;  // its coupling with node before_node
    Eigen::VectorXd r;  // G_:,j over all globals (0 at the eliminated ones)
  };
  std::vector<Eliminated> eliminated_;
  std::vector<Eigen::MatrixXd> yk_;
  std::vector<std::vector<int>> fk_;
  Eigen::MatrixXd gs_, ycur_, yprev_, gsub_;
  Eigen::VectorXd zg_, zbar_;
  Eigen::LLT<Eigen::MatrixXd> gfac_;
  int residuals_ = 0;
  // Normal equations: diag_[i] = H_ii, off_[i] = H_i,i+1 (scaled to S H S after each
  // evaluation, scale_system), grad_[i] = g_i (unscaled); the Jacobi scale S per node (fixed
  // after the first evaluation, as Ceres), the factorisation and the last scaled step y_.
  std::vector<Eigen::MatrixXd> diag_, off_;
  std::vector<Eigen::VectorXd> grad_, scale_, y_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> schur_;
  std::vector<double> plus_jac_;  // per manifold block: PlusJacobian (size x tangent, row-major)
  std::vector<int> plus_jac_at_;
  // Per-term scratch.
  std::vector<double> r_buf_, jt_buf_, jac_;
  Eigen::MatrixXd a_, b_;
  Eigen::VectorXd t_;
};

}  // namespace plnav::fgo::detail
