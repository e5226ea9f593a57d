#include "plnav/fgo/config.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo {

namespace {

using yaml::between;
using yaml::nonneg;
using yaml::positive;
using yaml::Range;
using yaml::Reader;
using yaml::zero_or;

/// Range of solver.position_cov_scale (FgoOptions::validate's upper limit); below 1e-6 a fix
/// would claim a millionth of its stated variance (1e-300 overflowed the weights).
constexpr double kMinPositionCovScale = 1e-6;
constexpr double kMaxPositionCovScale = 1e6;
/// Range of the robust-loss scales (in sigmas) and of tight.pseudorange_sigma_scale: a loss
/// scale below 1e-3 sigma treats every residual as an outlier; a sigma scale below 1e-3 claims
/// a thousandth of the class's code sigma (1e-300 made Ceres' first evaluation fail).
constexpr double kMinSigmaScale = 1e-3;
constexpr double kMaxSigmaScale = 1e6;

/// A file key: relative names are taken relative to the YAML file.
std::string path_key(const Reader& r, const YAML::Node& map, const std::string& key) {
  const std::string p = r.string(map, key, "");
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  return (std::filesystem::path(r.file()).parent_path() / p).string();
}

RobustLoss loss_of(const Reader& r, const YAML::Node& n, const char* key, RobustLoss def) {
  if (!n[key]) return def;
  const std::string l = r.choice(n[key], key, {"none", "huber", "cauchy"});
  return l == "none" ? RobustLoss::kNone : l == "huber" ? RobustLoss::kHuber : RobustLoss::kCauchy;
}

/// lat deg, lon deg, ellipsoidal height m within limits.hpp (a latitude beyond 90 deg aborted
/// Ceres, a height of 1e9 m made the initial state meaningless).
Eigen::Vector3d llh_key(const Reader& r, const YAML::Node& map, const std::string& key,
                        const Eigen::Vector3d& def) {
  const YAML::Node n = map[key];
  if (!n) return def;
  const Eigen::Vector3d v = r.vec3(n, key);
  if (std::abs(v.x()) > limits::kMaxAbsLatitude_deg)
    r.fail_key(n, key, fmt::format("latitude {:g} deg is outside [-90, 90] deg", v.x()));
  if (std::abs(v.y()) > limits::kMaxAbsLongitude_deg)
    r.fail_key(n, key, fmt::format("longitude {:g} deg is outside [-360, 360] deg", v.y()));
  if (v.z() < limits::kMinHeight_m || v.z() > limits::kMaxHeight_m)
    r.fail_key(n, key,
               fmt::format("height {:g} m is outside [{:g}, {:g}] m (docs/limits.md)", v.z(),
                           limits::kMinHeight_m, limits::kMaxHeight_m));
  return v;
}

void parse_gnss(const Reader& r, const YAML::Node& n, GnssInputs& g) {
  // receiver_class and base_receiver_class were applied first (receiver_classes).
  r.check_keys(n, {"rover", "base", "nav", "pl_config", "base_llh_deg_m", "code", "max_gps",
                   "elevation_mask_deg", "pls", "sat_sigma_a_m", "sat_sigma_b_m", "pl_sigma_m",
                   "receiver_class", "base_receiver_class"});
  g.rover_file = path_key(r, n, "rover");
  g.base_file = path_key(r, n, "base");
  g.pl_config_file = path_key(r, n, "pl_config");
  if (const YAML::Node nav = n["nav"]) {
    g.nav_files.clear();
    if (nav.IsSequence()) {
      for (size_t i = 0; i < nav.size(); ++i) {
        YAML::Node one(YAML::NodeType::Map);
        one["nav"] = nav[i];
        g.nav_files.push_back(path_key(r, one, "nav"));
      }
    } else {
      g.nav_files.push_back(path_key(r, n, "nav"));
    }
  }
  if (n["base_llh_deg_m"]) {
    g.base_llh_deg_m = llh_key(r, n, "base_llh_deg_m", g.base_llh_deg_m);
    g.has_base_llh = true;
    g.base_llh_line = r.key_line(n, "base_llh_deg_m");
  }
  g.code = r.string(n, "code", g.code);
  // Checked here, so the message names gnss.code and its line (it read "--code: ..." before).
  if (const YAML::Node code = n["code"]) {
    try {
      (void)parse_code_list(g.code, r.path_of("code"));
    } catch (const InputError& e) {
      r.fail(code, e.what());
    }
  }
  g.max_gps = static_cast<int>(r.integer(n, "max_gps", g.max_gps, 0, 32));
  g.elevation_mask_deg =
      r.number(n, "elevation_mask_deg", g.elevation_mask_deg, {-90.0, 89.999}, "deg");
  if (const YAML::Node p = n["pls"]) {
    if (p.IsScalar() && p.Scalar() == "all") {
      g.all_pls = true;
    } else if (p.IsSequence()) {
      g.all_pls = false;
      g.pls.clear();
      for (const auto& id : p)
        g.pls.push_back(r.text(id, "pls"));
    } else {
      r.fail_key(p, "pls", "expected a list of PL ids, e.g. [PL01, PL02], or all");
    }
  }
  const Range sigma = zero_or(limits::kMinRangeSigma_m, limits::kMaxPseudorangeSigma_m);
  g.sat_sigma_a_m = r.number(n, "sat_sigma_a_m", g.sat_sigma_a_m, sigma, "m");
  g.sat_sigma_b_m = r.number(n, "sat_sigma_b_m", g.sat_sigma_b_m, sigma, "m");
  if (!(g.sat_sigma_a_m + g.sat_sigma_b_m > 0.0))
    r.fail(n, r.path_of("sat_sigma_a_m") + ", sat_sigma_b_m: must not both be 0");
  g.pl_sigma_m = r.number(n, "pl_sigma_m", g.pl_sigma_m,
                          between(limits::kMinRangeSigma_m, limits::kMaxPseudorangeSigma_m), "m");
}

/// gnss.receiver_class / gnss.base_receiver_class (the base defaults to the rover's class):
/// their defaults go into c before any other key is read, so explicit keys override them.
void receiver_classes(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  if (!n.IsMap() || (!n["receiver_class"] && !n["base_receiver_class"])) return;
  const std::string rover = receiver_class_key(r, n, "receiver_class", c.gnss.receiver_class);
  const std::string base = receiver_class_key(
      r, n, "base_receiver_class", n["receiver_class"] ? rover : c.gnss.base_receiver_class);
  apply_receiver_classes(receiver_pair_defaults(receiver_class(rover), receiver_class(base)), c);
}

void parse_tight(const Reader& r, const YAML::Node& n, TightOptions& t) {
  r.check_keys(n, {"clock_white_frequency_m_sqrt_s", "clock_random_walk_frequency_m_s_sqrt_s",
                   "prior_clock_m", "prior_clock_drift_m_s", "estimate_pl_bias",
                   "pl_bias_rw_m_sqrt_s", "prior_pl_bias_m", "robust_loss", "loss_scale", "doppler",
                   "doppler_sigma_m_s", "pseudorange_sigma_scale", "clock_jumps"});
  const Range density = between(limits::kMinNoiseDensity, limits::kMaxNoiseDensity);
  const Range range_sigma = between(limits::kMinRangeSigma_m, limits::kMaxClockBias_m);
  t.clock_white_frequency_m_sqrt_s = r.number(
      n, "clock_white_frequency_m_sqrt_s", t.clock_white_frequency_m_sqrt_s, density, "m/sqrt(s)");
  t.clock_random_walk_frequency_m_s_sqrt_s =
      r.number(n, "clock_random_walk_frequency_m_s_sqrt_s",
               t.clock_random_walk_frequency_m_s_sqrt_s, density, "m/s/sqrt(s)");
  t.prior_clock_m = r.number(n, "prior_clock_m", t.prior_clock_m, range_sigma, "m");
  t.prior_clock_drift_m_s =
      r.number(n, "prior_clock_drift_m_s", t.prior_clock_drift_m_s,
               between(limits::kMinVelocitySigma_m_s, limits::kMaxClockDrift_m_s), "m/s");
  t.estimate_pl_bias = r.boolean(n, "estimate_pl_bias", t.estimate_pl_bias);
  t.pl_bias_rw_m_sqrt_s =
      r.number(n, "pl_bias_rw_m_sqrt_s", t.pl_bias_rw_m_sqrt_s, density, "m/sqrt(s)");
  t.prior_pl_bias_m = r.number(n, "prior_pl_bias_m", t.prior_pl_bias_m, range_sigma, "m");
  t.loss = loss_of(r, n, "robust_loss", t.loss);
  t.loss_scale =
      r.number(n, "loss_scale", t.loss_scale, between(kMinSigmaScale, kMaxSigmaScale), "sigma");
  t.use_doppler = r.boolean(n, "doppler", t.use_doppler);
  t.doppler_sigma_m_s =
      r.number(n, "doppler_sigma_m_s", t.doppler_sigma_m_s,
               between(limits::kMinVelocitySigma_m_s, limits::kMaxSpeed_m_s), "m/s");
  t.pseudorange_sigma_scale = r.number(n, "pseudorange_sigma_scale", t.pseudorange_sigma_scale,
                                       between(kMinSigmaScale, kMaxSigmaScale), "");
  if (n["clock_jumps"])
    t.clock_jumps = r.choice(n["clock_jumps"], "clock_jumps", {"repair", "off"}) == "off"
                        ? ClockJumps::kOff
                        : ClockJumps::kRepair;
}

/// A noise density in its data-sheet unit, converted to SI once; the SI value must lie in
/// [limits::kMinNoiseDensity, kMaxNoiseDensity] (1e300 made the propagated covariance
/// overflow, 1e-300 its information).
void density_key(const Reader& r, const YAML::Node& n, const char* key, double (*to_si)(double),
                 double& si) {
  const YAML::Node v = n[key];
  if (!v) return;
  const double x = r.number(v, key, positive(), "");
  if (!(to_si(x) <= limits::kMaxNoiseDensity) || !(to_si(x) >= limits::kMinNoiseDensity))
    r.fail_key(v, key,
               fmt::format("{:g} is {:g} in SI units, outside the plausible [{:g}, {:g}] "
                           "(docs/limits.md)",
                           x, to_si(x), limits::kMinNoiseDensity, limits::kMaxNoiseDensity));
  si = to_si(x);
}

void parse_noise(const Reader& r, const YAML::Node& n, ImuNoise& nz) {
  r.check_keys(n, {"gyro_arw_deg_sqrt_h", "accel_vrw_m_s_sqrt_h", "gyro_bias_rw_deg_h_sqrt_h",
                   "accel_bias_rw_mg_sqrt_h"});
  // A key absent from the section keeps the default's (SI) value exactly.
  density_key(r, n, "gyro_arw_deg_sqrt_h", imu_units::rad_s_sqrt_hz_from_deg_sqrt_h,
              nz.gyro_noise_rad_s_sqrt_hz);
  density_key(r, n, "accel_vrw_m_s_sqrt_h", imu_units::m_s2_sqrt_hz_from_m_s_sqrt_h,
              nz.accel_noise_m_s2_sqrt_hz);
  density_key(r, n, "gyro_bias_rw_deg_h_sqrt_h", imu_units::rad_s2_sqrt_hz_from_deg_h_sqrt_h,
              nz.gyro_bias_rw_rad_s2_sqrt_hz);
  density_key(r, n, "accel_bias_rw_mg_sqrt_h", imu_units::m_s3_sqrt_hz_from_mg_sqrt_h,
              nz.accel_bias_rw_m_s3_sqrt_hz);
}

std::vector<int> int_list(const Reader& r, const YAML::Node& map, const std::string& key) {
  std::vector<int> out;
  const YAML::Node n = map[key];
  if (!n) return out;
  if (!n.IsSequence()) r.fail_key(n, key, "must be a list of integers, e.g. [1, 2]");
  for (const YAML::Node& v : n)
    out.push_back(static_cast<int>(r.integer(v, key, -1000000, 1000000)));
  return out;
}

/// positions.withhold: [{start_s, duration_s}, ...], spans after the first position epoch.
std::vector<WithholdSpan> withhold_key(const Reader& r, const YAML::Node& map) {
  std::vector<WithholdSpan> out;
  const YAML::Node n = map["withhold"];
  if (!n) return out;
  if (!n.IsSequence()) r.fail_key(n, "withhold", "must be a list of {start_s, duration_s} maps");
  const Reader w = r.at("withhold");
  for (const YAML::Node& e : n) {
    if (!e.IsMap()) w.fail_key(e, "withhold", "each entry must be a map {start_s, duration_s}");
    w.check_keys(e, {"start_s", "duration_s"});
    WithholdSpan span;
    span.start_s =
        w.number(w.require(e, "start_s"), "start_s", nonneg(limits::kMaxDuration_s), "s");
    span.duration_s =
        w.number(w.require(e, "duration_s"), "duration_s", positive(limits::kMaxDuration_s), "s");
    out.push_back(span);
  }
  return out;
}

void parse_positions(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  r.check_keys(n, {"file", "sigma_h_m", "sigma_u_m", "format", "keep_quality", "skip_quality",
                   "origin_llh", "chi2_flagged", "max_pdop", "withhold", "start_s", "end_s"});
  c.positions_file = path_key(r, n, "file");
  PositionReadOptions& po = c.positions_read;
  const std::string f =
      r.choice(n, "format", "auto", {"auto", "plnav_ls", "rtklib_pos", "plain_csv"});
  po.format = f == "plnav_ls"     ? PositionFormat::kPlnavLs
              : f == "rtklib_pos" ? PositionFormat::kRtklibPos
              : f == "plain_csv"  ? PositionFormat::kPlainCsv
                                  : PositionFormat::kAuto;
  po.keep_quality = int_list(r, n, "keep_quality");
  po.skip_quality = int_list(r, n, "skip_quality");
  if (n["origin_llh"]) {
    const Eigen::Vector3d o = llh_key(r, n, "origin_llh", Eigen::Vector3d::Zero());
    po.local_origin = Llh{o.x(), o.y(), o.z()};
  }
  // The one meaning of a chi2-flagged LS epoch (plnav/io/flagged_epochs.hpp, docs/io.md).
  po.chi2_flagged = read_flagged_epochs_key(r, n, "chi2_flagged", po.chi2_flagged);
  po.max_pdop = r.number(n, "max_pdop", po.max_pdop, nonneg(), "");  // 0: no limit
  c.withhold = withhold_key(r, n);
  c.positions_start_s =
      r.number(n, "start_s", c.positions_start_s, nonneg(limits::kMaxDuration_s), "s");
  c.positions_end_s = r.number(n, "end_s", c.positions_end_s, nonneg(limits::kMaxDuration_s), "s");
  if (c.positions_end_s > 0.0 && c.positions_end_s <= c.positions_start_s)
    r.fail_key(n["end_s"], "end_s", "must be after start_s (0 = to the end of the file)");
  // 0 = from the file; otherwise a sigma a fix can state (limits.hpp).
  const Range sigma = nonneg(limits::kMaxPositionSigma_m);
  c.positions_sigma_h_m = r.number(n, "sigma_h_m", 0.0, sigma, "m");
  c.positions_sigma_u_m = r.number(n, "sigma_u_m", 0.0, sigma, "m");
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
  po.sigma_override_h_m = c.positions_sigma_h_m;
  po.sigma_override_u_m =
      c.positions_sigma_u_m > 0.0 ? c.positions_sigma_u_m : c.positions_sigma_h_m;
}

/// The imu section: a format preset, then per-key overrides of it (docs/io.md "IMU files").
void parse_imu(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  r.check_keys(n, {"file", "format", "mounting_rpy_deg", "kind", "separator", "columns",
                   "column_count", "gyro_unit", "accel_unit", "time", "time_offset_s"});
  c.imu_file = path_key(r, n, "file");
  c.imu_format = r.choice(n, "format", c.imu_format, {"plnav_csv", "rtklibexplorer_sf", "kf_gins"});
  ImuTableOptions& o = c.imu_read;
  o = c.imu_format == "rtklibexplorer_sf" ? ImuTableOptions::rtklibexplorer_sf()
      : c.imu_format == "kf_gins"         ? ImuTableOptions::kf_gins_increments()
                                          : ImuTableOptions::plnav_csv();
  c.imu_mounting_rpy_deg =
      r.vec3(n, "mounting_rpy_deg", c.imu_mounting_rpy_deg, {-360.0, 360.0}, "deg");
  if (n["kind"])
    o.kind = r.choice(n["kind"], "kind", {"rates", "increments"}) == "increments"
                 ? ImuDataKind::kIncrements
                 : ImuDataKind::kRates;
  if (const YAML::Node sep = n["separator"]) {
    const std::string v = r.choice(sep, "separator", {"comma", "tab", "space", "auto"});
    o.separator = *parse_separator(v);
  }
  o.column_count = static_cast<int>(r.integer(n, "column_count", o.column_count, 0, 1000));
  if (const YAML::Node cols = n["columns"]) {
    const Reader rc = r.at("columns");
    if (!cols.IsMap())
      r.fail_key(cols, "columns", "must be a map {time, gyro: [x, y, z], accel: [x, y, z]}");
    rc.check_keys(cols, {"time", "gyro", "accel"});
    o.time_column = static_cast<int>(rc.integer(cols, "time", o.time_column, 0, 999));
    for (const char* k : {"gyro", "accel"}) {
      if (!cols[k]) continue;
      const Eigen::VectorXd v = rc.numbers(cols[k], 3, k);
      std::array<int, 3>& dst = k[0] == 'g' ? o.gyro_columns : o.accel_columns;
      for (int i = 0; i < 3; ++i) {
        if (v[i] < 0 || v[i] > 999 || v[i] != std::floor(v[i]))
          rc.fail_key(cols[k], k, "column numbers are integers in [0, 999] (0-based)");
        dst[static_cast<size_t>(i)] = static_cast<int>(v[i]);
      }
    }
  }
  if (n["gyro_unit"])
    o.gyro_unit = r.choice(n["gyro_unit"], "gyro_unit", {"rad_s", "deg_s"}) == "deg_s"
                      ? GyroUnit::kDegPerSecond
                      : GyroUnit::kRadPerSecond;
  if (n["accel_unit"])
    o.accel_unit = r.choice(n["accel_unit"], "accel_unit", {"m_s2", "g"}) == "g"
                       ? AccelUnit::kStandardGravity
                       : AccelUnit::kMetrePerSecond2;
  if (n["time"]) c.imu_time_utc = r.choice(n["time"], "time", {"gps", "utc"}) == "utc";
  o.time_offset_s = r.number(n, "time_offset_s", o.time_offset_s, {-1e10, 1e10}, "s");
  o.R_body_sensor = rot_body_from_sensor(c.imu_mounting_rpy_deg.x(), c.imu_mounting_rpy_deg.y(),
                                         c.imu_mounting_rpy_deg.z());
}

void parse_output(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  r.check_keys(n, {"imu_rate", "at", "fixed_lag"});
  c.output_imu_rate = r.boolean(n, "imu_rate", c.output_imu_rate);
  if (const YAML::Node at = n["at"]) {
    const std::string v = r.string(at, "at");
    if (v == "nodes")
      c.output_at = OutputAt::kNodes;
    else if (v == "positions")
      c.output_at = OutputAt::kPositions;
    else if (v == "imu")
      c.output_at = OutputAt::kImu;
    else {
      c.output_at = OutputAt::kFile;
      c.output_at_file = path_key(r, n, "at");
    }
    if (c.output_at == OutputAt::kImu) c.output_imu_rate = true;
  }
  if (n["fixed_lag"]) {
    const std::string v = r.choice(n["fixed_lag"], "fixed_lag", {"causal", "lagged", "both"});
    c.output_fixed_lag = v == "lagged" ? FixedLagOutput::kLagged
                         : v == "both" ? FixedLagOutput::kBoth
                                       : FixedLagOutput::kCausal;
  }
}

/// Smallest prior bias sigmas: 1e-6 deg/h and 1e-6 mg, far below the bias stability of any
/// strategic-grade gyro (~1e-4 deg/h) or accelerometer (~1e-3 mg).
constexpr double kMinGyroBiasSigma_deg_h = 1e-6;
constexpr double kMinAccelBiasSigma_mg = 1e-6;

void parse_prior(const Reader& r, const YAML::Node& n, PriorSigmas& p) {
  r.check_keys(n, {"position_m", "velocity_m_s", "roll_pitch_deg", "yaw_deg", "gyro_bias_deg_h",
                   "accel_bias_mg"});
  // Absent keys keep the defaults (defaults.hpp-style documented constants: FuseDefaults).
  p.position_m = r.number(n, "position_m", p.position_m,
                          between(limits::kMinPositionSigma_m, limits::kMaxPositionSigma_m), "m");
  p.velocity_m_s = r.number(n, "velocity_m_s", p.velocity_m_s,
                            between(limits::kMinVelocitySigma_m_s, limits::kMaxSpeed_m_s), "m/s");
  if (n["roll_pitch_deg"])
    p.roll_pitch_rad = r.number(n["roll_pitch_deg"], "roll_pitch_deg",
                                between(limits::kMinAngleSigma_deg, 180.0), "deg") *
                       kDegToRad;
  if (n["yaw_deg"])
    p.yaw_rad =
        r.number(n["yaw_deg"], "yaw_deg", between(limits::kMinAngleSigma_deg, 360.0), "deg") *
        kDegToRad;
  if (n["gyro_bias_deg_h"])
    p.gyro_bias_rad_s = imu_units::rad_s_from_deg_h(r.number(
        n["gyro_bias_deg_h"], "gyro_bias_deg_h",
        between(kMinGyroBiasSigma_deg_h, limits::kMaxGyro_rad_s * kRadToDeg * 3600.0), "deg/h"));
  if (n["accel_bias_mg"])
    p.accel_bias_m_s2 = imu_units::m_s2_from_mg(r.number(
        n["accel_bias_mg"], "accel_bias_mg",
        between(kMinAccelBiasSigma_mg, limits::kMaxAccel_m_s2 / imu_units::m_s2_from_mg(1.0)),
        "mg"));
}

/// Smallest standstill thresholds (std of the IMU over the static window): 1e-6 m/s^2 and
/// 1e-9 rad/s, below the quantisation of any navigation IMU, so a quiet IMU can pass them.
constexpr double kMinStandstillAccelStd_m_s2 = 1e-6;
constexpr double kMinStandstillGyroStd_rad_s = 1e-9;

void parse_init(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  r.check_keys(
      n, {"mode", "llh_deg_m", "velocity_ned_m_s", "rpy_deg", "reference_file", "static_window_s",
          "min_displacement_m", "standstill_accel_std_m_s2", "standstill_gyro_std_rad_s",
          "fit_window_s", "max_tilt_deg", "heading_deg"});  // NEW KEY (issue 19): heading_deg
  const std::string m = r.choice(n, "mode", "auto", {"auto", "config", "reference"});
  c.init_mode = m == "auto"     ? InitMode::kAuto
                : m == "config" ? InitMode::kConfig
                                : InitMode::kReference;
  c.init_llh = llh_key(r, n, "llh_deg_m", c.init_llh);
  c.init_llh_given = static_cast<bool>(n["llh_deg_m"]);  // NEW (issue 19): config w/o llh
  c.init_vel_ned_m_s = r.vec3(n, "velocity_ned_m_s", c.init_vel_ned_m_s,
                              {-limits::kMaxSpeed_m_s, limits::kMaxSpeed_m_s}, "m/s");
  c.init_rpy_deg = r.vec3(n, "rpy_deg", c.init_rpy_deg, {-360.0, 360.0}, "deg");
  c.reference_file = path_key(r, n, "reference_file");
  // A window below 1 ms holds no IMU sample; 1e-300 s made the quiet-time loop of
  // initial_state step ~6e300 times (limits::kMinWindow_s).
  const Range window = between(limits::kMinWindow_s, limits::kMaxDuration_s);
  c.auto_init.static_window_s =
      r.number(n, "static_window_s", c.auto_init.static_window_s, window, "s");
  c.auto_init.min_displacement_m = r.number(n, "min_displacement_m", c.auto_init.min_displacement_m,
                                            positive(limits::kMaxInitOffset_m), "m");
  AutoInitOptions& ai = c.auto_init;
  ai.standstill_accel_std_m_s2 =
      r.number(n, "standstill_accel_std_m_s2", ai.standstill_accel_std_m_s2,
               between(kMinStandstillAccelStd_m_s2, 100.0), "m/s^2");
  ai.standstill_gyro_std_rad_s =
      r.number(n, "standstill_gyro_std_rad_s", ai.standstill_gyro_std_rad_s,
               between(kMinStandstillGyroStd_rad_s, 10.0), "rad/s");
  ai.fit_window_s =
      r.number(n, "fit_window_s", ai.fit_window_s, between(limits::kMinWindow_s, 3600.0), "s");
  ai.max_tilt_deg = r.number(n, "max_tilt_deg", ai.max_tilt_deg, positive(180.0), "deg");
  // NEW KEY (issue 19): init.heading_deg, deg from north, [-360, 360], default none (loose).
  if (n["heading_deg"]) ai.heading_deg = r.number(n, "heading_deg", 0.0, between(-360, 360), "deg");
  if (c.init_mode == InitMode::kReference && c.reference_file.empty())
    r.fail(n, "init.mode reference needs init.reference_file");
}

/// solver.position_whitening: {tau_s, interval_s}. The fixes' errors as a first-order
/// Gauss-Markov process (correlation time tau_s, fixes every interval_s): consecutive errors are
/// AR(1) with rho = exp(-interval_s / tau_s), and the mean of N >> tau/interval of them has the
/// variance sigma^2 / N * (1 + rho) / (1 - rho). White position factors claim sigma^2 / N, so the
/// covariances are inflated by that factor (position_whitening_scale): as if only
/// N (1 - rho) / (1 + rho) fixes were independent. Returns the effective position_cov_scale.
double whitening_scale(const Reader& r, const YAML::Node& n) {
  if (!n.IsMap()) r.fail_key(n, "position_whitening", "must be a map {tau_s, interval_s}");
  const Reader w = r.at("position_whitening");
  w.check_keys(n, {"tau_s", "interval_s"});
  const double tau_s = w.number(w.require(n, "tau_s"), "tau_s",
                                between(limits::kMinWindow_s, limits::kMaxDuration_s), "s");
  const double dt_s = w.number(w.require(n, "interval_s"), "interval_s",
                               {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s");
  const double scale = position_whitening_scale(tau_s, dt_s);
  if (!(scale <= kMaxPositionCovScale))
    w.fail_key(n, "tau_s",
               fmt::format("tau_s / interval_s = {:g} inflates the covariances by {:g}, above "
                           "the {:g} position_cov_scale allows",
                           tau_s / dt_s, scale, kMaxPositionCovScale));
  return scale;
}

void parse_solver(const Reader& r, const YAML::Node& n, FuseConfig& c) {
  r.check_keys(n, {"mode", "robust_loss", "loss_scale", "position_cov_scale", "position_whitening",
                   "window_nodes", "window_iterations", "max_node_interval_s", "max_imu_gap_s",
                   "max_imu_gap_error_s", "earth_rotation", "max_iterations", "compute_covariance",
                   "gate_sigma", "gate_accel_sigma_m_s2", "warm_start_chunk_s", "keep_imu_samples",
                   "build_threads", "warm_start_max_iterations"});
  FgoOptions& o = c.fgo;
  o.gate_sigma = r.number(n, "gate_sigma", o.gate_sigma, nonneg(1e6), "sigma");
  o.gate_accel_sigma_m_s2 = r.number(n, "gate_accel_sigma_m_s2", o.gate_accel_sigma_m_s2,
                                     positive(limits::kMaxAccel_m_s2), "m/s^2");
  c.mode = r.choice(n, "mode", c.mode, {"batch", "fixed-lag"});
  o.loss = loss_of(r, n, "robust_loss", o.loss);
  o.loss_scale =
      r.number(n, "loss_scale", o.loss_scale, between(kMinSigmaScale, kMaxSigmaScale), "sigma");
  o.position_cov_scale = r.number(n, "position_cov_scale", o.position_cov_scale,
                                  between(kMinPositionCovScale, kMaxPositionCovScale), "");
  // The whitening model sets the scale itself: both keys in one section would be ambiguous.
  if (const YAML::Node w = n["position_whitening"]) {
    if (n["position_cov_scale"])
      r.fail_key(w, "position_whitening",
                 "sets position_cov_scale itself: give position_cov_scale or "
                 "position_whitening, not both");
    o.position_cov_scale = whitening_scale(r, w);
  }
  o.window_nodes = static_cast<int>(r.integer(n, "window_nodes", o.window_nodes, 2, 100000));
  o.window_iterations =
      static_cast<int>(r.integer(n, "window_iterations", o.window_iterations, 1, 10000));
  // Below kMinNodeInterval_s the node count explodes (1e-9 s asked for GBs of nodes).
  o.max_node_interval_s = r.number(n, "max_node_interval_s", o.max_node_interval_s,
                                   {limits::kMinNodeInterval_s, limits::kMaxDuration_s}, "s");
  o.max_imu_gap_s = r.number(n, "max_imu_gap_s", o.max_imu_gap_s,
                             between(limits::kMinWindow_s, limits::kMaxDuration_s), "s");
  o.max_imu_gap_error_s = r.number(n, "max_imu_gap_error_s", o.max_imu_gap_error_s,
                                   between(limits::kMinWindow_s, limits::kMaxDuration_s), "s");
  o.earth_rotation = r.boolean(n, "earth_rotation", o.earth_rotation);
  o.max_iterations = static_cast<int>(r.integer(n, "max_iterations", o.max_iterations, 1, 100000));
  o.compute_covariance = r.boolean(n, "compute_covariance", o.compute_covariance);
  // Batch scale (docs/fgo.md "Batch scale"); the defaults are FgoOptions'.
  // 0: off; else at least 1 s (a chunk holds a few fixes; 1e-300 s would loop per chunk).
  o.warm_start_chunk_s = r.number(n, "warm_start_chunk_s", o.warm_start_chunk_s,
                                  zero_or(1.0, limits::kMaxDuration_s), "s");
  o.warm_start_max_iterations = static_cast<int>(
      r.integer(n, "warm_start_max_iterations", o.warm_start_max_iterations, 1, 100000));
  o.keep_imu_samples = r.boolean(n, "keep_imu_samples", o.keep_imu_samples);
  o.build_threads = static_cast<int>(
      r.integer(n, "build_threads", o.build_threads, 0, FgoOptions::kMaxBuildThreads));  // 0: all
}

}  // namespace

double position_whitening_scale(double tau_s, double interval_s) {
  return ar1_variance_factor(tau_s, interval_s);
}

void apply_receiver_classes(const ReceiverPairDefaults& d, FuseConfig& c) {
  c.gnss.receiver_class = d.rover_class;
  c.gnss.base_receiver_class = d.base_class;
  c.gnss.sat_sigma_a_m = d.sat_sigma_a_m;
  c.gnss.sat_sigma_b_m = d.sat_sigma_b_m;
  c.gnss.pl_sigma_m = d.pl_sigma_m;
  c.tight.doppler_sigma_m_s = d.sd_doppler_sigma_m_s;
  c.tight.clock_white_frequency_m_sqrt_s = d.sd_clock_white_frequency_m_sqrt_s;
  c.tight.clock_random_walk_frequency_m_s_sqrt_s = d.sd_clock_random_walk_frequency_m_s_sqrt_s;
  c.tight.pseudorange_sigma_scale = d.pseudorange_sigma_scale;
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
  const Reader top(file, key_prefix);
  FuseConfig c = defaults;
  if (!root || root.IsNull()) throw InputError(file, 0, "empty configuration");
  top.check_keys(root, {"imu", "noise", "lever_arm_frd_m", "positions", "prior", "init", "solver",
                        "output", "coupling", "gnss", "tight"});
  const YAML::Node& croot = root;  // const access: a missing key gives an undefined node
  if (const YAML::Node n = croot["gnss"]) receiver_classes(top.at("gnss"), n, c);
  if (const YAML::Node n = croot["imu"]) parse_imu(top.at("imu"), n, c);
  if (const YAML::Node n = croot["noise"]) parse_noise(top.at("noise"), n, c.fgo.noise);
  c.fgo.lever_arm_frd_m = top.vec3(croot, "lever_arm_frd_m", c.fgo.lever_arm_frd_m,
                                   {-limits::kMaxLeverArm_m, limits::kMaxLeverArm_m}, "m");
  if (const YAML::Node n = croot["positions"]) parse_positions(top.at("positions"), n, c);
  if (const YAML::Node n = croot["prior"]) parse_prior(top.at("prior"), n, c.fgo.prior);
  if (const YAML::Node n = croot["init"]) parse_init(top.at("init"), n, c);
  if (const YAML::Node n = croot["solver"]) parse_solver(top.at("solver"), n, c);
  if (croot["coupling"]) {
    const std::string v = top.choice(croot["coupling"], "coupling", {"loose", "tight"});
    c.coupling = v == "tight" ? Coupling::kTight : Coupling::kLoose;
  }
  if (const YAML::Node n = croot["gnss"]) parse_gnss(top.at("gnss"), n, c.gnss);
  if (const YAML::Node n = croot["tight"]) parse_tight(top.at("tight"), n, c.tight);
  if (const YAML::Node n = croot["output"]) parse_output(top.at("output"), n, c);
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
     << ", sigma_u_m: " << c.positions_sigma_u_m
     << ", chi2_flagged: " << to_string(c.positions_read.chi2_flagged)
     << ", max_pdop: " << c.positions_read.max_pdop << "}\n"
     << "prior: {position_m: " << o.prior.position_m << ", velocity_m_s: " << o.prior.velocity_m_s
     << ", roll_pitch_deg: " << o.prior.roll_pitch_rad * kRadToDeg
     << ", yaw_deg: " << o.prior.yaw_rad * kRadToDeg
     << ", gyro_bias_deg_h: " << o.prior.gyro_bias_rad_s / imu_units::rad_s_from_deg_h(1.0)
     << ", accel_bias_mg: " << o.prior.accel_bias_m_s2 / imu_units::m_s2_from_mg(1.0) << "}\n"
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
     << ", compute_covariance: " << (o.compute_covariance ? "true" : "false")
     << ", warm_start_chunk_s: " << o.warm_start_chunk_s
     << ", warm_start_max_iterations: " << o.warm_start_max_iterations
     << ", keep_imu_samples: " << (o.keep_imu_samples ? "true" : "false")
     << ", build_threads: " << o.build_threads << "}\n";
  os << "coupling: " << (c.coupling == Coupling::kTight ? "tight" : "loose") << "\n";
  if (c.coupling == Coupling::kTight) {
    const TightOptions& t = c.tight;
    os << "gnss: {rover: " << c.gnss.rover_file << ", base: " << c.gnss.base_file
       << ", pl_config: " << c.gnss.pl_config_file << ", max_gps: " << c.gnss.max_gps
       << ", elevation_mask_deg: " << c.gnss.elevation_mask_deg
       << ", receiver_class: " << c.gnss.receiver_class
       << ", base_receiver_class: " << c.gnss.base_receiver_class
       << ", sat_sigma_a_m: " << c.gnss.sat_sigma_a_m << ", sat_sigma_b_m: " << c.gnss.sat_sigma_b_m
       << ", pl_sigma_m: " << c.gnss.pl_sigma_m << "}\n"
       << "tight: {clock_white_frequency_m_sqrt_s: " << t.clock_white_frequency_m_sqrt_s
       << ", clock_random_walk_frequency_m_s_sqrt_s: " << t.clock_random_walk_frequency_m_s_sqrt_s
       << ", estimate_pl_bias: " << (t.estimate_pl_bias ? "true" : "false") << ", robust_loss: "
       << (t.loss == RobustLoss::kNone    ? "none"
           : t.loss == RobustLoss::kHuber ? "huber"
                                          : "cauchy")
       << ", loss_scale: " << t.loss_scale << ", doppler: " << (t.use_doppler ? "true" : "false")
       << ", doppler_sigma_m_s: " << t.doppler_sigma_m_s
       << ", pseudorange_sigma_scale: " << t.pseudorange_sigma_scale
       << ", clock_jumps: " << (t.clock_jumps == ClockJumps::kOff ? "off" : "repair") << "}\n";
  }
  return os.str();
}

}  // namespace plnav::fgo
