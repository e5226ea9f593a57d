// Carrier phase in the tightly coupled batch (docs/fgo.md "Carrier phase") on a simulated
// drive with an independent truth: the exact trajectory, noisy single-differenced pseudoranges
// and carrier phases from fixed transmitters (8 satellites, 2 pseudolites), known integer SD
// ambiguities plus a non-integer receiver phase-bias difference per group (so only double
// differences are integers), a known relative clock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <ceres/ceres.h>

#include "drive_chain.hpp"
#include "fgo/graph/graph.hpp"
#include "gradient_check.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

constexpr double kTcpLambdaL1_m = 299792458.0 / 1575.42e6;
constexpr double kTcpCodeSigma_m = 0.4, kTcpPhaseSigma_m = 0.005;

/// Transmitters: 8 satellites 2e7 m away (ENU directions) and 2 pseudolites near the drive.
struct TcpSky {
  Vector3d base;
  std::vector<Vector3d> tx;
  std::vector<double> el_rad;
  std::vector<bool> pl;
  explicit TcpSky(const Llh& origin) {
    const Vector3d o = ecef_from_llh(origin);
    const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();  // ENU -> ECEF
    base = o + R * Vector3d(40.0, -25.0, 1.5);
    const double el[8] = {75, 50, 35, 20, 60, 28, 42, 15},
                 az[8] = {0, 70, 140, 200, 250, 300, 20, 110};
    for (int i = 0; i < 8; ++i) {
      const double e = el[i] * kDegToRad, a = az[i] * kDegToRad;
      tx.push_back(o +
                   R * Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) *
                       2.0e7);
      el_rad.push_back(e);
      pl.push_back(false);
    }
    tx.push_back(o + R * Vector3d(90.0, 60.0, 6.0));
    tx.push_back(o + R * Vector3d(-50.0, 110.0, 4.0));
    for (int i = 0; i < 2; ++i) {
      el_rad.push_back(0.0);
      pl.push_back(true);
    }
  }
};

double tcp_clock_m(double t) {
  return 120.0 + 0.8 * t;
}

/// The truth of one arc: its SD ambiguity (cycles) as observed (integer + group phase bias).
struct TcpArcTruth {
  double n_cyc = 0.0;
};

/// A phase slip: transmitter tx jumps by cycles from epoch k on (a new arc when split).
struct TcpSlip {
  int tx = -1, epoch = 0;
  double cycles = 0.0;
  bool split = true;
};

struct TcpData {
  std::vector<GnssEpoch> epochs;
  std::map<std::string, TcpArcTruth> arcs;
};

TcpData tcp_make(const Trajectory& traj, const TcpSky& sky, double t0, int n, const TcpSlip& slip,
                 unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> ni(-50000, 50000);
  // Receivers' phase-bias difference (cycles), one per group: not an integer.
  const double bias_gps = 0.37, bias_pl = -0.21;
  std::vector<double> n_int;
  for (size_t i = 0; i < sky.tx.size(); ++i)
    n_int.push_back(ni(gen));
  TcpData d;
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    const Vector3d p_ant = antenna_position(test::truth_state(traj, e.t_s), kLever);
    for (size_t i = 0; i < sky.tx.size(); ++i) {
      const bool pl = sky.pl[i];
      const std::string id = pl ? "PL0" + std::to_string(i - 7) : "G0" + std::to_string(i + 1);
      PseudorangeRow p;
      p.signal = id;
      p.pseudolite = pl;
      p.tx_ecef_m = sky.tx[i];
      p.constant_m = -(p.tx_ecef_m - sky.base).norm();
      const double rho = (p.tx_ecef_m - p_ant).norm() + p.constant_m + tcp_clock_m(e.t_s - t0);
      p.observed_m = rho + kTcpCodeSigma_m * nd(gen);
      p.sigma_m = kTcpCodeSigma_m;
      e.pseudoranges.push_back(p);
      PhaseRow r;
      r.signal = id;
      r.pseudolite = pl;
      r.system = pl ? 'P' : 'G';
      r.band = 1;
      const bool slipped = static_cast<int>(i) == slip.tx && k >= slip.epoch;
      r.arc = id + "/1/" + (slipped && slip.split ? "2" : "1");
      r.tx_ecef_m = p.tx_ecef_m;
      r.constant_m = p.constant_m;
      r.wavelength_m = kTcpLambdaL1_m;
      r.sigma_m = kTcpPhaseSigma_m;
      r.elevation_rad = sky.el_rad[i];
      const double n_cyc = n_int[i] + (pl ? bias_pl : bias_gps) + (slipped ? slip.cycles : 0.0);
      r.observed_m = rho + kTcpLambdaL1_m * n_cyc + kTcpPhaseSigma_m * nd(gen);
      d.arcs[r.arc].n_cyc = n_cyc;
      e.phases.push_back(r);
    }
    e.has_fix = true;  // an LS-like start: metres off
    e.fix_p_ant_ecef_m = p_ant + Vector3d(nd(gen), nd(gen), nd(gen));
    d.epochs.push_back(e);
  }
  return d;
}

struct TcpErrors {
  double mean_m = 0.0, max_m = 0.0;
  int count = 0;
};

/// Antenna errors over the nodes with fixed ambiguities (fixed_only) or all nodes.
TcpErrors tcp_errors(const Trajectory& traj, const TightResult& r, bool fixed_only) {
  TcpErrors e;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    if (fixed_only && !r.nodes[k].ambiguities_fixed) continue;
    const NavState& s = r.smoother.states[k];
    const double err =
        (antenna_position(s, kLever) - antenna_position(test::truth_state(traj, s.t_s), kLever))
            .norm();
    e.mean_m += err;
    e.max_m = std::max(e.max_m, err);
    ++e.count;
  }
  if (e.count > 0) e.mean_m /= e.count;
  return e;
}

/// Every fixed arc's DD (N − N_partner) against the truth; returns the largest float error.
double tcp_check_dd(const TightResult& r, const TcpData& d) {
  double worst_float = 0.0;
  for (size_t i = 0; i < r.phase_arc_names.size(); ++i) {
    const int p = r.arc_partner[i];
    if (p < 0) continue;
    const double truth =
        d.arcs.at(r.phase_arc_names[i]).n_cyc - d.arcs.at(r.phase_arc_names[size_t(p)]).n_cyc;
    EXPECT_NEAR(truth, std::round(truth), 1e-9) << "the DD truth is an integer";
    const double fl = r.arc_ambiguity_float_cyc[i] - r.arc_ambiguity_float_cyc[size_t(p)];
    worst_float = std::max(worst_float, std::abs(fl - truth));
    if (!r.arc_fixed[i]) continue;
    const double fx = r.arc_ambiguity_cyc[i] - r.arc_ambiguity_cyc[size_t(p)];
    EXPECT_NEAR(fx, truth, 0.01) << r.phase_arc_names[i] << " - " << r.phase_arc_names[size_t(p)];
  }
  return worst_float;
}

class TcPhase : public ::testing::Test {
 protected:
  void SetUp() override {
    imu = exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), 100.0);
    t0 = traj.start_time_s();
    init = test::truth_state(traj, t0);
    opt = test::automotive_options();
    tight.carrier_phase = true;
  }
  Trajectory traj = test::make_drive(60.0);
  TcpSky sky{Llh{48.08, 11.64, 520.0}};
  std::vector<ImuSample> imu;
  double t0 = 0.0;
  NavState init;
  FgoOptions opt;
  TightOptions tight;
};

TEST_F(TcPhase, FloatConvergesAndFixEqualsTheTrueDoubleDifferences) {
  const TcpData d = tcp_make(traj, sky, t0, 61, {}, 11);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  TightOptions code_only = tight;
  code_only.carrier_phase = false;
  const TightResult c = run_batch_tight(imu, d.epochs, init, opt, code_only);
  const double worst_float = tcp_check_dd(r, d);
  const TcpErrors fixed = tcp_errors(traj, r, true), code = tcp_errors(traj, c, false);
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
  const TcpData d = tcp_make(traj, sky, t0, 61, {2, 30, 7.0, true}, 12);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  const double worst_float = tcp_check_dd(r, d);
  const TcpErrors fixed = tcp_errors(traj, r, true);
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
  const TcpData d = tcp_make(traj, sky, t0, 61, {2, 30, 7.0, false}, 13);
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  const TcpErrors fixed = tcp_errors(traj, r, true);
  std::printf("TcPhase undetected slip: accepted %d (%s), ratio %.3g, %d fixed nodes, max %.4f\n",
              r.ambiguity.accepted, r.ambiguity.reason.c_str(), r.ambiguity.ratio, fixed.count,
              fixed.max_m);
  EXPECT_LT(fixed.max_m, 0.10);
}

TEST_F(TcPhase, BandSolverWithArcBorderMatchesCeresSolve) {
  // The float and fixed solves by BandLm with the arcs as its border (G03's first arc ends at
  // 29 s, so it is eliminated inside the sweep; the held DDs couple arcs only) against
  // ceres::Solve (SPARSE_NORMAL_CHOLESKY) on the same problem: the same optimum.
  const TcpData d = tcp_make(traj, sky, t0, 61, {2, 30, 7.0, true}, 12);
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

/// A blocked stretch: in epochs [from, to) only the transmitters `keep` are seen (code and
/// phase); from `to` on every other transmitter is back on a new arc ("/2") with a new integer,
/// as a re-acquired track.
void tcp_block(TcpData& d, int from, int to, const std::vector<std::string>& keep) {
  const auto kept = [&](const std::string& id) {
    return std::find(keep.begin(), keep.end(), id) != keep.end();
  };
  for (int k = from; k < static_cast<int>(d.epochs.size()); ++k) {
    GnssEpoch& e = d.epochs[size_t(k)];
    if (k < to) {
      std::erase_if(e.pseudoranges, [&](const PseudorangeRow& p) { return !kept(p.signal); });
      std::erase_if(e.phases, [&](const PhaseRow& r) { return !kept(r.signal); });
      continue;
    }
    for (PhaseRow& r : e.phases) {
      if (kept(r.signal)) continue;
      const std::string arc = r.signal + "/1/2";
      const double jump_cyc = 1000.0 + 37.0 * double(r.signal.back() - '0');  // new integer
      r.arc = arc;
      r.observed_m += kTcpLambdaL1_m * jump_cyc;
      d.arcs[arc].n_cyc = d.arcs[r.signal + "/1/1"].n_cyc + jump_cyc;
    }
  }
}

TEST_F(TcPhase, EveryStretchIsFixedAgainAfterABlockedOne) {
  // Epochs 25..34 see only G01, G02 and PL01 (3 signals); after them every other track is a
  // new arc. The DDs of the second stretch are fixed in their own LAMBDA, conditioned on the
  // first stretch's, and its epochs are labelled fixed from the first epoch back.
  TcpData d = tcp_make(traj, sky, t0, 61, {}, 15);
  tcp_block(d, 25, 35, {"G01", "G02", "PL01"});
  const TightResult r = run_batch_tight(imu, d.epochs, init, opt, tight);
  tcp_check_dd(r, d);  // every fixed DD equals the truth
  const TcpErrors fixed = tcp_errors(traj, r, true);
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
  d.wavelength_m = kTcpLambdaL1_m;
  d.sigma_m = 0.004;
  const SdPhaseFactor f(d, lever);
  double r = 0.0;
  const double* x[3] = {pose, clock, &amb_cyc};
  ASSERT_TRUE(f.Evaluate(x, &r, nullptr));
  const double rho = std::hypot(40.0, 3.0);
  EXPECT_NEAR(r, (1.0003 * rho - 17.0 + 5.0 + kTcpLambdaL1_m * 1234.25 - 321.0) / 0.004, 1e-6);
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
  TcpData d = tcp_make(traj, sky, t0, 10, {}, 14);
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
