#pragma once
// Internal: the robust-loss correction that the two banded Levenberg-Marquardt solvers (the
// fixed-lag window, window_solve.cpp, and the batch, batch_band.cpp) apply to each residual
// block, as Ceres' Corrector does inside ceres::Solve.
#include <algorithm>
#include <cmath>

#include <ceres/loss_function.h>
#include <Eigen/Core>

namespace plnav::fgo::detail {

/// Robust-loss correction of one residual block (Triggs et al., as Ceres' Corrector): scales the
/// residual r and its Jacobian J (tangent columns; J may be empty for a cost-only evaluation)
/// so that the Gauss-Newton model matches rho's second-order expansion. The curvature term is
/// used only where rho'' > 0 and rho' > 0, else a plain scale by sqrt(rho'). Returns the
/// block's cost 0.5 rho(s) (0.5 s without a loss, r and J then unchanged).
inline double correct_for_loss(const ceres::LossFunction* loss, Eigen::Ref<Eigen::VectorXd> r,
                               Eigen::Ref<Eigen::MatrixXd> J) {
  const double s = r.squaredNorm();
  if (!loss) return 0.5 * s;
  double rho[3];
  loss->Evaluate(s, rho);
  const double sqrt_rho1 = std::sqrt(std::max(rho[1], 0.0));
  double alpha = 0.0;
  if (s > 0.0 && rho[2] > 0.0 && rho[1] > 0.0)
    alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * rho[2] / rho[1]);
  if (J.size() > 0) {
    if (alpha != 0.0) {
      const Eigen::VectorXd rJ = J.transpose() * r;
      J = sqrt_rho1 * (J - (alpha / s) * r * rJ.transpose());
    } else {
      J *= sqrt_rho1;
    }
  }
  r *= sqrt_rho1 / (1.0 - alpha);
  return 0.5 * rho[0];
}

}  // namespace plnav::fgo::detail
