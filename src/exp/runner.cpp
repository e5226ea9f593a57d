/// @file runner.cpp
/// Per configuration: LS -> FGO -> errors against the truth inside the evaluation window.

#include "plnav/exp/runner.hpp"

#include <cmath>
#include <map>
#include <set>

#include <Eigen/Cholesky>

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

/// χ²/dof from the TC batch and the NEES of f (its traj and cov_enu_m2, same order) against the
/// truth at the epochs of ls (those of the table metrics) inside eo's window.
Consistency consistency_of(const TcDiagnostics& d, const FusedRun& f,
                           const std::vector<TrajectoryPoint>& truth, const ErrorOptions& eo,
                           const std::vector<TrajectoryPoint>& ls) {
  Consistency c;
  c.ran = true;
  c.pseudorange_chi2 = d.pseudorange_chi2_per_factor;
  c.range_rate_chi2 = d.range_rate_chi2_per_factor;
  c.pseudorange_factors = d.pseudorange_factors;
  c.range_rate_factors = d.range_rate_factors;
  if (f.cov_enu_m2.size() != f.traj.size()) return c;
  std::map<double, Eigen::Matrix3d> cov_at;  // ms key -> covariance
  for (size_t k = 0; k < f.traj.size(); ++k)
    cov_at[std::round(f.traj[k].time.seconds() * 1e3)] = f.cov_enu_m2[k];
  const ErrorSeries err = compute_errors(at_epochs_of(f.traj, ls), truth, eo, "tc");
  double sum = 0.0;
  for (const EpochError& x : err.epochs) {
    const auto it = cov_at.find(std::round(x.time.seconds() * 1e3));
    if (it == cov_at.end()) continue;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(it->second);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) continue;
    sum += x.err_enu_m.dot(ldlt.solve(x.err_enu_m));
    ++c.nees_epochs;
  }
  if (c.nees_epochs > 0) c.nees = sum / static_cast<double>(c.nees_epochs);
  return c;
}

/// The NEES for the TC summary line, with a warning when it is far above its expectation 3.
std::string nees_summary(const Consistency& c) {
  if (!(c.nees_epochs > 0)) return "; NEES not available (no covariance)";
  std::string s = fmt::format("; NEES {:.3g} (expectation 3, {} epochs)", c.nees, c.nees_epochs);
  if (c.nees > 3.0 * kMaxConsistencyChi2)
    s += fmt::format(
        "; warning: NEES/3 = {:.3g} > {:g}: the TC position covariance is "
        "over-confident",
        c.nees / 3.0, kMaxConsistencyChi2);
  return s;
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
  // Ablations (docs/run.md "Ablations"): LC+D on the range rates TC gets (single differences
  // with a base, undifferenced without: the velocity LS estimates the drift either way); TC
  // without range rates only when TC runs with them.
  const bool lc_doppler = fgo && e.fgo.ablations;
  const bool tc_no_doppler = tc && e.fgo.ablations && e.fgo.tight.use_doppler;
  Experiment e_no_doppler = e;
  e_no_doppler.fgo.tight.use_doppler = false;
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
    const LsRunOptions lo = ls_options(e, c, tc || lc_doppler);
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
    if (lc_doppler) {
      if (progress) progress(fmt::format("{}: factor graph (LC + Doppler velocities)", c.name));
      r.lc_doppler.traj = run_lc_doppler_stage(e, rec, in, lo, r.ls, r.lc_doppler.summary);
      if (progress) progress(fmt::format("{}: {}", c.name, r.lc_doppler.summary));
      evaluate(r.lc_doppler, r.ls_traj, "lc_doppler");
    }
    if (tc) {
      if (progress) progress(fmt::format("{}: factor graph (tightly coupled)", c.name));
      TcDiagnostics diag;
      r.tc.traj =
          run_tc_stage(e, rec, in, lo, r.ls, r.tc.summary, &r.epochs_below_4_signals, &diag);
      evaluate(r.tc, r.ls_traj, "tc");
      if (r.tc.ran()) {
        r.tc.cov_enu_m2 = std::move(diag.p_ant_cov_enu_m2);
        r.tc.consistency = consistency_of(diag, r.tc, out.truth, eo, r.ls_traj);
        r.tc.summary += nees_summary(r.tc.consistency);
      }
      if (progress) progress(fmt::format("{}: {}", c.name, r.tc.summary));
    }
    if (tc_no_doppler) {
      if (progress) progress(fmt::format("{}: factor graph (TC without range rates)", c.name));
      r.tc_no_doppler.traj = run_tc_stage(e_no_doppler, rec, in, lo, r.ls, r.tc_no_doppler.summary);
      if (progress) progress(fmt::format("{}: {}", c.name, r.tc_no_doppler.summary));
      evaluate(r.tc_no_doppler, r.ls_traj, "tc_no_doppler");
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
    if (r.lc_doppler.ran()) c.alg("lc_doppler").per_seed.push_back(r.lc_doppler.metrics);
    if (r.tc.ran()) c.alg("tc").per_seed.push_back(r.tc.metrics);
    if (r.tc_no_doppler.ran()) c.alg("tc_no_doppler").per_seed.push_back(r.tc_no_doppler.metrics);
  }
}

}  // namespace plnav::exp
