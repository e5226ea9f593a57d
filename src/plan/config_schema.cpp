// The one declaration of every PLAN.yaml key (docs/plan.md "PLAN.yaml" is generated from it):
// site, area, time, signals, objective and optimiser; the candidates section and the site lists
// are in config_sites.cpp, the checks that involve two keys in config.cpp (check_plan).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/gnss/sky_sectors.hpp"

namespace plnav::plan {
namespace {

using plan_keys::flow_node;
using plan_keys::flow_numbers;
using plan_keys::flow_vec3;
using schema::Custom;
using schema::number_node;
using yaml::Reader;

double plan_rad_of_deg(double x) {
  return x * kDegToRad;
}
double plan_deg_of_rad(double x) {
  return x / kDegToRad;
}
/// Degrees stored as radians as the readers convert them (x * kDegToRad): printed as the
/// shortest degrees that convert back exactly (schema::scaled_text).
const schema::Scale kDeg = {plan_rad_of_deg, plan_deg_of_rad};

std::string resolve(const std::string& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute() || base_dir.empty()) return p;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

/// A file name key, resolved against base_dir when read; default_text documents a required
/// key (check_plan checks the presence).
Custom path_key(const std::string& name, std::string& field, const std::string& base_dir,
                std::string_view doc, std::string_view default_text) {
  return {"path",
          "",
          doc,
          [name, &field, base_dir](const Reader& r, const YAML::Node&, const YAML::Node& v) {
            field = resolve(base_dir, r.text(v, name));
          },
          [&field]() -> std::optional<YAML::Node> {
            if (field.empty()) return std::nullopt;
            return YAML::Node(field);
          },
          default_text};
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

void site_section(schema::Visitor& v, PlanConfig& c, const std::string& base_dir) {
  v.custom(
      "origin_llh_deg_m",
      {"deg, deg, m", "\\|lat\\| <= 90, \\|lon\\| <= 360, h in [-1000, 10000]",
       "ENU origin (WGS84, ellipsoidal height): the tangent plane every ENU key refers to",
       [&c](const Reader& r, const YAML::Node& map, const YAML::Node&) {
         yaml::PositionRules rules;
         rules.what = "site";
         rules.max_height_m = limits::kMaxSiteOriginHeight_m;
         const yaml::Position o = yaml::read_position(r, map, {"origin_llh_deg_m", "", ""}, rules);
         c.origin = o.llh;
         c.origin_ecef_m = o.ecef_m;
       },
       [&c] {
         return std::optional<YAML::Node>(
             flow_numbers({c.origin.lat_deg, c.origin.lon_deg, c.origin.h_m}));
       },
       "required"});
  v.custom("nav_file", path_key("nav_file", c.nav_file, base_dir,
                                "RINEX navigation file (GPS broadcast ephemeris), relative to "
                                "the plan file",
                                "required"));
  // The base lies in the area's local ENU datum like every site (docs/plan.md): 1e308 m ran
  // with every map scaled to include it.
  v.custom("base_enu_m",
           {"m", "within the area's local datum",
            "base station, drawn on the maps only; within the area's local datum (20 km "
            "horizontal, 5 km up) like every site",
            [&c](const Reader& r, const YAML::Node&, const YAML::Node& b) {
              c.base_enu_m = r.vec3(b, "base_enu_m");
              check_datum(Reader(r.file()), b, "site.base_enu_m", *c.base_enu_m);
            },
            [&c]() -> std::optional<YAML::Node> {
              if (!c.base_enu_m) return std::nullopt;
              return flow_vec3(*c.base_enu_m);
            },
            "none"});
}

/// [min, max] of area.grid.east_m / north_m (min < max: check_plan).
Custom extent_key(double& lo, double& hi, std::string_view doc) {
  return {"m",
          "[min, max], min < max",
          doc,
          [&lo, &hi](const Reader& r, const YAML::Node& map, const YAML::Node& v) {
            (void)map;
            const Eigen::VectorXd x = r.numbers(v, 2, "extent");
            lo = x[0], hi = x[1];
          },
          [&lo, &hi] {
            return std::optional<YAML::Node>(flow_numbers({lo, hi}));
          },
          "required"};
}

void area_section(schema::Visitor& v, PlanConfig& c, const std::string& base_dir) {
  v.when(c.area == AreaKind::kGrid, [&] {
    v.section("grid", [&] {
      v.custom("east_m", extent_key(c.east_min_m, c.east_max_m,
                                    "`[min, max]` east of the grid (else \"empty area\")"));
      v.custom("north_m", extent_key(c.north_min_m, c.north_max_m,
                                     "`[min, max]` north of the grid (else \"empty area\")"));
      v.custom("spacing_m",
               {"m", "> 0, at most 4e6 points", "grid step; points at min, min + step, ... <= max",
                [&c](const Reader& r, const YAML::Node&, const YAML::Node& sp) {
                  c.spacing_m = r.number(sp, "spacing_m", yaml::positive(), "m");
                },
                [&c] { return std::optional<YAML::Node>(number_node(c.spacing_m)); }, "required"});
      v.number("antenna_height_m", c.antenna_height_m,
               {-limits::kMaxPlanAntennaHeight_m, limits::kMaxPlanAntennaHeight_m}, "m",
               "rover antenna: ENU up of the grid plane");
    });
  });
  v.when(c.area == AreaKind::kPoints, [&] {
    v.custom("points_enu_m",
             {"m", "non-empty list of [e, n, u]",
              "instead of `grid`: the area's points, each within the local datum",
              [&c](const Reader& r, const YAML::Node&, const YAML::Node& p) {
                const Reader root(r.file());
                c.area = AreaKind::kPoints;
                if (!p.IsSequence() || p.size() == 0)
                  root.fail(p, "empty area: points_enu_m must be a non-empty list of [e, n, u]");
                for (const auto& q : p) {
                  c.points_enu_m.push_back(root.vec3(q, "points_enu_m entry"));
                  check_datum(root, q, "area point", c.points_enu_m.back());
                }
              },
              [&c] {
                YAML::Node list = flow_node(YAML::NodeType::Sequence);
                for (const Eigen::Vector3d& p : c.points_enu_m)
                  list.push_back(flow_vec3(p));
                return std::optional<YAML::Node>(list);
              },
              "none"});
  });
  v.when(c.area == AreaKind::kTrajectory, [&] {
    Custom t = path_key("trajectory_file", c.trajectory_file, base_dir,
                        "instead of `grid`: a `truth.csv` (docs/io.md); its antenna positions "
                        "are the area",
                        "none");
    const auto read = t.read;
    t.read = [&c, read](const Reader& r, const YAML::Node& map, const YAML::Node& n) {
      c.area = AreaKind::kTrajectory;
      read(r, map, n);
    };
    v.custom("trajectory_file", t);
    v.boolean("use_file_times", c.use_file_times,
              "with `trajectory_file`: each point only at its own time tag (then no `time` "
              "section)");
  });
}

void time_section(schema::Visitor& v, PlanConfig& c) {
  v.custom("start", {"GPS time", "`\"YYYY-MM-DD hh:mm:ss\"` or `{week, tow_s}`",
                     "first epoch (GPS time scale); printed as `{week, tow_s}`",
                     [&c](const Reader& r, const YAML::Node&, const YAML::Node& n) {
                       c.start = parse_time(Reader(r.file()), n);
                     },
                     [&c] {
                       YAML::Node n = flow_node(YAML::NodeType::Map);
                       n["week"] = std::to_string(c.start.week);
                       n["tow_s"] = number_node(c.start.tow_s);
                       return std::optional<YAML::Node>(n);
                     },
                     "required"});
  v.number("duration_s", c.duration_s, yaml::nonneg(limits::kMaxDuration_s), "s",
           "span; every epoch needs >= 4 GPS satellites with a valid record, else \"time span "
           "outside the nav validity\" (at the `time` line)");
  v.number("step_s", c.step_s, {kMinStep_s, kMaxStep_s}, "s", "epoch step (at most 100000 epochs)");
}

void signals_section(schema::Visitor& v, PlanConfig& c) {
  GeometryOptions& g = c.geometry;
  // 0 switches a term off; else at least 1 um (limits.hpp), like every range sigma.
  const yaml::Range sat_sigma = yaml::zero_or(limits::kMinRangeSigma_m, limits::kMaxPlanSigma_m);
  v.integer("max_gps", g.max_gps, 0, kMaxGpsSatellites, "",
            "the N highest GPS satellites above the mask, 0 = all");
  v.scaled("elevation_mask_deg", g.elev_mask_rad, kDeg,
           {limits::kMinElevationMask_deg, limits::kMaxElevationMask_deg}, "deg",
           "satellite elevation mask; the default is `plnav ls`'s (kDefaultElevationMaskDeg, "
           "RTKLIB's)");
  v.custom("rover_sky_mask",
           {"deg", "az in [0, 360], from != to; elevation in [-90, 90]",
            "the rover's obstructed sky at every point and epoch: a non-empty list of "
            "`{az_from_deg, az_to_deg, elevation_deg}` (wraps through north when from > to), as "
            "the scenario's `rover_sky_mask[].sectors` (Model, \"Sky mask\")",
            [&g](const Reader& r, const YAML::Node&, const YAML::Node& m) {
              // The simulator's sector list and reader (gnss/sky_sectors.hpp).
              g.rover_sky = parse_sky_sectors(Reader(r.file()), m, "signals.rover_sky_mask");
            },
            [&g]() -> std::optional<YAML::Node> {
              if (g.rover_sky.empty()) return std::nullopt;
              YAML::Node list = flow_node(YAML::NodeType::Sequence);
              for (const SkySector& s : g.rover_sky) {
                YAML::Node e = flow_node(YAML::NodeType::Map);
                e["az_from_deg"] = schema::scaled_text(s.az_from_rad, kDeg);
                e["az_to_deg"] = schema::scaled_text(s.az_to_rad, kDeg);
                e["elevation_deg"] = schema::scaled_text(s.elevation_rad, kDeg);
                list.push_back(e);
              }
              return std::optional<YAML::Node>(list);
            },
            "none"});
  v.number("sat_sigma_a_m", g.sat_sigma_a_m, sat_sigma, "m",
           "LS weighting a (constant term), for `sigma3d_m`; not both a and b 0");
  v.number("sat_sigma_b_m", g.sat_sigma_b_m, sat_sigma, "m",
           "LS weighting b (over sin(elevation)), for `sigma3d_m`");
  v.number("pl_sigma_m", c.pl_sigma_m, {limits::kMinPlanPseudoliteSigma_m, limits::kMaxPlanSigma_m},
           "m", "default PL sigma (of the sites without `sigma_m`), for `sigma3d_m`");
  v.custom("fixed_pseudolites", fixed_pseudolites_key(c));
}

void objective_section(schema::Visitor& v, Objective& o) {
  v.choice("metric", o.metric,
           {{"pdop", Metric::kPdop},
            {"hdop", Metric::kHdop},
            {"vdop", Metric::kVdop},
            {"gdop", Metric::kGdop},
            {"sigma3d_m", Metric::kSigma3d}},
           "per sample: a DOP (unitless) or `sigma3d_m`, the predicted LS 3D sigma (m)");
  v.choice("statistic", o.statistic,
           {{"mean", Statistic::kMean}, {"p95", Statistic::kP95}, {"max", Statistic::kMax}},
           "over all samples: `mean`, `p95` (nearest rank: the ceil(0.95 n)-th smallest) or "
           "`max`");
  v.number("unsolvable_value", o.unsolvable_value, {kMinUnsolvableValue, kMaxUnsolvableValue},
           "metric unit", "value of a sample without a solution, and the cap of every value");
}

void optimiser_section(schema::Visitor& v, PlanConfig& c) {
  OptimiserOptions& o = c.optimiser;
  v.choice("method", o.method,
           {{"auto", Method::kAuto},
            {"exhaustive", Method::kExhaustive},
            {"greedy_swap", Method::kGreedySwap}},
           "`auto`: exhaustive up to `exhaustive_max_combinations` sets, else greedy + swap");
  v.number("exhaustive_max_combinations", o.exhaustive_max_combinations,
           {0.0, kMaxExhaustiveCombinations}, "", "`auto`: exhaustive up to this C(n, k)");
  v.integer("max_swap_passes", o.max_swap_passes, 0, 1000000, "", "swap passes per greedy run");
  v.integer("restarts", o.restarts, 1, 1000000, "",
            "greedy + swap runs from the 1st, 2nd, ... best single site");
  v.custom("threads",
           {"", "integer in [0, 256]",
            "threads, 0 = all cores. `--threads` overrides it under the same rule and message "
            "(`--threads: must be an integer in [0, 256] (0 = all cores), got -2`)",
            [&c](const Reader& r, const YAML::Node&, const YAML::Node& t) {
              const long n = r.integer(t, "threads");
              const std::string problem = threads_problem(n);
              if (!problem.empty()) r.fail_key(t, "threads", problem);
              c.threads = static_cast<int>(n);
            },
            [&c] { return std::optional<YAML::Node>(std::to_string(c.threads)); }});
}

}  // namespace

void plan_schema(schema::Visitor& v, PlanConfig& c, const std::string& base_dir) {
  v.section("site", [&] { site_section(v, c, base_dir); });
  v.section("area", [&] { area_section(v, c, base_dir); });
  v.when(!c.use_file_times, [&] { v.section("time", [&] { time_section(v, c); }); });
  v.section("signals", [&] { signals_section(v, c); });
  v.section("candidates", [&] { candidates_section(v, c); });
  v.section("objective", [&] { objective_section(v, c.objective); });
  v.section("optimiser", [&] { optimiser_section(v, c); });
}

}  // namespace plnav::plan
