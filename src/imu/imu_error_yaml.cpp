// YAML reading of ImuErrorModel: data-sheet units in the key names, converted once here.
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/imu/imu_error_model.hpp"

namespace plnav {

namespace {

namespace iu = imu_units;

/// Scale-factor error (ppm): 1e6 ppm = 100 %, beyond any sensor that still measures.
constexpr double kMaxScaleFactor_ppm = 1.0e6;

/// Misalignment (mrad, 1 sigma per element): the model is small-angle (sin x = x to 0.2 % at
/// 100 mrad = 5.7 deg); beyond that an axis is mounted wrong, which imu.mounting_rpy_deg says.
constexpr double kMaxMisalignment_mrad = 100.0;
/// Smallest scale-factor error besides 0 (ppm): 1 ppb, a thousand times below the scale-factor
/// stability of a ring-laser gyro (~1 ppm).
constexpr double kMinScaleFactor_ppm = 1e-3;
/// Smallest misalignment besides 0 (mrad): 1 nrad, far below what any mount holds (~10 urad).
constexpr double kMinMisalignment_mrad = 1e-6;

using yaml::line_of;

using Setter =
    std::function<void(ImuErrorModel&, const YAML::Node&, const std::string&, const yaml::Reader&)>;

/// The value in SI must not exceed max_si (docs/limits.md): beyond it the simulated IMU
/// overflows to inf; and it must be 0 (= none) or at least min_si: 1e-300 is no sensor, and a
/// 1e-310 resolution made every sample inf. Checked after the conversion, so it holds whatever
/// unit the key names.
double checked_si(const yaml::Reader& r, const YAML::Node& v, const std::string& key, double si,
                  double min_si, double max_si) {
  const char* text = v.IsScalar() ? v.Scalar().c_str() : "the value";
  if (!(std::abs(si) <= max_si))
    r.fail_key(v, key,
               fmt::format("{} is {:g} in SI units, above the plausible {:g} (docs/limits.md)",
                           text, si, max_si));
  if (si != 0.0 && std::abs(si) < min_si)
    r.fail_key(v, key,
               fmt::format("{} is {:g} in SI units, below the plausible {:g} (0 = none; "
                           "docs/limits.md)",
                           text, si, min_si));
  return si;
}

/// A scalar key >= 0 whose value is converted by `conv` and stored in `field`; 0 or in
/// [min_si, max_si] after the conversion.
Setter scalar(double ImuErrorModel::*field, double (*conv)(double), double min_si, double max_si) {
  return [field, conv, min_si, max_si](ImuErrorModel& m, const YAML::Node& v, const std::string& k,
                                       const yaml::Reader& r) {
    m.*field = checked_si(r, v, k, conv(r.number(v, k, yaml::nonneg(), "")), min_si, max_si);
  };
}
/// A fixed bias vector: any sign, |component| <= max_si (a value, not a sigma: no lower limit).
Setter vector(Eigen::Vector3d ImuErrorModel::*field, double (*conv)(double), double max_si) {
  return [field, conv, max_si](ImuErrorModel& m, const YAML::Node& v, const std::string& k,
                               const yaml::Reader& r) {
    const Eigen::Vector3d x = r.vec3(v, k).unaryExpr(conv);
    for (int i = 0; i < 3; ++i)
      checked_si(r, v, k, x[i], 0.0, max_si);
    m.*field = x;
  };
}
double identity(double x) {
  return x;
}
double rad_from_mrad(double x) {
  return 1e-3 * x;
}
double rad_from_deg(double x) {
  return iu::rad_s_from_deg_s(x);
}

/// Every key but "preset"; pairs listed in kExclusive are alternatives for one field.
const std::map<std::string, Setter>& setters() {
  using M = ImuErrorModel;
  static const std::map<std::string, Setter> s = {
      {"rate_hz", scalar(&M::rate_hz, identity, limits::kMinImuRate_Hz, limits::kMaxImuRate_Hz)},
      {"gyro_arw_deg_sqrt_h",
       scalar(&M::gyro_noise_rad_s_sqrt_hz, iu::rad_s_sqrt_hz_from_deg_sqrt_h,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"gyro_noise_deg_s_sqrt_hz",
       scalar(&M::gyro_noise_rad_s_sqrt_hz, iu::rad_s_sqrt_hz_from_deg_s_sqrt_hz,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"accel_vrw_m_s_sqrt_h",
       scalar(&M::accel_noise_m_s2_sqrt_hz, iu::m_s2_sqrt_hz_from_m_s_sqrt_h,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"accel_noise_ug_sqrt_hz",
       scalar(&M::accel_noise_m_s2_sqrt_hz, iu::m_s2_sqrt_hz_from_ug_sqrt_hz,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"gyro_bias_deg_h", scalar(&M::gyro_turn_on_bias_rad_s, iu::rad_s_from_deg_h,
                                 limits::kMinGyroSigma_rad_s, limits::kMaxGyro_rad_s)},
      {"accel_bias_mg", scalar(&M::accel_turn_on_bias_m_s2, iu::m_s2_from_mg,
                               limits::kMinAccelSigma_m_s2, limits::kMaxAccel_m_s2)},
      {"gyro_bias_fixed_deg_h",
       vector(&M::gyro_bias_fixed_rad_s, iu::rad_s_from_deg_h, limits::kMaxGyro_rad_s)},
      {"accel_bias_fixed_mg",
       vector(&M::accel_bias_fixed_m_s2, iu::m_s2_from_mg, limits::kMaxAccel_m_s2)},
      {"gyro_bias_rw_deg_h_sqrt_h",
       scalar(&M::gyro_bias_rw_rad_s2_sqrt_hz, iu::rad_s2_sqrt_hz_from_deg_h_sqrt_h,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"gyro_bias_rw_rad_s2_sqrt_hz", scalar(&M::gyro_bias_rw_rad_s2_sqrt_hz, identity,
                                             limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"accel_bias_rw_mg_sqrt_h",
       scalar(&M::accel_bias_rw_m_s3_sqrt_hz, iu::m_s3_sqrt_hz_from_mg_sqrt_h,
              limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"accel_bias_rw_m_s3_sqrt_hz", scalar(&M::accel_bias_rw_m_s3_sqrt_hz, identity,
                                            limits::kMinNoiseDensity, limits::kMaxNoiseDensity)},
      {"gyro_bias_instability_deg_h", scalar(&M::gyro_bias_instability_rad_s, iu::rad_s_from_deg_h,
                                             limits::kMinGyroSigma_rad_s, limits::kMaxGyro_rad_s)},
      {"accel_bias_instability_ug", scalar(&M::accel_bias_instability_m_s2, iu::m_s2_from_ug,
                                           limits::kMinAccelSigma_m_s2, limits::kMaxAccel_m_s2)},
      {"bias_instability_tau_s",
       scalar(&M::bias_instability_tau_s, identity, limits::kMinWindow_s, limits::kMaxDuration_s)},
      {"gyro_scale_factor_ppm",
       scalar(&M::gyro_scale_factor_ppm, identity, kMinScaleFactor_ppm, kMaxScaleFactor_ppm)},
      {"accel_scale_factor_ppm",
       scalar(&M::accel_scale_factor_ppm, identity, kMinScaleFactor_ppm, kMaxScaleFactor_ppm)},
      {"gyro_misalignment_mrad",
       scalar(&M::gyro_misalignment_rad, rad_from_mrad, 1e-3 * kMinMisalignment_mrad,
              1e-3 * kMaxMisalignment_mrad)},
      {"accel_misalignment_mrad",
       scalar(&M::accel_misalignment_rad, rad_from_mrad, 1e-3 * kMinMisalignment_mrad,
              1e-3 * kMaxMisalignment_mrad)},
      {"gyro_lsb_deg_s", scalar(&M::gyro_quantum_rad_s, rad_from_deg, limits::kMinGyroSigma_rad_s,
                                limits::kMaxGyro_rad_s)},
      {"accel_lsb_mg", scalar(&M::accel_quantum_m_s2, iu::m_s2_from_mg, limits::kMinAccelSigma_m_s2,
                              limits::kMaxAccel_m_s2)},
  };
  return s;
}

const std::map<std::string, std::string> kExclusive = {
    {"gyro_noise_deg_s_sqrt_hz", "gyro_arw_deg_sqrt_h"},
    {"accel_noise_ug_sqrt_hz", "accel_vrw_m_s_sqrt_h"},
    {"gyro_bias_rw_rad_s2_sqrt_hz", "gyro_bias_rw_deg_h_sqrt_h"},
    {"accel_bias_rw_m_s3_sqrt_hz", "accel_bias_rw_mg_sqrt_h"},
};

}  // namespace

ImuErrorModel imu_error_model_from_yaml(const YAML::Node& node, const std::string& file) {
  const yaml::Reader r(file);
  if (!node.IsMap()) throw InputError(file, line_of(node), "IMU error model must be a YAML map");
  ImuErrorModel m;
  if (const YAML::Node p = node["preset"]) {
    const std::string name = p.IsScalar() ? p.Scalar() : "";
    if (name == "adis16465") {
      m = ImuErrorModel::adis16465();
    } else if (name == "automotive") {
      m = ImuErrorModel::automotive();
    } else if (name != "none") {
      throw InputError(file, line_of(p),
                       fmt::format("unknown preset '{}' (adis16465, automotive, none)", name));
    }
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const long line = line_of(it->first);
    if (!it->first.IsScalar()) throw InputError(file, line, "IMU error model keys must be names");
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second)
      throw InputError(file, line, fmt::format("duplicate key '{}'", key));
    if (key == "preset") continue;
    if (key == "seed") {
      m.seed =
          static_cast<uint64_t>(r.integer(it->second, key, 0, std::numeric_limits<long>::max()));
      continue;
    }
    const auto setter = setters().find(key);
    if (setter == setters().end())
      throw InputError(file, line, fmt::format("unknown IMU error model key '{}'", key));
    if (const auto ex = kExclusive.find(key); ex != kExclusive.end() && node[ex->second])
      throw InputError(file, line, fmt::format("give '{}' or '{}', not both", key, ex->second));
    setter->second(m, it->second, key, r);
  }
  try {
    m.validate();
  } catch (const InputError& e) {
    throw InputError(file, line_of(node), e.what());
  }
  return m;
}

ImuErrorModel load_imu_error_model(const std::string& path) {
  return imu_error_model_from_yaml(yaml::load_file(path), path);
}

}  // namespace plnav
