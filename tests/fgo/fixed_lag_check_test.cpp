// The fixed-lag cost check (docs/fgo.md "Warnings", src/fgo/fixed_lag_check.cpp): the window's
// normalised chi-square per update. Honest noise: ~1, no warning; 2 m noise claimed as 0.2 m:
// chi-square ~100 on the positions for every update, more than window_nodes in a row, one
// counted trust warning.
#include <gtest/gtest.h>

#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

struct WindowCheckCase {
  Trajectory traj = test::make_drive(60.0);
  SimulatedImu sim;
  std::vector<PositionFix> fixes;
  NavState init;
  FgoOptions opt = test::automotive_options();
  WindowCheckCase() {
    ImuErrorModel m = ImuErrorModel::automotive();
    m.seed = 5;
    sim = simulate_imu(traj, m, traj.start_time_s(), traj.start_time_s() + 40.0);
    fixes = test::make_fixes(traj, traj.start_time_s(), traj.start_time_s() + 39.0, 1.0, 2.0);
    init = test::truth_state(traj, traj.start_time_s());
  }
};

TEST(FixedLagWindowCheck, HonestNoiseHasNoWarning) {
  const WindowCheckCase c;
  const SmootherResult r = run_fixed_lag(c.sim.samples, c.fixes, c.init, c.opt);
  EXPECT_EQ(r.report.window_inconsistent, 0);
  EXPECT_EQ(r.report.trust_warnings, 0);
  // 2 m noise stated as 2 m: the window's chi-square is of order 1 (the IMU and bias rows fit
  // better than their densities, so below 1), far below the limit of 5.
  EXPECT_GT(r.report.window_chi2_median, 0.05);
  EXPECT_LT(r.report.window_chi2_max, 5.0);
}

TEST(FixedLagWindowCheck, SigmasFarTooSmallAreOneCountedWarning) {
  WindowCheckCase c;
  c.opt.position_cov_scale = 0.01;  // 2 m noise claimed as 0.2 m
  c.opt.gate_sigma = 0.0;           // the gate would reject such fixes instead
  const SmootherResult r = run_fixed_lag(c.sim.samples, c.fixes, c.init, c.opt);
  EXPECT_EQ(r.report.window_inconsistent, 1);  // one run of inconsistent updates: one warning
  EXPECT_GE(r.report.trust_warnings, 1);
  EXPECT_GT(r.report.window_chi2_longest_run, c.opt.window_nodes);
  bool named = false;
  for (const std::string& w : r.report.warnings)
    named = named || w.find("consecutive updates") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace plnav::fgo
