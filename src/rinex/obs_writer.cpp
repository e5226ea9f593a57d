// RINEX 3.04 observation writer.
#include <cmath>
#include <ctime>
#include <fstream>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {

namespace {

constexpr size_t kCodesPerLine = 13;

/// Appends one header line: content padded to 60 columns, label in columns 61-80.
void header_line(std::string& out, const std::string& content, const char* label) {
  fmt::format_to(std::back_inserter(out), "{:<60.60}{:<20}\n", content, label);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d %H%M%S UTC", &tm);
  return buf;
}

/// Calendar time rounded to the 1e-7 s that RINEX 3 epochs print (so 59.99999999 s becomes
/// the next minute rather than "60.0000000"). A time that is not finite or outside the years
/// the readers accept (1980-2200) is an InputError naming what it is.
CalendarTime rounded_calendar(const GpsTime& t, const std::string& path, const char* what) {
  if (!std::isfinite(t.tow_s))
    throw InputError(path, 0, fmt::format("{}: time is not finite (tow {})", what, t.tow_s));
  const CalendarTime c =
      GpsTime::from_week_tow(t.week, std::round(t.tow_s * 1e7) / 1e7).to_calendar();
  if (c.year < 1980 || c.year > 2200)
    throw InputError(
        path, 0,
        fmt::format("{}: GPS week {} (year {}) outside the years 1980-2200", what, t.week, c.year));
  return c;
}

/// Appends value as a Fortran F<width>.<decimals> field. fmt would widen a value that does not
/// fit (1e10 m in F14.4) and shift every later column, and prints inf/nan, which no reader
/// accepts: both are an InputError naming what.
void fixed_field(std::string& out, double value, size_t width, int decimals,
                 const std::string& path, const std::string& what) {
  if (!std::isfinite(value))
    throw InputError(path, 0, fmt::format("{}: value {} is not finite", what, value));
  const size_t before = out.size();
  fmt::format_to(std::back_inserter(out), "{:{}.{}f}", value, width, decimals);
  if (out.size() - before != width)
    throw InputError(
        path, 0,
        fmt::format("{}: value {} does not fit RINEX F{}.{}", what, value, width, decimals));
}

/// Three F14.4 fields of a header line (APPROX POSITION XYZ, ANTENNA: DELTA H/E/N).
std::string three_f14_4(const Eigen::Vector3d& v, const std::string& path, const char* label) {
  std::string s;
  for (int k = 0; k < 3; ++k)
    fixed_field(s, v[k], 14, 4, path, fmt::format("{} component {}", label, k + 1));
  return s;
}

void write_header(std::string& out, const RinexObs& obs, const std::string& path) {
  const RinexObsHeader& h = obs.header;
  if (h.obs_types.empty()) throw InputError(path, 0, "nothing to write: header has no obs types");
  const char sys = h.obs_types.size() == 1 ? h.obs_types.begin()->first : 'M';
  header_line(out, fmt::format("{:9.2f}{:11}{:<20}{:<20}", 3.04, "", "OBSERVATION DATA", sys),
              "RINEX VERSION / TYPE");
  header_line(out, fmt::format("{:<20}{:<20}{:<20}", "plnav", "", utc_now()),
              "PGM / RUN BY / DATE");
  header_line(out, h.marker_name.empty() ? "UNKNOWN" : h.marker_name, "MARKER NAME");
  header_line(out, fmt::format("{:<20}{:<40}", "", ""), "OBSERVER / AGENCY");
  header_line(out, fmt::format("{:<20}{:<20.20}{:<20}", "", h.receiver_type, ""),
              "REC # / TYPE / VERS");
  header_line(out, fmt::format("{:<20}{:<20.20}", "", h.antenna_type), "ANT # / TYPE");
  header_line(out, three_f14_4(h.approx_position_ecef_m, path, "APPROX POSITION XYZ"),
              "APPROX POSITION XYZ");
  header_line(out, three_f14_4(h.antenna_delta_hen_m, path, "ANTENNA: DELTA H/E/N"),
              "ANTENNA: DELTA H/E/N");
  for (const auto& [s, codes] : h.obs_types) {
    std::string line = fmt::format("{}  {:3d}", s, codes.size());
    for (size_t k = 0; k < codes.size(); ++k) {
      if (k > 0 && k % kCodesPerLine == 0) {
        header_line(out, line, "SYS / # / OBS TYPES");
        line = "      ";
      }
      line += ' ' + to_string(codes[k]);
    }
    header_line(out, line, "SYS / # / OBS TYPES");
  }
  for (const auto& [s, codes] : h.obs_types)
    for (const ObsCode& c : codes)
      if (c[0] == 'L')
        header_line(out, fmt::format("{} {} {:8.5f}", s, to_string(c), 0.0), "SYS / PHASE SHIFT");
  header_line(out, "DBHZ", "SIGNAL STRENGTH UNIT");
  if (h.interval_s > 0.0) {
    std::string interval;
    fixed_field(interval, h.interval_s, 10, 3, path, "INTERVAL");
    header_line(out, interval, "INTERVAL");
  }
  const GpsTime first = obs.epochs.empty() ? h.first_obs : obs.epochs.front().time;
  const CalendarTime c = rounded_calendar(first, path, "TIME OF FIRST OBS");
  header_line(out,
              fmt::format("{:6d}{:6d}{:6d}{:6d}{:6d}{:13.7f}     GPS", c.year, c.month, c.day,
                          c.hour, c.minute, c.second),
              "TIME OF FIRST OBS");
  if (h.leap_seconds >= 0) header_line(out, fmt::format("{:6d}", h.leap_seconds), "LEAP SECONDS");
  header_line(out, "", "END OF HEADER");
}

char indicator(int v) {
  return v >= 1 && v <= 9 ? static_cast<char>('0' + v) : ' ';
}

void write_epoch(std::string& out, const RinexObs& obs, const ObsEpoch& e,
                 const std::string& path) {
  const CalendarTime c = rounded_calendar(e.time, path, "epoch");
  if (e.flag < 0 || e.flag > 6 || e.sats.size() > 999)  // I1 flag 0-6, I3 satellite count
    throw InputError(path, 0,
                     fmt::format("epoch {}: flag {} or {} satellites do not fit RINEX 3",
                                 e.time.to_string(), e.flag, e.sats.size()));
  fmt::format_to(std::back_inserter(out),
                 "> {:04d} {:02d} {:02d} {:02d} {:02d}{:11.7f}  {:1d}{:3d}", c.year, c.month, c.day,
                 c.hour, c.minute, c.second, e.flag, e.sats.size());
  if (e.clock_offset_s != 0.0) {
    out.append(6, ' ');
    fixed_field(out, e.clock_offset_s, 15, 12, path,
                "receiver clock offset at " + e.time.to_string());
  }
  out += '\n';
  for (const SatObservations& s : e.sats) {
    const char sys = system_letter(s.sat.sys);
    const auto it = obs.header.obs_types.find(sys);
    if (it == obs.header.obs_types.end() || it->second.size() != s.values.size())
      throw InputError(path, 0,
                       fmt::format("{} at {}: {} values but {} obs types for system {}",
                                   s.sat.to_string(), e.time.to_string(), s.values.size(),
                                   it == obs.header.obs_types.end() ? 0 : it->second.size(), sys));
    out += s.sat.to_string();
    const size_t line_start = out.size();
    for (const ObsValue& v : s.values) {
      if (!v.valid()) {
        out.append(16, ' ');
        continue;
      }
      // inf prints as 14 characters ("           inf") and would pass a width check alone.
      if (!std::isfinite(v.value))
        throw InputError(path, 0,
                         fmt::format("{} at {}: value {} is not finite", s.sat.to_string(),
                                     e.time.to_string(), v.value));
      const size_t before = out.size();
      fmt::format_to(std::back_inserter(out), "{:14.3f}", v.value);
      if (out.size() - before != 14)
        throw InputError(path, 0,
                         fmt::format("{} at {}: value {} does not fit RINEX F14.3",
                                     s.sat.to_string(), e.time.to_string(), v.value));
      out += indicator(v.lli);
      out += indicator(v.ssi);
    }
    while (out.size() > line_start && out.back() == ' ')
      out.pop_back();
    out += '\n';
  }
}

}  // namespace

void write_rinex_obs(const std::string& path, const RinexObs& obs) {
  std::string out;
  out.reserve(4096 +
              obs.epochs.size() * 64 * (obs.epochs.empty() ? 0 : obs.epochs[0].sats.size() + 1));
  write_header(out, obs, path);
  for (size_t i = 0; i < obs.epochs.size(); ++i) {
    if (i > 0 && !(obs.epochs[i].time > obs.epochs[i - 1].time))
      throw InputError(
          path, 0,
          "epochs to write are not strictly increasing at " + obs.epochs[i].time.to_string(7));
    write_epoch(out, obs, obs.epochs[i], path);
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "cannot create file");
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!f) throw InputError(path, 0, "cannot write file");
}

}  // namespace plnav
