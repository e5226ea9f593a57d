#pragma once
/// @file imu_table.hpp
/// Line-by-line reading of numeric IMU tables with time checks (private to plnav_imu).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "plnav/imu/imu_io.hpp"

namespace plnav::detail {

struct TableFormat {
  std::string delimiters;
  bool merge_delimiters = false;
  int column_count = 0;  ///< 0 = at least min_columns
  int min_columns = 0;
  int time_column = 0;
  double time_offset_s = 0.0;
  double max_gap_s = 0.0;
  bool skip_malformed_lines = false;
};

/// Reads every data line of path, parses all its fields as numbers, checks the time column
/// (strictly increasing, gaps reported) and calls row(t_gps_s, fields, line) for each row.
/// A file without a single data line (empty, header or comments only, every line skipped) is
/// an InputError naming the file.
ImuReadReport read_table(const std::string& path, const TableFormat& fmt,
                         const std::function<void(double, const std::vector<double>&, long)>& row);

}  // namespace plnav::detail
