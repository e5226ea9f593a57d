// The IMU error model's keys are one table (src/imu/imu_error_yaml.cpp): its printed form
// parses back to the same fields, and docs/imu.md's key table is the generated one.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/docs_table.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/imu/imu_data.hpp"
#include "plnav/imu/imu_error_model.hpp"

namespace plnav {
namespace {

/// Every field, exactly: the printed numbers are the shortest texts that convert back to the
/// same double (schema::scaled_text), so no tolerance is needed.
void expect_same(const ImuErrorModel& a, const ImuErrorModel& b) {
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.gyro_noise_rad_s_sqrt_hz, b.gyro_noise_rad_s_sqrt_hz);
  EXPECT_EQ(a.accel_noise_m_s2_sqrt_hz, b.accel_noise_m_s2_sqrt_hz);
  EXPECT_EQ(a.gyro_turn_on_bias_rad_s, b.gyro_turn_on_bias_rad_s);
  EXPECT_EQ(a.accel_turn_on_bias_m_s2, b.accel_turn_on_bias_m_s2);
  EXPECT_EQ(a.gyro_bias_fixed_rad_s, b.gyro_bias_fixed_rad_s);
  EXPECT_EQ(a.accel_bias_fixed_m_s2, b.accel_bias_fixed_m_s2);
  EXPECT_EQ(a.gyro_bias_rw_rad_s2_sqrt_hz, b.gyro_bias_rw_rad_s2_sqrt_hz);
  EXPECT_EQ(a.accel_bias_rw_m_s3_sqrt_hz, b.accel_bias_rw_m_s3_sqrt_hz);
  EXPECT_EQ(a.gyro_bias_instability_rad_s, b.gyro_bias_instability_rad_s);
  EXPECT_EQ(a.accel_bias_instability_m_s2, b.accel_bias_instability_m_s2);
  EXPECT_EQ(a.bias_instability_tau_s, b.bias_instability_tau_s);
  EXPECT_EQ(a.gyro_scale_factor_ppm, b.gyro_scale_factor_ppm);
  EXPECT_EQ(a.accel_scale_factor_ppm, b.accel_scale_factor_ppm);
  EXPECT_EQ(a.gyro_misalignment_rad, b.gyro_misalignment_rad);
  EXPECT_EQ(a.accel_misalignment_rad, b.accel_misalignment_rad);
  EXPECT_EQ(a.gyro_quantum_rad_s, b.gyro_quantum_rad_s);
  EXPECT_EQ(a.accel_quantum_m_s2, b.accel_quantum_m_s2);
}

ImuErrorModel parse(const std::string& text) {
  return imu_error_model_from_yaml(YAML::Load(text), "printed.yaml");
}

TEST(ImuErrorSchema, PrintedFormParsesBackToTheSameFields) {
  // A model with every field set away from its default, through the alternative keys too.
  const ImuErrorModel odd = parse(
      "preset: adis16465\nrate_hz: 333\nseed: 987654321\ngyro_noise_deg_s_sqrt_hz: 0.0031\n"
      "accel_noise_ug_sqrt_hz: 71.3\ngyro_bias_deg_h: 7.7\naccel_bias_mg: 1.3\n"
      "gyro_bias_fixed_deg_h: [1.5, -2.25, 0.1]\naccel_bias_fixed_mg: [-0.3, 0.7, 2]\n"
      "gyro_bias_rw_rad_s2_sqrt_hz: 3.3e-7\naccel_bias_rw_m_s3_sqrt_hz: 1.1e-5\n"
      "gyro_bias_instability_deg_h: 2.1\naccel_bias_instability_ug: 3.7\n"
      "bias_instability_tau_s: 77\ngyro_scale_factor_ppm: 123\naccel_scale_factor_ppm: 456\n"
      "gyro_misalignment_mrad: 0.7\naccel_misalignment_mrad: 1.9\ngyro_lsb_deg_s: 0.013\n"
      "accel_lsb_mg: 0.25\n");
  EXPECT_EQ(odd.seed, 987654321u);
  EXPECT_EQ(odd.gyro_scale_factor_ppm, 123.0);
  for (const ImuErrorModel& m :
       {ImuErrorModel{}, ImuErrorModel::adis16465(), ImuErrorModel::automotive(), odd}) {
    const std::string text = imu_error_model_yaml(m);
    SCOPED_TRACE(text);
    // No preset: every field is printed. One key per field: an alternative only where the
    // primary unit cannot reproduce the value exactly (1.1e-5 m/s^3/sqrt(Hz) below).
    EXPECT_EQ(text.find("preset"), std::string::npos);
    EXPECT_FALSE(text.find("accel_bias_rw_mg_sqrt_h") != std::string::npos &&
                 text.find("accel_bias_rw_m_s3_sqrt_hz") != std::string::npos);
    expect_same(parse(text), m);
  }
  // The printed value is the data-sheet one: 7.7 deg/h prints as 7.7, not 7.7000000000000002.
  EXPECT_NE(imu_error_model_yaml(odd).find("gyro_bias_deg_h: 7.7\n"), std::string::npos)
      << imu_error_model_yaml(odd);
}

TEST(ImuErrorSchema, EveryKeyIsInTheTableAndRefusedWhenUnknown) {
  const std::string table = imu_error_model_keys_markdown();
  for (const char* key : {"preset", "rate_hz", "seed", "gyro_noise_deg_s_sqrt_hz",
                          "accel_bias_fixed_mg", "accel_lsb_mg"})
    EXPECT_NE(table.find(std::string("`") + key + "`"), std::string::npos) << key;
  EXPECT_THROW(parse("gyro_arw_deg_sqrt_hz: 0.3\n"), InputError);
}

TEST(ImuErrorSchema, DocsTableIsTheGeneratedOne) {
  // Regenerate with scripts/update-docs-keys.sh (PLNAV_UPDATE_DOCS=1 build/tests/test_imu
  // --gtest_filter='ImuErrorSchema.Docs*').
  ::plnav::test::expect_docs_table("imu.md", "imu error model keys",
                                   imu_error_model_keys_markdown());
}

}  // namespace
}  // namespace plnav
