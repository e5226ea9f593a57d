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
#include <map>
#include <random>

#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

constexpr double kTflLambda_m = 299792458.0 / 1575.42e6;
constexpr double kTflCodeSigma_m = 0.4, kTflPhaseSigma_m = 0.005;

struct TflGap {
  int tx = -1, first = 0, epochs = 0;  // transmitter tx has no phase at epochs [first, first+n)
  double slip_cycles = 0.0;            // its ambiguity after the gap moves by this
};

struct TflData {
  std::vector<GnssEpoch> epochs;
  std::map<std::string, double> n_cyc;  // per arc: its SD ambiguity as observed (cycles)
};

TflData tfl_make(const Trajectory& traj, double t0, int n, const TflGap& gap, unsigned seed) {
  const Llh origin{48.08, 11.64, 520.0};
  const Vector3d o = ecef_from_llh(origin);
  const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();  // ENU -> ECEF
  const Vector3d base = o + R * Vector3d(40.0, -25.0, 1.5);
  std::vector<Vector3d> tx;
  std::vector<double> el;
  const double el_deg[8] = {75, 50, 35, 20, 60, 28, 42, 15},
               az_deg[8] = {0, 70, 140, 200, 250, 300, 20, 110};
  for (int i = 0; i < 8; ++i) {
    const double e = el_deg[i] * kDegToRad, a = az_deg[i] * kDegToRad;
    tx.push_back(o +
                 R * Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) *
                     2.0e7);
    el.push_back(e);
  }
  tx.push_back(o + R * Vector3d(90.0, 60.0, 6.0));
  tx.push_back(o + R * Vector3d(-50.0, 110.0, 4.0));
  el.push_back(0.0);
  el.push_back(0.0);
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> ni(-50000, 50000);
  std::vector<double> n_int;
  for (size_t i = 0; i < tx.size(); ++i)
    n_int.push_back(ni(gen));
  TflData d;
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    const Vector3d p_ant = antenna_position(test::truth_state(traj, e.t_s), kLever);
    for (size_t i = 0; i < tx.size(); ++i) {
      const bool pl = i >= 8;
      const std::string id = pl ? "PL0" + std::to_string(i - 7) : "G0" + std::to_string(i + 1);
      PseudorangeRow p;
      p.signal = id;
      p.pseudolite = pl;
      p.tx_ecef_m = tx[i];
      p.constant_m = -(tx[i] - base).norm();
      const double rho = (tx[i] - p_ant).norm() + p.constant_m + 120.0 + 0.8 * k;
      p.observed_m = rho + kTflCodeSigma_m * nd(gen);
      p.sigma_m = kTflCodeSigma_m;
      e.pseudoranges.push_back(p);
      const bool this_tx = static_cast<int>(i) == gap.tx;
      const double noise = nd(gen);
      if (this_tx && k >= gap.first && k < gap.first + gap.epochs) continue;  // no phase
      const bool after = this_tx && k >= gap.first + gap.epochs;
      PhaseRow r;
      r.signal = id;
      r.pseudolite = pl;
      r.system = pl ? 'P' : 'G';
      r.band = 1;
      r.arc = id + "/1/" + (after ? "2" : "1");
      r.tx_ecef_m = tx[i];
      r.constant_m = p.constant_m;
      r.wavelength_m = kTflLambda_m;
      r.sigma_m = kTflPhaseSigma_m;
      r.elevation_rad = el[i];
      const double n_cyc = n_int[i] + (pl ? -0.21 : 0.37) + (after ? gap.slip_cycles : 0.0);
      r.observed_m = rho + kTflLambda_m * n_cyc + kTflPhaseSigma_m * noise;
      d.n_cyc[r.arc] = n_cyc;
      e.phases.push_back(r);
    }
    e.has_fix = true;  // an LS-like start: metres off
    e.fix_p_ant_ecef_m = p_ant + Vector3d(nd(gen), nd(gen), nd(gen));
    d.epochs.push_back(e);
  }
  return d;
}

struct TflStats {
  int fixed = 0, fixed_after_15s = 0, nodes_after_15s = 0;
  double mean_m = 0.0, max_m = 0.0;
};

/// Causal (newest-node) antenna errors over the nodes labelled fixed.
TflStats tfl_stats(const Trajectory& traj, const TightResult& r, double t0) {
  TflStats s;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    const NavState& x = r.smoother.states[k];
    const bool late = x.t_s >= t0 + 15.0;
    s.nodes_after_15s += late ? 1 : 0;
    if (!r.nodes[k].ambiguities_fixed) continue;
    s.fixed_after_15s += late ? 1 : 0;
    const double err =
        (antenna_position(x, kLever) - antenna_position(test::truth_state(traj, x.t_s), kLever))
            .norm();
    s.mean_m += err;
    s.max_m = std::max(s.max_m, err);
    ++s.fixed;
  }
  if (s.fixed > 0) s.mean_m /= s.fixed;
  return s;
}

/// Every held DD at the end of the run against the truth; returns how many were checked.
int tfl_check_dd(const TightResult& r, const TflData& d) {
  int n = 0;
  for (size_t i = 0; i < r.phase_arc_names.size(); ++i) {
    if (!r.arc_fixed[i]) continue;
    const size_t p = size_t(r.arc_partner[i]);
    const double truth = d.n_cyc.at(r.phase_arc_names[i]) - d.n_cyc.at(r.phase_arc_names[p]);
    EXPECT_NEAR(truth, std::round(truth), 1e-9) << "the DD truth is an integer";
    // Held at 1e-3 cycle: the fixed DD is the integer to well within 0.01 cycle.
    EXPECT_NEAR(r.arc_ambiguity_cyc[i] - r.arc_ambiguity_cyc[p], truth, 0.01)
        << r.phase_arc_names[i] << " - " << r.phase_arc_names[p];
    ++n;
  }
  return n;
}

class TcPhaseFixedLag : public ::testing::Test {
 protected:
  void SetUp() override {
    imu = exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), 100.0);
    t0 = traj.start_time_s();
    init = test::truth_state(traj, t0);
    opt = test::automotive_options();
    tight.carrier_phase = true;
  }
  Trajectory traj = test::make_drive(60.0);
  std::vector<ImuSample> imu;
  double t0 = 0.0;
  NavState init;
  FgoOptions opt;
  TightOptions tight;
};

TEST_F(TcPhaseFixedLag, FixesTheTrueDoubleDifferences) {
  const TflData d = tfl_make(traj, t0, 61, {}, 21);
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
  const TflStats s = tfl_stats(traj, r, t0);
  const int checked = tfl_check_dd(r, d);
  std::printf(
      "TcPhaseFixedLag: %ld AR updates, %ld fixed, %ld released; %d fixed nodes (%d of %d after "
      "15 s), 3D mean %.4f max %.4f m; %d held DDs checked; update median %.2f ms, max %.2f ms\n",
      r.ar_updates, r.ar_fixed_updates, r.ar_validation_failures, s.fixed, s.fixed_after_15s,
      s.nodes_after_15s, s.mean_m, s.max_m, checked, 1e3 * r.smoother.report.update_median_s,
      1e3 * r.smoother.report.update_max_s);
  // 7 GPS DDs + 1 PL-PL DD at the end, all held and equal to the truth.
  EXPECT_EQ(checked, 8);
  // Causal: the float of one epoch (0.4 m code) cannot fix; the search passes its ratio and
  // success-rate tests after ~7 s and a first fix needs 5 confirming updates, so from 15 s on
  // every epoch must be fixed (8 DDs, ratio far above 3 in this geometry).
  EXPECT_EQ(s.fixed_after_15s, s.nodes_after_15s);
  // Fixed: per-epoch 1-sigma ~1 cm (SD phase 5 mm, PDOP ~2), causal (no smoothing from later
  // epochs): every fixed epoch within 5 cm (the bound), the mean within 2 cm.
  EXPECT_LT(s.max_m, 0.05);
  EXPECT_LT(s.mean_m, 0.02);
  EXPECT_EQ(r.ar_validation_failures, 0);
  // The lagged output's flag: a node leaves the window fixed once the fix holds.
  long lagged_fixed = 0;
  for (const TightNodeInfo& i : r.lagged_nodes)
    lagged_fixed += i.ambiguities_fixed ? 1 : 0;
  EXPECT_GE(lagged_fixed, s.fixed_after_15s);
}

TEST_F(TcPhaseFixedLag, ArcBridgedAcrossAGapKeepsItsAmbiguity) {
  // G03 (35 deg) has no phase for 2 s from 30 s; after the gap the detector's new arc name.
  const TflData d = tfl_make(traj, t0, 61, {2, 30, 2, 0.0}, 22);
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
  const TflStats s = tfl_stats(traj, r, t0);
  const int checked = tfl_check_dd(r, d);
  std::printf("TcPhaseFixedLag bridge: bridged %ld, rejected %ld, %d fixed nodes, max %.4f m\n",
              r.phase_bridged, r.phase_bridge_rejected, s.fixed, s.max_m);
  EXPECT_EQ(r.phase_bridged, 1);
  EXPECT_EQ(r.phase_bridge_rejected, 0);
  // The bridged arc is still held at the end (its fix kept) with the true DD.
  const auto it = std::find(r.phase_arc_names.begin(), r.phase_arc_names.end(), "G03/1/2");
  ASSERT_NE(it, r.phase_arc_names.end());
  EXPECT_TRUE(r.arc_fixed[size_t(it - r.phase_arc_names.begin())]);
  EXPECT_EQ(checked, 8);
  EXPECT_EQ(s.fixed_after_15s, s.nodes_after_15s);
  EXPECT_LT(s.max_m, 0.05);
}

TEST_F(TcPhaseFixedLag, SlipDuringTheGapStartsANewArcWithoutAWrongFix) {
  // The same gap with a 7-cycle slip inside it: the prediction must reject the bridge.
  const TflData d = tfl_make(traj, t0, 61, {2, 30, 2, 7.0}, 23);
  const TightResult r = run_fixed_lag_tight(imu, d.epochs, init, opt, tight);
  const TflStats s = tfl_stats(traj, r, t0);
  const int checked = tfl_check_dd(r, d);
  std::printf("TcPhaseFixedLag slip in gap: bridged %ld, rejected %ld, %d fixed, max %.4f m\n",
              r.phase_bridged, r.phase_bridge_rejected, s.fixed, s.max_m);
  EXPECT_EQ(r.phase_bridged, 0);
  EXPECT_EQ(r.phase_bridge_rejected, 1);
  // No wrong fix: every held DD (the new arc's too, once it joins) is the truth, and no epoch
  // labelled fixed is more than 0.10 m off (the wrong-fix bound).
  EXPECT_GE(checked, 7);
  EXPECT_LT(s.max_m, 0.10);
}

}  // namespace
}  // namespace plnav::fgo
