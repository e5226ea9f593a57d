// Misalignment of the simulated IMU (imu_error_model.hpp): meas = (I + S + M) * true + b + n with
// M off-diagonal, drawn once per seed; checked in closed form on constant-force and
// constant-rate inputs, its spread over seeds, and its YAML keys.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/imu/imu_error_model.hpp"

namespace plnav {
namespace {

Trajectory standstill_then_spin() {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  // 2 s at rest, then a turn on the spot at a constant 30 deg/s (0.5 s ramps) for 6 s.
  return Trajectory(st, {ManoeuvreSegment::hold(2.0), ManoeuvreSegment::turn_in(180.0, 6.5, 0.5)});
}

// At rest the specific force is ~(0, 0, -g) in FRD: the x and y accelerometers of a misaligned
// triad read M_xz * f_z and M_yz * f_z (plus their tiny true components). In the spin the yaw
// rate dominates: the gyro x and y axes read M_xz * omega_z, M_yz * omega_z. Without noise or
// bias the samples are exactly (I + M) * true; with white noise, a 1 s mean recovers M to
// noise / sqrt(N) / |input| (bounds below).
TEST(ImuMisalignment, StreamShowsTheDrawnMatrix) {
  ImuErrorModel m;
  m.seed = 7;
  m.gyro_misalignment_rad = 3e-3;
  m.accel_misalignment_rad = 3e-3;
  const Trajectory tr = standstill_then_spin();
  const SimulatedImu s = simulate_imu(tr, m, 0.0, 8.0);
  for (const Eigen::Matrix3d* mis : {&s.gyro_misalignment, &s.accel_misalignment}) {
    EXPECT_EQ(mis->diagonal(), Eigen::Vector3d::Zero());
    EXPECT_GT(mis->cwiseAbs().maxCoeff(), 1e-4);  // drawn, not left at zero
  }
  EXPECT_NE(s.gyro_misalignment, s.accel_misalignment);
  for (size_t k = 0; k < s.samples.size(); k += 97) {
    const Eigen::Vector3d fa = s.accel_misalignment * s.truth[k].accel_m_s2 + s.truth[k].accel_m_s2;
    const Eigen::Vector3d fg = s.gyro_misalignment * s.truth[k].gyro_rad_s + s.truth[k].gyro_rad_s;
    EXPECT_LT((s.samples[k].accel_m_s2 - fa).norm(), 1e-13);  // a few ulp of 9.8 m/s^2
    EXPECT_LT((s.samples[k].gyro_rad_s - fg).norm(), 1e-15);  // a few ulp of 0.5 rad/s
  }

  // With the automotive white noise: means over 1 s (200 samples) at rest and in the spin.
  ImuErrorModel noisy = m;
  noisy.gyro_noise_rad_s_sqrt_hz = 8.7e-5;  // 0.3 deg/sqrt(h)
  noisy.accel_noise_m_s2_sqrt_hz = 1.7e-3;  // 0.1 m/s/sqrt(h)
  const SimulatedImu n = simulate_imu(tr, noisy, 0.0, 8.0);
  EXPECT_EQ(n.accel_misalignment, s.accel_misalignment);  // white noise has its own stream
  Eigen::Vector3d f_rest = Eigen::Vector3d::Zero(), w_spin = Eigen::Vector3d::Zero();
  int nr = 0, ns = 0;
  for (const ImuSample& x : n.samples) {
    if (x.t_s < 1.0) f_rest += x.accel_m_s2, ++nr;
    if (x.t_s >= 4.0 && x.t_s < 5.0) w_spin += x.gyro_rad_s, ++ns;
  }
  f_rest /= nr, w_spin /= ns;
  const double g = -f_rest.z(), wz = w_spin.z();
  ASSERT_NEAR(g, 9.81, 0.01);
  ASSERT_NEAR(wz, 30.0 * M_PI / 180.0, 1e-3);
  // Accel: per-sample sigma 1.7e-3 * sqrt(200) = 0.024 m/s^2, mean of 200: 1.7e-3 m/s^2, /g:
  // 1.7e-4 rad; the true f_x, f_y at rest are < 1e-3 m/s^2 (1e-4 rad). Bound 1e-3 (> 5 sigma).
  EXPECT_NEAR(f_rest.x() / -g, s.accel_misalignment(0, 2), 1e-3);
  EXPECT_NEAR(f_rest.y() / -g, s.accel_misalignment(1, 2), 1e-3);
  // Gyro: per-sample 1.2e-3 rad/s, mean 8.7e-5 rad/s, / 0.52 rad/s: 1.7e-4 rad; the Earth rate
  // components (< 7.3e-5 rad/s) add < 1.4e-4. Bound 1e-3.
  EXPECT_NEAR(w_spin.x() / wz, s.gyro_misalignment(0, 2), 1e-3);
  EXPECT_NEAR(w_spin.y() / wz, s.gyro_misalignment(1, 2), 1e-3);
}

// Spread over seeds: 200 seeds x 6 elements = 1200 draws, relative std error of the sample std
// 1/sqrt(2 * 1200) = 2 %, bound 8 % (4 sigma). Switching misalignment on leaves the other error
// sources of the same seed unchanged (own random stream).
TEST(ImuMisalignment, SpreadIsSigmaAndOtherStreamsUnchanged) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  const Trajectory tr(st, {ManoeuvreSegment::hold(1.0)});
  ImuErrorModel m;
  m.gyro_turn_on_bias_rad_s = 2e-4;
  m.accel_scale_factor_ppm = 1000.0;
  double s2g = 0, s2a = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    m.seed = seed;
    m.gyro_misalignment_rad = m.accel_misalignment_rad = 0.0;
    const SimulatedImu plain = simulate_imu(tr, m, 0.0, 0.1);
    m.gyro_misalignment_rad = 2e-3;
    m.accel_misalignment_rad = 5e-3;
    const SimulatedImu mis = simulate_imu(tr, m, 0.0, 0.1);
    EXPECT_EQ(plain.gyro_bias_rad_s.front(), mis.gyro_bias_rad_s.front());
    EXPECT_EQ(plain.accel_scale_factor, mis.accel_scale_factor);
    s2g += mis.gyro_misalignment.squaredNorm();
    s2a += mis.accel_misalignment.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2g / (6 * seeds)) / 2e-3, 1.0, 0.08);
  EXPECT_NEAR(std::sqrt(s2a / (6 * seeds)) / 5e-3, 1.0, 0.08);
}

std::string write_misalignment_yaml(const std::string& name, const std::string& text) {
  const auto p = test::temp_dir("imu_misalign_" + name) / "imu.yaml";
  std::ofstream(p) << text;
  return p.string();
}

TEST(ImuMisalignment, YamlKeysInMrad) {
  const ImuErrorModel m = load_imu_error_model(
      write_misalignment_yaml("ok", "gyro_misalignment_mrad: 2.5\naccel_misalignment_mrad: 1\n"));
  EXPECT_NEAR(m.gyro_misalignment_rad, 2.5e-3, 1e-18);
  EXPECT_NEAR(m.accel_misalignment_rad, 1e-3, 1e-18);
  for (const char* bad : {"rate_hz: 200\ngyro_misalignment_mrad: -1\n",
                          "rate_hz: 200\naccel_misalignment_mrad: 101\n"}) {
    const std::string f = write_misalignment_yaml("bad", bad);
    try {
      load_imu_error_model(f);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), f);
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_NE(std::string(e.what()).find("misalignment_mrad"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace plnav
