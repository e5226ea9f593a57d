#include "scenario_detail.hpp"

#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/rinex/rinex_nav.hpp"

namespace plnav::sim::detail {

using yaml::nonneg;
using yaml::positive;
using yaml::Range;
using yaml::Reader;

ClockParams parse_clock(const Reader& r, const YAML::Node& n, const std::string& where) {
  r.check_keys(n, {"bias_m", "drift_m_s", "bias_rw_m_sqrt_s", "drift_rw_m_s_sqrt_s"}, where);
  ClockParams c;
  const Reader cr = r.at(where);
  // A random walk above kMaxNoiseDensity makes the simulated clock overflow to inf.
  c.bias_m = cr.number(n, "bias_m", 0.0, {-limits::kMaxClockBias_m, limits::kMaxClockBias_m}, "m");
  c.drift_m_s = cr.number(n, "drift_m_s", 0.0,
                          {-limits::kMaxClockDrift_m_s, limits::kMaxClockDrift_m_s}, "m/s");
  const Range density = yaml::zero_or(limits::kMinNoiseDensity, limits::kMaxNoiseDensity);
  c.bias_rw_m_sqrt_s = cr.number(n, "bias_rw_m_sqrt_s", 0.0, density, "m/sqrt(s)");
  c.drift_rw_m_s_sqrt_s = cr.number(n, "drift_rw_m_s_sqrt_s", 0.0, density, "m/s/sqrt(s)");
  return c;
}

ImuErrorModel parse_imu(const Reader& r, const YAML::Node& n, double rate_hz, uint64_t seed) {
  ImuErrorModel m = ImuErrorModel::automotive();
  if (n) {
    if (!n.IsMap()) r.fail(n, "imu must be a map (IMU error model keys, docs/imu.md)");
    for (const char* k : {"rate_hz", "seed"})
      if (n[k])
        r.fail(n[k], std::string("imu.") + k +
                         " is set by the scenario (imu_rate_hz, seed), not in the imu section");
    m = imu_error_model_from_yaml(n, r.file());
  }
  m.rate_hz = rate_hz;
  m.seed = imu_seed(seed);
  return m;
}

namespace {

/// |turn| / plateau rate (s): a turn at a given rate lasts between this and twice this (the
/// ramp adds at most as much again); bounds the drive before the generator integrates it.
double turn_length_s(double turn_deg, double rate_deg_s) {
  return std::abs(turn_deg) / rate_deg_s;
}

/// One list entry: a single-key map {kind: {parameters}}. speed_m_s is the speed entering the
/// segment (updated by speed_change); the returned length bounds the segment's duration (s).
ManoeuvreSegment parse_segment(const Reader& r, const YAML::Node& n, double& speed_m_s,
                               double& length_s) {
  if (!n.IsMap() || n.size() != 1)
    r.fail(n, "a trajectory segment is a one-key map such as {cruise: {duration_s: 10}}");
  const std::string kind = n.begin()->first.as<std::string>();
  const YAML::Node p = n.begin()->second;
  const std::string where = "trajectory segment '" + kind + "'";
  const Reader sr = r.at("trajectory." + kind);
  if (!p.IsMap()) r.fail(n, where + " needs a map of parameters, e.g. {duration_s: 10}");
  const double ramp = sr.number_or(p, "ramp_s", -1.0);
  // A segment longer than the longest drive would make the generator integrate for ever.
  const Range duration = positive(limits::kMaxDuration_s);
  if (kind == "hold" || kind == "cruise") {
    sr.check_keys(p, {"duration_s"}, where);
    const double d = sr.number(sr.require(p, "duration_s", where), "duration_s", duration, "s");
    length_s = d;
    return kind == "hold" ? ManoeuvreSegment::hold(d) : ManoeuvreSegment::cruise(d);
  }
  if (kind == "speed_change") {
    sr.check_keys(p, {"speed_m_s", "duration_s", "ramp_s"}, where);
    speed_m_s = sr.number(sr.require(p, "speed_m_s", where), "speed_m_s",
                          nonneg(limits::kMaxSpeed_m_s), "m/s");
    length_s = sr.number(sr.require(p, "duration_s", where), "duration_s", duration, "s");
    return ManoeuvreSegment::speed_change(speed_m_s, length_s, ramp);
  }
  if (kind == "turn") {
    sr.check_keys(p, {"turn_deg", "duration_s", "yaw_rate_deg_s", "radius_m", "ramp_s"}, where);
    const double turn = sr.number(sr.require(p, "turn_deg", where), "turn_deg",
                                  {-limits::kMaxTurn_deg, limits::kMaxTurn_deg}, "deg");
    const int given =
        (p["duration_s"] ? 1 : 0) + (p["yaw_rate_deg_s"] ? 1 : 0) + (p["radius_m"] ? 1 : 0);
    if (given != 1) r.fail(p, where + " needs exactly one of duration_s, yaw_rate_deg_s, radius_m");
    if (p["duration_s"]) {
      length_s = sr.number(p["duration_s"], "duration_s", duration, "s");
      return ManoeuvreSegment::turn_in(turn, length_s, ramp);
    }
    if (p["yaw_rate_deg_s"]) {
      const double rate = sr.number(p["yaw_rate_deg_s"], "yaw_rate_deg_s",
                                    positive(limits::kMaxGyro_rad_s * kRadToDeg), "deg/s");
      length_s = turn_length_s(turn, rate);
      return ManoeuvreSegment::turn_at_rate(turn, rate, ramp);
    }
    const double radius =
        sr.number(p["radius_m"], "radius_m", positive(limits::kMaxTurnRadius_m), "m");
    // The plateau yaw rate is speed / radius; at speed 0 the generator refuses the turn.
    length_s = speed_m_s > 0.0 ? turn_length_s(turn, speed_m_s / radius * kRadToDeg) : 0.0;
    return ManoeuvreSegment::turn_with_radius(turn, radius, ramp);
  }
  r.fail(n,
         "unknown trajectory segment '" + kind + "' (allowed: hold, cruise, speed_change, turn)");
}

}  // namespace

TrajectorySpec parse_trajectory(const Reader& r, const YAML::Node& n) {
  r.check_keys(n, {"heading_deg", "segments"}, "trajectory");
  TrajectorySpec t;
  t.heading_deg = r.number_or(n, "heading_deg", 0.0);
  const YAML::Node segs = r.require(n, "segments", "trajectory");
  if (!segs.IsSequence()) r.fail(segs, "trajectory.segments must be a list");
  double speed_m_s = 0.0, total_s = 0.0;  // the drive starts at rest (check_timing)
  for (const auto& s : segs) {
    double length_s = 0.0;
    t.segments.push_back(parse_segment(r, s, speed_m_s, length_s));
    t.segment_lines.push_back(yaml::line_of(s));
    total_s += length_s;
    if (total_s > limits::kMaxDuration_s)
      r.fail(s, fmt::format("the trajectory segments up to this one last {:.4g} s, longer than "
                            "the longest drive ({:g} s, docs/limits.md)",
                            total_s, limits::kMaxDuration_s));
  }
  return t;
}

void check_timing(const Reader& r, const YAML::Node& root, const Scenario& s) {
  const YAML::Node traj = root["trajectory"];
  try {
    const Trajectory t(TrajectoryStart{s.origin, s.trajectory.heading_deg, 0.0, 0.0},
                       s.trajectory.segments);
    if (t.duration_s() > s.duration_s + 1e-9)
      r.fail(traj,
             fmt::format("trajectory segments last {:.3f} s, longer than duration_s = {:.3f} s",
                         t.duration_s(), s.duration_s));
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    // The generator names the segment index; point at that segment's line.
    long line = yaml::line_of(traj);
    unsigned k = 0;
    if (std::sscanf(e.what(), "trajectory segment %u", &k) == 1 &&
        k < s.trajectory.segment_lines.size())
      line = s.trajectory.segment_lines[k];
    throw InputError(r.file(), line, e.what());
  }
}

void check_against_nav(const Reader& r, const YAML::Node& root, const Scenario& s) {
  const YAML::Node nav_node = root["nav_file"];
  std::error_code ec;  // the throwing overload names no key (e.g. "File name too long")
  if (!std::filesystem::is_regular_file(s.nav_file, ec))
    r.fail(nav_node,
           "nav_file '" + s.nav_file + "' does not exist" + (ec ? " (" + ec.message() + ")" : ""));
  const NavData nav = read_rinex_nav(s.nav_file);  // InputError names the nav file and line
  const EphemerisStore store(nav);
  const std::vector<SatId> sats = store.satellites();
  const std::set<SatId> in_nav(sats.begin(), sats.end());

  std::set<std::string> ids;
  std::set<SatId> pl_sats;
  for (const auto& pl : s.pseudolites) {
    if (in_nav.count(pl.sat))
      throw InputError(r.file(), pl.line,
                       "pseudolite " + pl.id + " uses satellite id " + pl.sat.to_string() +
                           ", which is a real satellite in " + s.nav_file);
    if (!ids.insert(pl.id).second)
      throw InputError(r.file(), pl.line, "pseudolite id " + pl.id + " appears twice");
    if (!pl_sats.insert(pl.sat).second)
      throw InputError(r.file(), pl.line,
                       "pseudolite sat " + pl.sat.to_string() + " appears twice");
  }

  // Every epoch needs >= 4 GPS satellites with a valid broadcast record, else the time span is
  // (partly) outside what the nav file describes.
  const int n_epochs = static_cast<int>(std::floor(s.total_s() * s.gnss_rate_hz + 1e-9)) + 1;
  for (int k = 0; k < n_epochs; ++k) {
    const GpsTime t = s.start + k / s.gnss_rate_hz;
    int valid = 0;
    for (const auto& sat : sats)
      if (sat.sys == GnssSystem::kGps && store.select(sat, t)) ++valid;
    if (valid < 4) {
      GpsTime first = nav.ephemerides.empty() ? t : nav.ephemerides.front().toe, last = first;
      for (const auto& e : nav.ephemerides) {
        if (e.toe < first) first = e.toe;
        if (e.toe > last) last = e.toe;
      }
      r.fail(root["start_time"],
             fmt::format("the recording {} .. {} (GPS) is outside the validity of nav file {} "
                         "at {} ({} GPS satellites with a valid ephemeris; toe span {} .. {})",
                         s.start.to_string(0), s.end().to_string(0), s.nav_file, t.to_string(0),
                         valid, first.to_string(0), last.to_string(0)));
    }
  }
}

}  // namespace plnav::sim::detail
