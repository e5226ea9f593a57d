#pragma once
/// @file rinex_nav.hpp
/// Reading RINEX navigation files: RINEX 2.x GPS ('N') and RINEX 3.00-3.05 (GPS LNAV, Galileo
/// I/NAV and F/NAV; other systems are skipped and counted). Details: docs/rinex.md.

#include <string>
#include <vector>

#include "plnav/rinex/nav_types.hpp"

namespace plnav {

/// Reads one navigation file.
/// - GPS LNAV and Galileo records become KeplerEphemeris values in file order. Galileo's message
///   is I/NAV or F/NAV by the data-sources bits (bit 1 set: F/NAV; bit 0 or 2: I/NAV).
/// - toe week: the file's week field (continuous GPS week for GPS and, in RINEX 3, also for
///   Galileo); a week written modulo 1024 (or a GST week) is moved by multiples of 1024 to the
///   week of toc.
/// - A fit interval of 0 or blank means 4 h.
/// - Header: ION ALPHA/ION BETA (RINEX 2), IONOSPHERIC CORR GPSA/GPSB/GAL (RINEX 3), LEAP SECONDS.
/// - GLONASS, SBAS, BeiDou, QZSS, IRNSS records (and RINEX 2 GLONASS/GEO files) are skipped and
///   counted in skipped["glonass_records"], ["sbas_records"], ["beidou_records"],
///   ["qzss_records"], ["irnss_records"], ["unknown_system_records"].
/// @throws InputError (file:line: message): empty file, unsupported version or file type,
///         missing END OF HEADER, letters in numeric fields, a record cut short or with a
///         non-positive sqrt(A) or an eccentricity outside [0, 1), toe seconds outside
///         [0, 604800], a week field that is not a whole number in [0, toc week + 1], a toe more
///         than a week from toc.
NavData read_rinex_nav(const std::string& path);

/// Merges several navigation data sets: ephemerides concatenated and sorted by (satellite,
/// toe, message), exact duplicates (same satellite, message, toe, toc and IODE) removed and
/// counted in skipped["duplicate_records"]; the first valid Klobuchar set, Galileo ai and leap
/// seconds win; skip counters are summed.
NavData merge_nav(const std::vector<NavData>& parts);

/// Reads and merges several navigation files (e.g. a GPS and a Galileo file).
NavData read_rinex_nav(const std::vector<std::string>& paths);

}  // namespace plnav
