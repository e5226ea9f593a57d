// Undifferenced tight coupling (one receiver, no base; docs/fgo.md "Undifferenced") on a
// simulated drive with an independent truth: a u-blox-like receiver clock (3e5 m, drifting
// -72.5 m/s and changing at -0.169 m/s², the F9P walk's figures), Galileo rows with an
// inter-system bias, and pseudolites whose clocks are random walks; white code noise, a MEMS IMU.
// Batch and fixed lag; the SD cases stay in tight_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "plnav/core/error.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

enum class UdTx { kGps, kGalileo, kPl };

/// 8 GPS and 3 Galileo satellites (fixed, 2e7 m away) and 2 pseudolites near the start.
struct UdSky {
  std::vector<Vector3d> tx;
  std::vector<UdTx> kind;
  std::vector<double> constant_m;  // known per-transmitter term (−c·dt_sat + ...), any value
  explicit UdSky(const Llh& origin) {
    const Vector3d o = ecef_from_llh(origin);
    const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();  // ENU -> ECEF
    const double el[11] = {75, 50, 35, 20, 60, 28, 42, 15, 55, 33, 25},
                 az[11] = {0, 70, 140, 200, 250, 300, 20, 110, 160, 230, 330};
    for (int i = 0; i < 11; ++i) {
      const double e = el[i] * kDegToRad, a = az[i] * kDegToRad;
      tx.push_back(o +
                   R * Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) *
                       2.0e7);
      kind.push_back(i < 8 ? UdTx::kGps : UdTx::kGalileo);
      constant_m.push_back(-3000.0 + 517.0 * i);
    }
    tx.push_back(o + R * Vector3d(90.0, 60.0, 6.0));
    tx.push_back(o + R * Vector3d(-50.0, 110.0, 4.0));
    kind.insert(kind.end(), 2, UdTx::kPl);
    constant_m.insert(constant_m.end(), 2, 0.0);
  }
};

/// The truth side (no estimator value comes from here).
struct UdTruth {
  double isb_m = 0.0;  ///< Galileo − GPS
  /// PL clocks (m) per epoch: an offset plus a random walk of density pl_rw_m_sqrt_s.
  std::vector<std::vector<double>> pl_clock_m;
  static double clock_m(double t) { return 3.0e5 - 72.5 * t - 0.5 * 0.169 * t * t; }
  static double drift_m_s(double t) { return -72.5 - 0.169 * t; }
};

UdTruth make_ud_truth(int n, double isb_m, double pl_rw_m_sqrt_s, unsigned seed) {
  UdTruth tr;
  tr.isb_m = isb_m;
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double start[2] = {2.5e4, -1.2e4};
  for (int j = 0; j < 2; ++j) {
    std::vector<double> c(static_cast<size_t>(n));
    c[0] = start[j];
    for (int k = 1; k < n; ++k)
      c[size_t(k)] = c[size_t(k - 1)] + pl_rw_m_sqrt_s * nd(gen);
    tr.pl_clock_m.push_back(c);
  }
  return tr;
}

/// Undifferenced epochs at 1 Hz, transmitters idx, white code noise (0.5 m satellites, 0.7 m
/// PLs) and range rates (0.05 m/s) for the satellites.
std::vector<GnssEpoch> make_ud_epochs(const Trajectory& traj, const UdSky& sky, const UdTruth& tr,
                                      double t0, int n, const std::vector<int>& idx,
                                      unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    e.undifferenced = true;
    const NavState s = test::truth_state(traj, e.t_s);
    const Vector3d p_ant = antenna_position(s, kLever);
    const Vector3d v_ant = test::antenna_velocity_cd(traj, e.t_s).v_ecef_m_s;
    int pl = 0;
    for (int i : idx) {
      const UdTx kind = sky.kind[size_t(i)];
      PseudorangeRow p;
      p.signal = (kind == UdTx::kPl        ? "PL0"
                  : kind == UdTx::kGalileo ? "E0"
                                           : "G0") +
                 std::to_string(i);
      p.tx_ecef_m = sky.tx[size_t(i)];
      p.constant_m = sky.constant_m[size_t(i)];
      double bias_m = 0.0;
      if (kind == UdTx::kGalileo) {
        p.bias = RowBias::kSystem;
        p.bias_name = "E";
        bias_m = tr.isb_m;
      } else if (kind == UdTx::kPl) {
        p.pseudolite = true;
        p.bias = RowBias::kPlClock;
        p.bias_name = i == 11 ? "PL01" : "PL02";
        bias_m = tr.pl_clock_m[size_t(i - 11)][size_t(k)];
        ++pl;
      }
      p.sigma_m = kind == UdTx::kPl ? 0.7 : 0.5;
      p.observed_m = (p.tx_ecef_m - p_ant).norm() + p.constant_m + UdTruth::clock_m(k) + bias_m +
                     p.sigma_m * nd(gen);
      e.pseudoranges.push_back(p);
      if (kind == UdTx::kPl) continue;
      RangeRateRow r;
      r.signal = p.signal;
      r.tx_ecef_m = p.tx_ecef_m;
      r.constant_m_s = 0.0;
      r.sigma_m_s = 0.05;
      r.observed_m_s = (p.tx_ecef_m - p_ant).normalized().dot(-v_ant) + UdTruth::drift_m_s(k) +
                       r.sigma_m_s * nd(gen);
      e.range_rates.push_back(r);
    }
    const size_t sats = e.pseudoranges.size() - size_t(pl);
    if (sats >= 4) {
      e.has_fix = true;
      e.fix_p_ant_ecef_m = p_ant + Vector3d(1.0, -1.0, 2.0);  // an LS fix a few metres off
    }
    out.push_back(e);
  }
  return out;
}

struct UdErrors {
  double mean_pos_m = 0.0, max_pos_m = 0.0, max_clock_m = 0.0;
};

UdErrors ud_errors(const Trajectory& traj, const std::vector<NavState>& states,
                   const std::vector<TightNodeInfo>& nodes, double t0) {
  UdErrors e;
  for (size_t k = 0; k < states.size(); ++k) {
    const NavState t = test::truth_state(traj, states[k].t_s);
    const double d = (antenna_position(states[k], kLever) - antenna_position(t, kLever)).norm();
    e.mean_pos_m += d / static_cast<double>(states.size());
    e.max_pos_m = std::max(e.max_pos_m, d);
    e.max_clock_m =
        std::max(e.max_clock_m, std::abs(nodes[k].clock_m - UdTruth::clock_m(states[k].t_s - t0)));
  }
  return e;
}

class UdDrive : public ::testing::Test {
 protected:
  void SetUp() override {
    t0 = traj.start_time_s();
    ImuErrorModel m = ImuErrorModel::automotive();
    m.rate_hz = 100.0;
    m.seed = 7;
    imu = simulate_imu(traj, m, t0, t0 + kSpan_s).samples;
    opt = test::automotive_options();
    opt.noise = m.noise();
    init = test::truth_state(traj, t0);
    set_undifferenced_defaults(receiver_class("ublox"), tight);
  }
  static constexpr int kEpochs = 120;
  static constexpr double kSpan_s = kEpochs;
  Trajectory traj = test::make_drive(kSpan_s + 5.0);
  UdSky sky{Llh{48.08, 11.64, 520.0}};
  double t0 = 0.0;
  std::vector<ImuSample> imu;
  FgoOptions opt;
  NavState init;
  TightOptions tight;
};

// 8 GPS satellites, 0.5 m white code noise: the receiver clock starts from the signals (3e5 m
// off any prior centre near 0) and the positions are as good as the geometry allows. Bound:
// one epoch's 3D error sigma is about PDOP (~1.6 for this sky) x 0.5 m = 0.8 m; the IMU chain
// averages over the multipath time the sigma inflation assumes, so the mean stays well below
// one epoch's sigma: 0.5 m (as TightWarmStart's 10-signal SD bound), max 3 x 0.8 m.
TEST_F(UdDrive, GpsOnlyLargeReceiverClock) {
  const UdTruth tr = make_ud_truth(kEpochs, 0.0, 0.0, 1);
  const auto epochs = make_ud_epochs(traj, sky, tr, t0, kEpochs, {0, 1, 2, 3, 4, 5, 6, 7}, 3);
  const TightResult b = run_batch_tight(imu, epochs, init, opt, tight);
  const TightResult f = run_fixed_lag_tight(imu, epochs, init, opt, tight);
  const UdErrors eb = ud_errors(traj, b.smoother.states, b.nodes, t0);
  const UdErrors ef = ud_errors(traj, f.smoother.states, f.nodes, t0);
  std::printf(
      "UD GPS 8 sats, clock 3e5 m: batch mean %.3f max %.3f m (clock max %.3f m); "
      "fixed lag mean %.3f max %.3f m (clock max %.3f m)\n",
      eb.mean_pos_m, eb.max_pos_m, eb.max_clock_m, ef.mean_pos_m, ef.max_pos_m, ef.max_clock_m);
  EXPECT_TRUE(b.bias_names.empty());
  EXPECT_EQ(b.smoother.report.trust_warnings, 0);
  for (const UdErrors& e : {eb, ef}) {
    EXPECT_LT(e.mean_pos_m, 0.5);
    EXPECT_LT(e.max_pos_m, 2.4);
    // The clock error is a position error along the vertical-ish mean line of sight: the
    // same bound.
    EXPECT_LT(e.max_clock_m, 2.4);
  }
}

// 5 GPS + 3 Galileo satellites with a 12 m Galileo − GPS bias. The bias is recovered within
// 4 sigma of its white-noise estimate (3 rows x 120 epochs of 0.5 m, times 2 for the
// correlation with clock and position), and the positions are those of the same data without
// the bias (the state absorbs a constant exactly; what is left is the prior's pull, 12 m at
// 100 m sigma against thousands of rows: < 1 cm).
TEST_F(UdDrive, GalileoInterSystemBias) {
  const std::vector<int> idx = {0, 1, 2, 4, 6, 8, 9, 10};
  const auto with =
      make_ud_epochs(traj, sky, make_ud_truth(kEpochs, 12.0, 0.0, 1), t0, kEpochs, idx, 5);
  const auto without =
      make_ud_epochs(traj, sky, make_ud_truth(kEpochs, 0.0, 0.0, 1), t0, kEpochs, idx, 5);
  const double tol_m = 4.0 * 2.0 * 0.5 / std::sqrt(3.0 * kEpochs);
  for (int fixed_lag = 0; fixed_lag < 2; ++fixed_lag) {
    auto run = [&](const std::vector<GnssEpoch>& e) {
      return fixed_lag ? run_fixed_lag_tight(imu, e, init, opt, tight)
                       : run_batch_tight(imu, e, init, opt, tight);
    };
    const TightResult a = run(with), z = run(without);
    ASSERT_EQ(a.bias_names, std::vector<std::string>{"E"});
    ASSERT_EQ(a.bias_kinds[0], RowBias::kSystem);
    const double isb = a.nodes.back().bias_m[0];
    double max_diff_m = 0.0;
    for (size_t k = 0; k < a.smoother.states.size(); ++k)
      max_diff_m = std::max(max_diff_m,
                            (a.smoother.states[k].p_ecef_m - z.smoother.states[k].p_ecef_m).norm());
    const UdErrors e = ud_errors(traj, a.smoother.states, a.nodes, t0);
    std::printf(
        "UD Galileo ISB 12 m (%s): estimate %.3f m (tol %.3f), positions vs no bias "
        "%.2g m, mean error %.3f m\n",
        fixed_lag ? "fixed lag" : "batch", isb, tol_m, max_diff_m, e.mean_pos_m);
    EXPECT_NEAR(isb, 12.0, tol_m);
    EXPECT_NEAR(z.nodes.back().bias_m[0], 0.0, tol_m);
    EXPECT_LT(max_diff_m, 0.01);
    EXPECT_LT(e.mean_pos_m, 0.5);
  }
}

/// RMS (m) of the PL clock states against the truth, over the nodes from node `from`.
double pl_clock_rms_m(const TightResult& r, const UdTruth& tr, const std::vector<NavState>& st,
                      const std::vector<TightNodeInfo>& nodes, double t0, size_t from) {
  double sum = 0.0;
  int n = 0;
  for (int j = 0; j < 2; ++j) {
    const int b = r.bias_index(j == 0 ? "PL01" : "PL02");
    if (b < 0) return std::nan("");
    for (size_t k = from; k < st.size(); ++k) {
      const auto e = static_cast<size_t>(std::lround(st[k].t_s - t0));
      const double d = nodes[k].bias_m[size_t(b)] - tr.pl_clock_m[size_t(j)][e];
      sum += d * d;
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

// The walk's sky (4 GPS satellites) plus 2 unsynchronised PLs whose clocks start 2.5e4 and
// -1.2e4 m off and walk at 0.3 m/sqrt(s) (an OCXO-to-TCXO class oscillator; the estimator keeps
// its default 1 m/sqrt(s)). The PL clocks are separable from the receiver clock through the
// 4 satellites ("Undifferenced"); the PL ranges then add geometry: positions better than the
// 4 satellites alone. PL clock bound: the receiver clock error of 4 satellites (about the
// position error, < 1 m) plus each PL row's 0.7 m over the few epochs the random walk
// averages: 1.5 m RMS.
TEST_F(UdDrive, PseudoliteClocksAreRecoveredAndHelp) {
  const UdTruth tr = make_ud_truth(kEpochs, 0.0, 0.3, 9);
  const auto with = make_ud_epochs(traj, sky, tr, t0, kEpochs, {0, 1, 2, 4, 11, 12}, 13);
  const auto without = make_ud_epochs(traj, sky, tr, t0, kEpochs, {0, 1, 2, 4}, 13);
  for (int fixed_lag = 0; fixed_lag < 2; ++fixed_lag) {
    std::vector<NavState> lagged_with, lagged_without;
    auto run = [&](const std::vector<GnssEpoch>& e, std::vector<NavState>* lagged) {
      return fixed_lag ? run_fixed_lag_tight(imu, e, init, opt, tight, lagged)
                       : run_batch_tight(imu, e, init, opt, tight);
    };
    const TightResult a = run(with, &lagged_with), z = run(without, &lagged_without);
    ASSERT_EQ(a.bias_names.size(), 2u);
    EXPECT_EQ(a.bias_kinds[1], RowBias::kPlClock);
    // The fixed lag's smoothed states (each node as it left the window) and their clocks.
    const std::vector<NavState>& sa = fixed_lag ? lagged_with : a.smoother.states;
    const std::vector<NavState>& sz = fixed_lag ? lagged_without : z.smoother.states;
    const auto& na = fixed_lag ? a.lagged_nodes : a.nodes;
    const auto& nz = fixed_lag ? z.lagged_nodes : z.nodes;
    const UdErrors ea = ud_errors(traj, sa, na, t0), ez = ud_errors(traj, sz, nz, t0);
    const double rms = pl_clock_rms_m(a, tr, sa, na, t0, 10);
    std::printf(
        "UD 4 GPS + 2 PL clocks (%s): PL clock RMS %.3f m; mean error %.3f m with the "
        "PLs, %.3f m without (max %.3f / %.3f m)\n",
        fixed_lag ? "fixed lag, lagged" : "batch", rms, ea.mean_pos_m, ez.mean_pos_m, ea.max_pos_m,
        ez.max_pos_m);
    EXPECT_LT(rms, 1.5);
    EXPECT_LT(ea.mean_pos_m, ez.mean_pos_m);
  }
}

// One bias_name with two kinds (a system bias and a PL clock both called "E") is an input
// error naming the epoch, the signal and both kinds, in the batch and the fixed lag.
TEST_F(UdDrive, OneBiasNameWithTwoKindsIsRefused) {
  auto epochs =
      make_ud_epochs(traj, sky, make_ud_truth(10, 12.0, 0.0, 1), t0, 10, {0, 1, 2, 4, 8, 11}, 5);
  epochs[3].pseudoranges.back().bias_name = "E";  // the PL row, a kPlClock
  for (int fixed_lag = 0; fixed_lag < 2; ++fixed_lag) {
    try {
      if (fixed_lag)
        run_fixed_lag_tight(imu, epochs, init, opt, tight);
      else
        run_batch_tight(imu, epochs, init, opt, tight);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("epoch 3"), std::string::npos) << what;
      EXPECT_NE(what.find("PL011"), std::string::npos) << what;
      EXPECT_NE(what.find("system bias and a PL clock"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace plnav::fgo
