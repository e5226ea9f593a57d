// Carrier phase in the tightly coupled fixed lag (docs/fgo.md "Carrier phase in the fixed
// lag"): the re-fix after a garage-like blocked stretch, and the lagged label after an update
// without holds. Simulated drive with an independent truth: the exact trajectory, noisy
// single-differenced pseudoranges and carrier phases from fixed transmitters (6 satellites, 2
// pseudolites), integer SD ambiguities plus a non-integer phase-bias difference per group (only
// double differences are integers). In the blocked stretch only the two highest satellites and
// PL01 are received (code and phase), as examples/parking_garage's ramp (G29, G25, PL01);
// after it every transmitter returns under a new arc name (a 20 s gap: beyond
// tight.phase_bridge_gap_s, so every returning arc starts float).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "phase_sim.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

constexpr int kTfrSats = 6;
// The blocked stretch (s after the first epoch): [35, 55); the two highest satellites (0, 1)
// and PL01 (index kTfrSats) stay.
constexpr int kTfrBlockFirst = 35, kTfrBlockEnd = 55;

/// n epochs at 1 Hz from t0 on the fixture's sky (phase_sim.hpp), with the blocked stretch;
/// no_phase_from/to: epochs without any phase row (IMU-and-code only).
test::PhaseSimData tfr_make(const Trajectory& traj, const test::TcSky& sky, double t0, int n,
                            unsigned seed, int no_phase_from = -1, int no_phase_to = -1) {
  test::PhaseSimOptions o;
  o.block_from = kTfrBlockFirst;
  o.block_to = kTfrBlockEnd;
  o.block_keep = {0, 1, kTfrSats};
  o.no_phase_from = no_phase_from;
  o.no_phase_to = no_phase_to;
  return test::phase_sim_generate(traj, sky, t0, n, o, seed);
}

/// Seconds from the stretch's end to the first causal node labelled fixed (inf: none); the
/// largest causal antenna error over the fixed nodes.
struct TfrRefix {
  double refix_s = INFINITY, max_fixed_err_m = 0.0;
  int fixed_before = 0;  // fixed nodes before the stretch
};

TfrRefix tfr_refix(const Trajectory& traj, const TightResult& r, double t0) {
  TfrRefix out;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    if (!r.nodes[k].ambiguities_fixed) continue;
    const NavState& x = r.smoother.states[k];
    const double err =
        (antenna_position(x, kLever) - antenna_position(test::truth_state(traj, x.t_s), kLever))
            .norm();
    out.max_fixed_err_m = std::max(out.max_fixed_err_m, err);
    const double since_end_s = x.t_s - (t0 + kTfrBlockEnd);
    if (x.t_s < t0 + kTfrBlockFirst) ++out.fixed_before;
    if (since_end_s >= -1e-6) out.refix_s = std::min(out.refix_s, since_end_s);
  }
  return out;
}

class TcPhaseFixedLagRefix : public test::TcDrive {
 protected:
  TcPhaseFixedLagRefix() : TcDrive(80.0, 100.0) { tight.carrier_phase = true; }
  const test::TcSky sky{test::kTcOrigin, {85, 62, 40, 29, 23, 54}, {10, 100, 200, 50, 290, 280}};
};

TEST_F(TcPhaseFixedLagRefix, RefixesWithinFiveSecondsAfterTheBlockedStretch) {
  const test::PhaseSimData d = tfr_make(traj, sky, t0, 81, 31);
  tight.ar_prior_hold_updates = 5;  // the held relations into the prior (default 0)
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
  const TfrRefix s = tfr_refix(traj, r, t0);
  // The ablation: the same data without the two remedies (search conditioned on the held DDs,
  // held relations in the marginal prior).
  TightOptions off = tight;
  off.ar_condition_on_held = false;
  off.ar_prior_hold_updates = 0;
  const TightResult r_off = run_fixed_lag_tight(imu, d.epochs, init, opt, off);
  const TfrRefix s_off = tfr_refix(traj, r_off, t0);
  // The shipped default (search conditioned on the held DDs, no prior holds) re-fixes as fast:
  // on a consistent float the conditioning is what matters (the prior holds are off by default
  // after the hold-out campaign, docs/fgo.md). Both are asserted; the remedies-off run is
  // printed only: on this consistent synthetic float it re-fixes in 4 s too (measured).
  TightOptions def = tight;
  def.ar_prior_hold_updates = TightOptions{}.ar_prior_hold_updates;
  def.ar_condition_on_held = TightOptions{}.ar_condition_on_held;
  const TfrRefix s_def = tfr_refix(traj, run_fixed_lag_tight(imu, d.epochs, init, opt, def), t0);
  EXPECT_LE(s_def.refix_s, 5.0);
  EXPECT_LT(s_def.max_fixed_err_m, 0.05);
  std::printf(
      "TcPhaseFixedLagRefix: re-fix %.0f s after the stretch (remedies off: %.0f s), %d fixed "
      "before it, max fixed error %.4f m (off: %.4f m), %ld relations into the prior, %ld "
      "released; update median %.2f ms\n",
      s.refix_s, s_off.refix_s, s.fixed_before, s.max_fixed_err_m, s_off.max_fixed_err_m,
      r.ar_prior_holds, r.ar_validation_failures, 1e3 * r.smoother.report.update_median_s);
  // Fixed before the stretch (35 s of open sky: the first fix after ~7 s + 5 confirming updates).
  EXPECT_GT(s.fixed_before, 10);
  // The acceptance of issue 22: the first fixed epoch within 5 s of the stretch's end.
  EXPECT_LE(s.refix_s, 5.0);
  // Every fixed epoch within 5 cm (per-epoch 1-sigma ~1 cm: SD phase 5 mm, PDOP ~2; the
  // issue's bound for a fixed epoch).
  EXPECT_LT(s.max_fixed_err_m, 0.05);
  EXPECT_GT(r.ar_prior_holds, 0);
  // The held DDs at the end are the true integers (held at 1e-3 cycle: within 0.01 cycle).
  const int checked = test::phase_sim_check_dd(r, d).fixed;
  // 5 GPS DDs + the PL pair at the end, all of them held.
  EXPECT_EQ(checked, 6);
}

// A review fix (src/fgo/fixed_lag: WindowPhase::begin_update, holds_in_solve_): a node that
// leaves the window after an update whose window solve had no holds (no phase at that update:
// the newest node is IMU-and-code only, so there are no DDs to hold) is not labelled fixed,
// even though the relations validated before are still kept for later.
TEST_F(TcPhaseFixedLagRefix, LaggedNodeNotFixedAfterAnUpdateWithoutHolds) {
  // The first 31 epochs (open sky: the stretch starts at 35 s); no phase at epochs [20, 26).
  const test::PhaseSimData d = tfr_make(traj, sky, t0, 31, 32, 20, 26);
  std::vector<NavState> lagged;
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight, &lagged);
  ASSERT_EQ(r.lagged_nodes.size(), lagged.size());
  ASSERT_EQ(r.lagged_nodes.size(), r.nodes.size());
  // The node that left at each update: update k (node k as the newest) marginalises node
  // k - window_nodes.
  const size_t w = static_cast<size_t>(opt.window_nodes);
  int fixed_before_gap = 0, checked = 0;
  for (size_t k = w; k < r.nodes.size(); ++k) {
    const bool update_without_phase = r.nodes[k].phases == 0;
    const TightNodeInfo& left = r.lagged_nodes[k - w];
    if (update_without_phase) {
      EXPECT_FALSE(left.ambiguities_fixed)
          << "node " << k - w << " left at update " << k << " whose solve had no holds";
      ++checked;
    } else if (k < 20 && left.ambiguities_fixed) {
      ++fixed_before_gap;
    }
  }
  EXPECT_EQ(checked, 6);  // the 6 updates without phase
  // The test can fail the other way only if something was fixed before: the lagged nodes that
  // left at updates with phase before the gap were fixed.
  EXPECT_GT(fixed_before_gap, 0);
  // After the gap the fix returns (its relations were kept): the last causal node is fixed.
  EXPECT_TRUE(r.nodes.back().ambiguities_fixed);
}

}  // namespace
}  // namespace plnav::fgo
