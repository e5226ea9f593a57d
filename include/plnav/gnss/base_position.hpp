#pragma once
/// @file base_position.hpp
/// The base position a user gives (a config key or a command-line option) against the one the
/// base file states in its header (APPROX POSITION XYZ).

#include <string>

#include <Eigen/Core>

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

}  // namespace plnav
