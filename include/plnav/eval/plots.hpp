#pragma once
/// @file plots.hpp
/// The evaluation figures (SVG via svg.hpp) and a KML file of the trajectories.
/// - ENU trajectory: east vs north (m) from an origin, truth and every estimate, equal aspect.
/// - Error vs time: 2D or 3D error norm (m) of each series over seconds since a start time.
/// - DOP vs time: PDOP, HDOP, VDOP of a series that carries DOPs.
/// - Clock vs time: drift (m/s) and clock (m) of a tightly coupled run's receiver clock.
/// A window (last S seconds) restricts every figure to the end of the run, like the paper's.

#include <string>
#include <vector>

#include "plnav/core/gps_time.hpp"
#include "plnav/eval/metrics.hpp"
#include "plnav/eval/svg.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {

struct NamedTrajectory {
  std::string name;
  std::vector<TrajectoryPoint> points;
};

struct PlotOptions {
  /// > 0: show only the last window_s seconds (ending at the latest time of any series).
  double window_s = 0.0;
  int width_px = 800, height_px = 600;
};

/// Colour of the i-th estimate series (truth is black).
const std::string& series_color(size_t i);

/// East vs north (m) of the truth (black, dashed) and the estimates, relative to origin_ecef_m.
SvgPlot enu_trajectory_plot(const std::vector<TrajectoryPoint>& truth,
                            const std::vector<NamedTrajectory>& estimates,
                            const Eigen::Vector3d& origin_ecef_m, const PlotOptions& opt = {});

/// 2D (horizontal=true) or 3D error norm (m) vs time (s since t0).
SvgPlot error_time_plot(const std::vector<ErrorSeries>& series, const GpsTime& t0, bool horizontal,
                        const PlotOptions& opt = {});

/// PDOP, HDOP, VDOP vs time (s since t0) of the epochs that carry a DOP.
SvgPlot dop_time_plot(const ErrorSeries& series, const GpsTime& t0, const PlotOptions& opt = {});

/// The receiver clock of a tightly coupled run (the points with has_clock, e.g. a plnav fuse
/// trajectory CSV of `coupling: tight`) vs time (s since t0): two panels for render_svg_stack,
/// the clock drift (m/s) first, then the clock (m). Empty when no point has a clock.
std::vector<SvgPlot> clock_time_plots(const NamedTrajectory& series, const GpsTime& t0,
                                      const PlotOptions& opt = {});

/// A KML document: per series a LineString (lon,lat, clamped to ground: .pos heights are
/// ellipsoidal, KML expects heights above the geoid) and a Placemark Point at its first epoch.
std::string render_kml(const std::string& document_name,
                       const std::vector<NamedTrajectory>& series);

}  // namespace plnav
