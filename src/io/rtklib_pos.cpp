// RTKLIB .pos reader (solution format of rnx2rtkp / rtkpost, RTKLIB 2.4.x and demo5).
// Data line: time (2 tokens: "YYYY/MM/DD hh:mm:ss.sss" GPST, or "week tow"), then
//   llh form: lat(deg) lon(deg) h(m) Q ns sdn sde sdu sdne sdeu sdun [age ratio [vn ve vu sdvn..]]
//   xyz form: x y z (m) Q ns sdx sdy sdz sdxy sdyz sdzx [age ratio [vx vy vz sdvx..]]
// Velocities (RTKLIB's outvel option) are found by the names of the column-title line
// (vn(m/s) ve(m/s) vu(m/s): north, east, UP; vx(m/s) vy(m/s) vz(m/s): ECEF), never by a count.
// RTKLIB writes off-diagonal terms as sqvar(c) = sign(c)*sqrt(|c|) (solution.c, outpos/outecef),
// so the covariance is c = sign(s)*s^2; the diagonal columns are plain standard deviations.

#include <cmath>

#include <fmt/format.h>

#include "formats.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/text.hpp"
#include "plnav/io/positions.hpp"

namespace plnav::io_detail {

namespace {

enum class PosForm { kUnknown, kLlh, kXyz };

struct PosHeader {
  PosForm form = PosForm::kUnknown;
  bool utc = false;     ///< Time column in UTC (rnx2rtkp -u); converted with gps_minus_utc_s.
  long title_line = 0;  ///< 1-based line of the column-title comment; 0: none.
  /// Data fields a line has by the title (its names + 1: the time name covers 2 fields).
  size_t fields = 0;
  /// Data field index of the three velocity columns (vn ve vu or vx vy vz); -1: none named.
  int vel[3] = {-1, -1, -1};
};

// The data field of each velocity column the title names; InputError for a partial set.
void find_velocity_columns(const TextLines& t, long ln, const std::vector<std::string_view>& names,
                           PosHeader& h) {
  static const char* const kLlh[3] = {"vn(m/s)", "ve(m/s)", "vu(m/s)"};
  static const char* const kXyz[3] = {"vx(m/s)", "vy(m/s)", "vz(m/s)"};
  const char* const* want = h.form == PosForm::kLlh ? kLlh : kXyz;
  int found = 0;
  for (int k = 0; k < 3; ++k)
    for (size_t i = 1; i < names.size(); ++i)
      if (names[i] == want[k]) {
        h.vel[k] = static_cast<int>(i) + 1;  // names[0] is the 2-field time
        ++found;
      }
  if (found != 0 && found != 3)
    throw InputError(t.path, ln,
                     fmt::format("the column titles name {} of the velocity columns {} {} {}",
                                 found, want[0], want[1], want[2]));
}

// Reads the % comment block: the column-title line tells the form and the time system.
PosHeader parse_pos_comments(const TextLines& t) {
  PosHeader h;
  for (size_t i = 0; i < t.lines.size(); ++i) {
    const std::string& l = t.lines[i];
    if (l.empty() || l[0] != '%') continue;
    const std::string s = lower(l);
    const bool title = s.find("latitude") != std::string::npos ||
                       s.find("x-ecef") != std::string::npos ||
                       s.find("baseline") != std::string::npos;
    if (!title) continue;
    const long ln = static_cast<long>(i) + 1;
    h.utc = s.find("utc") != std::string::npos;
    if (s.find("gpst") == std::string::npos && !h.utc)
      throw InputError(t.path, ln,
                       "only GPST or UTC time is supported (set RTKLIB's time system to GPST or "
                       "UTC; JST and local time are not)");
    if (s.find("baseline") != std::string::npos)
      throw InputError(t.path, ln, "ENU-baseline .pos form is not supported (use llh or xyz)");
    if (s.find("latitude(d'") != std::string::npos)
      throw InputError(t.path, ln, "lat/lon in d'\" form is not supported (use decimal degrees)");
    h.form = s.find("latitude") != std::string::npos ? PosForm::kLlh : PosForm::kXyz;
    const std::vector<std::string_view> names = split(std::string_view(s).substr(1), " \t", true);
    h.title_line = ln;
    h.fields = names.size() + 1;
    // A later title line replaces an earlier one entirely: velocity columns included (the
    // fuzzer's second title without them read past the line's numbers).
    h.vel[0] = h.vel[1] = h.vel[2] = -1;
    find_velocity_columns(t, ln, names, h);
  }
  return h;
}

double field(const TextLines& t, long ln, std::string_view s, const char* what) {
  double v = 0.0;
  if (parse_double(s, v) != FieldStatus::kOk)
    throw InputError(t.path, ln, fmt::format("{}: '{}' is not a finite number", what, s));
  return v;
}

/// The line's own time text, as the file has it: "2022/01/01 00:00:01.000".
std::string time_text(std::string_view a, std::string_view b) {
  return fmt::format("{} {}", a, b);
}

GpsTime parse_time(const TextLines& t, long ln, std::string_view a, std::string_view b, bool utc) {
  if (a.find('/') != std::string_view::npos) {
    const auto d = split(a, "/", false);
    const auto c = split(b, ":", false);
    long y = 0, mo = 0, dd = 0, hh = 0, mi = 0;
    double sec = 0.0;
    if (d.size() != 3 || c.size() != 3 || parse_int(d[0], y) != FieldStatus::kOk ||
        parse_int(d[1], mo) != FieldStatus::kOk || parse_int(d[2], dd) != FieldStatus::kOk ||
        parse_int(c[0], hh) != FieldStatus::kOk || parse_int(c[1], mi) != FieldStatus::kOk ||
        parse_double(c[2], sec) != FieldStatus::kOk || y < 1980 || y > 2200 || mo < 1 || mo > 12 ||
        dd < 1 || dd > days_in_month(static_cast<int>(y), static_cast<int>(mo)) || hh < 0 ||
        hh > 23 || mi < 0 || mi > 59 || sec < 0.0 || sec >= 61.0)
      throw InputError(t.path, ln,
                       fmt::format("bad {} time '{}' (a valid YYYY/MM/DD hh:mm:ss date)",
                                   utc ? "UTC" : "GPST", time_text(a, b)));
    return GpsTime::from_calendar(CalendarTime{static_cast<int>(y), static_cast<int>(mo),
                                               static_cast<int>(dd), static_cast<int>(hh),
                                               static_cast<int>(mi), sec});
  }
  return week_tow_time(t.path, ln, field(t, ln, a, "GPS week"), field(t, ln, b, "time of week"));
}

// Decides llh vs xyz from the numbers when the file has no column-title comment.
PosForm guess_form(const Eigen::Vector3d& abc) {
  return abc.norm() > 1e6 ? PosForm::kXyz : PosForm::kLlh;
}

}  // namespace

std::vector<FileEpoch> parse_rtklib_pos(const TextLines& t, ParseStats& st) {
  PosHeader hdr = parse_pos_comments(t);
  std::vector<FileEpoch> out;
  std::string prev_time;  // the previous data line's time text
  size_t nfields = 0;
  for (size_t i = 0; i < t.lines.size(); ++i) {
    const std::string& l = t.lines[i];
    if (is_blank(l) || l[0] == '%') continue;
    const long ln = static_cast<long>(i) + 1;
    ++st.data_lines;
    const auto f = split(l, " \t", true);
    // 13 = time(2)+pos(3)+Q+ns+sd(6); 15 adds age, ratio; more (velocities) only with the
    // column titles that name them.
    if (hdr.title_line == 0 && f.size() != 13 && f.size() != 15)
      throw InputError(t.path, ln,
                       fmt::format("{} fields without a column-title line: an RTKLIB .pos line "
                                   "has 13 or 15 (more, e.g. velocities, only under the '%  GPST "
                                   "latitude(deg) ...' line that names them)",
                                   f.size()));
    if (hdr.title_line != 0 && f.size() != hdr.fields)
      throw InputError(t.path, ln,
                       fmt::format("{} fields; the column titles of line {} name {} (time = 2 "
                                   "fields)",
                                   f.size(), hdr.title_line, hdr.fields));
    if (f.size() < 13)
      throw InputError(t.path, ln,
                       fmt::format("{} fields; an RTKLIB .pos line has at least 13", f.size()));
    if (nfields != 0 && f.size() != nfields)
      throw InputError(t.path, ln,
                       fmt::format("{} fields, earlier lines have {}", f.size(), nfields));
    nfields = f.size();
    FileEpoch e;
    e.line = ln;
    e.time = parse_time(t, ln, f[0], f[1], hdr.utc);
    if (hdr.utc) e.time = e.time + gps_minus_utc_s(e.time);
    // The order check quotes the file's own text (UTC files: not the converted GPS time).
    if (!out.empty() && !(e.time > out.back().time))
      throw InputError(t.path, ln,
                       fmt::format("time '{}' ({}) does not increase (previous line: '{}')",
                                   time_text(f[0], f[1]), hdr.utc ? "UTC" : "GPST", prev_time));
    prev_time = time_text(f[0], f[1]);
    std::vector<double> v(f.size() - 2);
    for (size_t k = 2; k < f.size(); ++k)
      v[k - 2] = field(t, ln, f[k], "field");
    const Eigen::Vector3d abc(v[0], v[1], v[2]);
    if (hdr.form == PosForm::kUnknown) hdr.form = guess_form(abc);
    const double q = v[3];
    if (q != std::floor(q) || q < 0 || q > 7)
      throw InputError(t.path, ln, fmt::format("quality Q {} is not 0..7", q));
    e.quality = static_cast<int>(q);
    if (v[4] < 0 || v[4] != std::floor(v[4]))
      throw InputError(t.path, ln, fmt::format("ns {} is not a count", v[4]));
    Llh llh;
    if (hdr.form == PosForm::kLlh) {
      if (std::abs(abc[0]) > 90.0 || std::abs(abc[1]) > 360.0)
        throw InputError(t.path, ln, "latitude/longitude out of range");
      llh = Llh{abc[0], abc[1], abc[2]};
      e.p_ecef_m = ecef_from_llh(llh);
      check_position(t.path, ln, e.p_ecef_m);
    } else {
      e.p_ecef_m = abc;
      check_position(t.path, ln, e.p_ecef_m);
      llh = llh_from_ecef(abc);
    }
    const double* sd = v.data() + 5;
    if (sd[0] < 0 || sd[1] < 0 || sd[2] < 0)
      throw InputError(t.path, ln, "negative standard deviation");
    const bool all_zero =
        sd[0] == 0 && sd[1] == 0 && sd[2] == 0 && sd[3] == 0 && sd[4] == 0 && sd[5] == 0;
    if (!all_zero) {  // all zero: the writer had no covariance (plnav writes 0 then)
      if (hdr.form == PosForm::kLlh) {
        const Eigen::Matrix3d c_enu =
            rtklib_sd_to_cov_enu(sd[0], sd[1], sd[2], sd[3], sd[4], sd[5]);
        check_covariance(t.path, ln, c_enu);
        e.cov_ecef_m2 = cov_ecef_from_enu(c_enu, e.p_ecef_m);
        e.std_enu_m = Eigen::Vector3d(sd[1], sd[0], sd[2]);
      } else {
        auto sq = [](double s) { return s < 0 ? -s * s : s * s; };
        Eigen::Matrix3d c;
        c << sq(sd[0]), sq(sd[3]), sq(sd[5]), sq(sd[3]), sq(sd[1]), sq(sd[4]), sq(sd[5]), sq(sd[4]),
            sq(sd[2]);
        check_covariance(t.path, ln, c);
        e.cov_ecef_m2 = c;
        e.std_enu_m = cov_enu_from_ecef(c, e.p_ecef_m).diagonal().cwiseSqrt();
      }
      e.has_cov = e.has_std = true;
    }
    if (hdr.vel[0] >= 0) {
      const Eigen::Vector3d w(v[hdr.vel[0] - 2], v[hdr.vel[1] - 2], v[hdr.vel[2] - 2]);
      if (hdr.form == PosForm::kLlh) {  // vn ve vu
        e.v_ecef_m_s = rot_enu_from_ecef(llh).transpose() * Eigen::Vector3d(w[1], w[0], w[2]);
      } else {
        e.v_ecef_m_s = w;
      }
      e.has_velocity = true;
    }
    out.push_back(e);
  }
  if (out.empty()) throw InputError(t.path, 0, "no data lines in the .pos file");
  return out;
}

}  // namespace plnav::io_detail
