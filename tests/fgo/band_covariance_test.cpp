// The block-tridiagonal marginal covariance (src/fgo/band/band_covariance.cpp) against
// ceres::Covariance (SPARSE_QR) on the same chain problem: the first 20 s of a simulated drive, 2 m
// fixes plus Doppler-like velocity factors; and its refusal of a non-banded problem.
#include <cstdio>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "drive_chain.hpp"
#include "fgo/graph/graph.hpp"

namespace plnav::fgo {
namespace {

TEST(BandCovariance, MatchesCeresCovariance) {
  test::DriveChain d(20.0, 100.0, 2.0);
  const Trajectory& traj = d.traj;
  const std::vector<PositionFix>& fixes = d.fixes;
  const FgoOptions& opt = d.opt;
  detail::BatchChain& c = d.c;
  ceres::Problem& problem = d.problem;
  ASSERT_EQ(c.nodes.size(), 21u);
  for (size_t k = 0; k < c.nodes.size(); ++k) {
    problem.AddResidualBlock(detail::make_position_factor(
                                 fixes[static_cast<size_t>(c.nodes[k].fix)], opt, c.origin_ecef_m)
                                 .release(),
                             nullptr, c.blocks[k].pose);
    PositionFix f = fixes[static_cast<size_t>(c.nodes[k].fix)];
    f.v_ant_ecef_m_s = traj.state(f.t_s).v_ecef_m_s;
    f.cov_v_ecef_m2_s2 = 0.01 * Eigen::Matrix3d::Identity();
    problem.AddResidualBlock(
        detail::make_velocity_factor(f, opt, Eigen::Vector3d(0.0, 0.0, 0.2)).release(), nullptr,
        c.blocks[k].pose, c.blocks[k].motion);
  }
  std::vector<Eigen::Matrix<double, 6, 6>> band;
  ASSERT_TRUE(detail::band_pose_covariances(problem, c, {}, band));
  const test::CeresPoseCovariance ref = test::ceres_pose_covariance(problem, c, band);
  ASSERT_TRUE(ref.cov);
  const double worst = ref.worst_rel;
  std::printf("band vs ceres::Covariance: largest relative difference %.2e\n", worst);
  // Two exact factorisations of the same J^T J: rounding only (the information spans ~1e10).
  EXPECT_LT(worst, 1e-6);
  // A residual linking nodes 0 and 2 breaks the band: refused (ceres::Covariance is used then).
  problem.AddResidualBlock(detail::make_bias_factor(2.0, opt).release(), nullptr,
                           c.blocks[0].motion, c.blocks[2].motion);
  EXPECT_FALSE(detail::band_pose_covariances(problem, c, {}, band));
}

}  // namespace
}  // namespace plnav::fgo
