#pragma once
// Internal: pieces of the automatic initialisation (init.cpp) and its mounting checks
// (init_mounting.cpp).
#include <vector>

#include "plnav/fgo/init.hpp"

namespace plnav::fgo::detail {

/// Mean and per-axis standard deviation of the IMU samples in [t0, t0 + window].
struct ImuWindowStats {
  Eigen::Vector3d mean_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_gyro_rad_s = Eigen::Vector3d::Zero();
  int n = 0;
  /// Per-axis std of force and rate, and the mean rate, within the standstill limits.
  bool quiet(const AutoInitOptions& opt) const;
};
ImuWindowStats imu_window_stats(const std::vector<ImuSample>& imu, double t0_s, double window_s);

/// Throws InputError when the mean specific force (FRD body, m/s^2) is more than max_tilt_deg
/// from body -z, naming the axis-aligned imu.mounting_rpy_deg that makes it point up.
void check_gravity_direction(const Eigen::Vector3d& mean_accel_m_s2, const AutoInitOptions& opt);

/// Throws InputError when, over the first minute of fixes from index f0, the lateral specific
/// force does not follow (speed * yaw rate) as a correctly mounted IMU's does (e.g. an IMU
/// turned 180 deg about z), naming the imu.mounting_rpy_deg that fits. Does nothing when the
/// first minute has too few turns to tell (documented: a yaw mounting is not observable from
/// gravity, nor on a straight line).
void check_yaw_mounting(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                        size_t f0, const AutoInitOptions& opt);

/// Heading of the FRD body x at the first fix f0 of a start without significant motion in the
/// first fixes (init_heading.cpp, docs/fgo.md "Initialisation").
struct StartHeading {
  bool observable = false;      ///< false: no usable fix moved min_displacement_m (static).
  bool imu_checked = false;     ///< true: candidates checked against the IMU dead reckoning.
  double yaw_rad = 0.0;         ///< from north through east
  double sigma_rad = 0.0;       ///< max(2 deg, best candidate's sigma, spread)
  double spread_rad = 0.0;      ///< robust spread (1.4826 MAD) of the candidates
  int candidates = 0;           ///< fixes whose heading went into the median
  int rejected = 0;             ///< fixes inconsistent with the IMU (jumps)
  double rest_s = 0.0;          ///< span the IMU stayed at rest from the first fix (s)
  double largest_move_m = 0.0;  ///< largest horizontal distance of a fix from the start (m)
};

/// imu_at_rest: the IMU is quiet at the first fix (standstill); the IMU is then dead-reckoned
/// from rest (zero velocity at the end of the quiet span, yaw unknown), and each later fix at
/// least min_displacement_m from the start (median of the fixes at rest) whose distance agrees
/// with the dead-reckoned one gives a heading candidate (the angle between the two
/// displacements). Otherwise (uncertain start) the same with the velocity uncertainty
/// v_unc_m_s in the tolerance. Without a consistent candidate within the dead-reckoning span:
/// the displacement directions alone (imu_checked false).
StartHeading start_heading(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                           size_t f0, const AutoInitOptions& opt, bool imu_at_rest,
                           double v_unc_m_s);

/// TRIAD: the rotation NED <- body that maps f_b onto f_n exactly and body x as close as
/// possible to the direction fwd_n.
Eigen::Matrix3d triad(const Eigen::Vector3d& f_b, const Eigen::Vector3d& f_n,
                      const Eigen::Vector3d& fwd_n);

/// rpy (deg) of a sensor -> body rotation in the rot_body_from_sensor convention (ZYX).
Eigen::Vector3d rpy_deg_of_rotation(const Eigen::Matrix3d& R);

}  // namespace plnav::fgo::detail
