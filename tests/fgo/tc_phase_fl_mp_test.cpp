// Carrier phase in the tightly coupled fixed lag with time-correlated phase multipath
// (tight.phase_multipath, docs/fgo.md "Carrier phase in the fixed lag"). Simulated drive with an
// independent truth: the exact trajectory, single-differenced pseudoranges and carrier phases
// from fixed transmitters (6 satellites, 2 pseudolites); every phase carries white noise of its
// stated sigma plus a first-order Gauss-Markov multipath of the same sigma and a 15 s
// correlation time (this test's truth side: the assumptions of the model, with the τ of the
// default receiver class). The float (no integer fix: ratio threshold out of reach) must be
// consistent with the model and over-confident without it: the window's NEES of the causal
// antenna position against the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "phase_sim.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

constexpr double kTmpTau_s = 15.0;

/// n epochs at 1 Hz from t0 (phase_sim.hpp) on a 6-satellite sky, every phase with a
/// Gauss-Markov multipath of the phase sigma (5 mm) and correlation time kTmpTau_s.
std::vector<GnssEpoch> tmp_make(const Trajectory& traj, double t0, int n, unsigned seed) {
  const test::TcSky sky(test::kTcOrigin, {85, 62, 40, 29, 23, 54}, {10, 100, 200, 50, 290, 280});
  test::PhaseSimOptions o;
  o.multipath_sigma_m = test::kPhaseSimPhaseSigma_m;
  o.multipath_tau_s = kTmpTau_s;
  return test::phase_sim_generate(traj, sky, t0, n, o, seed).epochs;
}

class TcPhaseFixedLagMultipath : public test::TcDrive {
 protected:
  TcPhaseFixedLagMultipath() : TcDrive(80.0, 100.0) {
    opt.compute_covariance = true;  // the newest node's covariance per update
    tight.carrier_phase = true;
    tight.ar_ratio_threshold = 1e12;  // the float only
  }
  /// Mean NEES of the causal antenna position from 20 s (the window full, the code start
  /// forgotten) against the truth; the epochs used in *n.
  double nees(const TightResult& r, int* n) const {
    const Eigen::Matrix3d R = rot_enu_from_ecef(test::kTcOrigin);
    double sum = 0.0;
    *n = 0;
    const auto& s = r.smoother;
    for (size_t k = 0; k < s.states.size() && k < s.p_ant_cov_enu_m2.size(); ++k) {
      if (s.states[k].t_s < t0 + 20.0) continue;
      const Vector3d e_enu =
          R * (antenna_position(s.states[k], kLever) -
               antenna_position(test::truth_state(traj, s.states[k].t_s), kLever));
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(s.p_ant_cov_enu_m2[k]);
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) continue;
      sum += e_enu.dot(ldlt.solve(e_enu));
      ++*n;
    }
    return *n > 0 ? sum / *n : NAN;
  }
};

TEST_F(TcPhaseFixedLagMultipath, FloatConsistentOnlyWithTheMultipathModel) {
  double sum_on = 0.0, sum_off = 0.0, ms_on = 0.0, ms_off = 0.0;  // update medians, last seed
  int n_on = 0, n_off = 0;
  for (unsigned seed : {41u, 42u, 43u}) {
    const std::vector<GnssEpoch> epochs = tmp_make(traj, t0, 81, seed);
    TightOptions on = tight;
    on.phase_multipath = true;
    on.phase_multipath_tau_s = kTmpTau_s;
    int n = 0;
    const TightResult r_on = run_fixed_lag_tight(imu, epochs, init, opt, on);
    sum_on += nees(r_on, &n);
    ms_on = 1e3 * r_on.smoother.report.update_median_s;
    n_on += n > 0;
    TightOptions off = tight;
    off.phase_multipath = false;
    const TightResult r_off = run_fixed_lag_tight(imu, epochs, init, opt, off);
    sum_off += nees(r_off, &n);
    ms_off = 1e3 * r_off.smoother.report.update_median_s;
    n_off += n > 0;
  }
  ASSERT_EQ(n_on, 3);
  ASSERT_EQ(n_off, 3);
  const double nees_on = sum_on / 3.0, nees_off = sum_off / 3.0;
  std::printf(
      "TcPhaseFixedLagMultipath: float NEES %.2f with the model, %.2f without (3); update "
      "median %.2f ms (without: %.2f ms)\n",
      nees_on, nees_off, ms_on, ms_off);
  // Expectation 3 (the antenna position's dof) when the covariance is right. Measured 1.4 with
  // the model (the walk over-states the Gauss-Markov step over several nodes: conservative) and
  // 12.0 without (white weights average the correlated multipath). The bound 6 (2 x the
  // expectation, between the two) fails if the model stops absorbing the multipath or if the
  // white-weight float becomes consistent by some other change.
  EXPECT_LT(nees_on, 6.0);
  EXPECT_GT(nees_off, 6.0);
}

}  // namespace
}  // namespace plnav::fgo
