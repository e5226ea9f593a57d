#include "plnav/imu/imu_io.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <system_error>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/rotation.hpp"

namespace plnav {

Eigen::Matrix3d rot_body_from_sensor(double roll_deg, double pitch_deg, double yaw_deg) {
  return rotation_from_rpy_deg({roll_deg, pitch_deg, yaw_deg});
}

ImuTableOptions ImuTableOptions::rtklibexplorer_sf() {
  ImuTableOptions o;
  o.column_count = 11;
  o.accel_columns = {1, 2, 3};
  o.gyro_columns = {4, 5, 6};
  o.time_offset_s = -315964800.0;  // 1970-01-01 -> 1980-01-06, both in GPST (no leap seconds)
  o.accel_unit = AccelUnit::kStandardGravity;
  o.gyro_unit = GyroUnit::kRadPerSecond;
  return o;
}

ImuTableOptions ImuTableOptions::kf_gins_increments() {
  ImuTableOptions o;
  o.separator = Separator::kSpace;
  o.kind = ImuDataKind::kIncrements;
  return o;
}

namespace {

void check_columns(const std::string& path, int count, const std::vector<int>& cols) {
  for (const int c : cols)
    if (c < 0 || (count > 0 && c >= count))
      throw InputError(path, 0, fmt::format("IMU reader: column index {} out of range", c));
}

Eigen::Vector3d pick(const std::vector<double>& v, const std::array<int, 3>& c) {
  return Eigen::Vector3d(v[c[0]], v[c[1]], v[c[2]]);
}

ImuReadReport to_report(const NumericTableReport& r) {
  return {r.gaps, r.header_lines, r.comment_lines, r.skipped_lines, r.first_skipped_line};
}

/// Plausibility of one sample's (mean) rates, after unit conversion: a 1e200 rad/s gyro or a
/// 1e10 m/s^2 accel value is a unit or column error, refused before it reaches a solver. The
/// message's magnitude is the overflow-safe stableNorm (norm() printed 1e200 as |inf|).
void check_rates(const std::string& path, long line, const Eigen::Vector3d& gyro_rad_s,
                 const Eigen::Vector3d& accel_m_s2, const char* what) {
  if (!gyro_rad_s.allFinite() || !(gyro_rad_s.norm() <= limits::kMaxGyro_rad_s))
    throw InputError(path, line,
                     fmt::format("{}angular rate |{:.6g}| rad/s exceeds the limit {} rad/s (a unit "
                                 "or column error? see gyro_unit / the column map)",
                                 what, gyro_rad_s.stableNorm(), limits::kMaxGyro_rad_s));
  if (!accel_m_s2.allFinite() || !(accel_m_s2.norm() <= limits::kMaxAccel_m_s2))
    throw InputError(path, line,
                     fmt::format("{}specific force |{:.6g}| m/s^2 exceeds the limit {} m/s^2 (a "
                                 "unit or column error? see accel_unit / the column map)",
                                 what, accel_m_s2.stableNorm(), limits::kMaxAccel_m_s2));
}

double accel_scale_of(AccelUnit u) {
  return u == AccelUnit::kStandardGravity ? kStandardGravity_m_s2 : 1.0;
}
double gyro_scale_of(GyroUnit u) {
  return u == GyroUnit::kDegPerSecond ? kDegToRad : 1.0;
}

/// Expected number of samples of an IMU text file from its size and the data lines of its first
/// 64 KiB (blank and '#' comment lines, which the reader skips, are not counted), plus 1/16 for
/// lines longer than those: an IMU log's data lines are all about as long, so one allocation
/// holds every sample instead of the vector doubling ~20 times and copying (and page-faulting)
/// the samples of a 1 h 200 Hz file ~twice over. Capped at size / kMinDataLine_bytes (no file
/// holds more rows than that). 0 when the size is unknown or the head holds no data line; a
/// wrong guess only costs speed (read_imu_csv then grows the vector).
size_t expected_line_count(const std::string& path) {
  // The shortest data row: 7 one-digit fields, 6 separators and a newline.
  constexpr size_t kMinDataLine_bytes = 14;
  std::error_code ec;
  const auto size_bytes = std::filesystem::file_size(path, ec);
  if (ec || size_bytes == 0) return 0;
  std::ifstream in(path, std::ios::binary);
  char head[1 << 16];
  in.read(head, sizeof head);
  const auto got = static_cast<size_t>(in.gcount());
  size_t data_lines = 0, data_bytes = 0;
  for (size_t at = 0; at < got;) {
    const char* nl = static_cast<const char*>(std::memchr(head + at, '\n', got - at));
    if (!nl) break;  // a partial last line: not counted
    const size_t end = static_cast<size_t>(nl - head) + 1;
    size_t k = at;
    while (k < end && (head[k] == ' ' || head[k] == '\t' || head[k] == '\r'))
      ++k;
    if (head[k] != '\n' && head[k] != '#') {
      ++data_lines;
      data_bytes += end - at;
    }
    at = end;
  }
  if (data_lines == 0) return 0;
  const double per_byte = static_cast<double>(data_lines) / static_cast<double>(data_bytes);
  const auto n = static_cast<size_t>(per_byte * static_cast<double>(size_bytes));
  return std::min(n + n / 16 + 1, static_cast<size_t>(size_bytes / kMinDataLine_bytes) + 1);
}

ImuSamples read_increment_table(const std::string& path, const ImuTableOptions& o) {
  ImuIncrementOptions io;
  io.separator = o.separator;
  io.column_count = o.column_count;
  io.time_offset_s = o.time_offset_s;
  io.R_body_sensor = o.R_body_sensor;
  io.max_gap_s = o.max_gap_s;
  io.skip_malformed_lines = o.skip_malformed_lines;
  io.time_column = o.time_column;
  io.dtheta_columns = o.gyro_columns;
  io.dv_columns = o.accel_columns;
  io.dtheta_scale = gyro_scale_of(o.gyro_unit);
  io.dv_scale = accel_scale_of(o.accel_unit);
  ImuIncrements inc = read_imu_increments(path, io);
  return {rates_from_increments(inc.increments), inc.report};
}

}  // namespace

ImuSamples read_imu_csv(const std::string& path, const ImuTableOptions& o) {
  const std::vector<int> cols = {o.time_column,     o.gyro_columns[0],  o.gyro_columns[1],
                                 o.gyro_columns[2], o.accel_columns[0], o.accel_columns[1],
                                 o.accel_columns[2]};
  check_columns(path, o.column_count, cols);
  if (o.kind == ImuDataKind::kIncrements) return read_increment_table(path, o);
  NumericTableFormat f;
  f.separator = o.separator;
  f.column_count = o.column_count;
  f.min_columns = *std::max_element(cols.begin(), cols.end()) + 1;
  f.time_column = o.time_column;
  f.time_offset_s = o.time_offset_s;
  f.max_gap_s = o.max_gap_s;
  f.skip_malformed_lines = o.skip_malformed_lines;
  f.content_name = "IMU data";
  const double accel_scale = accel_scale_of(o.accel_unit);
  const double gyro_scale = gyro_scale_of(o.gyro_unit);
  ImuSamples out;
  // Best effort: a guess the machine cannot hold (a huge file of mostly comments, say) is
  // dropped, and the vector grows as the rows are read.
  try {
    out.samples.reserve(expected_line_count(path));
  } catch (const std::bad_alloc&) {
  } catch (const std::length_error&) {
  }
  out.report =
      to_report(read_numeric_table(path, f, [&](double t, const std::vector<double>& v, long line) {
        ImuSample s;
        s.t_s = t;
        s.gyro_rad_s = o.R_body_sensor * (gyro_scale * pick(v, o.gyro_columns));
        s.accel_m_s2 = o.R_body_sensor * (accel_scale * pick(v, o.accel_columns));
        check_rates(path, line, s.gyro_rad_s, s.accel_m_s2, "");
        out.samples.push_back(s);
      }));
  return out;
}

ImuIncrements read_imu_increments(const std::string& path, const ImuIncrementOptions& o) {
  const std::vector<int> cols = {o.time_column,       o.dtheta_columns[0], o.dtheta_columns[1],
                                 o.dtheta_columns[2], o.dv_columns[0],     o.dv_columns[1],
                                 o.dv_columns[2]};
  check_columns(path, o.column_count, cols);
  const int min_cols = *std::max_element(cols.begin(), cols.end()) + 1;
  if (o.column_count != 0 && o.column_count < min_cols)
    throw InputError(path, 0,
                     fmt::format("IMU increment reader: needs at least {} columns", min_cols));
  NumericTableFormat f;
  f.separator = o.separator;
  f.column_count = o.column_count;
  f.min_columns = min_cols;
  f.time_column = o.time_column;
  f.time_offset_s = o.time_offset_s;
  f.max_gap_s = o.max_gap_s;
  f.skip_malformed_lines = o.skip_malformed_lines;
  f.content_name = "IMU data";
  ImuIncrements out;
  bool first = true;
  double t_prev = 0.0;
  out.report =
      to_report(read_numeric_table(path, f, [&](double t, const std::vector<double>& v, long line) {
        if (!first) {
          ImuIncrement inc;
          inc.t_s = t;
          inc.dt_s = t - t_prev;
          inc.dtheta_rad = o.R_body_sensor * (o.dtheta_scale * pick(v, o.dtheta_columns));
          inc.dv_m_s = o.R_body_sensor * (o.dv_scale * pick(v, o.dv_columns));
          check_rates(path, line, inc.dtheta_rad / inc.dt_s, inc.dv_m_s / inc.dt_s,
                      "increment: mean ");
          out.increments.push_back(inc);
        }
        first = false;
        t_prev = t;
      }));
  if (out.increments.empty())
    throw InputError(path, 0,
                     "one data line only: increments need at least 2 (the first line gives only "
                     "the start time)");
  return out;
}

std::vector<ImuSample> rates_from_increments(const std::vector<ImuIncrement>& increments) {
  std::vector<ImuSample> out;
  out.reserve(increments.size());
  for (const ImuIncrement& inc : increments) {
    ImuSample s;
    s.t_s = inc.t_s - 0.5 * inc.dt_s;
    s.gyro_rad_s = inc.dtheta_rad / inc.dt_s;
    s.accel_m_s2 = inc.dv_m_s / inc.dt_s;
    out.push_back(s);
  }
  return out;
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::unique_ptr<std::FILE, FileCloser> open_for_writing(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "w"));
  if (!f) throw InputError(path, 0, "cannot open file for writing");
  return f;
}

void finish(std::unique_ptr<std::FILE, FileCloser> f, const std::string& path) {
  if (std::ferror(f.get()) || std::fclose(f.release()) != 0)
    throw InputError(path, 0, "write error");
}

}  // namespace

void write_imu_csv(const std::string& path, const std::vector<ImuSample>& samples) {
  auto f = open_for_writing(path);
  fmt::print(f.get(),
             "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2\n");
  for (const ImuSample& s : samples) {
    const auto& g = s.gyro_rad_s;
    const auto& a = s.accel_m_s2;
    fmt::print(f.get(), "{},{},{},{},{},{},{}\n", s.t_s, g.x(), g.y(), g.z(), a.x(), a.y(), a.z());
  }
  finish(std::move(f), path);
}

void write_imu_increments(const std::string& path, const std::vector<ImuIncrement>& increments,
                          double time_offset_s) {
  auto f = open_for_writing(path);
  for (const ImuIncrement& s : increments) {
    const auto& th = s.dtheta_rad;
    const auto& dv = s.dv_m_s;
    fmt::print(f.get(), "{} {} {} {} {} {} {}\n", s.t_s - time_offset_s, th.x(), th.y(), th.z(),
               dv.x(), dv.y(), dv.z());
  }
  finish(std::move(f), path);
}

}  // namespace plnav
