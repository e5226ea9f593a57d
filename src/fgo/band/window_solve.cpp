// The sliding window's Levenberg-Marquardt solve on its band structure. Every factor of the
// window touches one node or two consecutive ones (the prior: the front node), so the normal
// equations are block tridiagonal with one block per node (15 tangent dimensions loosely coupled,
// 17-18 tightly). A block Cholesky (Schur elimination node by node) then costs
// O(window * dim^3) with no symbolic analysis, no program preparation and no allocation per
// solve; ceres::Solve spent ~1 ms per update on those at window 10 (docs/fgo.md "Fixed lag").
// The step control follows Ceres' LM (Jacobi scaling, diagonal damping 1/radius, radius update
// from the step quality) so that the answers match the Ceres solve it replaces, with these
// differences:
//  - the Jacobi scale is recomputed from the current Jacobian at every step (Ceres: once);
//  - the radius has no upper cap within an update (Ceres: max_trust_region_radius 1e16); the
//    next update starts from the radius this one ended with, clipped to
//    [1e-6, 1] x initial_trust_region_radius, if it accepted a step (Ceres starts every solve at
//    initial_trust_region_radius);
//  - an accepted step that meets the function tolerance is kept (Ceres returns the point before
//    it);
//  - rejected steps before the first accepted one do not use up window_iterations (up to
//    kMaxExtraRejected more), and an update in which every step is rejected is reported as
//    having no usable solution (solve() returns false).
// Why the radius carries over: with the IMU factors' millimetre position sigmas, a heading step
// of a few degrees is far outside the Gauss-Newton model (the additive position and velocity
// steps rotate the window's displacements only to first order: 0.5 * (3.7 deg)^2 * 8 m = 1.7
// cm per 1 s node). On the moving-start test (tests/fgo/init_test.cpp) the step of one update,
// a 3.7 deg heading turn of the whole window, predicted a cost decrease of 3.4 and raised the
// cost by 42 (~7.5 per IMU factor); only a radius of ~1e7 or less gives an accepted step there.
// Started afresh at 1e10, four rejections shrink it to 1.6e8: every step of 14 of the 60 updates
// was rejected and the lagged heading stayed 6.8 deg off (docs/fgo.md "Fixed lag").
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "../factors/loss_correction.hpp"
#include "../fixed_lag/window.hpp"

namespace plnav::fgo::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

// Ceres' LM constants (solver.h defaults): min_relative_decrease, min/max_lm_diagonal,
// min_trust_region_radius.
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;
constexpr double kMinRadius = 1e-32;
// Rejected steps an update may take beyond window_iterations while none has been accepted: the
// radius falls by 2^(k(k+1)/2) over k rejections in a row, so 8 take 1e10 to ~1e-1, where the
// step is a short gradient step.
constexpr int kMaxExtraRejected = 8;
// The radius an update hands to the next is at least this fraction of
// initial_trust_region_radius (1e4 at the default 1e10). Without a floor, an update that ended
// on a run of rejected steps (radius ~1e-11) made the next update's first step shorter than
// parameter_tolerance: it stopped as "converged" without trying a step, and so did every later
// one, silently.
constexpr double kMinCarriedRadiusFraction = 1e-6;

}  // namespace

void SlidingWindow::init_layout() {
  dim_ = 0;
  kind_offset_.assign(static_cast<size_t>(layout_.kinds()), 0);
  for (int k = 0; k < layout_.kinds(); ++k) {
    kind_offset_[size_t(k)] = dim_;
    if (layout_.has(k)) dim_ += block_tangent(k);
  }
}

bool SlidingWindow::linearise(bool with_jacobians, double* cost) {
  const size_t n = win_.size();
  const int d = dim_;
  if (with_jacobians) {
    diag_.resize(n);
    off_.resize(n);
    grad_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      diag_[i].setZero(d, d);
      off_[i].setZero(d, d);
      grad_[i].setZero(d);
    }
  }
  double total = 0.0;
  auto add = [&](const WindowFactor& f, size_t node) {
    const int nr = f.cost->num_residuals();
    const size_t nb = f.blocks.size();
    params_.resize(nb);
    jac_.resize(nb);
    jac_ptr_.resize(nb);
    bool two = false;
    for (size_t b = 0; b < nb; ++b) {
      params_[b] = block_of(node, f.blocks[b]);
      two = two || f.blocks[b].first == 1;
      if (with_jacobians) {
        jac_[b].resize(nr, block_size(f.blocks[b].second));
        jac_ptr_[b] = jac_[b].data();
      }
    }
    res_.resize(nr);
    if (!f.cost->Evaluate(params_.data(), res_.data(), with_jacobians ? jac_ptr_.data() : nullptr))
      return false;
    if (!res_.allFinite()) return false;
    // Tangent Jacobian over the (one or two) nodes: columns [node 0 | node 1].
    const int cols = two ? 2 * d : d;
    jt_.setZero(nr, with_jacobians ? cols : 0);
    if (with_jacobians) {
      for (size_t b = 0; b < nb; ++b) {
        const int k = f.blocks[b].second;
        const int c = f.blocks[b].first * d + kind_offset_[size_t(k)];
        if (!jac_[b].allFinite()) return false;
        if (k == kPoseBlock) {
          Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
          manifold_.PlusJacobian(params_[b], P.data());
          jt_.middleCols(c, 6) += jac_[b].lazyProduct(P);
        } else {
          jt_.middleCols(c, block_tangent(k)) += jac_[b];
        }
      }
    }
    total += correct_for_loss(f.loss, res_, jt_);
    if (!with_jacobians) return true;
    // Products over the factor's own blocks only (a bias link touches 9 of 30 columns, a
    // position 6 of 15), coefficient-based: the blocks are at most 9 wide, where Eigen's blocked
    // GEMM spends more on packing than on arithmetic.
    for (size_t b1 = 0; b1 < nb; ++b1) {
      const auto [o1, k1] = f.blocks[b1];
      const int t1 = block_tangent(k1);
      const auto J1 = jt_.middleCols(o1 * d + kind_offset_[size_t(k1)], t1);
      grad_[node + size_t(o1)].segment(kind_offset_[size_t(k1)], t1).noalias() +=
          J1.transpose() * res_;
      for (size_t b2 = 0; b2 < nb; ++b2) {
        const auto [o2, k2] = f.blocks[b2];
        if (o1 > o2) continue;  // the lower off-diagonal block is the transpose of off_
        const int t2 = block_tangent(k2);
        const auto J2 = jt_.middleCols(o2 * d + kind_offset_[size_t(k2)], t2);
        MatrixXd& H = o1 == o2 ? diag_[node + size_t(o1)] : off_[node];
        H.block(kind_offset_[size_t(k1)], kind_offset_[size_t(k2)], t1, t2).noalias() +=
            J1.transpose().lazyProduct(J2);
      }
    }
    return true;
  };
  for (const WindowFactor& f : prior_)
    if (!add(f, 0)) return false;
  for (size_t i = 0; i < n; ++i)
    for (const WindowFactor& f : win_[i]->factors) {
      bool present = true;  // a link factor of the newest node waits for the node after it
      for (const auto& b : f.blocks)
        present = present && i + static_cast<size_t>(b.first) < n;
      if (present && !add(f, i)) return false;
    }
  *cost = total;
  return std::isfinite(total);
}

bool SlidingWindow::banded_step(double radius, std::vector<VectorXd>& step) {
  // Solves (S H S + diag(S H S)/radius) y = -S g, step = S y, with the Jacobi scaling
  // S = 1 / (1 + sqrt(diag H)) as Ceres applies to the Jacobian's columns.
  const size_t n = diag_.size();
  scale_.resize(n);
  schur_.resize(n);
  w_.resize(n);
  step.resize(n);
  for (size_t i = 0; i < n; ++i)
    scale_[i] = (1.0 + diag_[i].diagonal().array().sqrt()).inverse().matrix();
  for (size_t i = 0; i < n; ++i) {
    const VectorXd& si = scale_[i];
    a_ = diag_[i].cwiseProduct(si * si.transpose());
    a_.diagonal() += a_.diagonal().cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal) / radius;
    step[i] = -si.cwiseProduct(grad_[i]);
    if (i > 0) {
      // S_i = A_i - B^T W_{i-1}, z_i = b_i - W_{i-1}^T z_{i-1} (B the scaled coupling block).
      a_.noalias() -= b_.transpose().lazyProduct(w_[i - 1]);
      step[i].noalias() -= w_[i - 1].transpose() * step[i - 1];
    }
    schur_[i].compute(a_);
    if (schur_[i].info() != Eigen::Success) return false;
    if (i + 1 < n) {
      b_ = off_[i].cwiseProduct(si * scale_[i + 1].transpose());
      w_[i] = schur_[i].solve(b_);
    }
  }
  for (size_t i = n; i-- > 0;) {
    step[i] = schur_[i].solve(step[i]);
    if (i + 1 < n) step[i].noalias() -= w_[i] * step[i + 1];
  }
  for (size_t i = 0; i < n; ++i) {
    step[i] = step[i].cwiseProduct(scale_[i]);
    if (!step[i].allFinite()) return false;
  }
  return true;
}

double SlidingWindow::model_decrease(const std::vector<VectorXd>& step) const {
  // -(g^T dx + 0.5 dx^T H dx) with the undamped H.
  double m = 0.0;
  for (size_t i = 0; i < step.size(); ++i) {
    m -= grad_[i].dot(step[i]) + 0.5 * step[i].dot(diag_[i] * step[i]);
    if (i + 1 < step.size()) m -= step[i].dot(off_[i] * step[i + 1]);
  }
  return m;
}

void SlidingWindow::apply_step(const std::vector<VectorXd>& step) {
  for (size_t i = 0; i < win_.size(); ++i) {
    WindowNode& node = *win_[i];
    for (int k = 0; k < layout_.kinds(); ++k) {
      if (!layout_.has(k)) continue;
      const double* dx = step[i].data() + kind_offset_[size_t(k)];
      double* x = node.block(k);
      if (k == kPoseBlock) {
        double out[7];
        manifold_.Plus(x, dx, out);
        std::copy_n(out, 7, x);
      } else {
        for (int j = 0; j < block_size(k); ++j)
          x[j] += dx[j];
      }
    }
  }
}

bool SlidingWindow::solve(SmootherReport& report, std::string* message) {
  auto fail = [&](const char* why) {
    if (message) *message = why;
    return false;
  };
  double cost = 0.0;
  if (!linearise(true, &cost))
    return fail("a residual or Jacobian could not be evaluated (or is not finite) at the start");
  std::vector<Snapshot> saved(win_.size());
  auto save = [&] {
    for (size_t i = 0; i < win_.size(); ++i)
      saved[i] = {win_[i]->x, {win_[i]->clock[0], win_[i]->clock[1]}, win_[i]->bias};
  };
  auto restore = [&] {
    for (size_t i = 0; i < win_.size(); ++i) {
      win_[i]->x = saved[i].x;
      std::copy_n(saved[i].clock, 2, win_[i]->clock);
      win_[i]->bias = saved[i].bias;
    }
  };
  double radius = radius_ > 0.0 ? std::min(radius_, opt_.initial_trust_region_radius)
                                : opt_.initial_trust_region_radius;
  double decrease_factor = 2.0;
  int accepted = 0, rejected = 0;
  bool converged = false;  // a stopping rule (not the step budget) ended the update
  for (int it = 0; it < opt_.window_iterations; ++it) {
    double g_max = 0.0;
    for (const VectorXd& g : grad_)
      g_max = std::max(g_max, g.cwiseAbs().maxCoeff());
    if (g_max <= opt_.gradient_tolerance) {
      converged = true;
      break;
    }
    const bool solved = banded_step(radius, step_);
    bool ok = solved;
    double new_cost = 0.0, step_norm2 = 0.0, x_norm2 = 0.0;
    if (ok) {
      for (size_t i = 0; i < step_.size(); ++i) {
        step_norm2 += step_[i].squaredNorm();
        for (int k = 0; k < layout_.kinds(); ++k)
          if (layout_.has(k))
            x_norm2 += Eigen::Map<const VectorXd>(win_[i]->block(k), block_size(k)).squaredNorm();
      }
      const double x_norm = std::sqrt(x_norm2);
      if (std::sqrt(step_norm2) <= opt_.parameter_tolerance * (x_norm + opt_.parameter_tolerance)) {
        converged = true;
        break;
      }
      ++report.iterations;  // a step that is tried (Ceres' count: not one below the tolerance)
      const double model = model_decrease(step_);
      save();
      apply_step(step_);
      ok = model > 0.0 && linearise(false, &new_cost);
      const double rho = ok ? (cost - new_cost) / model : -1.0;
      // Converged when the cost changes by less than window_function_tolerance (relative),
      // checked before the Jacobians are evaluated again (as Ceres does, on |change|).
      const bool small_change =
          ok && std::abs(cost - new_cost) <= opt_.window_function_tolerance * cost;
      if (ok && rho > kMinRelativeDecrease) {
        ++accepted;
        radius /= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        decrease_factor = 2.0;
        cost = new_cost;
        if (small_change) {
          converged = true;
          break;
        }
        if (!linearise(true, &cost)) {  // the step's Jacobians do not evaluate: undo it
          restore();
          linearise(true, &cost);
          --accepted;
          break;
        }
        continue;
      }
      restore();
      if (small_change) {
        converged = true;
        break;
      }
    }
    // Unsuccessful step (no decrease, or the damped system was not positive definite).
    if (!solved) ++report.iterations;
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    if (radius < kMinRadius) break;
    if (accepted == 0 && rejected++ < kMaxExtraRejected) --it;  // this one is not counted
  }
  // The radius carries over from an update that accepted a step (floored, see
  // kMinCarriedRadiusFraction); after one that accepted none (every step rejected, the radius
  // driven down by ~2^78, or converged where it started) the next starts afresh.
  const bool unusable = accepted == 0 && !converged;
  radius_ = accepted > 0
                ? std::max(radius, kMinCarriedRadiusFraction * opt_.initial_trust_region_radius)
                : 0.0;
  report.final_cost = cost;
  if (unusable)
    return fail(
        "every Levenberg-Marquardt step was rejected (the cost rose at every trust-region "
        "radius tried)");
  return true;
}

}  // namespace plnav::fgo::detail
