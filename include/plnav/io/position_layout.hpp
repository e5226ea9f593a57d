#pragma once
/// @file position_layout.hpp
/// The layout of a position table that the file itself does not state: a column map for a
/// headerless (or unrecognised) file, the separator, the time scale and offset, and the frame
/// of the coordinates (ECEF, geodetic, local ENU or NED about an origin). Used by read_positions
/// (plnav fuse: positions.columns / time / time_offset_s / format / separator / header) and by
/// read_trajectory (plnav evaluate: --truth-* / --est-*). docs/io.md "Column map".

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "plnav/core/gps_time.hpp"
#include "plnav/core/table.hpp"

namespace plnav {

/// Frame of the three coordinate columns.
enum class PositionFrame {
  kFromHeader,  ///< Decided by the header's column names (x_m,y_m,z_m / lat_deg,.. / e_m,..).
  kEcef,        ///< x, y, z (m), ECEF WGS84.
  kLlh,         ///< latitude (deg), longitude (deg), ellipsoidal height (m), WGS84.
  kEnu,         ///< east, north, up (m) about the local origin.
  kNed,         ///< north, east, down (m) about the local origin.
};

/// Time scale of the time column(s).
enum class PositionTimeScale {
  kAuto,        ///< From the header (gps_s or week,tow); with a column map: kGpsSeconds.
  kGpsSeconds,  ///< Continuous GPS seconds since 1980-01-06 00:00:00 GPST.
  kGpsWeekTow,  ///< Two columns: GPS week and seconds of week.
  /// POSIX seconds since 1970-01-01 00:00:00 UTC (no leap seconds counted), converted to GPS
  /// time with the leap seconds in force at each epoch (gps_minus_utc_s).
  kUnixUtc,
};

/// Whether the first content line of a column-mapped file is a header.
enum class HeaderMode {
  kAuto,  ///< A first content line none of whose fields is a number is a header (skipped).
  kNone,  ///< Every content line is data.
};

/// 0-based columns of a column-mapped file. The position (and sigma) columns are in the axis
/// order of the frame: ECEF x,y,z; LLH lat,lon,h; ENU east,north,up; NED north,east,down.
struct PositionColumns {
  int time = 0;   ///< Time column (the seconds of week for kGpsWeekTow).
  int week = -1;  ///< GPS week column (kGpsWeekTow only; -1 otherwise).
  std::array<int, 3> position = {1, 2, 3};
  /// Standard deviations (m) along the frame's axes (LLH: east, north, up); -1: none.
  std::array<int, 3> sigma = {-1, -1, -1};
};

/// Names of the options that set a layout, quoted in error messages. The defaults are the
/// plnav fuse run file's keys; plnav evaluate names its --truth-* / --est-* options.
struct LayoutOptionNames {
  std::string columns = "positions.columns";
  std::string time = "positions.time";
  std::string time_offset = "positions.time_offset_s";
  std::string format = "positions.format";
  std::string origin = "positions.origin_llh";
  /// The form a column map takes in those options (for the example in messages).
  std::string columns_example = "{time: 0, position: [1, 2, 3]}";
};

struct PositionLayout {
  /// A column map: the file is read as numbers in these columns (a header line, if any, is
  /// skipped as `header` says). Without one a file is recognised by its header, and a file with
  /// no header but an explicit frame is read with the default map (time 0 or week 0, tow 1;
  /// position in the next three columns).
  std::optional<PositionColumns> columns;
  PositionFrame frame = PositionFrame::kFromHeader;
  PositionTimeScale time = PositionTimeScale::kAuto;
  /// Added (s) to every epoch's GPS time after the time-scale conversion, for every format.
  double time_offset_s = 0.0;
  Separator separator = Separator::kAuto;  ///< Of a column-mapped file.
  HeaderMode header = HeaderMode::kAuto;   ///< Of a column-mapped file.
  LayoutOptionNames names;
};

/// "enu" / "ned" / "ecef" / "llh"; nullopt otherwise.
std::optional<PositionFrame> parse_position_frame(std::string_view s);
const char* position_frame_name(PositionFrame f);  ///< "enu", ...; "header" for kFromHeader.
/// "auto" / "gps_s" / "week_tow" / "unix_utc_s"; nullopt otherwise.
std::optional<PositionTimeScale> parse_position_time(std::string_view s);
const char* position_time_name(PositionTimeScale t);

/// A column map written as a list of 0-based indices: "T,P1,P2,P3" (one time column),
/// "W,T,P1,P2,P3" for kGpsWeekTow, optionally followed by three sigma columns. InputError
/// naming `option` for anything else (not integers, negative, a column twice, wrong count).
PositionColumns parse_position_columns_list(std::string_view text, PositionTimeScale time,
                                            const std::string& option);

/// Checks a layout once (InputError naming the option): columns distinct and within 0..999, a
/// week column exactly for kGpsWeekTow, a column map only with an explicit frame, a finite
/// offset within +-1e10 s.
void validate_layout(const PositionLayout& l);

/// GPS time of a POSIX UTC time stamp (s since 1970-01-01 UTC): unix - 315964800 + GPS-UTC.
GpsTime gps_time_from_unix_utc(double unix_s);

/// "GPS s 1419000000.000 .. 1419000080.000 (2024/12/23 10:00:00.000 .. 10:01:20.000 GPST)".
std::string describe_time_span(const GpsTime& first, const GpsTime& last);

/// Throws InputError when fewer than `min_inside` of the times in [b_first, b_last] (count_inside
/// of them, computed by the caller) lie in a's span: the message prints both spans, their
/// offset, and `hint` (which options set the time scale and offset).
void require_time_overlap(const std::string& a_name, const GpsTime& a_first, const GpsTime& a_last,
                          const std::string& b_name, const GpsTime& b_first, const GpsTime& b_last,
                          long count_inside, long min_inside, const std::string& hint);

}  // namespace plnav
