/// @file fgo_stage.cpp
/// LS epochs -> fgo::PositionFix, the initial state (auto or truth), fgo::run_batch, and the
/// smoothed states back as antenna trajectory points.

#include "plnav/exp/fgo_stage.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "fgo_summary.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/velocity_ls.hpp"

namespace plnav::exp {
namespace {

/// The truth state at t_s (the truth epoch nearest t_s; the simulator writes one per GNSS epoch).
fgo::NavState truth_state(const std::vector<TruthPoint>& truth, double t_s) {
  const TruthPoint* best = &truth.front();
  for (const TruthPoint& p : truth)
    if (std::abs(p.time.seconds() - t_s) < std::abs(best->time.seconds() - t_s)) best = &p;
  return truth_nav_state(*best);
}

/// Where the smoothers start: the first state and the options with the prior sigmas it comes with.
struct Start {
  fgo::NavState state;
  fgo::FgoOptions options;
  std::string description;  ///< One line for the summary.
};

/// The first state (docs/run.md "fgo.init"): by default automatic initialisation on the LS
/// fixes (fgo::auto_initialise: standstill leveling or an in-motion fit, with the prior sigmas
/// the data supports, as a user's `plnav fuse` run); `init: truth` takes the truth at the first
/// LS fix in the IMU span with the configured prior sigmas (the paper's evaluation).
Start initial_state(const Experiment& e, const LoadedRecording& rec,
                    const std::vector<fgo::PositionFix>& fixes) {
  Start s{{}, e.fgo.options, {}};
  if (e.fgo.init_from_truth) {
    const double t_first_imu = rec.imu.front().t_s;
    const auto first_usable = std::find_if(fixes.begin(), fixes.end(),
                                           [&](const auto& f) { return f.t_s >= t_first_imu; });
    const double t_init = first_usable == fixes.end() ? fixes.front().t_s : first_usable->t_s;
    s.state = truth_state(rec.truth, t_init);
    s.description = "init: truth";
    return s;
  }
  const fgo::AutoInit a = fgo::auto_initialise(rec.imu, fixes, e.fgo.options.lever_arm_frd_m,
                                               fgo::AutoInitOptions{}, e.fgo.options.prior);
  s.state = a.state;
  s.options.prior = a.prior;
  s.description = "init: " + a.description;
  for (const std::string& w : a.warnings)
    s.description += "; warning: " + w;
  return s;
}

std::vector<TrajectoryPoint> to_trajectory(const std::vector<fgo::NavState>& states,
                                           const fgo::FgoOptions& opt) {
  std::vector<TrajectoryPoint> out;
  out.reserve(states.size());
  for (const fgo::NavState& s : states) {
    TrajectoryPoint p;
    p.time = GpsTime::from_seconds(s.t_s);
    p.p_ecef_m = fgo::antenna_position(s, opt.lever_arm_frd_m);
    p.v_ecef_m_s = s.v_ecef_m_s;  // IMU centre velocity (the lever-arm term is < 0.1 m/s here)
    p.has_velocity = true;
    p.rpy_deg = fgo::rpy_deg_from_q_eb(s.q_eb, s.p_ecef_m);
    p.has_attitude = true;
    p.ba_m_s2 = s.ba_m_s2;
    p.bg_rad_s = s.bg_rad_s;
    p.has_bias = true;
    out.push_back(p);
  }
  return out;
}

/// The loosely coupled batch on fixes (with or without velocities); name: "fgo" or
/// "lc_doppler" for the summary line, note: the fix counts appended to it.
std::vector<TrajectoryPoint> run_lc(const Experiment& e, const LoadedRecording& rec,
                                    const std::vector<fgo::PositionFix>& fixes, const char* name,
                                    const std::string& note, std::string& summary) {
  if (fixes.size() < 2) {
    summary = fmt::format("{}: fewer than two LS positions, no FGO", name);
    return {};
  }
  const Start start = initial_state(e, rec, fixes);
  fgo::FgoOptions opt = start.options;
  // The velocities get the TC range-rate factors' robust loss: the same type, and the same
  // per-component threshold in RMS terms on the norm of the 3-vector (x sqrt(3)).
  opt.velocity_loss = e.fgo.tight.loss;
  opt.velocity_loss_scale = e.fgo.tight.loss_scale * std::sqrt(3.0);
  const fgo::SmootherResult res = fgo::run_batch(rec.imu, fixes, start.state, opt);
  summary =
      fmt::format("{}: {}; {} nodes ({} with a position, {} extra), {} iterations, cost {:.4g}; {}",
                  name, start.description, res.states.size(), res.report.positions_used,
                  res.report.extra_nodes, res.report.iterations, res.report.final_cost, note);
  return to_trajectory(res.states, e.fgo.options);
}

/// Per fix, the Doppler LS velocity of the TC epoch with the same time tag (ms) at the fix's
/// LS position, when it has at least four range rates and the fit succeeds.
VelocityCounts attach_velocities(const std::vector<GnssEpoch>& epochs,
                                 std::vector<fgo::PositionFix>& fixes) {
  VelocityCounts n;
  n.fixes = static_cast<long>(fixes.size());
  size_t j = 0;
  for (fgo::PositionFix& f : fixes) {
    const double key = std::round(f.t_s * 1e3);
    while (j < epochs.size() && std::round(epochs[j].t_s * 1e3) < key)
      ++j;
    static const std::vector<RangeRateRow> kNone;
    const bool found = j < epochs.size() && std::round(epochs[j].t_s * 1e3) == key;
    // The LS covariance of the fix (before any whitening scale): the line-of-sight error it
    // causes matters for near pseudolites (velocity_ls.hpp).
    const VelocityFit v =
        solve_velocity(found ? epochs[j].range_rates : kNone, f.p_ant_ecef_m, &f.cov_ecef_m2);
    if (v.status == VelocityStatus::kTooFew) ++n.too_few;
    if (v.status == VelocityStatus::kFailed) ++n.failed;
    if (!v.ok()) continue;
    f.has_velocity = true;
    f.v_ant_ecef_m_s = v.v_ant_ecef_m_s;
    f.cov_v_ecef_m2_s2 = v.cov_v_ecef_m2_s2;
    ++n.velocities;
  }
  return n;
}

/// The bias states of an undifferenced run for the summary: name, kind, first and last node
/// estimate (m).
std::string bias_state_summary(const fgo::TightResult& r) {
  if (r.bias_names.empty()) return "bias states: none";
  std::string s = "bias states:";
  for (size_t i = 0; i < r.bias_names.size(); ++i) {
    const char* kind = r.bias_kinds[i] == RowBias::kPlClock  ? "PL clock, random walk"
                       : r.bias_kinds[i] == RowBias::kSystem ? "system bias"
                                                             : "PL hardware";
    const auto first = std::find_if(r.nodes.begin(), r.nodes.end(),
                                    [i](const auto& n) { return n.bias_m.size() > i; });
    const auto last = std::find_if(r.nodes.rbegin(), r.nodes.rend(),
                                   [i](const auto& n) { return n.bias_m.size() > i; });
    s += fmt::format("{} {} ({})", i ? "," : "", r.bias_names[i], kind);
    if (first != r.nodes.end())
      s += fmt::format(" {:.2f} -> {:.2f} m", first->bias_m[i], last->bias_m[i]);
  }
  return s;
}

}  // namespace

fgo::NavState truth_nav_state(const TruthPoint& p) {
  fgo::NavState s;
  s.t_s = p.time.seconds();
  s.p_ecef_m = p.p_imu_ecef_m;
  s.v_ecef_m_s = p.v_imu_ecef_m_s;
  s.q_eb = fgo::q_eb_from_rpy(p.rpy_deg, p.p_imu_ecef_m);
  return s;
}

namespace detail {

std::string carrier_phase_summary(const fgo::TightResult& r, const PhaseRowCounts& pc) {
  std::string slips;
  for (const auto& [name, n] : pc.slips)
    if (n > 0) slips += fmt::format("{}{} {}", slips.empty() ? "" : ", ", n, name);
  if (slips.empty()) slips = "none";
  const fgo::TightResult::AmbiguityResolution& a = r.ambiguity;
  std::string s =
      fmt::format("carrier phase: {} phase factors, {} arcs (slip flags: {}), {} DD ambiguities, ",
                  r.phase_factors, r.phase_arcs, slips, a.double_differences);
  if (a.accepted)
    s += fmt::format("{} fixed (ratio {:.3g})", a.fixed, a.ratio);
  else
    s += fmt::format("not fixed ({}, ratio {:.3g})", a.reason.empty() ? "no phase" : a.reason,
                     a.ratio);
  s += fmt::format(", {} of {} nodes fixed, phase chi2/dof {:.3g} (float {:.3g})", r.fixed_nodes,
                   r.nodes.size(), r.phase_chi2_per_factor, r.phase_chi2_float);
  if (r.ar_updates > 0)  // the fixed lag: per update
    s += fmt::format(
        "; fixed lag: {} AR updates, {} fixed, {} released by the validation; gap returns {} "
        "bridged, {} new arcs",
        r.ar_updates, r.ar_fixed_updates, r.ar_validation_failures, r.phase_bridged,
        r.phase_bridge_rejected);
  if (r.ar_prior_holds > 0)  // tight.ar_prior_hold_updates (off by default)
    s += fmt::format("; {} held relations into the prior, {} prior conflicts", r.ar_prior_holds,
                     r.ar_prior_conflicts);
  return s;
}

}  // namespace detail

std::vector<fgo::PositionFix> ls_fixes(const LsRun& ls, FlaggedEpochs flagged,
                                       FlaggedEpochCounts* counts) {
  std::vector<fgo::PositionFix> fixes;
  FlaggedEpochCounts n;
  for (const LsEpochResult& r : ls.epochs) {
    if (!has_position(r.status)) continue;
    const double scale = r.status == LsEpochStatus::kChi2Flagged ? n.take(flagged) : 1.0;
    if (scale == 0.0) continue;
    fgo::PositionFix f;
    f.t_s = r.time.seconds();
    f.p_ant_ecef_m = r.solution.p_ecef_m;
    f.cov_ecef_m2 = scale * r.solution.position_covariance();
    fixes.push_back(f);
  }
  if (counts) *counts = n;
  return fixes;
}

bool tc_available(const Experiment& e, const LoadedRecording& rec) {
  (void)rec;  // with a base single differences, without one undifferenced (TC-UD)
  return e.fgo.tc;
}

LsInputs ls_inputs(const LoadedRecording& rec) {
  LsInputs in;
  in.rover = &rec.rover;
  in.base = rec.base.get();
  in.base_ecef_m = rec.base_ecef_m;
  in.ephemeris = rec.ephemeris.get();
  in.klobuchar = rec.nav.klobuchar;
  in.pl_config = rec.pl_config.pseudolites.empty() ? nullptr : &rec.pl_config;
  return in;
}

std::vector<TrajectoryPoint> run_tc_stage(const Experiment& e, const LoadedRecording& rec,
                                          const LsInputs& in, const LsRunOptions& lo,
                                          const LsRun& ls, std::string& summary, long* below_4,
                                          TcDiagnostics* diagnostics) {
  const fgo::FgoOptions& opt = e.fgo.options;
  const std::vector<fgo::PositionFix> fixes = ls_fixes(ls, e.chi2_flagged);
  if (fixes.size() < 2) {
    summary = "tc: fewer than two LS positions to initialise from, no TC";
    return {};
  }
  fgo::TightOptions tight = e.fgo.tight;
  tight.estimate_pl_bias = tight.estimate_pl_bias || lo.estimate_pl_bias;  // as the LS does
  TcInputCounts counts;
  std::vector<GnssEpoch> epochs = tc_epochs(ls, in, lo, tight, &counts);
  if (below_4) *below_4 = counts.epochs_below_4;
  PhaseRowCounts phase_counts;
  const bool carrier = tight.carrier_phase && in.base;
  if (carrier) add_phase_rows(epochs, ls, in, lo, tight, &phase_counts);
  const Start start = initial_state(e, rec, fixes);
  fgo::FgoOptions tc_options = start.options;
  if (diagnostics) tc_options.compute_covariance = true;  // for the NEES (runner)
  const fgo::TightResult res =
      e.fgo.tc_fixed_lag ? fgo::run_fixed_lag_tight(rec.imu, epochs, start.state, tc_options, tight)
                         : fgo::run_batch_tight(rec.imu, epochs, start.state, tc_options, tight);
  summary = fmt::format(
      "tc{}: {}; {} nodes ({} with signals, {} with fewer than 4), {} pseudorange and {} "
      "range-rate "
      "factors, {} iterations, cost {:.4g}; {}",
      in.base ? "" : " (undifferenced)", start.description, res.smoother.states.size(),
      res.smoother.report.positions_used, counts.epochs_below_4, res.pseudorange_factors,
      res.range_rate_factors, res.smoother.report.iterations, res.smoother.report.final_cost,
      clock_jump_summary(res));
  if (!in.base) summary += "; " + bias_state_summary(res);
  if (carrier) summary += "; " + detail::carrier_phase_summary(res, phase_counts);
  if (tight.carrier_phase && !in.base)
    summary += "; tight.carrier_phase ignored: carrier phase needs a base (single differences)";
  if (res.smoother.report.trust_warnings > 0)
    summary += fmt::format("; {} trust warning(s)", res.smoother.report.trust_warnings);
  if (diagnostics) {
    diagnostics->pseudorange_chi2_per_factor = res.pseudorange_chi2_per_factor;
    diagnostics->range_rate_chi2_per_factor = res.range_rate_chi2_per_factor;
    diagnostics->pseudorange_factors = res.pseudorange_factors;
    diagnostics->range_rate_factors = res.range_rate_factors;
    diagnostics->p_ant_cov_enu_m2 = res.smoother.p_ant_cov_enu_m2;
    diagnostics->bias_names = res.bias_names;
    diagnostics->bias_kinds = res.bias_kinds;
    diagnostics->nodes = res.nodes;
    diagnostics->node_t_s.clear();
    for (const fgo::NavState& st : res.smoother.states)
      diagnostics->node_t_s.push_back(st.t_s);
    summary += fmt::format("; chi2/dof pseudorange {:.3g}, range rate {:.3g}",
                           res.pseudorange_chi2_per_factor, res.range_rate_chi2_per_factor);
    summary += consistency_warnings(*diagnostics);
  }
  std::vector<TrajectoryPoint> traj = to_trajectory(res.smoother.states, opt);
  if (carrier)
    for (size_t k = 0; k < traj.size() && k < res.nodes.size(); ++k) {
      // RTKLIB's Q: 1 fixed, 2 float (phase but not fixed); the CSV's `fixed` column.
      traj[k].has_fixed = res.nodes[k].phases > 0;
      traj[k].fixed = res.nodes[k].ambiguities_fixed;
      if (traj[k].has_fixed) traj[k].quality = traj[k].fixed ? 1 : 2;
    }
  return traj;
}

bool fgo_available(const Experiment& e, const LoadedRecording& rec) {
  return e.fgo.enabled && !rec.imu.empty() && !rec.truth.empty();
}

std::vector<TrajectoryPoint> run_fgo_stage(const Experiment& e, const LoadedRecording& rec,
                                           const LsRun& ls, std::string& summary) {
  FlaggedEpochCounts flagged;
  const std::vector<fgo::PositionFix> fixes = ls_fixes(ls, e.chi2_flagged, &flagged);
  return run_lc(e, rec, fixes, "fgo", flagged.describe(e.chi2_flagged), summary);
}

std::vector<TrajectoryPoint> run_lc_doppler_stage(const Experiment& e, const LoadedRecording& rec,
                                                  const LsInputs& in, const LsRunOptions& lo,
                                                  const LsRun& ls, std::string& summary,
                                                  VelocityCounts* counts) {
  FlaggedEpochCounts flagged;
  std::vector<fgo::PositionFix> fixes = ls_fixes(ls, e.chi2_flagged, &flagged);
  // The range rates as the TC gets them (one assembly path, tc_inputs.cpp).
  fgo::TightOptions tight = e.fgo.tight;
  tight.use_doppler = true;
  const std::vector<GnssEpoch> epochs = tc_epochs(ls, in, lo, tight);
  const VelocityCounts n = attach_velocities(epochs, fixes);
  if (counts) *counts = n;
  return run_lc(
      e, rec, fixes, "lc_doppler",
      fmt::format("{} of {} fixes with a Doppler velocity ({} with < 4 range rates, {} "
                  "failed fits); {}",
                  n.velocities, n.fixes, n.too_few, n.failed, flagged.describe(e.chi2_flagged)),
      summary);
}

std::string consistency_warnings(const TcDiagnostics& d) {
  std::string out;
  auto check = [&](double chi2, const char* what, const char* key) {
    if (std::isfinite(chi2) && chi2 > kMaxConsistencyChi2)
      out += fmt::format(
          "; warning: {} chi2/dof {:.3g} > {:g}: the stated sigmas are over-confident ({})", what,
          chi2, kMaxConsistencyChi2, key);
  };
  check(d.pseudorange_chi2_per_factor, "pseudorange", "ls sigmas x tight.pseudorange_sigma_scale");
  check(d.range_rate_chi2_per_factor, "range-rate", "tight.doppler_sigma_m_s");
  return out;
}

}  // namespace plnav::exp
