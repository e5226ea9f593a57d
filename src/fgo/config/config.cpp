#include "plnav/fgo/config.hpp"

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo {

namespace {

/// The checks that involve more than one key, after every key is read (fuse_schema reads
/// each key alone); each names the key and line it concerns.
void check_key_pairs(const yaml::Reader& top, const YAML::Node& root, const FuseConfig& c) {
  if (const YAML::Node n = root["positions"]) {
    const yaml::Reader r = top.at("positions");
    if (c.positions_end_s > 0.0 && c.positions_end_s <= c.positions_start_s)
      r.fail_key(n["end_s"], "end_s", "must be after start_s (0 = to the end of the file)");
    for (const char* k : {"sigma_h_m", "sigma_u_m"}) {
      const double v = k[6] == 'h' ? c.positions_sigma_h_m : c.positions_sigma_u_m;
      if (v > 0.0 && v < limits::kMinPositionSigma_m)
        r.fail_key(
            n[k], k,
            fmt::format("must be 0 (from the file) or >= {:g} m", limits::kMinPositionSigma_m));
    }
    // The override replaces the file's sigmas as a whole: sigma_u_m alone has no horizontal
    // sigma to go with it (sigma_u_m 0 with sigma_h_m set means "the same as sigma_h_m").
    if (c.positions_sigma_h_m == 0.0 && c.positions_sigma_u_m > 0.0)
      r.fail_key(n["sigma_u_m"], "sigma_u_m",
                 "needs sigma_h_m > 0 too: sigma_h_m 0 takes both sigmas from the file (set both "
                 "to 0, or sigma_h_m alone, or both)");
    try {  // the layout's own checks (plnav/io/position_layout.hpp), at the section's line
      validate_layout(c.positions_read.layout);
    } catch (const InputError& e) {
      r.fail(n, e.what());
    }
  }
  if (const YAML::Node n = root["init"]) {
    const yaml::Reader r = top.at("init");
    if (c.init_mode == InitMode::kReference && c.reference_file.empty())
      r.fail(n, "init.mode reference needs init.reference_file");
  }
  if (const YAML::Node n = root["gnss"]) {
    const yaml::Reader r = top.at("gnss");
    if (!(c.gnss.ls.sat_sigma_a_m + c.gnss.ls.sat_sigma_b_m > 0.0))
      r.fail(n, r.path_of("sat_sigma_a_m") + ", sat_sigma_b_m: must not both be 0");
  }
}

}  // namespace

double position_whitening_scale(double tau_s, double interval_s) {
  return ar1_variance_factor(tau_s, interval_s);
}

void apply_receiver_classes(const ReceiverPairDefaults& d, FuseConfig& c) {
  c.gnss.receiver_class = d.rover_class;
  c.gnss.base_receiver_class = d.base_class;
  set_class_defaults(c.gnss.ls, d);
  c.tight.doppler_sigma_m_s = d.sd_doppler_sigma_m_s;
  c.tight.clock_white_frequency_m_sqrt_s = d.sd_clock_white_frequency_m_sqrt_s;
  c.tight.clock_random_walk_frequency_m_s_sqrt_s = d.sd_clock_random_walk_frequency_m_s_sqrt_s;
  c.tight.pseudorange_sigma_scale = d.pseudorange_sigma_scale;
}

void apply_undifferenced_defaults(const ReceiverClass& rover,
                                  const std::function<bool(const char* key)>& given,
                                  TightOptions& t) {
  TightOptions ud = t;
  set_undifferenced_defaults(rover, ud);
  // An explicit key keeps its value.
  auto take = [&](const char* key, double& field, double value) {
    if (!given(key)) field = value;
  };
  take("clock_white_frequency_m_sqrt_s", t.clock_white_frequency_m_sqrt_s,
       ud.clock_white_frequency_m_sqrt_s);
  take("clock_random_walk_frequency_m_s_sqrt_s", t.clock_random_walk_frequency_m_s_sqrt_s,
       ud.clock_random_walk_frequency_m_s_sqrt_s);
  take("doppler_sigma_m_s", t.doppler_sigma_m_s, ud.doppler_sigma_m_s);
  take("pseudorange_sigma_scale", t.pseudorange_sigma_scale, ud.pseudorange_sigma_scale);
  take("prior_clock_drift_m_s", t.prior_clock_drift_m_s, ud.prior_clock_drift_m_s);
}

void apply_undifferenced_defaults(const YAML::Node& tight, FuseConfig& c) {
  apply_undifferenced_defaults(
      receiver_class(c.gnss.receiver_class),
      [&tight](const char* key) { return tight && tight.IsMap() && tight[key]; }, c.tight);
}

PriorSigmas documented_prior_sigmas() {
  PriorSigmas p;
  p.position_m = FuseDefaults::kPriorPosition_m;
  p.velocity_m_s = FuseDefaults::kPriorVelocity_m_s;
  p.roll_pitch_rad = FuseDefaults::kPriorRollPitch_deg * kDegToRad;
  p.yaw_rad = FuseDefaults::kPriorYaw_deg * kDegToRad;
  p.gyro_bias_rad_s = imu_units::rad_s_from_deg_h(FuseDefaults::kPriorGyroBias_deg_h);
  p.accel_bias_m_s2 = imu_units::m_s2_from_mg(FuseDefaults::kPriorAccelBias_mg);
  return p;
}

FuseConfig documented_fuse_defaults() {
  FuseConfig d;
  ImuNoise& nz = d.fgo.noise;
  nz.gyro_noise_rad_s_sqrt_hz =
      imu_units::rad_s_sqrt_hz_from_deg_sqrt_h(FuseDefaults::kGyroArw_deg_sqrt_h);
  nz.accel_noise_m_s2_sqrt_hz =
      imu_units::m_s2_sqrt_hz_from_m_s_sqrt_h(FuseDefaults::kAccelVrw_m_s_sqrt_h);
  nz.gyro_bias_rw_rad_s2_sqrt_hz =
      imu_units::rad_s2_sqrt_hz_from_deg_h_sqrt_h(FuseDefaults::kGyroBiasRw_deg_h_sqrt_h);
  nz.accel_bias_rw_m_s3_sqrt_hz =
      imu_units::m_s3_sqrt_hz_from_mg_sqrt_h(FuseDefaults::kAccelBiasRw_mg_sqrt_h);
  d.fgo.prior = documented_prior_sigmas();
  return d;
}

FuseConfig load_fuse_config(const std::string& file) {
  return parse_fuse_config(yaml::load_file(file), file, documented_fuse_defaults());
}

FuseConfig parse_fuse_config(const YAML::Node& root, const std::string& file,
                             const FuseConfig& defaults, const std::string& key_prefix) {
  FuseConfig c = defaults;
  if (!root || root.IsNull()) throw InputError(file, 0, "empty configuration");
  schema::YamlRead read(root, file, key_prefix);
  read.run([&c](schema::Visitor& v) { fuse_schema(v, c); });
  check_key_pairs(yaml::Reader(file, key_prefix), root, c);
  // The fuse run file only (an experiment's fgo section has its own base: key_prefix "fgo").
  if (key_prefix.empty() && c.coupling == Coupling::kTight && c.gnss.base_file.empty())
    apply_undifferenced_defaults(root["tight"], c);
  // Derived fields.
  const Eigen::Vector3d& m = c.imu_mounting_rpy_deg;
  c.imu_read.R_body_sensor = rot_body_from_sensor(m.x(), m.y(), m.z());
  PositionReadOptions& po = c.positions_read;
  po.sigma_override_h_m = c.positions_sigma_h_m;
  po.sigma_override_u_m =
      c.positions_sigma_u_m > 0.0 ? c.positions_sigma_u_m : c.positions_sigma_h_m;
  try {
    c.fgo.validate();
    c.tight.validate();
  } catch (const InputError& e) {
    throw InputError(file, 0, e.what());
  }
  return c;
}

std::string describe(const FuseConfig& c) {
  FuseConfig copy = c;  // the visitor takes fields by reference; the writer only reads them
  schema::YamlWrite out;
  fuse_schema(out, copy);
  return out.str();
}

}  // namespace plnav::fgo
