#include "window.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "plnav/core/error.hpp"

namespace plnav::fgo::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double* WindowNode::block(int kind) {
  switch (kind) {
    case kPoseBlock:
      return x.pose;
    case kMotionBlock:
      return x.motion;
    case kClockBlock:
      return clock;
    default:
      return &bias.at(static_cast<size_t>(kind - kBiasBlock));
  }
}

// ---------------------------------------------------------------------------------------------
LinearPrior::LinearPrior(std::vector<int> kinds, const std::vector<const double*>& x0, MatrixXd S,
                         VectorXd r0)
    : kinds_(std::move(kinds)), S_(std::move(S)), r0_(std::move(r0)) {
  if (!S_.allFinite() || !r0_.allFinite())
    // marginalise_front checks first and names the node and the keys (marginalisation_error).
    throw std::invalid_argument("LinearPrior: S or r0 is not finite");
  set_num_residuals(static_cast<int>(S_.rows()));
  for (size_t b = 0; b < kinds_.size(); ++b) {
    const int n = block_size(kinds_[b]);
    mutable_parameter_block_sizes()->push_back(n);
    x0_.emplace_back(x0[b], x0[b] + n);
  }
}

bool LinearPrior::Evaluate(double const* const* x, double* residuals, double** jac) const {
  VectorXd delta(S_.cols());
  std::vector<Eigen::Vector3d> phi(kinds_.size(), Eigen::Vector3d::Zero());
  int off = 0;
  for (size_t b = 0; b < kinds_.size(); ++b) {
    const int k = kinds_[b];
    if (k == kPoseBlock) {
      Eigen::Map<const Eigen::Quaterniond> q(x[b] + 3), q0(x0_[b].data() + 3);
      for (int i = 0; i < 3; ++i)
        delta[off + i] = x[b][i] - x0_[b][size_t(i)];
      phi[b] = so3::log_quat(q0.conjugate() * q);
      delta.segment<3>(off + 3) = phi[b];
    } else {
      for (int i = 0; i < block_size(k); ++i)
        delta[off + i] = x[b][i] - x0_[b][size_t(i)];
    }
    off += block_tangent(k);
  }
  Eigen::Map<VectorXd> res(residuals, S_.rows());
  res = S_ * delta + r0_;
  if (!jac) return true;
  off = 0;
  for (size_t b = 0; b < kinds_.size(); ++b) {
    const int k = kinds_[b], t = block_tangent(k);
    if (jac[b]) {
      Eigen::Map<RowMat> J(jac[b], S_.rows(), block_size(k));
      if (k == kPoseBlock) {
        Eigen::Map<const Eigen::Quaterniond> q(x[b] + 3);
        J.leftCols(3) = S_.middleCols(off, 3);
        const MatrixXd Jphi = S_.middleCols(off + 3, 3) * so3::right_jacobian_inv(phi[b]);
        J.rightCols(4) = quat_ambient_jacobian(Jphi, q);
      } else {
        J = S_.middleCols(off, t);
      }
    }
    off += t;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
double* SlidingWindow::block_of(size_t node, const std::pair<int, int>& b) {
  return win_.at(node + static_cast<size_t>(b.first))->block(b.second);
}

SlidingWindow::SlidingWindow(const FgoOptions& opt, WindowLayout layout)
    : opt_(opt), layout_(layout) {
  init_layout();
}

void count_unusable(double t_s, const std::string& msg, SmootherReport& report) {
  ++report.updates_unusable;
  ++report.trust_warnings;  // the answer at that node is not what the data says
  if (report.updates_unusable <= kUnusableWarnings) {
    char t[32];
    std::snprintf(t, sizeof t, "%.3f", t_s);
    report.warnings.push_back("fixed lag: the update at t = " + std::string(t) +
                              " s has no usable solution (" + msg +
                              "); the window keeps its states from before that solve");
  } else if (report.updates_unusable == kUnusableWarnings + 1) {
    report.warnings.push_back(
        "fixed lag: more updates without a usable solution; see the count "
        "(updates_unusable)");
  }
}

void latency_stats(std::vector<double> d, SmootherReport& report) {
  if (d.empty()) return;
  std::sort(d.begin(), d.end());
  report.update_median_s = d[d.size() / 2];
  report.update_p99_s = d[std::min(d.size() - 1, d.size() * 99 / 100)];
  report.update_max_s = d.back();
}

InputError marginalisation_error(double t_s, const std::string& what) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3f", t_s);
  return InputError(
      "fixed lag: the marginalisation prior is not finite: at the node t = " + std::string(t) +
      " s leaving the window, " + what +
      ". Its information comes from noise.* (IMU densities), prior.* (first-node sigmas), the "
      "position covariances (positions.sigma_h_m / sigma_u_m, solver.position_cov_scale) and "
      "the states the window reached there (solver.window_nodes, solver.window_iterations); "
      "check those keys and the inputs near that time");
}

std::unique_ptr<WindowNode> SlidingWindow::marginalise_front() {
  // Variables: the front node's blocks (eliminated), then the next node's (kept).
  std::vector<std::pair<int, int>> vars;
  std::vector<int> offset;
  int n = 0, n_drop = 0;
  for (int node = 0; node < 2; ++node)
    for (int k = 0; k < layout_.kinds(); ++k) {
      if (!layout_.has(k)) continue;
      vars.push_back({node, k});
      offset.push_back(n);
      n += block_tangent(k);
      if (node == 0) n_drop = n;
    }
  auto var_index = [&](const std::pair<int, int>& b) {
    for (size_t i = 0; i < vars.size(); ++i)
      if (vars[i] == b) return i;
    throw std::logic_error("fixed lag: a factor touches a block outside the two front nodes");
  };
  MatrixXd H = MatrixXd::Zero(n, n);
  VectorXd g = VectorXd::Zero(n);
  auto accumulate = [&](const WindowFactor& f, const std::string& which) {
    const int nr = f.cost->num_residuals();
    const size_t nb = f.blocks.size();
    std::vector<const double*> params(nb);
    std::vector<RowMat> Ja(nb);
    std::vector<double*> jptr(nb);
    for (size_t b = 0; b < nb; ++b) {
      params[b] = block_of(0, f.blocks[b]);
      Ja[b].resize(nr, block_size(f.blocks[b].second));
      jptr[b] = Ja[b].data();
    }
    VectorXd r(nr);
    if (!f.cost->Evaluate(params.data(), r.data(), jptr.data()))
      throw marginalisation_error(win_[0]->t_s, which + " could not be evaluated");
    bool finite = r.allFinite();
    for (const RowMat& j : Ja)
      finite = finite && j.allFinite();
    if (!finite)
      throw marginalisation_error(win_[0]->t_s,
                                  which + " has a residual or Jacobian that is not finite");
    // Robust loss: scale residual and Jacobian by sqrt(rho') (first-order IRLS weight).
    double w = 1.0;
    if (f.loss) {
      double rho[3];
      f.loss->Evaluate(r.squaredNorm(), rho);
      w = std::sqrt(std::max(rho[1], 0.0));
    }
    MatrixXd J = MatrixXd::Zero(nr, n);
    for (size_t b = 0; b < nb; ++b) {
      const size_t v = var_index(f.blocks[b]);
      const int k = f.blocks[b].second;
      if (k == kPoseBlock) {
        Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
        manifold_.PlusJacobian(params[b], P.data());
        J.middleCols(offset[v], 6) += Ja[b] * P;
      } else {
        J.middleCols(offset[v], block_tangent(k)) += Ja[b];
      }
    }
    H += w * w * J.transpose() * J;
    g += w * w * J.transpose() * r;
  };
  for (size_t i = 0; i < prior_.size(); ++i)
    accumulate(prior_[i], "prior term " + std::to_string(i) + " of the node");
  for (size_t i = 0; i < win_[0]->factors.size(); ++i)
    accumulate(win_[0]->factors[i], "factor " + std::to_string(i) + " of the node (" +
                                        std::to_string(win_[0]->factors[i].cost->num_residuals()) +
                                        " residuals)");

  // Schur complement on the Jacobi-scaled matrices: the information spans ~13 decades (bias
  // random walk ~1e12, position ~0.1), so thresholds are relative to 1 after D H D.
  const int m = n_drop, r = n - n_drop;
  const VectorXd dm = H.diagonal().head(m).cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const MatrixXd Hmm = dm.asDiagonal() * H.topLeftCorner(m, m) * dm.asDiagonal();
  Eigen::SelfAdjointEigenSolver<MatrixXd> em(0.5 * (Hmm + Hmm.transpose()));
  const VectorXd lam = em.eigenvalues();
  const VectorXd inv = (lam.array() > 1e-12).select(lam.array().inverse(), 0.0).matrix();
  const MatrixXd Hmm_inv = dm.asDiagonal() * em.eigenvectors() * inv.asDiagonal() *
                           em.eigenvectors().transpose() * dm.asDiagonal();
  const MatrixXd Hrm = H.bottomLeftCorner(r, m);
  MatrixXd Hs = H.bottomRightCorner(r, r) - Hrm * Hmm_inv * Hrm.transpose();
  Hs = 0.5 * (Hs + Hs.transpose());
  const VectorXd gs = g.tail(r) - Hrm * Hmm_inv * g.head(m);
  // Hs = J*^T J* with J* = sqrt(S) V^T D^-1 (D Hs D = V S V^T), r* = sqrt(S)^-1 V^T D g*, so that
  // J*^T r* = g*: the prior reproduces the linearised cost up to a constant.
  const VectorXd dr = Hs.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(dr.asDiagonal() * Hs * dr.asDiagonal());
  const VectorXd sv = es.eigenvalues();
  const VectorXd sq = (sv.array() > 1e-12).select(sv.array().sqrt(), 0.0).matrix();
  const VectorXd isq = (sv.array() > 1e-12).select(sv.array().sqrt().inverse(), 0.0).matrix();
  MatrixXd Js = sq.asDiagonal() * es.eigenvectors().transpose() * dr.cwiseInverse().asDiagonal();
  VectorXd rs = isq.asDiagonal() * es.eigenvectors().transpose() * dr.asDiagonal() * gs;

  std::vector<int> kinds;
  std::vector<const double*> x0;
  WindowFactor prior;
  for (const auto& v : vars) {
    if (v.first != 1) continue;
    kinds.push_back(v.second);
    x0.push_back(win_[1]->block(v.second));
    prior.blocks.push_back({0, v.second});  // the next node becomes the front
  }
  if (!Js.allFinite() || !rs.allFinite())
    throw marginalisation_error(win_[0]->t_s, "its Schur complement is not finite");
  prior.cost = std::make_unique<LinearPrior>(kinds, x0, std::move(Js), std::move(rs));
  prior_.clear();
  prior_.push_back(std::move(prior));
  std::unique_ptr<WindowNode> out = std::move(win_.front());
  win_.pop_front();
  return out;
}

void add_nav_prior(SlidingWindow& w, const NavState& x0, const FgoOptions& opt,
                   const Eigen::Vector3d& origin) {
  w.add_prior({make_prior_factor(x0, opt, origin), nullptr, {{0, kPoseBlock}, {0, kMotionBlock}}});
}

void add_imu_link(WindowNode& last, std::shared_ptr<const Preintegration> pre, const NavState& xl,
                  const FgoOptions& opt) {
  const double dt = pre->dt_s();
  last.factors.push_back(
      {make_imu_factor(std::move(pre), xl, opt),
       nullptr,
       {{0, kPoseBlock}, {0, kMotionBlock}, {1, kPoseBlock}, {1, kMotionBlock}}});
  last.factors.push_back(
      {make_bias_factor(dt, opt), nullptr, {{0, kMotionBlock}, {1, kMotionBlock}}});
}

}  // namespace plnav::fgo::detail
