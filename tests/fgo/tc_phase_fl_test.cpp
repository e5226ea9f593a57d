// Carrier phase in the tightly coupled fixed-lag smoother (docs/fgo.md "Carrier phase in the
// fixed lag") on a simulated drive with an independent truth: the exact trajectory, noisy
// single-differenced pseudoranges and carrier phases from fixed transmitters (8 satellites, 2
// pseudolites), known integer SD ambiguities plus a non-integer receiver phase-bias difference
// per group (only double differences are integers), a known relative clock; optionally one
// satellite's phase absent for a gap (a new arc name after it, as the slip detector gives) and
// a slip during that gap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "phase_sim.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

using test::phase_sim_check_dd;
using test::phase_sim_errors;
using test::phase_sim_make;
using test::PhaseSimData;
using test::PhaseSimErrors;

class TcPhaseFixedLag : public test::TcDrive {
 protected:
  TcPhaseFixedLag() : TcDrive(60.0, 100.0) { tight.carrier_phase = true; }
  /// The fixed lag over the gap case: G03 (35 deg) has no phase for 2 s from 30 s, after the
  /// gap the detector's new arc name, its ambiguity moved by slip_cycles inside the gap.
  struct TflGapRun {
    TightResult r;
    PhaseSimErrors s;  // over the fixed nodes; late: from 15 s on
    int checked = 0;   // fixed DDs checked against the truth
  };
  TflGapRun run_gap(double slip_cycles, unsigned seed, const char* label) {
    const PhaseSimData d = phase_sim_make(
        traj, sky, t0, 61, {.tx = 2, .epoch = 30, .gap_epochs = 2, .cycles = slip_cycles}, seed);
    TflGapRun g;
    g.r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
    g.s = phase_sim_errors(traj, g.r, true, t0 + 15.0);
    g.checked = phase_sim_check_dd(g.r, d).fixed;
    std::printf("TcPhaseFixedLag %s: bridged %ld, rejected %ld, %d fixed nodes, max %.4f m\n",
                label, g.r.phase_bridged, g.r.phase_bridge_rejected, g.s.count, g.s.max_m);
    return g;
  }
  test::TcSky sky;
};

TEST_F(TcPhaseFixedLag, FixesTheTrueDoubleDifferences) {
  const PhaseSimData d = phase_sim_make(traj, sky, t0, 61, {}, 21);
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
  const PhaseSimErrors s = phase_sim_errors(traj, r, true, t0 + 15.0);
  const int checked = phase_sim_check_dd(r, d).fixed;
  std::printf(
      "TcPhaseFixedLag: %ld AR updates, %ld fixed, %ld released; %d fixed nodes (%d of %d after "
      "15 s), 3D mean %.4f max %.4f m; %d held DDs checked; update median %.2f ms, max %.2f ms\n",
      r.ar_updates, r.ar_fixed_updates, r.ar_validation_failures, s.count, s.late_fixed,
      s.late_nodes, s.mean_m, s.max_m, checked, 1e3 * r.smoother.report.update_median_s,
      1e3 * r.smoother.report.update_max_s);
  // 7 GPS DDs + 1 PL-PL DD at the end, all held and equal to the truth.
  EXPECT_EQ(checked, 8);
  // Causal: the float of one epoch (0.4 m code) cannot fix; the search passes its ratio and
  // success-rate tests after ~7 s and a first fix needs 5 confirming updates, so from 15 s on
  // every epoch must be fixed (8 DDs, ratio far above 3 in this geometry).
  EXPECT_EQ(s.late_fixed, s.late_nodes);
  // Fixed: per-epoch 1-sigma ~1 cm (SD phase 5 mm, PDOP ~2), causal (no smoothing from later
  // epochs): every fixed epoch within 5 cm (the bound), the mean within 2 cm.
  EXPECT_LT(s.max_m, 0.05);
  EXPECT_LT(s.mean_m, 0.02);
  EXPECT_EQ(r.ar_validation_failures, 0);
  // The lagged output's flag: a node leaves the window fixed once the fix holds.
  long lagged_fixed = 0;
  for (const TightNodeInfo& i : r.lagged_nodes)
    lagged_fixed += i.ambiguities_fixed ? 1 : 0;
  EXPECT_GE(lagged_fixed, s.late_fixed);
}

TEST_F(TcPhaseFixedLag, ArcBridgedAcrossAGapKeepsItsAmbiguity) {
  const TflGapRun g = run_gap(0.0, 22, "bridge");
  EXPECT_EQ(g.r.phase_bridged, 1);
  EXPECT_EQ(g.r.phase_bridge_rejected, 0);
  // The bridged arc is still held at the end (its fix kept) with the true DD.
  const auto it = std::find(g.r.phase_arc_names.begin(), g.r.phase_arc_names.end(), "G03/1/2");
  ASSERT_NE(it, g.r.phase_arc_names.end());
  EXPECT_TRUE(g.r.arc_fixed[size_t(it - g.r.phase_arc_names.begin())]);
  EXPECT_EQ(g.checked, 8);
  EXPECT_EQ(g.s.late_fixed, g.s.late_nodes);
  EXPECT_LT(g.s.max_m, 0.05);
}

TEST_F(TcPhaseFixedLag, SlipDuringTheGapStartsANewArcWithoutAWrongFix) {
  // The same gap with a 7-cycle slip inside it: the prediction must reject the bridge.
  const TflGapRun g = run_gap(7.0, 23, "slip in gap");
  EXPECT_EQ(g.r.phase_bridged, 0);
  EXPECT_EQ(g.r.phase_bridge_rejected, 1);
  // No wrong fix: every held DD (the new arc's too, once it joins) is the truth, and no epoch
  // labelled fixed is more than 0.10 m off (the wrong-fix bound).
  EXPECT_GE(g.checked, 7);
  EXPECT_LT(g.s.max_m, 0.10);
}

}  // namespace
}  // namespace plnav::fgo
