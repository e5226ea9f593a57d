// Batch scale (issue 10 item 4). BatchScaleSlow: ctest label `slow` (tests/CMakeLists.txt;
// Release only, CI's ASan stage excludes it): a 10 h drive converges without hitting the
// iteration cap and its error matches the 1 h run's of the same drive, and without the warm
// start a 2.5 h one stalls at the cap. Dropping the stored IMU samples (keep_imu_samples) and
// building the preintegrations on two threads give the same answer. The IMU runs at 10-50 Hz
// to keep the tests cheap (the batch cost is per node, 1 Hz here; the rate only scales the
// preintegration).
#include <gtest/gtest.h>

#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

struct LongDrive {
  Trajectory traj;
  std::vector<ImuSample> imu;
  FgoOptions opt = test::automotive_options();
  NavState init;

  explicit LongDrive(double duration_s, double imu_rate_hz = 50.0)
      : traj(test::make_drive(duration_s + 5.0)) {
    ImuErrorModel m = ImuErrorModel::automotive();  // turn-on gyro bias 50 deg/h (1 sigma)
    m.rate_hz = imu_rate_hz;
    m.seed = 3;
    SimulatedImu sim = simulate_imu(traj, m, traj.start_time_s(), traj.start_time_s() + duration_s);
    imu = std::move(sim.samples);
    opt.noise = m.noise();
    init = test::truth_state(traj, traj.start_time_s());
  }
  /// 1 Hz fixes with 2 m white noise per ENU axis over the first duration_s seconds.
  std::vector<PositionFix> fixes(double duration_s) const {
    return test::make_fixes(traj, traj.start_time_s(), traj.start_time_s() + duration_s, 1.0, 2.0);
  }
};

double max_position_difference_m(const SmootherResult& a, const SmootherResult& b) {
  double d = 0.0;
  for (size_t k = 0; k < a.states.size(); ++k)
    d = std::max(d, (a.states[k].p_ecef_m - b.states[k].p_ecef_m).norm());
  return d;
}

bool hit_cap(const SmootherResult& r) {
  return r.report.solver_summary.find("NO_CONVERGENCE") != std::string::npos;
}

TEST(BatchScaleSlow, TenHourRunConvergesAndMatchesOneHour) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "Release only (label slow)";
#endif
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
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "Release only (label slow)";
#endif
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

TEST(BatchScale, KeepSamplesAndBuildThreadsDoNotChangeTheAnswer) {
  // 20 min: three chunks of the warm start, enough intervals for two build threads.
  const double span_s = 1200.0;
  LongDrive d(span_s);
  const std::vector<PositionFix> fixes = d.fixes(span_s - 1.0);
  d.opt.keep_imu_samples = false;
  d.opt.build_threads = 1;
  const SmootherResult base = run_batch(d.imu, fixes, d.init, d.opt);
  d.opt.keep_imu_samples = true;
  const SmootherResult kept = run_batch(d.imu, fixes, d.init, d.opt);
  d.opt.keep_imu_samples = false;
  d.opt.build_threads = 2;
  const SmootherResult threaded = run_batch(d.imu, fixes, d.init, d.opt);
  ASSERT_EQ(kept.states.size(), base.states.size());
  ASSERT_EQ(threaded.states.size(), base.states.size());
  // The samples are stored beside the increments, never read by the batch; each interval is
  // integrated by the same code on any thread: both must be exact (1e-6 m is far below noise).
  EXPECT_LE(max_position_difference_m(base, kept), 1e-6);
  EXPECT_LE(max_position_difference_m(base, threaded), 1e-6);
  EXPECT_EQ(base.report.final_cost, threaded.report.final_cost);
  EXPECT_LT(test::mean_antenna_error_m(d.traj, base.states), 1.0);
}

}  // namespace
}  // namespace plnav::fgo
