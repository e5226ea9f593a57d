// plan.json, pl.yaml, grid.csv and the SVG maps of a plan.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "plnav/core/error.hpp"
#include "plnav/plan/maps.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

using nlohmann::json;

json stats_json(const SetStats& s) {
  return {{"objective", s.objective},
          {"mean", s.mean},
          {"p95", s.p95},
          {"max", s.max},
          {"unsolvable_share", s.unsolvable_share},
          {"lt4_share", s.lt4_share}};
}

json site_json(const SiteSpec& s) {
  const Llh l = llh_from_ecef(s.ecef_m);
  return {{"id", s.id},
          {"enu_m", {s.enu_m.x(), s.enu_m.y(), s.enu_m.z()}},
          {"llh_deg_m", {l.lat_deg, l.lon_deg, l.h_m}},
          {"ecef_m", {s.ecef_m.x(), s.ecef_m.y(), s.ecef_m.z()}},
          {"sigma_m", s.sigma_m}};
}

json set_json(const PlanRun& run, const ChosenSet& set) {
  json ids = json::array();
  for (int i : set.sites)
    ids.push_back(run.candidates[size_t(i)].id);
  return {{"sites", ids}, {"objective", set.objective}};
}

json signals_json(const PlanConfig& c) {
  // Degrees back from radians, rounded to 1e-9 deg so that 15 prints as 15.
  const auto deg = [](double rad) { return std::round(rad / kDegToRad * 1e9) / 1e9; };
  json sky = json::array();
  for (const SkySector& s : c.geometry.rover_sky)
    sky.push_back({{"az_from_deg", deg(s.az_from_rad)},
                   {"az_to_deg", deg(s.az_to_rad)},
                   {"elevation_deg", deg(s.elevation_rad)}});
  return {{"max_gps", c.geometry.max_gps},
          {"elevation_mask_deg", deg(c.geometry.elev_mask_rad)},
          {"rover_sky_mask", sky}};
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) throw InputError(path, 0, "cannot write");
}

std::vector<MapMarker> markers(const PlanRun& run) {
  std::vector<MapMarker> m;
  const auto en = [](const Eigen::Vector3d& v) { return Eigen::Vector2d(v.x(), v.y()); };
  for (const auto& c : run.candidates)
    m.push_back({en(c.enu_m), "", MapMarker::Kind::kCandidate});
  if (run.config.base_enu_m)
    m.push_back({en(*run.config.base_enu_m), "base", MapMarker::Kind::kBase});
  for (const auto& f : run.config.fixed)
    m.push_back({en(f.enu_m), f.id, MapMarker::Kind::kFixed});
  for (int i : run.result.best.sites) {
    const auto& c = run.candidates[size_t(i)];
    m.push_back({en(c.enu_m), c.id, MapMarker::Kind::kChosen});
  }
  return m;
}

MapSpec base_spec(const PlanRun& run) {
  MapSpec s;
  for (const auto& p : run.points_enu_m)
    s.points_en_m.push_back({p.x(), p.y()});
  s.cell_m = run.grid_nx > 0 ? run.config.spacing_m : 0.0;
  return s;
}

}  // namespace

std::string plan_json(const PlanRun& run) {
  const PlanConfig& c = run.config;
  const OptimiserResult& r = run.result;
  json cands = json::array();
  for (size_t i = 0; i < run.candidates.size(); ++i) {
    json j = site_json(run.candidates[i]);
    j["value_alone"] = r.value_alone[i];
    j["gain_alone"] = r.objective_none - r.value_alone[i];
    const auto it = std::find(r.best.sites.begin(), r.best.sites.end(), int(i));
    j["chosen"] = it != r.best.sites.end();
    if (it != r.best.sites.end())
      j["loss_if_removed"] = r.value_without[size_t(it - r.best.sites.begin())] - r.best.objective;
    cands.push_back(j);
  }
  json rejected = json::array();
  for (const auto& x : run.rejected)
    rejected.push_back({{"id", x.site.id}, {"reason", x.reason}});
  json chosen = json::array();
  for (size_t i = 0; i < r.best.sites.size(); ++i) {
    json j = site_json(run.candidates[size_t(r.best.sites[i])]);
    j["sat"] = run.sats_of_chosen[i];
    chosen.push_back(j);
  }
  json fixed = json::array();
  for (const auto& f : c.fixed)
    fixed.push_back(site_json(f));
  json steps = json::array();
  for (const auto& s : r.steps)
    steps.push_back(set_json(run, s));
  json j = {{"objective",
             {{"metric", to_string(c.objective.metric)},
              {"statistic", to_string(c.objective.statistic)},
              {"unit", metric_unit(c.objective.metric)},
              {"unsolvable_value", c.objective.unsolvable_value}}},
            {"area",
             {{"points", run.points_enu_m.size()},
              {"epochs", run.geometry.n_samples() / std::max<size_t>(1, run.points_enu_m.size())},
              {"samples", run.geometry.n_samples()},
              {"origin_llh_deg_m", {c.origin.lat_deg, c.origin.lon_deg, c.origin.h_m}}}},
            {"k", c.optimiser.k},
            {"signals", signals_json(c)},
            {"method", to_string(r.method)},
            {"optimal", r.exact},
            {"combinations", r.combinations},
            {"restarts", r.restarts},
            {"swaps", r.swaps},
            {"sample_evaluations", r.evaluations},
            {"wall_time_s", {{"geometry", run.geometry_s}, {"optimiser", run.optimise_s}}},
            {"fixed", fixed},
            {"no_new_pl", stats_json(run.none)},
            {"chosen", chosen},
            {"chosen_set", stats_json(run.chosen)},
            {"improvement_over_no_new_pl", run.none.objective - run.chosen.objective},
            {"steps", steps},
            {"candidates", cands},
            {"rejected_candidates", rejected}};
  if (run.best_single >= 0) {
    j["best_single"] = stats_json(run.best_single_stats);
    j["best_single"]["site"] = run.candidates[size_t(run.best_single)].id;
  }
  return j.dump(2) + "\n";
}

std::string plan_pl_yaml(const PlanRun& run) {
  std::string o = "# Pseudolites chosen by plnav plan (load_pl_config format, docs/models.md).\n";
  o += "pseudolites:\n";
  const auto entry = [&](const SiteSpec& s, const std::string& sat, const char* what) {
    o += fmt::format("  - id: {}                 # {} at ENU [{:.2f}, {:.2f}, {:.2f}] m\n", s.id,
                     what, s.enu_m.x(), s.enu_m.y(), s.enu_m.z());
    o += fmt::format("    sat: {}\n    ecef_m: [{:.4f}, {:.4f}, {:.4f}]\n", sat, s.ecef_m.x(),
                     s.ecef_m.y(), s.ecef_m.z());
    o += fmt::format("    troposphere: true\n    sigma_m: {:g}\n", s.sigma_m);
  };
  for (size_t i = 0; i < run.config.fixed.size(); ++i)
    entry(run.config.fixed[i], run.sats_of_fixed[i], "fixed");
  for (size_t i = 0; i < run.result.best.sites.size(); ++i)
    entry(run.candidates[size_t(run.result.best.sites[i])], run.sats_of_chosen[i], "chosen");
  return o;
}

std::string plan_grid_csv(const PlanRun& run) {
  const Objective& obj = run.config.objective;
  // PDOP, HDOP, VDOP always, GDOP when it is the objective; a weighted geometry (sigma3d_m)
  // gives the LS sigmas (m) from the same traces of Q.
  const bool weighted = obj.metric == Metric::kSigma3d;
  const char* names[kPointMetrics] = {"pdop", "hdop", "vdop", "gdop"};
  const char* sigma_names[kPointMetrics] = {"sigma3d_m", "sigma_h_m", "sigma_v_m", "sigma4d_m"};
  std::vector<int> metrics = {0, 1, 2};
  if (obj.metric == Metric::kGdop) metrics.push_back(3);
  const bool extra_stat = obj.statistic != Statistic::kMean;
  std::string o = "e_m,n_m,u_m,lat_deg,lon_deg,h_m";
  for (int m : metrics) {
    const std::string q = weighted ? sigma_names[m] : names[m];
    o += fmt::format(",{0}_mean_before,{0}_mean_after", q);
    if (extra_stat) o += fmt::format(",{0}_{1}_before,{0}_{1}_after", q, to_string(obj.statistic));
  }
  o += ",unsolvable_share_before,unsolvable_share_after,lt4_share_before,lt4_share_after\n";
  const EnuFrame f(run.config.origin_ecef_m);
  for (size_t i = 0; i < run.points_enu_m.size(); ++i) {
    const Eigen::Vector3d& p = run.points_enu_m[i];
    const Llh l = llh_from_ecef(f.ecef_from_enu(p));
    const PointStats &b = run.before[i], &a = run.after[i];
    o += fmt::format("{:.3f},{:.3f},{:.3f},{:.9f},{:.9f},{:.4f}", p.x(), p.y(), p.z(), l.lat_deg,
                     l.lon_deg, l.h_m);
    // %.9g: the per-point means keep nine significant digits (a DOP of 1.99 to 1e-8).
    for (int m : metrics) {
      o += fmt::format(",{:.9g},{:.9g}", b.mean[m], a.mean[m]);
      if (extra_stat) o += fmt::format(",{:.9g},{:.9g}", b.stat[m], a.stat[m]);
    }
    o += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g}\n", b.unsolvable_share, a.unsolvable_share,
                     b.lt4_share, a.lt4_share);
  }
  return o;
}

std::string plan_resolved_yaml(const PlanRun& run) {
  PlanConfig c = run.config;
  // Absolute file names: the copy in the output folder runs from anywhere.
  for (std::string* p : {&c.nav_file, &c.trajectory_file})
    if (!p->empty()) *p = std::filesystem::absolute(*p).lexically_normal().string();
  return "# The plan configuration that ran (plnav plan; keys: docs/plan.md): every key with its\n"
         "# value, defaults filled in. `plnav plan resolved.yaml` runs the same plan.\n" +
         describe(c);
}

std::vector<std::string> write_plan_outputs(const PlanRun& run, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, 0, "cannot create the output folder: " + ec.message());
  const auto path = [&](const std::string& n) {
    return (std::filesystem::path(out_dir) / n).string();
  };
  std::vector<std::string> files = {"plan.json", "pl.yaml", "grid.csv", "resolved.yaml"};
  write_file(path("plan.json"), plan_json(run));
  write_file(path("resolved.yaml"), plan_resolved_yaml(run));
  write_file(path("pl.yaml"), plan_pl_yaml(run));
  write_file(path("grid.csv"), plan_grid_csv(run));

  // Metric maps before/after on one colour scale.
  const Objective& obj = run.config.objective;
  double lo = obj.unsolvable_value, hi = 0.0;
  for (const auto* ps : {&run.before, &run.after})
    for (const auto& p : *ps)
      lo = std::min(lo, p.value), hi = std::max(hi, p.value);
  if (!(hi > lo)) hi = lo + 1.0;
  const std::string name = to_string(obj.metric);
  const std::string label =
      fmt::format("{}, {} over epochs ({})", name == "sigma3d_m" ? "LS 3D sigma" : name,
                  to_string(obj.statistic), metric_unit(obj.metric));
  for (int after = 0; after < 2; ++after) {
    MapSpec s = base_spec(run);
    s.markers = markers(run);
    if (!after)
      s.markers.erase(std::remove_if(s.markers.begin(), s.markers.end(),
                                     [](auto& m) { return m.kind == MapMarker::Kind::kChosen; }),
                      s.markers.end());
    const auto& ps = after ? run.after : run.before;
    for (const auto& p : ps)
      s.values.push_back(p.value);
    s.v_min = lo;
    s.v_max = hi;
    s.log_scale = lo > 0.0 && hi / lo > 3.0;
    s.bar_label = label;
    s.title = after ? fmt::format("{} with the {} chosen pseudolite(s)", name,
                                  run.result.best.sites.size())
                    : fmt::format("{} before (fixed pseudolites only)", name);
    const std::string file = fmt::format("map_{}_{}.svg", name, after ? "after" : "before");
    write_file(path(file), render_map(s));
    files.push_back(file);
    MapSpec u = s;
    u.values.clear();
    for (const auto& p : ps)
      u.values.push_back(100.0 * p.lt4_share);
    u.v_min = 0.0;
    u.v_max = 100.0;
    u.log_scale = false;
    u.bar_label = "epochs with fewer than 4 signals (%)";
    u.title = after ? "Share of epochs with < 4 signals, after"
                    : "Share of epochs with < 4 signals, before";
    const std::string ufile = fmt::format("map_lt4_{}.svg", after ? "after" : "before");
    write_file(path(ufile), render_map(u));
    files.push_back(ufile);
  }
  return files;
}

}  // namespace plnav::plan
