#include "plnav/sim/sky_mask.hpp"

#include <algorithm>
#include <cmath>

#include "plnav/core/constants.hpp"

namespace plnav::sim {

bool SkySector::covers(double azimuth_rad) const {
  constexpr double kTwoPi = 2.0 * kPi;
  // The whole horizon (0 .. 2 pi, or any span of 2 pi) covers everything; the modulo below
  // would map az_to = 2 pi to 0 and lose it.
  if (std::abs(az_to_rad - az_from_rad) >= kTwoPi - 1e-12) return true;
  double a = std::fmod(azimuth_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  const double from = az_from_rad, to = az_to_rad;
  if (from < to) return a >= from && a < to;
  return a >= from || a < to;  // wraps through north
}

double SkyMask::elevation_mask_rad(double t_drive_s, double azimuth_rad) const {
  for (const SkyMaskWindow& w : windows_) {
    if (!w.window.contains(t_drive_s)) continue;
    double mask = global_mask_rad_;
    for (const SkySector& s : w.sectors)
      if (s.covers(azimuth_rad)) mask = std::max(mask, s.elevation_rad);
    return mask;
  }
  return global_mask_rad_;
}

}  // namespace plnav::sim
