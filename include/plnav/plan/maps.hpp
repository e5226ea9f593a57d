#pragma once
/// @file maps.hpp
/// SVG maps of the plan: per-point values over the area (ENU east/north, equal aspect) in the
/// viridis colour map with a colour bar and its unit, and pseudolite/base markers.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace plnav::plan {

/// Viridis (matplotlib's perceptually uniform map) at t in [0, 1] (clamped), RGB in [0, 1]:
/// the degree-6 polynomial fit of the published colour table (error below 0.02 per channel).
std::array<double, 3> viridis(double t);
/// "#rrggbb" of viridis(t).
std::string viridis_hex(double t);

struct MapMarker {
  enum class Kind { kFixed, kChosen, kCandidate, kBase };
  Eigen::Vector2d en_m = Eigen::Vector2d::Zero();  ///< East, north (m).
  std::string label;
  Kind kind = Kind::kCandidate;
};

struct MapSpec {
  std::string title;
  std::string bar_label;  ///< With unit, e.g. "PDOP, mean over epochs (unitless)".
  std::vector<Eigen::Vector2d> points_en_m;
  std::vector<double> values;  ///< Per point; NaN: drawn grey.
  double cell_m = 0.0;         ///< > 0: square cells of this size (a grid), else dots.
  double v_min = 0.0, v_max = 1.0;
  bool log_scale = false;  ///< Colour position log(v / v_min) / log(v_max / v_min).
  std::vector<MapMarker> markers;
};

std::string render_map(const MapSpec& spec);

}  // namespace plnav::plan
