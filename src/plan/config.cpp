// PLAN.yaml: reading through the schema (config_schema.cpp, config_sites.cpp), the checks that
// involve two keys, the resolved configuration and the docs table.
#include "plnav/plan/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "plnav/core/error.hpp"

namespace plnav::plan {
namespace {

using yaml::Reader;

void check_area(const Reader& r, const YAML::Node& root, PlanConfig& c) {
  const YAML::Node n = r.require(root, "area", "the plan");
  c.area_line = yaml::line_of(n);
  const int forms =
      (n["grid"] ? 1 : 0) + (n["points_enu_m"] ? 1 : 0) + (n["trajectory_file"] ? 1 : 0);
  if (forms != 1) r.fail(n, "area needs exactly one of grid, points_enu_m, trajectory_file");
  if (n["use_file_times"] && !n["trajectory_file"])
    r.fail(n["use_file_times"], "use_file_times needs trajectory_file");
  const YAML::Node g = n["grid"];
  if (!g) return;
  c.area = AreaKind::kGrid;
  const Reader gr = r.at("area").at("grid");
  for (const char* key : {"east_m", "north_m", "spacing_m"})
    gr.require(g, key, "area.grid");
  if (!(c.east_min_m < c.east_max_m) || !(c.north_min_m < c.north_max_m))
    r.fail(g, "empty area: east_m and north_m must be [min, max] with min < max");
  const double np = (std::floor((c.east_max_m - c.east_min_m) / c.spacing_m + 1e-9) + 1) *
                    (std::floor((c.north_max_m - c.north_min_m) / c.spacing_m + 1e-9) + 1);
  if (np > kMaxGridPoints)
    r.fail(g["spacing_m"], "grid of more than 4 million points: increase spacing_m");
  check_datum(r, g, "area.grid", {c.east_min_m, c.north_min_m, 0.0});
  check_datum(r, g, "area.grid", {c.east_max_m, c.north_max_m, c.antenna_height_m});
}

void check_time(const Reader& r, const YAML::Node& root, PlanConfig& c) {
  if (c.use_file_times) {
    if (root["time"]) r.fail(root["time"], "time is not used with area.use_file_times: true");
    return;
  }
  const YAML::Node n = r.require(root, "time", "the plan");
  r.at("time").require(n, "start", "time");
  c.time_line = yaml::line_of(n);
  if (c.duration_s / c.step_s > kMaxEpochs) r.fail(n, "more than 100000 epochs: increase step_s");
}

/// The checks that involve two keys (or a key and the file's structure), after the schema has
/// read every key.
void check_plan(const Reader& r, const YAML::Node& root, PlanConfig& c) {
  const YAML::Node site = root["site"];
  c.nav_line = yaml::line_of(r.at("site").require(site, "nav_file", "site"));
  check_area(r, root, c);
  check_time(r, root, c);
  if (!(c.geometry.sat_sigma_a_m + c.geometry.sat_sigma_b_m > 0.0))
    r.fail(root["signals"], "sat_sigma_a_m and sat_sigma_b_m cannot both be 0");
  check_candidates(r, r.require(root, "candidates", "the plan"), c);
  c.geometry.weighted = c.objective.metric == Metric::kSigma3d;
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
  // Every site's position is taken in the origin's ENU frame: the origin must be there before
  // the schema reads the sites (the site section is read first).
  const YAML::Node site = r.require(root, "site", "the plan");
  r.at("site").require(site, "origin_llh_deg_m", "site");
  PlanConfig c;
  c.path = source_name;
  schema::YamlRead read(root, source_name);
  read.run([&c, &base_dir](schema::Visitor& v) { plan_schema(v, c, base_dir); });
  check_plan(r, root, c);
  return c;
}

PlanConfig load_plan_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the plan file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_plan_config(ss.str(), path, std::filesystem::path(path).parent_path().string());
}

std::string describe(const PlanConfig& c) {
  PlanConfig copy = c;  // the visitor takes fields by reference; the writer only reads them
  schema::YamlWrite out;
  plan_schema(out, copy);
  return out.str();
}

std::string plan_keys_markdown() {
  PlanConfig d;
  schema::Catalogue cat;
  plan_schema(cat, d);
  return cat.markdown([](const std::string&) { return true; });
}

}  // namespace plnav::plan
