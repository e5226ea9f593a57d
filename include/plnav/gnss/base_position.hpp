#pragma once
/// @file base_position.hpp
/// The base position a user gives (a config key or a command-line option) against the one the
/// base file states in its header (APPROX POSITION XYZ), and the base position a run uses
/// (given or the header's) against a single-point solution of the base's own observations.

#include <string>

#include <Eigen/Core>

#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav {

/// Where the given base position came from, for the message: "gnss.base_llh_deg_m" in
/// run.yaml line 12, or "--base-llh" on the command line (file empty, line 0).
struct BasePositionSource {
  std::string what;
  std::string file;
  long line = 0;
};

/// Throws InputError (at the source's file:line, naming its key or option, both positions as
/// lat/lon/h and their distance) when given_ecef_m lies farther than
/// limits::kMaxBaseHeaderOffset_m (1 km) from the APPROX POSITION XYZ of base_file's header.
/// A header without that record (or with 0 0 0) leaves nothing to compare: no check.
void check_base_position(const Eigen::Vector3d& given_ecef_m, const RinexObsHeader& header,
                         const std::string& base_file, const BasePositionSource& source);

/// A single-point solution of a base file's own observations.
struct BaseSpp {
  bool valid = false;  ///< false: fewer than 3 of the tried epochs gave a usable SPP.
  /// Per-axis median of the usable epochs' SPP positions (ECEF, m).
  Eigen::Vector3d p_ecef_m = Eigen::Vector3d::Zero();
  int epochs_tried = 0;  ///< Epochs solved: up to 20, spread evenly over the file.
  int epochs_used = 0;   ///< Of those, with a position and PDOP <= 10.
};

/// SPP (broadcast orbits and clocks, the run's models, codes, systems and elevation mask; every
/// GPS satellite, no pseudolite, no χ² test) of up to 20 epochs spread evenly over base, started
/// from the Earth centre (not from the header, which it checks). in.ephemeris and in.klobuchar
/// are used; in.rover, in.base and in.base_ecef_m are not.
BaseSpp base_spp(const RinexObs& base, const LsInputs& in, const LsRunOptions& run_options);

/// Throws InputError when base_ecef_m, the base position the run uses, lies farther than
/// limits::kMaxBaseSppOffset_m (100 m) from base_spp() of base, naming both positions, their
/// distance and the source: a given key or option (source as for check_base_position) or the
/// header (source.what "APPROX POSITION XYZ", source.file the base file; the line is found in
/// the file's header). Returns the SPP; when it is not valid nothing was checked.
BaseSpp check_base_against_spp(const Eigen::Vector3d& base_ecef_m, const RinexObs& base,
                               const LsInputs& in, const LsRunOptions& run_options,
                               const BasePositionSource& source);

/// One line for stderr, "<who>: base position 2.3 m from an SPP of its observations (...)\n",
/// or why it was not checked.
std::string base_spp_note(const std::string& who, const Eigen::Vector3d& base_ecef_m,
                          const BaseSpp& spp);

/// The 1-based line of base_file's header that holds label (e.g. "APPROX POSITION XYZ"), 0 if
/// none does (or the file cannot be read).
long rinex_header_line(const std::string& base_file, const std::string& label);

}  // namespace plnav
