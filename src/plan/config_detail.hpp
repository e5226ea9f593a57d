#pragma once
/// @file config_detail.hpp
/// Pieces of the PLAN.yaml schema shared by config.cpp (parsing, the checks of two keys),
/// config_schema.cpp (site, area, time, signals, objective, optimiser) and config_sites.cpp
/// (pseudolite sites, candidate segments and polygons).

#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

#include "plnav/core/limits.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/plan/config.hpp"

namespace plnav::plan {

/// Sites and area points must lie within this horizontal distance (m) and height (m) of the
/// origin: the local ENU tangent plane of the area is the datum every ENU key refers to, and a
/// site kilometres away is almost always a swapped lat/lon or a unit slip (limits.hpp).
inline constexpr double kDatumHorizontal_m = limits::kMaxAreaHorizontal_m;
inline constexpr double kDatumVertical_m = limits::kMaxAreaVertical_m;

/// Sizes the planner refuses before allocating (not physical, so not in limits.hpp): a typo in
/// a spacing or a step must not ask for gigabytes.
inline constexpr double kMaxGridPoints = 4.0e6;   ///< area.grid points
inline constexpr double kMaxEpochs = 1.0e5;       ///< time.duration_s / time.step_s
inline constexpr size_t kMaxCandidates = 100000;  ///< candidate sites of all forms together
/// Ranges of the planner's own keys (docs/plan.md's table prints them): an epoch step of 1 ms
/// to a day; near-far distance up to 100 km and signal budget up to 10,000 km (beyond either no
/// candidate of a 20 km area is left, or every one is); an unsolvable value that stays a
/// finite cap of DOPs and metre sigmas; C(n, k) up to 1e12 enumerated (days of CPU at most).
inline constexpr double kMinStep_s = 1e-3, kMaxStep_s = 86400.0;
inline constexpr double kMaxMinDistance_m = 1e5, kMaxMaxDistance_m = 1e7;
inline constexpr double kMinUnsolvableValue = 1e-6, kMaxUnsolvableValue = 1e9;
inline constexpr double kMaxExhaustiveCombinations = 1e12;
/// signals.max_gps: the GPS constellation has at most 32 PRNs.
inline constexpr int kMaxGpsSatellites = 32;

/// Throws (at n) when enu lies outside the area's local datum.
void check_datum(const yaml::Reader& r, const YAML::Node& n, const std::string& what,
                 const Eigen::Vector3d& enu_m);

/// One site entry {id, sat?, position_enu_m | position_llh_deg_m | position_ecef_m, sigma_m?}.
SiteSpec read_site_spec(const yaml::Reader& r, const YAML::Node& n, const PlanConfig& c,
                        const std::string& what);

/// signals.fixed_pseudolites (a list of site entries).
schema::Custom fixed_pseudolites_key(PlanConfig& c);
/// The keys of the candidates section (k, distances, sites, segments, polygons).
void candidates_section(schema::Visitor& v, PlanConfig& c);
/// After reading: distances, duplicate ids, k against the candidates (at the candidates map).
void check_candidates(const yaml::Reader& r, const YAML::Node& n, PlanConfig& c);

namespace plan_keys {

/// A flow YAML list of shortest round-trip numbers.
inline YAML::Node flow_numbers(std::initializer_list<double> xs) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (double x : xs)
    n.push_back(schema::number_node(x));
  return n;
}
inline YAML::Node flow_vec3(const Eigen::Vector3d& v) {
  return flow_numbers({v.x(), v.y(), v.z()});
}
/// An empty flow map or list.
inline YAML::Node flow_node(YAML::NodeType::value type) {
  YAML::Node n(type);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace plan_keys
}  // namespace plnav::plan
