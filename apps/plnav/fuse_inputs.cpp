// plnav fuse's inputs (fuse_inputs.hpp).
#include "fuse_inputs.hpp"

#include <iostream>

#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/base_position.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/io/position_layout.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav::cli {

namespace {

/// Index of the first gnss.withhold / positions.withhold window holding since_s (seconds after
/// the origin; half-open windows), -1 for none.
int withhold_window(const std::vector<fgo::WithholdSpan>& spans, double since_s) {
  for (size_t w = 0; w < spans.size(); ++w)
    if (since_s >= spans[w].start_s && since_s < spans[w].start_s + spans[w].duration_s)
      return static_cast<int>(w);
  return -1;
}

/// gnss.withhold: the epochs (and LS fixes) in the windows leave the run; the fixes are kept in
/// d.withheld for the score. The origin is the rover file's first epoch.
void withhold_gnss(const std::vector<fgo::WithholdSpan>& spans, double t0_s, TightData& d) {
  if (spans.empty()) return;
  d.withheld.t0_s = t0_s;
  const size_t before = d.epochs.size();
  std::erase_if(d.epochs,
                [&](const GnssEpoch& e) { return withhold_window(spans, e.t_s - t0_s) >= 0; });
  std::vector<fgo::PositionFix> used;
  for (const fgo::PositionFix& f : d.fixes) {
    const int w = withhold_window(spans, f.t_s - t0_s);
    if (w < 0) {
      used.push_back(f);
      continue;
    }
    d.withheld.withheld.push_back(f);
    d.withheld.withheld_window.push_back(w);
    d.withheld.withheld_v_ecef_m_s.push_back(std::nullopt);
  }
  d.fixes = std::move(used);
  std::cerr << "plnav fuse: gnss.withhold: " << before - d.epochs.size() << " of " << before
            << " GNSS epochs withheld (IMU only there; their " << d.withheld.withheld.size()
            << " LS fixes scored, not used)\n";
}

}  // namespace

Fixes load_fixes(const fgo::FuseConfig& c) {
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
  // The origin of positions.start_s, end_s and withhold: the file's first epoch with a
  // position, before the filters, so that a filter never moves the windows.
  const double t0 = out.t0_s = report.first_position_time->seconds();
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
    const int held = withhold_window(c.withhold, since);
    const fgo::PositionFix f{p.time.seconds(), p.p_ecef_m, p.cov_ecef_m2};
    if (held < 0) {
      out.used.push_back(f);
    } else {
      out.withheld.push_back(f);
      out.withheld_window.push_back(held);
      out.withheld_v_ecef_m_s.push_back(p.has_velocity ? std::optional(p.v_ecef_m_s)
                                                       : std::nullopt);
    }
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
ImuSamples load_imu(const fgo::FuseConfig& c) {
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

TightData load_tight(const fgo::FuseConfig& c, const std::string& config_file) {
  const fgo::GnssInputs& g = c.gnss;
  if (g.rover_file.empty()) throw InputError(config_file, 0, "coupling tight: no gnss.rover file");
  if (g.nav_files.empty()) throw InputError(config_file, 0, "coupling tight: no gnss.nav file");
  const bool sd = !g.base_file.empty();  // else undifferenced
  const RinexObs rover = read_rinex_obs(g.rover_file);
  const RinexObs base = sd ? read_rinex_obs(g.base_file) : RinexObs{};
  const NavData nav = read_rinex_nav(g.nav_files);
  const EphemerisStore eph(nav);
  PlConfig pl;
  if (!g.pl_config_file.empty()) pl = load_pl_config(g.pl_config_file);
  LsInputs in;
  in.rover = &rover;
  in.base = sd ? &base : nullptr;
  in.ephemeris = &eph;
  in.klobuchar = nav.klobuchar;
  in.pl_config = pl.pseudolites.empty() ? nullptr : &pl;
  if (!sd) {
    std::cerr << "plnav fuse: no gnss.base: undifferenced tight coupling (receiver clock and "
                 "drift per node)\n";
  } else if (g.has_base_llh || g.has_base_xyz) {
    in.base_ecef_m =
        g.has_base_xyz
            ? g.base_xyz_m
            : ecef_from_llh({g.base_llh_deg_m.x(), g.base_llh_deg_m.y(), g.base_llh_deg_m.z()});
    // A given base far from the header's position is refused (866 km ran to a trajectory
    // 866 km off with only generic warnings).
    check_base_position(
        in.base_ecef_m, base.header, g.base_file,
        g.has_base_xyz ? BasePositionSource{"gnss.base_xyz_m", config_file, g.base_xyz_line}
                       : BasePositionSource{"gnss.base_llh_deg_m", config_file, g.base_llh_line});
  } else if (base.header.has_approx_position) {
    in.base_ecef_m = base.header.approx_position_ecef_m;
    std::cerr << "plnav fuse: no gnss.base_llh_deg_m or base_xyz_m; using the base header APPROX "
                 "POSITION XYZ\n";
  } else {
    throw InputError(g.base_file, 0,
                     "no APPROX POSITION XYZ in the header: give gnss.base_llh_deg_m or "
                     "gnss.base_xyz_m");
  }
  LsRunOptions lo;
  apply_ls_keys(g.ls, lo, "gnss.code");  // the LS keys: one schema with plnav ls and experiments
  lo.selection.all_pls = g.all_pls;
  lo.selection.pls = g.pls;
  if (!g.all_pls && !g.pls.empty() && !in.pl_config)
    throw InputError(config_file, 0, "gnss.pls names pseudolites but gnss.pl_config is missing");
  lo.estimate_pl_bias = c.tight.estimate_pl_bias;
  // Undifferenced with PL clock states: the LS start values give each PL its own clock too (a
  // km-sized PL clock taken as 0 would corrupt the fixes that start the solver).
  lo.pl_clock_per_pl = !sd && c.tight.estimate_pl_clock;
  lo.keep_rows = true;
  if (sd) {
    // The base position used against an SPP of the base's own observations (issue 20 item 4).
    const BaseSpp spp = check_base_against_spp(
        in.base_ecef_m, base, in, lo,
        g.has_base_xyz ? BasePositionSource{"gnss.base_xyz_m", config_file, g.base_xyz_line}
        : g.has_base_llh
            ? BasePositionSource{"gnss.base_llh_deg_m", config_file, g.base_llh_line}
            : BasePositionSource{"APPROX POSITION XYZ", g.base_file,
                                 rinex_header_line(g.base_file, "APPROX POSITION XYZ")});
    std::cerr << base_spp_note("plnav fuse", in.base_ecef_m, spp);
  }
  const LsRun run = run_least_squares(in, lo);
  TightData d;
  d.epochs = exp::tc_epochs(run, in, lo, c.tight, &d.counts);
  if (!sd && c.tight.carrier_phase)
    std::cerr << "plnav fuse: warning: tight.carrier_phase ignored: carrier phase needs a base "
                 "(single differences)\n";
  if (sd && c.tight.carrier_phase) {
    exp::PhaseRowCounts pc;
    exp::add_phase_rows(d.epochs, run, in, lo, c.tight, &pc);
    std::cerr << "plnav fuse: carrier phase: " << pc.rows << " single-differenced phases in "
              << pc.arcs << " arcs\n";
  }
  FlaggedEpochCounts flagged;
  d.fixes = exp::ls_fixes(run, c.positions_read.chi2_flagged, &flagged);
  if (!rover.epochs.empty()) withhold_gnss(c.withhold, rover.epochs.front().time.seconds(), d);
  std::cerr << "plnav fuse: " << d.epochs.size() << " GNSS epochs, " << d.counts.pseudoranges
            << (sd ? " single-differenced" : " undifferenced") << " pseudoranges, "
            << d.counts.range_rates << " range rates, " << d.counts.epochs_below_4
            << " epochs with fewer than 4 signals, " << d.fixes.size()
            << " LS fixes (start values)\n";
  for (const auto& [k, v] : d.counts.skipped)
    std::cerr << "plnav fuse: skipped " << v << " " << k << "\n";
  for (const auto& [sat, v] : d.counts.no_ephemeris)
    std::cerr << "plnav fuse: " << sat << ": no usable ephemeris at " << v << " epochs\n";
  if (run.epochs_without_iono > 0)
    std::cerr << "plnav fuse: warning: " << run.epochs_without_iono
              << " epochs without the ionosphere correction (no ION ALPHA/BETA in the nav "
                 "file(s); give gnss.iono_coeffs)\n";
  std::cerr << "plnav fuse: LS start values: " << flagged.describe(c.positions_read.chi2_flagged)
            << "\n";
  return d;
}

}  // namespace plnav::cli
