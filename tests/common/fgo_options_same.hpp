#pragma once
/// @file fgo_options_same.hpp
/// Field-by-field equality of the smoother options a run file sets (noise, lever arm, prior,
/// solver), for the parse-back tests of the fuse run file and of the experiment's `fgo:`.

#include <gtest/gtest.h>

#include "plnav/fgo/smoother.hpp"

namespace plnav::test {

inline void expect_same_fgo_options(const fgo::FgoOptions& oa, const fgo::FgoOptions& ob) {
  EXPECT_EQ(oa.noise.gyro_noise_rad_s_sqrt_hz, ob.noise.gyro_noise_rad_s_sqrt_hz);
  EXPECT_EQ(oa.noise.accel_noise_m_s2_sqrt_hz, ob.noise.accel_noise_m_s2_sqrt_hz);
  EXPECT_EQ(oa.noise.gyro_bias_rw_rad_s2_sqrt_hz, ob.noise.gyro_bias_rw_rad_s2_sqrt_hz);
  EXPECT_EQ(oa.noise.accel_bias_rw_m_s3_sqrt_hz, ob.noise.accel_bias_rw_m_s3_sqrt_hz);
  EXPECT_EQ(oa.lever_arm_frd_m, ob.lever_arm_frd_m);
  EXPECT_EQ(oa.prior.position_m, ob.prior.position_m);
  EXPECT_EQ(oa.prior.velocity_m_s, ob.prior.velocity_m_s);
  EXPECT_EQ(oa.prior.roll_pitch_rad, ob.prior.roll_pitch_rad);
  EXPECT_EQ(oa.prior.yaw_rad, ob.prior.yaw_rad);
  EXPECT_EQ(oa.prior.gyro_bias_rad_s, ob.prior.gyro_bias_rad_s);
  EXPECT_EQ(oa.prior.accel_bias_m_s2, ob.prior.accel_bias_m_s2);
  EXPECT_EQ(oa.earth_rotation, ob.earth_rotation);
  EXPECT_EQ(oa.loss, ob.loss);
  EXPECT_EQ(oa.loss_scale, ob.loss_scale);
  EXPECT_EQ(oa.gate_sigma, ob.gate_sigma);
  EXPECT_EQ(oa.gate_accel_sigma_m_s2, ob.gate_accel_sigma_m_s2);
  EXPECT_EQ(oa.position_cov_scale, ob.position_cov_scale);
  EXPECT_EQ(oa.max_node_interval_s, ob.max_node_interval_s);
  EXPECT_EQ(oa.max_imu_gap_s, ob.max_imu_gap_s);
  EXPECT_EQ(oa.max_imu_gap_error_s, ob.max_imu_gap_error_s);
  EXPECT_EQ(oa.max_iterations, ob.max_iterations);
  EXPECT_EQ(oa.compute_covariance, ob.compute_covariance);
  EXPECT_EQ(oa.window_nodes, ob.window_nodes);
  EXPECT_EQ(oa.window_iterations, ob.window_iterations);
  EXPECT_EQ(oa.keep_imu_samples, ob.keep_imu_samples);
  EXPECT_EQ(oa.build_threads, ob.build_threads);
  EXPECT_EQ(oa.warm_start_chunk_s, ob.warm_start_chunk_s);
  EXPECT_EQ(oa.warm_start_max_iterations, ob.warm_start_max_iterations);
}

}  // namespace plnav::test
