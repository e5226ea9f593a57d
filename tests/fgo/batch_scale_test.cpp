// Batch scale (issue 10 item 4): dropping the stored IMU samples (keep_imu_samples) and
// building the preintegrations on two threads give the same answer. The 10 h and no-warm-start
// runs are Release-only: tests/slow/batch_scale_test.cpp.
#include <gtest/gtest.h>

#include "long_drive.hpp"

namespace plnav::fgo {
namespace {

using test::LongDrive;
using test::max_position_difference_m;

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
  EXPECT_LE(max_position_difference_m(base.states, kept.states), 1e-6);
  EXPECT_LE(max_position_difference_m(base.states, threaded.states), 1e-6);
  EXPECT_EQ(base.report.final_cost, threaded.report.final_cost);
  EXPECT_LT(test::mean_antenna_error_m(d.traj, base.states), 1.0);
}

}  // namespace
}  // namespace plnav::fgo
