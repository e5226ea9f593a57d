#include "plnav/gnss/sky_sectors.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"

namespace plnav {
namespace {

double sector_angle_deg(const yaml::Reader& r, const YAML::Node& n, const std::string& key,
                        double lo, double hi, const std::string& where) {
  const YAML::Node v = r.require(n, key, where);
  const double x = r.number(v, where + "." + key);
  if (!(x >= lo && x <= hi))
    r.fail(v, fmt::format("{}.{} must be in [{}, {}]", where, key, lo, hi));
  return x;
}

}  // namespace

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

double sector_mask_rad(const std::vector<SkySector>& sectors, double global_mask_rad,
                       double azimuth_rad) {
  double mask = global_mask_rad;
  for (const SkySector& s : sectors)
    if (s.covers(azimuth_rad)) mask = std::max(mask, s.elevation_rad);
  return mask;
}

std::vector<SkySector> parse_sky_sectors(const yaml::Reader& r, const YAML::Node& n,
                                         const std::string& where) {
  if (!n.IsSequence() || n.size() == 0)
    r.fail(n, where + " must be a non-empty list of {az_from_deg, az_to_deg, elevation_deg}");
  const std::string entry = where + "[]";
  std::vector<SkySector> out;
  for (const auto& s : n) {
    r.check_keys(s, {"az_from_deg", "az_to_deg", "elevation_deg"}, entry);
    const double from = sector_angle_deg(r, s, "az_from_deg", 0.0, 360.0, entry);
    const double to = sector_angle_deg(r, s, "az_to_deg", 0.0, 360.0, entry);
    const double el = sector_angle_deg(r, s, "elevation_deg", -90.0, 90.0, entry);
    if (from == to)
      r.fail(s, entry +
                    " az_from_deg equals az_to_deg (an empty sector; the whole horizon is "
                    "0 .. 360)");
    out.push_back(SkySector{from * kDegToRad, to * kDegToRad, el * kDegToRad});
  }
  return out;
}

}  // namespace plnav
