// Trust warnings (issue 8 item 2): a solve that hit its iteration cap, a final cost far above
// its expectation, or a heading that no motion made observable is flagged and counted.
#include <gtest/gtest.h>

#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

bool has_warning(const SmootherReport& r, const std::string& needle) {
  for (const std::string& w : r.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

struct TrustCase {
  Trajectory traj = test::make_drive(60.0);
  SimulatedImu sim;
  std::vector<PositionFix> fixes;
  NavState init;
  FgoOptions opt = test::automotive_options();
  TrustCase() {
    ImuErrorModel m = ImuErrorModel::automotive();
    m.seed = 5;
    sim = simulate_imu(traj, m, traj.start_time_s(), traj.start_time_s() + 30.0);
    fixes = test::make_fixes(traj, traj.start_time_s(), traj.start_time_s() + 29.0, 1.0, 2.0);
    init = test::truth_state(traj, traj.start_time_s());
  }
};

TEST(TrustWarnings, HonestRunHasNone) {
  const TrustCase c;
  const SmootherResult r = run_batch(c.sim.samples, c.fixes, c.init, c.opt);
  EXPECT_EQ(r.report.trust_warnings, 0);  // 2 m noise stated as 2 m: chi-square ~1
}

TEST(TrustWarnings, IterationCapAndCostAboveExpectation) {
  TrustCase c;
  c.opt.max_iterations = 1;
  c.init.p_ecef_m.x() += 20.0;  // far enough that one step does not converge
  const SmootherResult r = run_batch(c.sim.samples, c.fixes, c.init, c.opt);
  EXPECT_TRUE(has_warning(r.report, "iteration cap"));
  EXPECT_GE(r.report.trust_warnings, 1);
  TrustCase d;
  d.opt.position_cov_scale = 0.01;  // 2 m noise claimed as 0.2 m: chi-square ~100 on positions
  const SmootherResult s = run_batch(d.sim.samples, d.fixes, d.init, d.opt);
  EXPECT_TRUE(has_warning(s.report, "times its expectation"));
}

TEST(TrustWarnings, HeadingNotObservableWithoutMotion) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.t0_s = 1.4e9;
  const Trajectory still(st, {ManoeuvreSegment::hold(20.0)});
  const auto imu = exact_imu_samples(still, still.start_time_s(), still.end_time_s(), 100.0);
  const auto fixes =
      test::make_fixes(still, still.start_time_s(), still.end_time_s() - 1.0, 1.0, 0.0);
  const SmootherResult r = run_batch(imu, fixes, test::truth_state(still, still.start_time_s()),
                                     test::automotive_options());
  EXPECT_TRUE(has_warning(r.report, "heading not observable"));
  // The distance is FgoOptions::heading_min_motion_m (init.min_displacement_m), printed as a
  // number a user typed ("5 m", not "5.000000 m").
  EXPECT_TRUE(has_warning(r.report, "never moves 5 m horizontally")) << r.report.warnings.front();
}

TEST(TrustWarnings, HeadingCheckUsesTheInitDisplacement) {
  // Issue 19 item 7: an indoor run that moves 3 m with init.min_displacement_m 0.5 has a
  // heading (it converges in the turns); at the default 5 m it is flagged.
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.t0_s = 1.4e9;
  using M = ManoeuvreSegment;
  const Trajectory small(st, {M::hold(3.0), M::speed_change(1.0, 2.0), M::turn_in(180.0, 4.0),
                              M::speed_change(0.0, 2.0), M::hold(5.0)});
  const auto imu = exact_imu_samples(small, small.start_time_s(), small.end_time_s(), 100.0);
  const auto fixes =
      test::make_fixes(small, small.start_time_s(), small.end_time_s() - 1.0, 1.0, 0.0);
  FgoOptions opt = test::automotive_options();
  const NavState x0 = test::truth_state(small, small.start_time_s());
  EXPECT_TRUE(has_warning(run_batch(imu, fixes, x0, opt).report, "never moves 5 m"));
  opt.heading_min_motion_m = 0.5;
  const SmootherResult r = run_batch(imu, fixes, x0, opt);
  EXPECT_FALSE(has_warning(r.report, "heading not observable"));
  EXPECT_EQ(r.report.trust_warnings, 0);
}

}  // namespace
}  // namespace plnav::fgo
