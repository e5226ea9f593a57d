/// @file outputs.cpp
/// The files of a `plnav run`: results tables, trajectories, figures and KML (docs/run.md).

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "plnav/core/error.hpp"
#include "plnav/eval/plots.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/gnss/ls_output.hpp"

namespace plnav::exp {
namespace {

nlohmann::json num(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

/// Mean over seeds of the finite values (NaN when none).
double mean_finite(const std::vector<GapReport>& g, double GapReport::*m) {
  double s = 0;
  int n = 0;
  for (const GapReport& x : g)
    if (std::isfinite(x.*m)) s += x.*m, ++n;
  return n ? s / n : Metrics::kNaN;
}

/// Truth inside [from, to], at most one point per 0.1 s (the figures need no 200 Hz truth).
std::vector<TrajectoryPoint> truth_for_plots(const std::vector<TrajectoryPoint>& truth,
                                             const GpsTime& from, const GpsTime& to) {
  std::vector<TrajectoryPoint> out;
  for (const TrajectoryPoint& p : truth) {
    if (p.time < from - 1e-3 || p.time > to + 1e-3) continue;
    if (!out.empty() && p.time - out.back().time < 0.1 - 1e-6) continue;
    out.push_back(p);
  }
  return out;
}

std::vector<TrajectoryPoint> in_window(const std::vector<TrajectoryPoint>& pts, const GpsTime& from,
                                       const GpsTime& to) {
  std::vector<TrajectoryPoint> out;
  for (const TrajectoryPoint& p : pts)
    if (p.time >= from - 1e-3 && p.time <= to + 1e-3) out.push_back(p);
  return out;
}

/// The fused estimates of a configuration that ran, with their labels ("FGO", "TC"), for the
/// figures and the KML (the ablation rows only get their trajectory CSVs).
std::vector<std::pair<const FusedRun*, std::string>> fused_of(const ConfigurationRun& r) {
  std::vector<std::pair<const FusedRun*, std::string>> out;
  if (r.lc.ran()) out.push_back({&r.lc, "FGO"});
  if (r.tc.ran()) out.push_back({&r.tc, "TC"});
  return out;
}

/// A diagnostic figure rounded to 6 significant digits: results.json must be the same bytes for
/// every --jobs (docs/run.md), and the covariance's fallback (ceres::Covariance, SuiteSparse QR,
/// src/fgo/batch/batch.cpp) differs in the last bits between threads.
double diagnostic(double x) {
  if (!std::isfinite(x) || x == 0.0) return x;
  const double scale = std::pow(10.0, 5 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
  return std::round(x * scale) / scale;
}

/// Mean and sample std over seeds of one consistency figure (finite values only).
void mean_std_of(const std::vector<Consistency>& v, double Consistency::*m, nlohmann::json& j,
                 const std::string& key) {
  double s = 0, q = 0;
  int n = 0;
  for (const Consistency& c : v)
    if (std::isfinite(c.*m)) s += c.*m, ++n;
  const double mean = n ? s / n : Metrics::kNaN;
  for (const Consistency& c : v)
    if (std::isfinite(c.*m)) q += (c.*m - mean) * (c.*m - mean);
  j[key] = num(diagnostic(mean));
  if (v.size() > 1)
    j[key + "_std"] = num(diagnostic(n > 1 ? std::sqrt(q / (n - 1)) : Metrics::kNaN));
}

nlohmann::json consistency_json(const std::vector<Consistency>& v) {
  nlohmann::json j;
  j["seeds"] = v.size();
  mean_std_of(v, &Consistency::pseudorange_chi2, j, "pseudorange_chi2_dof");
  mean_std_of(v, &Consistency::range_rate_chi2, j, "range_rate_chi2_dof");
  mean_std_of(v, &Consistency::nees, j, "nees");
  double e = 0, p = 0, r = 0;
  for (const Consistency& c : v)
    e += static_cast<double>(c.nees_epochs), p += static_cast<double>(c.pseudorange_factors),
        r += static_cast<double>(c.range_rate_factors);
  const double n = static_cast<double>(v.size());
  j["nees_epochs"] = std::lround(e / n);
  j["pseudorange_factors"] = std::lround(p / n);
  j["range_rate_factors"] = std::lround(r / n);
  return j;
}

nlohmann::json gap_json(const std::vector<GapReport>& gaps) {
  nlohmann::json g;
  double epochs = 0;
  for (const GapReport& x : gaps)
    epochs += static_cast<double>(x.epochs);
  g["epochs"] = std::lround(epochs / static_cast<double>(gaps.size()));
  g["mae_2d_m"] = num(mean_finite(gaps, &GapReport::mae_2d_m));
  g["max_2d_m"] = num(mean_finite(gaps, &GapReport::max_2d_m));
  g["mae_3d_m"] = num(mean_finite(gaps, &GapReport::mae_3d_m));
  g["max_3d_m"] = num(mean_finite(gaps, &GapReport::max_3d_m));
  return g;
}

void write_plots(const SeedRun& run, const ConfigurationRun& r, const Experiment& e,
                 const std::filesystem::path& dir) {
  const std::vector<TrajectoryPoint> truth =
      truth_for_plots(run.truth, run.window_start, run.window_end);
  if (truth.empty()) return;
  const Eigen::Vector3d origin = truth.front().p_ecef_m;
  std::vector<NamedTrajectory> est = {
      {"LS", in_window(r.ls_traj, run.window_start, run.window_end)}};
  for (const auto& [f, label] : fused_of(r))
    est.push_back({label, in_window(f->traj, run.window_start, run.window_end)});
  const std::string n = r.config.name;
  SvgPlot p = enu_trajectory_plot(truth, est, origin);
  p.title = n + ": " + p.title;
  write_text_file((dir / (n + "_enu.svg")).string(), render_svg(p));
  if (e.evaluation.plot_window_s > 0) {
    PlotOptions w;
    w.window_s = e.evaluation.plot_window_s;
    SvgPlot q = enu_trajectory_plot(truth, est, origin, w);
    q.title = n + ": " + q.title;
    write_text_file((dir / fmt::format("{}_enu_last{:g}s.svg", n, w.window_s)).string(),
                    render_svg(q));
  }
  std::vector<ErrorSeries> errs = {r.ls_errors};
  errs.back().name = "LS";
  for (const auto& [f, label] : fused_of(r)) {
    // The fused curves include epochs without LS (outages), so they are the full series.
    ErrorOptions eo;
    eo.start = run.window_start - 1e-3, eo.end = run.window_end + 1e-3;
    errs.push_back(compute_errors(f->traj, run.truth, eo, label));
  }
  SvgPlot ep = error_time_plot(errs, run.window_start, false);
  ep.title = n + ": " + ep.title;
  write_text_file((dir / (n + "_error.svg")).string(), render_svg(ep));
  ErrorSeries dop = r.ls_errors;
  dop.name = n + " (LS)";
  write_text_file((dir / (n + "_dop.svg")).string(),
                  render_svg(dop_time_plot(dop, run.window_start)));
}

}  // namespace

std::string campaign_json(const CampaignResult& c) {
  nlohmann::json j = results_json(c.results);
  for (auto& jc : j["configurations"]) {
    for (const auto& [name, gaps] : c.gaps)
      if (name == jc["name"].get<std::string>() && !gaps.empty()) jc["fgo_gap"] = gap_json(gaps);
    for (const auto& [name, gaps] : c.tc_gaps)
      if (name == jc["name"].get<std::string>() && !gaps.empty()) jc["tc_gap"] = gap_json(gaps);
    for (const auto& [name, gaps] : c.lc_doppler_gaps)
      if (name == jc["name"].get<std::string>() && !gaps.empty())
        jc["lc_doppler_gap"] = gap_json(gaps);
    for (const auto& [name, v] : c.tc_consistency)
      if (name == jc["name"].get<std::string>() && !v.empty())
        jc["tc_consistency"] = consistency_json(v);
  }
  return j.dump(2) + "\n";
}

void write_campaign_outputs(const Experiment& e, const CampaignResult& c, const std::string& d) {
  namespace fs = std::filesystem;
  const fs::path dir(d);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(d, 0, "cannot create the output folder: " + ec.message());
  write_text_file((dir / "results.json").string(), campaign_json(c));
  write_text_file((dir / "results.md").string(), results_markdown(c.results));
  write_text_file((dir / "results.csv").string(), results_csv(c.results));
  const SeedRun& run = c.first;
  std::vector<NamedTrajectory> kml = {
      {"truth", truth_for_plots(run.truth, run.window_start, run.window_end)}};
  for (const ConfigurationRun& r : run.configurations) {
    const std::string n = r.config.name;
    if (e.outputs.trajectories) {
      std::ofstream os(dir / (n + "_ls.csv"));
      if (!os) throw InputError((dir / (n + "_ls.csv")).string(), 0, "cannot open for writing");
      write_ls_csv(os, r.ls);
      if (r.lc.ran()) write_trajectory_csv((dir / (n + "_fgo.csv")).string(), r.lc.traj);
      if (r.tc.ran()) write_trajectory_csv((dir / (n + "_tc.csv")).string(), r.tc.traj);
      if (r.lc_doppler.ran())
        write_trajectory_csv((dir / (n + "_lc_doppler.csv")).string(), r.lc_doppler.traj);
      if (r.tc_no_doppler.ran())
        write_trajectory_csv((dir / (n + "_tc_no_doppler.csv")).string(), r.tc_no_doppler.traj);
    }
    if (e.outputs.plots) write_plots(run, r, e, dir);
    kml.push_back({n + " LS", in_window(r.ls_traj, run.window_start, run.window_end)});
    for (const auto& [f, label] : fused_of(r))
      kml.push_back({n + " " + label, in_window(f->traj, run.window_start, run.window_end)});
  }
  if (e.outputs.kml) write_text_file((dir / "trajectories.kml").string(), render_kml(e.name, kml));
}

}  // namespace plnav::exp
