// Time-correlated carrier multipath in the tightly coupled batch (docs/fgo.md "Time-correlated
// carrier multipath", tight.phase_mp_tau_s) on the simulated drive of tc_drive.hpp with an
// independent truth: phase_sim.hpp's phases plus a first-order Gauss-Markov multipath per
// transmitter drawn here. With the Gauss-Markov state the fixed positions' formal covariance
// matches their error (NEES near its 3 dof); without it the white phase sigma claims
// millimetres for centimetre errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "phase_sim.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

/// Zenith sigma (m) and correlation time (s) of the drawn multipath: a few times the 5 mm
/// white phase noise, over the ublox class's 15 s.
constexpr double kMpSim_sigma_m = 0.01, kMpSim_tau_s = 15.0;

/// Adds to every phase row of d a Gauss-Markov multipath per transmitter (1 Hz epochs), its
/// sigma grown with the elevation as the estimator's model (tight.phase_mp_sigma_m) does.
void mp_sim_add(test::PhaseSimData& d, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double rho = std::exp(-1.0 / kMpSim_tau_s);
  std::map<std::string, double> m;  // per signal: the current multipath (m)
  for (GnssEpoch& e : d.epochs)
    for (PhaseRow& r : e.phases) {
      const double s = std::sin(r.elevation_rad);
      const double sigma =
          kMpSim_sigma_m * (r.pseudolite ? 1.0 : std::sqrt(0.5 * (1 + 1 / (s * s))));
      auto [it, fresh] = m.try_emplace(r.signal, sigma * nd(gen));
      if (!fresh) it->second = rho * it->second + sigma * std::sqrt(1.0 - rho * rho) * nd(gen);
      r.observed_m += it->second;
    }
}

/// 3·mean|e|²/mean(σ_3d²) over the nodes labelled fixed: E|e|² = trace of the position
/// covariance, so a consistent covariance gives 3 (the trace form of the NEES; the nodes'
/// errors are correlated, so the full 3x3 form would not be better determined).
struct MpSimNees {
  double nees = 0.0, mean_err_m = 0.0, mean_sigma_m = 0.0;
  int nodes = 0;
};
MpSimNees mp_sim_nees(const Trajectory& traj, const TightResult& r) {
  MpSimNees n;
  double e2 = 0.0, s2 = 0.0;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    if (!r.nodes[k].ambiguities_fixed || !std::isfinite(r.nodes[k].fixed_sigma_3d_m)) continue;
    const NavState& s = r.smoother.states[k];
    const double err =
        (antenna_position(s, kLever) - antenna_position(test::truth_state(traj, s.t_s), kLever))
            .norm();
    e2 += err * err;
    s2 += r.nodes[k].fixed_sigma_3d_m * r.nodes[k].fixed_sigma_3d_m;
    n.mean_err_m += err;
    n.mean_sigma_m += r.nodes[k].fixed_sigma_3d_m;
    ++n.nodes;
  }
  if (n.nodes == 0) return n;
  n.nees = 3.0 * e2 / s2;
  n.mean_err_m /= n.nodes;
  n.mean_sigma_m /= n.nodes;
  return n;
}

class TcPhaseMp : public test::TcDrive {
 protected:
  TcPhaseMp() : TcDrive(120.0, 100.0) {
    tight.carrier_phase = true;
    tight.phase_variance_factor = false;  // the formal covariance as it is
    tight.fixed_max_sigma_m = 100.0;      // every fixed node gets its sigma, none is dropped
  }
  test::TcSky sky;
};

TEST_F(TcPhaseMp, GaussMarkovStateMakesTheFixedCovarianceHonest) {
  test::PhaseSimData d = test::phase_sim_make(traj, sky, t0, 121, {}, 31);
  mp_sim_add(d, 32);
  TightOptions gm = tight;
  gm.phase_mp_tau_s = kMpSim_tau_s;
  gm.phase_mp_sigma_m = kMpSim_sigma_m;
  const TightResult on = run_batch_tight(imu, d.epochs, init, opt, gm);
  const TightResult off = run_batch_tight(imu, d.epochs, init, opt, tight);
  const MpSimNees a = mp_sim_nees(traj, on), b = mp_sim_nees(traj, off);
  std::printf(
      "TcPhaseMp: GM on: %d fixed nodes, mean err %.4f m, mean sigma %.4f m, NEES %.2f; off: %d, "
      "%.4f m, %.4f m, NEES %.2f\n",
      a.nodes, a.mean_err_m, a.mean_sigma_m, a.nees, b.nodes, b.mean_err_m, b.mean_sigma_m, b.nees);
  ASSERT_TRUE(on.ambiguity.accepted) << on.ambiguity.reason;
  ASSERT_TRUE(off.ambiguity.accepted) << off.ambiguity.reason;
  test::phase_sim_check_dd(on, d);  // every fixed DD is the true integer
  test::phase_sim_check_dd(off, d);
  // Most of the 121 nodes are labelled fixed in both (8 DDs, all fixed without multipath).
  EXPECT_GT(a.nodes, 100);
  EXPECT_GT(b.nodes, 100);
  // Consistent: 3 in expectation. The multipath of 10 transmitters decorrelates over ~2τ = 30 s,
  // so 121 s give ~40 independent squared errors (10 × 4 windows, mixed into 3 axes): the
  // ratio's relative spread ~ sqrt(2/40) = 0.22; [1, 9] is 3 within a factor 3 (5 spreads).
  // Measured 2.9 here, 3.0 and 4.4 with seeds 41/42 and 51/52 (without the state 141, 220).
  EXPECT_GT(a.nees, 1.0);
  EXPECT_LT(a.nees, 9.0);
  // Without the state the white 5 mm phase sigma claims a few mm for the cm errors: NEES well
  // above the same factor-3 band's top.
  EXPECT_GT(b.nees, 9.0);
}

TEST(TcPhaseMpOptions, BadKeysAreRefused) {
  TightOptions t;
  t.phase_mp_tau_s = -1.0;
  EXPECT_THROW(t.validate(), InputError);
  t.phase_mp_tau_s = 15.0;
  t.phase_mp_sigma_m = 0.0;
  EXPECT_THROW(t.validate(), InputError);
  t.phase_mp_sigma_m = 0.01;
  EXPECT_NO_THROW(t.validate());
}

}  // namespace
}  // namespace plnav::fgo
