#pragma once
/// @file long_drive.hpp
/// A long simulated drive for the batch-scale tests (tests/fgo/batch_scale_test.cpp and the
/// Release-only tests/slow/batch_scale_test.cpp): the automotive IMU error model at 10-50 Hz
/// along test::make_drive, 1 Hz fixes with 2 m white noise.

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim_drive.hpp"

namespace plnav::fgo::test {

/// A drive of duration_s seconds with its simulated IMU (automotive error model at imu_rate_hz,
/// noise seed `seed`), the options with that IMU's noise densities and the true initial state.
struct LongDrive {
  Trajectory traj;
  std::vector<ImuSample> imu;
  FgoOptions opt = automotive_options();
  NavState init;

  explicit LongDrive(double duration_s, double imu_rate_hz = 50.0, int seed = 3)
      : traj(make_drive(duration_s + 5.0)) {
    ImuErrorModel m = ImuErrorModel::automotive();  // turn-on gyro bias 50 deg/h (1 sigma)
    m.rate_hz = imu_rate_hz;
    m.seed = seed;
    SimulatedImu sim = simulate_imu(traj, m, traj.start_time_s(), traj.start_time_s() + duration_s);
    imu = std::move(sim.samples);
    opt.noise = m.noise();
    init = truth_state(traj, traj.start_time_s());
  }
  /// 1 Hz fixes with 2 m white noise per ENU axis over the first duration_s seconds.
  std::vector<PositionFix> fixes(double duration_s) const {
    return make_fixes(traj, traj.start_time_s(), traj.start_time_s() + duration_s, 1.0, 2.0);
  }
};

/// Largest distance (m) between the node positions of two runs over the same nodes (a
/// different node count fails the test).
inline double max_position_difference_m(const std::vector<NavState>& a,
                                        const std::vector<NavState>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k)
    d = std::max(d, (a[k].p_ecef_m - b[k].p_ecef_m).norm());
  return d;
}

/// Whether the final solve stopped at its iteration cap.
inline bool hit_cap(const SmootherResult& r) {
  return r.report.solver_summary.find("NO_CONVERGENCE") != std::string::npos;
}

}  // namespace plnav::fgo::test
