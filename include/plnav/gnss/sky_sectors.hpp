#pragma once
/// @file sky_sectors.hpp
/// Azimuth sectors of obstruction around a receiver (building walls, a garage roof edge): the
/// piece of a sky mask that the simulator's rover sky (sim/sky_mask.hpp, scenario key
/// rover_sky_mask) and the planner's rover sky (PLAN.yaml signals.rover_sky_mask,
/// docs/plan.md) share, with its YAML reader.
///
/// Conventions: azimuth from north through east (rad), elevation above the local horizon (rad).

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "plnav/core/yaml_reader.hpp"

namespace plnav {

/// One azimuth sector of obstruction: satellites in [az_from_rad, az_to_rad) whose elevation is
/// below elevation_rad are hidden. az_from_rad > az_to_rad wraps through north (e.g. 300 deg ..
/// 60 deg); a span of 2 pi (0 .. 2 pi or 2 pi .. 0) is the whole horizon.
struct SkySector {
  double az_from_rad = 0.0;    ///< Sector start, [0, 2 pi] (rad, north through east).
  double az_to_rad = 0.0;      ///< Sector end (exclusive), [0, 2 pi], != az_from_rad (rad).
  double elevation_rad = 0.0;  ///< Obstruction elevation in the sector, [-pi/2, pi/2] (rad).

  /// True when azimuth_rad (any real value; taken modulo 2 pi) lies in the sector.
  bool covers(double azimuth_rad) const;
};

/// The elevation (rad) below which a satellite at azimuth_rad is hidden: the highest of
/// global_mask_rad and the elevations of the sectors that cover the azimuth (obstructions only
/// add: a sector cannot lower the global mask; overlapping sectors give their maximum).
double sector_mask_rad(const std::vector<SkySector>& sectors, double global_mask_rad,
                       double azimuth_rad);

/// A non-empty YAML list of {az_from_deg, az_to_deg, elevation_deg} (az in [0, 360] deg,
/// from != to, elevation in [-90, 90] deg), in radians. `where` names the list in messages
/// (e.g. "rover_sky_mask[].sectors"); every error is an InputError at the offending line.
std::vector<SkySector> parse_sky_sectors(const yaml::Reader& r, const YAML::Node& n,
                                         const std::string& where);

}  // namespace plnav
