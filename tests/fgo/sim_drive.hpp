#pragma once
// Simulated drives for the smoother tests: exact trajectory (plnav/imu), its IMU (exact or with
// the MEMS error model), antenna fixes at 1 Hz (exact or with white noise), truth lookup.
#include <algorithm>
#include <random>
#include <vector>

#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/imu_model.hpp"
#include "plnav/imu/preintegration.hpp"
#include "plnav/imu/trajectory.hpp"

namespace plnav::fgo::test {

inline const Eigen::Vector3d kLever(0.4, -0.2, -1.1);  // IMU -> antenna, FRD (m)

/// A drive near Munich (48.08 N): start at rest, accelerate, turns both ways, a stop-and-go.
inline Trajectory make_drive(double duration_s, double t0_s = 1.4e9) {
  TrajectoryStart st;
  st.origin = {48.08, 11.64, 520.0};
  st.heading_deg = 30.0;
  st.t0_s = t0_s;
  using M = ManoeuvreSegment;
  std::vector<M> seg = {M::hold(3.0),
                        M::speed_change(10.0, 6.0),
                        M::cruise(4.0),
                        M::turn_in(90.0, 8.0),
                        M::cruise(5.0),
                        M::turn_in(-120.0, 10.0),
                        M::speed_change(4.0, 5.0),
                        M::turn_in(200.0, 12.0),
                        M::speed_change(12.0, 6.0)};
  double used = 59.0;
  while (used + 21.0 < duration_s) {
    seg.push_back(M::turn_in(-90.0, 7.0));
    seg.push_back(M::cruise(4.0));
    seg.push_back(M::turn_in(90.0, 7.0));
    seg.push_back(M::speed_change(8.0, 3.0));
    used += 21.0;
  }
  seg.push_back(M::cruise(duration_s - used + 1.0));
  return Trajectory(st, seg);
}

inline NavState truth_state(const Trajectory& traj, double t) {
  const TrajectoryState s = traj.state(t);
  NavState n;
  n.t_s = t;
  n.q_eb = Eigen::Quaterniond(s.R_eb);
  n.p_ecef_m = s.p_ecef_m;
  n.v_ecef_m_s = s.v_ecef_m_s;
  return n;
}

/// Mean 3D antenna error (m, lever arm kLever) of states against the drive's truth.
inline double mean_antenna_error_m(const Trajectory& traj, const std::vector<NavState>& states) {
  double sum = 0.0;
  for (const NavState& s : states)
    sum +=
        (antenna_position(s, kLever) - antenna_position(truth_state(traj, s.t_s), kLever)).norm();
  return sum / static_cast<double>(states.size());
}

/// The antenna velocity (ECEF, m/s) at t_s by a central difference of the exact trajectory over
/// [ta_s, tb_s] = t_s ± 1 ms, clipped to the drive: independent of the factors' lever-arm model.
struct AntennaVelocityCd {
  double ta_s = 0.0, tb_s = 0.0;
  Eigen::Vector3d v_ecef_m_s = Eigen::Vector3d::Zero();
};
inline AntennaVelocityCd antenna_velocity_cd(const Trajectory& traj, double t_s) {
  AntennaVelocityCd v;
  v.ta_s = std::max(t_s - 1e-3, traj.start_time_s());
  v.tb_s = std::min(t_s + 1e-3, traj.end_time_s());
  v.v_ecef_m_s = (antenna_position(truth_state(traj, v.tb_s), kLever) -
                  antenna_position(truth_state(traj, v.ta_s), kLever)) /
                 (v.tb_s - v.ta_s);
  return v;
}

/// Antenna fixes at rate_hz over [t0, t1] with white noise sigma_m per ENU axis (0 = exact).
inline std::vector<PositionFix> make_fixes(const Trajectory& traj, double t0, double t1,
                                           double rate_hz, double sigma_m, unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<PositionFix> out;
  for (double t : sample_times(t0, t1, rate_hz)) {
    const NavState s = truth_state(traj, t);
    PositionFix f;
    f.t_s = t;
    f.p_ant_ecef_m = antenna_position(s, kLever);
    const Eigen::Matrix3d R = rot_enu_from_ecef(llh_from_ecef(f.p_ant_ecef_m));
    if (sigma_m > 0.0)
      f.p_ant_ecef_m += R.transpose() * Eigen::Vector3d(nd(gen), nd(gen), nd(gen)) * sigma_m;
    const double s2 = sigma_m > 0.0 ? sigma_m * sigma_m : 1e-4;  // 1 cm for exact fixes
    f.cov_ecef_m2 = s2 * Eigen::Matrix3d::Identity();
    out.push_back(f);
  }
  return out;
}

inline FgoOptions automotive_options() {
  FgoOptions o;
  o.noise = ImuErrorModel::automotive().noise();
  o.lever_arm_frd_m = kLever;
  return o;
}

/// Attitude error (deg) between two states.
inline double attitude_error_deg(const NavState& a, const NavState& b) {
  return so3::log_quat(a.q_eb.conjugate() * b.q_eb).norm() * kRadToDeg;
}

}  // namespace plnav::fgo::test
