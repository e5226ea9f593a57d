#pragma once
/// @file metrics.hpp
/// Errors of an estimated trajectory against a reference, and their statistics
/// (DESIGN.md §5). Errors are expressed in local ENU at the reference (true) position of each
/// epoch: err_enu = R_enu(p_true) (p_est - p_true); velocity errors likewise,
/// v_err_enu = R_enu(p_true) (v_est - v_true), where both the estimate and the reference carry
/// a velocity (docs/evaluate.md "Velocity error").

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/gps_time.hpp"
#include "plnav/eval/interpolate.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {

/// Error of one estimate epoch.
struct EpochError {
  GpsTime time;
  Eigen::Vector3d err_enu_m = Eigen::Vector3d::Zero();  ///< East, north, up error (m).
  double err_2d_m = 0.0;                                ///< Horizontal norm sqrt(e^2 + n^2) (m).
  double err_3d_m = 0.0;                                ///< Full norm (m).
  bool has_dop = false;
  double pdop = 0.0, hdop = 0.0, vdop = 0.0;
  /// Velocity error (estimate - reference) in the same ENU frame (m/s), if has_velocity: the
  /// estimate point has a velocity and the reference one at its time (interpolate_velocity).
  bool has_velocity = false;
  Eigen::Vector3d v_err_enu_m_s = Eigen::Vector3d::Zero();
  double v_err_2d_m_s = 0.0;  ///< Horizontal norm (m/s).
  double v_err_3d_m_s = 0.0;  ///< Full norm (m/s).
};

struct ErrorOptions {
  InterpOptions interp;
  /// Only estimates with start <= t <= end are evaluated (others counted as outside_window).
  std::optional<GpsTime> start, end;
};

/// Errors of one estimate series.
struct ErrorSeries {
  std::string name;
  std::vector<EpochError> epochs;
  long estimates = 0;       ///< Points in the estimate.
  long outside_truth = 0;   ///< Rejected: outside the reference span or in a reference gap.
  long outside_window = 0;  ///< Ignored: outside [start, end].
};

/// Interpolates the reference at every estimate time and computes the ENU errors.
ErrorSeries compute_errors(const std::vector<TrajectoryPoint>& estimate,
                           const std::vector<TrajectoryPoint>& reference,
                           const ErrorOptions& opt = {}, const std::string& name = "");

/// Statistics of one series. Undefined values (no epochs, no DOPs) are NaN.
struct Metrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  long epochs = 0;
  long outside_truth = 0;
  double mae_2d_m = kNaN;  ///< Mean of the 2D error norms (the paper's "MAE").
  double max_2d_m = kNaN;
  double rmse_2d_m = kNaN;
  double p95_2d_m = kNaN;  ///< 95th percentile, see percentile().
  double mae_3d_m = kNaN;
  double max_3d_m = kNaN;
  double rmse_3d_m = kNaN;
  double p95_3d_m = kNaN;
  Eigen::Vector3d mean_enu_m = Eigen::Vector3d::Constant(kNaN);  ///< Mean (bias) of the errors.
  double mean_pdop = kNaN, mean_hdop = kNaN, mean_vdop = kNaN;   ///< Over epochs with DOP.
  /// Velocity error statistics over the v_epochs epochs with EpochError::has_velocity (NaN
  /// when there are none: the reference or the estimate has no velocities).
  long v_epochs = 0;
  double v_rmse_2d_m_s = kNaN;  ///< sqrt(mean(horizontal norm²)) (m/s).
  double v_max_2d_m_s = kNaN;   ///< Largest horizontal norm (m/s).
  double v_rmse_3d_m_s = kNaN;  ///< sqrt(mean(full norm²)) (m/s).
  Eigen::Vector3d v_mean_enu_m_s = Eigen::Vector3d::Constant(kNaN);  ///< Mean (bias), ENU.
};

Metrics compute_metrics(const ErrorSeries& s);

/// p-th percentile (p in [0, 100]) by linear interpolation between order statistics
/// (Hyndman & Fan type 7, the default of numpy and R): with the values sorted x_0..x_{n-1},
/// h = (n-1) p/100, result = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)).
/// NaN for an empty input.
double percentile(std::vector<double> values, double p);

}  // namespace plnav
