#pragma once
/// @file config_detail.hpp
/// Pieces of the PLAN.yaml reader shared by config.cpp and config_sites.cpp.

#include <string>

#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/plan/config.hpp"

namespace plnav::plan {

/// Sites and area points must lie within this horizontal distance (m) and height (m) of the
/// origin: the local ENU tangent plane of the area is the datum every ENU key refers to, and a
/// site kilometres away is almost always a swapped lat/lon or a unit slip (limits.hpp).
inline constexpr double kDatumHorizontal_m = limits::kMaxAreaHorizontal_m;
inline constexpr double kDatumVertical_m = limits::kMaxAreaVertical_m;

/// Throws (at n) when enu lies outside the area's local datum.
void check_datum(const yaml::Reader& r, const YAML::Node& n, const std::string& what,
                 const Eigen::Vector3d& enu_m);

/// One site entry {id, sat?, position_enu_m | position_llh_deg_m | position_ecef_m, sigma_m?}.
SiteSpec read_site_spec(const yaml::Reader& r, const YAML::Node& n, const PlanConfig& c,
                        const std::string& what);

/// The candidates section (k, distances, sites, segments, polygons).
void read_candidates(const yaml::Reader& r, const YAML::Node& n, PlanConfig& c);

}  // namespace plnav::plan
