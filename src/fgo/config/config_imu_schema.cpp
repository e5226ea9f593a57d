// The imu and noise sections of the run-file schema (part of fgo::fuse_schema).
#include <array>
#include <cmath>

#include "config_keys.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/table.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo::fuse_keys {

namespace {

using yaml::between;
using yaml::positive;
namespace iu = imu_units;

/// imu.time_offset_s: beyond +-1e10 s (317 years) no GPS time is meant.
constexpr double kMaxTimeOffset_s = 1e10;

/// A noise density: the SI value within [kMinNoiseDensity, kMaxNoiseDensity] (1e300 made the
/// propagated covariance overflow, 1e-300 its information).
template <double (*to_si)(double)>
schema::Scale density() {
  return {to_si, inverse<to_si>, between(limits::kMinNoiseDensity, limits::kMaxNoiseDensity)};
}

}  // namespace

void imu_section(schema::Visitor& v, FuseConfig& c) {
  ImuTableOptions& o = c.imu_read;
  v.path("file", c.imu_file, "IMU samples (relative to the YAML file)");
  v.custom("format",
           {"", "`plnav_csv`, `rtklibexplorer_sf`, `kf_gins`",
            "preset of the keys below: `plnav_csv` (t, gyro rad/s, accel m/s², docs/imu.md), "
            "`rtklibexplorer_sf`, `kf_gins` (increments; docs/io.md); the imu keys below "
            "override it",
            [&c](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
              c.imu_format = r.choice(n, "format", {"plnav_csv", "rtklibexplorer_sf", "kf_gins"});
              c.imu_read = c.imu_format == "rtklibexplorer_sf"
                               ? ImuTableOptions::rtklibexplorer_sf()
                           : c.imu_format == "kf_gins" ? ImuTableOptions::kf_gins_increments()
                                                       : ImuTableOptions::plnav_csv();
            },
            [&c] { return std::optional<YAML::Node>(YAML::Node(c.imu_format)); }});
  v.vec3("mounting_rpy_deg", c.imu_mounting_rpy_deg, {-360.0, 360.0}, "deg",
         "sensor axes -> FRD body (Z-Y-X, see `rot_body_from_sensor`)");
  v.choice("kind", o.kind,
           {{"rates", ImuDataKind::kRates}, {"increments", ImuDataKind::kIncrements}},
           "`rates`, or `increments` (dθ rad, dv m/s per row); default the format's");
  v.choice("separator", o.separator,
           {{"comma", Separator::kComma},
            {"tab", Separator::kTab},
            {"space", Separator::kSpace},
            {"auto", Separator::kAuto}},
           "field separator (`space`: runs of blanks); default the format's");
  v.integer("column_count", o.column_count, 0, 1000, "",
            "fields per line (0 = at least enough for the columns); default the format's");
  v.custom("columns",
           {"", "0-based integers in [0, 999]",
            "`{time: 0, gyro: [1,2,3], accel: [4,5,6]}` (0-based); default the format's",
            [&o](const yaml::Reader& r, const YAML::Node&, const YAML::Node& cols) {
              if (!cols.IsMap())
                r.fail_key(cols, "columns",
                           "must be a map {time, gyro: [x, y, z], accel: [x, y, z]}");
              const yaml::Reader rc = r.at("columns");
              rc.check_keys(cols, {"time", "gyro", "accel"});
              o.time_column = static_cast<int>(rc.integer(cols, "time", o.time_column, 0, 999));
              for (const char* k : {"gyro", "accel"}) {
                if (!cols[k]) continue;
                const Eigen::VectorXd x = rc.numbers(cols[k], 3, k);
                std::array<int, 3>& dst = k[0] == 'g' ? o.gyro_columns : o.accel_columns;
                for (int i = 0; i < 3; ++i) {
                  if (x[i] < 0 || x[i] > 999 || x[i] != std::floor(x[i]))
                    rc.fail_key(cols[k], k, "column numbers are integers in [0, 999] (0-based)");
                  dst[static_cast<size_t>(i)] = static_cast<int>(x[i]);
                }
              }
            },
            [&o] {
              YAML::Node n(YAML::NodeType::Map);
              n.SetStyle(YAML::EmitterStyle::Flow);
              n["time"] = std::to_string(o.time_column);
              for (const auto& [k, cols] :
                   {std::pair{"gyro", o.gyro_columns}, {"accel", o.accel_columns}}) {
                YAML::Node s(YAML::NodeType::Sequence);
                s.SetStyle(YAML::EmitterStyle::Flow);
                for (int x : cols)
                  s.push_back(std::to_string(x));
                n[k] = s;
              }
              return std::optional<YAML::Node>(n);
            }});
  v.choice("gyro_unit", o.gyro_unit,
           {{"rad_s", GyroUnit::kRadPerSecond}, {"deg_s", GyroUnit::kDegPerSecond}},
           "gyro column unit; default the format's");
  v.choice("accel_unit", o.accel_unit,
           {{"m_s2", AccelUnit::kMetrePerSecond2}, {"g", AccelUnit::kStandardGravity}},
           "accelerometer column unit; default the format's");
  v.choice("time", c.imu_time_utc, {{"gps", false}, {"utc", true}},
           "time scale of the file: `utc` adds GPS-UTC leap seconds at the first sample");
  v.number("time_offset_s", o.time_offset_s, {-kMaxTimeOffset_s, kMaxTimeOffset_s}, "s",
           "added to the file's time (e.g. week·604800 for seconds of week)");
}

void noise_section(schema::Visitor& v, ImuNoise& nz) {
  v.scaled("gyro_arw_deg_sqrt_h", nz.gyro_noise_rad_s_sqrt_hz,
           density<iu::rad_s_sqrt_hz_from_deg_sqrt_h>(), positive(), "deg/sqrt(h)",
           "gyro white noise; every density within [1e-15, 1e3] in SI (docs/limits.md)");
  v.scaled("accel_vrw_m_s_sqrt_h", nz.accel_noise_m_s2_sqrt_hz,
           density<iu::m_s2_sqrt_hz_from_m_s_sqrt_h>(), positive(), "m/s/sqrt(h)",
           "accel white noise");
  v.scaled("gyro_bias_rw_deg_h_sqrt_h", nz.gyro_bias_rw_rad_s2_sqrt_hz,
           density<iu::rad_s2_sqrt_hz_from_deg_h_sqrt_h>(), positive(), "deg/h/sqrt(h)",
           "gyro bias random walk");
  v.scaled("accel_bias_rw_mg_sqrt_h", nz.accel_bias_rw_m_s3_sqrt_hz,
           density<iu::m_s3_sqrt_hz_from_mg_sqrt_h>(), positive(), "mg/sqrt(h)",
           "accel bias random walk");
}

}  // namespace plnav::fgo::fuse_keys
