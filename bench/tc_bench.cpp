// Issue 7's benchmark: the tightly coupled batch on 1 h of 200 Hz IMU and 1 Hz GNSS with 8
// single-differenced pseudoranges per epoch (and issue 21's undifferenced case: 8 satellites, 3
// of them Galileo with a system-bias state, against the SD batch) (fixed transmitters, white 0.7 m
// noise), against the loosely coupled batch on 1 Hz positions of the same drive: build + solve wall
// time and the ratio; and the TC fixed-lag update latency (median, p99, max from its
// SmootherReport). Prints figures; not a test. Usage: bench_tc_bench [duration_s [band]] (band 0:
// both batches by ceres::Solve instead of the banded LM, FgoOptions::batch_band_solver)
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
  std::vector<GnssEpoch> epochs, ud_epochs;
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
    // The same sky undifferenced (no base): a u-blox-like receiver clock (3e5 m, -72.5 m/s),
    // the last 3 satellites Galileo with a 12 m inter-system bias (one bias state per node).
    GnssEpoch u = e;
    u.undifferenced = true;
    const double dt0 = tf - traj.start_time_s();
    for (size_t i = 0; i < u.pseudoranges.size(); ++i) {
      PseudorangeRow& p = u.pseudoranges[i];
      const bool gal = i >= 5;
      p.constant_m = 0.0;
      if (gal) {
        p.bias = RowBias::kSystem;
        p.bias_name.assign(1, 'E');
      }
      p.observed_m = (p.tx_ecef_m - s.p_ecef_m).norm() + 3.0e5 - 72.5 * dt0 + (gal ? 12.0 : 0.0) +
                     0.7 * nd(gen);
    }
    epochs.push_back(std::move(e));
    ud_epochs.push_back(std::move(u));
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
  TightOptions ud_tight;
  set_undifferenced_defaults(receiver_class("ublox"), ud_tight);
  // Median of 3 runs each (a shared machine: the load varies from run to run).
  auto median3 = [](double a, double b, double c) {
    return std::max(std::min(a, b), std::min(std::max(a, b), c));
  };
  double sd_w[3], sd_c[3], ud_w[3], ud_c[3];
  TightResult ud;
  for (int i = 0; i < 3; ++i) {
    t = Clock::now();
    c = std::clock();
    run_batch_tight(sim.samples, epochs, init, opt, tight);
    sd_w[i] = secs(t);
    sd_c[i] = double(std::clock() - c) / CLOCKS_PER_SEC;
    t = Clock::now();
    c = std::clock();
    ud = run_batch_tight(sim.samples, ud_epochs, init, opt, ud_tight);
    ud_w[i] = secs(t);
    ud_c[i] = double(std::clock() - c) / CLOCKS_PER_SEC;
  }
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
  const double sw = median3(sd_w[0], sd_w[1], sd_w[2]), sc = median3(sd_c[0], sd_c[1], sd_c[2]),
               uw = median3(ud_w[0], ud_w[1], ud_w[2]), uc = median3(ud_c[0], ud_c[1], ud_c[2]);
  std::printf(
      "TC-UD batch (5 GPS + 3 Galileo, 1 bias state): %d iterations, 3D mean error %.3f m, "
      "ISB %.3f m; median of 3: UD %.3f s wall / %.3f s CPU, SD %.3f s / %.3f s: UD / SD wall "
      "%.2f, CPU %.2f\n",
      ud.smoother.report.iterations, err(ud.smoother.states),
      ud.nodes.empty() || ud.nodes.back().bias_m.empty() ? 0.0 : ud.nodes.back().bias_m[0], uw, uc,
      sw, sc, uw / sw, uc / sc);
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
