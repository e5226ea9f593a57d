// Figures for the factor graph (issue 3): preintegration throughput, batch solve on 1 h of
// 200 Hz IMU + 1 Hz positions (build and solve wall time, iterations) per linear solver, and
// fixed-lag update latency (median, p99, max) per window length. Prints figures; not a test.
// Usage: bench_fgo_bench [duration_s=3600] [fixed_lag: skip the batch] [window: only this
// fixed-lag window, on the whole run (for profiling one window)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>

#include "bench_drive.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/smoother.hpp"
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
  auto t = Clock::now();
  const SimulatedImu sim =
      simulate_imu(traj, model, traj.start_time_s(), traj.start_time_s() + duration_s);
  std::printf("simulated %zu IMU samples in %.2f s\n", sim.samples.size(), secs(t));
  const std::vector<PositionFix> fixes = bench::noisy_fixes(traj, duration_s);
  FgoOptions opt;
  opt.noise = model.noise();
  const NavState init = bench::truth_state(traj, traj.start_time_s());

  // 1. Preintegration throughput.
  {
    Preintegration p(opt.noise, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), false);
    t = Clock::now();
    for (size_t k = 1; k < sim.samples.size(); ++k)
      p.integrate(0.005, sim.samples[k].gyro_rad_s, sim.samples[k].accel_m_s2);
    const double dt = secs(t);
    std::printf("preintegration: %.3g samples/s (%.0f ns/sample, %zu samples; dv %.1f)\n",
                (sim.samples.size() - 1) / dt, 1e9 * dt / (sim.samples.size() - 1),
                sim.samples.size() - 1, p.delta_v_m_s().norm());
  }
  // 2. Batch, per linear solver (skipped with a second argument "fixed_lag").
  const bool batch = !(argc > 2 && std::string(argv[2]) == "fixed_lag");
  for (auto [solver, name] : {std::pair{ceres::SPARSE_NORMAL_CHOLESKY, "SPARSE_NORMAL_CHOLESKY"},
                              std::pair{ceres::ITERATIVE_SCHUR, "ITERATIVE_SCHUR"},
                              std::pair{ceres::SPARSE_SCHUR, "SPARSE_SCHUR"}}) {
    if (!batch) break;
    opt.batch_linear_solver = solver;
    t = Clock::now();
    const SmootherResult r = run_batch(sim.samples, fixes, init, opt);
    double err = 0.0;
    for (const NavState& s : r.states)
      err += (s.p_ecef_m - traj.state(s.t_s).p_ecef_m).norm();
    std::printf(
        "batch %s: %zu nodes, build %.3f s, solve %.3f s, %d iterations, total %.3f s, "
        "3D mean error %.3f m\n",
        name, r.states.size(), r.report.build_s, r.report.solve_s, r.report.iterations, secs(t),
        err / r.states.size());
  }
  // 3. Fixed-lag: total and per-update latency (solve + marginalisation, from the report) for
  // windows of 5-50 nodes on the first 101 epochs (the issue-10 figures), then windows 10 and
  // 50 over the whole recording; 3D mean error of the causal and the lagged output.
  auto mean_err = [&](const std::vector<NavState>& st) {
    double e = 0.0;
    for (const NavState& s : st)
      e += (s.p_ecef_m - traj.state(s.t_s).p_ecef_m).norm();
    return e / st.size();
  };
  auto fixed_lag = [&](const std::vector<PositionFix>& fx, int window, const char* label) {
    FgoOptions o = opt;
    o.window_nodes = window;
    t = Clock::now();
    const std::clock_t c0 = std::clock();
    const SmootherResult r = run_fixed_lag(sim.samples, fx, init, o);
    const double cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf(
        "fixed lag %s, window %d: %zu nodes, total %.3f s (CPU %.3f s), update median %.3f ms, "
        "p99 %.3f ms, max %.3f ms, %d iterations, unusable %ld, rejected fixes %ld; 3D mean "
        "error causal %.3f m, lagged %.3f m (delay %.0f s)\n",
        label, window, r.states.size(), secs(t), cpu_s, 1e3 * r.report.update_median_s,
        1e3 * r.report.update_p99_s, 1e3 * r.report.update_max_s, r.report.iterations,
        r.report.updates_unusable, r.report.positions_rejected, mean_err(r.states),
        mean_err(r.lagged), r.lagged_delay_s);
  };
  if (argc > 3) {
    fixed_lag(fixes, std::atoi(argv[3]), "whole run");
    return 0;
  }
  const std::vector<PositionFix> first(fixes.begin(),
                                       fixes.begin() + std::min<size_t>(fixes.size(), 101));
  for (int w : {5, 10, 20, 50})
    fixed_lag(first, w, "101 epochs");
  for (int w : {10, 50})
    fixed_lag(fixes, w, "whole run");
  return 0;
}
