// Batch scale (issue 10 item 4), Release only (tests/slow: ctest label `slow`, which CI's
// sanitizer stage does not build): a 10 h drive converges without hitting the iteration cap and
// its error matches the 1 h run's of the same drive, and without the warm start a 2.5 h one
// stalls at the cap. The IMU runs at 10-50 Hz to keep the tests cheap (the batch cost is per
// node, 1 Hz here; the rate only scales the preintegration).
#include <cstdio>

#include <gtest/gtest.h>

#include "fgo/long_drive.hpp"

namespace plnav::fgo {
namespace {

using test::hit_cap;
using test::LongDrive;

TEST(BatchScaleSlow, TenHourRunConvergesAndMatchesOneHour) {
  // Issue 10's acceptance case: 10 h at 1 Hz (36,000 nodes). The IMU runs at 10 Hz so that the
  // test stays ~15 s: the solve's cost is per node, the IMU rate only scales the preintegration
  // (bench_batch_scale 10 runs the same length at 200 Hz).
  const double long_s = 10.0 * 3600.0, short_s = 3600.0;
  const LongDrive d(long_s, 10.0);
  const SmootherResult one_hour = run_batch(d.imu, d.fixes(short_s), d.init, d.opt);
  const SmootherResult long_run = run_batch(d.imu, d.fixes(long_s - 1.0), d.init, d.opt);
  const double e1 = test::mean_antenna_error_m(d.traj, one_hour.states);
  const double e2 = test::mean_antenna_error_m(d.traj, long_run.states);
  std::printf(
      "batch scale: 1 h %zu nodes MAE %.3f m, %d+%d it, build %.2f s solve %.2f s; 10 h %zu "
      "nodes MAE %.3f m, %d+%d it, build %.2f s solve %.2f s\n",
      one_hour.states.size(), e1, one_hour.report.warm_start_iterations, one_hour.report.iterations,
      one_hour.report.build_s, one_hour.report.solve_s, long_run.states.size(), e2,
      long_run.report.warm_start_iterations, long_run.report.iterations, long_run.report.build_s,
      long_run.report.solve_s);
  EXPECT_FALSE(hit_cap(one_hour)) << one_hour.report.solver_summary;
  EXPECT_FALSE(hit_cap(long_run)) << long_run.report.solver_summary;
  EXPECT_EQ(long_run.report.trust_warnings, 0);
  EXPECT_GT(long_run.report.warm_start_chunks, 1);
  // The per-node error depends on the local noise and manoeuvres, not on the length of the run:
  // 2 m fixes smoothed by the IMU give ~0.5 m. The MAE of thousands of nodes whose errors are
  // correlated over tens of seconds (~100 independent samples) varies by ~5 % between spans;
  // 1.15 allows three times that. A solve that stopped early is metres off.
  EXPECT_LT(e2, 1.15 * e1);
  EXPECT_LT(e1, 1.0);
}

TEST(BatchScaleSlow, WithoutWarmStartTheLongRunStallsAtTheCap) {
  // Why the warm start exists: from gyro dead-reckoned attitudes (heading drift of the turn-on
  // bias, ~100 deg over 2.5 h) LM does not reach the solution within the default cap. The cap
  // warning fires.
  const double long_s = 2.5 * 3600.0;
  LongDrive d(long_s);
  d.opt.warm_start_chunk_s = 0.0;
  const SmootherResult r = run_batch(d.imu, d.fixes(long_s - 1.0), d.init, d.opt);
  std::printf("no warm start: %d iterations, MAE %.3f m, %s\n", r.report.iterations,
              test::mean_antenna_error_m(d.traj, r.states), r.report.solver_summary.c_str());
  EXPECT_TRUE(hit_cap(r));
  EXPECT_GE(r.report.trust_warnings, 1);
}

}  // namespace
}  // namespace plnav::fgo
