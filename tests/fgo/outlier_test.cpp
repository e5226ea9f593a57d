// Gross position outliers (issue 9 item 1): a fix millions of metres off (or at the Earth's
// centre) is rejected by the height check or the innovation gate and counted; the trajectory
// is unaffected. Honest fixes, including the first one after a 10 s outage, are never rejected.
#include <gtest/gtest.h>

#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

struct OutlierCase {
  Trajectory traj = test::make_drive(60.0);
  SimulatedImu sim;
  std::vector<PositionFix> fixes;
  NavState init;
  FgoOptions opt = test::automotive_options();
  OutlierCase() {
    ImuErrorModel m = ImuErrorModel::automotive();
    m.seed = 21;
    sim = simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
    fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 1.0, 1.0, 2.0, 13);
    init = test::truth_state(traj, traj.start_time_s());
  }
  double mean_error(const std::vector<NavState>& states) const {
    return test::mean_antenna_error_m(traj, states);
  }
};

const OutlierCase& outlier_case() {
  static const OutlierCase c;
  return c;
}

TEST(Outliers, OneGrossFixIsRejectedAndTheTrajectoryIsUnaffected) {
  const OutlierCase& c = outlier_case();
  const SmootherResult clean = run_batch(c.sim.samples, c.fixes, c.init, c.opt);
  EXPECT_EQ(clean.report.positions_rejected, 0);
  const double e_clean = c.mean_error(clean.states);
  for (const double bad_y : {-1e10, 4294967296.0}) {
    std::vector<PositionFix> f = c.fixes;
    f[25].p_ant_ecef_m.y() = bad_y;
    const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
    const double e = c.mean_error(r.states);
    std::printf("y = %.3g m: 3D MAE %.3f m vs clean %.3f m, %ld rejected\n", bad_y, e, e_clean,
                r.report.positions_rejected);
    EXPECT_EQ(r.report.positions_rejected, 1);
    EXPECT_LE(e, 1.1 * e_clean);  // one fix of 59 missing: within 10 % of the clean run
    bool named = false;
    for (const std::string& w : r.report.warnings)
      named |= w.find("position 25 at t = ") != std::string::npos;
    EXPECT_TRUE(named);
  }
  std::vector<PositionFix> f = c.fixes;
  f[30].p_ant_ecef_m.setZero();  // x = y = z = 0: 6371 km below the surface
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 1);
  EXPECT_LE(c.mean_error(r.states), 1.1 * e_clean);
}

TEST(Outliers, FixedLagRejectsTheSameGrossFix) {
  // The gate runs before the fixed lag too (causally: a fix is judged on the past only). Without
  // it, one fix at y = -1e10 m dragged every later causal state off the Earth.
  const OutlierCase& c = outlier_case();
  const double e_clean = c.mean_error(run_fixed_lag(c.sim.samples, c.fixes, c.init, c.opt).states);
  std::vector<PositionFix> f = c.fixes;
  f[25].p_ant_ecef_m.y() = -1e10;
  const SmootherResult r = run_fixed_lag(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 1);
  EXPECT_FALSE(r.has_position[25]);
  EXPECT_LE(c.mean_error(r.states), 1.1 * e_clean);  // one fix of 59 missing
}

TEST(Outliers, NothingRejectedAfterATenSecondOutage) {
  const OutlierCase& c = outlier_case();
  std::vector<PositionFix> f;
  for (const PositionFix& x : c.fixes)  // outage over the turns (t0 + 20 .. 30 s)
    if (x.t_s < c.traj.start_time_s() + 20.0 || x.t_s > c.traj.start_time_s() + 30.0)
      f.push_back(x);
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 0);
  // And a 30 m error right after the outage is still accepted (the gate widens with the
  // outage: about 25 m sigma after 10 s at 1 m/s^2), not silently dropped.
  std::vector<PositionFix> g = f;
  for (PositionFix& x : g)
    if (x.t_s > c.traj.start_time_s() + 30.0 && x.t_s < c.traj.start_time_s() + 31.5)
      x.p_ant_ecef_m.x() += 30.0;
  EXPECT_EQ(run_batch(c.sim.samples, g, c.init, c.opt).report.positions_rejected, 0);
}

TEST(Outliers, AGrossFixRightAfterALongOutageIsRejected) {
  // The first fix after a 45 s outage, 10 km off. The IMU gate's sigma is then about
  // sqrt(45^3 / 3) = 174 m at 1 m/s^2 (10 sigma: 1.7 km); the constant-velocity check that keeps
  // fixes a drifting IMU prediction rejects must be no wider (its accel term grew as span^2
  // and let this fix in at 9.7 sigma).
  const OutlierCase& c = outlier_case();
  const double t0 = c.traj.start_time_s();
  std::vector<PositionFix> f;
  for (const PositionFix& x : c.fixes)
    if (x.t_s < t0 + 10.0 || x.t_s > t0 + 55.0) f.push_back(x);
  size_t first_after = 0;
  while (f[first_after].t_s < t0 + 55.0)
    ++first_after;
  const SmootherResult clean = run_batch(c.sim.samples, f, c.init, c.opt);
  ASSERT_EQ(clean.report.positions_rejected, 0);
  f[first_after].p_ant_ecef_m.x() += 1e4;
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 1);
  bool named = false;
  for (const std::string& w : r.report.warnings)
    named |= w.find("position " + std::to_string(first_after) + " at t = ") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Outliers, OneFixOnlyTheConstantVelocityCheckAcceptsIsRejected) {
  // A fix 46 m off (48 m from the prediction with its noise): 14.6 sigma from the IMU prediction
  // (3.3 m sigma: P 6.9 m^2 + 4 m^2 of the fix), but within 10 sigma of the constant-velocity
  // prediction of the two fixes before it (5 m sigma: sqrt(4 * 2^2 + 4 + 1.5^3 / 3 + 4), both
  // fixes' noise extrapolated plus the white-acceleration term). The gate re-anchors only on two
  // consecutive such fixes; on this one alone it moved the prediction onto the wrong fix, kept
  // it, and then rejected the next 30 honest fixes (the old code fails here with 30 rejected).
  const OutlierCase& c = outlier_case();
  const double e_clean = c.mean_error(run_batch(c.sim.samples, c.fixes, c.init, c.opt).states);
  std::vector<PositionFix> f = c.fixes;
  f[30].p_ant_ecef_m.x() += 46.0;
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 1);
  EXPECT_FALSE(r.has_position[30]);
  bool named = false, reanchored = false;
  for (const std::string& w : r.report.warnings) {
    named |= w.find("position 30 at t = ") != std::string::npos &&
             w.find("only a constant-velocity prediction agreed") != std::string::npos;
    reanchored |= w.find("re-anchored") != std::string::npos;
  }
  EXPECT_TRUE(named);
  EXPECT_FALSE(reanchored);
  EXPECT_LE(c.mean_error(r.states), 1.1 * e_clean);  // one fix of 59 missing
}

/// Runs the batch with fixes 30 and 31 moved by d30_m and d31_m (ECEF); expects both rejected,
/// every other fix kept and the MAE near the clean run's.
void expect_two_wrong_fixes_rejected(const Eigen::Vector3d& d30_m, const Eigen::Vector3d& d31_m) {
  const OutlierCase& c = outlier_case();
  const double e_clean = c.mean_error(run_batch(c.sim.samples, c.fixes, c.init, c.opt).states);
  std::vector<PositionFix> f = c.fixes;
  f[30].p_ant_ecef_m += d30_m;
  f[31].p_ant_ecef_m += d31_m;
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  const double e = c.mean_error(r.states);
  std::printf(
      "fixes 30, 31 off by (%.0f %.0f %.0f), (%.0f %.0f %.0f) m: 3D MAE %.3f m vs clean "
      "%.3f m, %ld rejected\n",
      d30_m.x(), d30_m.y(), d30_m.z(), d31_m.x(), d31_m.y(), d31_m.z(), e, e_clean,
      r.report.positions_rejected);
  ASSERT_EQ(r.has_position.size(), f.size());  // one node per fix (1 s fixes)
  for (size_t k = 0; k < f.size(); ++k)
    EXPECT_EQ(r.has_position[k], k != 30 && k != 31) << "fix " << k;
  EXPECT_EQ(r.report.positions_rejected, 2);
  // Two of 59 fixes missing, next to each other: the one-missing bound (10 %) doubled. The
  // defect kept one of them and rejected 5-6 honest fixes after it (MAE 1.61 / 2.33 m vs 0.83).
  EXPECT_LE(e, 1.2 * e_clean);
}

TEST(Outliers, TwoConsecutiveWrongFixesInOppositeDirectionsAreBothRejected) {
  // 46 m +x then 46 m -x: each alone within 10 sigma of the constant-velocity prediction from
  // fixes 28, 29, but 92 m from each other over 1 s (~23 sigma): not a step. Fix 31 was judged
  // against the constant-velocity prediction only, and with P after two intervals (fix 30
  // waited) it passed the IMU gate and pulled the prediction off: honest fixes 32-37 rejected.
  expect_two_wrong_fixes_rejected({46.0, 0.0, 0.0}, {-46.0, 0.0, 0.0});
}

TEST(Outliers, TwoConsecutiveWrongFixesInDifferentDirectionsAreBothRejected) {
  // 46 m +x then 46 m +y: 65 m apart over 1 s (before: honest fixes 32-36 rejected).
  expect_two_wrong_fixes_rejected({46.0, 0.0, 0.0}, {0.0, 46.0, 0.0});
}

TEST(Outliers, AFixWithinOneMillisecondDoesNotConfirmAWaitingFix) {
  // The fixed lag gates every fix, duplicates included (make_nodes drops them afterwards): a
  // copy of the wrong fix 30, 0.5 ms later, agreed with it and re-anchored the prediction with a
  // velocity divided by 5e-4 s, keeping fix 30. It must not confirm (limits::kMinNodeInterval_s).
  const OutlierCase& c = outlier_case();
  std::vector<PositionFix> f = c.fixes;
  f[30].p_ant_ecef_m.x() += 46.0;
  PositionFix dup = f[30];
  dup.t_s += 5e-4;
  f.insert(f.begin() + 31, dup);
  const SmootherResult r = run_fixed_lag(c.sim.samples, f, c.init, c.opt);
  bool reanchored = false;
  for (const std::string& w : r.report.warnings)
    reanchored |= w.find("re-anchored") != std::string::npos;
  EXPECT_FALSE(reanchored);
  EXPECT_EQ(r.report.positions_rejected, 2);  // fix 30 and its copy
  EXPECT_FALSE(r.has_position[30]);
}

TEST(Outliers, TwoConsecutiveFixesTheConstantVelocityCheckAcceptsReanchor) {
  // The same 46 m offset on every fix from 30 on (as honest fixes look to an IMU prediction
  // that drifted): fix 31 fails the IMU gate (judged with P as one interval after the waiting
  // fix 30; with P after 2 s without an update it was 10.7 sigma), agrees with the
  // constant-velocity prediction and with fix 30 (the same step), so it re-anchors the
  // prediction, and fix 30 is kept with it.
  const OutlierCase& c = outlier_case();
  std::vector<PositionFix> f = c.fixes;
  for (size_t k = 30; k < f.size(); ++k)
    f[k].p_ant_ecef_m.x() += 46.0;
  const SmootherResult r = run_batch(c.sim.samples, f, c.init, c.opt);
  EXPECT_EQ(r.report.positions_rejected, 0);
  bool reanchored = false;
  for (const std::string& w : r.report.warnings)
    reanchored |= w.find("re-anchored 1 time(s)") != std::string::npos;
  EXPECT_TRUE(reanchored);
}

}  // namespace
}  // namespace plnav::fgo
