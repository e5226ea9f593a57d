#include "imu/imu_table.hpp"

#include <fstream>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/text.hpp"

namespace plnav::detail {

namespace {

/// Parses every field; returns an empty string on success, else why the line is malformed.
std::string parse_fields(std::string_view line, const TableFormat& f, std::vector<double>& out) {
  const std::vector<std::string_view> fields = split(line, f.delimiters, f.merge_delimiters);
  const int n = static_cast<int>(fields.size());
  if ((f.column_count > 0 && n != f.column_count) || n < f.min_columns) {
    return f.column_count > 0
               ? fmt::format("expected {} columns, found {}", f.column_count, n)
               : fmt::format("expected at least {} columns, found {}", f.min_columns, n);
  }
  out.resize(n);
  for (int i = 0; i < n; ++i) {
    const FieldStatus st = parse_double(fields[i], out[i]);
    if (st == FieldStatus::kBlank) return fmt::format("column {} is blank", i + 1);
    if (st == FieldStatus::kInvalid)
      return fmt::format("column {} is not a finite number: '{}'", i + 1, trim(fields[i]));
  }
  return {};
}

bool has_number(std::string_view line, const TableFormat& f) {
  double x = 0.0;
  for (const std::string_view field : split(line, f.delimiters, f.merge_delimiters))
    if (parse_double(field, x) == FieldStatus::kOk) return true;
  return false;
}

}  // namespace

ImuReadReport read_table(const std::string& path, const TableFormat& f,
                         const std::function<void(double, const std::vector<double>&, long)>& row) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  ImuReadReport rep;
  std::string raw;
  std::vector<double> values;
  long line_no = 0, data_lines = 0;
  bool have_prev = false;
  double t_prev = 0.0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') {
      ++rep.comment_lines;
      continue;
    }
    const std::string why = parse_fields(line, f, values);
    if (!why.empty()) {
      // A header: only the first non-comment line, and only if none of its fields is a number
      // (a data line with one typo is an error, not a header).
      if (data_lines == 0 && rep.header_lines == 0 && !has_number(line, f)) {
        rep.header_lines = 1;
        continue;
      }
      if (f.skip_malformed_lines) {
        if (rep.skipped_lines++ == 0) rep.first_skipped_line = line_no;
        continue;
      }
      throw InputError(path, line_no, why);
    }
    ++data_lines;
    const double t = values[f.time_column] + f.time_offset_s;
    if (have_prev) {
      if (t == t_prev)
        throw InputError(path, line_no,
                         fmt::format("duplicate time {:.6f} s", values[f.time_column]));
      if (t < t_prev)
        throw InputError(path, line_no, fmt::format("time goes backwards by {:.6f} s", t_prev - t));
      if (f.max_gap_s > 0.0 && t - t_prev > f.max_gap_s) rep.gaps.push_back({t_prev, t, line_no});
    }
    have_prev = true;
    t_prev = t;
    row(t, values, line_no);
  }
  if (in.bad()) throw InputError(path, line_no, "read error");
  // Refused here, with the file named, rather than later as a bare "no IMU samples".
  if (data_lines == 0)
    throw InputError(path, 0,
                     line_no == 0 ? std::string("no IMU data: the file is empty")
                                  : fmt::format("no IMU data lines in {} line(s) ({} header, {} "
                                                "comment or blank, {} malformed and skipped)",
                                                line_no, rep.header_lines, rep.comment_lines,
                                                rep.skipped_lines));
  return rep;
}

}  // namespace plnav::detail
