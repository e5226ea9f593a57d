// Held relations in the fixed lag's marginal prior (tight.ar_prior_hold_updates, off by default;
// docs/fgo.md "Carrier phase in the fixed lag"): a relation that entered the prior cannot be
// taken back out, so when the held set is later released and its arcs are fixed again at a
// different integer the prior and the held DDs disagree; TightResult::ar_prior_conflicts counts
// it (review 24, finding 3). Drive and synthetic phase of phase_sim.hpp (known integers). What
// is tested: no false count (the relations carried agree with the held DDs on a clean run and on
// one with an undetected slip, which the window's ambiguity ties absorb without a release) and
// nothing carried by default. A positive case was not constructed: undetected slips of 1-50
// cycles on a satellite or a PL at 30 or 40 s, with or without ar_condition_on_held, released no
// held set here (measured), so nothing was re-fixed at another integer; the counting branch is
// tested directly instead (war_prior_check, the last test).
#include <gtest/gtest.h>

#include <cstdio>

#include "fgo/fixed_lag/window_phase.hpp"
#include "phase_sim.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

class TcPhaseFlPriorConflict : public test::TcDrive {
 protected:
  TcPhaseFlPriorConflict() : TcDrive(60.0, 100.0) { tight.carrier_phase = true; }
  TightResult run(const test::PhaseSimEvent& ev, int prior_hold_updates, const char* label) {
    const test::PhaseSimData d = test::phase_sim_make(traj, sky, t0, 61, ev, 24);
    TightOptions t = tight;
    t.ar_prior_hold_updates = prior_hold_updates;
    const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, t);
    std::printf(
        "TcPhaseFlPriorConflict %s: %ld AR updates, %ld fixed, %ld released; %ld relations into "
        "the prior, %ld conflicts\n",
        label, r.ar_updates, r.ar_fixed_updates, r.ar_validation_failures, r.ar_prior_holds,
        r.ar_prior_conflicts);
    return r;
  }
  test::TcSky sky;
};

TEST_F(TcPhaseFlPriorConflict, NoConflictWhileThePriorAndTheHeldDdsAgree) {
  const TightResult clean = run({}, 5, "no slip, prior holds");
  EXPECT_GT(clean.ar_prior_holds, 0);  // relations did enter the prior: there was a comparison
  EXPECT_EQ(clean.ar_prior_conflicts, 0);
  EXPECT_EQ(clean.ar_validation_failures, 0);
  // G03 slips by 5 cycles at epoch 40, undetected (same arc name): no release, so the prior's
  // and the held integers stay the same.
  const test::PhaseSimEvent slip{.tx = 2, .epoch = 40, .cycles = 5.0, .new_arc = false};
  const TightResult r = run(slip, 5, "slip, prior holds");
  EXPECT_GT(r.ar_prior_holds, 0);
  EXPECT_EQ(r.ar_validation_failures, 0);
  EXPECT_EQ(r.ar_prior_conflicts, 0);
  // The default (no prior holds): nothing enters the prior, nothing to disagree with.
  const TightResult def = run(slip, TightOptions{}.ar_prior_hold_updates, "slip, default");
  EXPECT_EQ(def.ar_prior_holds, 0);
  EXPECT_EQ(def.ar_prior_conflicts, 0);
}

// The counting branch itself (window_ar.cpp carry_holds -> war_prior_check), which the drives
// above never reach: relations N_a − N_b in the prior against a held DD, closed-form integers.
TEST(TcPhaseFlPriorCheck, CountsAHeldDdAtAnotherInteger) {
  using detail::HeldDd;
  using detail::WarPrior;
  detail::WarRelations prior(4);
  ASSERT_TRUE(prior.join(0, 1, 3.0));  // N_0 − N_1 = 3
  const auto held = [](int a, int b, double z) { return HeldDd{{a, 0}, {b, 0}, z}; };
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 1, 4.0)), WarPrior::kConflicts);
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 1, 3.0)), WarPrior::kAgrees);
  EXPECT_EQ(detail::war_prior_check(prior, held(1, 0, -3.0)), WarPrior::kAgrees);  // reversed
  EXPECT_EQ(detail::war_prior_check(prior, held(2, 3, 1.0)), WarPrior::kUnknown);
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 2, 1.0)), WarPrior::kUnknown);
  // Implied through a chain: N_1 − N_2 = −5 gives N_0 − N_2 = −2.
  ASSERT_TRUE(prior.join(1, 2, -5.0));
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 2, -2.0)), WarPrior::kAgrees);
  EXPECT_EQ(detail::war_prior_check(prior, held(2, 0, -2.0)), WarPrior::kConflicts);
  // The rule is the integer one: 0.5 cycle apart or more is another integer.
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 1, 3.49)), WarPrior::kAgrees);
  EXPECT_EQ(detail::war_prior_check(prior, held(0, 1, 3.5)), WarPrior::kConflicts);
}

}  // namespace
}  // namespace plnav::fgo
