// The carrier-phase labels' pose covariances from the band solver's own normal equations
// (BandLm::take_arrow + arrow_covariances, src/fgo/band; docs/fgo.md "Carrier phase") against
// ceres::Covariance and band_arrow_covariances on a chain problem with global blocks, built so
// that both layouts the Problem::Evaluate path never makes occur: a node's pose block not first
// in its tangent vector, and a node's border row narrower than the globals met before it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include <ceres/ceres.h>

#include "drive_chain.hpp"
#include "fgo/band/batch_band.hpp"
#include "fgo/graph/graph.hpp"
#include "plnav/fgo/tc_factors.hpp"

namespace plnav::fgo {
namespace {

/// A global scalar seen by a node position (an arc ambiguity's shape): r = (p_x − 2 g) / 0.1.
struct TtaGlobalTie {
  template <typename T>
  bool operator()(const T* pose, const T* g, T* r) const {
    r[0] = (pose[0] - 2.0 * g[0]) / 0.1;
    return true;
  }
};

/// A node's extra scalar (a clock's shape) tied to its height: r = (e − 0.2 p_z) / 0.3 (the
/// extra the first parameter: the solver numbers a node's blocks as its terms list them).
struct TtaExtraTie {
  template <typename T>
  bool operator()(const T* e, const T* pose, T* r) const {
    r[0] = (e[0] - 0.2 * pose[2]) / 0.3;
    return true;
  }
};

TEST(TcPhaseTakeArrow, PoseCovariancesFromTheSolversNormalEquationsMatchCeresCovariance) {
  test::DriveChain d(15.0, 100.0, 2.0);
  detail::BatchChain& c = d.c;
  ceres::Problem& problem = d.problem;
  const size_t n = c.nodes.size();
  std::vector<double> extra(n, 0.1);
  detail::NodeExtraBlocks extras(n);
  std::vector<ceres::ResidualBlockId> first;  // the extras' ties: passed to the solver first
  double g[2] = {0.3, -0.2};  // g[0] seen at every node, g[1] in the first half only
  for (size_t k = 0; k < n; ++k) {
    extras[k].push_back(&extra[k]);
    first.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<TtaExtraTie, 1, 1, 7>(new TtaExtraTie), nullptr, &extra[k],
        c.blocks[k].pose));
    problem.AddResidualBlock(
        detail::make_position_factor(d.fixes[static_cast<size_t>(c.nodes[k].fix)], d.opt,
                                     c.origin_ecef_m)
            .release(),
        nullptr, c.blocks[k].pose);
    for (int i = 0; i < (2 * k < n ? 2 : 1); ++i)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<TtaGlobalTie, 1, 7, 1>(new TtaGlobalTie), nullptr,
          c.blocks[k].pose, &g[i]);
  }
  problem.AddResidualBlock(new AmbiguityDifferenceFactor(0.5, 0.2), nullptr, &g[0], &g[1]);
  // The solver meets each node's extra before its pose: the pose at tangent offset 1.
  std::vector<ceres::ResidualBlockId> all, ids = first;
  problem.GetResidualBlocks(&all);
  for (ceres::ResidualBlockId id : all)
    if (std::find(first.begin(), first.end(), id) == first.end()) ids.push_back(id);
  detail::BandLm lm;
  ASSERT_TRUE(
      lm.build(problem, ids, detail::node_of_blocks(c, extras), 0, static_cast<int>(n), true));
  ceres::Solver::Options so;
  so.max_num_iterations = 0;  // the normal equations at the start values, no step
  ceres::Solver::Summary summary;
  lm.solve(so, &summary);
  std::vector<const double*> poses;
  for (const detail::StateBlocks& b : c.blocks)
    poses.push_back(b.pose);
  detail::BandArrow a;
  ASSERT_TRUE(lm.take_arrow(poses, a));
  EXPECT_EQ(a.pose_at.front(), 1);
  EXPECT_EQ(a.pose_at.back(), 1);
  EXPECT_EQ(a.X.back().cols(), 1);  // narrower than the 2 globals met before it
  // The solver kept nothing: a second take or a global covariance refuses.
  detail::BandArrow again;
  EXPECT_FALSE(lm.take_arrow(poses, again));
  Eigen::MatrixXd Qg;
  EXPECT_FALSE(lm.global_covariance({&g[0]}, &Qg));
  std::vector<Eigen::Matrix<double, 6, 6>> taken, evaluated;
  ASSERT_TRUE(detail::arrow_covariances(a, taken));
  ASSERT_TRUE(
      detail::band_arrow_covariances(problem, c, extras, {&g[0], &g[1]}, &evaluated, nullptr));
  const test::CeresPoseCovariance ref = test::ceres_pose_covariance(problem, c, taken);
  ASSERT_TRUE(ref.cov);
  double worst_eval = 0.0;
  for (size_t k = 0; k < n; ++k)
    worst_eval = std::max(worst_eval, (taken[k] - evaluated[k]).cwiseAbs().maxCoeff() /
                                          evaluated[k].cwiseAbs().maxCoeff());
  std::printf("take_arrow vs ceres::Covariance %.2e, vs band_arrow_covariances %.2e\n",
              ref.worst_rel, worst_eval);
  // Two exact factorisations of the same J^T J (as TcPhaseCovariance): 1e-6 against Ceres'
  // QR. Against the same recursion on the Problem::Evaluate Jacobian only the accumulation
  // order and the Jacobi scaling differ, i.e. rounding times this small problem's conditioning:
  // both paths are 1.5e-8 from Ceres here (measured 9e-9 apart; 3e-13 on the 1 h bench), so
  // 1e-7; a pose read at the wrong offset or a border column lost is off by O(1).
  EXPECT_LT(ref.worst_rel, 1e-6);
  EXPECT_LT(worst_eval, 1e-7);
}

}  // namespace
}  // namespace plnav::fgo
