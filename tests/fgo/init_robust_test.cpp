// Automatic initialisation on users' data (issue 19 items 6, 9, 13): the heading robust to
// position jumps, a fast start whose first fixes are down-weighted, a receiver that never moves,
// and a wrong yaw mounting on a slow indoor run with a high-rate local positioning system.
#include <gtest/gtest.h>

#include "plnav/core/error.hpp"
#include "plnav/fgo/init.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

/// Heading (yaw w.r.t. local NED) error of a state against the truth at its time (deg).
double yaw_error_deg(const Trajectory& traj, const NavState& s) {
  const NavState truth = test::truth_state(traj, s.t_s);
  return std::remainder(rpy_deg_from_q_eb(s.q_eb, truth.p_ecef_m).z() -
                            rpy_deg_from_q_eb(truth.q_eb, truth.p_ecef_m).z(),
                        360.0);
}

bool has(const std::vector<std::string>& lines, const std::string& needle) {
  for (const std::string& l : lines)
    if (l.find(needle) != std::string::npos) return true;
  return false;
}

/// Moves fix k by (east, north) metres (a position jump: blockage, multipath).
void jump(std::vector<PositionFix>& fixes, size_t k, double east_m, double north_m) {
  const Eigen::Matrix3d R = rot_enu_from_ecef(llh_from_ecef(fixes[k].p_ant_ecef_m));
  fixes[k].p_ant_ecef_m += R.transpose() * Eigen::Vector3d(east_m, north_m, 0.0);
}

Trajectory start_at(double speed_m_s, const std::vector<ManoeuvreSegment>& seg) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.heading_deg = 30.0;
  st.speed_m_s = speed_m_s;
  st.t0_s = 1.4e9;
  return Trajectory(st, seg);
}

SimulatedImu automotive_imu(const Trajectory& traj, unsigned seed) {
  ImuErrorModel m = ImuErrorModel::automotive();
  m.seed = seed;
  return simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
}

TEST(AutoInitRobust, MovingStartWithAJumpAtTheSecondFix) {
  // 2 m/s along 30 deg, 10 cm fixes at 1 Hz; the second fix 3 m off to the side. A line fit
  // through the jump turned the velocity by ~6 deg (measured 6.3 deg before the jump test).
  using M = ManoeuvreSegment;
  const Trajectory traj = start_at(2.0, {M::cruise(10.0), M::turn_in(90.0, 8.0), M::cruise(12.0)});
  const SimulatedImu sim = automotive_imu(traj, 3);
  auto fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 0.1, 4);
  jump(fixes, 1, 3.0 * std::cos(30.0 * kDegToRad), -3.0 * std::sin(30.0 * kDegToRad));
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, {});
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kMoving);
  const double dyaw = yaw_error_deg(traj, ai.state);
  std::printf("  heading error %.2f deg (sigma %.2f)\n", dyaw, ai.prior.yaw_rad * kRadToDeg);
  // The remaining 10 cm fixes over 6 s give the velocity to ~0.02 m/s, the heading to ~0.6 deg
  // (floor 2 deg): 1.5 deg is ~2.5 sigma of the honest fit, a quarter of the jump's bias.
  EXPECT_LT(std::abs(dyaw), 1.5);
  EXPECT_TRUE(has(ai.warnings, "left out")) << ai.description;
  // The position at t0 from the fit without the jump: within 10 cm fixes' reach.
  EXPECT_LT((ai.state.p_ecef_m - test::truth_state(traj, ai.state.t_s).p_ecef_m).norm(), 0.2);
}

/// Indoor-like start: 6 s at rest, then off at 1 m/s with turns; 20 Hz fixes with 3 cm noise
/// (a visible-light positioning system), init.min_displacement_m 0.5.
struct IndoorStart {
  Trajectory traj =
      start_at(0.0, {ManoeuvreSegment::hold(6.0), ManoeuvreSegment::speed_change(1.0, 2.0),
                     ManoeuvreSegment::cruise(3.0), ManoeuvreSegment::turn_in(90.0, 4.0),
                     ManoeuvreSegment::cruise(10.0)});
  SimulatedImu sim = automotive_imu(traj, 6);
  std::vector<PositionFix> fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 20.0, 0.03, 2);
  AutoInitOptions opt;
  IndoorStart() { opt.min_displacement_m = 0.5; }
};

TEST(AutoInitRobust, StandstillHeadingIgnoresJumpsTheImuDoesNotConfirm) {
  IndoorStart c;
  // A blockage at rest: three fixes 0.8 m off to the side (the first ones beyond 0.5 m, whose
  // direction was the heading before: ~90 deg off with a 3 deg sigma); and one 1 m off soon after
  // the start (t0 + 7.5 s, ~1 m along the track).
  const double h = 30.0 * kDegToRad;
  for (size_t k = 40; k < 43; ++k)
    jump(c.fixes, k, 0.8 * std::cos(h), -0.8 * std::sin(h));
  jump(c.fixes, 150, 1.0 * std::cos(h), -1.0 * std::sin(h));
  const AutoInit ai = auto_initialise(c.sim.samples, c.fixes, kLever, c.opt);
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kStandstill);
  EXPECT_TRUE(ai.heading_observed);
  const double dyaw = yaw_error_deg(c.traj, ai.state), sigma = ai.prior.yaw_rad * kRadToDeg;
  std::printf("  heading error %.2f deg (sigma %.2f)\n", dyaw, sigma);
  // 3 cm fixes at 0.5-3 m from the start: candidates good to ~1-3 deg; the dead reckoning over
  // < 6 s adds < 0.5 m * 2 mg-class drift. 5 deg bound, and the error within 3 sigma.
  EXPECT_LT(std::abs(dyaw), 5.0);
  EXPECT_LT(std::abs(dyaw), 3.0 * sigma);
  EXPECT_LT(sigma, 10.0);
  EXPECT_NE(ai.description.find("inconsistent with the IMU"), std::string::npos) << ai.description;
}

TEST(AutoInitRobust, HeadingCandidatesThatDisagreeAreWarned) {
  // Every fix after the start 1.5 m off in alternating directions: no consensus.
  IndoorStart c;
  const double h = 30.0 * kDegToRad;
  for (size_t k = 125; k < c.fixes.size(); ++k) {
    const double s = (k % 2 ? 1.0 : -1.0) * 0.6;
    jump(c.fixes, k, s * std::cos(h), -s * std::sin(h));
  }
  const AutoInit ai = auto_initialise(c.sim.samples, c.fixes, kLever, c.opt);
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_TRUE(has(ai.warnings, "heading candidates disagree")) << ai.description;
  // The sigma says so too: the spread of candidates 0.6 m across at 0.5-3 m is tens of deg.
  EXPECT_GT(ai.prior.yaw_rad * kRadToDeg, 10.0);
}

TEST(AutoInitRobust, FastStartWithDownweightedFirstFixesIsNotAStandstill) {
  // 5 m/s straight (the IMU is quiet: constant velocity); the first three fixes chi2-flagged
  // and down-weighted (stated 32 m, actual 3 m), the others 1 m. Their mean variance hid the
  // motion: 3 sigma of the speed was 12 m/s, "standstill" with zero velocity.
  const Trajectory traj = start_at(5.0, {ManoeuvreSegment::cruise(30.0)});
  const SimulatedImu sim = automotive_imu(traj, 9);
  auto fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 1.0, 3);
  for (size_t k = 0; k < 3; ++k) {
    jump(fixes, k, 3.0, -2.0);
    fixes[k].cov_ecef_m2 *= 1000.0;
  }
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, {});
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kMoving);
  const NavState truth = test::truth_state(traj, ai.state.t_s);
  // Four 1 m fixes over 3-6 s: velocity to ~0.45 m/s per axis; within 3 sigma of the 3D norm.
  EXPECT_LT((ai.state.v_ecef_m_s - truth.v_ecef_m_s).norm(),
            3.0 * std::sqrt(3.0) * ai.prior.velocity_m_s);
  EXPECT_LT(ai.prior.velocity_m_s, 1.0);
  EXPECT_LT(std::abs(yaw_error_deg(traj, ai.state)), 3.0 * ai.prior.yaw_rad * kRadToDeg);
}

TEST(AutoInitRobust, StaticReceiverLevelsAndLeavesTheHeadingLoose) {
  // A static survey with an IMU: 60 s at rest, 1 m fixes, one 8 m multipath excursion.
  const Trajectory traj = start_at(0.0, {ManoeuvreSegment::hold(60.0)});
  const SimulatedImu sim = automotive_imu(traj, 12);
  auto fixes = test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 1.0, 5);
  jump(fixes, 20, 8.0, 0.0);
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, {});
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kStatic);
  EXPECT_FALSE(ai.heading_observed);
  EXPECT_TRUE(has(ai.warnings, "heading not observable")) << ai.description;
  EXPECT_NEAR(ai.prior.yaw_rad, 60.0 * kDegToRad, 1e-12);  // loose: every heading within 3 sigma
  EXPECT_LT(ai.state.v_ecef_m_s.norm(), 1e-9);
  const NavState truth = test::truth_state(traj, ai.state.t_s);
  const Eigen::Vector3d e = rpy_deg_from_q_eb(ai.state.q_eb, truth.p_ecef_m) -
                            rpy_deg_from_q_eb(truth.q_eb, truth.p_ecef_m);
  // Leveling: the 5 mg turn-on accel bias tilts by up to ~0.3 deg.
  EXPECT_LT(std::abs(e.x()), 0.5);
  EXPECT_LT(std::abs(e.y()), 0.5);

  // The batch runs from it: position within its sigma, the heading unobservable warned.
  FgoOptions opt = test::automotive_options();
  opt.prior = ai.prior;
  opt.compute_covariance = true;
  const SmootherResult r = run_batch(sim.samples, fixes, ai.state, opt);
  ASSERT_EQ(r.p_ant_std_enu_m.size(), r.states.size());
  const NavState& last = r.states.back();
  const Eigen::Vector3d err = rot_enu_from_ecef(llh_from_ecef(last.p_ecef_m)) *
                              (antenna_position(last, kLever) -
                               antenna_position(test::truth_state(traj, last.t_s), kLever));
  std::printf("  static batch: last antenna error (%.3f, %.3f, %.3f) m, std (%.3f, %.3f, %.3f)\n",
              err.x(), err.y(), err.z(), r.p_ant_std_enu_m.back().x(), r.p_ant_std_enu_m.back().y(),
              r.p_ant_std_enu_m.back().z());
  // Each axis within 4 sigma (the 8 m excursion is one fix of 60, pulling the mean by 0.13 m).
  for (int ax = 0; ax < 3; ++ax)
    EXPECT_LT(std::abs(err[ax]), 4.0 * r.p_ant_std_enu_m.back()[ax] + 0.15) << ax;
  bool warned = false;
  for (const std::string& w : r.report.warnings) {
    warned |= w.find("heading not observable") != std::string::npos;
    EXPECT_EQ(w.find("iteration cap"), std::string::npos) << w;  // the loose yaw converges
  }
  EXPECT_TRUE(warned);
}

TEST(AutoInitRobust, IdlingStaticReceiverIsUncertainWithTheHeadingLoose) {
  // A vehicle waiting at a gate with the engine running: 0.5 m/s^2 of 30 Hz vibration (the IMU
  // is not quiet), fixes that never move. It was "cannot initialise the heading" (InputError).
  const Trajectory traj = start_at(0.0, {ManoeuvreSegment::hold(30.0)});
  SimulatedImu sim = automotive_imu(traj, 14);
  for (ImuSample& s : sim.samples)
    s.accel_m_s2.z() += 0.5 * std::sin(2.0 * kPi * 30.0 * (s.t_s - traj.start_time_s()));
  const auto fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 1.0, 7);
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, {});
  std::printf("auto init: %s\n", ai.description.c_str());
  EXPECT_EQ(ai.path, InitPath::kUncertain);
  EXPECT_FALSE(ai.heading_observed);
  EXPECT_TRUE(has(ai.warnings, "heading not observable")) << ai.description;
}

TEST(AutoInitRobust, StaticReceiverTakesInitHeadingDeg) {
  const Trajectory traj = start_at(0.0, {ManoeuvreSegment::hold(20.0)});
  const SimulatedImu sim = automotive_imu(traj, 13);
  const auto fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 1.0, 1.0, 6);
  AutoInitOptions o;
  o.heading_deg = 30.0;  // the truth's
  PriorSigmas defaults;
  const AutoInit ai = auto_initialise(sim.samples, fixes, kLever, o, defaults);
  EXPECT_EQ(ai.path, InitPath::kStatic);
  EXPECT_NEAR(ai.prior.yaw_rad, defaults.yaw_rad, 1e-12);
  // Leveling with the given heading: within the leveling's ~0.3 deg of the truth.
  EXPECT_LT(std::abs(yaw_error_deg(traj, ai.state)), 0.5);
  EXPECT_NE(ai.description.find("init.heading_deg = 30 deg"), std::string::npos) << ai.description;
}

/// Slow indoor run after a 60 s static alignment (as indoor and survey data sets start): 0.5-1
/// m/s, turns of 90 deg in 4 s and speed changes, 20 Hz fixes with 3 cm noise. The former test
/// looked at the first minute only, all of it at rest: the wrong mounting went unnamed, and
/// showed as the batch's iteration cap.
Trajectory indoor_loop() {
  using M = ManoeuvreSegment;
  std::vector<M> seg = {M::hold(60.0), M::speed_change(0.5, 2.0), M::cruise(2.0)};
  for (int k = 0; k < 6; ++k) {
    seg.push_back(M::turn_in(90.0, 4.0));
    seg.push_back(M::speed_change(1.0, 2.0));
    seg.push_back(M::cruise(2.0));
    seg.push_back(M::speed_change(0.5, 2.0));
    seg.push_back(M::turn_in(-90.0, 4.0));
  }
  seg.push_back(M::cruise(5.0));
  return start_at(0.0, seg);
}

std::string mounting_error(const std::vector<ImuSample>& imu,
                           const std::vector<PositionFix>& fixes) {
  try {
    auto_initialise(imu, fixes, kLever, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AutoInitRobust, YawMountingIsNamedOnASlowIndoorRun) {
  const Trajectory traj = indoor_loop();
  const SimulatedImu sim = automotive_imu(traj, 21);
  const auto fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.end_time_s() - 0.5, 20.0, 0.03, 8);
  EXPECT_EQ(mounting_error(sim.samples, fixes), "no error");  // correctly mounted: accepted
  // The sensor turned +90 deg about z: what it reports is Rz(90) times the body vector.
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<ImuSample> turned = sim.samples;
  for (ImuSample& s : turned) {
    s.gyro_rad_s = Rz * s.gyro_rad_s;
    s.accel_m_s2 = Rz * s.accel_m_s2;
  }
  const std::string e = mounting_error(turned, fixes);
  std::printf("%s\n", e.c_str());
  EXPECT_NE(e.find("turned -90 deg about z"), std::string::npos) << e;
  EXPECT_NE(e.find("imu.mounting_rpy_deg: [0, 0, -90] fits"), std::string::npos) << e;
}

}  // namespace
}  // namespace plnav::fgo
