// Fixed-lag marginalisation checked exactly (issue 9 item 5). On a chain whose factors are
// linear in the states, Gaussian elimination of the oldest node into a LinearPrior is exact, so
// the sliding window (src/fgo/fixed_lag/window.hpp, the same code the smoothers run) must reproduce
// the batch solution over the factors seen so far: every window mean, the marginal covariance of
// its oldest and newest node, and the prior's information (the Schur complement of all marginalised
// factors onto the front node). The closed forms come from the full information matrix.
#include <random>

#include <gtest/gtest.h>

#include <ceres/sized_cost_function.h>
#include <Eigen/Dense>

#include "fgo/fixed_lag/window.hpp"

namespace plnav::fgo {
namespace {

using detail::kMotionBlock;
using detail::kPoseBlock;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Linear state of a node: the pose block's position (3) and the motion block (9). The pose's
// rotation is untouched by every factor (it stays at identity and carries no information).
constexpr int kDim = 12;

/// r = sum_b A_b s_b - z over the nodes at offsets 0..(A.cols() / kDim - 1) of the owner.
class LinearChainFactor final : public ceres::CostFunction {
 public:
  LinearChainFactor(MatrixXd A, VectorXd z) : A_(std::move(A)), z_(std::move(z)) {
    set_num_residuals(static_cast<int>(A_.rows()));
    for (int n = 0; n < A_.cols() / kDim; ++n) {
      mutable_parameter_block_sizes()->push_back(7);
      mutable_parameter_block_sizes()->push_back(9);
    }
  }
  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const int nodes = static_cast<int>(A_.cols()) / kDim;
    Eigen::Map<VectorXd> r(residuals, A_.rows());
    r = -z_;
    for (int n = 0; n < nodes; ++n) {
      r += A_.middleCols(n * kDim, 3) * Eigen::Map<const Eigen::Vector3d>(x[2 * n]);
      r += A_.middleCols(n * kDim + 3, 9) * Eigen::Map<const VectorXd>(x[2 * n + 1], 9);
      if (!jac) continue;
      if (jac[2 * n]) {
        Eigen::Map<RowMat> J(jac[2 * n], A_.rows(), 7);
        J.setZero();
        J.leftCols(3) = A_.middleCols(n * kDim, 3);
      }
      if (jac[2 * n + 1])
        Eigen::Map<RowMat>(jac[2 * n + 1], A_.rows(), 9) = A_.middleCols(n * kDim + 3, 9);
    }
    return true;
  }

 private:
  MatrixXd A_;
  VectorXd z_;
};

/// Holds the pose's rotation at identity (r = the quaternion's vector part), so that the
/// window's normal equations have no null space; it is decoupled from the linear states.
class RotationPin final : public ceres::SizedCostFunction<3, 7> {
 public:
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    for (int i = 0; i < 3; ++i)
      r[i] = x[0][3 + i];
    if (jac && jac[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jac[0]);
      J.setZero();
      J.middleCols<3>(3).setIdentity();
    }
    return true;
  }
};

/// One factor of the chain: first node (absolute index), A over consecutive nodes, z.
struct ChainFactor {
  int first = 0;
  MatrixXd A;
  VectorXd z;
  int nodes() const { return static_cast<int>(A.cols()) / kDim; }
};

struct Chain {
  int n_nodes = 0;
  ChainFactor prior;
  std::vector<ChainFactor> links;                 // links[i]: node i -> i + 1
  std::vector<std::vector<ChainFactor>> measure;  // measure[i]: factors on node i alone
};

Chain make_chain(int n_nodes, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto randn = [&](int r, int c) {
    MatrixXd m(r, c);
    for (double& v : m.reshaped())
      v = nd(gen);
    return m;
  };
  auto sqrt_info = [&](int d, double sigma) {  // well-conditioned, not diagonal
    return ((MatrixXd::Identity(d, d) + 0.2 * randn(d, d)) / sigma).eval();
  };
  Chain c;
  c.n_nodes = n_nodes;
  c.prior = {0, sqrt_info(kDim, 2.0), randn(kDim, 1).col(0)};
  c.measure.resize(size_t(n_nodes));
  for (int i = 0; i < n_nodes; ++i) {
    if (i + 1 < n_nodes) {  // s_{i+1} = F s_i + u + w: r = L (s_{i+1} - F s_i - u)
      const MatrixXd F = MatrixXd::Identity(kDim, kDim) + 0.03 * randn(kDim, kDim);
      const MatrixXd L = sqrt_info(kDim, 0.5);
      MatrixXd A(kDim, 2 * kDim);
      A << -L * F, L;
      c.links.push_back({i, A, L * randn(kDim, 1).col(0)});
    }
    if (i % 4 != 3)  // a measurement gap every fourth node
      c.measure[size_t(i)].push_back({i, sqrt_info(3, 1.0) * randn(3, kDim), randn(3, 1).col(0)});
  }
  return c;
}

/// Normal equations (H, g) over all nodes of the chain from the factors given.
void accumulate(const ChainFactor& f, MatrixXd& H, VectorXd& g) {
  const int o = f.first * kDim, n = f.nodes() * kDim;
  H.block(o, o, n, n) += f.A.transpose() * f.A;
  g.segment(o, n) += f.A.transpose() * f.z;
}

/// Factors present after node k was added: the prior, measurements on nodes <= k, links < k.
/// skip_measurement_of: drop that node's measurements (the sensitivity variant), -1 = none.
void batch_normal_equations(const Chain& c, int k, MatrixXd& H, VectorXd& g,
                            int skip_measurement_of = -1) {
  H = MatrixXd::Zero(c.n_nodes * kDim, c.n_nodes * kDim);
  g = VectorXd::Zero(c.n_nodes * kDim);
  accumulate(c.prior, H, g);
  for (int i = 0; i <= k; ++i) {
    if (i != skip_measurement_of)
      for (const ChainFactor& f : c.measure[size_t(i)])
        accumulate(f, H, g);
    if (i < k) accumulate(c.links[size_t(i)], H, g);
  }
}

detail::WindowFactor window_factor(const ChainFactor& f) {
  detail::WindowFactor w{std::make_unique<LinearChainFactor>(f.A, f.z), nullptr, {}};
  for (int n = 0; n < f.nodes(); ++n) {
    w.blocks.push_back({n, kPoseBlock});
    w.blocks.push_back({n, kMotionBlock});
  }
  return w;
}

VectorXd node_state(const detail::WindowNode& n) {
  VectorXd s(kDim);
  s << Eigen::Map<const Eigen::Vector3d>(n.x.pose), Eigen::Map<const VectorXd>(n.x.motion, 9);
  return s;
}

/// Information of the window's own factors (prior terms + nodes' factors) at its current state,
/// in the window's node order; include_prior = false is the "lost prior" variant.
void window_normal_equations(detail::SlidingWindow& w, bool include_prior, MatrixXd& H,
                             VectorXd& g) {
  const auto& nodes = w.nodes();
  const int n = static_cast<int>(nodes.size()) * kDim;
  H = MatrixXd::Zero(n, n);
  g = VectorXd::Zero(n);
  auto add = [&](const detail::WindowFactor& f, int owner) {
    const int nr = f.cost->num_residuals();
    std::vector<const double*> params;
    std::vector<RowMat> Jb;
    std::vector<double*> jp;
    for (const auto& b : f.blocks) {
      params.push_back(nodes[size_t(owner + b.first)]->block(b.second));
      Jb.emplace_back(nr, detail::block_size(b.second));
    }
    for (RowMat& J : Jb)
      jp.push_back(J.data());
    VectorXd r(nr);
    ASSERT_TRUE(f.cost->Evaluate(params.data(), r.data(), jp.data()));
    MatrixXd J = MatrixXd::Zero(nr, n);
    for (size_t b = 0; b < f.blocks.size(); ++b) {
      const int col = (owner + f.blocks[b].first) * kDim;
      if (f.blocks[b].second == kPoseBlock) J.middleCols(col, 3) += Jb[b].leftCols(3);
      if (f.blocks[b].second == kMotionBlock) J.middleCols(col + 3, 9) += Jb[b];
    }
    // Residual r = J s - z at the current s: the normal equations are H s = J^T (J s - r).
    VectorXd s(n);
    for (size_t i = 0; i < nodes.size(); ++i)
      s.segment(int(i) * kDim, kDim) = node_state(*nodes[i]);
    H += J.transpose() * J;
    g += J.transpose() * (J * s - r);
  };
  if (include_prior)
    for (const detail::WindowFactor& f : w.prior())
      add(f, 0);
  for (size_t i = 0; i < nodes.size(); ++i)
    for (const detail::WindowFactor& f : nodes[i]->factors)
      add(f, int(i));
}

double max_rel(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(FixedLagExact, LinearChainMarginalsEqualBatch) {
  constexpr int kNodes = 24, kWindow = 5;
  const Chain c = make_chain(kNodes, 11);
  FgoOptions opt;
  opt.window_nodes = kWindow;
  // A linear problem: Gauss-Newton is exact in one step; LM's damping (1 / radius) leaves a
  // relative error ~1e-10 that a second iteration removes. Tolerances tight enough that the
  // window's LM (src/fgo/band/window_solve.cpp) stops only at the exact solution.
  opt.window_iterations = 20;
  opt.window_function_tolerance = 1e-16;
  opt.gradient_tolerance = 1e-16;
  opt.parameter_tolerance = 1e-16;
  detail::SlidingWindow w(opt, detail::WindowLayout{});
  w.add_prior(window_factor(c.prior));
  SmootherReport report;
  // Tolerance 1e-9 (relative to the largest entry, which is O(1-10)): Cholesky and eigen-solves on
  // 12-24-dimensional systems with condition numbers ~1e3 lose ~1e-13.
  constexpr double kTol = 1e-9;
  double worst_mean = 0.0, worst_solved = 0.0, worst_cov = 0.0, worst_prior = 0.0,
         lost_prior_min = 1e300;
  for (int k = 0; k < kNodes; ++k) {
    auto node = std::make_unique<detail::WindowNode>();
    node->t_s = k;
    node->x.pose[6] = 1.0;  // identity rotation (x y z w)
    if (k > 0) {
      std::copy_n(w.nodes().back()->x.pose, 7, node->x.pose);  // start: the previous state
      std::copy_n(w.nodes().back()->x.motion, 9, node->x.motion);
      w.nodes().back()->factors.push_back(window_factor(c.links[size_t(k - 1)]));
    }
    for (const ChainFactor& f : c.measure[size_t(k)])
      node->factors.push_back(window_factor(f));
    node->factors.push_back({std::make_unique<RotationPin>(), nullptr, {{0, kPoseBlock}}});
    w.nodes().push_back(std::move(node));
    w.solve(report);

    MatrixXd H, Hw;
    VectorXd g, gw;
    batch_normal_equations(c, k, H, g);
    const int first = k + 1 - static_cast<int>(w.nodes().size());
    // Nodes after k carry no factor yet: solve on the nodes 0..k only.
    const int n = (k + 1) * kDim;
    const Eigen::LDLT<MatrixXd> ldlt(H.topLeftCorner(n, n));
    const VectorXd mean = ldlt.solve(g.head(n));
    const MatrixXd cov = ldlt.solve(MatrixXd::Identity(n, n));
    window_normal_equations(w, true, Hw, gw);
    const MatrixXd cov_w = Hw.inverse();
    // The window's own Gauss-Newton solution (exact for linear factors) and the LM answer.
    const VectorXd mean_w = Hw.ldlt().solve(gw);
    for (size_t i = 0; i < w.nodes().size(); ++i) {
      const VectorXd batch_i = mean.segment((first + int(i)) * kDim, kDim);
      worst_mean = std::max(worst_mean, max_rel(mean_w.segment(int(i) * kDim, kDim), batch_i));
      worst_solved = std::max(worst_solved, max_rel(node_state(*w.nodes()[i]), batch_i));
    }
    const int last = static_cast<int>(w.nodes().size()) - 1;
    for (int i : {0, last})
      worst_cov = std::max(worst_cov,
                           max_rel(cov_w.block(i * kDim, i * kDim, kDim, kDim),
                                   cov.block((first + i) * kDim, (first + i) * kDim, kDim, kDim)));
    if (first > 0) {  // sensitivity: the same window without its marginalisation prior
      window_normal_equations(w, false, Hw, gw);
      const VectorXd lost = Hw.completeOrthogonalDecomposition().solve(gw);
      lost_prior_min =
          std::min(lost_prior_min, max_rel(lost.tail(kDim), mean.segment(k * kDim, kDim)));
    }

    if (static_cast<int>(w.nodes().size()) <= kWindow) continue;
    w.marginalise_front();
    // The prior on the new front node j: Schur complement onto s_j of every factor owned by the
    // nodes before j (the prior, their measurements, the links up to j).
    const int j = first + 1, m = j * kDim;
    MatrixXd Hp = MatrixXd::Zero(H.rows(), H.cols());
    VectorXd gp = VectorXd::Zero(H.rows());
    accumulate(c.prior, Hp, gp);
    for (int i = 0; i < j; ++i) {
      for (const ChainFactor& f : c.measure[size_t(i)])
        accumulate(f, Hp, gp);
      accumulate(c.links[size_t(i)], Hp, gp);
    }
    const MatrixXd Hmm = Hp.topLeftCorner(m, m), Hjm = Hp.block(m, 0, kDim, m);
    const MatrixXd schur = Hp.block(m, m, kDim, kDim) - Hjm * Hmm.ldlt().solve(Hjm.transpose());
    ASSERT_EQ(w.prior().size(), 1u);
    window_normal_equations(w, true, Hw, gw);
    MatrixXd Hw_np;
    window_normal_equations(w, false, Hw_np, gw);
    const MatrixXd prior_info = (Hw - Hw_np).topLeftCorner(kDim, kDim);
    worst_prior = std::max(worst_prior, max_rel(prior_info, schur));
  }
  std::printf(
      "fixed lag exact: worst relative error mean %.2e (window solve %.2e), marginal cov %.2e, "
      "prior information %.2e; without the prior the newest mean is off by >= %.2e\n",
      worst_mean, worst_solved, worst_cov, worst_prior, lost_prior_min);
  EXPECT_LT(worst_mean, kTol);
  // The window's LM answer stops at its step tolerance after roundoff-rejected steps (measured
  // <= 4e-8 with ceres::Solve, 4.8e-9 with the banded solve): a check that the smoother solves what
  // was marginalised.
  EXPECT_LT(worst_solved, 1e-6);
  EXPECT_LT(worst_cov, kTol);
  EXPECT_LT(worst_prior, kTol);
  // The check can fail: losing the marginalisation prior moves the newest estimate by far more
  // than the tolerance at every step after the first marginalisation.
  EXPECT_GT(lost_prior_min, 1e3 * kTol);
}

TEST(FixedLagExact, LostMeasurementTermIsDetected) {
  // The batch marginal is sensitive to a single marginalised factor: dropping node 0's
  // measurement moves the newest node's batch mean by far more than the 1e-9 tolerance, so a
  // marginalisation that lost it could not pass the test above.
  const Chain c = make_chain(24, 11);
  constexpr int k = 8, n = (k + 1) * kDim;  // the newest node, three marginalisations later
  MatrixXd H, H0;
  VectorXd g, g0;
  batch_normal_equations(c, k, H, g);
  batch_normal_equations(c, k, H0, g0, 0);
  const VectorXd a = H.topLeftCorner(n, n).ldlt().solve(g.head(n));
  const VectorXd b = H0.topLeftCorner(n, n).ldlt().solve(g0.head(n));
  const double d = max_rel(a.tail(kDim), b.tail(kDim));
  std::printf("dropping node 0's measurement moves node %d's causal batch mean by %.2e\n", k, d);
  EXPECT_GT(d, 1e-6);
}

}  // namespace
}  // namespace plnav::fgo
