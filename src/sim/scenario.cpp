#include "plnav/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "scenario_detail.hpp"

namespace plnav::sim {

namespace {

using yaml::nonneg;
using yaml::positive;
using yaml::Range;
using yaml::Reader;

GpsTime parse_start(const Reader& r, const YAML::Node& n) {
  if (n.IsScalar()) {
    // "YYYY-MM-DD hh:mm:ss[.sss]" in the GPS time scale.
    CalendarTime c;
    int y, mo, d, h, mi;
    double s;
    char tail = 0;
    if (std::sscanf(n.Scalar().c_str(), "%d-%d-%d %d:%d:%lf%c", &y, &mo, &d, &h, &mi, &s, &tail) !=
            6 ||
        mo < 1 || mo > 12 || d < 1 || d > days_in_month(y, mo) || h < 0 || h > 23 || mi < 0 ||
        mi > 59 || s < 0 || s >= 60)
      r.fail(n, "start_time must be 'YYYY-MM-DD hh:mm:ss' (GPS time) or {week, tow_s}");
    c.year = y, c.month = mo, c.day = d, c.hour = h, c.minute = mi, c.second = s;
    return GpsTime::from_calendar(c);
  }
  r.check_keys(n, {"week", "tow_s"}, "start_time");
  const long week = r.integer(r.require(n, "week", "start_time"), "start_time.week");
  const double tow = r.number(r.require(n, "tow_s", "start_time"), "start_time.tow_s");
  if (week < 0 || tow < 0 || tow >= kSecondsPerWeek) r.fail(n, "start_time out of range");
  return GpsTime::from_week_tow(static_cast<int>(week), tow);
}

/// The keys of a base or pseudolite position: position_llh_deg_m, position_ecef_m, or
/// position_enu_m about the origin (exactly one).
const yaml::PositionKeys& position_keys() {
  static const yaml::PositionKeys keys = yaml::PositionKeys::stem("position_", true);
  return keys;
}

/// A base or pseudolite position near the ground and within a pseudolite's range of the origin
/// (a baseline or a transmitter farther off is a unit slip or swapped lat/lon).
Eigen::Vector3d parse_position(const Reader& r, const YAML::Node& n, const Llh& origin,
                               const std::string& where) {
  yaml::PositionRules rules;
  rules.what = where;
  rules.origin_ecef_m = ecef_from_llh(origin);
  rules.max_horizontal_m = limits::kMaxPseudoliteRange_m;
  return yaml::read_position(r, n, position_keys(), rules).ecef_m;
}

PseudoliteSpec parse_pl(const Reader& r, const YAML::Node& n, const Scenario& s) {
  const Llh& origin = s.origin;
  if (n.IsMap() && n["sigma_m"])
    throw InputError(r.file(), r.key_line(n, "sigma_m"),
                     "pseudolites[].sigma_m was removed: the PL pseudorange weight is an "
                     "estimator setting (ls.pl_sigma_m of the experiment, or the estimator's "
                     "receiver class), not part of the simulated world");
  std::vector<std::string> allowed = {"id",
                                      "sat",
                                      "troposphere",
                                      "clock",
                                      "rover_blocked",
                                      "survey_error_enu_m",
                                      "phase_centre_offset_enu_m"};
  for (const std::string& k : position_keys().names())
    allowed.push_back(k);
  r.check_keys(n, allowed, "pseudolites[]");
  PseudoliteSpec pl;
  pl.line = yaml::line_of(n);
  pl.id = r.string(r.require(n, "id", "pseudolites[]"), "id");
  const YAML::Node sat = r.require(n, "sat", "pseudolites[]");
  const auto id = SatId::parse(r.string(sat, "sat"));
  if (!id) r.fail(sat, "sat must be a RINEX satellite id such as E51");
  pl.sat = *id;
  const Reader pr = r.at("pseudolites[" + pl.id + "]");
  pl.position_ecef_m = parse_position(pr, n, origin, "pseudolite " + pl.id);
  if (n["troposphere"]) pl.troposphere = r.boolean(n["troposphere"], "troposphere");
  const Range offset = {-limits::kMaxSimSurveyError_m, limits::kMaxSimSurveyError_m};
  if (n["survey_error_enu_m"])
    pl.survey_error_enu_m = pr.vec3(n["survey_error_enu_m"], "survey_error_enu_m", offset, "m");
  if (n["phase_centre_offset_enu_m"])
    pl.phase_centre_offset_enu_m =
        pr.vec3(n["phase_centre_offset_enu_m"], "phase_centre_offset_enu_m", offset, "m");
  if (n["clock"]) pl.clock = detail::parse_clock(r, n["clock"], "pseudolite " + pl.id + ".clock");
  pl.rover_blocked = detail::parse_drive_windows(r, n["rover_blocked"], s,
                                                 "pseudolite " + pl.id + ".rover_blocked");
  return pl;
}

/// outages: [{start_s, duration_s}, ...], times after the start of the evaluated drive.
std::vector<OutageSpec> parse_outages(const Reader& r, const YAML::Node& n, const Scenario& s) {
  std::vector<OutageSpec> out = detail::parse_drive_windows(r, n, s, "outages");
  // The first rover epoch anchors the evaluation window (docs/run.md): it must exist.
  for (const OutageSpec& o : out)
    if (s.settling_s == 0.0 && o.start_s == 0.0)
      throw InputError(r.file(), o.line,
                       "an outage may not remove the first epoch of the recording (settling_s is "
                       "0)");
  return out;
}

Scenario parse_root(const Reader& r, const YAML::Node& root) {
  r.check_keys(
      root,
      {"name", "nav_file", "start_time", "settling_s", "duration_s", "origin_llh_deg_m",
       "gnss_rate_hz", "imu_rate_hz", "elevation_mask_deg", "max_gps", "seed", "lever_arm_frd_m",
       "trajectory", "base", "pseudolites", "errors", "imu", "outages", "rover_sky_mask"},
      "the scenario");
  Scenario s;
  s.path = r.file();
  s.name = root["name"] ? r.string(root["name"], "name") : "scenario";
  const YAML::Node nav = r.require(root, "nav_file", "the scenario");
  const std::filesystem::path nav_rel = r.string(nav, "nav_file");
  s.nav_file =
      (nav_rel.is_absolute() ? nav_rel : std::filesystem::path(r.file()).parent_path() / nav_rel)
          .lexically_normal()
          .string();
  s.start = parse_start(r, r.require(root, "start_time", "the scenario"));
  // Longer drives are refused before anything is sized by them (a 2^31 s drive hung).
  s.settling_s = r.number(root, "settling_s", s.settling_s, nonneg(limits::kMaxDuration_s), "s");
  s.duration_s = r.number(root, "duration_s", s.duration_s, positive(limits::kMaxDuration_s), "s");
  if (s.settling_s + s.duration_s > limits::kMaxDuration_s)
    r.fail(root, fmt::format("settling_s + duration_s = {:g} s is longer than the longest drive "
                             "({:g} s, docs/limits.md)",
                             s.settling_s + s.duration_s, limits::kMaxDuration_s));
  yaml::PositionRules origin_rules;
  origin_rules.what = "the scenario";
  origin_rules.max_abs_latitude_deg = limits::kMaxAbsSimOriginLatitude_deg;
  origin_rules.max_height_m = limits::kMaxSiteOriginHeight_m;
  s.origin = yaml::read_position(r, root, {"origin_llh_deg_m", "", ""}, origin_rules).llh;
  // Rates the simulator's models are built for (limits.hpp, docs/limits.md).
  s.gnss_rate_hz =
      r.number(root, "gnss_rate_hz", s.gnss_rate_hz,
               yaml::between(limits::kMinSimGnssRate_Hz, limits::kMaxSimGnssRate_Hz), "Hz");
  s.imu_rate_hz =
      r.number(root, "imu_rate_hz", s.imu_rate_hz,
               yaml::between(limits::kMinSimImuRate_Hz, limits::kMaxSimImuRate_Hz), "Hz");
  // The simulator's masks start at the horizon (a scenario's rover and base are on the ground).
  s.elevation_mask_deg = r.number(root, "elevation_mask_deg", s.elevation_mask_deg,
                                  yaml::between(0.0, limits::kMaxElevationMask_deg), "deg");
  if (root["max_gps"]) {
    s.max_gps = static_cast<int>(r.integer(root["max_gps"], "max_gps"));
    if (s.max_gps < 4) r.fail(root["max_gps"], "max_gps must be >= 4");
  }
  if (root["seed"]) {
    const long seed = r.integer(root["seed"], "seed");
    if (seed < 0) r.fail(root["seed"], "seed must be >= 0");
    s.seed = static_cast<uint64_t>(seed);
  }
  if (root["lever_arm_frd_m"])
    s.lever_arm_frd_m = r.vec3(root["lever_arm_frd_m"], "lever_arm_frd_m",
                               {-limits::kMaxLeverArm_m, limits::kMaxLeverArm_m}, "m");
  s.trajectory = detail::parse_trajectory(r, r.require(root, "trajectory", "the scenario"));
  const YAML::Node base = r.require(root, "base", "the scenario");
  std::vector<std::string> base_keys = position_keys().names();
  base_keys.push_back("survey_error_enu_m");
  r.check_keys(base, base_keys, "base");
  s.base_ecef_m = parse_position(r.at("base"), base, s.origin, "base");
  if (base["survey_error_enu_m"])
    s.base_survey_error_enu_m =
        r.at("base").vec3(base["survey_error_enu_m"], "survey_error_enu_m",
                          {-limits::kMaxSimSurveyError_m, limits::kMaxSimSurveyError_m}, "m");
  if (const YAML::Node pls = root["pseudolites"]) {
    if (!pls.IsSequence()) r.fail(pls, "pseudolites must be a list");
    for (const auto& p : pls)
      s.pseudolites.push_back(parse_pl(r, p, s));
  }
  detail::parse_errors(r, root["errors"], s);
  s.imu = detail::parse_imu(r, root["imu"], s.imu_rate_hz, s.seed);
  s.outages = parse_outages(r, root["outages"], s);
  s.rover_sky_mask = detail::parse_sky_mask(r, root["rover_sky_mask"], s);
  return s;
}

}  // namespace

bool Scenario::in_outage(const GpsTime& t) const {
  const double tau = drive_time_s(t);
  return std::any_of(outages.begin(), outages.end(),
                     [tau](const OutageSpec& o) { return o.contains(tau); });
}

SkyMask Scenario::rover_sky() const {
  return SkyMask(elevation_mask_deg * kDegToRad, rover_sky_mask);
}

SkyMask Scenario::base_sky() const {
  return SkyMask(elevation_mask_deg * kDegToRad, {});
}

uint64_t imu_seed(uint64_t scenario_seed) {
  return splitmix64(scenario_seed ^ 0x494D55ull);  // "IMU"
}

Scenario load_scenario(const std::string& path) {
  const YAML::Node root = yaml::load_file(path);
  const Reader r(path);
  try {
    Scenario s = parse_root(r, root);
    detail::check_against_nav(r, root, s);
    detail::check_timing(r, root, s);
    return s;
  } catch (const YAML::Exception& e) {
    // A node of an unexpected shape deep inside (e.g. a list where a key name should be).
    throw InputError(path, e.mark.line + 1, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace plnav::sim
