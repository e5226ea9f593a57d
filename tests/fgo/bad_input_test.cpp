// Bad input to the smoothers and the run file: a clear InputError or a counted skip, never an
// abort.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/fgo/init.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

struct Case {
  Trajectory traj = test::make_drive(60.0);
  std::vector<ImuSample> imu =
      exact_imu_samples(traj, traj.start_time_s(), traj.start_time_s() + 20.0, 100.0);
  std::vector<PositionFix> fixes =
      test::make_fixes(traj, traj.start_time_s(), traj.start_time_s() + 20.0, 1.0, 0.0);
  NavState init = test::truth_state(traj, traj.start_time_s());
  FgoOptions opt = test::automotive_options();
};

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(FuseBadInput, NonMonotonicImuTime) {
  Case c;
  std::swap(c.imu[100], c.imu[101]);
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "not strictly increasing");
}

TEST(FuseBadInput, NanInImuAndPositions) {
  Case c;
  c.imu[50].accel_m_s2.x() = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "not finite");
  Case d;
  d.fixes[3].p_ant_ecef_m.y() = std::numeric_limits<double>::infinity();
  expect_input_error([&] { run_fixed_lag(d.imu, d.fixes, d.init, d.opt); }, "not finite");
}

TEST(FuseBadInput, ZeroOrNegativeSigmas) {
  Case c;
  c.opt.noise.gyro_noise_rad_s_sqrt_hz = 0.0;  // OB_GINS' known failure: a singular information
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "gyro noise density");
  Case d;
  d.opt.prior.yaw_rad = -1.0;
  expect_input_error([&] { run_batch(d.imu, d.fixes, d.init, d.opt); }, "prior yaw");
  Case e;
  e.fixes[2].cov_ecef_m2.setZero();
  expect_input_error([&] { run_batch(e.imu, e.fixes, e.init, e.opt); }, "not positive definite");
}

// Issue 9 item 1: nothing non-finite or implausible reaches Ceres (before: a Ceres CHECK abort
// or a silently wrong answer).
TEST(FuseBadInput, HugeGyroSampleNamesItsTime) {
  Case c;
  c.imu[300].gyro_rad_s.z() = 1e200;  // the propagated pose became NaN before AddParameterBlock
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "IMU sample 300 at t = ");
  expect_input_error([&] { run_fixed_lag(c.imu, c.fixes, c.init, c.opt); }, "angular rate");
  Case d;
  d.imu[300].accel_m_s2.x() = 1e10;  // heights of 13,000 km before
  expect_input_error([&] { run_batch(d.imu, d.fixes, d.init, d.opt); }, "specific force");
}

TEST(FuseBadInput, ImplausibleOptionsAndInitialState) {
  Case c;
  c.opt.lever_arm_frd_m.x() = 1e10;
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "lever arm component");
  Case d;
  d.opt.noise.accel_bias_rw_m_s3_sqrt_hz = 1e300;  // accepted by the fixed lag before
  expect_input_error([&] { run_fixed_lag(d.imu, d.fixes, d.init, d.opt); },
                     "accel bias random walk");
  Case e;
  e.init.v_ecef_m_s.x() = 1e9;
  expect_input_error([&] { run_batch(e.imu, e.fixes, e.init, e.opt); }, "speed");
  expect_input_error([&] { run_fixed_lag(e.imu, e.fixes, e.init, e.opt); }, "speed");
  Case f;
  f.init.p_ecef_m *= 1.0 + 1e9 / 6.4e6;  // ~1e9 m high
  expect_input_error([&] { run_batch(f.imu, f.fixes, f.init, f.opt); }, "height");
  Case g;  // 5 km from the first fix: inside the height limits but not where the data is
  g.init.p_ecef_m += Eigen::Vector3d(3000.0, -4000.0, 0.0);
  expect_input_error([&] { run_batch(g.imu, g.fixes, g.init, g.opt); }, "kMaxInitOffset_m");
  Case h;
  h.opt.max_node_interval_s = 1e-9;  // GBs of nodes before
  expect_input_error([&] { run_batch(h.imu, h.fixes, h.init, h.opt); }, "max node interval");
  Case k;
  k.init.q_eb.coeffs() << 0.0, 0.0, 0.0, 0.0;
  expect_input_error([&] { run_batch(k.imu, k.fixes, k.init, k.opt); }, "unit quaternion");
}

TEST(FuseBadInput, ImuGapsBridgedOrRejected) {
  Case c;
  c.imu.erase(c.imu.begin() + 500, c.imu.begin() + 530);  // 0.3 s gap: bridged, reported
  const SmootherResult r = run_batch(c.imu, c.fixes, c.init, c.opt);
  EXPECT_EQ(r.report.imu_gaps_bridged, 1);
  EXPECT_NEAR(r.report.longest_imu_gap_s, 0.31, 1e-6);
  ASSERT_FALSE(r.report.warnings.empty());
  c.opt.max_imu_gap_error_s = 0.2;  // the same gap is now an error
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "IMU gap");
}

TEST(FuseBadInput, PositionsOutsideImuSpanAreCountedSkips) {
  Case c;
  PositionFix early = c.fixes.front(), late = c.fixes.back();
  early.t_s -= 5.0;
  late.t_s += 5.0;
  c.fixes.insert(c.fixes.begin(), early);
  c.fixes.push_back(late);
  const SmootherResult r = run_batch(c.imu, c.fixes, c.init, c.opt);
  EXPECT_EQ(r.report.positions_outside_imu, 2);
  EXPECT_EQ(r.report.positions_used, 21);
  EXPECT_EQ(r.states.size(), 21u);
}

TEST(FuseBadInput, FewerThanTwoPositionEpochs) {
  Case c;
  c.fixes.resize(1);
  expect_input_error([&] { run_batch(c.imu, c.fixes, c.init, c.opt); }, "fewer than two");
  expect_input_error([&] { run_fixed_lag(c.imu, c.fixes, c.init, c.opt); }, "fewer than two");
}

TEST(FuseBadInput, FixesThatNeverMoveAreAStaticStartNotAnError) {
  // Issue 19 item 13: a receiver that never moves levels, holds zero velocity and leaves the
  // heading loose with a warning (it was "cannot initialise the heading", an InputError).
  Case c;
  for (PositionFix& f : c.fixes)
    f.p_ant_ecef_m = c.fixes.front().p_ant_ecef_m;
  const AutoInit ai = auto_initialise(c.imu, c.fixes, test::kLever, {});
  EXPECT_FALSE(ai.heading_observed);
  ASSERT_FALSE(ai.warnings.empty());
  EXPECT_NE(ai.warnings.front().find("init.min_displacement_m = 5 m"), std::string::npos)
      << ai.warnings.front();
}

std::string write_yaml(const std::string& name, const std::string& text) {
  const auto dir = plnav::test::temp_dir("fgo_config_" + name);
  const std::string path = (dir / "run.yaml").string();
  std::ofstream(path) << text;
  return path;
}

TEST(FuseConfig, UnknownKeyNamesFileAndLine) {
  const std::string p =
      write_yaml("unknown", "imu:\n  file: a.csv\nsolver:\n  mode: batch\n  windw_nodes: 5\n");
  expect_input_error([&] { load_fuse_config(p); }, "run.yaml:5: unknown key 'windw_nodes'");
}

TEST(FuseConfig, ZeroSigmaRejected) {
  const std::string p = write_yaml("zero", "noise:\n  gyro_arw_deg_sqrt_h: 0\n");
  expect_input_error([&] { load_fuse_config(p); }, "run.yaml:2: noise.gyro_arw_deg_sqrt_h");
}

TEST(FuseConfig, UnitsConvertedOnceAtLoad) {
  const std::string p = write_yaml(
      "units",
      "noise:\n  gyro_arw_deg_sqrt_h: 0.6\n  accel_vrw_m_s_sqrt_h: 0.12\nprior:\n  yaw_deg: 45\n"
      "lever_arm_frd_m: [0.1, 0.2, -0.3]\nsolver:\n  mode: fixed-lag\n  earth_rotation: false\n");
  const FuseConfig c = load_fuse_config(p);
  EXPECT_NEAR(c.fgo.noise.gyro_noise_rad_s_sqrt_hz, 0.6 * kDegToRad / 60.0, 1e-15);
  EXPECT_NEAR(c.fgo.noise.accel_noise_m_s2_sqrt_hz, 0.002, 1e-15);
  EXPECT_NEAR(c.fgo.prior.yaw_rad, kPi / 4.0, 1e-15);
  EXPECT_EQ(c.mode, "fixed-lag");
  EXPECT_FALSE(c.fgo.earth_rotation);
  EXPECT_DOUBLE_EQ(c.fgo.lever_arm_frd_m.z(), -0.3);
}

TEST(FuseConfig, InitConfigWithoutLlhStartsAtTheFirstFix) {
  // Issue 19 item 8: a local-frame user has no LLH start; attitude from the run file.
  const FuseConfig c = load_fuse_config(
      write_yaml("config_no_llh", "init:\n  mode: config\n  rpy_deg: [0, 0, 45]\n"));
  EXPECT_EQ(c.init_mode, InitMode::kConfig);
  EXPECT_FALSE(c.init_llh_given);
  EXPECT_DOUBLE_EQ(c.init_rpy_deg.z(), 45.0);
  const FuseConfig d = load_fuse_config(
      write_yaml("config_llh", "init:\n  mode: config\n  llh_deg_m: [48, 11, 500]\n"));
  EXPECT_TRUE(d.init_llh_given);
}

TEST(FuseConfig, InitHeadingDeg) {
  const FuseConfig c = load_fuse_config(write_yaml("heading", "init:\n  heading_deg: -30\n"));
  EXPECT_DOUBLE_EQ(c.auto_init.heading_deg, -30.0);
  EXPECT_TRUE(std::isnan(
      load_fuse_config(write_yaml("no_heading", "init:\n  mode: auto\n")).auto_init.heading_deg));
  expect_input_error(
      [&] { load_fuse_config(write_yaml("bad_heading", "init:\n  heading_deg: 400\n")); },
      "run.yaml:2: init.heading_deg");
}

}  // namespace
}  // namespace plnav::fgo
