#pragma once
/// @file config.hpp
/// PLAN.yaml: the site, the area, the time span, the signals, the candidate pseudolite sites,
/// the objective and the optimiser. Every key, unit and default: docs/plan.md (its key table is
/// generated from plan_schema). Unknown or duplicate keys, values of the wrong type or range, a
/// site outside the local ENU datum of the area, k larger than the candidates and an empty area
/// are InputErrors naming file and line.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/plan/evaluator.hpp"
#include "plnav/plan/geometry.hpp"
#include "plnav/plan/optimiser.hpp"

namespace plnav::plan {

/// A pseudolite site (fixed or candidate), resolved to ECEF and ENU at the origin.
struct SiteSpec {
  std::string id;
  Eigen::Vector3d ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();  ///< ENU w.r.t. the origin (m).
  double sigma_m = 0.5;                             ///< Undifferenced code sigma (m).
  std::optional<SatId> sat;                         ///< RINEX id of its signal, when given.
  long line = 0;                                    ///< Line of its entry.
  /// The position as written, printed back by describe(): its key (`position_enu_m`,
  /// `position_llh_deg_m` or `position_ecef_m`) and its three numbers in that key's unit.
  std::string position_key;
  Eigen::Vector3d position_given = Eigen::Vector3d::Zero();
};

/// candidates.segments[]: sites evenly spaced from from_enu_m to to_enu_m, both ends included.
struct SegmentSpec {
  std::string id;
  Eigen::Vector3d from_enu_m = Eigen::Vector3d::Zero(), to_enu_m = Eigen::Vector3d::Zero();
  double spacing_m = 0.0;  ///< Largest gap between neighbours (m).
  double sigma_m = 0.5;    ///< Code sigma of its sites (m; default signals.pl_sigma_m).
  long line = 0;
};

/// candidates.polygons[]: a lattice at spacing_m inside the polygon, at height up_m.
struct PolygonSpec {
  std::string id;
  std::vector<Eigen::Vector2d> vertices_en_m;  ///< ENU east, north (m), at least 3.
  double up_m = 0.0, spacing_m = 0.0;          ///< ENU up of the sites, lattice step (m).
  double sigma_m = 0.5;                        ///< Code sigma of its sites (m).
  long line = 0;
};

enum class AreaKind : uint8_t { kGrid, kPoints, kTrajectory };

struct PlanConfig {
  std::string path;  ///< The PLAN.yaml file (error messages).
  // site
  std::string nav_file;  ///< Resolved against the config's folder.
  long nav_line = 0;
  Llh origin;  ///< ENU origin (WGS84).
  Eigen::Vector3d origin_ecef_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> base_enu_m;  ///< Base marker on the maps (m).
  // area
  AreaKind area = AreaKind::kGrid;
  long area_line = 0;
  double east_min_m = 0, east_max_m = 0, north_min_m = 0, north_max_m = 0, spacing_m = 0;
  double antenna_height_m = 0.0;              ///< Grid plane: ENU up of the rover antenna (m).
  std::vector<Eigen::Vector3d> points_enu_m;  ///< kPoints.
  std::string trajectory_file;                ///< kTrajectory: truth.csv (antenna positions).
  bool use_file_times = false;                ///< kTrajectory: each point only at its own time tag.
  // time
  GpsTime start;
  double duration_s = 0.0, step_s = 60.0;
  long time_line = 0;
  // signals
  GeometryOptions geometry;
  double pl_sigma_m = 0.5;  ///< Default sigma of pseudolites (m).
  std::vector<SiteSpec> fixed;
  // candidates
  /// Sites, then the samples of the segments, then of the polygons (the optimiser's order).
  std::vector<SiteSpec> candidates;
  std::vector<SiteSpec> candidate_sites;  ///< candidates.sites as given.
  std::vector<SegmentSpec> segments;      ///< candidates.segments as given.
  std::vector<PolygonSpec> polygons;      ///< candidates.polygons as given.
  double min_distance_m = 0.0;  ///< To every area point (near-far); >= 0.1 always applies.
  double max_distance_m = 0.0;  ///< 0: no limit.
  long k_line = 0;
  // objective, optimiser
  Objective objective;
  OptimiserOptions optimiser;
  int threads = 0;  ///< 0: hardware concurrency.

  /// Epochs of the time span: start, start + step, ... up to start + duration (inclusive).
  std::vector<GpsTime> epochs() const;
};

/// Planner threads: 0 (all cores) up to this many.
inline constexpr long kMaxPlanThreads = 256;
/// The one rule for PLAN.yaml optimiser.threads and `plnav plan --threads`: empty when
/// threads is in [0, kMaxPlanThreads], else the message both print after the key's name
/// ("must be an integer in [0, 256] (0 = all cores), got -2").
std::string threads_problem(long threads);

/// Reads PLAN.yaml (throws InputError with file and line).
PlanConfig load_plan_config(const std::string& path);
/// Parses PLAN.yaml text; relative paths resolve against base_dir.
PlanConfig parse_plan_config(const std::string& yaml_text, const std::string& source_name,
                             const std::string& base_dir);

/// The one declaration of every PLAN.yaml key (name, field, range, unit, doc line; see
/// plnav/core/schema.hpp), in file order. parse_plan_config reads through it (plus the checks
/// that involve two keys), describe writes through it, and the docs/plan.md key table is
/// generated from it (plan_keys_markdown). base_dir anchors relative paths when reading.
void plan_schema(schema::Visitor& v, PlanConfig& c, const std::string& base_dir = {});
/// The resolved plan configuration as PLAN.yaml text: every key with the value that runs
/// (defaults filled in, each site's sigma_m written out, the area's one form, no time section
/// with area.use_file_times). parse_plan_config of this text gives c back, field for field
/// (paths as stored: relative ones stay relative to the working directory).
std::string describe(const PlanConfig& c);
/// The docs/plan.md key table (between `<!-- BEGIN GENERATED plan keys -->` and its END
/// marker), defaults those of a default PlanConfig.
std::string plan_keys_markdown();

}  // namespace plnav::plan
