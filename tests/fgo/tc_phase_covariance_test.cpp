// The band recursion of the covariance with global blocks (the carrier-phase arc ambiguities,
// docs/fgo.md "Carrier phase") against ceres::Covariance on a chain problem: the node poses
// with the globals marginalised (band_arrow_covariances, band_pose_covariances) and the
// globals' block, also from BandLm's own normal equations (BandLm::global_covariance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <ceres/ceres.h>

#include "drive_chain.hpp"
#include "fgo/band/batch_band.hpp"
#include "fgo/graph/graph.hpp"
#include "plnav/fgo/tc_factors.hpp"

namespace plnav::fgo {
namespace {

/// A global scalar seen by node positions: r = (p_x + 0.5 p_y − 3 g) / 0.1 (the shape of an arc
/// ambiguity: one state, many nodes).
struct TcpGlobalTie {
  template <typename T>
  bool operator()(const T* pose, const T* g, T* r) const {
    r[0] = (pose[0] + 0.5 * pose[1] - 3.0 * g[0]) / 0.1;
    return true;
  }
};

TEST(TcPhaseCovariance, ArrowRecursionMatchesCeresCovariance) {
  test::DriveChain d(15.0, 100.0, 2.0);
  detail::BatchChain& c = d.c;
  ceres::Problem& problem = d.problem;
  double g[2] = {0.3, -0.2};  // two globals, each tied to every other node
  for (size_t k = 0; k < c.nodes.size(); ++k) {
    problem.AddResidualBlock(
        detail::make_position_factor(d.fixes[static_cast<size_t>(c.nodes[k].fix)], d.opt,
                                     c.origin_ecef_m)
            .release(),
        nullptr, c.blocks[k].pose);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<TcpGlobalTie, 1, 7, 1>(new TcpGlobalTie), nullptr,
        c.blocks[k].pose, &g[k % 2]);
  }
  problem.AddResidualBlock(new AmbiguityDifferenceFactor(0.5, 0.2), nullptr, &g[0], &g[1]);
  std::vector<Eigen::Matrix<double, 6, 6>> band;
  Eigen::MatrixXd Qg;
  ASSERT_TRUE(detail::band_arrow_covariances(problem, c, {}, {&g[0], &g[1]}, &band, &Qg));
  std::vector<Eigen::Matrix<double, 6, 6>> band2;
  ASSERT_TRUE(detail::band_pose_covariances(problem, c, {}, band2));  // finds the globals itself
  const test::CeresPoseCovariance ref = test::ceres_pose_covariance(
      problem, c, band, {{&g[0], &g[0]}, {&g[0], &g[1]}, {&g[1], &g[1]}});
  ASSERT_TRUE(ref.cov);
  const double worst = ref.worst_rel;
  for (size_t k = 0; k < c.blocks.size(); ++k)
    EXPECT_EQ(band[k], band2[k]);
  const ceres::Covariance& cov = *ref.cov;
  Eigen::Matrix2d ref_g;
  cov.GetCovarianceBlock(&g[0], &g[0], &ref_g(0, 0));
  cov.GetCovarianceBlock(&g[0], &g[1], &ref_g(0, 1));
  cov.GetCovarianceBlock(&g[1], &g[1], &ref_g(1, 1));
  ref_g(1, 0) = ref_g(0, 1);
  const double worst_g = (Qg - ref_g).cwiseAbs().maxCoeff() / ref_g.cwiseAbs().maxCoeff();
  // BandLm's own covariance of the globals (what LAMBDA gets after the float solve) from its
  // normal equations at the same point: no iteration, only the first evaluation.
  detail::BandLm lm;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  ASSERT_TRUE(lm.build(problem, ids, detail::node_of_blocks(c, {}), 0,
                       static_cast<int>(c.nodes.size()), true));
  ceres::Solver::Options so;
  so.max_num_iterations = 0;
  ceres::Solver::Summary summary;
  lm.solve(so, &summary);
  Eigen::MatrixXd Qlm;
  ASSERT_TRUE(lm.global_covariance({&g[1], &g[0]}, &Qlm));  // the order asked for
  Eigen::Matrix2d ref_swapped;
  ref_swapped << ref_g(1, 1), ref_g(1, 0), ref_g(0, 1), ref_g(0, 0);
  const double worst_lm = (Qlm - ref_swapped).cwiseAbs().maxCoeff() / ref_g.cwiseAbs().maxCoeff();
  std::printf("arrow vs ceres::Covariance: poses %.2e, globals %.2e, BandLm globals %.2e\n", worst,
              worst_g, worst_lm);
  // Two exact factorisations of the same J^T J (as BandCovariance.MatchesCeresCovariance).
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_g, 1e-6);
  EXPECT_LT(worst_lm, 1e-6);
}

}  // namespace
}  // namespace plnav::fgo
