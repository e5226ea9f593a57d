// YAML reading of ImuErrorModel: data-sheet units in the key names, converted once here.
#include <algorithm>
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
#include "plnav/core/schema.hpp"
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
using yaml::Range;

/// x / f(1): the inverse of a linear data-sheet -> SI conversion (schema::scaled_text finds the
/// text that converts back exactly).
template <double (*to_si)(double)>
double imu_key_from_si(double si) {
  return si / to_si(1.0);
}
double imu_key_identity(double x) {
  return x;
}
double imu_key_rad_from_mrad(double x) {
  return 1e-3 * x;
}
template <double (*to_si)(double)>
schema::Scale imu_scale(double min_si, double max_si) {
  return {to_si, imu_key_from_si<to_si>, yaml::zero_or(min_si, max_si)};
}

/// A fixed bias vector: any sign, |component| <= max_si after the conversion (a value, not a
/// sigma: no lower limit).
schema::Custom imu_vector_key(const char* key, Eigen::Vector3d& field, const schema::Scale& sc,
                              std::string_view unit, std::string_view range, std::string_view doc) {
  return {unit, range, doc,
          [key, &field, sc](const yaml::Reader& r, const YAML::Node&, const YAML::Node& v) {
            const Eigen::Vector3d x = r.vec3(v, key).unaryExpr(sc.to_si);
            for (int i = 0; i < 3; ++i)
              if (!(std::abs(x[i]) <= sc.si.max))
                r.fail_key(v, key,
                           fmt::format("component {} is {:g} in SI units, above the plausible "
                                       "{:g} (docs/limits.md)",
                                       i, x[i], sc.si.max));
            field = x;
          },
          [&field, sc]() -> std::optional<YAML::Node> {
            YAML::Node n(YAML::NodeType::Sequence);
            n.SetStyle(YAML::EmitterStyle::Flow);
            for (int i = 0; i < 3; ++i)
              n.push_back(YAML::Node(schema::scaled_text(field[i], sc)));
            return n;
          }};
}

/// One key of a pair of alternatives for one field.
struct ImuKeyForm {
  const char* name;
  schema::Scale scale;
  const char* unit;
  const char* doc;
};

/// si prints in the scale's unit as a text that converts back to si exactly.
bool imu_key_exact(double si, const schema::Scale& sc) {
  return sc.to_si(std::stod(schema::scaled_text(si, sc))) == si;
}

/// Two alternative keys of one field, both read and documented; printed is the primary one,
/// or the alternative when only that one converts back to the field exactly (a value given in
/// SI that no data-sheet text reaches), so the printed form reads back to the same field.
void imu_key_pair(schema::Visitor& v, double& field, const ImuKeyForm& primary,
                  const ImuKeyForm& alternative) {
  const bool alt = !imu_key_exact(field, primary.scale) && imu_key_exact(field, alternative.scale);
  for (const ImuKeyForm* k : {&primary, &alternative})
    v.when((k == &alternative) == alt,
           [&] { v.scaled(k->name, field, k->scale, yaml::nonneg(), k->unit, k->doc); });
}

/// The IMU error model's keys, one declaration each (docs/imu.md's table is generated from
/// it).
void imu_error_schema(schema::Visitor& v, ImuErrorModel& m) {
  namespace li = limits;
  v.custom("preset", {"", "`adis16465`, `automotive`, `none`",
                      "start values (applied first, whatever the order; the other keys override)",
                      [&m](const yaml::Reader& r, const YAML::Node&, const YAML::Node& p) {
                        const std::string name = p.IsScalar() ? p.Scalar() : "";
                        if (name == "adis16465") {
                          m = ImuErrorModel::adis16465();
                        } else if (name == "automotive") {
                          m = ImuErrorModel::automotive();
                        } else if (name != "none") {
                          throw InputError(r.file(), line_of(p),
                                           fmt::format("unknown preset '{}' (adis16465, "
                                                       "automotive, none)",
                                                       name));
                        }
                      },
                      [] { return std::optional<YAML::Node>(); }, "`none` (perfect IMU)", true});
  v.number("rate_hz", m.rate_hz, yaml::between(li::kMinImuRate_Hz, li::kMaxImuRate_Hz), "Hz",
           "output rate");
  v.custom("seed",
           {"integer", "[0, 2^63)", "random seed",
            [&m](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
              m.seed =
                  static_cast<uint64_t>(r.integer(n, "seed", 0, std::numeric_limits<long>::max()));
            },
            [&m] { return std::optional<YAML::Node>(YAML::Node(std::to_string(m.seed))); }});
  const Range any = yaml::nonneg();
  const double dmin = li::kMinNoiseDensity, dmax = li::kMaxNoiseDensity;
  imu_key_pair(
      v, m.gyro_noise_rad_s_sqrt_hz,
      {"gyro_arw_deg_sqrt_h", imu_scale<iu::rad_s_sqrt_hz_from_deg_sqrt_h>(dmin, dmax),
       "deg/sqrt(h)", "gyro white noise (ARW)"},
      {"gyro_noise_deg_s_sqrt_hz", imu_scale<iu::rad_s_sqrt_hz_from_deg_s_sqrt_hz>(dmin, dmax),
       "deg/s/sqrt(Hz)", "alternative to `gyro_arw_deg_sqrt_h`"});
  imu_key_pair(v, m.accel_noise_m_s2_sqrt_hz,
               {"accel_vrw_m_s_sqrt_h", imu_scale<iu::m_s2_sqrt_hz_from_m_s_sqrt_h>(dmin, dmax),
                "m/s/sqrt(h)", "accel white noise (VRW)"},
               {"accel_noise_ug_sqrt_hz", imu_scale<iu::m_s2_sqrt_hz_from_ug_sqrt_hz>(dmin, dmax),
                "ug/sqrt(Hz)", "alternative to `accel_vrw_m_s_sqrt_h`"});
  const double gmin = li::kMinGyroSigma_rad_s, gmax = li::kMaxGyro_rad_s;
  const double amin = li::kMinAccelSigma_m_s2, amax = li::kMaxAccel_m_s2;
  v.scaled("gyro_bias_deg_h", m.gyro_turn_on_bias_rad_s,
           imu_scale<iu::rad_s_from_deg_h>(gmin, gmax), any, "deg/h",
           "turn-on gyro bias, 1 sigma per axis");
  v.scaled("accel_bias_mg", m.accel_turn_on_bias_m_s2, imu_scale<iu::m_s2_from_mg>(amin, amax), any,
           "mg", "turn-on accel bias, 1 sigma per axis");
  v.custom("gyro_bias_fixed_deg_h",
           imu_vector_key("gyro_bias_fixed_deg_h", m.gyro_bias_fixed_rad_s,
                          imu_scale<iu::rad_s_from_deg_h>(0.0, gmax), "[x, y, z] deg/h",
                          "\\|x\\| <= 100 rad/s (SI)", "deterministic gyro bias"));
  v.custom("accel_bias_fixed_mg",
           imu_vector_key("accel_bias_fixed_mg", m.accel_bias_fixed_m_s2,
                          imu_scale<iu::m_s2_from_mg>(0.0, amax), "[x, y, z] mg",
                          "\\|x\\| <= 400 m/s² (SI)", "deterministic accel bias"));
  imu_key_pair(
      v, m.gyro_bias_rw_rad_s2_sqrt_hz,
      {"gyro_bias_rw_deg_h_sqrt_h", imu_scale<iu::rad_s2_sqrt_hz_from_deg_h_sqrt_h>(dmin, dmax),
       "deg/h/sqrt(h)", "gyro bias random walk"},
      {"gyro_bias_rw_rad_s2_sqrt_hz", imu_scale<imu_key_identity>(dmin, dmax), "rad/s^2/sqrt(Hz)",
       "alternative to `gyro_bias_rw_deg_h_sqrt_h`"});
  imu_key_pair(v, m.accel_bias_rw_m_s3_sqrt_hz,
               {"accel_bias_rw_mg_sqrt_h", imu_scale<iu::m_s3_sqrt_hz_from_mg_sqrt_h>(dmin, dmax),
                "mg/sqrt(h)", "accel bias random walk"},
               {"accel_bias_rw_m_s3_sqrt_hz", imu_scale<imu_key_identity>(dmin, dmax),
                "m/s^3/sqrt(Hz)", "alternative to `accel_bias_rw_mg_sqrt_h`"});
  v.scaled("gyro_bias_instability_deg_h", m.gyro_bias_instability_rad_s,
           imu_scale<iu::rad_s_from_deg_h>(gmin, gmax), any, "deg/h",
           "Gauss-Markov steady-state std");
  v.scaled("accel_bias_instability_ug", m.accel_bias_instability_m_s2,
           imu_scale<iu::m_s2_from_ug>(amin, amax), any, "ug", "Gauss-Markov steady-state std");
  v.number("bias_instability_tau_s", m.bias_instability_tau_s,
           yaml::between(li::kMinWindow_s, li::kMaxDuration_s), "s",
           "Gauss-Markov correlation time");
  v.scaled("gyro_scale_factor_ppm", m.gyro_scale_factor_ppm,
           imu_scale<imu_key_identity>(kMinScaleFactor_ppm, kMaxScaleFactor_ppm), any, "ppm",
           "scale-factor error, 1 sigma per axis");
  v.scaled("accel_scale_factor_ppm", m.accel_scale_factor_ppm,
           imu_scale<imu_key_identity>(kMinScaleFactor_ppm, kMaxScaleFactor_ppm), any, "ppm",
           "scale-factor error, 1 sigma per axis");
  v.scaled(
      "gyro_misalignment_mrad", m.gyro_misalignment_rad,
      imu_scale<imu_key_rad_from_mrad>(1e-3 * kMinMisalignment_mrad, 1e-3 * kMaxMisalignment_mrad),
      any, "mrad",
      "misalignment / non-orthogonality, 1 sigma of each off-diagonal element of M_g "
      "(small-angle model)");
  v.scaled(
      "accel_misalignment_mrad", m.accel_misalignment_rad,
      imu_scale<imu_key_rad_from_mrad>(1e-3 * kMinMisalignment_mrad, 1e-3 * kMaxMisalignment_mrad),
      any, "mrad", "the same for the accelerometer triad (M_a)");
  v.scaled("gyro_lsb_deg_s", m.gyro_quantum_rad_s, imu_scale<iu::rad_s_from_deg_s>(gmin, gmax), any,
           "deg/s", "output quantisation step (0: off)");
  v.scaled("accel_lsb_mg", m.accel_quantum_m_s2, imu_scale<iu::m_s2_from_mg>(amin, amax), any, "mg",
           "output quantisation step (0: off)");
}

/// Alternatives for one field: the second key of a pair given with the first is refused.
const std::map<std::string, std::string> kExclusive = {
    {"gyro_noise_deg_s_sqrt_hz", "gyro_arw_deg_sqrt_h"},
    {"accel_noise_ug_sqrt_hz", "accel_vrw_m_s_sqrt_h"},
    {"gyro_bias_rw_rad_s2_sqrt_hz", "gyro_bias_rw_deg_h_sqrt_h"},
    {"accel_bias_rw_m_s3_sqrt_hz", "accel_bias_rw_mg_sqrt_h"},
};

/// The declared key names, in declaration order.
std::vector<std::string> imu_key_names() {
  ImuErrorModel m;
  schema::Catalogue c;
  imu_error_schema(c, m);
  std::vector<std::string> names;
  for (const schema::KeyRow& row : c.rows())
    names.push_back(row.path);
  return names;
}

}  // namespace

ImuErrorModel imu_error_model_from_yaml(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) throw InputError(file, line_of(node), "IMU error model must be a YAML map");
  // The model's own messages for unknown, repeated and conflicting keys, then the schema.
  static const std::vector<std::string> names = imu_key_names();
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const long line = line_of(it->first);
    if (!it->first.IsScalar()) throw InputError(file, line, "IMU error model keys must be names");
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second)
      throw InputError(file, line, fmt::format("duplicate key '{}'", key));
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw InputError(file, line, fmt::format("unknown IMU error model key '{}'", key));
    if (const auto ex = kExclusive.find(key); ex != kExclusive.end() && node[ex->second])
      throw InputError(file, line, fmt::format("give '{}' or '{}', not both", key, ex->second));
  }
  ImuErrorModel m;
  schema::YamlRead(node, file).run([&m](schema::Visitor& v) { imu_error_schema(v, m); });
  try {
    m.validate();
  } catch (const InputError& e) {
    throw InputError(file, line_of(node), e.what());
  }
  return m;
}

std::string imu_error_model_yaml(const ImuErrorModel& model) {
  ImuErrorModel m = model;
  schema::YamlWrite w;
  imu_error_schema(w, m);
  return w.str();
}

std::string imu_error_model_keys_markdown() {
  ImuErrorModel m;
  schema::Catalogue c;
  imu_error_schema(c, m);
  return c.markdown([](const std::string&) { return true; });
}

ImuErrorModel load_imu_error_model(const std::string& path) {
  return imu_error_model_from_yaml(yaml::load_file(path), path);
}

}  // namespace plnav
