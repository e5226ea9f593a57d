/// @file runner.cpp
/// Per configuration: LS -> FGO -> errors against the truth inside the evaluation window.

#include "plnav/exp/runner.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "plnav/exp/fgo_stage.hpp"
#include "plnav/io/positions.hpp"

namespace plnav::exp {
namespace {

LsRunOptions ls_options(const Experiment& e, const SignalConfiguration& c, bool keep_rows) {
  LsRunOptions opt = e.ls;
  opt.selection.all_pls = false;
  opt.selection.pls = c.pls;
  opt.keep_rows = keep_rows;
  return opt;
}

/// Statistics of the FGO errors at epochs that have no LS position.
GapReport gap_report(const ErrorSeries& fgo, const std::vector<TrajectoryPoint>& ls) {
  std::set<double> ls_times;
  for (const TrajectoryPoint& p : ls)
    ls_times.insert(std::round(p.time.seconds() * 1e3));  // ms keys: same epochs, same tags
  GapReport g;
  double s2 = 0, s3 = 0;
  for (const EpochError& x : fgo.epochs) {
    if (ls_times.count(std::round(x.time.seconds() * 1e3))) continue;
    ++g.epochs;
    s2 += x.err_2d_m, s3 += x.err_3d_m;
    g.max_2d_m = std::max(g.max_2d_m, x.err_2d_m);
    g.max_3d_m = std::max(g.max_3d_m, x.err_3d_m);
  }
  if (g.epochs == 0) {
    g.mae_2d_m = g.max_2d_m = g.mae_3d_m = g.max_3d_m = Metrics::kNaN;
  } else {
    g.mae_2d_m = s2 / g.epochs, g.mae_3d_m = s3 / g.epochs;
  }
  return g;
}

/// The points of `all` whose time tag is one of `of`'s (table metrics use the same epochs).
std::vector<TrajectoryPoint> at_epochs_of(const std::vector<TrajectoryPoint>& all,
                                          const std::vector<TrajectoryPoint>& of) {
  std::set<double> keep;
  for (const TrajectoryPoint& p : of)
    keep.insert(std::round(p.time.seconds() * 1e3));
  std::vector<TrajectoryPoint> out;
  for (const TrajectoryPoint& p : all)
    if (keep.count(std::round(p.time.seconds() * 1e3))) out.push_back(p);
  return out;
}

}  // namespace

std::vector<TrajectoryPoint> truth_reference(const std::vector<TruthPoint>& truth,
                                             TruthReference ref) {
  std::vector<TrajectoryPoint> out;
  out.reserve(truth.size());
  for (const TruthPoint& t : truth) {
    TrajectoryPoint p;
    p.time = t.time;
    const bool ant = ref == TruthReference::kAntenna;
    p.p_ecef_m = ant ? t.p_ant_ecef_m : t.p_imu_ecef_m;
    p.v_ecef_m_s = ant ? t.v_ant_ecef_m_s : t.v_imu_ecef_m_s;
    p.has_velocity = true;
    p.rpy_deg = t.rpy_deg;
    p.has_attitude = true;
    out.push_back(p);
  }
  return out;
}

std::vector<TrajectoryPoint> ls_trajectory(const LsRun& run, FlaggedEpochs flagged,
                                           FlaggedEpochCounts* counts) {
  std::vector<TrajectoryPoint> out;
  FlaggedEpochCounts n;
  for (const LsEpochResult& r : run.epochs) {
    if (!has_position(r.status)) continue;
    // The same rule as read_trajectory on the run's `plnav ls` CSV (plnav evaluate).
    const double scale = r.status == LsEpochStatus::kChi2Flagged ? n.take(flagged) : 1.0;
    if (scale == 0.0) continue;
    TrajectoryPoint p;
    p.time = r.time;
    p.p_ecef_m = r.solution.p_ecef_m;
    const Eigen::Matrix3d c =
        cov_enu_from_ecef(scale * r.solution.position_covariance(), p.p_ecef_m);
    p.p_std_m = c.diagonal().cwiseMax(0.0).cwiseSqrt();
    p.has_std = true;
    if (r.solution.dop.valid()) {
      p.pdop = r.solution.dop.pdop, p.hdop = r.solution.dop.hdop, p.vdop = r.solution.dop.vdop;
      p.has_dop = true;
    }
    out.push_back(p);
  }
  if (counts) *counts = n;
  return out;
}

SeedRun run_experiment(const Experiment& e, const LoadedRecording& rec,
                       const ProgressFn& progress) {
  SeedRun out;
  out.seed = e.seed;
  out.truth = truth_reference(rec.truth, e.evaluation.reference);
  out.t0 = rec.rover.epochs.front().time;
  out.window_start = out.t0 + e.evaluation.start_s;
  out.window_end = e.evaluation.duration_s ? out.window_start + *e.evaluation.duration_s
                                           : rec.rover.epochs.back().time;
  ErrorOptions eo;
  eo.start = out.window_start - 1e-3;  // rover tags are rounded to the ms or better
  eo.end = out.window_end + 1e-3;
  const bool fgo = fgo_available(e, rec);
  const bool tc = fgo && tc_available(e, rec);
  const LsInputs in = ls_inputs(rec);
  // Errors of a fused trajectory: table metrics on the LS epochs, the gap figures elsewhere.
  auto evaluate = [&](FusedRun& f, const std::vector<TrajectoryPoint>& ls, const char* name) {
    if (!f.ran()) return;
    f.gap = gap_report(compute_errors(f.traj, out.truth, eo, name), ls);
    f.errors = compute_errors(at_epochs_of(f.traj, ls), out.truth, eo, name);
    f.metrics = compute_metrics(f.errors);
  };
  for (const SignalConfiguration& c : e.configurations) {
    if (progress) progress(fmt::format("{}: least squares", c.name));
    ConfigurationRun r;
    r.config = c;
    r.signals = {"GPS"};
    r.signals.insert(r.signals.end(), c.pls.begin(), c.pls.end());
    const LsRunOptions lo = ls_options(e, c, tc);
    r.ls = run_least_squares(in, lo);
    FlaggedEpochCounts flagged;
    r.ls_traj = ls_trajectory(r.ls, e.chi2_flagged, &flagged);
    if (progress) progress(fmt::format("{}: LS: {}", c.name, flagged.describe(e.chi2_flagged)));
    if (progress && r.ls.epochs_without_iono > 0)  // SPP on a nav file without Klobuchar lines
      progress(fmt::format(
          "{}: LS: warning: {} epochs solved without the ionosphere correction (no ION ALPHA/BETA "
          "in the nav file(s); give ls.iono_coeffs)",
          c.name, r.ls.epochs_without_iono));
    r.ls_errors = compute_errors(r.ls_traj, out.truth, eo, "ls");
    r.ls_metrics = compute_metrics(r.ls_errors);
    if (fgo) {
      if (progress) progress(fmt::format("{}: factor graph (loosely coupled)", c.name));
      r.lc.traj = run_fgo_stage(e, rec, r.ls, r.lc.summary);
      if (progress) progress(fmt::format("{}: {}", c.name, r.lc.summary));  // init path, cost
      evaluate(r.lc, r.ls_traj, "fgo");
    }
    if (tc) {
      if (progress) progress(fmt::format("{}: factor graph (tightly coupled)", c.name));
      r.tc.traj = run_tc_stage(e, rec, in, lo, r.ls, r.tc.summary, &r.epochs_below_4_signals);
      if (progress) progress(fmt::format("{}: {}", c.name, r.tc.summary));
      evaluate(r.tc, r.ls_traj, "tc");
    }
    out.configurations.push_back(std::move(r));
  }
  return out;
}

void add_to_results(const SeedRun& run, ExperimentResults& results) {
  for (const ConfigurationRun& r : run.configurations) {
    ConfigurationResult& c = results.configuration(r.config.name, r.signals);
    c.alg("ls").per_seed.push_back(r.ls_metrics);
    if (r.lc.ran()) c.alg("fgo").per_seed.push_back(r.lc.metrics);
    if (r.tc.ran()) c.alg("tc").per_seed.push_back(r.tc.metrics);
  }
}

}  // namespace plnav::exp
