// The batch's banded Levenberg-Marquardt (src/fgo/band/batch_band.cpp) against ceres::Solve on the
// same graphs: it follows Ceres' step control, so from the same start it must take the same
// number of steps (warm-start chunks and full solve) and stop at the same point. The reference
// is Ceres' SPARSE_NORMAL_CHOLESKY solve (FgoOptions::batch_band_solver = false); the simulated
// truth checks that both are the right answer, not just the same one.
#include <gtest/gtest.h>

#include <random>

#include <ceres/ceres.h>

#include "drive_chain.hpp"
#include "fgo/band/batch_band.hpp"
#include "fgo/graph/graph.hpp"
#include "long_drive.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;

using test::LongDrive;
using test::max_position_difference_m;

// Tolerances of the comparisons: the two solvers compute the same steps up to the rounding of
// two different Cholesky factorisations of the damped normal equations (relative ~1e-12 of a
// step), so positions agree far below 1 um and costs to ~1e-12 relative; 1e-6 m and 1e-9 are
// the bounds the batch's acceptance uses (issue 10) and leave three decades of room.
constexpr double kMaxDiff_m = 1e-6;
constexpr double kMaxRelCostDiff = 1e-9;

TEST(BatchBand, LooselyCoupledMatchesCeresSolve) {
  // 400 s of MEMS IMU with turn-on biases and 2 m fixes under a Huber loss; 100 s chunks, so
  // the warm start (5 chunks, each holding the node before it) is exercised too.
  const double span_s = 400.0;
  LongDrive d(span_s, 100.0, 9);
  const std::vector<PositionFix> fixes = d.fixes(span_s);
  d.opt.loss = RobustLoss::kHuber;
  d.opt.warm_start_chunk_s = 100.0;

  d.opt.batch_band_solver = false;
  const SmootherResult ref = run_batch(d.imu, fixes, d.init, d.opt);
  d.opt.batch_band_solver = true;
  const SmootherResult band = run_batch(d.imu, fixes, d.init, d.opt);
  EXPECT_EQ(band.report.warm_start_chunks, 5);  // nodes 0, 100, 200, 300, and 400 alone
  EXPECT_EQ(band.report.warm_start_iterations, ref.report.warm_start_iterations);
  EXPECT_EQ(band.report.iterations, ref.report.iterations);
  EXPECT_EQ(band.report.trust_warnings, 0);
  EXPECT_NE(band.report.solver_summary.find("CONVERGENCE"), std::string::npos);
  EXPECT_EQ(band.report.solver_summary.find("NO_CONVERGENCE"), std::string::npos);
  EXPECT_LE(std::abs(band.report.final_cost - ref.report.final_cost),
            kMaxRelCostDiff * ref.report.final_cost);
  EXPECT_LT(max_position_difference_m(band.states, ref.states), kMaxDiff_m);
  // And the answer is right: 2 m fixes smoothed by the IMU to well under a metre (the 1 h bench
  // gives 0.46 m).
  EXPECT_LT(test::mean_antenna_error_m(d.traj, band.states), 1.0);
}

TEST(BatchBand, TightlyCoupledMatchesCeresSolve) {
  // 200 s, 8 satellites with 0.7 m white pseudorange noise, a clock (2 per node) and the GPS-PL
  // bias (1 per node) besides the 15 of the IMU state: 18 per node; 50 s chunks.
  const double span_s = 200.0;
  LongDrive d(span_s, 100.0, 4);
  const Trajectory& traj = d.traj;
  const double t0 = traj.start_time_s();
  const Llh origin = llh_from_ecef(test::truth_state(traj, t0).p_ecef_m);
  const Vector3d o = ecef_from_llh(origin);
  const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();  // ENU -> ECEF
  const Vector3d base = o + R * Vector3d(30.0, -20.0, 1.0);
  std::vector<Vector3d> sats;
  const double el[8] = {80, 55, 38, 22, 62, 30, 45, 18},
               az[8] = {10, 80, 150, 210, 260, 310, 30, 120};
  for (int i = 0; i < 8; ++i) {
    const double e = el[i] * kDegToRad, a = az[i] * kDegToRad;
    sats.push_back(
        o + R * Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) * 2e7);
  }
  std::mt19937 gen(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<GnssEpoch> epochs;
  for (double t : sample_times(t0, t0 + span_s, 1.0)) {
    const Vector3d p_ant = antenna_position(test::truth_state(traj, t), test::kLever);
    GnssEpoch e;
    e.t_s = t;
    e.has_fix = true;
    e.fix_p_ant_ecef_m = p_ant + Vector3d(nd(gen), nd(gen), nd(gen));
    for (const Vector3d& x : sats) {
      PseudorangeRow p;
      p.tx_ecef_m = x;
      p.constant_m = -(x - base).norm();
      p.sigma_m = 0.7;
      p.observed_m = (x - p_ant).norm() + p.constant_m + 40.0 + 0.2 * (t - t0) + 0.7 * nd(gen);
      e.pseudoranges.push_back(p);
    }
    epochs.push_back(std::move(e));
  }
  d.opt.warm_start_chunk_s = 50.0;
  TightOptions tight;
  tight.estimate_pl_bias = true;

  d.opt.batch_band_solver = false;
  const TightResult ref = run_batch_tight(d.imu, epochs, d.init, d.opt, tight);
  d.opt.batch_band_solver = true;
  const TightResult band = run_batch_tight(d.imu, epochs, d.init, d.opt, tight);
  const SmootherReport &rb = band.smoother.report, &rr = ref.smoother.report;
  EXPECT_EQ(rb.warm_start_chunks, 5);  // nodes 0, 50, 100, 150, and 200 alone
  EXPECT_EQ(rb.warm_start_iterations, rr.warm_start_iterations);
  EXPECT_EQ(rb.iterations, rr.iterations);
  EXPECT_EQ(rb.solver_summary.find("NO_CONVERGENCE"), std::string::npos) << rb.solver_summary;
  EXPECT_LE(std::abs(rb.final_cost - rr.final_cost), kMaxRelCostDiff * rr.final_cost);
  EXPECT_LT(max_position_difference_m(band.smoother.states, ref.smoother.states), kMaxDiff_m);
  double clock_diff_m = 0.0;
  for (size_t k = 0; k < band.nodes.size(); ++k)
    clock_diff_m = std::max(clock_diff_m, std::abs(band.nodes[k].clock_m - ref.nodes[k].clock_m));
  EXPECT_LT(clock_diff_m, kMaxDiff_m);
  // 8 signals with 0.7 m noise, IMU-smoothed: well under a metre.
  EXPECT_LT(test::mean_antenna_error_m(traj, band.smoother.states), 1.0);
}

/// r = W (sum_i C_i x_i - b) over 1-3 Euclidean blocks: a linear least-squares term.
class LinearTerm final : public ceres::CostFunction {
 public:
  LinearTerm(std::vector<Eigen::MatrixXd> C, Eigen::VectorXd b)
      : C_(std::move(C)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(b_.size()));
    for (const Eigen::MatrixXd& c : C_)
      mutable_parameter_block_sizes()->push_back(static_cast<int>(c.cols()));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, b_.size());
    r = -b_;
    for (size_t i = 0; i < C_.size(); ++i) {
      r += C_[i] * Eigen::Map<const Eigen::VectorXd>(x[i], C_[i].cols());
      if (jacobians && jacobians[i])
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[i], C_[i].rows(), C_[i].cols()) = C_[i];
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> C_;
  Eigen::VectorXd b_;
};

TEST(BatchBand, LinearChainReachesTheDenseLeastSquaresSolution) {
  // A linear chain of 30 nodes, each a 3-vector and (every third node) an extra 2-vector,
  // measured directly and linked to the next node by random linear terms: the minimum is the
  // dense normal-equations solution (an independent solver). LM from a start 10 units off
  // reaches it in its first steps (the initial radius 1e10 is nearly Gauss-Newton); the
  // function tolerance stops it within ~1e-10 relative cost, i.e. ~1e-5 of a unit sigma:
  // 1e-6 on unit-scale unknowns.
  const int n = 30;
  std::mt19937 gen(2);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j)
        m(i, j) = nd(gen);
    return m;
  };
  std::vector<Eigen::VectorXd> a(n), e(n);  // node blocks
  std::unordered_map<const double*, int> node_of;
  std::vector<double*> order;  // all blocks in a fixed order, for the dense solution
  for (int k = 0; k < n; ++k) {
    a[k] = Eigen::VectorXd::Constant(3, 10.0);
    node_of[a[k].data()] = k;
    order.push_back(a[k].data());
    if (k % 3 == 0) {
      e[k] = Eigen::VectorXd::Constant(2, -10.0);
      node_of[e[k].data()] = k;
      order.push_back(e[k].data());
    }
  }
  ceres::Problem problem;
  for (int k = 0; k < n; ++k) {
    problem.AddResidualBlock(new LinearTerm({Eigen::MatrixXd::Identity(3, 3)}, rnd(3, 1)), nullptr,
                             a[k].data());
    if (k % 3 == 0)
      problem.AddResidualBlock(
          new LinearTerm({rnd(2, 3), Eigen::MatrixXd::Identity(2, 2)}, rnd(2, 1)), nullptr,
          a[k].data(), e[k].data());
    if (k + 1 < n)
      problem.AddResidualBlock(new LinearTerm({rnd(4, 3), rnd(4, 3)}, rnd(4, 1)), nullptr,
                               a[k].data(), a[k + 1].data());
  }
  // Dense solution: J and r at x = 0 (linear, so J is constant), x* = -(J^T J)^-1 J^T r(0).
  std::vector<double> zero_values;
  for (double* p : order) {
    const int size = problem.ParameterBlockSize(p);
    zero_values.insert(zero_values.end(), p, p + size);
    std::fill_n(p, size, 0.0);
  }
  ceres::CRSMatrix jac;
  std::vector<double> r0;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = order;
  problem.Evaluate(eo, nullptr, &r0, nullptr, &jac);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int i = 0; i < jac.num_rows; ++i)
    for (int k = jac.rows[i]; k < jac.rows[i + 1]; ++k)
      J(i, jac.cols[k]) = jac.values[k];
  const Eigen::VectorXd x_star =
      -(J.transpose() * J)
           .ldlt()
           .solve(J.transpose() * Eigen::Map<Eigen::VectorXd>(r0.data(), r0.size()));
  size_t o = 0;
  for (double* p : order) {  // back to the start values
    const int size = problem.ParameterBlockSize(p);
    std::copy_n(zero_values.data() + o, size, p);
    o += static_cast<size_t>(size);
  }

  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  detail::BandLm lm;
  ASSERT_TRUE(lm.build(problem, ids, node_of, 0, n));
  ceres::Solver::Options so;
  so.function_tolerance = 1e-10;
  so.initial_trust_region_radius = 1e10;
  ceres::Solver::Summary sum;
  lm.solve(so, &sum);
  EXPECT_EQ(sum.termination_type, ceres::CONVERGENCE) << sum.message;
  EXPECT_LE(sum.iterations.size(), 5u);
  double err = 0.0;
  o = 0;
  for (double* p : order) {
    const int size = problem.ParameterBlockSize(p);
    for (int j = 0; j < size; ++j)
      err = std::max(err, std::abs(p[j] - x_star[static_cast<Eigen::Index>(o) + j]));
    o += static_cast<size_t>(size);
  }
  EXPECT_LT(err, 1e-6);
}

TEST(BatchBand, ResidualBlockAcrossTwoNodesIsNotBanded) {
  // A bias link between nodes 0 and 2 breaks the block-tridiagonal structure: build() refuses
  // it (the caller then runs ceres::Solve); without it the same problem is accepted.
  test::DriveChain d(5.0, 50.0, 0.0);
  detail::BatchChain& c = d.c;
  ceres::Problem& problem = d.problem;
  ASSERT_GE(c.nodes.size(), 3u);
  const auto node_of = detail::node_of_blocks(c, {});
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  detail::BandLm lm;
  EXPECT_TRUE(lm.build(problem, ids, node_of, 0, static_cast<int>(c.nodes.size())));
  problem.AddResidualBlock(detail::make_bias_factor(2.0, d.opt).release(), nullptr,
                           c.blocks[0].motion, c.blocks[2].motion);
  problem.GetResidualBlocks(&ids);
  EXPECT_FALSE(lm.build(problem, ids, node_of, 0, static_cast<int>(c.nodes.size())));
  // Holding node 1 does not make it banded either (nodes 0 and 2 are still two apart)...
  EXPECT_FALSE(lm.build(problem, ids, node_of, 0, 3));
  // ...but with node 0 held (a chunk starting at node 1) the link only moves node 2.
  EXPECT_TRUE(lm.build(problem, ids, node_of, 1, static_cast<int>(c.nodes.size())));
}

}  // namespace
}  // namespace plnav::fgo
