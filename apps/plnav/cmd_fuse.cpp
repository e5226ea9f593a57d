// plnav fuse: IMU + GNSS/PL positions -> fused trajectory (factor graph, docs/fgo.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <sys/resource.h>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "command.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/base_position.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace {

using namespace plnav;
using namespace plnav::fgo;

struct FuseArgs {
  std::string config, imu, positions, mode, out, format = "csv";
  bool strict = false;
  bool timing = false;
};

/// --timing: wall and process CPU time (user + sys, all threads) and minor page faults of each
/// stage of a run, so the I/O around the solver can be told apart from the solve on a machine
/// shared with other jobs (wall alone then measures the other jobs too).
class StageClock {
 public:
  explicit StageClock(bool on) : on_(on), last_(now()) {}
  /// Prints the time since the previous stage ended and starts the next one.
  void stage(const char* name) {
    if (!on_) return;
    const Sample t = now();
    print(name, t - last_);
    total_ = total_ + (t - last_);
    last_ = t;
  }
  void total() const {
    if (on_) print("total (after start)", total_);
  }

 private:
  struct Sample {
    double wall_s = 0.0, cpu_s = 0.0;
    long minor_faults = 0;
    Sample operator-(const Sample& o) const {
      return {wall_s - o.wall_s, cpu_s - o.cpu_s, minor_faults - o.minor_faults};
    }
    Sample operator+(const Sample& o) const {
      return {wall_s + o.wall_s, cpu_s + o.cpu_s, minor_faults + o.minor_faults};
    }
  };
  static Sample now() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto sec = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
    return {
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
        sec(u.ru_utime) + sec(u.ru_stime), u.ru_minflt};
  }
  static void print(const char* name, const Sample& d) {
    std::cerr << fmt::format(
        "plnav fuse: timing: {:<19} wall {:.3f} s, CPU {:.3f} s, {} page faults\n", name, d.wall_s,
        d.cpu_s, d.minor_faults);
  }
  bool on_;
  Sample last_, total_;
};

/// The position fixes of a loosely coupled run, split into those the smoother uses and those
/// positions.withhold keeps back (scored against the output, never used).
struct Fixes {
  std::vector<PositionFix> used, withheld;
};

Fixes load_fixes(const FuseConfig& c) {
  PositionReadReport report;
  const std::vector<PositionMeasurement> m =
      read_positions(c.positions_file, c.positions_read, &report);
  if (report.skipped_status + report.skipped_quality + report.skipped_pdop > 0)
    std::cerr << "plnav fuse: " << c.positions_file << ": " << report.kept << " of "
              << report.data_lines << " epochs kept (" << report.skipped_status
              << " without an LS position, " << report.skipped_quality << " by quality, "
              << report.skipped_pdop << " above positions.max_pdop " << c.positions_read.max_pdop
              << ", " << report.flagged.skipped << " chi2_flagged skipped)\n";
  if (report.format == PositionFormat::kPlnavLs)
    std::cerr << "plnav fuse: " << report.flagged.describe(c.positions_read.chi2_flagged) << "\n";
  Fixes out;
  if (m.empty()) return out;
  const double t0 = m.front().time.seconds();
  long outside = 0;
  for (const PositionMeasurement& p : m) {
    const double since = p.time.seconds() - t0;
    if (since < c.positions_start_s || (c.positions_end_s > 0.0 && since > c.positions_end_s)) {
      ++outside;
      continue;
    }
    if (!p.has_cov)
      throw InputError(c.positions_file, 0,
                       "positions carry no covariance: set positions.sigma_h_m (and sigma_u_m)");
    const double dt = p.time.seconds() - t0;
    const bool held = std::any_of(c.withhold.begin(), c.withhold.end(), [&](const WithholdSpan& w) {
      return dt >= w.start_s && dt < w.start_s + w.duration_s;
    });
    (held ? out.withheld : out.used).push_back({p.time.seconds(), p.p_ecef_m, p.cov_ecef_m2});
  }
  if (outside > 0)
    std::cerr << "plnav fuse: positions.start_s/end_s: " << outside << " epochs outside "
              << "the window not used\n";
  if (!c.withhold.empty())
    std::cerr << "plnav fuse: positions.withhold: " << out.withheld.size() << " of " << m.size()
              << " epochs withheld (scored, not used)\n";
  return out;
}

/// The IMU file read with the run file's imu.* options; imu.time utc shifts to GPS time by the
/// leap seconds at the first sample.
ImuSamples load_imu(const FuseConfig& c) {
  ImuTableOptions io = c.imu_read;
  io.max_gap_s = c.fgo.max_imu_gap_s;
  ImuSamples imu = read_imu_csv(c.imu_file, io);
  if (c.imu_time_utc && !imu.samples.empty()) {
    const double leap = gps_minus_utc_s(GpsTime::from_seconds(imu.samples.front().t_s));
    for (ImuSample& s : imu.samples)
      s.t_s += leap;
    std::cerr << "plnav fuse: imu.time utc: +" << leap << " s GPS-UTC\n";
  }
  return imu;
}

/// output.at FILE: one time per line in the first column (continuous GPS seconds); '#' comments.
std::vector<double> times_from_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "cannot open the output.at times file");
  std::vector<double> t;
  std::string line;
  long n = 0;
  while (std::getline(f, line)) {
    ++n;
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    const std::string field = line.substr(b, line.find_first_of(" \t,", b) - b);
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (end == field.c_str() || *end != '\0' || !std::isfinite(v))
      throw InputError(path, n,
                       "expected a time (GPS seconds) in the first column, got '" + field + "'");
    if (!t.empty() && v <= t.back()) throw InputError(path, n, "times must increase strictly");
    t.push_back(v);
  }
  if (t.empty()) throw InputError(path, 0, "no times in the output.at file");
  return t;
}

/// The tightly coupled run's measurements: LS over the gnss section's files (its fixes start the
/// solver and the automatic initialisation), its selected rows as single differences.
struct TightData {
  std::vector<GnssEpoch> epochs;
  std::vector<PositionFix> fixes;
  exp::TcInputCounts counts;
};

TightData load_tight(const FuseConfig& c, const std::string& config_file) {
  const GnssInputs& g = c.gnss;
  if (g.rover_file.empty()) throw InputError(config_file, 0, "coupling tight: no gnss.rover file");
  if (g.base_file.empty())
    throw InputError(config_file, 0,
                     "coupling tight: no gnss.base file (the tight coupling uses single "
                     "differences rover - base; an undifferenced mode is not available)");
  if (g.nav_files.empty()) throw InputError(config_file, 0, "coupling tight: no gnss.nav file");
  const RinexObs rover = read_rinex_obs(g.rover_file);
  const RinexObs base = read_rinex_obs(g.base_file);
  const NavData nav = read_rinex_nav(g.nav_files);
  const EphemerisStore eph(nav);
  PlConfig pl;
  if (!g.pl_config_file.empty()) pl = load_pl_config(g.pl_config_file);
  LsInputs in;
  in.rover = &rover;
  in.base = &base;
  in.ephemeris = &eph;
  in.klobuchar = nav.klobuchar;
  in.pl_config = pl.pseudolites.empty() ? nullptr : &pl;
  if (g.has_base_llh) {
    in.base_ecef_m =
        ecef_from_llh({g.base_llh_deg_m.x(), g.base_llh_deg_m.y(), g.base_llh_deg_m.z()});
    // A given base far from the header's position is refused (866 km ran to a trajectory
    // 866 km off with only generic warnings).
    check_base_position(in.base_ecef_m, base.header, g.base_file,
                        {"gnss.base_llh_deg_m", config_file, g.base_llh_line});
  } else if (base.header.has_approx_position) {
    in.base_ecef_m = base.header.approx_position_ecef_m;
    std::cerr << "plnav fuse: no gnss.base_llh_deg_m; using the base header APPROX POSITION XYZ\n";
  } else {
    throw InputError(g.base_file, 0,
                     "no APPROX POSITION XYZ in the header: give gnss.base_llh_deg_m");
  }
  LsRunOptions lo;
  lo.codes = parse_code_list(g.code);
  lo.selection.max_gps = g.max_gps;
  lo.selection.elev_mask_rad = g.elevation_mask_deg * kDegToRad;
  lo.selection.all_pls = g.all_pls;
  lo.selection.pls = g.pls;
  if (!g.all_pls && !g.pls.empty() && !in.pl_config)
    throw InputError(config_file, 0, "gnss.pls names pseudolites but gnss.pl_config is missing");
  lo.ls.sat_sigma_a_m = g.sat_sigma_a_m;
  lo.ls.sat_sigma_b_m = g.sat_sigma_b_m;
  lo.ls.pl_sigma_m = g.pl_sigma_m;
  lo.estimate_pl_bias = c.tight.estimate_pl_bias;
  lo.keep_rows = true;
  const LsRun run = run_least_squares(in, lo);
  TightData d;
  d.epochs = exp::tc_epochs(run, in, lo, c.tight, &d.counts);
  FlaggedEpochCounts flagged;
  d.fixes = exp::ls_fixes(run, c.positions_read.chi2_flagged, &flagged);
  std::cerr << "plnav fuse: " << d.epochs.size() << " GNSS epochs, " << d.counts.pseudoranges
            << " single-differenced pseudoranges, " << d.counts.range_rates << " range rates, "
            << d.counts.epochs_below_4 << " epochs with fewer than 4 signals, " << d.fixes.size()
            << " LS fixes (start values)\n";
  for (const auto& [k, v] : d.counts.skipped)
    std::cerr << "plnav fuse: skipped " << v << " " << k << "\n";
  std::cerr << "plnav fuse: LS start values: " << flagged.describe(c.positions_read.chi2_flagged)
            << "\n";
  return d;
}

/// The initial state; in auto mode also the prior sigmas the data supports (into c.fgo.prior)
/// and the path taken (into init_path).
NavState initial_state(FuseConfig& c, const std::vector<ImuSample>& imu,
                       const std::vector<PositionFix>& fixes, std::string& init_path,
                       std::vector<std::string>& warnings) {
  if (c.init_mode == InitMode::kAuto) {
    AutoInitOptions ao = c.auto_init;
    ao.mounting_rpy_deg = c.imu_mounting_rpy_deg;
    const AutoInit ai = auto_initialise(imu, fixes, c.fgo.lever_arm_frd_m, ao, c.fgo.prior);
    c.fgo.prior = ai.prior;
    init_path = "auto, " + ai.description;
    warnings = ai.warnings;
    return ai.state;
  }
  // The state refers to the first fix inside the IMU span (the first node), not to a fix the
  // IMU does not cover.
  auto first = std::find_if(fixes.begin(), fixes.end(),
                            [&](const PositionFix& f) { return f.t_s >= imu.front().t_s; });
  if (first == fixes.end()) first = fixes.begin();
  NavState s;
  s.t_s = first->t_s;
  Eigen::Vector3d p_ant, v_ecef, rpy;
  if (c.init_mode == InitMode::kConfig) {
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
  s.q_eb = q_eb_from_rpy(rpy, p_ant);
  s.p_ecef_m = p_ant - s.q_eb.toRotationMatrix() * c.fgo.lever_arm_frd_m;
  s.v_ecef_m_s = v_ecef;
  return s;
}

TrajectoryPoint to_point(const NavState& s, const FgoOptions& o, const Eigen::Vector3d* std_enu) {
  TrajectoryPoint p;
  p.time = GpsTime::from_seconds(s.t_s);
  p.p_ecef_m = antenna_position(s, o.lever_arm_frd_m);
  p.v_ecef_m_s = s.v_ecef_m_s;
  p.rpy_deg = rpy_deg_from_q_eb(s.q_eb, s.p_ecef_m);
  p.ba_m_s2 = s.ba_m_s2;
  p.bg_rad_s = s.bg_rad_s;
  p.has_velocity = p.has_attitude = p.has_bias = true;
  if (std_enu) {
    p.p_std_m = *std_enu;
    p.has_std = true;
  }
  return p;
}

/// output.fixed_lag both: the lagged states go next to --out as <stem>_lagged<ext>; lagged
/// alone: to --out itself.
std::string lagged_path(const std::string& out, const FuseConfig& c) {
  if (c.output_fixed_lag == FixedLagOutput::kLagged) return out;
  const std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "_lagged" + p.extension().string())).string();
}

/// Withheld fixes against the output (antenna point): the outage-bridging score.
void score_withheld(const std::vector<PositionFix>& withheld, const std::vector<NavState>& at,
                    const FgoOptions& o) {
  double sum = 0.0, worst = 0.0;
  long n = 0;
  for (const PositionFix& f : withheld) {
    const auto it = std::find_if(at.begin(), at.end(),
                                 [&](const NavState& s) { return std::abs(s.t_s - f.t_s) < 1e-6; });
    if (it == at.end()) continue;
    const double e = (antenna_position(*it, o.lever_arm_frd_m) - f.p_ant_ecef_m).norm();
    sum += e;
    worst = std::max(worst, e);
    ++n;
  }
  if (n > 0)
    std::cerr << fmt::format(
        "plnav fuse: withheld epochs: {} scored, 3D mean {:.3f} m, max {:.3f} m (estimate - "
        "withheld fix)\n",
        n, sum / static_cast<double>(n), worst);
}

/// Writes states at the output.at points: the nodes, the IMU samples, the position epochs (used
/// and withheld) or the times of a file.
void write_states(const FuseArgs& a, const FuseConfig& c, const std::vector<ImuSample>& imu,
                  const std::vector<NavState>& states, const std::vector<Eigen::Vector3d>* std_enu,
                  const Fixes& lc, const std::string& out) {
  std::vector<NavState> at;
  bool with_std = false;
  if (c.output_at == OutputAt::kImu || (c.output_at == OutputAt::kNodes && c.output_imu_rate)) {
    at = propagate_imu_rate(imu, states, c.fgo);
  } else if (c.output_at == OutputAt::kPositions || c.output_at == OutputAt::kFile) {
    std::vector<double> times;
    if (c.output_at == OutputAt::kFile) {
      times = times_from_file(c.output_at_file);
    } else {
      for (const auto* v : {&lc.used, &lc.withheld})
        for (const PositionFix& f : *v)
          times.push_back(f.t_s);
      std::sort(times.begin(), times.end());
    }
    at = propagate_to_times(imu, states, times, c.fgo);
  } else {
    at = states;
    with_std = std_enu != nullptr && !std_enu->empty();
  }
  if (!lc.withheld.empty()) {
    score_withheld(lc.withheld,
                   c.output_at == OutputAt::kPositions
                       ? at
                       : propagate_to_times(
                             imu, states,
                             [&] {
                               std::vector<double> t;
                               for (const PositionFix& f : lc.withheld)
                                 t.push_back(f.t_s);
                               return t;
                             }(),
                             c.fgo),
                   c.fgo);
  }
  std::vector<TrajectoryPoint> traj;
  for (size_t k = 0; k < at.size(); ++k)
    traj.push_back(to_point(at[k], c.fgo, with_std ? &(*std_enu)[k] : nullptr));
  if (a.format == "pos")
    write_trajectory_pos(out, traj, "plnav fuse");
  else
    write_trajectory_csv(out, traj);
  std::cerr << "plnav fuse: wrote " << traj.size() << " states to " << out << "\n";
}

/// Heap growth since the last call (from an address in the heap up to the break) is marked for
/// transparent huge pages, where the kernel grants them on request (THP "madvise" mode, the
/// Debian default): the run touches ~150 MB, i.e. ~35k 4 KiB page faults, each a trap that costs
/// ~4 us in a VM, against ~100 faults of 2 MiB. Virtual address layout and results are unchanged.
void advise_huge_pages_on_heap() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  // 1 MiB is below the mmap threshold set below, so the block (and any heap growth it causes,
  // at least M_TOP_PAD) comes from the brk heap that the solver's buffers also use.
  void* probe = std::malloc(1 << 20);
  if (!probe) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto from = (reinterpret_cast<std::uintptr_t>(probe) + page - 1) & ~(page - 1);
  const auto to = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::free(probe);
  // Best effort: with THP off (or "never") madvise fails or does nothing, and the run is as
  // before.
  if (to > from) madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
#endif
}

/// The allocator policy of this process, for a run that holds ~10^6 IMU samples and solves a
/// problem of ~100 MB (glibc only; other C libraries keep theirs, and no result changes):
/// - glibc serves every block above its mmap threshold (128 KiB at start, raised only when such
///   a block is freed) with a fresh mmap, so each of the solver's per-iteration buffers
///   (Jacobian, CHOLMOD workspaces) was page-faulted in again and unmapped when freed. Blocks
///   below 32 MiB (glibc's maximum threshold) now stay on the heap, and freed heap memory up to
///   256 MiB is kept for reuse rather than returned (~23k fewer page faults on the 1 h batch).
/// - The heap grows by at least 256 MiB of address space at a time (not memory: untouched pages
///   are never resident), so one madvise covers the solver's buffers with huge pages.
void tune_memory_for_large_runs() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
  advise_huge_pages_on_heap();
}

void run_fuse(const FuseArgs& a) {
  tune_memory_for_large_runs();
  StageClock clock(a.timing);
  FuseConfig c = load_fuse_config(a.config);
  if (!a.imu.empty()) c.imu_file = a.imu;
  if (!a.positions.empty()) c.positions_file = a.positions;
  if (!a.mode.empty()) c.mode = a.mode;
  if (c.mode != "batch" && c.mode != "fixed-lag")
    throw InputError("--mode: expected batch or fixed-lag");
  if (c.imu_file.empty()) throw InputError(a.config, 0, "no IMU file (imu.file or --imu)");
  const bool tight = c.coupling == Coupling::kTight;
  if (!tight && c.positions_file.empty())
    throw InputError(a.config, 0, "no positions file (positions.file or --positions)");
  std::cerr << "plnav fuse: resolved configuration\n" << describe(c);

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
  const std::vector<PositionFix>& fixes = tight ? td.fixes : lc.used;
  if (fixes.size() < 2)
    throw InputError(tight ? c.gnss.rover_file : c.positions_file, 0,
                     tight ? "fewer than two LS positions to initialise from"
                           : "fewer than two position epochs");
  std::string init_path;
  std::vector<std::string> init_warnings;
  c.fgo.heading_min_motion_m = c.auto_init.min_displacement_m;
  const NavState init = initial_state(c, imu.samples, fixes, init_path, init_warnings);
  std::cerr << "plnav fuse: initialisation: " << init_path << "\n";
  clock.stage("initialisation");
  // The heap may have grown past the region advised at the start while reading (a long
  // recording); the solver's buffers come next.
  advise_huge_pages_on_heap();

  if (c.mode != "fixed-lag" && c.output_fixed_lag != FixedLagOutput::kCausal)
    throw InputError(a.config, 0, "output.fixed_lag lagged/both needs solver.mode fixed-lag");
  SmootherResult r;
  std::string jump_line;
  if (tight) {
    const TightResult tr = c.mode == "batch"
                               ? run_batch_tight(imu.samples, td.epochs, init, c.fgo, c.tight)
                               : run_fixed_lag_tight(imu.samples, td.epochs, init, c.fgo, c.tight);
    r = tr.smoother;
    jump_line = exp::clock_jump_summary(tr);
  } else {
    r = c.mode == "batch" ? run_batch(imu.samples, fixes, init, c.fgo)
                          : run_fixed_lag(imu.samples, fixes, init, c.fgo);
  }
  clock.stage(c.mode == "batch" ? "batch solve" : "fixed-lag solve");
  r.report.init_path = init_path;
  r.report.warnings.insert(r.report.warnings.begin(), init_warnings.begin(), init_warnings.end());
  const SmootherReport& rep = r.report;
  std::cerr << "plnav fuse: " << rep.positions_used
            << (tight ? " epochs with signals used, " : " position epochs used, ")
            << rep.positions_outside_imu << " outside the IMU span skipped, "
            << rep.positions_duplicate << " duplicates skipped, " << rep.extra_nodes
            << " extra nodes in outages, " << rep.imu_gaps_bridged << " IMU gaps bridged, "
            << rep.updates_skipped << " fixed-lag updates without solve, " << rep.iterations
            << " iterations, " << rep.positions_rejected << " gross outliers rejected, "
            << rep.trust_warnings << " trust warnings\n";
  if (tight) std::cerr << "plnav fuse: " << jump_line << "\n";
  if (c.mode == "fixed-lag")
    std::cerr << fmt::format(
        "plnav fuse: fixed lag: window normalised chi-square median {:.3g}, max {:.3g}; {} "
        "updates above the limit (longest run {}); largest move from the IMU prediction {:.3g} "
        "sigma, {} jumps; {} inconsistency warnings\n",
        rep.window_chi2_median, rep.window_chi2_max, rep.window_chi2_above,
        rep.window_chi2_longest_run, rep.window_jump_max_sigma, rep.window_jumps,
        rep.window_inconsistent);
  for (const std::string& w : rep.warnings)
    std::cerr << "plnav fuse: warning: " << w << "\n";
  if (a.strict && rep.trust_warnings > 0)
    throw InputError("--strict: " + std::to_string(rep.trust_warnings) +
                     " warning(s) say the result may not be trustworthy (listed above); "
                     "nothing written");

  if (c.output_fixed_lag == FixedLagOutput::kCausal) {
    write_states(a, c, imu.samples, r.states, &r.p_ant_std_enu_m, lc, a.out);
  } else {
    std::cerr << "plnav fuse: lagged output: each node as it left the window, latency up to "
              << r.lagged_delay_s << " s\n";
    write_states(a, c, imu.samples, r.lagged, nullptr, lc, lagged_path(a.out, c));
    if (c.output_fixed_lag == FixedLagOutput::kBoth)
      write_states(a, c, imu.samples, r.states, &r.p_ant_std_enu_m, lc, a.out);
  }
  clock.stage("write output");
  clock.total();
}

void setup_fuse(CLI::App& app) {
  auto a = std::make_shared<FuseArgs>();
  app.add_option("--config", a->config, "YAML run file (docs/fgo.md)")->required();
  app.add_option("--imu", a->imu, "IMU file (overrides imu.file)");
  app.add_option("--positions", a->positions, "positions file (overrides positions.file)");
  app.add_option("--mode", a->mode, "batch or fixed-lag (overrides solver.mode)");
  app.add_option("--out", a->out, "output trajectory file")->required();
  app.add_option("--format", a->format, "csv (plnav trajectory CSV) or pos (RTKLIB .pos)")
      ->check(CLI::IsMember({"csv", "pos"}));
  app.add_flag("--strict", a->strict,
               "fail (no output) when a warning says the result may not be trustworthy "
               "(no convergence, cost far above its expectation, a fixed-lag window that stays "
               "inconsistent or whose estimate jumps beyond the IMU's reach, an unrepaired "
               "receiver clock jump, heading not observable)");
  app.add_flag("--timing", a->timing,
               "print the wall and CPU time of each stage (run file, reading, initialisation, "
               "solve, writing) to stderr");
  app.callback([a] { run_fuse(*a); });
}

const bool registered = plnav::cli::register_command(
    {"fuse", "fuse IMU and GNSS/PL positions or pseudoranges (factor graph)", &setup_fuse});

}  // namespace
