// tight.ar_min_success_rate reaches the fixed lag (docs/fgo.md "Carrier phase in the fixed
// lag"): the window's searches use the key, not a constant of their own (the key was batch-only
// and the window had 0.999 built in until this test). The drive and the
// synthetic phase are phase_sim.hpp's (8 satellites, 2 pseudolites, known integers), so the
// fixed DDs are checked against the truth.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "phase_sim.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

class TcPhaseFlSuccessRate : public test::TcDrive {
 protected:
  TcPhaseFlSuccessRate() : TcDrive(60.0, 100.0) { tight.carrier_phase = true; }
  struct FsrRun {
    TightResult r;
    int fixed_nodes = 0;
    double first_fixed_s = std::numeric_limits<double>::infinity();  ///< after t0 (s)
    int checked = 0;  ///< fixed DDs at the end, each equal to the truth
  };
  FsrRun run(double min_success_rate) {
    const test::PhaseSimData d = test::phase_sim_make(traj, sky, t0, 61, {}, 21);
    TightOptions t = tight;
    t.ar_min_success_rate = min_success_rate;
    FsrRun f;
    f.r = run_fixed_lag_tight(imu, d.epochs, init, opt, t);
    for (size_t k = 0; k < f.r.nodes.size(); ++k) {
      if (!f.r.nodes[k].ambiguities_fixed) continue;
      ++f.fixed_nodes;
      f.first_fixed_s = std::min(f.first_fixed_s, f.r.smoother.states[k].t_s - t0);
    }
    f.checked = test::phase_sim_check_dd(f.r, d).fixed;
    std::printf(
        "TcPhaseFlSuccessRate %.4f: %ld AR updates, %ld fixed, %d fixed nodes (first at %.0f s), "
        "%d fixed DDs checked\n",
        min_success_rate, f.r.ar_updates, f.r.ar_fixed_updates, f.fixed_nodes, f.first_fixed_s,
        f.checked);
    return f;
  }
  test::TcSky sky;
};

TEST_F(TcPhaseFlSuccessRate, TheKeyReachesTheFixedLag) {
  const FsrRun def = run(0.999);
  // The default (0.999, the value of the former window constant): the run of
  // TcPhaseFixedLag.FixesTheTrueDoubleDifferences (same data, seed 21): all 8 DDs held and
  // true at the end, fixed from 7 s (measured) and every node from 15 s on.
  EXPECT_EQ(def.checked, 8);
  EXPECT_LE(def.first_fixed_s, 15.0);
  EXPECT_GT(def.fixed_nodes, 40);
  // 1.0: the bootstrapped success rate is erf(1 / (2·sqrt(2)·ADOP))^n, below 1 at every set
  // until erf rounds to 1 in double (ADOP below ~0.06 cycle, against ~0.15 cycle for 0.999), so
  // the first fix must come later (measured 12 s against 7 s); with the window's own constant
  // the two runs were the same. Still right once fixed.
  const FsrRun one = run(1.0);
  EXPECT_GE(one.first_fixed_s, def.first_fixed_s + 3.0);
  EXPECT_LT(one.fixed_nodes, def.fixed_nodes);
  EXPECT_EQ(one.checked, 8);
  // 0: the ratio test alone (measured: first fix at 6 s), never later than the default.
  const FsrRun none = run(0.0);
  EXPECT_LE(none.first_fixed_s, def.first_fixed_s);
  EXPECT_GE(none.fixed_nodes, def.fixed_nodes);
}

}  // namespace
}  // namespace plnav::fgo
