// Figures for the factor graph (issue 3): preintegration throughput, batch solve on 1 h of
// 200 Hz IMU + 1 Hz positions (build and solve wall time, iterations) per linear solver, and
// fixed-lag update latency (median, p99). Prints figures; not a test.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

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
  std::mt19937 gen(1);
  std::normal_distribution<double> nd(0.0, 2.0);
  std::vector<PositionFix> fixes;
  for (double tf : sample_times(traj.start_time_s(), traj.start_time_s() + duration_s, 1.0)) {
    const TrajectoryState s = traj.state(tf);
    fixes.push_back({tf, s.p_ecef_m + Eigen::Vector3d(nd(gen), nd(gen), nd(gen)),
                     4.0 * Eigen::Matrix3d::Identity()});
  }
  FgoOptions opt;
  opt.noise = model.noise();
  const TrajectoryState s0 = traj.state(traj.start_time_s());
  NavState init;
  init.t_s = s0.t_s;
  init.q_eb = Eigen::Quaterniond(s0.R_eb);
  init.p_ecef_m = s0.p_ecef_m;
  init.v_ecef_m_s = s0.v_ecef_m_s;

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
  // 2. Batch, per linear solver.
  for (auto [solver, name] : {std::pair{ceres::SPARSE_NORMAL_CHOLESKY, "SPARSE_NORMAL_CHOLESKY"},
                              std::pair{ceres::ITERATIVE_SCHUR, "ITERATIVE_SCHUR"},
                              std::pair{ceres::SPARSE_SCHUR, "SPARSE_SCHUR"}}) {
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
  // 3. Fixed-lag update latency.
  {
    std::vector<double> lat;
    const SmootherResult r = run_fixed_lag(sim.samples, fixes, init, opt);
    (void)r;
    FixedLagSmoother fl(opt, init);
    // Re-run node by node to time each update (preintegration excluded: it runs as samples come).
    size_t i = 0;
    double last_t = fixes.front().t_s;
    for (size_t k = 0; k < std::min<size_t>(fixes.size(), 1200); ++k) {
      std::shared_ptr<Preintegration> pre;
      if (k > 0) {
        const NavState x = fl.latest();
        pre = std::make_shared<Preintegration>(opt.noise, x.bg_rad_s, x.ba_m_s2);
        while (i + 1 < sim.samples.size() && sim.samples[i + 1].t_s <= fixes[k].t_s) {
          if (sim.samples[i].t_s >= last_t)
            pre->integrate(sim.samples[i + 1].t_s - sim.samples[i].t_s,
                           0.5 * (sim.samples[i].gyro_rad_s + sim.samples[i + 1].gyro_rad_s),
                           0.5 * (sim.samples[i].accel_m_s2 + sim.samples[i + 1].accel_m_s2));
          ++i;
        }
        last_t = fixes[k].t_s;
      }
      fl.add_node(fixes[k].t_s, pre, &fixes[k]);
      if (k > 20) lat.push_back(fl.last_update_s());
    }
    std::sort(lat.begin(), lat.end());
    std::printf(
        "fixed lag (%d nodes, %d iterations): update median %.2f ms, p99 %.2f ms (%zu "
        "updates)\n",
        opt.window_nodes, opt.window_iterations, 1e3 * lat[lat.size() / 2],
        1e3 * lat[lat.size() * 99 / 100], lat.size());
  }
  return 0;
}
