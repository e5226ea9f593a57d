// BandLm's damped Gauss-Newton step and its model decrease (batch_band.hpp): the block-
// tridiagonal Cholesky node by node and, with global blocks, their elimination in the same
// sweep. A global (a carrier-phase arc's ambiguity) is eliminated right after the last node that
// touches it, so the sweep carries only the globals alive at a node (about one per tracked
// signal), not every global met so far: the coupling of an eliminated global with the nodes
// after it would otherwise fill in every later node's border row.
#include <algorithm>
#include <unordered_map>

#include "batch_band.hpp"

namespace plnav::fgo::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

bool BandLm::step(double radius, std::vector<VectorXd>& dx) {
  // Solves (S H S + D / radius) y = -S g, dx = S y, with D = diag(S H S) clamped as Ceres'
  // LevenbergMarquardtStrategy (min/max_lm_diagonal defaults): Schur elimination node by node.
  // diag_ and off_ hold S H S already (scale_system).
  // Forward: S_i = A_i - V^T V with V = L_{i-1}^-1 B_{i-1} (L L^T = S_{i-1}), z_i = b_i -
  // B_{i-1}^T S_{i-1}^-1 z_{i-1}; backward: y_i = S_i^-1 (z_i - B_i y_{i+1}).
  // Globals: F, the live globals, have the coupling Y_i (d_i x |F|) with node i: Y_i = X_i -
  // V^T Ybar_{i-1}, Ybar = L^-1 Y; their Schur complement G -= Ybar^T Ybar, z_g -= Ybar^T
  // L^-1 z_i. A global whose last node is i-1 is eliminated before node i: with u its
  // coupling with node i, r = G_:,j and p = G_jj: A_i -= u u^T / p, Y_i -= u r_F^T / p, G -= r
  // r^T / p, z_i -= u z_j / p, z_g -= r z_j / p. Back substitution in the reverse order:
  // y_i = S_i^-1 (z_i - B_i y_{i+1} - Y_i y_F), y_j = (z_j - r^T y_g - u^T y_i) / p.
  const size_t n = static_cast<size_t>(n_);
  const bool border = g_ > 0;
  schur_.resize(n);
  y_.resize(n + 1);
  dx.resize(n + 1);
  const auto damp = [radius](MatrixXd& m, const MatrixXd& h) {
    constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
    m.diagonal() += h.diagonal().cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal) / radius;
  };
  std::vector<char> gone;  // per global column: eliminated in the sweep
  std::vector<int> live, next;
  if (border) {
    gs_ = diag_[n];  // full (evaluate fills both triangles)
    damp(gs_, diag_[n]);
    zg_ = -scale_[n].cwiseProduct(grad_[n]);
    gone.assign(static_cast<size_t>(g_), 0);
    eliminated_.clear();
    yk_.resize(n);
    fk_.resize(n);
  }
  for (size_t i = 0; i < n; ++i) {
    a_ = diag_[i];
    damp(a_, diag_[i]);
    y_[i] = -scale_[i].cwiseProduct(grad_[i]);
    if (border) {
      // F for node i: the live globals, then node i's new ones.
      next = live;
      for (int c : xglob_[i])
        if (std::find(next.begin(), next.end(), c) == next.end()) next.push_back(c);
      ycur_.setZero(a_.rows(), static_cast<Eigen::Index>(next.size()));
      for (size_t q = 0; q < next.size(); ++q)
        if (next[q] < X_[i].cols()) ycur_.col(static_cast<Eigen::Index>(q)) = X_[i].col(next[q]);
    }
    if (i > 0) {
      b_ = off_[i - 1];
      schur_[i - 1].matrixL().solveInPlace(b_);
      a_.selfadjointView<Eigen::Lower>().rankUpdate(b_.transpose(), -1.0);
      t_ = y_[i - 1];
      schur_[i - 1].solveInPlace(t_);
      y_[i].noalias() -= off_[i - 1].transpose() * t_;
      if (!live.empty())
        ycur_.leftCols(static_cast<Eigen::Index>(live.size())).noalias() -= b_.transpose() * yprev_;
    }
    // Eliminate the globals whose last node was i - 1.
    for (size_t q = 0; q < next.size();) {
      const int j = next[q];
      if (glast_[static_cast<size_t>(j)] >= static_cast<int>(i)) {
        ++q;
        continue;
      }
      Eliminated e;
      e.column = j;
      e.before_node = static_cast<int>(i);
      e.pivot = gs_(j, j);
      if (!(e.pivot > 0.0)) return false;
      e.rhs = zg_[j];
      e.u = ycur_.col(static_cast<Eigen::Index>(q));
      e.r = gs_.col(j);
      e.r[j] = 0.0;
      gone[static_cast<size_t>(j)] = 1;
      a_.noalias() -= e.u * (e.u.transpose() / e.pivot);
      y_[i].noalias() -= e.u * (e.rhs / e.pivot);
      zg_.noalias() -= e.r * (e.rhs / e.pivot);
      gs_.noalias() -= e.r * (e.r.transpose() / e.pivot);
      gs_.row(j).setZero();
      gs_.col(j).setZero();
      // The other globals' coupling with node i; a global not yet in F that j couples to
      // (a held DD) joins it.
      for (int k = 0; k < g_; ++k) {
        if (k == j || gone[static_cast<size_t>(k)] || e.r[k] == 0.0) continue;
        auto it = std::find(next.begin(), next.end(), k);
        if (it == next.end()) {
          next.push_back(k);
          ycur_.conservativeResize(Eigen::NoChange, ycur_.cols() + 1);
          ycur_.col(ycur_.cols() - 1).setZero();
          it = next.end() - 1;
        }
        ycur_.col(it - next.begin()).noalias() -= e.u * (e.r[k] / e.pivot);
      }
      // Drop column q.
      const Eigen::Index last = ycur_.cols() - 1;
      for (Eigen::Index c = static_cast<Eigen::Index>(q); c < last; ++c)
        ycur_.col(c) = ycur_.col(c + 1);
      ycur_.conservativeResize(Eigen::NoChange, last);
      next.erase(next.begin() + static_cast<long>(q));
      eliminated_.push_back(std::move(e));
    }
    schur_[i].compute(a_);  // reads the lower triangle only
    if (schur_[i].info() != Eigen::Success) return false;
    if (!border) continue;
    yk_[i] = ycur_;
    fk_[i] = next;
    if (!next.empty()) {
      schur_[i].matrixL().solveInPlace(ycur_);
      zbar_ = y_[i];
      schur_[i].matrixL().solveInPlace(zbar_);
      const MatrixXd gy = ycur_.transpose() * ycur_;
      const VectorXd zy = ycur_.transpose() * zbar_;
      for (size_t p = 0; p < next.size(); ++p) {
        zg_[next[p]] -= zy[static_cast<Eigen::Index>(p)];
        for (size_t q = 0; q < next.size(); ++q)
          gs_(next[p], next[q]) -= gy(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(q));
      }
    }
    std::swap(ycur_, yprev_);
    live = next;
  }
  VectorXd yg;
  if (border) {
    // The globals left: their Schur complement's Cholesky.
    std::vector<int> rest;
    for (int k = 0; k < g_; ++k)
      if (!gone[static_cast<size_t>(k)]) rest.push_back(k);
    const Eigen::Index m = static_cast<Eigen::Index>(rest.size());
    gsub_.resize(m, m);
    VectorXd zs(m);
    for (Eigen::Index p = 0; p < m; ++p) {
      zs[p] = zg_[rest[static_cast<size_t>(p)]];
      for (Eigen::Index q = 0; q < m; ++q)
        gsub_(p, q) = gs_(rest[static_cast<size_t>(p)], rest[static_cast<size_t>(q)]);
    }
    yg = VectorXd::Zero(g_);
    if (m > 0) {
      gfac_.compute(gsub_);
      if (gfac_.info() != Eigen::Success) return false;
      const VectorXd ys = gfac_.solve(zs);
      for (Eigen::Index p = 0; p < m; ++p)
        yg[rest[static_cast<size_t>(p)]] = ys[p];
    }
  }
  size_t e_next = eliminated_.size();  // eliminated_ in reverse order
  VectorXd yf;
  for (size_t i = n; i-- > 0;) {
    if (i + 1 < n) y_[i].noalias() -= off_[i] * y_[i + 1];
    if (border && !fk_[i].empty()) {
      yf.resize(static_cast<Eigen::Index>(fk_[i].size()));
      for (size_t q = 0; q < fk_[i].size(); ++q)
        yf[static_cast<Eigen::Index>(q)] = yg[fk_[i][q]];
      y_[i].noalias() -= yk_[i] * yf;
    }
    schur_[i].solveInPlace(y_[i]);
    while (e_next > 0 && eliminated_[e_next - 1].before_node == static_cast<int>(i)) {
      const Eliminated& e = eliminated_[--e_next];
      yg[e.column] = (e.rhs - e.r.dot(yg) - e.u.dot(y_[i])) / e.pivot;
    }
  }
  y_[n] = border ? yg : VectorXd();
  for (size_t i = 0; i <= n; ++i) {
    dx[i] = y_[i].cwiseProduct(scale_[i]);
    if (!dx[i].allFinite()) return false;
  }
  return true;
}

bool BandLm::global_covariance(const std::vector<double*>& globals, MatrixXd* cov) const {
  // diag_, off_, X_ hold S H S (scale_system): (S H S)^-1 = S^-1 H^-1 S^-1, so the globals'
  // block of H^-1 is S_g [(S H S)^-1]_gg S_g. Forward sweep as step() without damping and
  // without elimination: Y_i over the global columns met up to node i.
  const size_t n = static_cast<size_t>(n_);
  if (g_ == 0 || scale_.size() != n + 1) return false;
  std::vector<int> col;
  for (double* x : globals) {
    const auto it = std::find_if(blocks_.begin(), blocks_.end(),
                                 [&](const Block& b) { return b.x == x && b.node == n_; });
    if (it == blocks_.end() || it->tangent != 1) return false;
    col.push_back(it->offset);
  }
  MatrixXd G = diag_[n], a, v, y, ybar;
  Eigen::LLT<MatrixXd> f[2];  // node i's factor in f[i % 2]
  Eigen::Index cprev = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Index ci = std::max(cprev, X_[i].cols());
    a = diag_[i];
    y.setZero(a.rows(), ci);
    y.leftCols(X_[i].cols()) = X_[i];
    if (i > 0) {
      v = off_[i - 1];
      f[(i - 1) % 2].matrixL().solveInPlace(v);
      a.selfadjointView<Eigen::Lower>().rankUpdate(v.transpose(), -1.0);
      if (cprev > 0) y.leftCols(cprev).noalias() -= v.transpose() * ybar;
    }
    f[i % 2].compute(a);
    if (f[i % 2].info() != Eigen::Success) return false;
    if (ci > 0) {
      f[i % 2].matrixL().solveInPlace(y);
      G.topLeftCorner(ci, ci).selfadjointView<Eigen::Lower>().rankUpdate(y.transpose(), -1.0);
    }
    std::swap(y, ybar);
    cprev = ci;
  }
  const Eigen::LLT<MatrixXd> lg(G);  // lower triangle
  if (lg.info() != Eigen::Success) return false;
  const MatrixXd inv = lg.solve(MatrixXd::Identity(g_, g_));
  const Eigen::Index m = static_cast<Eigen::Index>(col.size());
  cov->resize(m, m);
  for (Eigen::Index p = 0; p < m; ++p)
    for (Eigen::Index q = 0; q < m; ++q) {
      const int cp = col[static_cast<size_t>(p)], cq = col[static_cast<size_t>(q)];
      (*cov)(p, q) = scale_[n][cp] * inv(cp, cq) * scale_[n][cq];
    }
  return cov->allFinite();
}

bool BandLm::take_arrow(const std::vector<const double*>& pose_blocks, BandArrow& a) {
  // diag_, off_, X_ hold S H S (scale_system): H_ij = (S H S)_ij / (s_i s_j), unscaled in place
  // and moved into a (no copy of the run's normal equations).
  const size_t n = static_cast<size_t>(n_);
  if (pose_blocks.size() != n || scale_.size() != n + 1) return false;
  std::unordered_map<const double*, size_t> index;
  index.reserve(blocks_.size());
  for (size_t b = 0; b < blocks_.size(); ++b)
    index.emplace(blocks_[b].x, b);
  std::vector<int> pose_at(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const auto it = index.find(pose_blocks[k]);
    if (it == index.end()) return false;
    const Block& p = blocks_[it->second];
    if (p.node != static_cast<int>(k) || p.tangent != 6) return false;
    pose_at[k] = p.offset;
  }
  const auto unscale = [](MatrixXd& m, const VectorXd& si, const VectorXd& sj) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        m(r, c) /= si[r] * sj[c];
  };
  const VectorXd& sg = scale_[n];
  a.start.clear();
  a.pose_at = std::move(pose_at);
  a.D.resize(n);
  a.B.resize(n);
  a.X.resize(n);
  a.xcols.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    unscale(diag_[k], scale_[k], scale_[k]);
    a.D[k] = std::move(diag_[k]);
    if (k + 1 < n) unscale(off_[k], scale_[k], scale_[k + 1]);
    a.B[k] = k + 1 < n ? std::move(off_[k]) : MatrixXd();
    if (g_ > 0) {
      unscale(X_[k], scale_[k], sg);
      a.xcols[k] = static_cast<int>(X_[k].cols());
      a.X[k] = std::move(X_[k]);
    } else {
      a.X[k].resize(dim_[k], 0);
    }
  }
  if (g_ > 0) unscale(diag_[n], sg, sg);
  a.Hgg = g_ > 0 ? std::move(diag_[n]) : MatrixXd(0, 0);
  scale_.clear();  // the normal equations are gone: global_covariance and take_arrow refuse
  return true;
}

double BandLm::model_decrease() const {
  // -(g^T dx + 0.5 dx^T H dx) with the undamped H, in the scaled variables y = dx / S: Ceres'
  // -(J y)^T (f + J y / 2) on its column-scaled Jacobian J.
  const size_t n = static_cast<size_t>(n_);
  double m = 0.0;
  for (size_t i = 0; i < n; ++i) {
    m -= grad_[i].dot(scale_[i].cwiseProduct(y_[i])) + 0.5 * y_[i].dot(diag_[i] * y_[i]);
    if (i + 1 < n) m -= y_[i].dot(off_[i] * y_[i + 1]);
  }
  if (g_ > 0) {
    const VectorXd& yg = y_[n];
    m -= grad_[n].dot(scale_[n].cwiseProduct(yg)) + 0.5 * yg.dot(diag_[n] * yg);
    for (size_t i = 0; i < n; ++i)
      m -= y_[i].dot(X_[i] * yg.head(X_[i].cols()));
  }
  return m;
}

}  // namespace plnav::fgo::detail
