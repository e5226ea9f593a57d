#pragma once
/// @file imu_error_model.hpp
/// MEMS IMU error model and a reproducible simulator of a measured IMU stream.
///
/// Measurement model, per axis of the FRD body frame (docs/imu.md):
///   gyro_meas  = (I + S_g + M_g) * omega_ib^b + b_g(t) + n_g,   n_g ~ N(0, q_g^2 * rate_hz)
///   accel_meas = (I + S_a + M_a) * f^b        + b_a(t) + n_a,   n_a ~ N(0, q_a^2 * rate_hz)
///   b(t) = b_fixed + b_turn_on + b_rw(t) + b_gm(t)
/// - b_turn_on ~ N(0, sigma^2) per axis, drawn once per seed;
/// - b_rw: random walk from 0 at the first sample, increments N(0, q_bw^2 * dt);
/// - b_gm: first-order Gauss-Markov with correlation time tau and steady-state std = the
///   bias-instability value (started in steady state), optional;
/// - S = diag(s): scale-factor error s ~ N(0, sigma_ppm^2) * 1e-6 per axis, drawn once per seed;
/// - M: small-angle misalignment / non-orthogonality of the sensor axes, zero diagonal, each of
///   the six off-diagonal elements ~ N(0, sigma_rad^2), drawn once per seed. M_ij (i != j) is
///   the fraction of the rate (force) along body axis j that axis i senses: an axis tilted by
///   a small angle towards another. M is not skew-symmetric (a pure rotation of the triad
///   would be M^T = -M; non-orthogonal axes are not), which is what real triads show;
/// - optional quantisation: the output rounded to a multiple of the LSB.
/// The bias b is what an estimator subtracts: true = (I + S + M)^-1 (meas - b) (without noise).
/// plnav's estimator models only the white noise and the bias (random walk + constant): S, M
/// and the Gauss-Markov part are errors it does not model (docs/imu.md).
///
/// Reproducibility: the same model and seed give bit-identical samples with any C++ standard
/// library. Random numbers come from std::mt19937_64 (fully specified by the standard), one
/// engine per error source seeded with splitmix64(seed + stream) so that switching one error
/// source on or off does not change the others. Normal deviates use Marsaglia's polar method on
/// 53-bit uniforms (std::normal_distribution is implementation-defined); it needs only sqrt
/// (exact in IEEE 754) and log (correctly rounded in glibc; other libms may differ in the last
/// bit).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/imu/imu_data.hpp"
#include "plnav/imu/trajectory.hpp"

namespace YAML {
class Node;
}

namespace plnav {

/// Error parameters of a MEMS IMU, SI units. Zero everywhere = a perfect IMU.
struct ImuErrorModel {
  double rate_hz = 200.0;  ///< Output rate (Hz).
  uint64_t seed = 1;       ///< Random seed (see the file comment).

  double gyro_noise_rad_s_sqrt_hz = 0.0;  ///< White rate noise density (ARW), rad/s/sqrt(Hz).
  double accel_noise_m_s2_sqrt_hz = 0.0;  ///< White accel noise density (VRW), m/s^2/sqrt(Hz).

  double gyro_turn_on_bias_rad_s = 0.0;  ///< 1-sigma per axis of the turn-on gyro bias (rad/s).
  double accel_turn_on_bias_m_s2 = 0.0;  ///< 1-sigma per axis of the turn-on accel bias (m/s^2).
  Eigen::Vector3d gyro_bias_fixed_rad_s = Eigen::Vector3d::Zero();  ///< Deterministic part.
  Eigen::Vector3d accel_bias_fixed_m_s2 = Eigen::Vector3d::Zero();  ///< Deterministic part.

  double gyro_bias_rw_rad_s2_sqrt_hz = 0.0;  ///< Gyro bias random walk density.
  double accel_bias_rw_m_s3_sqrt_hz = 0.0;   ///< Accel bias random walk density.

  double gyro_bias_instability_rad_s = 0.0;  ///< Gauss-Markov steady-state std (rad/s).
  double accel_bias_instability_m_s2 = 0.0;  ///< Gauss-Markov steady-state std (m/s^2).
  double bias_instability_tau_s = 100.0;     ///< Gauss-Markov correlation time (s), > 0.

  double gyro_scale_factor_ppm = 0.0;   ///< 1-sigma per axis of the gyro scale-factor error.
  double accel_scale_factor_ppm = 0.0;  ///< 1-sigma per axis of the accel scale-factor error.

  /// 1-sigma of each off-diagonal misalignment element (rad; YAML key in mrad).
  double gyro_misalignment_rad = 0.0;
  double accel_misalignment_rad = 0.0;

  double gyro_quantum_rad_s = 0.0;  ///< Output LSB (rad/s), 0 = no quantisation.
  double accel_quantum_m_s2 = 0.0;  ///< Output LSB (m/s^2), 0 = no quantisation.

  /// Industrial ADIS16465-1 class (Analog Devices data sheet, features list and table 1:
  /// ARW 0.15 deg/sqrt(h), in-run bias stability 2 deg/h, accel in-run bias stability 3.6 ug,
  /// VRW 0.012 m/s/sqrt(h)); the in-run stabilities become Gauss-Markov biases (tau 100 s).
  /// Turn-on biases (20 deg/h, 1 mg, 1 sigma) and the bias random walks (1 deg/h/sqrt(h),
  /// 0.01 mg/sqrt(h)) are plnav assumptions, not data-sheet values; see docs/imu.md.
  static ImuErrorModel adis16465();
  /// Automotive/consumer MEMS (BMI088 / MTi-1 class), the "noisy simulation" of issue 3:
  /// ARW 0.3 deg/sqrt(h), VRW 0.1 m/s/sqrt(h), turn-on biases 50 deg/h and 5 mg (1 sigma),
  /// bias random walk 10 deg/h/sqrt(h) and 0.1 mg/sqrt(h) (assumed).
  static ImuErrorModel automotive();

  /// The white-noise and bias-random-walk densities an estimator should use (the Gauss-Markov
  /// part has no exact random-walk equivalent; add it yourself if it matters).
  ImuNoise noise() const;
  /// Throws InputError (no location) when a value is negative, not finite or out of range.
  void validate() const;
};

/// Output of simulate_imu: measured samples and the truth behind them.
struct SimulatedImu {
  std::vector<ImuSample> samples;                ///< Measured (with errors).
  std::vector<ImuSample> truth;                  ///< Exact IMU at the same times.
  std::vector<Eigen::Vector3d> gyro_bias_rad_s;  ///< True total gyro bias at each sample.
  std::vector<Eigen::Vector3d> accel_bias_m_s2;  ///< True total accel bias at each sample.
  Eigen::Vector3d gyro_scale_factor = Eigen::Vector3d::Zero();   ///< True s_g (dimensionless).
  Eigen::Vector3d accel_scale_factor = Eigen::Vector3d::Zero();  ///< True s_a.
  Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero();   ///< True M_g (rad, 0 diagonal).
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();  ///< True M_a.
};

/// Simulates the IMU of a trajectory at model.rate_hz over [t_begin_s, t_end_s] (continuous GPS
/// seconds, within the trajectory span): sample times t_begin_s + k / rate_hz.
SimulatedImu simulate_imu(const Trajectory& traj, const ImuErrorModel& model, double t_begin_s,
                          double t_end_s);

/// Output of simulate_imu_increments.
struct SimulatedImuIncrements {
  std::vector<ImuIncrement> increments;          ///< Measured (with errors).
  std::vector<ImuIncrement> truth;               ///< Exact increments over the same intervals.
  std::vector<Eigen::Vector3d> gyro_bias_rad_s;  ///< True gyro bias (end of each interval).
  std::vector<Eigen::Vector3d> accel_bias_m_s2;  ///< True accel bias (end of each interval).
  Eigen::Vector3d gyro_scale_factor = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale_factor = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();
};

/// The same IMU delivering increments over (t_{k-1}, t_k] (t_k as in simulate_imu):
///   dtheta_meas = (I + S_g + M_g) dtheta + b_g(t_k) dt + N(0, q_g^2 dt), likewise dv.
/// The bias is held at its interval-end value over the interval (its change within 1/rate is
/// far below the noise). Quantisation is not applied to increments.
SimulatedImuIncrements simulate_imu_increments(const Trajectory& traj, const ImuErrorModel& model,
                                               double t_begin_s, double t_end_s);

/// Reproducible standard normal deviates from std::mt19937_64 (see the file comment).
class PortableNormal {
 public:
  explicit PortableNormal(uint64_t seed) : engine_(seed) {}
  /// Uniform in (-1, 1) from the top 53 bits of one engine output.
  double uniform_pm1();
  double operator()();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// splitmix64 of x: decorrelates nearby seeds (seed, seed + 1, ...).
uint64_t splitmix64(uint64_t x);

/// Reads an IMU error model from a YAML map (keys in data-sheet units, see docs/imu.md).
/// Unknown keys, bad values or conflicting keys throw InputError naming file and line.
ImuErrorModel imu_error_model_from_yaml(const YAML::Node& node, const std::string& file);
/// Loads a YAML file whose top level is such a map.
ImuErrorModel load_imu_error_model(const std::string& path);
/// The model as a YAML map of every key in its primary unit (no preset, no alternatives): it
/// parses back through imu_error_model_from_yaml to the same fields (the printed form).
std::string imu_error_model_yaml(const ImuErrorModel& m);
/// The markdown table (| key | unit | default | range | meaning |) of the keys, from the same
/// declarations the reader uses (docs/imu.md's generated table; defaults: preset `none`).
std::string imu_error_model_keys_markdown();

}  // namespace plnav
