// The fixed-lag cost check (docs/fgo.md "Warnings", src/fgo/fixed_lag/fixed_lag_check.cpp): the
// window's normalised chi-square per update. Honest noise: ~1, no warning; 2 m noise claimed as 0.2
// m: chi-square ~100 on the positions for every update, more than window_nodes in a row, one
// counted trust warning. A 50 m step in the fixes from t0 + 20 s on: the gate rejects the first
// ones, then the window stops fitting (the chi-square run, named from the first bad update on)
// and the newest node jumps towards them (the jump check).
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "plnav/core/gps_time.hpp"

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
  // Moves from the IMU prediction are of the order of the 2 m fix noise: ~1 sigma of the reach.
  std::printf("[ jump check ] honest: largest move %.3g sigma\n", r.report.window_jump_max_sigma);
  EXPECT_EQ(r.report.window_jumps, 0);
  EXPECT_GT(r.report.window_jump_max_sigma, 0.0);  // the check ran
  EXPECT_LT(r.report.window_jump_max_sigma, 5.0);
}

/// The GPS times the fixed-lag warnings name ("fixed lag: at YYYY/MM/DD hh:mm:ss.s ...").
std::vector<std::string> warned_times(const SmootherReport& r) {
  std::vector<std::string> out;
  const std::string key = "fixed lag: at ";
  for (const std::string& w : r.warnings) {
    const size_t at = w.find(key);
    if (at == std::string::npos) continue;
    const size_t from = at + key.size();
    out.push_back(w.substr(from, 21));
  }
  return out;
}

TEST(FixedLagWindowCheck, PositionStepOf50mWarnsAtTheFirstBadUpdate) {
  WindowCheckCase c;
  const double t_step_s = c.traj.start_time_s() + 20.0;
  for (PositionFix& f : c.fixes)
    if (f.t_s >= t_step_s) f.p_ant_ecef_m += Eigen::Vector3d(30.0, 40.0, 0.0);  // 50 m
  const SmootherResult r = run_fixed_lag(c.sim.samples, c.fixes, c.init, c.opt);
  std::printf(
      "[ jump check ] 50 m step: largest move %.3g sigma, %ld jumps, %ld rejected, %ld "
      "window warnings\n",
      r.report.window_jump_max_sigma, r.report.window_jumps, r.report.positions_rejected,
      r.report.window_inconsistent);
  for (const std::string& w : r.report.warnings)
    std::printf("  %s\n", w.c_str());
  EXPECT_EQ(r.report.window_jumps, 1);
  EXPECT_GE(r.report.window_inconsistent, 1);
  EXPECT_GE(r.report.trust_warnings, 1);
  // The first bad update is the first step fix the gate lets through: the rejected ones got no
  // factor (their updates are consistent dead reckoning), the first accepted one moves the node.
  double t_first_used_s = -1.0;
  for (size_t k = 0; k < r.states.size() && t_first_used_s < 0.0; ++k)
    if (r.states[k].t_s >= t_step_s && r.has_position[k]) t_first_used_s = r.states[k].t_s;
  ASSERT_GT(t_first_used_s, 0.0);
  // Measured: fix 20 rejected (15 sigma), fix 21 kept (the constant-velocity check); the
  // chi-square run starts at 21 and names it; the newest node's biggest move (20.4 m, 7.1
  // sigma: the Huber loss pulls the step in over a few updates) comes one update later and is a
  // second warning naming 22. The earliest time named is the first bad update.
  const std::vector<std::string> times = warned_times(r.report);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(*std::min_element(times.begin(), times.end()),  // fixed-width: sorts as time
            GpsTime::from_seconds(t_first_used_s).to_string(1));
  for (const std::string& t : times)
    EXPECT_LE(t, GpsTime::from_seconds(t_first_used_s + 2.0).to_string(1));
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
