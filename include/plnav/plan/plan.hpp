#pragma once
/// @file plan.hpp
/// `plnav plan`: from a PlanConfig to the chosen pseudolite sites, their objective values and
/// the per-point maps before (fixed pseudolites only) and after (plus the chosen ones).

#include <string>
#include <utility>
#include <vector>

#include "plnav/plan/config.hpp"
#include "plnav/plan/evaluator.hpp"
#include "plnav/plan/geometry.hpp"
#include "plnav/plan/optimiser.hpp"

namespace plnav::plan {

/// A candidate left out by the distance constraints, and why.
struct RejectedSite {
  SiteSpec site;
  std::string reason;
};

struct PlanRun {
  PlanConfig config;
  std::vector<Eigen::Vector3d> points_enu_m;  ///< Area points, ENU at the origin (m).
  size_t grid_nx = 0, grid_ny = 0;            ///< Grid columns (east) and rows (north); 0: none.
  std::vector<GpsTime> epochs;
  std::vector<SiteSpec> candidates;  ///< Feasible candidates (optimiser index order).
  std::vector<RejectedSite> rejected;
  Geometry geometry;
  OptimiserResult result;
  SetStats none;    ///< Fixed pseudolites only.
  SetStats chosen;  ///< Plus the chosen sites.
  /// Candidate with the best value alone; -1 without candidates or when no single site
  /// improves on the fixed pseudolites alone.
  int best_single = -1;
  SetStats best_single_stats;
  std::vector<PointStats> before, after;      ///< Per area point.
  std::vector<std::string> sats_of_fixed;     ///< RINEX ids of the fixed sites (pl.yaml).
  std::vector<std::string> sats_of_chosen;    ///< RINEX ids given to the chosen sites.
  double geometry_s = 0.0, optimise_s = 0.0;  ///< Wall times.
};

/// Loads the nav file (and trajectory), builds the geometry and runs the optimiser. Throws
/// InputError (the plan file and line) for a time span outside the nav validity, for k above
/// the candidates meeting the distance constraints, for an area where nothing is solvable
/// (fewer than 4 signals possible at every sample, or the chosen set solves no sample; at the
/// area line, naming the cause) and for bad referenced files.
PlanRun run_plan(const PlanConfig& cfg);

/// Writes plan.json, pl.yaml, grid.csv, resolved.yaml and the SVG maps into out_dir (created);
/// returns the file names written.
std::vector<std::string> write_plan_outputs(const PlanRun& run, const std::string& out_dir);

/// The pl.yaml text (load_pl_config format): the fixed pseudolites, then the chosen sites.
std::string plan_pl_yaml(const PlanRun& run);
/// The resolved.yaml text: describe(run.config) with the file names made absolute, so that
/// load_plan_config of the written file gives run.config back (up to those names).
std::string plan_resolved_yaml(const PlanRun& run);
/// The plan.json text.
std::string plan_json(const PlanRun& run);
/// The grid.csv text: one row per area point.
std::string plan_grid_csv(const PlanRun& run);
/// The summary `plnav plan` prints: problem size, objective, the no-PL, best-single and chosen
/// sets (mean, p95, max, share with < 4 signals), the method, whether the set is proven optimal,
/// and the wall times.
std::string plan_summary(const PlanRun& run);

}  // namespace plnav::plan
