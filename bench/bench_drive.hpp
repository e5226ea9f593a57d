#pragma once
// The benchmarks' drive: a start at rest, then a repeating 40 s pattern of cruises, turns both
// ways and speed changes, duration_s long, near Munich (exact trajectory, plnav/imu).
#include <random>
#include <vector>

#include "plnav/fgo/smoother.hpp"
#include "plnav/imu/imu_model.hpp"
#include "plnav/imu/trajectory.hpp"

namespace plnav::bench {

inline Trajectory make_drive(double duration_s) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.t0_s = 1.4e9;
  using M = ManoeuvreSegment;
  std::vector<M> seg = {M::hold(5.0), M::speed_change(10.0, 8.0)};
  double used = 13.0;
  while (used + 40.0 < duration_s) {
    seg.insert(seg.end(),
               {M::cruise(10.0), M::turn_in(90.0, 8.0), M::cruise(6.0), M::turn_in(-90.0, 8.0),
                M::speed_change(6.0, 4.0), M::speed_change(10.0, 4.0)});
    used += 40.0;
  }
  seg.push_back(M::cruise(duration_s - used + 1.0));
  return Trajectory(st, seg);
}

/// The true navigation state at t_s (ECEF position and velocity, body-to-ECEF attitude).
inline fgo::NavState truth_state(const Trajectory& traj, double t_s) {
  const TrajectoryState s = traj.state(t_s);
  fgo::NavState x;
  x.t_s = s.t_s;
  x.q_eb = Eigen::Quaterniond(s.R_eb);
  x.p_ecef_m = s.p_ecef_m;
  x.v_ecef_m_s = s.v_ecef_m_s;
  return x;
}

/// 1 Hz fixes over the first duration_s of the drive: the true position plus white noise of
/// 2 m per ECEF axis (seed 1), with the matching 4 m^2 covariance.
inline std::vector<fgo::PositionFix> noisy_fixes(const Trajectory& traj, double duration_s) {
  std::mt19937 gen(1);
  std::normal_distribution<double> nd(0.0, 2.0);
  std::vector<fgo::PositionFix> fixes;
  for (double tf : sample_times(traj.start_time_s(), traj.start_time_s() + duration_s, 1.0)) {
    const TrajectoryState s = traj.state(tf);
    fixes.push_back({tf, s.p_ecef_m + Eigen::Vector3d(nd(gen), nd(gen), nd(gen)),
                     4.0 * Eigen::Matrix3d::Identity()});
  }
  return fixes;
}

}  // namespace plnav::bench
