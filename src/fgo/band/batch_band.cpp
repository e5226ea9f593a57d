// Levenberg-Marquardt on the chain's band structure for the batch and its warm-start chunks
// (batch_band.hpp). ceres::Solve spent most of the 1 h batch's solve outside the factors:
// building the block-sparse Jacobian and J^T J, CHOLMOD's symbolic and numeric factorisation and
// their allocations, once per chunk and once for the full solve (docs/fgo.md "Batch scale").
// Here the normal equations are accumulated per node directly from each residual block's
// Jacobian and factorised node by node, as the fixed-lag window does (window_solve.cpp), with
// Ceres' step control so that the batch reaches the same optimum.
#include "batch_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "../factors/loss_correction.hpp"

namespace plnav::fgo::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool BandLm::build(const ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
                   const std::unordered_map<const double*, int>& node_of, int first, int end,
                   bool globals) {
  blocks_.clear();
  terms_.clear();
  residuals_ = 0;
  const int n = end - first;
  if (n < 1) return false;
  n_ = n;
  dim_.assign(static_cast<size_t>(n) + 1, 0);
  xcols_.assign(static_cast<size_t>(n), 0);
  xglob_.assign(static_cast<size_t>(n), {});
  std::vector<int> term_globals;
  std::unordered_map<const double*, int> index;  // parameter block -> blocks_ (-1: constant)
  index.reserve(4 * static_cast<size_t>(n));
  std::vector<double*> params;
  terms_.reserve(ids.size());
  for (ceres::ResidualBlockId id : ids) {
    problem.GetParameterBlocksForResidualBlock(id, &params);
    if (params.size() > static_cast<size_t>(kMaxParams)) return false;
    Term t{problem.GetCostFunctionForResidualBlock(id),
           problem.GetLossFunctionForResidualBlock(id),
           std::numeric_limits<int>::max(),
           static_cast<int>(params.size()),
           {},
           {}};
    int hi = -1, border_end = 0;
    bool any = false;
    term_globals.clear();
    for (size_t i = 0; i < params.size(); ++i) {
      double* p = params[i];
      t.x[i] = p;
      auto it = index.find(p);
      if (it == index.end()) {
        const auto nit = node_of.find(p);
        const bool constant = problem.IsParameterBlockConstant(p);
        // A variable block that belongs to no node: a global, else not placeable in the band.
        const bool global = !constant && nit == node_of.end();
        if (global && !globals) return false;
        const bool variable = global || (!constant && nit != node_of.end() &&
                                         nit->second >= first && nit->second < end);
        int b = -1;
        if (variable) {
          const int node = global ? n : nit->second - first;
          const int tangent = problem.ParameterBlockTangentSize(p);
          // Plus and the projected gradient work in kMaxDim-sized buffers: a larger block goes
          // to ceres::Solve instead of failing every Plus (and never moving).
          if (problem.ParameterBlockSize(p) > kMaxDim) return false;
          b = static_cast<int>(blocks_.size());
          blocks_.push_back({p, problem.ParameterBlockSize(p), tangent, problem.GetManifold(p),
                             node, dim_[static_cast<size_t>(node)]});
          dim_[static_cast<size_t>(node)] += tangent;
          if (dim_[static_cast<size_t>(node)] > (global ? kMaxGlobalDim : kMaxNodeDim))
            return false;
        }
        it = index.emplace(p, b).first;
      }
      t.block[i] = it->second;
      if (it->second < 0) continue;
      any = true;
      const Block& blk = blocks_[static_cast<size_t>(it->second)];
      if (blk.node == n) {
        border_end = std::max(border_end, blk.offset + blk.tangent);
        for (int c = 0; c < blk.tangent; ++c)
          term_globals.push_back(blk.offset + c);
        continue;
      }
      t.node = std::min(t.node, blk.node);
      hi = std::max(hi, blk.node);
    }
    if (!any) continue;  // all held: a constant term, no part of the minimisation
    if (hi < 0) {
      t.node = n;  // globals only
    } else {
      if (hi - t.node > 1) return false;
      for (int k = t.node; k <= hi; ++k) {
        xcols_[static_cast<size_t>(k)] = std::max(xcols_[static_cast<size_t>(k)], border_end);
        std::vector<int>& xg = xglob_[static_cast<size_t>(k)];
        xg.insert(xg.end(), term_globals.begin(), term_globals.end());
      }
    }
    residuals_ += t.cost->num_residuals();
    terms_.push_back(t);
  }
  plus_jac_at_.assign(blocks_.size(), -1);
  size_t at = 0;
  for (size_t b = 0; b < blocks_.size(); ++b)
    if (blocks_[b].manifold) {
      plus_jac_at_[b] = static_cast<int>(at);
      at += static_cast<size_t>(blocks_[b].size * blocks_[b].tangent);
    }
  plus_jac_.resize(at);
  g_ = dim_[static_cast<size_t>(n)];
  // Index n: the globals (H_gg, their gradient; off_[n] is empty).
  diag_.resize(static_cast<size_t>(n) + 1);
  off_.resize(static_cast<size_t>(n) + 1);
  grad_.resize(static_cast<size_t>(n) + 1);
  X_.resize(g_ > 0 ? static_cast<size_t>(n) : 0);
  glast_.assign(static_cast<size_t>(g_), -1);
  for (int i = 0; i <= n; ++i) {
    const int d = dim_[static_cast<size_t>(i)];
    const int d1 = i + 1 < n ? dim_[static_cast<size_t>(i) + 1] : 0;
    diag_[static_cast<size_t>(i)].resize(d, d);
    off_[static_cast<size_t>(i)].resize(d, d1);
    grad_[static_cast<size_t>(i)].resize(d);
    if (g_ == 0 || i == n) continue;
    X_[static_cast<size_t>(i)].resize(d, xcols_[static_cast<size_t>(i)]);
    std::vector<int>& xg = xglob_[static_cast<size_t>(i)];
    std::sort(xg.begin(), xg.end());
    xg.erase(std::unique(xg.begin(), xg.end()), xg.end());
    for (int c : xg)
      glast_[static_cast<size_t>(c)] = i;
  }
  return true;
}

bool BandLm::evaluate(bool with_jacobians, double* cost) {
  if (with_jacobians) {
    for (size_t i = 0; i < diag_.size(); ++i) {
      diag_[i].setZero();
      off_[i].setZero();
      grad_[i].setZero();
    }
    for (MatrixXd& x : X_)
      x.setZero();
    for (size_t b = 0; b < blocks_.size(); ++b)
      if (blocks_[b].manifold &&
          !blocks_[b].manifold->PlusJacobian(blocks_[b].x, plus_jac_.data() + plus_jac_at_[b]))
        return false;
  }
  double total = 0.0;
  double* jac_ptr[kMaxParams];
  int col[kMaxParams];
  for (const Term& t : terms_) {
    const int nr = t.cost->num_residuals();
    const std::vector<int32_t>& sizes = t.cost->parameter_block_sizes();
    // Maps over buffers that only grow: one allocation for all terms, not three per term.
    if (r_buf_.size() < static_cast<size_t>(nr)) r_buf_.resize(static_cast<size_t>(nr));
    Eigen::Map<VectorXd> r(r_buf_.data(), nr);
    int cols = 0;
    if (with_jacobians) {
      size_t need = 0;
      for (int i = 0; i < t.params; ++i)
        need += static_cast<size_t>(nr * sizes[static_cast<size_t>(i)]);
      if (jac_.size() < need) jac_.resize(need);
      size_t o = 0;
      for (int i = 0; i < t.params; ++i) {
        // Held blocks get no Jacobian (as Ceres passes them).
        jac_ptr[i] = t.block[i] >= 0 ? jac_.data() + o : nullptr;
        o += static_cast<size_t>(nr * sizes[static_cast<size_t>(i)]);
        col[i] = cols;
        if (t.block[i] >= 0) cols += blocks_[static_cast<size_t>(t.block[i])].tangent;
      }
    }
    if (!t.cost->Evaluate(t.x, r.data(), with_jacobians ? jac_ptr : nullptr)) return false;
    if (!r.allFinite()) return false;
    if (!with_jacobians) {
      total += correct_for_loss(t.loss, r, Eigen::Map<MatrixXd>(nullptr, 0, 0));
      continue;
    }
    // Tangent Jacobian of the term's variable blocks, columns in parameter order.
    if (jt_buf_.size() < static_cast<size_t>(nr * cols))
      jt_buf_.resize(static_cast<size_t>(nr * cols));
    Eigen::Map<MatrixXd> jt(jt_buf_.data(), nr, cols);
    for (int i = 0; i < t.params; ++i) {
      if (t.block[i] < 0) continue;
      const Block& b = blocks_[static_cast<size_t>(t.block[i])];
      const Eigen::Map<const RowMat> J(jac_ptr[i], nr, b.size);
      if (!J.allFinite()) return false;
      if (b.manifold) {
        const Eigen::Map<const RowMat> P(
            plus_jac_.data() + plus_jac_at_[static_cast<size_t>(t.block[i])], b.size, b.tangent);
        jt.middleCols(col[i], b.tangent).noalias() = J.lazyProduct(P);
      } else {
        jt.middleCols(col[i], b.tangent) = J;
      }
    }
    total += correct_for_loss(t.loss, r, jt);
    if (nr == 1) {
      accumulate_row(t, jt.data(), r[0], col);
      continue;
    }
    for (int i = 0; i < t.params; ++i) {
      if (t.block[i] < 0) continue;
      const Block& bi = blocks_[static_cast<size_t>(t.block[i])];
      const auto Ji = jt.middleCols(col[i], bi.tangent);
      grad_[static_cast<size_t>(bi.node)].segment(bi.offset, bi.tangent).noalias() +=
          Ji.transpose() * r;
      for (int j = 0; j < t.params; ++j) {
        if (t.block[j] < 0) continue;
        const Block& bj = blocks_[static_cast<size_t>(t.block[j])];
        if (bi.node > bj.node) continue;  // the lower off-diagonal block is off_'s transpose
        const auto Jj = jt.middleCols(col[j], bj.tangent);
        MatrixXd& H = bi.node == bj.node ? diag_[static_cast<size_t>(bi.node)]
                      : bj.node == n_    ? X_[static_cast<size_t>(bi.node)]
                                         : off_[static_cast<size_t>(bi.node)];
        H.block(bi.offset, bj.offset, bi.tangent, bj.tangent).noalias() +=
            Ji.transpose().lazyProduct(Jj);
      }
    }
  }
  *cost = total;
  return std::isfinite(total);
}

void BandLm::accumulate_row(const Term& t, const double* j, double r, const int* col) {
  // One residual: g += J^T r and H += J^T J entry by entry (the same products and sums as the
  // Eigen expressions of the general case, without their dispatch per block pair).
  for (int i = 0; i < t.params; ++i) {
    if (t.block[i] < 0) continue;
    const Block& bi = blocks_[static_cast<size_t>(t.block[i])];
    const double* ji = j + col[i];
    double* g = grad_[static_cast<size_t>(bi.node)].data() + bi.offset;
    for (int a = 0; a < bi.tangent; ++a)
      g[a] += ji[a] * r;
    for (int k = 0; k < t.params; ++k) {
      if (t.block[k] < 0) continue;
      const Block& bk = blocks_[static_cast<size_t>(t.block[k])];
      if (bi.node > bk.node) continue;  // the lower off-diagonal block is off_'s transpose
      const double* jk = j + col[k];
      MatrixXd& H = bi.node == bk.node ? diag_[static_cast<size_t>(bi.node)]
                    : bk.node == n_    ? X_[static_cast<size_t>(bi.node)]
                                       : off_[static_cast<size_t>(bi.node)];
      for (int b = 0; b < bk.tangent; ++b) {
        double* h = &H(bi.offset, bk.offset + b);
        const double jb = jk[b];
        for (int a = 0; a < bi.tangent; ++a)
          h[a] += ji[a] * jb;
      }
    }
  }
}

void BandLm::scale_system() {
  // S H S in place (Ceres scales the Jacobian's columns by S, the same to rounding).
  const size_t n = static_cast<size_t>(n_);
  if (g_ > 0) {
    const VectorXd& sg = scale_[n];
    for (Eigen::Index c = 0; c < g_; ++c) {
      diag_[n].col(c) *= sg[c];
      diag_[n].row(c) *= sg[c];
    }
    for (size_t i = 0; i < n; ++i)
      scale_block(X_[i], scale_[i], sg);
  }
  for (size_t i = 0; i < n; ++i) {
    scale_block(diag_[i], scale_[i], scale_[i]);
    if (i + 1 < n) scale_block(off_[i], scale_[i], scale_[i + 1]);
  }
}

void BandLm::scale_block(MatrixXd& m, const VectorXd& s_row, const VectorXd& s_col) {
  // m_rc (s_col)_c (s_row)_r in that order: the bits of scaling every column, then every row,
  // in one pass down the columns.
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    const double sc = s_col[c];
    double* x = m.col(c).data();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      x[r] = x[r] * sc * s_row[r];
  }
}

double BandLm::gradient_max_norm() const {
  // Ceres' projected gradient: |x - Plus(x, -g)|_inf in the ambient space.
  double g_max = 0.0;
  // Not std::max, which drops a NaN operand: a NaN entry makes g_max NaN (and inf below).
  auto take = [&g_max](double v) {
    if (!(std::abs(v) <= g_max)) g_max = std::abs(v);
  };
  double out[kMaxDim], minus_g[kMaxDim];
  for (const Block& b : blocks_) {
    const double* g = grad_[static_cast<size_t>(b.node)].data() + b.offset;
    if (!b.manifold) {
      for (int j = 0; j < b.tangent; ++j)
        take(g[j]);
      continue;
    }
    for (int j = 0; j < b.tangent; ++j)
      minus_g[j] = -g[j];
    if (b.size > kMaxDim || !b.manifold->Plus(b.x, minus_g, out))
      return std::numeric_limits<double>::infinity();
    for (int j = 0; j < b.size; ++j)
      take(b.x[j] - out[j]);
  }
  // A non-finite gradient must not pass the gradient tolerance.
  return std::isfinite(g_max) ? g_max : std::numeric_limits<double>::infinity();
}

}  // namespace plnav::fgo::detail
