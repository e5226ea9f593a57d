// PLAN.yaml reader: top level, site, area, time, signals, objective and optimiser sections.
// Candidate sites, segments and polygons: config_sites.cpp.
#include "plnav/plan/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/gnss/sky_sectors.hpp"

namespace plnav::plan {
namespace {

using yaml::nonneg;
using yaml::Reader;

std::string resolve(const std::string& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute() || base_dir.empty()) return p;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

GpsTime parse_time(const Reader& r, const YAML::Node& n) {
  if (n.IsScalar()) {
    CalendarTime c;
    char tail = 0;
    const int got = std::sscanf(n.Scalar().c_str(), "%d-%d-%d %d:%d:%lf%c", &c.year, &c.month,
                                &c.day, &c.hour, &c.minute, &c.second, &tail);
    if (got != 6 || c.month < 1 || c.month > 12 || c.day < 1 ||
        c.day > days_in_month(c.year, c.month) || c.hour < 0 || c.hour > 23 || c.minute < 0 ||
        c.minute > 59 || c.second < 0 || c.second >= 60 || c.year < 1980 || c.year > 2200)
      r.fail(n, "time.start must be 'YYYY-MM-DD hh:mm:ss' (GPS time) or {week, tow_s}");
    return GpsTime::from_calendar(c);
  }
  r.check_keys(n, {"week", "tow_s"}, "time.start");
  const long week = r.integer(r.require(n, "week", "time.start"), "time.start.week");
  const double tow = r.number(r.require(n, "tow_s", "time.start"), "time.start.tow_s");
  if (week < 0 || tow < 0 || tow >= kSecondsPerWeek) r.fail(n, "time.start out of range");
  return GpsTime::from_week_tow(static_cast<int>(week), tow);
}

void read_site(const Reader& r, const YAML::Node& n, PlanConfig& c, const std::string& dir) {
  r.check_keys(n, {"origin_llh_deg_m", "nav_file", "base_enu_m"}, "site");
  yaml::PositionRules origin_rules;
  origin_rules.what = "site";
  origin_rules.max_height_m = limits::kMaxSiteOriginHeight_m;
  const yaml::Position o =
      yaml::read_position(r.at("site"), n, {"origin_llh_deg_m", "", ""}, origin_rules);
  c.origin = o.llh;
  c.origin_ecef_m = o.ecef_m;
  const YAML::Node nav = r.require(n, "nav_file", "site");
  c.nav_file = resolve(dir, r.text(nav, "nav_file"));
  c.nav_line = yaml::line_of(nav);
  // The base lies in the area's local ENU datum like every site (docs/plan.md): 1e308 m ran
  // with every map scaled to include it.
  if (const YAML::Node b = n["base_enu_m"]) {
    c.base_enu_m = r.vec3(b, "base_enu_m");
    check_datum(r, b, "site.base_enu_m", *c.base_enu_m);
  }
}

void read_area(const Reader& r, const YAML::Node& n, PlanConfig& c, const std::string& dir) {
  r.check_keys(n, {"grid", "points_enu_m", "trajectory_file", "use_file_times"}, "area");
  c.area_line = yaml::line_of(n);
  const int forms =
      (n["grid"] ? 1 : 0) + (n["points_enu_m"] ? 1 : 0) + (n["trajectory_file"] ? 1 : 0);
  if (forms != 1) r.fail(n, "area needs exactly one of grid, points_enu_m, trajectory_file");
  if (n["use_file_times"] && !n["trajectory_file"])
    r.fail(n["use_file_times"], "use_file_times needs trajectory_file");
  if (const YAML::Node g = n["grid"]) {
    c.area = AreaKind::kGrid;
    r.check_keys(g, {"east_m", "north_m", "spacing_m", "antenna_height_m"}, "area.grid");
    const Eigen::VectorXd e = r.numbers(r.require(g, "east_m", "area.grid"), 2, "east_m");
    const Eigen::VectorXd nn = r.numbers(r.require(g, "north_m", "area.grid"), 2, "north_m");
    if (!(e[0] < e[1]) || !(nn[0] < nn[1]))
      r.fail(g, "empty area: east_m and north_m must be [min, max] with min < max");
    c.east_min_m = e[0], c.east_max_m = e[1], c.north_min_m = nn[0], c.north_max_m = nn[1];
    const YAML::Node sp = r.require(g, "spacing_m", "area.grid");
    c.spacing_m = r.number(sp, "spacing_m");
    if (!(c.spacing_m > 0.0)) r.fail(sp, "spacing_m must be > 0");
    const double np = (std::floor((e[1] - e[0]) / c.spacing_m + 1e-9) + 1) *
                      (std::floor((nn[1] - nn[0]) / c.spacing_m + 1e-9) + 1);
    if (np > 4.0e6) r.fail(sp, "grid of more than 4 million points: increase spacing_m");
    c.antenna_height_m = r.number(g, "antenna_height_m", 0.0, {-1000.0, 1000.0}, "m");
    check_datum(r, g, "area.grid", {e[0], nn[0], 0.0});
    check_datum(r, g, "area.grid", {e[1], nn[1], c.antenna_height_m});
  } else if (const YAML::Node p = n["points_enu_m"]) {
    c.area = AreaKind::kPoints;
    if (!p.IsSequence() || p.size() == 0)
      r.fail(p, "empty area: points_enu_m must be a non-empty list of [e, n, u]");
    for (const auto& q : p) {
      c.points_enu_m.push_back(r.vec3(q, "points_enu_m entry"));
      check_datum(r, q, "area point", c.points_enu_m.back());
    }
  } else {
    c.area = AreaKind::kTrajectory;
    c.trajectory_file = resolve(dir, r.text(n["trajectory_file"], "trajectory_file"));
    if (n["use_file_times"]) c.use_file_times = r.boolean(n["use_file_times"], "use_file_times");
  }
}

void read_time(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n, {"start", "duration_s", "step_s"}, "time");
  c.time_line = yaml::line_of(n);
  c.start = parse_time(r, r.require(n, "start", "time"));
  c.duration_s = r.number(n, "duration_s", 0.0, nonneg(limits::kMaxDuration_s), "s");
  c.step_s = r.number(n, "step_s", 60.0, {1e-3, 86400.0}, "s");
  if (c.duration_s / c.step_s > 1.0e5) r.fail(n, "more than 100000 epochs: increase step_s");
}

void read_signals(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n,
               {"max_gps", "elevation_mask_deg", "rover_sky_mask", "sat_sigma_a_m", "sat_sigma_b_m",
                "pl_sigma_m", "fixed_pseudolites"},
               "signals");
  if (const YAML::Node v = n["max_gps"]) {
    const long m = r.integer(v, "max_gps");
    if (m < 0 || m > 32) r.fail(v, "max_gps must be in 0..32 (0 = all)");
    c.geometry.max_gps = static_cast<int>(m);
  }
  c.geometry.elev_mask_rad =
      r.number(n, "elevation_mask_deg", 15.0,
               {limits::kMinElevationMask_deg, limits::kMaxElevationMask_deg}, "deg") *
      kDegToRad;
  // The simulator's sector list and reader (gnss/sky_sectors.hpp), one mask for the whole area.
  if (const YAML::Node m = n["rover_sky_mask"])
    c.geometry.rover_sky = parse_sky_sectors(r, m, "signals.rover_sky_mask");
  // 0 switches a term off; else at least 1 um (limits.hpp), like every range sigma.
  const yaml::Range sigma = yaml::zero_or(limits::kMinRangeSigma_m, 1e3);
  c.geometry.sat_sigma_a_m = r.number(n, "sat_sigma_a_m", 0.3, sigma, "m");
  c.geometry.sat_sigma_b_m = r.number(n, "sat_sigma_b_m", 0.3, sigma, "m");
  if (!(c.geometry.sat_sigma_a_m + c.geometry.sat_sigma_b_m > 0.0))
    r.fail(n, "sat_sigma_a_m and sat_sigma_b_m cannot both be 0");
  c.pl_sigma_m = r.number(n, "pl_sigma_m", 0.5, {1e-3, 1e3}, "m");
  if (const YAML::Node f = n["fixed_pseudolites"]) {
    if (!f.IsSequence()) r.fail(f, "fixed_pseudolites must be a list of sites");
    for (const auto& s : f)
      c.fixed.push_back(read_site_spec(r, s, c, "fixed pseudolite"));
  }
}

void read_objective(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n, {"metric", "statistic", "unsolvable_value"}, "objective");
  if (const YAML::Node m = n["metric"]) {
    const std::string s = r.text(m, "metric");
    const Metric all[] = {Metric::kPdop, Metric::kHdop, Metric::kVdop, Metric::kGdop,
                          Metric::kSigma3d};
    bool ok = false;
    for (Metric x : all)
      if (s == to_string(x)) c.objective.metric = x, ok = true;
    if (!ok) r.fail(m, "metric must be pdop, hdop, vdop, gdop or sigma3d_m, got '" + s + "'");
  }
  if (const YAML::Node m = n["statistic"]) {
    const std::string s = r.text(m, "statistic");
    if (s == "mean")
      c.objective.statistic = Statistic::kMean;
    else if (s == "p95")
      c.objective.statistic = Statistic::kP95;
    else if (s == "max")
      c.objective.statistic = Statistic::kMax;
    else
      r.fail(m, "statistic must be mean, p95 or max, got '" + s + "'");
  }
  c.objective.unsolvable_value = r.number(n, "unsolvable_value", 100.0, {1e-6, 1e9}, "");
}

void read_optimiser(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n,
               {"method", "exhaustive_max_combinations", "max_swap_passes", "restarts", "threads"},
               "optimiser");
  if (const YAML::Node m = n["method"]) {
    const std::string s = r.text(m, "method");
    if (s == "auto")
      c.optimiser.method = Method::kAuto;
    else if (s == "exhaustive")
      c.optimiser.method = Method::kExhaustive;
    else if (s == "greedy_swap")
      c.optimiser.method = Method::kGreedySwap;
    else
      r.fail(m, "method must be auto, exhaustive or greedy_swap, got '" + s + "'");
  }
  c.optimiser.exhaustive_max_combinations =
      r.number(n, "exhaustive_max_combinations", 5000.0, {0.0, 1e12}, "");
  c.optimiser.max_swap_passes = static_cast<int>(r.integer(n, "max_swap_passes", 50, 0, 1000000));
  c.optimiser.restarts =
      static_cast<int>(r.integer(n, "restarts", OptimiserOptions{}.restarts, 1, 1000000));
  if (const YAML::Node t = n["threads"]) {
    const long v = r.integer(t, "optimiser.threads");
    const std::string problem = threads_problem(v);
    if (!problem.empty()) r.fail_key(t, "optimiser.threads", problem);
    c.threads = static_cast<int>(v);
  }
}

}  // namespace

std::string threads_problem(long threads) {
  if (threads >= 0 && threads <= kMaxPlanThreads) return {};
  return fmt::format("must be an integer in [0, {}] (0 = all cores), got {}", kMaxPlanThreads,
                     threads);
}

std::vector<GpsTime> PlanConfig::epochs() const {
  std::vector<GpsTime> out;
  const long n = static_cast<long>(std::floor(duration_s / step_s + 1e-9)) + 1;
  for (long i = 0; i < n; ++i)
    out.push_back(start + double(i) * step_s);
  return out;
}

PlanConfig parse_plan_config(const std::string& text, const std::string& source_name,
                             const std::string& base_dir) {
  const YAML::Node root = yaml::load_text(text, source_name);
  const Reader r(source_name);
  r.check_keys(root, {"site", "area", "time", "signals", "candidates", "objective", "optimiser"},
               "the plan");
  PlanConfig c;
  c.path = source_name;
  read_site(r, r.require(root, "site", "the plan"), c, base_dir);
  read_area(r, r.require(root, "area", "the plan"), c, base_dir);
  if (c.use_file_times) {
    if (root["time"]) r.fail(root["time"], "time is not used with area.use_file_times: true");
  } else {
    read_time(r, r.require(root, "time", "the plan"), c);
  }
  if (root["signals"]) read_signals(r, root["signals"], c);
  read_candidates(r, r.require(root, "candidates", "the plan"), c);
  if (root["objective"]) read_objective(r, root["objective"], c);
  c.geometry.weighted = c.objective.metric == Metric::kSigma3d;
  if (root["optimiser"]) read_optimiser(r, root["optimiser"], c);
  return c;
}

PlanConfig load_plan_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the plan file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_plan_config(ss.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace plnav::plan
