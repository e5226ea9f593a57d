// Marginal pose covariances of a chain problem from its block-tridiagonal information matrix
// (docs/fgo.md "Consistency checks"): the same Gauss-Newton covariance (J^T J)^-1 as
// ceres::Covariance, by the forward Schur complements and the backward (Rauch-Tung-Striebel
// like) recursion of a block-tridiagonal inverse, O(nodes * dim^3), deterministic.
#include <algorithm>
#include <unordered_map>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "../graph/graph.hpp"
#include "batch_band.hpp"

namespace plnav::fgo::detail {

namespace {

/// Fills a from problem's Jacobian (node k's columns: pose, motion, extras[k]; a.pose_at all
/// 0); false when a residual couples nodes more than one apart.
bool bc_information(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
                    const std::vector<double*>& globals, BandArrow& a) {
  const size_t n = c.nodes.size();
  ceres::Problem::EvaluateOptions eo;
  a.start.assign(n + 1, 0);
  a.pose_at.assign(n, 0);
  int col = 0;
  for (size_t k = 0; k < n; ++k) {
    a.start[k] = col;
    eo.parameter_blocks.push_back(const_cast<double*>(c.blocks[k].pose));
    eo.parameter_blocks.push_back(const_cast<double*>(c.blocks[k].motion));
    col += kPoseTangent + kMotionSize;
    if (k < extras.size())
      for (double* p : extras[k]) {
        eo.parameter_blocks.push_back(p);
        col += problem.ParameterBlockTangentSize(p);
      }
  }
  a.start[n] = col;
  int ng = 0;
  for (double* g : globals) {
    eo.parameter_blocks.push_back(g);
    ng += problem.ParameterBlockTangentSize(g);
  }
  // Every parameter block must be a node's or a global one.
  if (static_cast<int>(eo.parameter_blocks.size()) != problem.NumParameterBlocks()) return false;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(eo, nullptr, nullptr, nullptr, &J)) return false;
  a.D.assign(n, {});
  a.B.assign(n, {});
  a.X.assign(n, {});
  a.xcols.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const int d = a.start[k + 1] - a.start[k];
    a.D[k] = Eigen::MatrixXd::Zero(d, d);
    a.X[k] = Eigen::MatrixXd::Zero(d, ng);
    if (k + 1 < n) a.B[k] = Eigen::MatrixXd::Zero(d, a.start[k + 2] - a.start[k + 1]);
  }
  a.Hgg = Eigen::MatrixXd::Zero(ng, ng);
  const int first_global = a.start[n];
  auto node_of = [&](int column) {
    return static_cast<size_t>(std::upper_bound(a.start.begin(), a.start.end() - 1, column) -
                               a.start.begin() - 1);
  };
  // Per row: each entry's node (n: a global) and column within its node's block, found once
  // (not per pair), then the products of all entry pairs.
  std::vector<size_t> node(16);
  std::vector<int> local(16);
  for (int r = 0; r < J.num_rows; ++r) {
    const int b = J.rows[static_cast<size_t>(r)], e = J.rows[static_cast<size_t>(r) + 1];
    if (b == e) continue;
    const size_t m = static_cast<size_t>(e - b);
    node.resize(m);
    local.resize(m);
    size_t lo = n;
    for (size_t i = 0; i < m; ++i) {
      const int ci = J.cols[static_cast<size_t>(b) + i];
      node[i] = ci >= first_global ? n : node_of(ci);
      local[i] = ci - (ci >= first_global ? first_global : a.start[node[i]]);
      lo = std::min(lo, node[i]);  // columns are sorted: the first entry's node is the lowest
    }
    const double* v = J.values.data() + b;
    for (size_t i = 0; i < m; ++i) {
      const size_t ni = node[i];
      if (ni != n && ni > lo + 1) return false;
      const int li = local[i];
      for (size_t j = 0; j < m; ++j) {
        const size_t nj = node[j];
        const double vij = v[i] * v[j];
        if (ni == n) {
          if (nj == n) a.Hgg(li, local[j]) += vij;
          continue;  // the node-global pairs are taken from the node side
        }
        if (nj == n) {
          a.X[ni](li, local[j]) += vij;
          a.xcols[ni] = std::max(a.xcols[ni], local[j] + 1);
        } else if (ni == nj) {
          a.D[ni](li, local[j]) += vij;
        } else if (ni < nj) {
          a.B[ni](li, local[j]) += vij;
        }
      }
    }
  }
  return true;
}

/// The globals' covariance alone: the forward sweep with the Cholesky factors L_k of the
/// Schur complements, V = L_{k−1}⁻¹ B_{k−1}, S_k = D_k − VᵀV, Ybar_k = L_k⁻¹ (X_k − Vᵀ Ybar_{k−1})
/// and Q_g = (H_gg − Σ Ybar_kᵀ Ybar_k)⁻¹: no per-node inverse and no backward sweep.
bool bc_global_covariance(const BandArrow& a, Eigen::MatrixXd* global_cov) {
  const size_t n = a.D.size();
  const long ng = a.Hgg.rows();
  Eigen::MatrixXd Sg = a.Hgg, S, V, Y, Ybar;
  Eigen::LLT<Eigen::MatrixXd> f[2];  // node k's factor in f[k % 2]
  for (size_t k = 0; k < n; ++k) {
    Eigen::LLT<Eigen::MatrixXd>& llt = f[k % 2];
    S = a.D[k];
    Y = a.X[k];
    if (k > 0) {
      V = a.B[k - 1];
      f[(k - 1) % 2].matrixL().solveInPlace(V);
      S.selfadjointView<Eigen::Lower>().rankUpdate(V.transpose(), -1.0);
      if (ng > 0) Y.noalias() -= V.transpose() * Ybar;
    }
    llt.compute(S);
    if (llt.info() != Eigen::Success) return false;
    if (ng > 0) {
      llt.matrixL().solveInPlace(Y);
      Sg.selfadjointView<Eigen::Lower>().rankUpdate(Y.transpose(), -1.0);
      std::swap(Ybar, Y);
    }
  }
  Eigen::MatrixXd Q;
  if (ng > 0) {
    const Eigen::LLT<Eigen::MatrixXd> lg(Sg);  // lower triangle
    if (lg.info() != Eigen::Success) return false;
    Q = lg.solve(Eigen::MatrixXd::Identity(ng, ng));
    if (!Q.allFinite()) return false;
  }
  if (global_cov) *global_cov = Q;
  return true;
}

}  // namespace

bool band_arrow_covariances(ceres::Problem& problem, const BatchChain& c,
                            const NodeExtraBlocks& extras, const std::vector<double*>& globals,
                            std::vector<Eigen::Matrix<double, 6, 6>>* poses,
                            Eigen::MatrixXd* global_cov) {
  if (c.nodes.empty()) return false;
  BandArrow a;
  if (!bc_information(problem, c, extras, globals, a)) return false;
  if (!poses) return bc_global_covariance(a, global_cov);
  return arrow_covariances(a, *poses, global_cov);
}

bool arrow_covariances(BandArrow& a, std::vector<Eigen::Matrix<double, 6, 6>>& poses,
                       Eigen::MatrixXd* global_cov) {
  const size_t n = a.D.size();
  if (n == 0 || a.pose_at.size() != n) return false;
  // Forward: S_k = D_k − B_{k−1}ᵀ S_{k−1}⁻¹ B_{k−1}, and Y_k = X_k − B_{k−1}ᵀ S_{k−1}⁻¹ Y_{k−1}
  // (the forward sweep of H_xx W = X); backward: W_k = S_k⁻¹ (Y_k − B_k W_{k+1}) = (H_xx⁻¹ X)_k
  // and Σ_k = S_k⁻¹ + G_k Σ_{k+1} G_kᵀ, G_k = S_k⁻¹ B_k, the blocks of H_xx⁻¹. The global blocks:
  // Q_g = (H_gg − Σ X_kᵀ W_k)⁻¹; a node's marginal is Σ_k + W_k Q_g W_kᵀ.
  // Y_k is formed in place of X_k, Σ Y_kᵀ S_k⁻¹ Y_k (= Σ X_kᵀ W_k) accumulated forward, and W_k
  // made in the backward sweep beside Σ_k: no per-node Y or W is kept.
  // Y_k is zero beyond the columns of the globals met up to node k (c_k): the forward sweep
  // works on those only, and Y_kᵀ S_k⁻¹ Y_k = Ybarᵀ Ybar (Ybar = L_k⁻¹ Y_k) on its lower triangle.
  const long ng = a.Hgg.rows();
  std::vector<Eigen::MatrixXd> Sinv(n);
  Eigen::MatrixXd Sg = a.Hgg, Ybar;
  long cprev = 0;
  for (size_t k = 0; k < n; ++k) {
    Eigen::MatrixXd S = a.D[k];
    const long ck = std::max<long>(cprev, a.xcols[k]);
    if (a.X[k].cols() < ck) {  // a narrow X_k (BandLm::take_arrow): its zero columns made
      const long c0 = a.X[k].cols();
      a.X[k].conservativeResize(Eigen::NoChange, ck);
      a.X[k].rightCols(ck - c0).setZero();
    }
    if (k > 0) {
      S -= a.B[k - 1].transpose() * Sinv[k - 1] * a.B[k - 1];
      if (cprev > 0)
        a.X[k].leftCols(cprev) -=
            a.B[k - 1].transpose() * (Sinv[k - 1] * a.X[k - 1].leftCols(cprev));
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return false;
    Sinv[k] = llt.solve(Eigen::MatrixXd::Identity(S.rows(), S.cols()));
    if (!Sinv[k].allFinite()) return false;
    if (ck > 0) {
      Ybar = a.X[k].leftCols(ck);
      llt.matrixL().solveInPlace(Ybar);
      Sg.topLeftCorner(ck, ck).selfadjointView<Eigen::Lower>().rankUpdate(Ybar.transpose(), -1.0);
    }
    cprev = ck;
  }
  Eigen::MatrixXd Q;
  if (ng > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(Sg);  // lower triangle
    if (llt.info() != Eigen::Success) return false;
    Q = llt.solve(Eigen::MatrixXd::Identity(ng, ng));
    if (!Q.allFinite()) return false;
  }
  if (global_cov) *global_cov = Q;
  Eigen::MatrixXd W;  // W_k = (H_xx⁻¹ X)_k, from W_{k+1}
  auto pose_block = [&](const Eigen::MatrixXd& sigma, size_t k) {
    const int o = a.pose_at[k];
    Eigen::Matrix<double, 6, 6> P = sigma.block<6, 6>(o, o);
    if (ng > 0) P += W.middleRows<6>(o) * Q * W.middleRows<6>(o).transpose();
    return P;
  };
  poses.assign(n, Eigen::Matrix<double, 6, 6>::Zero());
  Eigen::MatrixXd sigma = Sinv[n - 1], T;
  if (ng > 0) {
    // X_k's columns beyond its own are zero: X_k − B_k W_{k+1} = −B_k W_{k+1} there.
    W.setZero(Sinv[n - 1].rows(), ng);
    const long c = a.X[n - 1].cols();
    W.leftCols(c) = Sinv[n - 1] * a.X[n - 1];
  }
  poses[n - 1] = pose_block(sigma, n - 1);
  for (size_t k = n - 1; k-- > 0;) {
    const Eigen::MatrixXd G = Sinv[k] * a.B[k];
    sigma = Sinv[k] + G * sigma * G.transpose();
    if (ng > 0) {
      T.noalias() = -(a.B[k] * W);
      T.leftCols(a.X[k].cols()) += a.X[k];
      W.noalias() = Sinv[k] * T;
    }
    poses[k] = pose_block(sigma, k);
  }
  return true;
}

bool band_pose_covariances(ceres::Problem& problem, const BatchChain& c,
                           const NodeExtraBlocks& extras,
                           std::vector<Eigen::Matrix<double, 6, 6>>& out) {
  // Parameter blocks of no node (the carrier-phase arc ambiguities) are the arrow's globals.
  std::unordered_map<const double*, int> node_of = node_of_blocks(c, extras);
  std::vector<double*> all, globals;
  problem.GetParameterBlocks(&all);
  for (double* p : all)
    if (!node_of.count(p)) {
      if (problem.IsParameterBlockConstant(p)) return false;
      globals.push_back(p);
    }
  return band_arrow_covariances(problem, c, extras, globals, &out, nullptr);
}

}  // namespace plnav::fgo::detail
