#pragma once
/// @file tc_drive.hpp
/// The simulated drive of the tightly coupled tests (tight_test, tc_phase_test,
/// tc_phase_fl_test): fixed transmitters around the drive's origin (8 satellites, 2
/// pseudolites), the true relative receiver clock, and a fixture with the drive's exact IMU,
/// its true start and the automotive options.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "plnav/fgo/tight.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo::test {

/// The drive's origin (make_drive starts here).
inline const Llh kTcOrigin{48.08, 11.64, 520.0};

/// Transmitters around origin: 8 satellites (ENU directions, 2e7 m away; index 0..7) and 2
/// pseudolites 80-120 m from the start, a few metres up (index 8, 9); a base 47 m away. The
/// second constructor takes other satellites (the phase tests' 6-satellite sky).
struct TcSky {
  Eigen::Vector3d base;             ///< base antenna (ECEF, m)
  std::vector<Eigen::Vector3d> tx;  ///< transmitters (ECEF, m)
  std::vector<double> el_rad;       ///< satellites' elevation (rad); 0 for the pseudolites
  std::vector<bool> pl;             ///< pseudolite or not
  explicit TcSky(const Llh& origin = kTcOrigin)
      : TcSky(origin, {75, 50, 35, 20, 60, 28, 42, 15}, {0, 70, 140, 200, 250, 300, 20, 110}) {}
  /// Satellites at the given elevations and azimuths (deg; index 0..n-1), then the same 2
  /// pseudolites (index n, n+1) and base.
  TcSky(const Llh& origin, const std::vector<double>& el_deg, const std::vector<double>& az_deg) {
    const Eigen::Vector3d o = ecef_from_llh(origin);
    const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();  // ENU -> ECEF
    base = o + R * Eigen::Vector3d(40.0, -25.0, 1.5);
    for (size_t i = 0; i < el_deg.size() && i < az_deg.size(); ++i) {
      const double e = el_deg[i] * kDegToRad, a = az_deg[i] * kDegToRad;
      tx.push_back(o + R *
                           Eigen::Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a),
                                           std::sin(e)) *
                           2.0e7);
      el_rad.push_back(e);
      pl.push_back(false);
    }
    tx.push_back(o + R * Eigen::Vector3d(90.0, 60.0, 6.0));
    tx.push_back(o + R * Eigen::Vector3d(-50.0, 110.0, 4.0));
    for (int i = 0; i < 2; ++i) {
      el_rad.push_back(0.0);
      pl.push_back(true);
    }
  }
};

/// The true relative receiver clock (m) at t_s seconds from the start: a constant drift, so the
/// clock process factor costs nothing at the truth (a noise-free case).
inline double tc_clock_m(double t_s) {
  return 120.0 + 0.8 * t_s;
}

/// A fixture on make_drive(duration_s): exact IMU samples at imu_rate_hz over the whole drive,
/// the true state at its start, the automotive options and default TightOptions.
class TcDrive : public ::testing::Test {
 protected:
  TcDrive(double duration_s, double imu_rate_hz)
      : traj(make_drive(duration_s)),
        imu(exact_imu_samples(traj, traj.start_time_s(), traj.end_time_s(), imu_rate_hz)),
        t0(traj.start_time_s()),
        init(truth_state(traj, t0)),
        opt(automotive_options()) {}
  Trajectory traj;
  std::vector<ImuSample> imu;
  double t0 = 0.0;
  NavState init;
  FgoOptions opt;
  TightOptions tight;
};

}  // namespace plnav::fgo::test
