// plnav fuse: IMU + GNSS/PL positions -> fused trajectory (factor graph, docs/fgo.md).
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "command.hpp"
#include "fuse_inputs.hpp"
#include "fuse_output.hpp"
#include "fuse_runtime.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav::cli {
namespace {

struct FuseArgs {
  std::string config, imu, positions, mode, out, format = "csv";
  bool strict = false;
  bool timing = false;
};

/// The initial state; in auto mode also the prior sigmas the data supports (into c.fgo.prior)
/// and the path taken (into init_path).
fgo::NavState initial_state(fgo::FuseConfig& c, const std::vector<ImuSample>& imu,
                            const std::vector<fgo::PositionFix>& fixes, std::string& init_path,
                            std::vector<std::string>& warnings) {
  if (c.init_mode == fgo::InitMode::kAuto) {
    fgo::AutoInitOptions ao = c.auto_init;
    ao.mounting_rpy_deg = c.imu_mounting_rpy_deg;
    const fgo::AutoInit ai = auto_initialise(imu, fixes, c.fgo.lever_arm_frd_m, ao, c.fgo.prior);
    c.fgo.prior = ai.prior;
    init_path = "auto, " + ai.description;
    warnings = ai.warnings;
    return ai.state;
  }
  // The state refers to the first fix inside the IMU span (the first node), not to a fix the
  // IMU does not cover.
  auto first = std::find_if(fixes.begin(), fixes.end(),
                            [&](const fgo::PositionFix& f) { return f.t_s >= imu.front().t_s; });
  if (first == fixes.end()) first = fixes.begin();
  fgo::NavState s;
  s.t_s = first->t_s;
  Eigen::Vector3d p_ant, v_ecef, rpy;
  if (c.init_mode == fgo::InitMode::kConfig) {
    // Without init.llh_deg_m (a local-frame user has none): the antenna at the first fix.
    p_ant = c.init_llh_given ? ecef_from_llh({c.init_llh.x(), c.init_llh.y(), c.init_llh.z()})
                             : first->p_ant_ecef_m;
    v_ecef = rot_ned_from_ecef(llh_from_ecef(p_ant)).transpose() * c.init_vel_ned_m_s;
    rpy = c.init_rpy_deg;
    const double off = (p_ant - first->p_ant_ecef_m).norm();
    if (!(off <= limits::kMaxInitOffset_m))
      throw InputError("init.llh_deg_m: " + std::to_string(off) +
                       " m from the first position fix, more than limits::kMaxInitOffset_m = " +
                       std::to_string(limits::kMaxInitOffset_m) + " m");
    init_path = std::string("config (") +
                (c.init_llh_given ? "init.llh_deg_m" : "position from the first fix") +
                ", init.rpy_deg, init.velocity_ned_m_s)";
  } else {
    const std::vector<TrajectoryPoint> ref = read_trajectory(c.reference_file);
    const TrajectoryPoint* at = nullptr;
    for (const TrajectoryPoint& r : ref)
      if (r.time.seconds() >= s.t_s - 1e-3) {
        at = &r;
        break;
      }
    if (!at || !at->has_attitude)
      throw InputError(c.reference_file, 0,
                       "no reference point with attitude at or after the first position epoch");
    s.t_s = at->time.seconds();
    p_ant = at->p_ecef_m;
    v_ecef = at->has_velocity ? at->v_ecef_m_s : Eigen::Vector3d::Zero();
    rpy = at->rpy_deg;
    init_path = "reference (" + c.reference_file + ")";
  }
  s.q_eb = fgo::q_eb_from_rpy(rpy, p_ant);
  s.p_ecef_m = p_ant - s.q_eb.toRotationMatrix() * c.fgo.lever_arm_frd_m;
  s.v_ecef_m_s = v_ecef;
  return s;
}

/// One solver's result (batch or fixed lag) and, for a tightly coupled run, its clock states.
struct Solved {
  std::string mode;
  fgo::SmootherResult r;
  std::vector<fgo::TightNodeInfo> nodes, lagged_nodes;
};

/// Runs one solver from init and prints its summary (counts, clock jumps, fixed-lag
/// consistency, warnings) to stderr.
Solved solve(const fgo::FuseConfig& c, const std::string& mode, const std::vector<ImuSample>& imu,
             const TightData& td, const std::vector<fgo::PositionFix>& fixes,
             const fgo::NavState& init, const std::string& init_path,
             const std::vector<std::string>& init_warnings) {
  const bool tight = c.coupling == fgo::Coupling::kTight;
  Solved s;
  s.mode = mode;
  std::string jump_line;
  if (c.mode_both) std::cerr << "plnav fuse: solver " << mode << "\n";
  if (tight) {
    fgo::TightResult tr = mode == "batch"
                              ? run_batch_tight(imu, td.epochs, init, c.fgo, c.tight)
                              : run_fixed_lag_tight(imu, td.epochs, init, c.fgo, c.tight);
    jump_line = exp::clock_jump_summary(tr);
    if (c.tight.carrier_phase && mode == "batch")
      jump_line += fmt::format(
          "\nplnav fuse: carrier phase: {} arcs, {} DD ambiguities, {} ({}, ratio {:.3g}), {} of "
          "{} nodes fixed",
          tr.phase_arcs, tr.ambiguity.double_differences,
          tr.ambiguity.accepted ? std::to_string(tr.ambiguity.fixed) + " fixed" : "not fixed",
          tr.ambiguity.reason.empty() ? "ok" : tr.ambiguity.reason, tr.ambiguity.ratio,
          tr.fixed_nodes, tr.nodes.size());
    if (c.tight.carrier_phase && mode != "batch")
      jump_line += fmt::format(
          "\nplnav fuse: carrier phase (fixed lag): {} arcs, {} AR updates, {} fixed, {} released "
          "by the validation; gap returns {} bridged, {} new arcs; {} of {} nodes fixed",
          tr.phase_arcs, tr.ar_updates, tr.ar_fixed_updates, tr.ar_validation_failures,
          tr.phase_bridged, tr.phase_bridge_rejected, tr.fixed_nodes, tr.nodes.size());
    if (c.tight.carrier_phase && mode != "batch" && tr.ar_prior_holds > 0)
      jump_line += fmt::format("; {} held relations into the prior, {} prior conflicts",
                               tr.ar_prior_holds, tr.ar_prior_conflicts);
    s.r = std::move(tr.smoother);
    s.nodes = std::move(tr.nodes);
    s.lagged_nodes = std::move(tr.lagged_nodes);
  } else {
    s.r = mode == "batch" ? fgo::run_batch(imu, fixes, init, c.fgo)
                          : fgo::run_fixed_lag(imu, fixes, init, c.fgo);
  }
  s.r.report.init_path = init_path;
  s.r.report.warnings.insert(s.r.report.warnings.begin(), init_warnings.begin(),
                             init_warnings.end());
  const fgo::SmootherReport& rep = s.r.report;
  std::cerr << "plnav fuse: " << rep.positions_used
            << (tight ? " epochs with signals used, " : " position epochs used, ")
            << rep.positions_outside_imu << " outside the IMU span skipped, "
            << rep.positions_duplicate << " duplicates skipped, " << rep.extra_nodes
            << " extra nodes in outages, " << rep.imu_gaps_bridged << " IMU gaps bridged, "
            << rep.iterations << " iterations, " << rep.positions_rejected
            << " gross outliers rejected, " << rep.trust_warnings << " trust warnings\n";
  if (tight) std::cerr << "plnav fuse: " << jump_line << "\n";
  if (mode == "fixed-lag") {
    // The first update of a loosely coupled window holds one position epoch and cannot be
    // solved: always predicted, not worth a line. More such updates are explained.
    if (rep.updates_skipped > 1)
      std::cerr << "plnav fuse: fixed lag: the first " << rep.updates_skipped
                << " updates were predicted from the IMU without a solve (a window is solved "
                << (tight ? "from the first epoch with signals" : "once two position epochs are in")
                << ")\n";
    std::cerr << fmt::format(
        "plnav fuse: fixed lag: window normalised chi-square median {:.3g}, max {:.3g}; {} "
        "updates above the limit (longest run {}); largest move from the IMU prediction {:.3g} "
        "sigma, {} jumps; {} inconsistency warnings\n",
        rep.window_chi2_median, rep.window_chi2_max, rep.window_chi2_above,
        rep.window_chi2_longest_run, rep.window_jump_max_sigma, rep.window_jumps,
        rep.window_inconsistent);
  }
  for (const std::string& w : rep.warnings)
    std::cerr << "plnav fuse: warning: " << w << "\n";
  return s;
}

void run_fuse(const FuseArgs& a) {
  cli::StageClock clock(a.timing);
  fgo::FuseConfig c = fgo::load_fuse_config(a.config);
  if (!a.imu.empty()) c.imu_file = a.imu;
  cli::tune_memory_for_large_runs(cli::fuse_heap_pad_bytes(c.imu_file));
  if (!a.positions.empty()) c.positions_file = a.positions;
  if (!a.mode.empty()) c.mode = a.mode, c.mode_both = false;
  if (c.mode != "batch" && c.mode != "fixed-lag")
    throw InputError("--mode: expected batch or fixed-lag");
  if (c.imu_file.empty()) throw InputError(a.config, 0, "no IMU file (imu.file or --imu)");
  const bool tight = c.coupling == fgo::Coupling::kTight;
  if (!tight && c.positions_file.empty())
    throw InputError(a.config, 0, "no positions file (positions.file or --positions)");
  std::cerr << "plnav fuse: resolved configuration\n" << fgo::describe(c);

  clock.stage("run file");
  const ImuSamples imu = load_imu(c);
  clock.stage("read IMU");
  TightData td;
  Fixes lc;
  if (tight)
    td = load_tight(c, a.config);
  else
    lc = load_fixes(c);
  clock.stage(tight ? "read GNSS + LS" : "read positions");
  const std::vector<fgo::PositionFix>& fixes = tight ? td.fixes : lc.used;
  if (fixes.size() < 2)
    throw InputError(tight ? c.gnss.rover_file : c.positions_file, 0,
                     tight ? "fewer than two LS positions to initialise from"
                           : "fewer than two position epochs");
  if (!tight && !imu.samples.empty()) {  // both spans printed when they do not overlap
    const double t0 = imu.samples.front().t_s, t1 = imu.samples.back().t_s;
    const long inside = std::count_if(fixes.begin(), fixes.end(), [&](const fgo::PositionFix& f) {
      return f.t_s >= t0 && f.t_s <= t1;
    });
    try {
      require_time_overlap("IMU", GpsTime::from_seconds(t0), GpsTime::from_seconds(t1), "position",
                           GpsTime::from_seconds(fixes.front().t_s),
                           GpsTime::from_seconds(fixes.back().t_s), inside, 2,
                           "Set the positions' time scale and offset (positions.time gps_s | "
                           "week_tow | unix_utc_s, positions.time_offset_s) or the IMU's "
                           "(imu.time gps | utc, imu.time_offset_s); docs/io.md");
    } catch (const InputError& e) {
      throw InputError(c.positions_file, 0, e.what());
    }
  }
  std::string init_path;
  std::vector<std::string> init_warnings;
  c.fgo.heading_min_motion_m = c.auto_init.min_displacement_m;
  const fgo::NavState init = initial_state(c, imu.samples, fixes, init_path, init_warnings);
  std::cerr << "plnav fuse: initialisation: " << init_path << "\n";
  clock.stage("initialisation");
  // The heap may have grown past the region advised at the start while reading (a long
  // recording); the solver's buffers come next.
  cli::advise_huge_pages_on_heap();

  if (c.mode != "fixed-lag" && !c.mode_both && c.output_fixed_lag != fgo::FixedLagOutput::kCausal)
    throw InputError(a.config, 0,
                     "output.fixed_lag lagged/both needs solver.mode fixed-lag (or [batch, "
                     "fixed-lag])");
  std::vector<Solved> runs;
  for (const std::string& mode :
       c.mode_both ? std::vector<std::string>{"batch", "fixed-lag"} : std::vector{c.mode}) {
    runs.push_back(solve(c, mode, imu.samples, td, fixes, init, init_path, init_warnings));
    clock.stage(mode == "batch" ? "batch solve" : "fixed-lag solve");
  }
  long trust_warnings = 0;
  for (const Solved& s : runs)
    trust_warnings += s.r.report.trust_warnings;
  if (a.strict && trust_warnings > 0)
    throw InputError("--strict: " + std::to_string(trust_warnings) +
                     " warning(s) say the result may not be trustworthy (listed above); "
                     "nothing written");

  if (tight) {  // output.at positions: the LS epochs; gnss.withhold: scored like withheld fixes
    lc = std::move(td.withheld);
    lc.used = td.fixes;
  }
  for (const Solved& s : runs) {
    const bool lag = s.mode == "fixed-lag";
    const std::vector<fgo::TightNodeInfo>* clocks = tight ? &s.nodes : nullptr;
    const std::string out = lag ? cli::fixed_lag_path(a.out, c) : a.out;
    if (!lag || c.output_fixed_lag == fgo::FixedLagOutput::kCausal) {
      cli::write_states(a.format, c, imu.samples, {&s.r.states, &s.r.p_ant_std_enu_m, clocks}, lc,
                        out);
      continue;
    }
    std::cerr << "plnav fuse: lagged output: each node as it left the window, latency up to "
              << s.r.lagged_delay_s << " s\n";
    cli::write_states(a.format, c, imu.samples,
                      {&s.r.lagged, nullptr, tight ? &s.lagged_nodes : nullptr}, lc,
                      cli::lagged_path(out, c));
    if (c.output_fixed_lag == fgo::FixedLagOutput::kBoth)
      cli::write_states(a.format, c, imu.samples, {&s.r.states, &s.r.p_ant_std_enu_m, clocks}, lc,
                        out);
  }
  clock.stage("write output");
  clock.total();
}

void setup_fuse(CLI::App& app) {
  auto a = std::make_shared<FuseArgs>();
  app.add_option("--config", a->config, "YAML run file (docs/fgo.md)")->required();
  app.add_option("--imu", a->imu, "IMU file (overrides imu.file)");
  app.add_option("--positions", a->positions, "Positions file (overrides positions.file)");
  app.add_option("--mode", a->mode, "Solver: batch or fixed-lag (overrides solver.mode)");
  app.add_option("--out", a->out, "Output trajectory file")->required();
  app.add_option("--format", a->format,
                 "Output format: csv (plnav trajectory CSV) or pos (RTKLIB .pos)")
      ->check(CLI::IsMember({"csv", "pos"}));
  app.add_flag("--strict", a->strict,
               "Fail (no output) when a warning says the result may not be trustworthy "
               "(no convergence, cost far above its expectation, a fixed-lag window that stays "
               "inconsistent or whose estimate jumps beyond the IMU's reach, an unrepaired "
               "receiver clock jump, heading not observable)");
  app.add_flag("--timing", a->timing,
               "Print the wall and CPU time of each stage (run file, reading, initialisation, "
               "solve, writing) to stderr");
  app.callback([a] { run_fuse(*a); });
}

const bool registered = register_command(
    {"fuse", "Fuse IMU and GNSS/PL positions or pseudoranges (factor graph)", &setup_fuse});

}  // namespace
}  // namespace plnav::cli
