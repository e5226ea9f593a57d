// RINEX observation header parsing (RINEX 2.10/2.11 and 3.00-3.05).
#include <cctype>
#include <fstream>
#include <iterator>

#include "obs_detail.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav::rinex_detail {

std::string load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, 0, "cannot read file");
  std::string text(static_cast<size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(text.data(), size);
  if (!in) throw InputError(path, 0, "cannot read file");
  return text;
}

namespace {

/// A RINEX 3 code plnav knows: type C/L/D/S, band 1-9, attribute letter; or the channel "X1".
bool known_code(const ObsCode& c) {
  if (c[0] == 'X') return c[1] >= '1' && c[1] <= '9';
  const bool type_ok = c[0] == 'C' || c[0] == 'L' || c[0] == 'D' || c[0] == 'S';
  return type_ok && c[1] >= '1' && c[1] <= '9' && std::isupper(static_cast<unsigned char>(c[2]));
}

void add_code(ObsLayout& lay, RinexObs& out, char sys, std::optional<ObsCode> code) {
  auto& cols = lay.columns[static_cast<unsigned char>(sys)];
  lay.col_types[static_cast<unsigned char>(sys)].push_back(code ? (*code)[0] : '?');
  if (!code || !known_code(*code)) {
    cols.push_back(-1);
    ++out.skipped["unknown_obs_types"];
    return;
  }
  auto& codes = out.header.obs_types[sys];
  cols.push_back(static_cast<int>(codes.size()));
  codes.push_back(*code);
  lay.n_values[static_cast<unsigned char>(sys)] = static_cast<int>(codes.size());
}

/// SYS / # / OBS TYPES with its continuation lines (13 codes per line).
void parse_sys_obs_types(LineReader& rd, std::string_view line, ObsLayout& lay, RinexObs& out) {
  const char sys = line[0];
  const long n = rd.integer(column(line, 3, 3), "number of observation types");
  if (n < 0 || n > 999) rd.fail("bad number of observation types");
  const bool known_sys = system_from_letter(sys).has_value() && sys != ' ';
  if (!known_sys) ++out.skipped["unknown_systems_in_header"];
  if (known_sys) out.header.obs_types[sys];  // a system with 0 types still exists
  for (long k = 0; k < n; ++k) {
    if (k > 0 && k % 13 == 0) {
      line = rd.need("SYS / # / OBS TYPES");
      if (header_label(line) != "SYS / # / OBS TYPES" || line[0] != ' ')
        rd.fail("SYS / # / OBS TYPES continuation line expected");
    }
    const std::string_view f = column(line, 7 + 4 * static_cast<size_t>(k % 13), 3);
    if (trim(f).empty()) rd.fail("SYS / # / OBS TYPES lists fewer codes than its count");
    if (!known_sys) continue;
    ObsCode c{f[0], f.size() > 1 ? f[1] : ' ', f.size() > 2 ? f[2] : ' '};
    add_code(lay, out, sys, c);
  }
}

/// # / TYPES OF OBSERV (RINEX 2) with continuation lines (9 types per line).
void parse_r2_types(LineReader& rd, std::string_view line, std::vector<std::string>& types) {
  const long n = rd.integer(column(line, 0, 6), "number of observation types");
  if (n <= 0 || n > 99) rd.fail("bad number of observation types");
  for (long k = 0; k < n; ++k) {
    if (k > 0 && k % 9 == 0) {
      line = rd.need("# / TYPES OF OBSERV");
      if (header_label(line) != "# / TYPES OF OBSERV")
        rd.fail("# / TYPES OF OBSERV continuation line expected");
    }
    const std::string_view f = trim(column(line, 6 + 6 * static_cast<size_t>(k % 9), 6));
    if (f.size() != 2) rd.fail("bad or missing RINEX 2 observation type '" + std::string(f) + "'");
    types.emplace_back(f);
  }
}

Eigen::Vector3d three_reals(const LineReader& rd, std::string_view line, const char* what) {
  return {rd.real(column(line, 0, 14), what), rd.real(column(line, 14, 14), what),
          rd.real(column(line, 28, 14), what)};
}

void parse_first_obs(const LineReader& rd, std::string_view line, RinexObsHeader& h,
                     std::string& time_system) {
  CalendarTime c;
  c.year = static_cast<int>(rd.integer(column(line, 0, 6), "TIME OF FIRST OBS year"));
  c.month = static_cast<int>(rd.integer(column(line, 6, 6), "TIME OF FIRST OBS month"));
  c.day = static_cast<int>(rd.integer(column(line, 12, 6), "TIME OF FIRST OBS day"));
  c.hour = static_cast<int>(rd.integer(column(line, 18, 6), "TIME OF FIRST OBS hour"));
  c.minute = static_cast<int>(rd.integer(column(line, 24, 6), "TIME OF FIRST OBS minute"));
  c.second = rd.real(column(line, 30, 13), "TIME OF FIRST OBS second");
  h.first_obs = epoch_time(rd, c, 0.0);  // shifted to GPS once the time system is known
  time_system = std::string(trim(column(line, 48, 3)));
  if (time_system.empty()) time_system = "GPS";  // RINEX 2 default for GPS / mixed files
}

/// Seconds to add to the file's time tags to get GPS time.
double time_system_offset(const LineReader& rd, const RinexObsHeader& h) {
  const std::string& ts = h.time_system;
  if (ts == "GPS" || ts == "GAL" || ts == "QZS" || ts == "IRN") return 0.0;
  if (ts == "BDT") return 14.0;
  if (ts == "GLO" || ts == "UTC") {
    if (h.leap_seconds < 0) rd.fail("time system " + ts + " needs a LEAP SECONDS header line");
    return h.leap_seconds;
  }
  rd.fail("unknown time system '" + ts + "' in TIME OF FIRST OBS");
}

std::string default_time_system(char file_system) {
  switch (file_system) {
    case 'R':
      return "GLO";
    case 'E':
      return "GAL";
    case 'C':
      return "BDT";
    case 'J':
      return "QZS";
    case 'I':
      return "IRN";
    default:
      return "GPS";
  }
}

void layout_r2(const std::vector<std::string>& types, char file_system, ObsLayout& lay,
               RinexObs& out) {
  lay.r2_n_types = static_cast<int>(types.size());
  // RINEX 2.11 knows G, R, E, S (J and C came with 2.12, which plnav does not read).
  const std::string systems = file_system == 'M' ? "GRES" : std::string(1, file_system);
  for (char sys : systems) {
    out.header.obs_types[sys];
    for (const auto& t : types)
      add_code(lay, out, sys, rinex2_obs_code(sys, t));
  }
}

}  // namespace

ParsedObsHeader parse_obs_header(LineReader& rd, RinexObs& out) {
  ParsedObsHeader ph;
  RinexObsHeader& h = out.header;
  std::string_view line;
  if (!rd.next(line)) rd.fail_at(1, "empty file");
  if (header_label(line) != "RINEX VERSION / TYPE")
    rd.fail("first line is not RINEX VERSION / TYPE: not a RINEX file");
  h.version = rd.real(column(line, 0, 9), "RINEX version");
  if (!(h.version >= 2.0 && h.version < 2.2) && !(h.version >= 3.0 && h.version < 3.06))
    rd.fail("unsupported RINEX version " + std::string(trim(column(line, 0, 9))) +
            " (supported: 2.10-2.11, 3.00-3.05)");
  ph.major_version = h.version < 3.0 ? 2 : 3;
  if (column(line, 20, 1) != "O") rd.fail("not an observation file (type is not 'O')");
  const std::string_view sys = column(line, 40, 1);
  h.file_system = sys.empty() || sys == " " ? 'G' : sys[0];
  if (h.file_system != 'M' && !system_from_letter(h.file_system))
    rd.fail("unknown satellite system '" + std::string(sys) + "'");

  std::vector<std::string> r2_types;
  std::string time_system;
  bool end = false;
  while (!end) {
    if (!rd.next(line)) rd.fail("file ends before END OF HEADER");
    const std::string_view label = header_label(line);
    if (label == "END OF HEADER") {
      end = true;
    } else if (label.empty() || label_is_data(label)) {
      rd.fail("header line without a label in columns 61-80 (missing END OF HEADER?)");
    } else if (label == "MARKER NAME") {
      h.marker_name = std::string(trim(column(line, 0, 60)));
    } else if (label == "REC # / TYPE / VERS") {
      h.receiver_type = std::string(trim(column(line, 20, 20)));
    } else if (label == "ANT # / TYPE") {
      h.antenna_type = std::string(trim(column(line, 20, 20)));
    } else if (label == "APPROX POSITION XYZ") {
      h.approx_position_ecef_m = three_reals(rd, line, "APPROX POSITION XYZ");
      h.has_approx_position = !h.approx_position_ecef_m.isZero();
    } else if (label == "ANTENNA: DELTA H/E/N") {
      h.antenna_delta_hen_m = three_reals(rd, line, "ANTENNA: DELTA H/E/N");
    } else if (label == "SYS / # / OBS TYPES" && ph.major_version == 3) {
      if (line[0] == ' ') rd.fail("SYS / # / OBS TYPES continuation line without a first line");
      parse_sys_obs_types(rd, line, ph.layout, out);
    } else if (label == "# / TYPES OF OBSERV" && ph.major_version == 2) {
      if (!r2_types.empty()) rd.fail("repeated # / TYPES OF OBSERV");
      parse_r2_types(rd, line, r2_types);
    } else if (label == "INTERVAL") {
      h.interval_s = rd.real(column(line, 0, 10), "INTERVAL");
    } else if (label == "TIME OF FIRST OBS") {
      parse_first_obs(rd, line, h, time_system);
    } else if (label == "LEAP SECONDS") {
      h.leap_seconds = static_cast<int>(rd.integer(column(line, 0, 6), "LEAP SECONDS"));
    }
  }
  if (ph.major_version == 2) {
    if (r2_types.empty()) rd.fail("header has no # / TYPES OF OBSERV");
    layout_r2(r2_types, h.file_system, ph.layout, out);
  } else if (h.obs_types.empty()) {
    rd.fail("header has no SYS / # / OBS TYPES");
  }
  h.time_system = time_system.empty() ? default_time_system(h.file_system) : time_system;
  ph.to_gps_s = time_system_offset(rd, h);
  if (!time_system.empty()) h.first_obs = h.first_obs + ph.to_gps_s;
  return ph;
}

GpsTime epoch_time(const LineReader& rd, const CalendarTime& c, double to_gps_s) {
  if (c.year < 1980 || c.year > 2200 || c.month < 1 || c.month > 12 || c.day < 1 ||
      c.day > days_in_month(c.year, c.month) || c.hour < 0 || c.hour > 23 || c.minute < 0 ||
      c.minute > 59 || c.second < 0.0 || c.second >= 61.0)
    rd.fail("date or time out of range");
  return GpsTime::from_calendar(c) + to_gps_s;
}

}  // namespace plnav::rinex_detail
