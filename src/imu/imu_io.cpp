#include "plnav/imu/imu_io.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "imu/imu_table.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"

namespace plnav {

Eigen::Matrix3d rot_body_from_sensor(double roll_deg, double pitch_deg, double yaw_deg) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(yaw_deg * kDegToRad, Vector3d::UnitZ()) *
          AngleAxisd(pitch_deg * kDegToRad, Vector3d::UnitY()) *
          AngleAxisd(roll_deg * kDegToRad, Vector3d::UnitX()))
      .toRotationMatrix();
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

namespace {

void check_columns(const std::string& path, int count, const std::vector<int>& cols) {
  for (const int c : cols)
    if (c < 0 || (count > 0 && c >= count))
      throw InputError(path, 0, fmt::format("IMU reader: column index {} out of range", c));
}

Eigen::Vector3d pick(const std::vector<double>& v, const std::array<int, 3>& c) {
  return Eigen::Vector3d(v[c[0]], v[c[1]], v[c[2]]);
}

}  // namespace

ImuSamples read_imu_csv(const std::string& path, const ImuTableOptions& o) {
  const std::vector<int> cols = {o.time_column,     o.gyro_columns[0],  o.gyro_columns[1],
                                 o.gyro_columns[2], o.accel_columns[0], o.accel_columns[1],
                                 o.accel_columns[2]};
  check_columns(path, o.column_count, cols);
  detail::TableFormat f{o.delimiters,   o.merge_delimiters,
                        o.column_count, *std::max_element(cols.begin(), cols.end()) + 1,
                        o.time_column,  o.time_offset_s,
                        o.max_gap_s,    o.skip_malformed_lines};
  const double accel_scale =
      o.accel_unit == AccelUnit::kStandardGravity ? kStandardGravity_m_s2 : 1.0;
  const double gyro_scale = o.gyro_unit == GyroUnit::kDegPerSecond ? kDegToRad : 1.0;
  ImuSamples out;
  out.report = detail::read_table(path, f, [&](double t, const std::vector<double>& v, long) {
    ImuSample s;
    s.t_s = t;
    s.gyro_rad_s = o.R_body_sensor * (gyro_scale * pick(v, o.gyro_columns));
    s.accel_m_s2 = o.R_body_sensor * (accel_scale * pick(v, o.accel_columns));
    out.samples.push_back(s);
  });
  return out;
}

ImuIncrements read_imu_increments(const std::string& path, const ImuIncrementOptions& o) {
  if (o.column_count != 0 && o.column_count < 7)
    throw InputError(path, 0, "IMU increment reader: needs at least 7 columns");
  detail::TableFormat f{o.delimiters,    o.merge_delimiters, o.column_count,        7, 0,
                        o.time_offset_s, o.max_gap_s,        o.skip_malformed_lines};
  ImuIncrements out;
  bool first = true;
  double t_prev = 0.0;
  out.report = detail::read_table(path, f, [&](double t, const std::vector<double>& v, long) {
    if (!first) {
      ImuIncrement inc;
      inc.t_s = t;
      inc.dt_s = t - t_prev;
      inc.dtheta_rad = o.R_body_sensor * Eigen::Vector3d(v[1], v[2], v[3]);
      inc.dv_m_s = o.R_body_sensor * Eigen::Vector3d(v[4], v[5], v[6]);
      out.increments.push_back(inc);
    }
    first = false;
    t_prev = t;
  });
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
