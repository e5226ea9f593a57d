#include "plnav/fgo/config.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo {

namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const {
    throw InputError(file, n.Mark().line + 1, msg);
  }
  void keys(const YAML::Node& map, const std::set<std::string>& allowed,
            const std::string& section) const {
    if (!map.IsMap()) fail(map, section + ": expected a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) fail(kv.first, "unknown key '" + k + "' in " + section);
    }
  }
  double num(const YAML::Node& map, const char* key, double def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, std::string(key) + ": not a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, std::string(key) + ": expected a number");
    }
  }
  double positive(const YAML::Node& map, const char* key, double def) const {
    const double v = num(map, key, def);
    if (!(v > 0.0)) fail(map[key] ? map[key] : map, std::string(key) + ": must be > 0");
    return v;
  }
  std::string str(const YAML::Node& map, const char* key, const std::string& def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    if (!n.IsScalar()) fail(n, std::string(key) + ": expected a string");
    return n.as<std::string>();
  }
  bool flag(const YAML::Node& map, const char* key, bool def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, std::string(key) + ": expected true or false");
    }
  }
  Eigen::Vector3d vec3(const YAML::Node& map, const char* key, const Eigen::Vector3d& def) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    if (!n.IsSequence() || n.size() != 3) fail(n, std::string(key) + ": expected [x, y, z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(n, std::string(key) + ": expected numbers");
      }
    }
    if (!v.allFinite()) fail(n, std::string(key) + ": not finite");
    return v;
  }
  std::string path(const YAML::Node& map, const char* key) const {
    const std::string p = str(map, key, "");
    if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
    return (std::filesystem::path(file).parent_path() / p).string();
  }
};

RobustLoss loss_of(const Reader& r, const YAML::Node& n, const char* key, RobustLoss def) {
  if (!n[key]) return def;
  const std::string l = r.str(n, key, "none");
  if (l == "none") return RobustLoss::kNone;
  if (l == "huber") return RobustLoss::kHuber;
  if (l == "cauchy") return RobustLoss::kCauchy;
  r.fail(n[key], std::string(key) + ": expected none, huber or cauchy");
}

void parse_gnss(const Reader& r, const YAML::Node& n, GnssInputs& g) {
  r.keys(n,
         {"rover", "base", "nav", "pl_config", "base_llh_deg_m", "code", "max_gps",
          "elevation_mask_deg", "pls", "sat_sigma_a_m", "sat_sigma_b_m", "pl_sigma_m"},
         "gnss");
  g.rover_file = r.path(n, "rover");
  g.base_file = r.path(n, "base");
  g.pl_config_file = r.path(n, "pl_config");
  if (const YAML::Node nav = n["nav"]) {
    g.nav_files.clear();
    if (nav.IsSequence()) {
      for (size_t i = 0; i < nav.size(); ++i) {
        YAML::Node one(YAML::NodeType::Map);
        one["f"] = nav[i];
        g.nav_files.push_back(r.path(one, "f"));
      }
    } else {
      g.nav_files.push_back(r.path(n, "nav"));
    }
  }
  if (n["base_llh_deg_m"]) {
    g.base_llh_deg_m = r.vec3(n, "base_llh_deg_m", g.base_llh_deg_m);
    g.has_base_llh = true;
    if (std::abs(g.base_llh_deg_m.x()) > 90.0 || std::abs(g.base_llh_deg_m.y()) > 360.0 ||
        std::abs(g.base_llh_deg_m.z()) > 1.0e5)
      r.fail(n["base_llh_deg_m"], "base_llh_deg_m out of range (lat deg, lon deg, height m)");
  }
  g.code = r.str(n, "code", g.code);
  if (const YAML::Node m = n["max_gps"]) {
    const double v = r.num(n, "max_gps", 0.0);
    if (v < 0.0 || v != std::floor(v) || v > 32.0)
      r.fail(m, "max_gps: expected an integer 0..32 (0 = all)");
    g.max_gps = static_cast<int>(v);
  }
  g.elevation_mask_deg = r.num(n, "elevation_mask_deg", g.elevation_mask_deg);
  if (g.elevation_mask_deg < -90.0 || g.elevation_mask_deg >= 90.0)
    r.fail(n["elevation_mask_deg"], "elevation_mask_deg: expected -90 <= mask < 90");
  if (const YAML::Node p = n["pls"]) {
    if (p.IsScalar() && p.as<std::string>() == "all") {
      g.all_pls = true;
    } else if (p.IsSequence()) {
      g.all_pls = false;
      g.pls.clear();
      for (const auto& id : p) {
        if (!id.IsScalar() || id.as<std::string>().empty())
          r.fail(id, "pls: expected PL ids, e.g. [PL01, PL02], or all");
        g.pls.push_back(id.as<std::string>());
      }
    } else {
      r.fail(p, "pls: expected a list of PL ids or all");
    }
  }
  g.sat_sigma_a_m = r.num(n, "sat_sigma_a_m", g.sat_sigma_a_m);
  g.sat_sigma_b_m = r.num(n, "sat_sigma_b_m", g.sat_sigma_b_m);
  if (g.sat_sigma_a_m < 0.0 || g.sat_sigma_b_m < 0.0 || !(g.sat_sigma_a_m + g.sat_sigma_b_m > 0.0))
    r.fail(n, "gnss: sat_sigma_a_m, sat_sigma_b_m must be >= 0 and not both 0");
  g.pl_sigma_m = r.positive(n, "pl_sigma_m", g.pl_sigma_m);
}

void parse_tight(const Reader& r, const YAML::Node& n, TightOptions& t) {
  r.keys(
      n,
      {"clock_white_frequency_m_sqrt_s", "clock_random_walk_frequency_m_s_sqrt_s", "prior_clock_m",
       "prior_clock_drift_m_s", "estimate_pl_bias", "pl_bias_rw_m_sqrt_s", "prior_pl_bias_m",
       "robust_loss", "loss_scale", "doppler", "doppler_sigma_m_s", "pseudorange_sigma_scale"},
      "tight");
  t.clock_white_frequency_m_sqrt_s =
      r.positive(n, "clock_white_frequency_m_sqrt_s", t.clock_white_frequency_m_sqrt_s);
  t.clock_random_walk_frequency_m_s_sqrt_s = r.positive(n, "clock_random_walk_frequency_m_s_sqrt_s",
                                                        t.clock_random_walk_frequency_m_s_sqrt_s);
  t.prior_clock_m = r.positive(n, "prior_clock_m", t.prior_clock_m);
  t.prior_clock_drift_m_s = r.positive(n, "prior_clock_drift_m_s", t.prior_clock_drift_m_s);
  t.estimate_pl_bias = r.flag(n, "estimate_pl_bias", t.estimate_pl_bias);
  t.pl_bias_rw_m_sqrt_s = r.positive(n, "pl_bias_rw_m_sqrt_s", t.pl_bias_rw_m_sqrt_s);
  t.prior_pl_bias_m = r.positive(n, "prior_pl_bias_m", t.prior_pl_bias_m);
  t.loss = loss_of(r, n, "robust_loss", t.loss);
  t.loss_scale = r.positive(n, "loss_scale", t.loss_scale);
  t.use_doppler = r.flag(n, "doppler", t.use_doppler);
  t.doppler_sigma_m_s = r.positive(n, "doppler_sigma_m_s", t.doppler_sigma_m_s);
  t.pseudorange_sigma_scale = r.positive(n, "pseudorange_sigma_scale", t.pseudorange_sigma_scale);
}

}  // namespace

FuseConfig load_fuse_config(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file, 0, "cannot read the file");
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "YAML syntax: " + e.msg);
  }
  FuseConfig defaults;
  ImuNoise& nz = defaults.fgo.noise;
  nz.gyro_noise_rad_s_sqrt_hz = imu_units::rad_s_sqrt_hz_from_deg_sqrt_h(0.3);
  nz.accel_noise_m_s2_sqrt_hz = imu_units::m_s2_sqrt_hz_from_m_s_sqrt_h(0.1);
  nz.gyro_bias_rw_rad_s2_sqrt_hz = imu_units::rad_s2_sqrt_hz_from_deg_h_sqrt_h(10.0);
  nz.accel_bias_rw_m_s3_sqrt_hz = imu_units::m_s3_sqrt_hz_from_mg_sqrt_h(0.1);
  return parse_fuse_config(root, file, defaults);
}

FuseConfig parse_fuse_config(const YAML::Node& root, const std::string& file,
                             const FuseConfig& defaults) {
  const Reader r{file};
  FuseConfig c = defaults;
  if (!root || root.IsNull()) throw InputError(file, 0, "empty configuration");
  r.keys(root,
         {"imu", "noise", "lever_arm_frd_m", "positions", "prior", "init", "solver", "output",
          "coupling", "gnss", "tight"},
         "the top level");
  const YAML::Node& croot = root;  // const access: a missing key gives an undefined node
  auto section = [&](const char* name) { return croot[name]; };
  if (YAML::Node n = section("imu")) {
    r.keys(n, {"file", "format", "mounting_rpy_deg"}, "imu");
    c.imu_file = r.path(n, "file");
    c.imu_format = r.str(n, "format", c.imu_format);
    if (c.imu_format != "plnav_csv" && c.imu_format != "rtklibexplorer_sf")
      r.fail(n["format"], "imu.format: expected plnav_csv or rtklibexplorer_sf");
    c.imu_mounting_rpy_deg = r.vec3(n, "mounting_rpy_deg", c.imu_mounting_rpy_deg);
  }
  ImuNoise& nz = c.fgo.noise;
  if (YAML::Node n = section("noise")) {
    r.keys(n,
           {"gyro_arw_deg_sqrt_h", "accel_vrw_m_s_sqrt_h", "gyro_bias_rw_deg_h_sqrt_h",
            "accel_bias_rw_mg_sqrt_h"},
           "noise");
    // A key absent from the section keeps the default's (SI) value exactly.
    const YAML::Node& cn = n;  // const access: a missing key is not inserted
    auto density = [&](const char* key, double (*to_si)(double), double& si) {
      if (cn[key]) si = to_si(r.positive(cn, key, 1.0));
    };
    density("gyro_arw_deg_sqrt_h", imu_units::rad_s_sqrt_hz_from_deg_sqrt_h,
            nz.gyro_noise_rad_s_sqrt_hz);
    density("accel_vrw_m_s_sqrt_h", imu_units::m_s2_sqrt_hz_from_m_s_sqrt_h,
            nz.accel_noise_m_s2_sqrt_hz);
    density("gyro_bias_rw_deg_h_sqrt_h", imu_units::rad_s2_sqrt_hz_from_deg_h_sqrt_h,
            nz.gyro_bias_rw_rad_s2_sqrt_hz);
    density("accel_bias_rw_mg_sqrt_h", imu_units::m_s3_sqrt_hz_from_mg_sqrt_h,
            nz.accel_bias_rw_m_s3_sqrt_hz);
  }
  c.fgo.lever_arm_frd_m = r.vec3(croot, "lever_arm_frd_m", c.fgo.lever_arm_frd_m);
  if (YAML::Node n = section("positions")) {
    r.keys(n, {"file", "sigma_h_m", "sigma_u_m"}, "positions");
    c.positions_file = r.path(n, "file");
    c.positions_sigma_h_m = r.num(n, "sigma_h_m", 0.0);
    c.positions_sigma_u_m = r.num(n, "sigma_u_m", 0.0);
    if (c.positions_sigma_h_m < 0.0 || c.positions_sigma_u_m < 0.0)
      r.fail(n, "positions: sigmas must be >= 0 (0 = from the file)");
  }
  PriorSigmas& p = c.fgo.prior;
  if (YAML::Node n = section("prior")) {
    r.keys(n,
           {"position_m", "velocity_m_s", "roll_pitch_deg", "yaw_deg", "gyro_bias_deg_h",
            "accel_bias_mg"},
           "prior");
    p.position_m = r.positive(n, "position_m", p.position_m);
    p.velocity_m_s = r.positive(n, "velocity_m_s", p.velocity_m_s);
    p.roll_pitch_rad = r.positive(n, "roll_pitch_deg", 2.0) * kDegToRad;
    p.yaw_rad = r.positive(n, "yaw_deg", 10.0) * kDegToRad;
    p.gyro_bias_rad_s = imu_units::rad_s_from_deg_h(r.positive(n, "gyro_bias_deg_h", 50.0));
    p.accel_bias_m_s2 = imu_units::m_s2_from_mg(r.positive(n, "accel_bias_mg", 5.0));
  }
  if (YAML::Node n = section("init")) {
    r.keys(n,
           {"mode", "llh_deg_m", "velocity_ned_m_s", "rpy_deg", "reference_file", "static_window_s",
            "min_displacement_m"},
           "init");
    const std::string m = r.str(n, "mode", "auto");
    if (m == "auto")
      c.init_mode = InitMode::kAuto;
    else if (m == "config")
      c.init_mode = InitMode::kConfig;
    else if (m == "reference")
      c.init_mode = InitMode::kReference;
    else
      r.fail(n["mode"], "init.mode: expected auto, config or reference");
    c.init_llh = r.vec3(n, "llh_deg_m", c.init_llh);
    c.init_vel_ned_m_s = r.vec3(n, "velocity_ned_m_s", c.init_vel_ned_m_s);
    c.init_rpy_deg = r.vec3(n, "rpy_deg", c.init_rpy_deg);
    c.reference_file = r.path(n, "reference_file");
    c.auto_init.static_window_s = r.positive(n, "static_window_s", c.auto_init.static_window_s);
    c.auto_init.min_displacement_m =
        r.positive(n, "min_displacement_m", c.auto_init.min_displacement_m);
    if (c.init_mode == InitMode::kConfig && !n["llh_deg_m"])
      r.fail(n, "init.mode config needs init.llh_deg_m and init.rpy_deg");
    if (c.init_mode == InitMode::kReference && c.reference_file.empty())
      r.fail(n, "init.mode reference needs init.reference_file");
  }
  FgoOptions& o = c.fgo;
  if (YAML::Node n = section("solver")) {
    r.keys(n,
           {"mode", "robust_loss", "loss_scale", "position_cov_scale", "window_nodes",
            "window_iterations", "max_node_interval_s", "max_imu_gap_s", "max_imu_gap_error_s",
            "earth_rotation", "max_iterations", "compute_covariance"},
           "solver");
    c.mode = r.str(n, "mode", c.mode);
    if (c.mode != "batch" && c.mode != "fixed-lag")
      r.fail(n["mode"], "solver.mode: expected batch or fixed-lag");
    const std::string l = r.str(n, "robust_loss", "none");
    if (l == "none")
      o.loss = RobustLoss::kNone;
    else if (l == "huber")
      o.loss = RobustLoss::kHuber;
    else if (l == "cauchy")
      o.loss = RobustLoss::kCauchy;
    else
      r.fail(n["robust_loss"], "solver.robust_loss: expected none, huber or cauchy");
    o.loss_scale = r.positive(n, "loss_scale", o.loss_scale);
    o.position_cov_scale = r.positive(n, "position_cov_scale", o.position_cov_scale);
    o.window_nodes = static_cast<int>(r.num(n, "window_nodes", o.window_nodes));
    o.window_iterations = static_cast<int>(r.num(n, "window_iterations", o.window_iterations));
    o.max_node_interval_s = r.positive(n, "max_node_interval_s", o.max_node_interval_s);
    o.max_imu_gap_s = r.positive(n, "max_imu_gap_s", o.max_imu_gap_s);
    o.max_imu_gap_error_s = r.positive(n, "max_imu_gap_error_s", o.max_imu_gap_error_s);
    o.earth_rotation = r.flag(n, "earth_rotation", o.earth_rotation);
    o.max_iterations = static_cast<int>(r.num(n, "max_iterations", o.max_iterations));
    o.compute_covariance = r.flag(n, "compute_covariance", o.compute_covariance);
  }
  if (const YAML::Node n = croot["coupling"]) {
    const std::string v = r.str(croot, "coupling", "loose");
    if (v == "loose")
      c.coupling = Coupling::kLoose;
    else if (v == "tight")
      c.coupling = Coupling::kTight;
    else
      r.fail(n, "coupling: expected loose or tight");
  }
  if (YAML::Node n = section("gnss")) parse_gnss(r, n, c.gnss);
  if (YAML::Node n = section("tight")) parse_tight(r, n, c.tight);
  if (YAML::Node n = section("output")) {
    r.keys(n, {"imu_rate"}, "output");
    c.output_imu_rate = r.flag(n, "imu_rate", false);
  }
  try {
    c.fgo.validate();
    c.tight.validate();
  } catch (const InputError& e) {
    throw InputError(file, 0, e.what());
  }
  return c;
}

std::string describe(const FuseConfig& c) {
  std::ostringstream os;
  const FgoOptions& o = c.fgo;
  os << "imu: {file: " << c.imu_file << ", format: " << c.imu_format << ", mounting_rpy_deg: ["
     << c.imu_mounting_rpy_deg.transpose() << "]}\n"
     << "noise (SI): gyro " << o.noise.gyro_noise_rad_s_sqrt_hz << " rad/s/sqrt(Hz), accel "
     << o.noise.accel_noise_m_s2_sqrt_hz << " m/s^2/sqrt(Hz), gyro bias rw "
     << o.noise.gyro_bias_rw_rad_s2_sqrt_hz << " rad/s^2/sqrt(Hz), accel bias rw "
     << o.noise.accel_bias_rw_m_s3_sqrt_hz << " m/s^3/sqrt(Hz)\n"
     << "lever_arm_frd_m: [" << o.lever_arm_frd_m.transpose() << "]\n"
     << "positions: {file: " << c.positions_file << ", sigma_h_m: " << c.positions_sigma_h_m
     << ", sigma_u_m: " << c.positions_sigma_u_m << "}\n"
     << "prior: {position_m: " << o.prior.position_m << ", velocity_m_s: " << o.prior.velocity_m_s
     << ", roll_pitch_deg: " << o.prior.roll_pitch_rad * kRadToDeg
     << ", yaw_deg: " << o.prior.yaw_rad * kRadToDeg
     << ", gyro_bias_deg_h: " << o.prior.gyro_bias_rad_s * kRadToDeg * 3600.0
     << ", accel_bias_mg: " << o.prior.accel_bias_m_s2 / 9.80665e-3 << "}\n"
     << "init: {mode: "
     << (c.init_mode == InitMode::kAuto     ? "auto"
         : c.init_mode == InitMode::kConfig ? "config"
                                            : "reference")
     << "}\nsolver: {mode: " << c.mode << ", robust_loss: "
     << (o.loss == RobustLoss::kNone    ? "none"
         : o.loss == RobustLoss::kHuber ? "huber"
                                        : "cauchy")
     << ", loss_scale: " << o.loss_scale << ", position_cov_scale: " << o.position_cov_scale
     << ", window_nodes: " << o.window_nodes << ", max_node_interval_s: " << o.max_node_interval_s
     << ", max_imu_gap_s: " << o.max_imu_gap_s
     << ", earth_rotation: " << (o.earth_rotation ? "true" : "false")
     << ", compute_covariance: " << (o.compute_covariance ? "true" : "false") << "}\n";
  os << "coupling: " << (c.coupling == Coupling::kTight ? "tight" : "loose") << "\n";
  if (c.coupling == Coupling::kTight) {
    const TightOptions& t = c.tight;
    os << "gnss: {rover: " << c.gnss.rover_file << ", base: " << c.gnss.base_file
       << ", pl_config: " << c.gnss.pl_config_file << ", max_gps: " << c.gnss.max_gps
       << ", elevation_mask_deg: " << c.gnss.elevation_mask_deg << "}\n"
       << "tight: {clock_white_frequency_m_sqrt_s: " << t.clock_white_frequency_m_sqrt_s
       << ", clock_random_walk_frequency_m_s_sqrt_s: " << t.clock_random_walk_frequency_m_s_sqrt_s
       << ", estimate_pl_bias: " << (t.estimate_pl_bias ? "true" : "false") << ", robust_loss: "
       << (t.loss == RobustLoss::kNone    ? "none"
           : t.loss == RobustLoss::kHuber ? "huber"
                                          : "cauchy")
       << ", loss_scale: " << t.loss_scale << ", doppler: " << (t.use_doppler ? "true" : "false")
       << ", doppler_sigma_m_s: " << t.doppler_sigma_m_s << "}\n";
  }
  return os.str();
}

}  // namespace plnav::fgo
