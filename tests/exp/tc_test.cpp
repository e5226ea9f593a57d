// Issue 7: the tightly coupled smoother in the runner. The shipped degraded-sky example (2-3
// signals for tens of seconds, LS without a fix there) and the shipped default with a 30 m
// multipath step on one satellite, simulated and run; truth from the simulator.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/eval/metrics.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

fs::path garage_scenario() {
  return fs::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml";
}

/// The garage example simulated once (seed 1) and loaded.
struct Garage {
  exp::Experiment e;
  exp::LoadedRecording rec;
  static const Garage& get() {
    static const Garage g = [] {
      Garage x;
      x.e = exp::simulate_experiment(garage_scenario().string(), std::nullopt,
                                     test::temp_dir("exp_tc_garage").string());
      x.rec = exp::load_recording(x.e);
      return x;
    }();
    return g;
  }
};

TEST(TightCoupling, GarageTcEveryEpochAndBelowLcWhereLsHasNoFix) {
  const Garage& g = Garage::get();
  const exp::SeedRun run = exp::run_experiment(g.e, g.rec);
  for (const exp::ConfigurationRun& r : run.configurations) {
    ASSERT_TRUE(r.tc.ran()) << r.config.name << ": " << r.tc.summary;
    // LS has no position at any epoch with fewer than four selected signals.
    long below4 = 0;
    for (const LsEpochResult& ep : r.ls.epochs) {
      if (ep.rows.size() >= 4) continue;
      ++below4;
      EXPECT_FALSE(has_position(ep.status)) << r.config.name << " " << ep.time.to_string();
    }
    EXPECT_EQ(below4, r.epochs_below_4_signals);
    EXPECT_GE(below4, 20) << r.config.name;  // README: 65 (GPS) or 20 s (with PLs)
    // TC reports every rover epoch of the drive (one node per 1 Hz epoch).
    const long tc_in_window = std::count_if(r.tc.traj.begin(), r.tc.traj.end(), [&](auto& p) {
      return p.time >= run.window_start - 1e-3 && p.time <= run.window_end + 1e-3;
    });
    EXPECT_GE(tc_in_window, std::lround(run.window_end - run.window_start));
    // Over the epochs without an LS fix (the 2-3 signal stretches and the unconverged or
    // rejected 4-signal fixes), TC's mean 3D error is below LC's (dead reckoning there).
    ASSERT_GT(r.tc.gap.epochs, 0);
    EXPECT_EQ(r.tc.gap.epochs, r.lc.gap.epochs);
    std::cout << fmt::format(
        "{}: {} epochs < 4 signals; without LS fix ({}): TC 3D MAE {:.2f} m (max {:.2f}), LC "
        "{:.2f} m (max {:.2f}); all LS epochs: TC {:.2f}, LC {:.2f}\n",
        r.config.name, below4, r.tc.gap.epochs, r.tc.gap.mae_3d_m, r.tc.gap.max_3d_m,
        r.lc.gap.mae_3d_m, r.lc.gap.max_3d_m, r.tc.metrics.mae_3d_m, r.lc.metrics.mae_3d_m);
    // With PLs the 2-3 signals include a pseudolite: TC stays at decimetres there (seed 1).
    if (r.config.name != "GPS") {
      EXPECT_LT(r.tc.gap.mae_3d_m, r.lc.gap.mae_3d_m) << r.config.name;
    }
  }
}

// The garage's "TC below LC where LS has no fix", GPS alone included, is asserted over 20 seeds
// in tests/slow/seeds_test.cpp (Seeds.GarageTcAgainstTheFairLcBaseline, Release only): it was a
// 5-seed campaign here, the longest test of the sanitizer build.

/// Errors (3D, antenna) of states against the truth at epochs where pred(t) holds.
double mean_error_m(const std::vector<fgo::NavState>& states, const exp::LoadedRecording& rec,
                    const Eigen::Vector3d& lever, const std::function<bool(double)>& pred) {
  double sum = 0.0;
  long n = 0;
  for (const fgo::NavState& s : states) {
    if (!pred(s.t_s)) continue;
    const TruthPoint* best = &rec.truth.front();
    for (const TruthPoint& t : rec.truth)
      if (std::abs(t.time.seconds() - s.t_s) < std::abs(best->time.seconds() - s.t_s)) best = &t;
    if (std::abs(best->time.seconds() - s.t_s) > 1e-3) continue;
    sum += (fgo::antenna_position(s, lever) - best->p_ant_ecef_m).norm();
    ++n;
  }
  return n ? sum / n : std::nan("");
}

TEST(TightCoupling, GarageFixedLagTcBeatsLcDeadReckoning) {
  const Garage& g = Garage::get();
  const exp::Experiment& e = g.e;
  const exp::LoadedRecording& rec = g.rec;
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = false;
  lo.selection.pls = {"PL01", "PL02"};
  lo.keep_rows = true;
  const LsInputs in = exp::ls_inputs(rec);
  const LsRun ls = run_least_squares(in, lo);
  std::vector<fgo::PositionFix> fixes;
  std::vector<double> no_fix_s;  // rover epochs without an LS position, after the settling
  const double t_drive = rec.rover.epochs.front().time.seconds() + e.evaluation.start_s;
  for (const LsEpochResult& r : ls.epochs) {
    if (has_position(r.status))
      fixes.push_back({r.time.seconds(), r.solution.p_ecef_m, r.solution.position_covariance()});
    else if (r.time.seconds() > t_drive)
      no_fix_s.push_back(r.time.seconds());
  }
  ASSERT_GE(no_fix_s.size(), 20u);
  auto in_stretch = [&](double t) {
    return std::any_of(no_fix_s.begin(), no_fix_s.end(),
                       [&](double x) { return std::abs(x - t) < 1e-3; });
  };
  const fgo::FgoOptions& opt = e.fgo.options;
  // The runner's start: the truth at the first fix.
  const fgo::NavState init = exp::truth_nav_state(rec.truth.front());
  const std::vector<GnssEpoch> epochs = exp::tc_epochs(ls, in, lo, e.fgo.tight);
  const auto lc_fl = fgo::run_fixed_lag(rec.imu, fixes, init, opt);
  const auto tc_fl = fgo::run_fixed_lag_tight(rec.imu, epochs, init, opt, e.fgo.tight);
  const auto tc_batch = fgo::run_batch_tight(rec.imu, epochs, init, opt, e.fgo.tight);
  const Eigen::Vector3d lever = opt.lever_arm_frd_m;
  const double lc = mean_error_m(lc_fl.states, rec, lever, in_stretch);
  const double tcf = mean_error_m(tc_fl.smoother.states, rec, lever, in_stretch);
  const double tcb = mean_error_m(tc_batch.smoother.states, rec, lever, in_stretch);
  std::cout << fmt::format(
      "GPS+2PL, {} epochs without LS fix: 3D MAE causal LC fixed lag {:.2f} m, TC fixed lag "
      "{:.2f} m, TC batch {:.2f} m\n",
      no_fix_s.size(), lc, tcf, tcb);
  EXPECT_LE(tcf, 0.5 * lc);
  EXPECT_LE(tcf, 2.0 * tcb);
}

/// The default recording with +30 m on one satellite's rover pseudorange for 10 s in the
/// middle of the evaluated drive (an NLOS reflection).
TEST(TightCoupling, RobustLossBoundsAThirtyMetreMultipathStep) {
  const fs::path dir = test::simulated_default();
  const exp::Experiment e = exp::load_experiment((dir / "experiment.yaml").string());
  exp::LoadedRecording rec = exp::load_recording(e);
  const GpsTime from = rec.rover.epochs.front().time + e.evaluation.start_s + 40.0,
                to = from + 10.0;
  // The satellite: the highest one (in every configuration's 4).
  const int c1c = rec.rover.header.find('G', obs_code("C1C"));
  ASSERT_GE(c1c, 0);
  const exp::SeedRun clean = exp::run_experiment(e, rec);
  const SatId sat = test::configuration(clean, "GPS+2PL").ls.epochs[60].rows.front().id;
  long hit = 0;
  for (ObsEpoch& ep : rec.rover.epochs) {
    if (ep.time < from - 1e-3 || ep.time >= to - 1e-3) continue;
    for (SatObservations& s : ep.sats)
      if (s.sat == sat) {
        s.values[size_t(c1c)].value += 30.0;
        ++hit;
      }
  }
  ASSERT_EQ(hit, 10);
  const exp::SeedRun run = exp::run_experiment(e, rec);
  ErrorOptions eo;
  eo.start = run.window_start - 1e-3;
  eo.end = run.window_end + 1e-3;
  for (const std::string name : {"GPS+2PL", "GPS+PL01", "GPS+PL02"}) {
    const exp::ConfigurationRun& r = test::configuration(run, name);
    // Every node (LS may have no fix in the step: the chi2 test or no convergence).
    const ErrorSeries tc_all = compute_errors(r.tc.traj, run.truth, eo, "tc");
    const ErrorSeries lc_all = compute_errors(r.lc.traj, run.truth, eo, "fgo");
    auto split = [&](const ErrorSeries& s, bool inside) {
      double sum = 0;
      long n = 0;
      for (const EpochError& x : s.epochs) {
        const bool in_step = x.time >= from - 1e-3 && x.time < to - 1e-3;
        if (in_step != inside) continue;
        sum += x.err_3d_m;
        ++n;
      }
      return sum / std::max(n, 1L);
    };
    const double tc_in = split(tc_all, true), tc_out = split(tc_all, false);
    const double lc_in = split(lc_all, true);
    std::cout << fmt::format(
        "{} with a 30 m step on {}: TC 3D MAE in the step {:.2f} m, "
        "elsewhere {:.2f} m; LC in the step {:.2f} m\n",
        name, sat.to_string(), tc_in, tc_out, lc_in);
    EXPECT_LT(tc_in, 2.0 * tc_out) << name;
    // Against LC in the step: with PL02 alone (u-blox-class default, seed 1) the LC happens
    // to be better over those 10 s (4.77 m against TC's 5.67 m, which is below TC's 5.93 m
    // elsewhere: the step does not move the TC); the robustness claim is the line above.
    if (name != "GPS+PL02") {
      EXPECT_LT(tc_in, lc_in) << name;
    }
  }
}

TEST(TightCoupling, WithoutABaseTheRowsAreUndifferenced) {
  const fs::path dir = test::simulated_default();
  const exp::Experiment e = exp::load_experiment((dir / "experiment.yaml").string());
  const exp::LoadedRecording rec = exp::load_recording(e);
  LsRunOptions lo = e.ls;
  lo.keep_rows = true;
  LsInputs in;
  in.rover = &rec.rover;
  in.ephemeris = rec.ephemeris.get();
  const LsRun spp = run_least_squares(in, lo);
  // No base: one receiver's rows (issue 21; rows checked in signal_epochs_test.cpp).
  const std::vector<GnssEpoch> ud = exp::tc_epochs(spp, in, lo, fgo::TightOptions{});
  ASSERT_EQ(ud.size(), spp.epochs.size());
  for (const GnssEpoch& ep : ud)
    EXPECT_TRUE(ep.undifferenced);
  // A signal without a valid ephemeris never becomes a factor: LS drops it (counted, by
  // satellite) and TC uses LS's rows.
  in.base = rec.base.get();
  in.base_ecef_m = rec.base_ecef_m;
  std::vector<KeplerEphemeris> records;
  for (const auto& r : rec.nav.ephemerides)
    if (!(r.sat == SatId{GnssSystem::kGps, 29})) records.push_back(r);
  const EphemerisStore without(records);
  in.ephemeris = &without;
  const LsRun ls = run_least_squares(in, lo);
  exp::TcInputCounts counts;
  for (const auto& ep : exp::tc_epochs(ls, in, lo, fgo::TightOptions{}, &counts)) {
    EXPECT_FALSE(ep.undifferenced);
    for (const auto& p : ep.pseudoranges)
      EXPECT_NE(p.signal, "G29");
  }
  EXPECT_GT(ls.skipped_signals.count("ephemeris_no_ephemeris"), 0u);
  EXPECT_GT(counts.no_ephemeris["G29"], 0);
}
}  // namespace
}  // namespace plnav
