#include "plnav/core/position_key.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/text.hpp"

namespace plnav::yaml {

namespace {

/// "a, b or c" of the key paths.
std::string alternatives_of(const Reader& r, const std::vector<std::string>& keys) {
  std::string s;
  for (size_t i = 0; i < keys.size(); ++i)
    s += (i == 0 ? "" : i + 1 == keys.size() ? " or " : ", ") + r.path_of(keys[i]);
  return s;
}

/// The point's checks that hold whatever the form (geodetic latitude, height, extent).
void check_point(const Reader& r, const std::string& key, long line, const Position& p,
                 const PositionRules& rules) {
  const auto fail = [&](const std::string& why) {
    throw InputError(r.file(), line, r.path_of(key) + ": " + why);
  };
  if (std::abs(p.llh.lat_deg) > rules.max_abs_latitude_deg)
    fail(fmt::format("latitude {} deg is outside [-{:g}, {:g}] deg (docs/limits.md)",
                     format_number(p.llh.lat_deg), rules.max_abs_latitude_deg,
                     rules.max_abs_latitude_deg));
  if (!(p.llh.h_m >= rules.min_height_m && p.llh.h_m <= rules.max_height_m))
    fail(
        fmt::format("height {} m above the ellipsoid is outside [{:g}, {:g}] m: not near the "
                    "ground (units are deg and m; docs/limits.md)",
                    format_number(p.llh.h_m), rules.min_height_m, rules.max_height_m));
  if (!rules.origin_ecef_m) return;
  const Eigen::Vector3d enu = EnuFrame(*rules.origin_ecef_m).enu_from_ecef(p.ecef_m);
  const double h = std::hypot(enu.x(), enu.y());
  if (h > rules.max_horizontal_m || std::abs(enu.z()) > rules.max_vertical_m)
    fail(
        fmt::format("the point is {} km east/north and {} km up of the origin: outside the "
                    "local ENU datum of the area (limits {:g} km, {:g} km; swapped lat/lon or "
                    "wrong units?)",
                    format_number(h / 1e3), format_number(enu.z() / 1e3),
                    rules.max_horizontal_m / 1e3, rules.max_vertical_m / 1e3));
}

}  // namespace

PositionKeys PositionKeys::stem(const std::string& stem, bool with_enu) {
  return {stem + "llh_deg_m", stem + "ecef_m", with_enu ? stem + "enu_m" : std::string()};
}

std::vector<std::string> PositionKeys::names() const {
  std::vector<std::string> out;
  for (const std::string* k : {&llh, &ecef, &enu})
    if (!k->empty()) out.push_back(*k);
  return out;
}

Position read_position(const Reader& r, const YAML::Node& map, const PositionKeys& keys,
                       const PositionRules& rules) {
  if (!keys.enu.empty() && !rules.origin_ecef_m)
    throw std::invalid_argument("read_position: the ENU form " + keys.enu + " needs an origin");
  const std::string what = !rules.what.empty()   ? rules.what
                           : !r.prefix().empty() ? r.prefix()
                                                 : "the position";
  const std::vector<std::string> names = keys.names();
  if (!map.IsMap()) r.fail(map, what + " must be a map with one of " + alternatives_of(r, names));
  // The forms given, in the order they stand in the file.
  std::vector<std::string> given;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;  // check_keys' business
    for (const std::string& k : names)
      if (kv.first.Scalar() == k) given.push_back(k);
  }
  Position p;
  if (given.empty()) {
    if (!rules.required) return p;
    r.fail(map, what + " needs exactly one of " + alternatives_of(r, names));
  }
  if (given.size() > 1) {
    const long l0 = r.key_line(map, given[0]), l1 = r.key_line(map, given[1]);
    throw InputError(
        r.file(), l1,
        fmt::format("{}: give exactly one of {}, not both {} (line {}) and {} (line {})", what,
                    alternatives_of(r, names), r.path_of(given[0]), l0, r.path_of(given[1]), l1));
  }
  p.key = given[0];
  p.line = r.key_line(map, p.key);
  const auto fail = [&](const std::string& why) {
    throw InputError(r.file(), p.line, r.path_of(p.key) + ": " + why);
  };
  const Eigen::Vector3d v = r.vec3(map[p.key], p.key);
  if (p.key == keys.llh) {
    p.form = PositionForm::kLlh;
    if (std::abs(v.x()) > rules.max_abs_latitude_deg)
      fail(fmt::format("latitude {} deg is outside [-{:g}, {:g}] deg (docs/limits.md)",
                       format_number(v.x()), rules.max_abs_latitude_deg,
                       rules.max_abs_latitude_deg));
    if (std::abs(v.y()) > limits::kMaxAbsLongitude_deg)
      fail(fmt::format("longitude {} deg is outside [-{:g}, {:g}] deg (docs/limits.md)",
                       format_number(v.y()), limits::kMaxAbsLongitude_deg,
                       limits::kMaxAbsLongitude_deg));
    p.llh = Llh{v.x(), v.y(), v.z()};
    p.ecef_m = ecef_from_llh(p.llh);
  } else if (p.key == keys.ecef) {
    p.form = PositionForm::kEcef;
    const double radius_m = v.norm();
    if (!(radius_m >= limits::kMinEcefRadius_m && radius_m <= limits::kMaxEcefRadius_m))
      fail(fmt::format(
          "{} m from the Earth's centre is not near the ground ({} m above the ellipsoid; "
          "expected [{:.0f}, {:.0f}] m; km instead of m? docs/limits.md)",
          format_number(radius_m), format_number(llh_from_ecef(v).h_m), limits::kMinEcefRadius_m,
          limits::kMaxEcefRadius_m));
    p.ecef_m = v;
    p.llh = llh_from_ecef(v);
  } else {
    p.form = PositionForm::kEnu;
    p.ecef_m = EnuFrame(*rules.origin_ecef_m).ecef_from_enu(v);
    p.llh = llh_from_ecef(p.ecef_m);
  }
  check_point(r, p.key, p.line, p, rules);
  return p;
}

}  // namespace plnav::yaml
