#include "plnav/sim/sky_mask.hpp"

namespace plnav::sim {

double SkyMask::elevation_mask_rad(double t_drive_s, double azimuth_rad) const {
  for (const SkyMaskWindow& w : windows_) {
    if (!w.window.contains(t_drive_s)) continue;
    return sector_mask_rad(w.sectors, global_mask_rad_, azimuth_rad);
  }
  return global_mask_rad_;
}

}  // namespace plnav::sim
