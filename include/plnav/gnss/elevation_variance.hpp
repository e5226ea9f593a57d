#pragma once
/// @file elevation_variance.hpp
/// The elevation-dependent error model of a satellite measurement, σ² = a² + b²/sin²(el)
/// (RTKLIB's model shape), one function for the LS code weighting (satellite_sigma_m), the RTK
/// filter's phase variance and the TC phase rows' sigma.

#include <algorithm>
#include <cmath>

namespace plnav {

/// Variance (m²) of an undifferenced satellite measurement at elevation elevation_rad (rad):
/// a_m² + b_m²/sin²(max(elevation_rad, min_elevation_rad)), with a_m the constant term (m),
/// b_m the elevation term (m) and min_elevation_rad (rad, in (0, π/2]) the elevation below which
/// the model is held, so a satellite near or below the horizon gets a large but finite variance.
/// A NaN elevation gives NaN.
inline double elevation_variance_m2(double a_m, double b_m, double min_elevation_rad,
                                    double elevation_rad) {
  const double s = std::sin(std::max(elevation_rad, min_elevation_rad));
  return a_m * a_m + b_m * b_m / (s * s);
}

}  // namespace plnav
