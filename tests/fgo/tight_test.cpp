// Tightly coupled smoothers on a simulated drive with an independent truth: the exact
// trajectory, synthetic single-differenced pseudoranges (and range rates) from fixed
// transmitters, and a known relative receiver clock.
#include <gtest/gtest.h>

#include <random>

#include "plnav/core/error.hpp"
#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

constexpr double kPlTropoPerM = 3.2e-4;  // N_s 1e-6 of a ground-level atmosphere

using test::tc_clock_m;
using test::TcSky;

/// Epochs at 1 Hz; signals(k) lists the transmitter indices seen at epoch k.
std::vector<GnssEpoch> make_epochs(const Trajectory& traj, const TcSky& sky, double t0, int n,
                                   const std::function<std::vector<int>(int)>& signals,
                                   bool doppler) {
  std::vector<GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    const NavState s = test::truth_state(traj, e.t_s);
    const Vector3d p_ant = antenna_position(s, kLever);
    const test::AntennaVelocityCd v = test::antenna_velocity_cd(traj, e.t_s);
    const std::vector<int> idx = signals(k);
    for (int i : idx) {
      PseudorangeRow p;
      p.signal = std::to_string(i);
      p.pseudolite = sky.pl[size_t(i)];
      if (p.pseudolite) {
        p.bias = RowBias::kPlHardware;
        p.bias_name = "PL";
      }
      p.tx_ecef_m = sky.tx[size_t(i)];
      p.range_scale = p.pseudolite ? 1.0 + kPlTropoPerM : 1.0;
      p.constant_m = -p.range_scale * (p.tx_ecef_m - sky.base).norm();
      p.observed_m =
          p.range_scale * (p.tx_ecef_m - p_ant).norm() + p.constant_m + tc_clock_m(e.t_s - t0);
      p.sigma_m = p.pseudolite ? 0.7 : 0.5;
      e.pseudoranges.push_back(p);
      if (!doppler) continue;
      RangeRateRow r;
      r.signal = p.signal;
      r.tx_ecef_m = p.tx_ecef_m;  // fixed transmitters: no velocity, no base-side term
      r.observed_m_s = (p.tx_ecef_m - p_ant).normalized().dot(-v.v_ecef_m_s) +
                       (tc_clock_m(v.tb_s - t0) - tc_clock_m(v.ta_s - t0)) / (v.tb_s - v.ta_s);
      r.sigma_m_s = 0.05;
      e.range_rates.push_back(r);
    }
    if (idx.size() >= 4) {
      e.has_fix = true;
      e.fix_p_ant_ecef_m = p_ant;
    }
    out.push_back(e);
  }
  return out;
}

struct TightErrors {
  double max_pos_m = 0.0, max_att_deg = 0.0, max_clock_m = 0.0;
};

TightErrors errors(const Trajectory& traj, const TightResult& r, double t0, double from,
                   double to) {
  TightErrors e;
  for (size_t k = 0; k < r.smoother.states.size(); ++k) {
    const NavState& s = r.smoother.states[k];
    if (s.t_s < t0 + from - 1e-6 || s.t_s > t0 + to + 1e-6) continue;
    const NavState t = test::truth_state(traj, s.t_s);
    e.max_pos_m =
        std::max(e.max_pos_m, (antenna_position(s, kLever) - antenna_position(t, kLever)).norm());
    e.max_att_deg = std::max(e.max_att_deg, test::attitude_error_deg(s, t));
    e.max_clock_m = std::max(e.max_clock_m, std::abs(r.nodes[k].clock_m - tc_clock_m(s.t_s - t0)));
  }
  return e;
}

class TightDrive : public test::TcDrive {
 protected:
  TightDrive() : TcDrive(80.0, 200.0) { tight.loss = RobustLoss::kNone; }
  /// All 10 signals, except 3 signals in [20, 32) s and 2 signals in [45, 57) s.
  static std::vector<int> degraded(int k) {
    if (k >= 20 && k < 32) return {0, 4, 8};  // 2 satellites + 1 PL
    if (k >= 45 && k < 57) return {1, 9};     // 1 satellite + 1 PL
    return {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  }
  TcSky sky;
};

TEST_F(TightDrive, NoiseFreeRecoversTruthWith4To2Signals) {
  const auto epochs = make_epochs(traj, sky, t0, 81, degraded, false);
  const TightResult r = run_batch_tight(imu, epochs, init, opt, tight);
  ASSERT_EQ(r.smoother.states.size(), 81u);
  EXPECT_EQ(r.nodes[25].pseudoranges, 3);
  EXPECT_EQ(r.nodes[50].pseudoranges, 2);
  const TightErrors all = errors(traj, r, t0, 0.0, 80.0);
  const TightErrors two = errors(traj, r, t0, 45.0, 56.0);
  std::printf(
      "TC noise-free: max antenna %.3g m (2-signal stretch %.3g m), attitude %.3g deg, "
      "clock %.3g m, %d it\n",
      all.max_pos_m, two.max_pos_m, all.max_att_deg, all.max_clock_m, r.smoother.report.iterations);
  // The bounds (as for the loosely coupled noise-free test): < 1 cm and < 0.01 deg.
  EXPECT_LT(all.max_pos_m, 0.01);
  EXPECT_LT(all.max_att_deg, 0.01);
  EXPECT_LT(all.max_clock_m, 0.01);
}

TEST_F(TightDrive, NoiseFreeWithFourSignalsEverywhereAndDoppler) {
  const auto epochs = make_epochs(
      traj, sky, t0, 81,
      [](int k) {
        return k < 10 ? std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7} : std::vector<int>{0, 3, 5, 8};
      },
      true);
  const TightResult r = run_batch_tight(imu, epochs, init, opt, tight);
  EXPECT_GT(r.range_rate_factors, 300);
  const TightErrors e = errors(traj, r, t0, 0.0, 80.0);
  std::printf("TC noise-free 4 signals + Doppler: max antenna %.3g m, attitude %.3g deg\n",
              e.max_pos_m, e.max_att_deg);
  EXPECT_LT(e.max_pos_m, 0.01);
  EXPECT_LT(e.max_att_deg, 0.01);
}

TEST_F(TightDrive, PlBiasStateRecoversAnOffset) {
  auto epochs = make_epochs(traj, sky, t0, 81, degraded, false);
  for (auto& e : epochs)
    for (auto& p : e.pseudoranges)
      if (p.pseudolite) p.observed_m += 7.5;  // unsynchronised PLs: a GPS-PL bias of 7.5 m
  tight.estimate_pl_bias = true;
  const TightResult r = run_batch_tight(imu, epochs, init, opt, tight);
  const TightErrors e = errors(traj, r, t0, 0.0, 80.0);
  EXPECT_LT(e.max_pos_m, 0.01);
  EXPECT_NEAR(r.nodes[10].pl_bias_m, 7.5, 0.01);
}

TEST_F(TightDrive, BadInputIsRefused) {
  auto epochs = make_epochs(traj, sky, t0, 10, degraded, false);
  tight.clock_white_frequency_m_sqrt_s = 0.0;
  EXPECT_THROW(run_batch_tight(imu, epochs, init, opt, tight), InputError);
  tight = TightOptions{};
  tight.clock_random_walk_frequency_m_s_sqrt_s = -1.0;
  EXPECT_THROW(run_batch_tight(imu, epochs, init, opt, tight), InputError);
  tight = TightOptions{};
  auto bad = epochs;
  bad[3].pseudoranges[0].observed_m = std::nan("");
  EXPECT_THROW(run_batch_tight(imu, bad, init, opt, tight), InputError);
  bad = epochs;
  bad[3].pseudoranges[0].sigma_m = 0.0;
  EXPECT_THROW(run_batch_tight(imu, bad, init, opt, tight), InputError);
  bad = epochs;
  std::swap(bad[2], bad[3]);
  EXPECT_THROW(run_batch_tight(imu, bad, init, opt, tight), InputError);
}

}  // namespace
}  // namespace plnav::fgo

namespace plnav::fgo {
namespace {

TEST_F(TightDrive, FixedLagNoiseFreeCausalAndLagged) {
  const auto epochs = make_epochs(traj, sky, t0, 81, degraded, true);
  std::vector<NavState> lagged;
  const TightResult r = run_fixed_lag_tight(imu, epochs, init, opt, tight, &lagged);
  ASSERT_EQ(r.smoother.states.size(), 81u);
  ASSERT_EQ(lagged.size(), 81u);
  const TightErrors causal = errors(traj, r, t0, 0.0, 80.0);
  TightResult lag = r;
  lag.smoother.states = lagged;
  const TightErrors smoothed = errors(traj, lag, t0, 0.0, 80.0);
  std::printf("TC fixed lag noise-free: causal max %.3g m / %.3g deg, lagged max %.3g m\n",
              causal.max_pos_m, causal.max_att_deg, smoothed.max_pos_m);
  // Noise-free data and an exact IMU: the causal estimate converges on the truth at every
  // update, with 2-3 signals too (the bound of the batch test).
  EXPECT_LT(causal.max_pos_m, 0.01);
  EXPECT_LT(causal.max_att_deg, 0.01);
  EXPECT_LT(smoothed.max_pos_m, 0.01);
}

}  // namespace
}  // namespace plnav::fgo

namespace plnav::fgo {
namespace {

/// Mean 3D antenna error (m) of a TC run against the drive's truth.
double mean_error_m(const Trajectory& traj, const TightResult& r) {
  return test::mean_antenna_error_m(traj, r.smoother.states);
}

TEST(TightWarmStart, ChunkedRunConvergesAsWellAsTheDirectSolve) {
  // A 300 s drive with a MEMS IMU (turn-on biases, noise) and 0.5-0.7 m white pseudorange
  // noise, solved with 60 s warm-start chunks (five chunks) and without a warm start.
  const double span_s = 300.0;
  const Trajectory traj = test::make_drive(span_s + 5.0);
  const double t0 = traj.start_time_s();
  ImuErrorModel m = ImuErrorModel::automotive();
  m.rate_hz = 100.0;
  m.seed = 5;
  const std::vector<ImuSample> imu = simulate_imu(traj, m, t0, t0 + span_s).samples;
  std::vector<GnssEpoch> epochs = make_epochs(
      traj, TcSky(), t0, static_cast<int>(span_s),
      [](int) { return std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}; }, false);
  std::mt19937 gen(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (GnssEpoch& e : epochs)
    for (PseudorangeRow& p : e.pseudoranges)
      p.observed_m += p.sigma_m * nd(gen);
  FgoOptions opt = test::automotive_options();
  opt.noise = m.noise();
  TightOptions tight;
  tight.loss = RobustLoss::kNone;
  const NavState init = test::truth_state(traj, t0);

  opt.warm_start_chunk_s = 0.0;
  const TightResult direct = run_batch_tight(imu, epochs, init, opt, tight);
  opt.warm_start_chunk_s = 60.0;
  const TightResult chunked = run_batch_tight(imu, epochs, init, opt, tight);
  const SmootherReport& rep = chunked.smoother.report;
  const double e_direct = mean_error_m(traj, direct), e_chunked = mean_error_m(traj, chunked);
  std::printf("TC warm start: %d chunks (%d it) + %d it, MAE %.4f m; direct %d it, MAE %.4f m\n",
              rep.warm_start_chunks, rep.warm_start_iterations, rep.iterations, e_chunked,
              direct.smoother.report.iterations, e_direct);
  EXPECT_EQ(direct.smoother.report.warm_start_chunks, 0);
  EXPECT_EQ(rep.warm_start_chunks, 5);  // chunks start at nodes 0, 60, 120, 180, 240
  EXPECT_EQ(rep.warm_start_chunks_failed, 0);
  EXPECT_EQ(rep.solver_summary.find("NO_CONVERGENCE"), std::string::npos) << rep.solver_summary;
  EXPECT_EQ(rep.trust_warnings, 0);
  // The same cost function solved to convergence from two starts: the same minimum, so the
  // errors agree to the solver's tolerance; 1 mm on a ~0.1 m error leaves room for LM's stop.
  EXPECT_LE(e_chunked, e_direct + 1e-3);
  double max_diff_m = 0.0;
  for (size_t k = 0; k < chunked.smoother.states.size(); ++k)
    max_diff_m =
        std::max(max_diff_m,
                 (chunked.smoother.states[k].p_ecef_m - direct.smoother.states[k].p_ecef_m).norm());
  EXPECT_LT(max_diff_m, 0.01);
  // A warm start that solved the chunks leaves the full solve little to do.
  EXPECT_LE(rep.iterations, direct.smoother.report.iterations);
  // 10 signals with 0.5-0.7 m noise, IMU-smoothed: well under a metre.
  EXPECT_LT(e_chunked, 0.5);
}

}  // namespace
}  // namespace plnav::fgo
