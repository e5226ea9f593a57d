#pragma once
/// @file position_key.hpp
/// The one reader of a position written in a YAML map as exactly one of three forms, each under
/// its own key (the scenario, PLAN.yaml, pl.yaml, experiment and fuse run files all read
/// their positions through it, each with its own key names):
///   - geodetic: `[lat deg, lon deg, ellipsoidal height m]` on WGS84 (e.g. `llh_deg_m`);
///   - ECEF:     `[x, y, z]` m, WGS84 earth-centred earth-fixed (e.g. `ecef_m`, `base_xyz_m`);
///   - ENU:      `[east, north, up]` m in the local tangent plane of a caller's origin
///               (e.g. `position_enu_m`).
///
/// Guarantees (docs/limits.md lists the limits with their reasons):
///  - two forms given is an InputError at the later key's line naming both keys and lines;
///    none given is an InputError at the map unless the position is optional;
///  - geodetic input: |lat| <= PositionRules::max_abs_latitude_deg, |lon| <=
///    limits::kMaxAbsLongitude_deg; ECEF input: |r| within [limits::kMinEcefRadius_m,
///    limits::kMaxEcefRadius_m]; every form: ellipsoidal height of the point within
///    [min_height_m, max_height_m] and, when an origin is given, its ENU offset from the origin
///    within max_horizontal_m (east/north) and max_vertical_m (up/down);
///  - every message is "FILE:LINE: prefix.key: reason" with LINE the line of the key;
///  - conversions go through plnav/core/geodesy.hpp (GeographicLib): the point is returned in
///    ECEF and geodetic form whatever form it was given in.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"

namespace plnav::yaml {

/// The key names of one position's forms in a map; an empty name means the form is not
/// accepted (e.g. fuse's `init.llh_deg_m` is geodetic only).
struct PositionKeys {
  std::string llh;   ///< [lat deg, lon deg, h m], geodetic WGS84.
  std::string ecef;  ///< [x, y, z] m, WGS84 ECEF.
  std::string enu;   ///< [e, n, u] m about PositionRules::origin_ecef_m.
  /// {stem + "llh_deg_m", stem + "ecef_m", stem + "enu_m" (when with_enu)}: stem "position_"
  /// for the scenario and PLAN.yaml sites, "" for pl.yaml entries and an experiment's base.
  static PositionKeys stem(const std::string& stem, bool with_enu);
  /// The non-empty names, in the order llh, ecef, enu (for check_keys lists and messages).
  std::vector<std::string> names() const;
};

/// How one position is checked. The defaults are the physical limits of limits.hpp.
struct PositionRules {
  /// None of the forms given is an error; when false, read_position returns form kNone.
  bool required = true;
  /// Names the point in "needs exactly one of" messages ("pseudolite PL01", "base"); empty:
  /// the Reader's prefix, or "the position".
  std::string what;
  /// ECEF (m) origin of the ENU form and of the extent check; required when PositionKeys::enu
  /// is set (std::invalid_argument otherwise, a programming error). No origin: no extent check.
  std::optional<Eigen::Vector3d> origin_ecef_m;
  /// Largest |geodetic latitude| (deg) of the point, whatever its form.
  double max_abs_latitude_deg = limits::kMaxAbsLatitude_deg;
  /// Ellipsoidal height range (m) of the point, whatever its form.
  double min_height_m = limits::kMinHeight_m;
  double max_height_m = limits::kMaxHeight_m;
  /// With an origin: largest horizontal (east/north) and vertical offset (m) of the point
  /// from it in the origin's ENU frame, whatever its form.
  double max_horizontal_m = limits::kMaxAreaHorizontal_m;
  double max_vertical_m = limits::kMaxAreaVertical_m;
};

/// The form a position was given in.
enum class PositionForm { kNone, kLlh, kEcef, kEnu };

/// A position read by read_position: the point in ECEF and geodetic form, and where it was
/// written (for later messages about it, e.g. "the base is 866 km from the header").
struct Position {
  PositionForm form = PositionForm::kNone;           ///< kNone: optional and not given.
  Eigen::Vector3d ecef_m = Eigen::Vector3d::Zero();  ///< The point, WGS84 ECEF (m).
  Llh llh;                                           ///< The same point, geodetic WGS84.
  std::string key;  ///< The key it was given under (relative to the Reader's prefix).
  long line = 0;    ///< 1-based line of that key; 0 when not given.
  bool given() const { return form != PositionForm::kNone; }
  /// [lat deg, lon deg, h m] of the point (the layout of the llh keys).
  Eigen::Vector3d llh_deg_m() const { return {llh.lat_deg, llh.lon_deg, llh.h_m}; }
};

/// Reads the position in map (a YAML map) given under exactly one of keys' names, checks it
/// against rules and converts it. Unknown keys of map are the caller's check_keys business
/// (PositionKeys::names() lists the position's keys). Throws InputError naming r.file(), the
/// key's line and r.path_of(key).
Position read_position(const Reader& r, const YAML::Node& map, const PositionKeys& keys,
                       const PositionRules& rules = {});

}  // namespace plnav::yaml
