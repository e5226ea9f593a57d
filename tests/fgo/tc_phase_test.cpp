// Carrier phase in the tightly coupled batch (docs/fgo.md "Carrier phase") on a simulated
// drive with an independent truth: the exact trajectory, noisy single-differenced pseudoranges
// and carrier phases from fixed transmitters (8 satellites, 2 pseudolites), known integer SD
// ambiguities plus a non-integer receiver phase-bias difference per group (so only double
// differences are integers), a known relative clock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <ceres/ceres.h>

#include "drive_chain.hpp"
#include "fgo/graph/graph.hpp"
#include "gradient_check.hpp"
#include "phase_sim.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

using test::kPhaseSimLambdaL1_m;
using test::phase_sim_check_dd;
using test::phase_sim_errors;
using test::phase_sim_make;
using test::PhaseSimData;
using test::PhaseSimErrors;

class TcPhase : public test::TcDrive {
 protected:
  TcPhase() : TcDrive(60.0, 100.0) { tight.carrier_phase = true; }
  test::TcSky sky;
};

TEST_F(TcPhase, FloatConvergesAndFixEqualsTheTrueDoubleDifferences) {
  const PhaseSimData d = phase_sim_make(traj, sky, t0, 61, {}, 11);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  TightOptions code_only = tight;
  code_only.carrier_phase = false;
  const TightResult c = run_batch_tight(imu, d.epochs, init, opt, code_only);
  const double worst_float = phase_sim_check_dd(r, d).worst_float_cyc;
  const PhaseSimErrors fixed = phase_sim_errors(traj, r, true),
                       code = phase_sim_errors(traj, c, false);
  std::printf(
      "TcPhase: %d arcs, %d DD, %d fixed, ratio %.3g, float DD error max %.3f cyc; fixed nodes "
      "%ld/%zu, 3D mean %.4f m max %.4f m; code-only mean %.3f m\n",
      r.phase_arcs, r.ambiguity.double_differences, r.ambiguity.fixed, r.ambiguity.ratio,
      worst_float, r.fixed_nodes, r.nodes.size(), fixed.mean_m, fixed.max_m, code.mean_m);
  EXPECT_EQ(r.phase_arcs, 10);
  // 7 GPS DDs against the GPS reference and 1 PL-PL DD (the PLs are their own group).
  EXPECT_EQ(r.ambiguity.double_differences, 8);
  ASSERT_TRUE(r.ambiguity.accepted) << r.ambiguity.reason;
  EXPECT_EQ(r.ambiguity.fixed, 8);
  // The float DDs converge: within a quarter cycle (their sigma with 61 epochs of 0.4 m code
  // and mm phase is ~0.05 cycle; a quarter rounds to the right integer).
  EXPECT_LT(worst_float, 0.25);
  EXPECT_EQ(r.fixed_nodes, static_cast<long>(r.nodes.size()));
  // Fixed: the position is the phase's. SD phase sigma 5 mm, PDOP of this sky ~2: per-epoch
  // 1-sigma ~1 cm; the IMU links the epochs. Mean < 1.5 cm, worst < 4 cm (4 sigma); the code-
  // only TC is decimetres, so the fix must beat it five-fold.
  EXPECT_LT(fixed.mean_m, 0.015);
  EXPECT_LT(fixed.max_m, 0.04);
  EXPECT_LT(fixed.mean_m, code.mean_m / 5.0);
}

TEST_F(TcPhase, SlipStartsANewArcAndIsFixedRight) {
  // G03 slips by 7 cycles at 30 s; the detector's new arc name splits it.
  const PhaseSimData d =
      phase_sim_make(traj, sky, t0, 61, {.tx = 2, .epoch = 30, .cycles = 7.0}, 12);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  const double worst_float = phase_sim_check_dd(r, d).worst_float_cyc;
  const PhaseSimErrors fixed = phase_sim_errors(traj, r, true);
  std::printf(
      "TcPhase slip: %d arcs, %d fixed of %d DD, ratio %.3g, float %.3f cyc, fixed "
      "mean %.4f max %.4f m over %d nodes\n",
      r.phase_arcs, r.ambiguity.fixed, r.ambiguity.double_differences, r.ambiguity.ratio,
      worst_float, fixed.mean_m, fixed.max_m, fixed.count);
  EXPECT_EQ(r.phase_arcs, 11);
  ASSERT_TRUE(r.ambiguity.accepted) << r.ambiguity.reason;
  const auto it = std::find(r.phase_arc_names.begin(), r.phase_arc_names.end(), "G03/1/2");
  ASSERT_NE(it, r.phase_arc_names.end());
  EXPECT_TRUE(r.arc_fixed[size_t(it - r.phase_arc_names.begin())]);
  // No wrong fix: every epoch labelled fixed within the bounds of the clean case.
  EXPECT_GT(fixed.count, 55);
  EXPECT_LT(fixed.max_m, 0.04);
}

TEST_F(TcPhase, UndetectedSlipIsNotAWrongFix) {
  // The same 7-cycle slip left in one arc: no integer fits both halves, so either the fix is
  // refused or, if accepted, the labelled epochs stay within the wrong-fix bound (0.10 m).
  const PhaseSimData d = phase_sim_make(
      traj, sky, t0, 61, {.tx = 2, .epoch = 30, .cycles = 7.0, .new_arc = false}, 13);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  const PhaseSimErrors fixed = phase_sim_errors(traj, r, true);
  std::printf("TcPhase undetected slip: accepted %d (%s), ratio %.3g, %d fixed nodes, max %.4f\n",
              r.ambiguity.accepted, r.ambiguity.reason.c_str(), r.ambiguity.ratio, fixed.count,
              fixed.max_m);
  EXPECT_LT(fixed.max_m, 0.10);
}

TEST_F(TcPhase, BandSolverWithArcBorderMatchesCeresSolve) {
  // The float and fixed solves by BandLm with the arcs as its border (G03's first arc ends at
  // 29 s, so it is eliminated inside the sweep; the held DDs couple arcs only) against
  // ceres::Solve (SPARSE_NORMAL_CHOLESKY) on the same problem: the same optimum.
  const PhaseSimData d =
      phase_sim_make(traj, sky, t0, 61, {.tx = 2, .epoch = 30, .cycles = 7.0}, 12);
  const TightResult band = run_batch_tight(imu, d.epochs, init, opt, tight);
  FgoOptions ceres_opt = opt;
  ceres_opt.batch_band_solver = false;
  const TightResult ref = run_batch_tight(imu, d.epochs, init, ceres_opt, tight);
  ASSERT_TRUE(band.ambiguity.accepted && ref.ambiguity.accepted);
  ASSERT_EQ(band.arc_ambiguity_cyc.size(), ref.arc_ambiguity_cyc.size());
  double worst_float_cyc = 0.0, worst_cyc = 0.0, worst_m = 0.0;
  for (size_t i = 0; i < ref.arc_ambiguity_cyc.size(); ++i) {
    worst_float_cyc = std::max(worst_float_cyc, std::abs(band.arc_ambiguity_float_cyc[i] -
                                                         ref.arc_ambiguity_float_cyc[i]));
    worst_cyc = std::max(worst_cyc, std::abs(band.arc_ambiguity_cyc[i] - ref.arc_ambiguity_cyc[i]));
    EXPECT_EQ(band.arc_fixed[i], ref.arc_fixed[i]) << ref.phase_arc_names[i];
  }
  for (size_t k = 0; k < ref.smoother.states.size(); ++k)
    worst_m = std::max(worst_m,
                       (band.smoother.states[k].p_ecef_m - ref.smoother.states[k].p_ecef_m).norm());
  std::printf(
      "TcPhase band vs ceres::Solve: float N %.2e cyc, final N %.2e cyc, position %.2e m; "
      "iterations float %d / %d, fixed %d / %d\n",
      worst_float_cyc, worst_cyc, worst_m, band.phase_times.float_iterations,
      ref.phase_times.float_iterations, band.phase_times.fixed_iterations,
      ref.phase_times.fixed_iterations);
  EXPECT_EQ(band.fixed_nodes, ref.fixed_nodes);
  // BandLm takes Ceres' LM steps (batch_band.hpp): the same iterations, and the same point up to
  // the rounding of the two factorisations (measured 6e-9 cycle, 2e-9 m; bounds 1e-7). A wrong
  // step can still converge, only elsewhere inside the function tolerance (1e-10 of a cost of
  // ~600 leaves ~3.5e-4 sigma: up to 2e-6 m of the 5 mm phase): the back substitution of the
  // eliminated arc without its node coupling moved the float N by 7e-7 cycle.
  EXPECT_EQ(band.phase_times.float_iterations, ref.phase_times.float_iterations);
  EXPECT_EQ(band.phase_times.fixed_iterations, ref.phase_times.fixed_iterations);
  EXPECT_LT(worst_float_cyc, 1e-7);
  EXPECT_LT(worst_cyc, 1e-7);
  EXPECT_LT(worst_m, 1e-7);
}

TEST_F(TcPhase, EveryStretchIsFixedAgainAfterABlockedOne) {
  // Epochs 25..34 see only G01, G02 and PL01 (3 signals); after them every other track is a
  // new arc. The DDs of the second stretch are fixed in their own LAMBDA, conditioned on the
  // first stretch's, and its epochs are labelled fixed from the first epoch back.
  PhaseSimData d = phase_sim_make(traj, sky, t0, 61, {}, 15);
  test::phase_sim_block(d, 25, 35, {"G01", "G02", "PL01"});
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  phase_sim_check_dd(r, d);  // every fixed DD equals the truth
  const PhaseSimErrors fixed = phase_sim_errors(traj, r, true);
  std::printf(
      "TcPhase stretches: %d of %d stretches fixed, %d of %d DD, %ld fixed nodes, max %.4f\n",
      r.ambiguity.stretches_fixed, r.ambiguity.stretches, r.ambiguity.fixed,
      r.ambiguity.double_differences, r.fixed_nodes, fixed.max_m);
  ASSERT_TRUE(r.ambiguity.accepted) << r.ambiguity.reason;
  EXPECT_EQ(r.ambiguity.stretches, 2);
  EXPECT_EQ(r.ambiguity.stretches_fixed, 2);
  // Every node outside the blocked epochs is fixed (fixed_dd: 7 GPS + 1 PL DD before, the same
  // after on the new arcs); the 10 blocked nodes have 1 DD each and stay float.
  for (size_t k = 0; k < r.nodes.size(); ++k) {
    const double dt = r.smoother.states[k].t_s - t0;
    const bool blocked = dt > 24.5 && dt < 34.5;
    EXPECT_EQ(r.nodes[k].ambiguities_fixed, !blocked) << "node at " << dt << " s";
  }
  // The clean case's bound (FloatConverges...: 4 sigma of the fixed position).
  EXPECT_LT(fixed.max_m, 0.04);
  // One LAMBDA over the run's DDs (the former rule) is the ablation: it must not do better.
  tight.ar_per_stretch = false;
  const TightResult joint = run_batch_tight(imu, d.epochs, init, opt, tight);
  EXPECT_EQ(joint.ambiguity.stretches, 1);
  EXPECT_LE(joint.fixed_nodes, r.fixed_nodes);
}

TEST(TcPhaseFactor, ResidualIsTheModelAndJacobiansAgreeWithNumeric) {
  double pose[7] = {1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0};  // identity attitude
  double clock[2] = {5.0, 0.3};
  double amb_cyc = 1234.25;
  const Vector3d lever(0.0, 0.0, -1.0);  // antenna at (1, 2, 2)
  SdPhaseData d;
  d.tx_local_m = Vector3d(41.0, 2.0, -1.0);
  d.observed_m = 321.0;
  d.constant_m = -17.0;
  d.range_scale = 1.0003;
  d.wavelength_m = kPhaseSimLambdaL1_m;
  d.sigma_m = 0.004;
  const SdPhaseFactor f(d, lever);
  double r = 0.0;
  const double* x[3] = {pose, clock, &amb_cyc};
  ASSERT_TRUE(f.Evaluate(x, &r, nullptr));
  const double rho = std::hypot(40.0, 3.0);
  EXPECT_NEAR(r, (1.0003 * rho - 17.0 + 5.0 + kPhaseSimLambdaL1_m * 1234.25 - 321.0) / 0.004, 1e-6);
  // Jacobians at random poses, near-field and satellite-far transmitters.
  test::Rng rng;
  for (int t = 0; t < 6; ++t) {
    // Positions are offsets from a local origin (tc_factors.hpp): tens of metres.
    Eigen::Map<Vector3d> p_local(pose);
    Eigen::Map<Eigen::Quaterniond> q_eb(pose + 3);
    p_local = rng.v(30.0);
    q_eb = so3::exp_quat(rng.v(3.0));
    d.tx_local_m = rng.v(t % 2 ? 2.0e7 : 100.0);
    const SdPhaseFactor g(d, kLever);
    test::expect_jacobians_ok(g, {pose, clock, &amb_cyc}, {true, false, false});
  }
  const AmbiguityDifferenceFactor dd(7.0, 1e-3);
  double a = 10.4, b = 3.1;
  const double* y[2] = {&a, &b};
  ASSERT_TRUE(dd.Evaluate(y, &r, nullptr));
  EXPECT_NEAR(r, (10.4 - 3.1 - 7.0) / 1e-3, 1e-6);
  test::expect_jacobians_ok(dd, {&a, &b}, {false, false});
  d.wavelength_m = 0.0;
  EXPECT_THROW(SdPhaseFactor(d, lever), std::invalid_argument);
}

TEST_F(TcPhase, BadPhaseRowIsRefused) {
  PhaseSimData d = phase_sim_make(traj, sky, t0, 10, {}, 14);
  d.epochs[3].phases[0].wavelength_m = 0.0;
  EXPECT_THROW(run_batch_tight(imu, d.epochs, init, opt, tight), InputError);
  tight.ar_ratio_threshold = 0.5;
  EXPECT_THROW(tight.validate(), InputError);
  tight.ar_ratio_threshold = 3.0;
  tight.fixed_max_sigma_m = -0.01;
  EXPECT_THROW(tight.validate(), InputError);
  tight.fixed_max_sigma_m = 0.03;
  tight.fixed_min_dd = 0;
  EXPECT_THROW(tight.validate(), InputError);
}

}  // namespace
}  // namespace plnav::fgo
