#pragma once
/// @file selection.hpp
/// Which signals of an epoch enter the least squares: systems, elevation mask (satellites
/// only), the N highest-elevation GPS satellites (the paper's selection) and a named subset of
/// pseudolites. Pseudolites are never dropped for elevation: they sit near or below the rover
/// horizon by design.

#include <map>
#include <string>
#include <vector>

#include "plnav/core/constants.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/gnss/least_squares.hpp"

namespace plnav {

/// One signal that could be used at an epoch.
struct SignalCandidate {
  SatId id;
  TransmitterKind kind = TransmitterKind::kSatellite;
  std::string pl_name;         ///< Pseudolite id from the PL config ("PL01"), empty for satellites.
  double elevation_rad = 0.0;  ///< At the approximate receiver position.
};

/// The satellite elevation mask of every estimator entry point when none is given (deg):
/// `plnav ls --elev-mask`, the TC `gnss.elevation_mask_deg` of `plnav fuse` and an experiment's
/// `ls.elevation_mask_deg`. 15 deg is RTKLIB rnx2rtkp's default elevation mask (an estimator-side
/// source; the simulator's tracking mask is a truth-side number and is not read here), so that
/// `plnav ls` and rnx2rtkp select the same satellites by default (docs/ls.md).
inline constexpr double kDefaultElevationMaskDeg = 15.0;

struct SelectionOptions {
  /// RINEX letters of the satellite systems to use ("G", "GE", ...). Pseudolites are selected by
  /// name, whatever letter their RINEX id carries.
  std::string systems = "G";
  /// Keep only the N highest-elevation GPS satellites (after the mask); 0 keeps all. Other
  /// systems are not limited.
  int max_gps = 0;
  /// Satellite elevation mask (rad). Not applied to pseudolites.
  double elev_mask_rad = kDefaultElevationMaskDeg * kDegToRad;
  /// Pseudolites to use by name; all_pls = true uses every configured one.
  bool all_pls = true;
  std::vector<std::string> pls;
};

/// Why candidates were left out, counted over the epochs.
struct SelectionCounts {
  long system_not_selected = 0;
  long below_mask = 0;
  long beyond_max_gps = 0;
  long pl_not_selected = 0;
  void add(const SelectionCounts& o);
  /// Non-zero counts by name ("below_elev_mask", ...), for the run summary.
  std::map<std::string, long> as_map() const;
};

/// Indices (into candidates, increasing) of the signals to use; adds the drop reasons to counts.
std::vector<size_t> select_signals(const std::vector<SignalCandidate>& candidates,
                                   const SelectionOptions& opt, SelectionCounts& counts);

/// Parses a --pls value: "all", "none" or a comma-separated list of names ("PL01,PL02").
/// Throws InputError on an empty name.
void parse_pl_selection(const std::string& text, SelectionOptions& opt);

}  // namespace plnav
