// Automatic initialisation (issue 8 item 1): moving start on metre-level fixes, standstill,
// the initial state attached to the first node at the right time, the mounting checks.
#include <gtest/gtest.h>

#include "fgo/graph/graph.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/init.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

/// 60 s drive that is already at 5 m/s when the data starts: accelerate, turns both ways.
Trajectory moving_drive() {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.heading_deg = 30.0;
  st.speed_m_s = 5.0;
  st.t0_s = 1.4e9;
  using M = ManoeuvreSegment;
  return Trajectory(st, {M::cruise(3.0), M::speed_change(8.0, 4.0), M::turn_in(90.0, 8.0),
                         M::cruise(4.0), M::turn_in(-120.0, 10.0), M::speed_change(4.0, 5.0),
                         M::turn_in(120.0, 10.0), M::cruise(17.0)});
}

struct MovingCase {
  Trajectory traj = moving_drive();
  SimulatedImu sim;
  std::vector<PositionFix> fixes;
  FgoOptions opt = test::automotive_options();
  MovingCase() {
    ImuErrorModel m = ImuErrorModel::automotive();
    m.seed = 11;
    sim = simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
    // LS-grade fixes: 2 m white noise per ENU axis (the middle of issue 8's 1-3 m).
    fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 2.0, 5);
  }
  double mean_error(const std::vector<NavState>& states) const {
    return test::mean_antenna_error_m(traj, states);
  }
  /// Largest heading (yaw about the local down axis) error after t0 + 20 s (deg).
  double max_heading_error_after_20s(const std::vector<NavState>& states) const {
    double worst = 0.0;
    for (const NavState& s : states) {
      if (s.t_s < traj.start_time_s() + 20.0) continue;
      const double dy = rpy_deg_from_q_eb(s.q_eb, s.p_ecef_m).z() -
                        rpy_deg_from_q_eb(test::truth_state(traj, s.t_s).q_eb, s.p_ecef_m).z();
      worst = std::max(worst, std::abs(std::remainder(dy, 360.0)));
    }
    return worst;
  }
};

const MovingCase& moving_case() {
  static const MovingCase c;
  return c;
}

TEST(AutoInit, MovingStartTakesTheMotionPathWithFitSigmas) {
  const MovingCase& c = moving_case();
  const AutoInit ai = auto_initialise(c.sim.samples, c.fixes, kLever, {}, c.opt.prior);
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kMoving);
  const NavState truth = test::truth_state(c.traj, ai.state.t_s);
  const double dv = (ai.state.v_ecef_m_s - truth.v_ecef_m_s).norm();
  const double dyaw = std::remainder(rpy_deg_from_q_eb(ai.state.q_eb, truth.p_ecef_m).z() -
                                         rpy_deg_from_q_eb(truth.q_eb, truth.p_ecef_m).z(),
                                     360.0);
  std::printf("  velocity error %.3f m/s (sigma %.3f), heading error %.2f deg (sigma %.2f)\n", dv,
              ai.prior.velocity_m_s, dyaw, ai.prior.yaw_rad * kRadToDeg);
  // The sigmas follow from the fit: the errors lie within 3 sigma (velocity: 3D norm of three
  // per-axis errors, so sqrt(3) * 3 sigma), and the fit is informative (not the 0.5 m/s / 10 deg
  // defaults by construction: 2 m fixes over 6 s give ~0.5-1 m/s).
  EXPECT_LT(dv, 3.0 * std::sqrt(3.0) * ai.prior.velocity_m_s);
  EXPECT_LT(std::abs(dyaw), 3.0 * ai.prior.yaw_rad * kRadToDeg);
  EXPECT_NE(ai.prior.velocity_m_s, c.opt.prior.velocity_m_s);
  EXPECT_LT(ai.prior.yaw_rad * kRadToDeg, 30.0);
}

TEST(AutoInit, MovingStartBatchAndFixedLagMatchTruthInitialisedRuns) {
  const MovingCase& c = moving_case();
  const AutoInit ai = auto_initialise(c.sim.samples, c.fixes, kLever, {}, c.opt.prior);
  FgoOptions auto_opt = c.opt;
  auto_opt.prior = ai.prior;
  const NavState truth0 = test::truth_state(c.traj, c.fixes.front().t_s);
  const SmootherResult bt = run_batch(c.sim.samples, c.fixes, truth0, c.opt);
  const SmootherResult ba = run_batch(c.sim.samples, c.fixes, ai.state, auto_opt);
  std::vector<NavState> lt, la;
  const SmootherResult ft = run_fixed_lag(c.sim.samples, c.fixes, truth0, c.opt, &lt);
  const SmootherResult fa = run_fixed_lag(c.sim.samples, c.fixes, ai.state, auto_opt, &la);
  const double ebt = c.mean_error(bt.states), eba = c.mean_error(ba.states);
  const double eft = c.mean_error(lt), efa = c.mean_error(la);
  const double hbt = c.max_heading_error_after_20s(bt.states);
  const double hba = c.max_heading_error_after_20s(ba.states);
  const double hft = c.max_heading_error_after_20s(lt);
  const double hfa = c.max_heading_error_after_20s(la);
  std::printf(
      "moving start, 2 m fixes, 3D MAE auto / truth-init: batch %.3f / %.3f m (%.3f), fixed lag "
      "(lagged) %.3f / %.3f m (%.3f), fixed lag causal %.3f / %.3f m; max heading error after "
      "20 s auto / truth-init: batch %.2f / %.2f, fixed lag %.2f / %.2f deg\n",
      eba, ebt, eba / ebt, efa, eft, efa / eft, c.mean_error(fa.states), c.mean_error(ft.states),
      hba, hbt, hfa, hft);
  // Issue 8 acceptance: within 1.2x of the truth-initialised run's 3D MAE (the fixed lag's
  // smoothed output, as in noisy_test.cpp), heading < 3 deg after 20 s. Measured: batch 1.65,
  // fixed lag (window 10, lagged) 2.45 deg; MAE ratios 1.12 / 1.06. The fixed lag was at 7.4
  // deg (6.8 from the truth) while its window solve stopped with every step rejected in 14 of
  // 60 updates (src/fgo/band/window_solve.cpp: the trust radius now carries over between updates).
  EXPECT_LE(eba, 1.2 * ebt);
  EXPECT_LE(efa, 1.2 * eft);
  EXPECT_LT(hba, 3.0);
  EXPECT_LT(hfa, 3.0);
  // No update may have been left unsolved on the way (each would be a trust warning).
  EXPECT_EQ(fa.report.updates_unusable, 0);
  EXPECT_EQ(ft.report.updates_unusable, 0);
}

TEST(AutoInit, MovingStartFixedLagCausalMatchesBatchOverTheSameData) {
  // The fixed lag's causal estimate at t uses the data up to t (the window plus its
  // marginalisation prior): converged, it must equal a batch over the same data, also where the
  // problem is far from linear (a heading several degrees off before and in the turns). A
  // marginal prior that lost or distorted information shows here (fixed_lag_exact_test.cpp
  // checks the linear case). window_iterations 20 lets every update converge; at the default 4
  // the causal estimate of the hardest updates is still moving (13 s: 2.0 deg, 0.63 m from the
  // batch; 25 s: 1.1 deg, 1.1 m), and the old solver's (radius restarted at 1e10) was 6.8 deg
  // off at 25 s against the batch's 3.0.
  const MovingCase& c = moving_case();
  const NavState truth0 = test::truth_state(c.traj, c.fixes.front().t_s);
  FgoOptions opt = c.opt;
  opt.window_iterations = 20;
  const SmootherResult f = run_fixed_lag(c.sim.samples, c.fixes, truth0, opt);
  const double t0 = c.traj.start_time_s();
  for (double t_rel : {13.0, 23.0, 25.0, 40.0}) {
    std::vector<PositionFix> fx;
    for (const PositionFix& p : c.fixes)
      if (p.t_s <= t0 + t_rel + 1e-6) fx.push_back(p);
    std::vector<ImuSample> imu;
    for (const ImuSample& s : c.sim.samples)
      if (s.t_s <= t0 + t_rel + 0.05) imu.push_back(s);
    const NavState b = run_batch(imu, fx, truth0, c.opt).states.back();
    const NavState* fl = nullptr;
    for (const NavState& s : f.states)
      if (std::abs(s.t_s - b.t_s) < 1e-6) fl = &s;
    ASSERT_NE(fl, nullptr);
    const double dyaw = std::remainder(
        rpy_deg_from_q_eb(fl->q_eb, b.p_ecef_m).z() - rpy_deg_from_q_eb(b.q_eb, b.p_ecef_m).z(),
        360.0);
    const double dp = (fl->p_ecef_m - b.p_ecef_m).norm();
    std::printf("t0 + %.0f s: causal fixed lag - batch to t: heading %.3f deg, position %.3f m\n",
                t_rel, dyaw, dp);
    // Measured 0.02-0.18 deg and 0.3-3.8 cm (the prior is linearised where each node left the
    // window; the updates stop at window_function_tolerance). Bounds: 0.5 deg, a sixth of
    // issue 8's 3 deg and ~3x the largest measured; 0.2 m, a tenth of the 2 m fix noise.
    EXPECT_LT(std::abs(dyaw), 0.5) << "t0 + " << t_rel << " s";
    EXPECT_LT(dp, 0.2) << "t0 + " << t_rel << " s";
  }
}

TEST(AutoInit, StandstillStartLevelsAndTakesTheDisplacementHeading) {
  const Trajectory traj = test::make_drive(60.0);  // 3 s at rest, then off at 30 deg
  ImuErrorModel m = ImuErrorModel::automotive();
  m.seed = 4;
  const SimulatedImu sim = simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
  const auto fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 0.5, 9);
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, {});
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kStandstill);
  EXPECT_LT(ai.state.v_ecef_m_s.norm(), 1e-9);
  const NavState truth = test::truth_state(traj, ai.state.t_s);
  const Eigen::Vector3d e = rpy_deg_from_q_eb(ai.state.q_eb, truth.p_ecef_m) -
                            rpy_deg_from_q_eb(truth.q_eb, truth.p_ecef_m);
  // Leveling: the 5 mg turn-on accel bias tilts by up to ~0.3 deg; heading within 3 sigma.
  EXPECT_LT(std::abs(e.x()), 0.5);
  EXPECT_LT(std::abs(e.y()), 0.5);
  EXPECT_LT(std::abs(std::remainder(e.z(), 360.0)), 3.0 * ai.prior.yaw_rad * kRadToDeg);
}

TEST(AutoInit, BackwardPropagationInvertsForward) {
  const Trajectory traj = test::make_drive(60.0);
  const auto imu = exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), 100.0);
  const FgoOptions opt = test::automotive_options();
  detail::ImuCursor cursor(imu);
  const double t0 = traj.start_time_s() + 10.0, t1 = t0 + 5.0;
  const NavState x0 = test::truth_state(traj, t0);
  const NavState x1 = detail::propagate_state(x0, t1, cursor, opt);
  const NavState back = detail::propagate_state(x1, t0, cursor, opt);
  // Exact inverse up to the fixed-point iteration (double precision over ~100 m).
  EXPECT_LT((back.p_ecef_m - x0.p_ecef_m).norm(), 1e-6);
  EXPECT_LT((back.v_ecef_m_s - x0.v_ecef_m_s).norm(), 1e-7);
  EXPECT_LT(test::attitude_error_deg(back, x0), 1e-6);
  // And against the truth: the trapezoid integration of 100 Hz samples over 5 s of turning
  // is good to centimetres.
  const NavState from_truth = detail::propagate_state(test::truth_state(traj, t1), t0, cursor, opt);
  EXPECT_LT((from_truth.p_ecef_m - x0.p_ecef_m).norm(), 0.05);
}

TEST(AutoInit, InitialStateLaterThanTheFirstNodeIsPropagatedBack) {
  const Trajectory traj = test::make_drive(60.0);
  const auto imu = exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), 100.0);
  const auto fixes =
      test::make_fixes(traj, traj.start_time_s() + 5.0, traj.end_time_s() - 1.0, 1.0, 0.0);
  const FgoOptions opt = test::automotive_options();
  // The state 2.5 s after the first fix: before this change it was used as the state at the
  // first fix, 2.5 s * ~7 m/s = metres off.
  const NavState late = test::truth_state(traj, fixes.front().t_s + 2.5);
  const SmootherResult r = run_batch(imu, fixes, late, opt);
  const NavState truth0 = test::truth_state(traj, r.states.front().t_s);
  // Exact data, 1 cm fixes: the first node within a few cm of the truth.
  EXPECT_LT((r.states.front().p_ecef_m - truth0.p_ecef_m).norm(), 0.05);
  EXPECT_LT((r.states.front().v_ecef_m_s - truth0.v_ecef_m_s).norm(), 0.05);
}

/// IMU samples with the sensor turned by R (body -> what the sensor reports).
std::vector<ImuSample> remounted(std::vector<ImuSample> imu, const Eigen::Matrix3d& R) {
  for (ImuSample& s : imu) {
    s.gyro_rad_s = R * s.gyro_rad_s;
    s.accel_m_s2 = R * s.accel_m_s2;
  }
  return imu;
}

std::string init_error(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes) {
  try {
    auto_initialise(imu, fixes, kLever, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AutoInit, UpsideDownImuIsNamedWithTheMountingThatFits) {
  const Trajectory traj = test::make_drive(60.0);
  const auto imu = exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), 100.0);
  const auto fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 1.0, 1.0, 1.0);
  const std::string e = init_error(remounted(imu, Eigen::Vector3d(1, -1, -1).asDiagonal()), fixes);
  EXPECT_NE(e.find("upside down"), std::string::npos) << e;
  EXPECT_NE(e.find("imu.mounting_rpy_deg: [180, 0, 0] fits"), std::string::npos) << e;
  // A sensor x axis pointing up (the sensor pitched 90 deg) names a 90 deg pitch mounting.
  Eigen::Matrix3d R_x_down;
  R_x_down << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  const std::string e2 = init_error(remounted(imu, R_x_down), fixes);
  EXPECT_NE(e2.find("pointing +x"), std::string::npos) << e2;
  EXPECT_NE(e2.find("imu.mounting_rpy_deg: [0, 90, 0] fits"), std::string::npos) << e2;
}

TEST(AutoInit, ImuTurned180AboutZIsDetectedInTheTurns) {
  const Trajectory traj = test::make_drive(60.0);  // turns within the first minute
  ImuErrorModel m = ImuErrorModel::automotive();
  m.seed = 8;
  const SimulatedImu sim = simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
  const auto fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 1.0, 1.0, 2.0);
  EXPECT_EQ(init_error(sim.samples, fixes), "no error");  // correctly mounted: accepted
  const std::string e =
      init_error(remounted(sim.samples, Eigen::Vector3d(-1, -1, 1).asDiagonal()), fixes);
  EXPECT_NE(e.find("turned 180 deg about z"), std::string::npos) << e;
  EXPECT_NE(e.find("imu.mounting_rpy_deg: [0, 0, 180] fits"), std::string::npos) << e;
}

}  // namespace
}  // namespace plnav::fgo
