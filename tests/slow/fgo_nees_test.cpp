// Monte-Carlo NEES test of the batch FGO antenna position std (FgoOptions::compute_covariance,
// issue 9 item 4) on simulated runs whose inputs have exactly the statistics the smoother
// assumes: IMU white noise and bias random walk at the FgoOptions densities, turn-on biases and
// an initial state drawn from the prior, white antenna fixes with their stated covariance.
//
// Test: the smoother reports only the per-axis std (ENU at the point), so the statistic is per
// axis at one node per run: over N independent runs, sum_i (e_i / s_i)^2 ~ chi2(N) for each of
// E, N, U (runs are independent; nodes within a run, and axes within a node, are not, so they
// are not pooled). Accept inside the two-sided 99.9 % interval of chi2(N) (false-alarm rate
// 0.1 % per axis and node, <= 0.6 % for the six checks; fixed seeds, deterministic). The same
// errors against the std scaled by sqrt(2) and 1/sqrt(2) (covariance x2, x0.5) must be rejected.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "common/nees.hpp"
#include "fgo/sim_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

constexpr double kSpan_s = 30.0;     // IMU and fixes over the first 30 s of the drive
constexpr double kFixSigma_m = 1.0;  // white, per ENU axis, 1 Hz
constexpr int kRuns = 150;           // chi2(150): average accepted in [0.65, 1.42]

struct AxisSums {
  double sum[3] = {0, 0, 0}, twice[3] = {0, 0, 0}, half[3] = {0, 0, 0};
  int n = 0;
};

bool inside(double sum, int n) {
  const plnav::test::Chi2Interval iv = plnav::test::chi2_interval_999(n);
  return sum >= iv.lo && sum <= iv.hi;
}

// One run: its own IMU errors (seed), fixes (seed) and prior draw; error at the node nearest
// to t_eval_s, normalised by the reported std, added per axis.
void one_run(const Trajectory& traj, unsigned seed, const std::vector<double>& t_eval_s,
             std::vector<AxisSums>& out) {
  const double t0 = traj.start_time_s();
  ImuErrorModel m = ImuErrorModel::automotive();
  m.seed = seed;
  const SimulatedImu sim = simulate_imu(traj, m, t0, t0 + kSpan_s);
  const std::vector<PositionFix> fixes =
      test::make_fixes(traj, t0, t0 + kSpan_s, 1.0, kFixSigma_m, seed + 1000003u);

  FgoOptions opt = test::automotive_options();
  opt.compute_covariance = true;
  // The prior states the turn-on bias distribution the simulator draws from.
  opt.prior.gyro_bias_rad_s = m.gyro_turn_on_bias_rad_s;
  opt.prior.accel_bias_m_s2 = m.accel_turn_on_bias_m_s2;

  // Prior mean = truth + a draw from the prior (tangent order of PriorFactor: p, phi, v).
  std::mt19937_64 gen(seed * 7919ull + 17ull);
  std::normal_distribution<double> nd(0.0, 1.0);
  const PriorSigmas& ps = opt.prior;
  NavState init = test::truth_state(traj, t0);
  init.p_ecef_m += ps.position_m * Eigen::Vector3d(nd(gen), nd(gen), nd(gen));
  init.v_ecef_m_s += ps.velocity_m_s * Eigen::Vector3d(nd(gen), nd(gen), nd(gen));
  const Eigen::Vector3d dphi(ps.roll_pitch_rad * nd(gen), ps.roll_pitch_rad * nd(gen),
                             ps.yaw_rad * nd(gen));
  init.q_eb = (init.q_eb * so3::exp_quat(dphi)).normalized();

  const SmootherResult r = run_batch(sim.samples, fixes, init, opt);
  ASSERT_EQ(r.p_ant_std_enu_m.size(), r.states.size()) << "covariance not computed";
  for (size_t j = 0; j < t_eval_s.size(); ++j) {
    size_t k = 0;
    for (size_t i = 0; i < r.states.size(); ++i)
      if (std::abs(r.states[i].t_s - t_eval_s[j]) < std::abs(r.states[k].t_s - t_eval_s[j])) k = i;
    const NavState& s = r.states[k];
    const Eigen::Vector3d p_true = antenna_position(test::truth_state(traj, s.t_s), kLever);
    const Eigen::Vector3d e_enu =
        rot_enu_from_ecef(llh_from_ecef(p_true)) * (antenna_position(s, kLever) - p_true);
    for (int a = 0; a < 3; ++a) {
      const double z2 = std::pow(e_enu[a] / r.p_ant_std_enu_m[k][a], 2);
      out[j].sum[a] += z2;
      out[j].twice[a] += z2 / 2.0;
      out[j].half[a] += z2 * 2.0;
    }
    ++out[j].n;
  }
}

void check(const AxisSums& s, const char* where) {
  const char* axis[] = {"E", "N", "U"};
  const plnav::test::Chi2Interval iv = plnav::test::chi2_interval_999(s.n);
  for (int a = 0; a < 3; ++a) {
    std::printf("FGO NEES %s %s: average %.3f (accepted [%.3f, %.3f]) over %d runs\n", where,
                axis[a], s.sum[a] / s.n, iv.lo / s.n, iv.hi / s.n, s.n);
    EXPECT_TRUE(inside(s.sum[a], s.n))
        << where << " " << axis[a] << ": average NEES " << s.sum[a] / s.n;
    EXPECT_FALSE(inside(s.twice[a], s.n)) << where << " " << axis[a] << ": 2 P not rejected";
    EXPECT_FALSE(inside(s.half[a], s.n)) << where << " " << axis[a] << ": P / 2 not rejected";
  }
}

// The middle node (15 s: position, velocity, attitude and biases observed from both sides) and
// the last node (only the past constrains it) of the same runs.
TEST(FgoNees, BatchPositionStdIsChiSquareConsistent) {
  const Trajectory traj = test::make_drive(60.0);
  const double t0 = traj.start_time_s();
  const std::vector<double> t_eval = {t0 + 0.5 * kSpan_s, t0 + kSpan_s};
  std::vector<AxisSums> sums(t_eval.size());
  for (int run = 0; run < kRuns; ++run) {
    one_run(traj, 500u + static_cast<unsigned>(run), t_eval, sums);
    if (HasFatalFailure()) return;
  }
  ASSERT_EQ(sums[0].n, kRuns);
  check(sums[0], "middle node");
  check(sums[1], "last node");
}

}  // namespace
}  // namespace plnav::fgo
