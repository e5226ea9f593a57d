// Issue 7's benchmark: the tightly coupled batch on 1 h of 200 Hz IMU and 1 Hz GNSS with 8
// single-differenced pseudoranges per epoch (fixed transmitters, white 0.7 m noise), against the
// loosely coupled batch on 1 Hz positions of the same drive: build + solve wall time and the
// ratio; and the TC fixed-lag update latency (median, p99, max from its SmootherReport). Prints
// figures; not a test. Usage: bench_tc_bench [duration_s [band]] (band 0: both batches by
// ceres::Solve instead of the banded LM, FgoOptions::batch_band_solver)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

#include "bench_drive.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/imu_model.hpp"
#include "plnav/imu/trajectory.hpp"

using namespace plnav;
using namespace plnav::fgo;
using Clock = std::chrono::steady_clock;

static double secs(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

int main(int argc, char** argv) {
  const double duration_s = argc > 1 ? std::atof(argv[1]) : 3600.0;
  const Trajectory traj = bench::make_drive(duration_s);
  ImuErrorModel model = ImuErrorModel::automotive();
  const SimulatedImu sim =
      simulate_imu(traj, model, traj.start_time_s(), traj.start_time_s() + duration_s);
  const Eigen::Vector3d o = ecef_from_llh(traj.start().origin);
  const Eigen::Matrix3d R = rot_enu_from_ecef(traj.start().origin).transpose();
  const Eigen::Vector3d base = o + R * Eigen::Vector3d(40.0, -25.0, 1.5);
  std::vector<Eigen::Vector3d> sats;
  const double el[8] = {75, 50, 35, 20, 60, 28, 42, 15},
               az[8] = {0, 70, 140, 200, 250, 300, 20, 110};
  for (int i = 0; i < 8; ++i) {
    const double e = el[i] * kDegToRad, a = az[i] * kDegToRad;
    sats.push_back(
        o + R * Eigen::Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) *
                2.0e7);
  }
  std::mt19937 gen(1);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<PositionFix> fixes;
  std::vector<GnssEpoch> epochs;
  for (double tf : sample_times(traj.start_time_s(), traj.start_time_s() + duration_s, 1.0)) {
    const TrajectoryState s = traj.state(tf);
    fixes.push_back({tf, s.p_ecef_m + 2.0 * Eigen::Vector3d(nd(gen), nd(gen), nd(gen)),
                     4.0 * Eigen::Matrix3d::Identity()});
    GnssEpoch e;
    e.t_s = tf;
    e.has_fix = true;
    e.fix_p_ant_ecef_m = fixes.back().p_ant_ecef_m;
    for (const Eigen::Vector3d& x : sats) {
      PseudorangeRow p;
      p.tx_ecef_m = x;
      p.constant_m = -(x - base).norm();
      p.observed_m = (x - s.p_ecef_m).norm() + p.constant_m + 50.0 +
                     0.3 * (tf - traj.start_time_s()) + 0.7 * nd(gen);
      p.sigma_m = 0.7;
      e.pseudoranges.push_back(p);
    }
    epochs.push_back(std::move(e));
  }
  FgoOptions opt;
  opt.batch_band_solver = argc > 2 ? std::atoi(argv[2]) != 0 : true;
  opt.noise = model.noise();
  const NavState init = bench::truth_state(traj, traj.start_time_s());
  TightOptions tight;

  // Process CPU time as well: on a shared machine the wall time measures the other jobs too.
  auto t = Clock::now();
  std::clock_t c = std::clock();
  const SmootherResult lc = run_batch(sim.samples, fixes, init, opt);
  const double lc_s = secs(t), lc_cpu_s = double(std::clock() - c) / CLOCKS_PER_SEC;
  t = Clock::now();
  c = std::clock();
  const TightResult tc = run_batch_tight(sim.samples, epochs, init, opt, tight);
  const double tc_s = secs(t), tc_cpu_s = double(std::clock() - c) / CLOCKS_PER_SEC;
  auto err = [&](const std::vector<NavState>& states) {
    double e = 0.0;
    for (const NavState& s : states)
      e += (s.p_ecef_m - traj.state(s.t_s).p_ecef_m).norm();
    return e / states.size();
  };
  std::printf(
      "LC batch: %zu nodes, build %.3f s, solve %.3f s, %d iterations, total %.3f s, "
      "3D mean error %.3f m\n",
      lc.states.size(), lc.report.build_s, lc.report.solve_s, lc.report.iterations, lc_s,
      err(lc.states));
  std::printf(
      "TC batch: %zu nodes, %ld pseudorange factors, build %.3f s, solve %.3f s, %d "
      "iterations, total %.3f s, 3D mean error %.3f m\n",
      tc.smoother.states.size(), tc.pseudorange_factors, tc.smoother.report.build_s,
      tc.smoother.report.solve_s, tc.smoother.report.iterations, tc_s, err(tc.smoother.states));
  std::printf("TC / LC wall time: %.2f; CPU time: %.3f / %.3f s = %.2f\n", tc_s / lc_s, tc_cpu_s,
              lc_cpu_s, tc_cpu_s / lc_cpu_s);
  // TC fixed lag over the first 10 minutes: mean update time.
  const size_t n_fl = std::min<size_t>(epochs.size(), 600);
  const std::vector<GnssEpoch> first(epochs.begin(), epochs.begin() + long(n_fl));
  t = Clock::now();
  const std::clock_t c0 = std::clock();
  const TightResult fl = run_fixed_lag_tight(sim.samples, first, init, opt, tight);
  const double fl_s = secs(t), fl_cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const SmootherReport& r = fl.smoother.report;
  std::printf(
      "TC fixed lag (%d nodes): %zu updates in %.3f s (CPU %.3f s), %.2f ms per update (incl. "
      "preintegration); update (solve + marginalisation) median %.3f ms, p99 %.3f ms, max %.3f "
      "ms, %d iterations; causal 3D mean error %.3f m\n",
      opt.window_nodes, n_fl, fl_s, fl_cpu_s, 1e3 * fl_s / n_fl, 1e3 * r.update_median_s,
      1e3 * r.update_p99_s, 1e3 * r.update_max_s, r.iterations, err(fl.smoother.states));
  return 0;
}
