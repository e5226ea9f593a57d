// Marginal pose covariances of a chain problem from its block-tridiagonal information matrix
// (docs/fgo.md "Consistency checks"): the same Gauss-Newton covariance (J^T J)^-1 as
// ceres::Covariance, by the forward Schur complements and the backward (Rauch-Tung-Striebel
// like) recursion of a block-tridiagonal inverse, O(nodes * dim^3), deterministic.
#include <algorithm>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "../graph/graph.hpp"

namespace plnav::fgo::detail {

bool band_pose_covariances(ceres::Problem& problem, const BatchChain& c,
                           const NodeExtraBlocks& extras,
                           std::vector<Eigen::Matrix<double, 6, 6>>& out) {
  const size_t n = c.nodes.size();
  if (n == 0) return false;
  // Columns node by node: pose (tangent 6), motion (9), the node's extra blocks.
  ceres::Problem::EvaluateOptions eo;
  std::vector<int> start(n + 1, 0);
  int col = 0;
  for (size_t k = 0; k < n; ++k) {
    start[k] = col;
    eo.parameter_blocks.push_back(const_cast<double*>(c.blocks[k].pose));
    eo.parameter_blocks.push_back(const_cast<double*>(c.blocks[k].motion));
    col += kPoseTangent + kMotionSize;
    if (k < extras.size())
      for (double* p : extras[k]) {
        eo.parameter_blocks.push_back(p);
        col += problem.ParameterBlockTangentSize(p);
      }
  }
  start[n] = col;
  // Every parameter block must be one of the nodes' (else the band does not hold).
  if (static_cast<int>(eo.parameter_blocks.size()) != problem.NumParameterBlocks()) return false;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(eo, nullptr, nullptr, nullptr, &J)) return false;
  std::vector<Eigen::MatrixXd> D(n), B(n);  // H_kk, H_k,k+1
  for (size_t k = 0; k < n; ++k) {
    const int d = start[k + 1] - start[k];
    D[k] = Eigen::MatrixXd::Zero(d, d);
    if (k + 1 < n) B[k] = Eigen::MatrixXd::Zero(d, start[k + 2] - start[k + 1]);
  }
  auto node_of = [&](int column) {
    return static_cast<size_t>(std::upper_bound(start.begin(), start.end(), column) -
                               start.begin() - 1);
  };
  for (int r = 0; r < J.num_rows; ++r) {
    const int b = J.rows[static_cast<size_t>(r)], e = J.rows[static_cast<size_t>(r) + 1];
    if (b == e) continue;
    const size_t lo = node_of(J.cols[static_cast<size_t>(b)]);
    for (int i = b; i < e; ++i) {
      const int ci = J.cols[static_cast<size_t>(i)];
      const size_t ni = node_of(ci);
      if (ni < lo || ni > lo + 1) return false;  // columns are sorted within a row
      for (int j = b; j < e; ++j) {
        const int cj = J.cols[static_cast<size_t>(j)];
        const size_t nj = node_of(cj);
        if (nj < lo || nj > lo + 1) return false;
        const double v = J.values[static_cast<size_t>(i)] * J.values[static_cast<size_t>(j)];
        if (ni == nj) {
          D[ni](ci - start[ni], cj - start[ni]) += v;
        } else if (ni < nj) {
          B[ni](ci - start[ni], cj - start[nj]) += v;
        }
      }
    }
  }
  // Forward: S_k = D_k − B_{k−1}ᵀ S_{k−1}⁻¹ B_{k−1}; backward: Σ_k = S_k⁻¹ + G_k Σ_{k+1} G_kᵀ,
  // G_k = S_k⁻¹ B_k.
  std::vector<Eigen::MatrixXd> Sinv(n);
  for (size_t k = 0; k < n; ++k) {
    Eigen::MatrixXd S = D[k];
    if (k > 0) S -= B[k - 1].transpose() * Sinv[k - 1] * B[k - 1];
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) return false;
    Sinv[k] = llt.solve(Eigen::MatrixXd::Identity(S.rows(), S.cols()));
    if (!Sinv[k].allFinite()) return false;
  }
  out.assign(n, Eigen::Matrix<double, 6, 6>::Zero());
  Eigen::MatrixXd sigma = Sinv[n - 1];
  out[n - 1] = sigma.topLeftCorner<6, 6>();
  for (size_t k = n - 1; k-- > 0;) {
    const Eigen::MatrixXd G = Sinv[k] * B[k];
    sigma = Sinv[k] + G * sigma * G.transpose();
    out[k] = sigma.topLeftCorner<6, 6>();
  }
  return true;
}

}  // namespace plnav::fgo::detail
