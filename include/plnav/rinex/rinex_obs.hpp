#pragma once
/// @file rinex_obs.hpp
/// Reading RINEX observation files (3.00-3.05 and 2.10-2.11), writing RINEX 3.04, and
/// matching the epochs of two receivers. Behaviour, code mapping and errors: docs/rinex.md.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plnav/rinex/obs_types.hpp"

namespace plnav {

/// Reads a RINEX 2.10/2.11 or 3.00-3.05 observation file.
/// - Codes are RINEX 3 codes; RINEX 2 types are mapped (rinex2_obs_code()).
/// - Epochs with flag 0 and 1 are kept; event epochs (flags 2-5) and cycle-slip epochs (flag 6)
///   are skipped with their records and counted in skipped["event_epochs"] /
///   skipped["cycle_slip_epochs"].
/// - Satellites of a system without obs types in the header or with an unknown letter are
///   skipped and counted (skipped["sats_unknown_system"]); unknown observation codes are dropped
///   from obs_types and counted (skipped["unknown_obs_types"]).
/// - A pseudorange or phase of exactly 0.000 is stored as blank (NaN) and counted in
///   skipped["zero_code_or_phase"]: some writers put 0.000 for a missing value, and no real range
///   or accumulated phase is exactly zero. Doppler and SNR of 0 are kept.
/// - Epoch times are GPS time (BDT is shifted by 14 s; GLO/UTC needs LEAP SECONDS).
/// @throws InputError (file:line: message) for anything malformed: empty file, bad version,
///         missing END OF HEADER, letters in numeric fields, cut lines, a file ending mid-epoch,
///         epochs not strictly increasing in time.
RinexObs read_rinex_obs(const std::string& path);

/// RINEX 3 code of a RINEX 2 observation type for a system ('G', 'R', 'E', 'S', 'J', 'C', ...),
/// or nullopt when the type has no RINEX 3 equivalent for that system (then it is skipped).
/// GPS: C1->C1C, P1->C1W, L1->L1C, D1->D1C, S1->S1C, C2->C2X (L2C), P2->C2W, L2->L2W, D2->D2W,
/// S2->S2W, C5/L5/D5/S5->..5X. Galileo: band n -> nX (C1->C1X, C5->C5X, C7->C7X, C8->C8X).
std::optional<ObsCode> rinex2_obs_code(char sys, std::string_view type2);

/// Writes obs as RINEX 3.04 (header.obs_types defines the columns; every SatObservations must
/// have exactly obs_types[system].size() values). Values are written F14.3 with LLI/SSI digits
/// (blank when 0); NaN values are blank. The file system letter is derived from the systems in
/// obs_types ('M' when more than one). Note for simulators: a pseudorange or phase that prints
/// as 0.000 (|value| < 0.0005) is read back as blank, by plnav and by RTKLIB (which uses 0 as
/// "no observation" and then drops the pseudorange in DGPS mode): keep modelled phases away
/// from exactly zero.
/// @throws InputError (with path) if the file cannot be written or the data is inconsistent
///         or not representable: a value that is not finite or does not fit its field (F14.3
///         observations, F14.4 APPROX POSITION XYZ and ANTENNA: DELTA H/E/N, F10.3 INTERVAL,
///         F15.12 receiver clock offset), an epoch time that is not finite or outside the years
///         1980-2200, an epoch flag outside 0-6 or more than 999 satellites, a satellite whose
///         system has no obs types, epochs not increasing.
void write_rinex_obs(const std::string& path, const RinexObs& obs);

/// Pairs (rover epoch index, base epoch index) whose times differ by at most tolerance_s: for
/// each rover epoch the nearest base epoch, each base epoch used at most once, in time order.
/// Closest pairs are taken first; a pair that would cross an accepted one is refused. Rover
/// epochs without a base epoch within tolerance are left out. O(n log n) for small tolerances.
std::vector<std::pair<size_t, size_t>> match_epochs(const RinexObs& rover, const RinexObs& base,
                                                    double tolerance_s);

}  // namespace plnav
