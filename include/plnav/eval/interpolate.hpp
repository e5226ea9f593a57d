#pragma once
/// @file interpolate.hpp
/// Reference (truth) position at arbitrary times: linear, or cubic Hermite through positions and
/// velocities when the reference carries velocities.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/gps_time.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {

enum class InterpMethod {
  kAuto,     ///< Hermite when both bracketing points have a velocity, else linear.
  kLinear,   ///< Linear in ECEF position between the bracketing points.
  kHermite,  ///< Cubic Hermite with the points' ECEF velocities (falls back to linear without).
};

struct InterpOptions {
  InterpMethod method = InterpMethod::kAuto;
  /// A query inside a reference gap longer than this (s) is rejected; <= 0: no limit.
  double max_gap_s = 0.0;
  /// Queries this close (s) outside the first/last reference time still count as inside
  /// (absorbs the rounding of written times, e.g. 3 decimals in .pos files).
  double edge_tolerance_s = 1e-3;
};

/// ECEF position (m) of the reference at t, or nullopt when t lies outside the reference span
/// (beyond the tolerance) or inside a gap longer than max_gap_s. reference must be sorted by time
/// (the readers guarantee it). An exact hit on a reference time returns that point.
std::optional<Eigen::Vector3d> interpolate_position(const std::vector<TrajectoryPoint>& reference,
                                                    const GpsTime& t,
                                                    const InterpOptions& opt = {});

/// ECEF velocity (m/s) of the reference at t: linear between the two bracketing points (an
/// exact hit returns that point's velocity), with the same span, tolerance and gap rules as
/// interpolate_position. nullopt also when a point used has no velocity (has_velocity false).
/// Linear in velocity errs by |jerk| dt²/8 at mid-interval (0.25 s at 4 Hz: below 1 mm/s for a
/// jerk of 0.1 m/s³).
std::optional<Eigen::Vector3d> interpolate_velocity(const std::vector<TrajectoryPoint>& reference,
                                                    const GpsTime& t,
                                                    const InterpOptions& opt = {});

}  // namespace plnav
