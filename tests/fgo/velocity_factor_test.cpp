// The loosely coupled velocity factor (factors.hpp VelocityFactor, PositionFix::has_velocity):
// analytic Jacobians against ceres::GradientChecker, its residual against the closed form, and
// the batch (banded LM and ceres::Solve) on a simulated MEMS drive with and without Doppler-like
// antenna velocities, against the drive's exact trajectory.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "plnav/core/error.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using test::kLever;

TEST(VelocityFactor, JacobiansMatchNumeric) {
  test::Rng rng;
  double pose[7], motion[9];
  test::random_pose(rng, pose);
  for (double& m : motion)
    m = rng.u(-5.0, 5.0);
  Matrix3d A = Matrix3d::Random();
  VelocityFactor f(rng.v(4.0), 0.01 * (A * A.transpose() + Matrix3d::Identity()),
                   Vector3d(0.3, -0.2, -1.1), Vector3d(0.2, -0.4, 0.9));
  test::expect_jacobians_ok(f, {pose, motion}, {true, false});
}

TEST(VelocityFactor, ResidualIsLeverArmVelocityMinusMeasurement) {
  // Identity attitude, cov 0.04 I (sigma 0.2 m/s): r = (v + omega x l - meas) / 0.2.
  double pose[7] = {1, 2, 3, 0, 0, 0, 1}, motion[9] = {1.0, -2.0, 0.5, 0, 0, 0, 0, 0, 0};
  const Vector3d l(0.0, 0.0, -1.0), w(0.0, 0.0, 0.5);  // yaw rate 0.5 rad/s, antenna 1 m up
  VelocityFactor f(Vector3d(1.0, -2.0, 0.0), 0.04 * Matrix3d::Identity(), l, w);
  double r[3];
  const double* x[2] = {pose, motion};
  ASSERT_TRUE(f.Evaluate(x, r, nullptr));
  // omega x l = (0, 0, 0.5) x (0, 0, -1) = 0: a yaw rate moves an antenna on the axis not at all.
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 0.5 / 0.2, 1e-12);
  // A roll rate 0.5 rad/s with the antenna 1 m up: (0.5, 0, 0) x (0, 0, -1) = (0, 0.5, 0).
  VelocityFactor g(Vector3d(1.0, -2.0, 0.5), 0.04 * Matrix3d::Identity(), l,
                   Vector3d(0.5, 0.0, 0.0));
  ASSERT_TRUE(g.Evaluate(x, r, nullptr));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.5 / 0.2, 1e-12);
  EXPECT_NEAR(r[2], 0.0, 1e-12);
  EXPECT_THROW(VelocityFactor(Vector3d::Zero(), Matrix3d::Zero(), l, w), std::invalid_argument);
}

/// The MEMS drive of noisy_test.cpp (2 m white fixes at 1 Hz, 100 s); with sigma_v > 0 every
/// fix also carries the true antenna velocity plus white noise sigma_v per axis.
struct VelocityCase {
  Trajectory traj = test::make_drive(100.0);
  SimulatedImu sim;
  std::vector<PositionFix> fixes;
  NavState init;
  FgoOptions opt = test::automotive_options();
  explicit VelocityCase(double sigma_v) {
    ImuErrorModel m = ImuErrorModel::automotive();
    m.seed = 3;
    sim = simulate_imu(traj, m, traj.start_time_s(), traj.end_time_s());
    fixes = test::make_fixes(traj, traj.start_time_s(), traj.start_time_s() + 100.0, 1.0, 2.0);
    init = test::truth_state(traj, traj.start_time_s());
    if (sigma_v <= 0.0) return;
    std::mt19937 gen(11);
    std::normal_distribution<double> nd(0.0, sigma_v);
    for (PositionFix& f : fixes) {
      f.has_velocity = true;
      f.v_ant_ecef_m_s = true_antenna_velocity(f.t_s) + Vector3d(nd(gen), nd(gen), nd(gen));
      f.cov_v_ecef_m2_s2 = sigma_v * sigma_v * Matrix3d::Identity();
    }
  }
  const std::vector<ImuSample>& imu() const { return sim.samples; }
  Vector3d true_antenna_velocity(double t) const {
    const TrajectoryState s = traj.state(t);
    return s.v_ecef_m_s + s.R_eb * s.omega_eb_b_rad_s.cross(kLever);
  }
  /// Mean norm of the IMU-centre velocity error (m/s).
  double mean_velocity_error(const std::vector<NavState>& states) const {
    double sum = 0.0;
    for (const NavState& s : states)
      sum += (s.v_ecef_m_s - traj.state(s.t_s).v_ecef_m_s).norm();
    return sum / static_cast<double>(states.size());
  }
};

TEST(VelocityFactor, BatchUsesDopplerVelocities) {
  const VelocityCase plain(0.0), with_v(0.05);
  const SmootherResult a = run_batch(plain.imu(), plain.fixes, plain.init, plain.opt);
  const SmootherResult b = run_batch(with_v.imu(), with_v.fixes, with_v.init, with_v.opt);
  EXPECT_EQ(a.report.velocities_used, 0);
  EXPECT_EQ(b.report.velocities_used, static_cast<long>(with_v.fixes.size()));
  const double ev_a = plain.mean_velocity_error(a.states),
               ev_b = with_v.mean_velocity_error(b.states);
  const double ep_a = test::mean_antenna_error_m(plain.traj, a.states);
  const double ep_b = test::mean_antenna_error_m(with_v.traj, b.states);
  std::printf("velocity factors: mean velocity error %.4f -> %.4f m/s, position %.3f -> %.3f m\n",
              ev_a, ev_b, ep_a, ep_b);
  // 5 cm/s velocities at every node against 2 m fixes and a MEMS IMU: the velocity error must
  // fall to the order of the measurement noise's (0.05 sqrt(3) = 0.087 m/s per node, less after
  // smoothing), and the position must not get worse.
  EXPECT_LT(ev_b, 0.08);
  EXPECT_LT(ev_b, 0.5 * ev_a);
  EXPECT_LT(ep_b, ep_a);
  // The banded solver accepts the factor (one node's pose + motion) and agrees with Ceres.
  FgoOptions ceres_opt = with_v.opt;
  ceres_opt.batch_band_solver = false;
  const SmootherResult c = run_batch(with_v.imu(), with_v.fixes, with_v.init, ceres_opt);
  EXPECT_NEAR(b.report.final_cost, c.report.final_cost, 1e-6 * c.report.final_cost);
  EXPECT_LT(std::abs(test::mean_antenna_error_m(with_v.traj, c.states) - ep_b), 1e-4);
}

// One velocity 5 m/s off (100 sigma) at node 50: without a loss it drags that node's velocity
// (measured 0.23 m/s; the IMU and the neighbours hold it); FgoOptions::velocity_loss (Huber at
// 2 sqrt(3) sigma, plnav run's choice) bounds the pull to the clean nodes' level (0.025 m/s;
// the clean mean is 0.018 m/s, BatchUsesDopplerVelocities).
TEST(VelocityFactor, RobustLossBoundsAVelocityOutlier) {
  VelocityCase v(0.05);
  v.fixes[50].v_ant_ecef_m_s += Vector3d(5.0, 0.0, 0.0);
  const double t = v.fixes[50].t_s;
  auto error_at = [&](const SmootherResult& r) {
    for (const NavState& s : r.states)
      if (std::abs(s.t_s - t) < 1e-6) return (s.v_ecef_m_s - v.traj.state(t).v_ecef_m_s).norm();
    return std::nan("");
  };
  const double plain = error_at(run_batch(v.imu(), v.fixes, v.init, v.opt));
  v.opt.velocity_loss = RobustLoss::kHuber;
  v.opt.velocity_loss_scale = 2.0 * std::sqrt(3.0);
  const double robust = error_at(run_batch(v.imu(), v.fixes, v.init, v.opt));
  std::printf("velocity outlier 5 m/s: node error %.3f m/s without a loss, %.3f with Huber\n",
              plain, robust);
  EXPECT_GT(plain, 0.15);
  EXPECT_LT(robust, 0.05);
}

TEST(VelocityFactor, BadVelocityInputIsAnInputError) {
  VelocityCase v(0.05);
  v.fixes[3].cov_v_ecef_m2_s2 = -Matrix3d::Identity();
  EXPECT_THROW(run_batch(v.imu(), v.fixes, v.init, v.opt), InputError);
  v.fixes[3].cov_v_ecef_m2_s2 = Matrix3d::Identity();
  v.fixes[4].v_ant_ecef_m_s.x() = std::nan("");
  EXPECT_THROW(run_batch(v.imu(), v.fixes, v.init, v.opt), InputError);
}

}  // namespace
}  // namespace plnav::fgo
