// Lower plausibility limits, the rest of issue 20's deliverable ("every noise density / sigma /
// window key gets a lower limit"): the IMU error model's densities, bias sigmas, resolutions
// and correlation time; the experiment's own ls.* sigmas; the scenario's receiver-class keys.
// 1e-300 is refused at its file:line naming the key; 0 (= off) and plausible small values load.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "exp/exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// f must throw an InputError at file:line whose message names key.
template <class F>
void expect_refused_at(F f, const std::string& file, long line, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "accepted; expected an error at " << file << ":" << line << " naming " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << key << " in: " << e.what();
  }
}

ImuErrorModel imu_model(const std::string& text) {
  return imu_error_model_from_yaml(YAML::Load(text), "imu.yaml");
}

const std::vector<std::string> kImuKeys = {"gyro_arw_deg_sqrt_h",
                                           "gyro_noise_deg_s_sqrt_hz",
                                           "accel_vrw_m_s_sqrt_h",
                                           "accel_noise_ug_sqrt_hz",
                                           "gyro_bias_deg_h",
                                           "accel_bias_mg",
                                           "gyro_bias_rw_deg_h_sqrt_h",
                                           "gyro_bias_rw_rad_s2_sqrt_hz",
                                           "accel_bias_rw_mg_sqrt_h",
                                           "accel_bias_rw_m_s3_sqrt_hz",
                                           "gyro_bias_instability_deg_h",
                                           "accel_bias_instability_ug",
                                           "bias_instability_tau_s",
                                           "gyro_scale_factor_ppm",
                                           "accel_scale_factor_ppm",
                                           "gyro_misalignment_mrad",
                                           "accel_misalignment_mrad",
                                           "gyro_lsb_deg_s",
                                           "accel_lsb_mg",
                                           "rate_hz"};

TEST(LowerLimits, ImuErrorModelKeysRefuse1e300AtTheirLine) {
  for (const std::string& key : kImuKeys)
    expect_refused_at([&] { (void)imu_model("preset: automotive\n" + key + ": 1e-300\n"); },
                      "imu.yaml", 2, key);
  // 0 still means "none" for every sigma and density (not for the correlation time and rate,
  // which validate() needs > 0), and plausible small values load.
  for (const std::string& key : kImuKeys) {
    if (key == "bias_instability_tau_s" || key == "rate_hz") continue;
    EXPECT_NO_THROW((void)imu_model(key + ": 0\n")) << key;
  }
  // A navigation-grade gyro's 0.003 deg/sqrt(h) and 0.01 deg/h, a 16-bit LSB of 0.0076 deg/s.
  const ImuErrorModel m = imu_model(
      "gyro_arw_deg_sqrt_h: 0.003\ngyro_bias_instability_deg_h: 0.01\ngyro_lsb_deg_s: 0.0076\n");
  EXPECT_GT(m.gyro_noise_rad_s_sqrt_hz, 0.0);
  EXPECT_GT(m.gyro_quantum_rad_s, 0.0);
  // A fixed bias is a value, not a sigma: tiny components are fine.
  EXPECT_NO_THROW((void)imu_model("gyro_bias_fixed_deg_h: [1e-300, 0, -1e-300]\n"));
}

// The limit sits where the unit conversion puts it: 1e-6 deg/h (4.8e-12 rad/s) loads, 1e-7
// deg/h (4.8e-13 rad/s, below limits::kMinGyroSigma_rad_s = 1e-12 rad/s) does not.
TEST(LowerLimits, ImuLimitIsAppliedInSiUnits) {
  EXPECT_NO_THROW((void)imu_model("gyro_bias_deg_h: 1e-6\n"));
  expect_refused_at([] { (void)imu_model("\ngyro_bias_deg_h: 1e-7\n"); }, "imu.yaml", 2,
                    "gyro_bias_deg_h");
}

TEST(LowerLimits, ExperimentLsSigmasRefuse1e300AtTheirLine) {
  const fs::path dir = test::simulated_default();
  const std::string base = test::emitted();
  ASSERT_NE(base.find("\nls:\n"), std::string::npos) << base;
  for (const std::string key : {"sat_sigma_a_m", "sat_sigma_b_m", "pl_sigma_m"}) {
    const std::string text = test::replace_once(base, "\nls:\n", "\nls:\n  " + key + ": 1e-300\n");
    // Paths in the experiment are relative to its folder: keep it next to the data.
    const fs::path file = dir / ("lower_limits_" + key + ".yaml");
    test::write_file(file, text);
    expect_refused_at([&] { (void)exp::load_experiment_unchecked_files(file.string()); },
                      file.string(), test::line_of(text, key + ": 1e-300"), "ls." + key);
    fs::remove(file);
  }
  // 0 for one of the pair still switches that term off.
  const std::string zero = test::replace_once(base, "\nls:\n", "\nls:\n  sat_sigma_b_m: 0\n");
  const fs::path file = dir / "lower_limits_zero.yaml";
  test::write_file(file, zero);
  EXPECT_EQ(exp::load_experiment_unchecked_files(file.string()).ls.ls.sat_sigma_b_m, 0.0);
  fs::remove(file);
}

/// The default scenario (absolute nav path) with `lines` inserted after the rover's
/// receiver_class line, or after `imu:`'s preset line.
std::string scenario_with(const std::string& after, const std::string& lines) {
  std::string s = test::read_file(test::default_scenario());
  s = test::replace_once(
      s, "nav_file: brdc0010.22n",
      "nav_file: " + (test::default_scenario().parent_path() / "brdc0010.22n").string());
  return test::replace_once(s, after, after + lines);
}

TEST(LowerLimits, ScenarioReceiverKeysRefuse1e300AtTheirLine) {
  const std::string rover = "    receiver_class: ublox\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"doppler.loop_bandwidth_hz", "    doppler: {loop_bandwidth_hz: 1e-300}\n"},
      {"doppler.multipath.static_sigma_m_s",
       "    doppler:\n      multipath: {static_sigma_m_s: 1e-300}\n"},
      {"doppler.multipath.decorrelation_m",
       "    doppler:\n      multipath: {decorrelation_m: 1e-300}\n"},
      {"clock.h0_s", "    clock: {h0_s: 1e-300}\n"},
      {"clock.hm2_per_s", "    clock: {hm2_per_s: 1e-300}\n"},
      {"clock.initial_bias_max_m", "    clock: {initial_bias_max_m: 1e-300}\n"},
      {"clock.initial_drift_sigma_m_s", "    clock: {initial_drift_sigma_m_s: 1e-300}\n"},
      {"nlos.excess_mean_m", "    nlos: {probability: 0.1, excess_mean_m: 1e-300}\n"},
  };
  const fs::path dir = test::temp_dir("lower_limits_scenario");
  int k = 0;
  for (const auto& [key, lines] : cases) {
    const std::string text = scenario_with(rover, lines);
    const fs::path file = dir / ("s" + std::to_string(k++) + ".yaml");
    test::write_file(file, text);
    expect_refused_at([&] { (void)sim::load_scenario(file.string()); }, file.string(),
                      test::line_of(text, "1e-300"), "errors.rover." + key);
  }
  // The scenario's IMU section goes through the IMU error model's keys, at the scenario's line.
  const std::string imu = scenario_with("  preset: automotive\n", "  gyro_lsb_deg_s: 1e-300\n");
  const fs::path file = dir / "imu.yaml";
  test::write_file(file, imu);
  expect_refused_at([&] { (void)sim::load_scenario(file.string()); }, file.string(),
                    test::line_of(imu, "gyro_lsb_deg_s: 1e-300"), "gyro_lsb_deg_s");
  // 0 = off still loads for the clock noise terms and the static Doppler multipath.
  const std::string zero = scenario_with(rover,
                                         "    clock: {h0_s: 0, initial_drift_sigma_m_s: 0}\n"
                                         "    doppler:\n      multipath: {static_sigma_m_s: 0}\n");
  test::write_file(dir / "zero.yaml", zero);
  EXPECT_NO_THROW((void)sim::load_scenario((dir / "zero.yaml").string()));
}

}  // namespace
}  // namespace plnav
