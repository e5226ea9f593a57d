#pragma once
/// @file init.hpp
/// Initial state of the factor graph: automatic alignment from the data (standstill leveling or
/// an in-motion fit over the first fixes, docs/fgo.md "Initialisation"), or from a given
/// attitude (roll/pitch/yaw w.r.t. local NED, degrees).

#include <limits>
#include <string>
#include <vector>

#include "plnav/fgo/smoother.hpp"

namespace plnav::fgo {

struct AutoInitOptions {
  /// IMU span (s) from the first fix over which the standstill test runs and the mean specific
  /// force is taken (roll/pitch).
  double static_window_s = 1.0;
  /// Standstill: per-axis standard deviation of the specific force (m/s^2) and of the angular
  /// rate (rad/s) over static_window_s at most these, and no significant motion in the fit.
  /// Automotive/consumer MEMS noise at 100-200 Hz is 0.01-0.05 m/s^2 and 1e-3-5e-3 rad/s per
  /// sample; a moving vehicle's vibration and manoeuvres are well above.
  double standstill_accel_std_m_s2 = 0.15;
  double standstill_gyro_std_rad_s = 0.02;
  /// In-motion fit: a least-squares quadratic per ENU axis over the fixes within fit_window_s of
  /// the first one (at least 4 fixes).
  double fit_window_s = 6.0;
  /// Standstill heading: only fixes at least this far (m, horizontal) from the start position
  /// give a heading candidate; a trajectory that never moves this far has no observable heading
  /// (a static start, and the end-of-run check FgoOptions::heading_min_motion_m).
  double min_displacement_m = 5.0;
  /// Heading (deg from north, of the FRD body x) for a start whose fixes never move
  /// min_displacement_m (run-file init.heading_deg); NaN = not given: the heading is left loose
  /// (0 with a 60 deg sigma).
  double heading_deg = std::numeric_limits<double>::quiet_NaN();
  /// Mounting check: the mean specific force may be tilted at most this far from body -z (deg)
  /// before the mounting is reported as wrong (a vehicle on a 30 % slope is tilted 17 deg).
  double max_tilt_deg = 60.0;
  /// The configured imu.mounting_rpy_deg (sensor -> FRD body), only to name the mounting that
  /// fits in the mounting error message.
  Eigen::Vector3d mounting_rpy_deg = Eigen::Vector3d::Zero();
};

/// Which initialisation path auto_initialise took.
/// kStatic: the IMU at rest and the fixes never move min_displacement_m (heading unobservable).
enum class InitPath { kStandstill, kMoving, kUncertain, kStatic };

/// Result of the automatic initialisation: the state at the first fix inside the IMU span and
/// the prior sigmas that the data supports (position, velocity, roll/pitch, yaw; the bias sigmas
/// are copied from the defaults passed in).
struct AutoInit {
  NavState state;
  PriorSigmas prior;
  InitPath path = InitPath::kStandstill;
  std::string description;  ///< One line for the log and SmootherReport::init_path.
  std::vector<std::string> warnings;
  /// false: no fix moved min_displacement_m, the heading is AutoInitOptions::heading_deg or
  /// loose (prior yaw sigma 60 deg).
  bool heading_observed = true;
};

/// Automatic initialisation at the first position epoch inside the IMU span (docs/fgo.md):
///  - standstill (IMU quiet and no significant motion in the fit): roll/pitch by leveling,
///    zero velocity, heading from the fixes after the IMU leaves rest against the IMU
///    dead-reckoned from rest (robust median of candidates, jumps rejected, sigma from the
///    scatter); a warning when the candidates disagree;
///  - static (standstill, and the fixes never move min_displacement_m): leveled, zero velocity,
///    heading init.heading_deg or loose; a warning, not an error;
///  - moving (fitted horizontal speed > 3 sigma and > 0.5 m/s): velocity and acceleration from
///    a weighted quadratic fit of the first fixes (fixes > 4 sigma off it left out), heading from
///    the velocity (body x along the track), roll/pitch from the mean specific force corrected
///    for the fitted acceleration; sigmas from the fit's parameter covariance (residual
///    variance, floored at the stated fix variances);
///  - uncertain (IMU not quiet, no significant motion): leveling with a wide roll/pitch sigma,
///    heading as for a standstill.
/// Also checks the mounting: a mean specific force more than max_tilt_deg from body -z, or
/// (in motion, when the first minute has turns) a lateral specific force that does not follow
/// speed * yaw rate, is an InputError naming the imu.mounting_rpy_deg that fits.
/// Throws InputError without IMU samples or with fewer than two fixes in the IMU span.
AutoInit auto_initialise(const std::vector<ImuSample>& imu, const std::vector<PositionFix>& fixes,
                         const Eigen::Vector3d& lever_arm_frd_m, const AutoInitOptions& opt,
                         const PriorSigmas& defaults = {});

/// auto_initialise(...).state (kept for callers that set their own prior sigmas).
NavState auto_initial_state(const std::vector<ImuSample>& imu,
                            const std::vector<PositionFix>& fixes,
                            const Eigen::Vector3d& lever_arm_frd_m, const AutoInitOptions& opt);

/// R_eb from roll/pitch/yaw (deg) of the FRD body w.r.t. local NED at an ECEF position
/// (R_nb = Rz(yaw) Ry(pitch) Rx(roll)), and back.
Eigen::Quaterniond q_eb_from_rpy(const Eigen::Vector3d& rpy_deg, const Eigen::Vector3d& p_ecef_m);
Eigen::Vector3d rpy_deg_from_q_eb(const Eigen::Quaterniond& q_eb, const Eigen::Vector3d& p_ecef_m);

}  // namespace plnav::fgo
