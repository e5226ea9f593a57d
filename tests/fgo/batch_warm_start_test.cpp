// Batch warm start (src/fgo/batch/batch_warm_start.cpp, issue 10): a chunk whose solve Ceres
// reports not usable is counted, named in one trust warning (so `plnav fuse --strict` fails), keeps
// its start values, and does not stop the other chunks from being solved.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include "fgo/graph/graph.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

/// A factor that cannot be evaluated (as a NaN-producing factor would): Ceres fails the solve.
class UnevaluableInWarmStart final : public ceres::SizedCostFunction<3, 9> {
 public:
  bool Evaluate(double const* const*, double*, double**) const override { return false; }
};

TEST(BatchWarmStart, UnusableChunkIsCountedWarnedAndTheOthersSolved) {
  const Trajectory traj = test::make_drive(205.0);
  const double t0 = traj.start_time_s();
  const std::vector<ImuSample> imu = exact_imu_samples(traj, t0, t0 + 200.0, 50.0);
  // Exact fixes (1 cm sigma): a solved chunk is at the truth within centimetres.
  const std::vector<PositionFix> fixes = test::make_fixes(traj, t0, t0 + 200.0, 1.0, 0.0);
  FgoOptions opt = test::automotive_options();
  opt.warm_start_chunk_s = 60.0;
  const NavState init = test::truth_state(traj, t0);

  SmootherReport report;
  ceres::Problem problem(detail::chain_problem_options());
  PoseManifold manifold;
  detail::BatchChain c =
      detail::build_batch_chain(imu, detail::fix_times(fixes), detail::anchors_of(fixes), init, opt,
                                report, problem, manifold);
  ASSERT_EQ(c.nodes.size(), 201u);
  for (size_t k = 0; k < c.nodes.size(); ++k)
    problem.AddResidualBlock(
        detail::make_position_factor(fixes[size_t(c.nodes[k].fix)], opt, c.origin_ecef_m).release(),
        nullptr, c.blocks[k].pose);
  // Node 90 lies in the second chunk (nodes 60..119).
  problem.AddResidualBlock(new UnevaluableInWarmStart, nullptr, c.blocks[90].motion);
  // Node 90 starts 1 m east-ish of its anchor: a solved chunk would pull it back to the fixes.
  c.blocks[90].pose[0] += 1.0;
  const Eigen::Vector3d start_m(c.blocks[90].pose[0], c.blocks[90].pose[1], c.blocks[90].pose[2]);
  detail::warm_start(problem, c, opt, report);

  // Chunks start at nodes 0, 60, 120, 180 (every 60 s; nodes 180..200 are the last chunk).
  EXPECT_EQ(report.warm_start_chunks, 4);
  EXPECT_EQ(report.warm_start_chunks_failed, 1);
  EXPECT_EQ(report.trust_warnings, 1);
  ASSERT_EQ(report.warnings.size(), 1u);
  const std::string& w = report.warnings.front();
  EXPECT_NE(w.find("not trustworthy: 1 of 4 warm-start chunks"), std::string::npos) << w;
  char span[64];
  std::snprintf(span, sizeof span, "t = %.3f .. %.3f s", t0 + 60.0, t0 + 119.0);
  EXPECT_NE(w.find(span), std::string::npos) << w;
  // The failed chunk kept its start values (an anchored position is not re-predicted; 1e-6 m
  // allows the round trip through absolute ECEF of the re-prediction, ulp ~1e-9 m).
  const Eigen::Vector3d kept_m(c.blocks[90].pose[0], c.blocks[90].pose[1], c.blocks[90].pose[2]);
  EXPECT_LT((kept_m - start_m).norm(), 1e-6);
  // The chunks after it were solved: at the truth within 5 cm (1 cm fixes, exact IMU; the
  // start of chunk 3 is predicted from the failed chunk's unsolved last node, metres off).
  for (size_t k : {size_t(30), size_t(150), size_t(190)}) {
    const NavState s = detail::state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m);
    const NavState t = test::truth_state(traj, s.t_s);
    EXPECT_LT((antenna_position(s, test::kLever) - antenna_position(t, test::kLever)).norm(), 0.05)
        << "node " << k;
  }
}

TEST(BatchWarmStart, UsableRunCountsNoFailure) {
  const Trajectory traj = test::make_drive(205.0);
  const double t0 = traj.start_time_s();
  const std::vector<ImuSample> imu = exact_imu_samples(traj, t0, t0 + 200.0, 50.0);
  FgoOptions opt = test::automotive_options();
  opt.warm_start_chunk_s = 60.0;
  const SmootherResult r = run_batch(imu, test::make_fixes(traj, t0, t0 + 200.0, 1.0, 0.0),
                                     test::truth_state(traj, t0), opt);
  EXPECT_EQ(r.report.warm_start_chunks, 4);
  EXPECT_EQ(r.report.warm_start_chunks_failed, 0);
  EXPECT_EQ(r.report.trust_warnings, 0);
}

}  // namespace
}  // namespace plnav::fgo
