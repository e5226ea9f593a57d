// run_plan: area points, sky, distance constraints, geometry, optimiser, statistics.
#include "plnav/plan/plan.hpp"

#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/rinex_nav.hpp"

namespace plnav::plan {
namespace {

/// Below this distance (m) a transmitter sits on the receiver: plnav's LS refuses the row.
constexpr double kMinSeparation_m = 0.1;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Area points (ENU) and, for a trajectory with its own times, the epochs.
void area_points(const PlanConfig& c, PlanRun& run) {
  if (c.area == AreaKind::kGrid) {
    const auto count = [&](double lo, double hi) {
      return static_cast<size_t>(std::floor((hi - lo) / c.spacing_m + 1e-9)) + 1;
    };
    run.grid_nx = count(c.east_min_m, c.east_max_m);
    run.grid_ny = count(c.north_min_m, c.north_max_m);
    for (size_t j = 0; j < run.grid_ny; ++j)
      for (size_t i = 0; i < run.grid_nx; ++i)
        run.points_enu_m.push_back({c.east_min_m + double(i) * c.spacing_m,
                                    c.north_min_m + double(j) * c.spacing_m, c.antenna_height_m});
    return;
  }
  if (c.area == AreaKind::kPoints) {
    run.points_enu_m = c.points_enu_m;
    return;
  }
  std::vector<TruthPoint> truth;
  try {
    truth = read_truth_csv(c.trajectory_file);
  } catch (const InputError& e) {
    if (e.line() > 0) throw;  // a bad row: the trajectory file's own line
    throw InputError(c.path, c.area_line,
                     std::string("empty area or unreadable trajectory: ") + e.what());
  }
  if (truth.empty())
    throw InputError(c.path, c.area_line, "empty area: " + c.trajectory_file + " has no rows");
  const EnuFrame f(c.origin_ecef_m);
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3d enu = f.enu_from_ecef(truth[i].p_ant_ecef_m);
    if (std::hypot(enu.x(), enu.y()) > 20000.0 || std::abs(enu.z()) > 5000.0)
      throw InputError(c.trajectory_file, long(i) + 2,
                       "trajectory point outside the local ENU datum of the area (more than "
                       "20 km or 5 km up from the origin)");
    run.points_enu_m.push_back(enu);
    if (c.use_file_times) run.epochs.push_back(truth[i].time);
  }
}

/// Splits the candidates by the distance constraints (to every area point).
void filter_candidates(const PlanConfig& c, const std::vector<Eigen::Vector3d>& pts_ecef,
                       PlanRun& run) {
  for (const SiteSpec& s : c.candidates) {
    double dmin = std::numeric_limits<double>::infinity(), dmax = 0.0;
    for (const auto& p : pts_ecef) {
      const double d = (s.ecef_m - p).norm();
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    std::string why;
    if (dmin < std::max(c.min_distance_m, kMinSeparation_m))
      why = fmt::format("{:.2f} m from the nearest area point (min_distance_m {:.2f})", dmin,
                        std::max(c.min_distance_m, kMinSeparation_m));
    else if (c.max_distance_m > 0.0 && dmax > c.max_distance_m)
      why = fmt::format("{:.1f} m from the farthest area point (max_distance_m {:.1f})", dmax,
                        c.max_distance_m);
    if (why.empty())
      run.candidates.push_back(s);
    else
      run.rejected.push_back({s, why});
  }
  if (static_cast<int>(run.candidates.size()) < c.optimiser.k)
    throw InputError(c.path, c.k_line,
                     fmt::format("k = {} but only {} of {} candidate sites meet the distance "
                                 "constraints",
                                 c.optimiser.k, run.candidates.size(), c.candidates.size()));
}

std::vector<Transmitter> transmitters(const std::vector<SiteSpec>& s) {
  std::vector<Transmitter> t;
  for (const auto& x : s)
    t.push_back({x.id, x.ecef_m, x.sigma_m});
  return t;
}

/// RINEX ids: the fixed sites keep theirs; the others get E51, E52, ... in order (fixed
/// first, then the chosen sites), skipping ids already used.
void assign_sats(PlanRun& run) {
  std::set<int> used;
  for (const auto& f : run.config.fixed)
    if (f.sat) used.insert(f.sat->index());
  int prn = 51;
  const auto next = [&] {
    while (used.count(SatId{GnssSystem::kGalileo, prn}.index()) && prn < 99)
      ++prn;
    const SatId id{GnssSystem::kGalileo, prn};
    used.insert(id.index());
    return id.to_string();
  };
  for (const auto& f : run.config.fixed)
    run.sats_of_fixed.push_back(f.sat ? f.sat->to_string() : next());
  for (size_t i = 0; i < run.result.best.sites.size(); ++i)
    run.sats_of_chosen.push_back(next());
}

/// Refuses an area where no set of k new pseudolites can give a single solution: at no sample
/// do the satellites and fixed pseudolites plus k more reach 4 signals. The message names the
/// keys that decide it.
void check_enough_signals(const PlanConfig& c, const Geometry& g) {
  int max_signals = 0, max_sats = 0;
  for (size_t i = 0; i < g.n_samples(); ++i) {
    max_signals = std::max<int>(max_signals, g.base[i].n_signals);
    max_sats = std::max<int>(max_sats, g.sample_n_sats[i]);
  }
  if (max_signals + c.optimiser.k >= 4) return;
  throw InputError(
      c.path, c.area_line,
      fmt::format("nothing in the area is solvable: at most {} GPS satellites pass "
                  "signals.elevation_mask_deg ({:g} deg){} at any point and epoch; with {} "
                  "fixed pseudolite(s) and candidates.k = {} that is {} signals where LS needs 4 "
                  "(lower the masks, or add pseudolites)",
                  max_sats, c.geometry.elev_mask_rad / kDegToRad,
                  c.geometry.rover_sky.empty() ? "" : " and signals.rover_sky_mask",
                  max_signals - max_sats, c.optimiser.k, max_signals + c.optimiser.k));
}

/// Refuses a chosen set that leaves every sample without a solution (enough signals somewhere,
/// but a singular geometry everywhere, e.g. every transmitter in one line).
void check_solvable(const PlanConfig& c, const SetStats& chosen) {
  if (chosen.n_samples == 0 || chosen.unsolvable_share < 1.0) return;
  throw InputError(
      c.path, c.area_line,
      fmt::format("nothing in the area is solvable with the chosen set: every (point, epoch) "
                  "sample has fewer than 4 signals ({:.1f} %) or a singular geometry, so every "
                  "set scores objective.unsolvable_value and no choice means anything",
                  100.0 * chosen.lt4_share));
}

}  // namespace

PlanRun run_plan(const PlanConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanRun run;
  run.config = cfg;
  area_points(cfg, run);
  if (run.points_enu_m.empty()) throw InputError(cfg.path, cfg.area_line, "empty area");
  const EnuFrame frame(cfg.origin_ecef_m);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& e : run.points_enu_m)
    pts.push_back(frame.ecef_from_enu(e));
  const bool own = cfg.area == AreaKind::kTrajectory && cfg.use_file_times;
  if (!own) run.epochs = cfg.epochs();

  const NavData nav = read_rinex_nav(cfg.nav_file);
  const EphemerisStore store(nav);
  std::vector<SkyEpoch> sky;
  for (size_t i = 0; i < run.epochs.size(); ++i) {
    sky.push_back(sky_from_ephemeris(store, run.epochs[i], own ? pts[i] : cfg.origin_ecef_m));
    if (sky.back().sats.size() < 4)
      throw InputError(
          cfg.path, own ? cfg.area_line : cfg.time_line,
          fmt::format("time span outside the nav validity: at {} GPST only {} GPS "
                      "satellites have a valid broadcast record in {}",
                      run.epochs[i].to_string(0), sky.back().sats.size(), cfg.nav_file));
  }
  filter_candidates(cfg, pts, run);
  const std::vector<Transmitter> fixed = transmitters(cfg.fixed);
  const std::vector<Transmitter> cands = transmitters(run.candidates);
  run.geometry = build_geometry(pts, sky, own, fixed, cfg.geometry, cfg.threads);
  run.geometry_s = seconds_since(t0);
  check_enough_signals(cfg, run.geometry);

  const auto t1 = std::chrono::steady_clock::now();
  const Evaluator ev(run.geometry, cands, cfg.objective, cfg.geometry, cfg.threads);
  run.result = optimise(ev, cfg.optimiser);
  run.optimise_s = seconds_since(t1);
  run.none = ev.stats(run.geometry.base);
  const State after = ev.with(run.geometry.base, run.result.best.sites);
  run.chosen = ev.stats(after);
  check_solvable(cfg, run.chosen);
  run.before = ev.point_stats(run.geometry.base);
  run.after = ev.point_stats(after);
  for (size_t i = 0; i < run.result.value_alone.size(); ++i)
    if (run.best_single < 0 ||
        run.result.value_alone[i] < run.result.value_alone[size_t(run.best_single)])
      run.best_single = static_cast<int>(i);
  // A "best" single site that improves nothing (every one scores the no-PL objective) is the
  // first of equals, not a finding: leave it out.
  if (run.best_single >= 0 &&
      !(run.result.value_alone[size_t(run.best_single)] < run.result.objective_none))
    run.best_single = -1;
  if (run.best_single >= 0)
    run.best_single_stats = ev.stats(ev.with(run.geometry.base, {run.best_single}));
  assign_sats(run);
  return run;
}

}  // namespace plnav::plan
