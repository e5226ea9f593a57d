#pragma once
/// @file svg.hpp
/// A small, generic SVG line-plot writer (no plotting library): series of (x, y) points with a
/// style, axes with "nice" ticks (1, 2, 5 x 10^k), labels, a legend, optional equal aspect.
///
/// Output structure (tests and users may rely on it): one `<polyline class="series"
/// data-label="NAME" points="px,py ...">` per series with points (or `<circle class="marker">`
/// elements when markers is set), tick labels as `<text class="tick-x">` / `<text class="tick-y">`,
/// legend entries as `<text class="legend">`. Pixel mapping: px = left + (x - x_min) / (x_max -
/// x_min) * plot_width, py = top + (y_max - y) / (y_max - y_min) * plot_height.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace plnav {

struct SvgSeries {
  std::string label;
  std::vector<Eigen::Vector2d> xy;  ///< Data coordinates (plot units, e.g. m or s).
  std::string color = "#1f77b4";    ///< Any SVG colour.
  double width_px = 1.5;
  bool dashed = false;
  bool markers = false;  ///< Draw circles at the points instead of a line.
};

struct SvgPlot {
  static constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
  std::string title, x_label, y_label;
  bool equal_aspect = false;  ///< Same metres per pixel on both axes (trajectory plots).
  int width_px = 800, height_px = 600;
  /// Fixed data ranges; NaN: from the data with 5 % padding.
  double x_min = kAuto, x_max = kAuto, y_min = kAuto, y_max = kAuto;
  std::vector<SvgSeries> series;
};

/// Margins of the plot area inside the image (px).
struct SvgMargins {
  static constexpr int kLeft = 80, kRight = 20, kTop = 40, kBottom = 55;
};

/// The SVG document.
std::string render_svg(const SvgPlot& plot);

/// One SVG document holding the plots one below the other (each a nested `<svg>` panel at its
/// offset, with its own clip path `plotarea<i>`): figures whose series have different units
/// over the same time axis.
std::string render_svg_stack(const std::vector<SvgPlot>& plots);

/// Tick step for a range: the 1-2-5 step giving about target ticks.
double nice_tick_step(double range, int target = 6);

/// Escapes &, <, >, " for XML text and attributes.
std::string xml_escape(const std::string& s);

}  // namespace plnav
