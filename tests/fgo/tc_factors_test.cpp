// Analytic Jacobians of the tightly coupled factors against ceres::GradientChecker, and their
// residuals against closed forms.
#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "plnav/fgo/tc_factors.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using test::expect_jacobians_ok;
using test::Rng;

// Pose blocks in local coordinates (an origin near the data): positions of tens of metres.
void local_pose(Rng& rng, double* pose) {
  Eigen::Map<Vector3d> p(pose);
  Eigen::Map<Quaterniond> q(pose + 3);
  p = rng.v(30.0);
  q = so3::exp_quat(rng.v(3.0));
}

SdPseudorangeData data(const Vector3d& tx, double scale) {
  SdPseudorangeData d;
  d.tx_local_m = tx;
  d.observed_m = 1234.5;
  d.constant_m = -987.0;
  d.range_scale = scale;
  d.sigma_m = 0.7;
  return d;
}

TEST(SdPseudorangeFactor, JacobiansMatchNumeric) {
  Rng rng;
  const Vector3d lever(0.3, -0.1, -1.2);
  for (int t = 0; t < 10; ++t) {
    double pose[7], clock[2] = {rng.u(-100, 100), rng.u(-1, 1)};
    local_pose(rng, pose);
    // A satellite 2e7 m away, then a pseudolite tens of metres away (curved range).
    const Vector3d tx = t % 2 ? rng.v(2e7) : rng.v(60.0);
    const SdPseudorangeFactor f(data(tx, t % 2 ? 1.0 : 1.0003), lever);
    expect_jacobians_ok(f, {pose, clock}, {true, false});
    double bias = rng.u(-5, 5);
    const SdPseudorangeBiasFactor fb(data(tx, 1.0003), lever);
    expect_jacobians_ok(fb, {pose, clock, &bias}, {true, false, false});
  }
}

TEST(SdPseudorangeFactor, ResidualIsTheModel) {
  double pose[7] = {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0};  // identity attitude
  double clock[2] = {5.0, 0.3};
  const Vector3d lever(0.0, 0.0, -1.0), tx(41.0, 2.0, -1.0);  // antenna at (1, 2, 2)
  const SdPseudorangeFactor f(data(tx, 1.0003), lever);
  double r = 0.0;
  const double* x[2] = {pose, clock};
  ASSERT_TRUE(f.Evaluate(x, &r, nullptr));
  const double rho = std::hypot(40.0, 3.0);  // 40.11 m
  EXPECT_NEAR(r, (1.0003 * rho - 987.0 + 5.0 - 1234.5) / 0.7, 1e-9);
}

TEST(SdRangeRateFactor, JacobiansMatchNumeric) {
  Rng rng;
  for (int t = 0; t < 10; ++t) {
    double pose[7], motion[9], clock[2] = {rng.u(-100, 100), rng.u(-1, 1)};
    local_pose(rng, pose);
    for (int i = 0; i < 9; ++i)
      motion[i] = rng.u(-10, 10);
    SdRangeRateData d;
    d.tx_local_m = t % 2 ? rng.v(2e7) : rng.v(60.0);
    d.tx_vel_m_s = t % 2 ? rng.v(3000.0) : Vector3d::Zero();
    d.omega_b_rad_s = rng.v(0.5);
    d.observed_m_s = 3.0;
    d.constant_m_s = 100.0;
    d.sigma_m_s = 0.05;
    const SdRangeRateFactor f(d, Vector3d(0.5, 0.2, -1.0));
    expect_jacobians_ok(f, {pose, motion, clock}, {true, false, false});
  }
}

TEST(ClockFactor, JacobiansAndWhitening) {
  Rng rng;
  double ci[2] = {10.0, 0.5}, cj[2] = {10.6, 0.45};
  const ClockFactor f(2.0, 0.1, 0.02);
  expect_jacobians_ok(f, {ci, cj}, {false, false});
  // Whitened residual: r^T r = e^T Q^-1 e with the closed-form Q of the two-state clock.
  double r[2];
  const double* x[2] = {ci, cj};
  ASSERT_TRUE(f.Evaluate(x, r, nullptr));
  const double dt = 2.0, qb = 0.01, qd = 4e-4;
  Eigen::Matrix2d Q;
  Q << qb * dt + qd * dt * dt * dt / 3, qd * dt * dt / 2, qd * dt * dt / 2, qd * dt;
  const Eigen::Vector2d e(10.6 - 10.0 - 0.5 * dt, 0.45 - 0.5);
  EXPECT_NEAR(r[0] * r[0] + r[1] * r[1], e.dot(Q.inverse() * e), 1e-9);
}

TEST(ScalarRandomWalkFactor, Residual) {
  double a = 1.0, b = 1.5;
  const ScalarRandomWalkFactor f(4.0, 0.25);  // sigma = 0.25 * 2 = 0.5
  expect_jacobians_ok(f, {&a, &b}, {false, false});
  double r = 0.0;
  const double* x[2] = {&a, &b};
  ASSERT_TRUE(f.Evaluate(x, &r, nullptr));
  EXPECT_NEAR(r, 1.0, 1e-12);
}

TEST(TcFactors, RefuseBadData) {
  SdPseudorangeData d = data(Vector3d(1e7, 0, 0), 1.0);
  d.sigma_m = 0.0;
  EXPECT_THROW(SdPseudorangeFactor(d, Vector3d::Zero()), std::invalid_argument);
  d.sigma_m = 1.0;
  d.observed_m = std::nan("");
  EXPECT_THROW(SdPseudorangeFactor(d, Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(ClockFactor(1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(ClockFactor(1.0, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(ScalarRandomWalkFactor(0.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace plnav::fgo
