// Preintegration options that must not change the answer (issue 10 item 4): dropping the stored
// samples (keep_samples = false) and skipping the covariance (with_covariance = false, for
// callers that only predict) give bit-identical increments and bias Jacobians.
#include <random>

#include <gtest/gtest.h>

#include "plnav/imu/preintegration.hpp"

namespace plnav {
namespace {

Preintegration integrate(bool keep_samples, bool with_covariance) {
  ImuNoise noise;
  noise.gyro_noise_rad_s_sqrt_hz = 1e-3;
  noise.accel_noise_m_s2_sqrt_hz = 1e-2;
  Preintegration p(noise, Eigen::Vector3d(1e-4, -2e-4, 3e-4), Eigen::Vector3d(0.01, 0.02, -0.03),
                   keep_samples, with_covariance);
  std::mt19937 gen(4);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int k = 0; k < 200; ++k)  // 1 s at 200 Hz, turning and accelerating
    p.integrate(0.005, Eigen::Vector3d(0.1 * nd(gen), 0.1 * nd(gen), 0.3 + 0.1 * nd(gen)),
                Eigen::Vector3d(1.0 + nd(gen), nd(gen), -9.8 + nd(gen)));
  return p;
}

void expect_same_increments(const Preintegration& a, const Preintegration& b) {
  EXPECT_EQ(a.dt_s(), b.dt_s());
  EXPECT_EQ(a.delta_R(), b.delta_R());
  EXPECT_EQ(a.delta_v_m_s(), b.delta_v_m_s());
  EXPECT_EQ(a.delta_p_m(), b.delta_p_m());
  EXPECT_EQ(a.t3_m_s(), b.t3_m_s());
  EXPECT_EQ(a.dR_dbg(), b.dR_dbg());
  EXPECT_EQ(a.dv_dbg(), b.dv_dbg());
  EXPECT_EQ(a.dv_dba(), b.dv_dba());
  EXPECT_EQ(a.dp_dbg(), b.dp_dbg());
  EXPECT_EQ(a.dp_dba(), b.dp_dba());
}

TEST(PreintegrationOptions, DroppingSamplesChangesNothingButRepropagate) {
  const Preintegration kept = integrate(true, true);
  Preintegration dropped = integrate(false, true);
  EXPECT_TRUE(kept.has_samples());
  EXPECT_FALSE(dropped.has_samples());
  expect_same_increments(kept, dropped);
  EXPECT_EQ(kept.covariance(), dropped.covariance());
  // Without samples repropagate is the documented no-op: the linearisation point stays.
  const Eigen::Vector3d bg_before = dropped.bg_lin_rad_s();
  dropped.repropagate(Eigen::Vector3d::Constant(1e-3), Eigen::Vector3d::Constant(0.1));
  EXPECT_EQ(dropped.bg_lin_rad_s(), bg_before);
  expect_same_increments(kept, dropped);
}

TEST(PreintegrationOptions, WithoutCovarianceSameIncrementsZeroCovariance) {
  const Preintegration full = integrate(false, true);
  const Preintegration lean = integrate(false, false);
  expect_same_increments(full, lean);
  EXPECT_GT(full.covariance().norm(), 0.0);
  EXPECT_EQ(lean.covariance().norm(), 0.0);
}

}  // namespace
}  // namespace plnav
