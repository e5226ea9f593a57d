#pragma once
/// @file sky_mask.hpp
/// A receiver's view of the sky: an azimuth-dependent elevation mask (building walls, a garage
/// roof edge) that may change along the drive in time windows, on top of a global elevation
/// mask. The simulator applies it to the rover's satellites (scenario key rover_sky_mask,
/// docs/simulate.md); a planner can evaluate it the same way.
///
/// Conventions: times are seconds after the start of the evaluated drive (after the settling,
/// the origin of the scenario's manoeuvres and outages); azimuth from north through east (rad);
/// elevation above the local horizon (rad).

#include <utility>
#include <vector>

#include "plnav/gnss/sky_sectors.hpp"

namespace plnav::sim {

/// A half-open time window [start_s, start_s + duration_s) after the start of the evaluated
/// drive (s).
struct DriveWindow {
  double start_s = 0.0;     ///< After the start of the evaluated drive (s).
  double duration_s = 0.0;  ///< Length (s), > 0.
  long line = 0;            ///< Line in the scenario file (error messages), 0 when not from a file.

  /// True when t_drive_s lies in the window. Receiver tags are start + k / rate, so a 1 us
  /// margin keeps the window's epochs exact: the start epoch is inside, the end epoch outside.
  bool contains(double t_drive_s) const {
    return t_drive_s >= start_s - 1e-6 && t_drive_s < start_s + duration_s - 1e-6;
  }
};

/// The sector type is shared with the planner's rover sky (plnav/gnss/sky_sectors.hpp).
using plnav::SkySector;

/// The sectors that apply during one drive window.
struct SkyMaskWindow {
  DriveWindow window;
  std::vector<SkySector> sectors;
};

/// Elevation mask as a function of drive time and azimuth.
///  - Outside every window: the global mask.
///  - Inside a window: sector_mask_rad() of the window's sectors over the global mask (the
///    highest of the global mask and the elevations of the sectors that cover the azimuth).
///    Azimuths no sector covers keep the global mask.
/// Windows are expected not to overlap (the scenario loader refuses overlaps); if they do, the
/// first window that contains the time is used.
class SkyMask {
 public:
  SkyMask() = default;
  /// global_mask_rad: the elevation mask everywhere and at all times (rad).
  SkyMask(double global_mask_rad, std::vector<SkyMaskWindow> windows)
      : global_mask_rad_(global_mask_rad), windows_(std::move(windows)) {}

  /// Elevation (rad) below which a satellite at azimuth_rad (north through east) is hidden at
  /// t_drive_s seconds after the start of the evaluated drive.
  double elevation_mask_rad(double t_drive_s, double azimuth_rad) const;
  /// True when a satellite at elevation_rad, azimuth_rad is above the mask (on the mask counts
  /// as visible, as the simulator's global mask does).
  bool visible(double t_drive_s, double elevation_rad, double azimuth_rad) const {
    return elevation_rad >= elevation_mask_rad(t_drive_s, azimuth_rad);
  }
  double global_mask_rad() const { return global_mask_rad_; }
  const std::vector<SkyMaskWindow>& windows() const { return windows_; }

 private:
  double global_mask_rad_ = 0.0;
  std::vector<SkyMaskWindow> windows_;
};

}  // namespace plnav::sim
