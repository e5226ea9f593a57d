// The newest node's marginal covariance in the sliding window (window.hpp): the forward pass of
// the block-tridiagonal elimination that banded_step runs (src/fgo/band/window_solve.cpp),
// without damping. Eliminating nodes 0 .. n-2 in order leaves on the newest node
//   A_n = H_nn - H_n-1,n^T A_n-1^-1 H_n-1,n,
// its information given everything in the window and the marginal prior, so its covariance is
// A_n^-1: O(window · dim³), the same cost as one LM step. The carrier-phase AR of the fixed lag
// (window_phase.cpp) takes the ambiguities' block of it, and the gap bridge the pose, clock and
// ambiguity block at a predicted node.
#include <Eigen/Cholesky>

#include "window.hpp"

namespace plnav::fgo::detail {

bool SlidingWindow::newest_covariance(Eigen::MatrixXd& cov) {
  double cost = 0.0;
  if (win_.empty() || !linearise(true, &cost)) return false;
  const size_t n = diag_.size();
  // Jacobi scaling (1/sqrt of the diagonal): the information spans ~13 decades (IMU bias
  // random walk ~1e12, a weak ambiguity prior 1e-8).
  std::vector<Eigen::VectorXd> s(n);
  for (size_t i = 0; i < n; ++i)
    s[i] = diag_[i].diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd a = diag_[0].cwiseProduct(s[0] * s[0].transpose());
  for (size_t i = 1; i < n; ++i) {
    Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::MatrixXd b = off_[i - 1].cwiseProduct(s[i - 1] * s[i].transpose());
    a = diag_[i].cwiseProduct(s[i] * s[i].transpose()) - b.transpose() * llt.solve(b);
    a = 0.5 * (a + a.transpose()).eval();
  }
  Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd inv = llt.solve(Eigen::MatrixXd::Identity(a.rows(), a.cols()));
  cov = s[n - 1].asDiagonal() * inv * s[n - 1].asDiagonal();
  return cov.allFinite();
}

}  // namespace plnav::fgo::detail
