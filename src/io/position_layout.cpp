// Position layouts (column map, time scale, frame): the option parsers, their validation, the
// time-span messages, and the hint that a file without a recognised header gets. docs/io.md.

#include "plnav/io/position_layout.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "formats.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/text.hpp"
#include "plnav/io/positions.hpp"

namespace plnav {

namespace {

/// 1970-01-01 00:00:00 to 1980-01-06 00:00:00 in whole days (3657 d), as POSIX counts them.
constexpr double kUnixToGpsEpoch_s = 315964800.0;
/// Largest 0-based column a map may name (a typo such as 1000 is a mistake, not a file).
constexpr int kMaxColumn = 999;
/// Largest |time_offset_s| (as imu.time_offset_s): ~317 years.
constexpr double kMaxTimeOffset_s = 1e10;

}  // namespace

std::optional<PositionFrame> parse_position_frame(std::string_view s) {
  if (s == "enu") return PositionFrame::kEnu;
  if (s == "ned") return PositionFrame::kNed;
  if (s == "ecef") return PositionFrame::kEcef;
  if (s == "llh") return PositionFrame::kLlh;
  return std::nullopt;
}

const char* position_frame_name(PositionFrame f) {
  switch (f) {
    case PositionFrame::kEcef:
      return "ecef";
    case PositionFrame::kLlh:
      return "llh";
    case PositionFrame::kEnu:
      return "enu";
    case PositionFrame::kNed:
      return "ned";
    default:
      return "header";
  }
}

std::optional<PositionTimeScale> parse_position_time(std::string_view s) {
  if (s == "auto") return PositionTimeScale::kAuto;
  if (s == "gps_s") return PositionTimeScale::kGpsSeconds;
  if (s == "week_tow") return PositionTimeScale::kGpsWeekTow;
  if (s == "unix_utc_s") return PositionTimeScale::kUnixUtc;
  return std::nullopt;
}

const char* position_time_name(PositionTimeScale t) {
  switch (t) {
    case PositionTimeScale::kGpsSeconds:
      return "gps_s";
    case PositionTimeScale::kGpsWeekTow:
      return "week_tow";
    case PositionTimeScale::kUnixUtc:
      return "unix_utc_s";
    default:
      return "auto";
  }
}

PositionColumns parse_position_columns_list(std::string_view text, PositionTimeScale time,
                                            const std::string& option) {
  const bool week = time == PositionTimeScale::kGpsWeekTow;
  const size_t n_time = week ? 2 : 1;
  const std::string form = week ? "WEEK,TOW,P1,P2,P3[,S1,S2,S3]" : "TIME,P1,P2,P3[,S1,S2,S3]";
  const std::vector<std::string_view> f = split_fields(text, Separator::kComma);
  if (f.size() != n_time + 3 && f.size() != n_time + 6)
    throw InputError(fmt::format("{}: '{}' has {} columns; give {} (0-based column numbers{})",
                                 option, quote_field(text), f.size(), form,
                                 week ? "" : "; week and tow: set the time scale week_tow first"));
  std::vector<int> v;
  for (std::string_view s : f) {
    long c = 0;
    if (parse_int(s, c) != FieldStatus::kOk || c < 0 || c > kMaxColumn)
      throw InputError(fmt::format("{}: '{}' is not a column number in [0, {}] (0-based)", option,
                                   quote_field(s), kMaxColumn));
    v.push_back(static_cast<int>(c));
  }
  PositionColumns c;
  c.week = week ? v[0] : -1;
  c.time = v[n_time - 1];
  for (size_t k = 0; k < 3; ++k)
    c.position[k] = v[n_time + k];
  if (v.size() == n_time + 6)
    for (size_t k = 0; k < 3; ++k)
      c.sigma[k] = v[n_time + 3 + k];
  return c;
}

void validate_layout(const PositionLayout& l) {
  const LayoutOptionNames& nm = l.names;
  if (!std::isfinite(l.time_offset_s) || std::abs(l.time_offset_s) > kMaxTimeOffset_s)
    throw InputError(fmt::format("{}: {} s is outside +-{:g} s", nm.time_offset,
                                 format_number(l.time_offset_s), kMaxTimeOffset_s));
  if (!l.columns) return;
  const PositionColumns& c = *l.columns;
  if (l.frame == PositionFrame::kFromHeader)
    throw InputError(fmt::format("{} needs the frame of the coordinates: {} enu, ned, ecef or llh",
                                 nm.columns, nm.format));
  const bool week = l.time == PositionTimeScale::kGpsWeekTow;
  if (week != (c.week >= 0))
    throw InputError(week
                         ? fmt::format("{} week_tow needs a week column in {}", nm.time, nm.columns)
                         : fmt::format("{}: a week column needs {} week_tow", nm.columns, nm.time));
  std::vector<int> all{c.time, c.position[0], c.position[1], c.position[2]};
  if (week) all.push_back(c.week);
  const int n_sigma =
      static_cast<int>(std::count_if(c.sigma.begin(), c.sigma.end(), [](int s) { return s >= 0; }));
  if (n_sigma != 0 && n_sigma != 3)
    throw InputError(fmt::format("{}: give three sigma columns or none", nm.columns));
  if (n_sigma == 3) all.insert(all.end(), c.sigma.begin(), c.sigma.end());
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i] < 0 || all[i] > kMaxColumn)
      throw InputError(
          fmt::format("{}: column {} is not in [0, {}] (0-based)", nm.columns, all[i], kMaxColumn));
    for (size_t j = 0; j < i; ++j)
      if (all[i] == all[j])
        throw InputError(fmt::format("{}: column {} is named twice", nm.columns, all[i]));
  }
}

GpsTime gps_time_from_unix_utc(double unix_s) {
  const GpsTime utc_reading = GpsTime::from_seconds(unix_s - kUnixToGpsEpoch_s);
  return utc_reading + gps_minus_utc_s(utc_reading);
}

std::string describe_time_span(const GpsTime& first, const GpsTime& last) {
  return fmt::format("GPS s {:.3f} .. {:.3f} ({} .. {} GPST)", first.seconds(), last.seconds(),
                     first.to_string(3), last.to_string(3));
}

void require_time_overlap(const std::string& a_name, const GpsTime& a_first, const GpsTime& a_last,
                          const std::string& b_name, const GpsTime& b_first, const GpsTime& b_last,
                          long count_inside, long min_inside, const std::string& hint) {
  if (count_inside >= min_inside) return;
  const double off = b_first - a_first;
  throw InputError(fmt::format(
      "{} of the {} epochs lie in the {} span (at least {} needed): {} {}; {} {} ({} starts "
      "{:.3f} s = {:.3f} days {} {}: a time-scale or offset error?). {}",
      count_inside, b_name, a_name, min_inside, a_name, describe_time_span(a_first, a_last), b_name,
      describe_time_span(b_first, b_last), b_name, std::abs(off), std::abs(off) / 86400.0,
      off < 0 ? "before" : "after", a_name, hint));
}

namespace io_detail {

LocalOrigin local_origin(const std::string& path, long line, const std::optional<Llh>& origin,
                         const char* frame, const LayoutOptionNames& names) {
  if (!origin)
    throw InputError(path, line,
                     fmt::format("local {} positions need the origin's latitude, longitude and "
                                 "height: give {}",
                                 frame, names.origin));
  const Llh& o = *origin;
  if (std::abs(o.lat_deg) > limits::kMaxAbsLatitude_deg ||
      std::abs(o.lon_deg) > limits::kMaxAbsLongitude_deg || !std::isfinite(o.h_m))
    throw InputError(
        path, line,
        fmt::format("local origin ({}): latitude/longitude out of range", names.origin));
  LocalOrigin lo;
  lo.p_ecef_m = ecef_from_llh(o);
  check_position(path, line, lo.p_ecef_m);
  lo.R_ecef_enu = rot_enu_from_ecef(o).transpose();
  return lo;
}

std::string missing_header_message(const TextLines& t, size_t i, const LayoutOptionNames& nm) {
  const std::string& l = t.lines[i];
  const Separator sep = detect_separator(l);
  const size_t n = split_fields(l, sep).size();
  const std::string s = sep == Separator::kComma ? "," : " ";
  std::string extra;
  for (size_t k = 4; k < n; ++k)
    extra += fmt::format("{}col{}", s, k + 1);
  std::string msg =
      "missing header: not a plnav CSV (ls, trajectory, truth), a plain position CSV with gps_s "
      "or week,tow columns, or an RTKLIB .pos. ";
  if (n >= 4)
    msg += fmt::format(
        "A first line that would work for this {}-column line: '{}' (GPS seconds, ECEF m) or "
        "'{}' (local ENU m, with {}); ",
        n, fmt::format("gps_s{0}x_m{0}y_m{0}z_m{1}", s, extra),
        fmt::format("gps_s{0}e_m{0}n_m{0}u_m{1}", s, extra), nm.origin);
  else
    msg += fmt::format("The line has {} field(s): a position line needs a time and 3 coordinates. ",
                       n);
  msg += fmt::format(
      "or, with no header, a column map: {} {} (0-based), {} enu|ned|ecef|llh, {} "
      "gps_s|week_tow|unix_utc_s (docs/io.md \"Column map\")",
      nm.columns, nm.columns_example, nm.format, nm.time);
  return msg;
}

}  // namespace io_detail

}  // namespace plnav
