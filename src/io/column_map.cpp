// The column-mapped position table (PositionLayout): numbers in stated columns, in a stated
// frame and time scale, with or without a header line. docs/io.md "Column map".

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "formats.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/text.hpp"
#include "plnav/io/positions.hpp"

namespace plnav::io_detail {

namespace {

bool line_has_number(std::string_view line, Separator s) {
  double x = 0.0;
  for (std::string_view f : split_fields(line, s))
    if (parse_double(f, x) == FieldStatus::kOk) return true;
  return false;
}

/// The map of a layout with a frame but no columns: time (or week, tow), then 3 coordinates.
PositionColumns default_columns(const PositionLayout& l) {
  PositionColumns c;
  if (l.time == PositionTimeScale::kGpsWeekTow) {
    c.week = 0, c.time = 1;
    c.position = {2, 3, 4};
  }
  return c;
}

}  // namespace

FileKind detect_kind(const TextLines& t, const PositionLayout& l) {
  if (l.columns) return FileKind::kMapped;
  if (l.frame == PositionFrame::kFromHeader) {
    const FileKind k = detect_kind(t, l.names);
    if (l.time != PositionTimeScale::kAuto && k != FileKind::kPlainCsv)
      throw InputError(
          t.path, 0,
          fmt::format("{} {} is for a plain table of positions; this file is a {} "
                      "(its time scale is read from its content: drop {})",
                      l.names.time, position_time_name(l.time),
                      k == FileKind::kRtklibPos ? "RTKLIB .pos" : "plnav CSV", l.names.time));
    return k;
  }
  const std::string_view first = trim(t.lines[first_content_line(t)]);
  if (first[0] != '%' && line_has_number(first, detect_separator(first))) return FileKind::kMapped;
  FileKind k = FileKind::kMapped;
  try {
    k = detect_kind(t, l.names);
  } catch (const InputError&) {  // a first line of unknown names: a header above mapped data
    return FileKind::kMapped;
  }
  const size_t hi = first_content_line(t);
  if (k == FileKind::kPlainCsv &&
      plain_position_columns(
          TableHeader(t.path, static_cast<long>(hi) + 1, t.lines[hi], Separator::kAuto))
              .frame == PositionFrame::kFromHeader)
    return FileKind::kMapped;  // time names but no position names: the default map
  if (k != FileKind::kPlainCsv)
    throw InputError(
        t.path, 0,
        fmt::format("{} {} is for a plain table of positions; this file is a {} (its "
                    "format is read from its content: drop {})",
                    l.names.format, position_frame_name(l.frame),
                    k == FileKind::kRtklibPos ? "RTKLIB .pos" : "plnav CSV", l.names.format));
  return k;
}

void apply_time_offset(std::vector<FileEpoch>& ep, const PositionLayout& l) {
  if (l.time_offset_s == 0.0) return;
  for (FileEpoch& e : ep)
    e.time = e.time + l.time_offset_s;
}

std::vector<FileEpoch> parse_mapped_table(const TextLines& t, ParseStats& st,
                                          const PositionLayout& l,
                                          const std::optional<Llh>& origin) {
  validate_layout(l);
  const PositionColumns c = l.columns ? *l.columns : default_columns(l);
  const size_t hi = first_content_line(t);
  const Separator sep =
      l.separator == Separator::kAuto ? detect_separator(t.lines[hi]) : l.separator;
  int needed = std::max({c.time, c.week, c.position[0], c.position[1], c.position[2], c.sigma[0],
                         c.sigma[1], c.sigma[2]}) +
               1;
  const bool local = l.frame == PositionFrame::kEnu || l.frame == PositionFrame::kNed;
  LocalOrigin lo;
  if (local)
    lo = local_origin(t.path, 0, origin, l.frame == PositionFrame::kEnu ? "ENU" : "NED", l.names);
  std::vector<FileEpoch> out;
  TimeOrder order;
  for (size_t i = hi; i < t.lines.size(); ++i) {
    if (is_comment_line(t.lines[i])) continue;
    const std::string_view line = trim(t.lines[i]);
    const long ln = static_cast<long>(i) + 1;
    if (i == hi && l.header == HeaderMode::kAuto && !line_has_number(line, sep)) continue;
    ++st.data_lines;
    const std::vector<std::string_view> f = split_fields(line, sep);
    if (f.size() < static_cast<size_t>(needed))
      throw InputError(
          t.path, ln,
          column_count_message(line, sep, static_cast<size_t>(needed), f.size(), true) +
              fmt::format(" ({} names column {}, 0-based)", l.names.columns, needed - 1));
    auto num = [&](int col, const char* what) {
      double v = 0.0;
      if (parse_double(f[static_cast<size_t>(col)], v) != FieldStatus::kOk)
        throw InputError(t.path, ln,
                         fmt::format("column {} ({}): '{}' is not a finite number", col, what,
                                     quote_field(f[static_cast<size_t>(col)])));
      return v;
    };
    FileEpoch e;
    e.line = ln;
    const double tv = num(c.time, "time");
    switch (l.time) {
      case PositionTimeScale::kGpsWeekTow:
        e.time = week_tow_time(t.path, ln, num(c.week, "GPS week"), tv);
        break;
      case PositionTimeScale::kUnixUtc:
        // Before 1980-01-06 or after year ~2200 is a unit or column error, not a recording.
        if (!(tv >= 315964800.0 && tv < 7.3e9))
          throw InputError(t.path, ln,
                           fmt::format("Unix time {} s is not between 1980 and 2200 ({} "
                                       "unix_utc_s: seconds since 1970-01-01 UTC)",
                                       format_number(tv), l.names.time));
        e.time = gps_time_from_unix_utc(tv);
        break;
      default:
        if (!(tv >= 0.0 && tv < 7.0e9))
          throw InputError(t.path, ln,
                           fmt::format("GPS time {} s is not between 1980 and 2200 (GPS seconds "
                                       "since 1980-01-06; other scales: {})",
                                       format_number(tv), l.names.time));
        e.time = GpsTime::from_seconds(tv);
    }
    order.check(t.path, ln, e.time);
    const Eigen::Vector3d a(num(c.position[0], "position"), num(c.position[1], "position"),
                            num(c.position[2], "position"));
    Eigen::Vector3d p_enu_m = a;  // local frames: ENU coordinates
    switch (l.frame) {
      case PositionFrame::kEcef:
        e.p_ecef_m = a;
        break;
      case PositionFrame::kLlh:
        if (std::abs(a[0]) > limits::kMaxAbsLatitude_deg ||
            std::abs(a[1]) > limits::kMaxAbsLongitude_deg)
          throw InputError(t.path, ln, "latitude/longitude out of range");
        e.p_ecef_m = ecef_from_llh(Llh{a[0], a[1], a[2]});
        break;
      case PositionFrame::kNed:  // (n, e, d) -> (e, n, u)
        p_enu_m = Eigen::Vector3d(a[1], a[0], -a[2]);
        [[fallthrough]];
      default:
        e.p_ecef_m = lo.p_ecef_m + lo.R_ecef_enu * p_enu_m;
    }
    check_position(t.path, ln, e.p_ecef_m);
    if (c.sigma[0] >= 0) {
      const Eigen::Vector3d s(num(c.sigma[0], "sigma"), num(c.sigma[1], "sigma"),
                              num(c.sigma[2], "sigma"));
      if (!(s.minCoeff() > 0.0)) throw InputError(t.path, ln, "sigmas must be > 0");
      if (l.frame == PositionFrame::kEcef) {
        e.cov_ecef_m2 = s.cwiseAbs2().asDiagonal();
      } else {  // ENU / LLH: east, north, up; NED: north, east, down
        const Eigen::Vector3d s_enu =
            l.frame == PositionFrame::kNed ? Eigen::Vector3d(s[1], s[0], s[2]) : s;
        e.cov_ecef_m2 = cov_ecef_from_enu(s_enu.cwiseAbs2().asDiagonal(), e.p_ecef_m);
      }
      check_covariance(t.path, ln, e.cov_ecef_m2);
      e.std_enu_m = cov_enu_from_ecef(e.cov_ecef_m2, e.p_ecef_m).diagonal().cwiseSqrt();
      e.has_cov = e.has_std = true;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace plnav::io_detail
