#pragma once
/// @file scenario_detail.hpp
/// Pieces of the scenario loader: clock, trajectory and IMU sections, and the checks against
/// the broadcast nav file (private to src/sim).

#include <yaml-cpp/yaml.h>

#include "plnav/core/yaml_reader.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav::sim::detail {

/// errors.thermal (or a receiver's thermal section, named `where`) over the values t.
ThermalNoise parse_thermal(const yaml::Reader& r, const YAML::Node& n, ThermalNoise t,
                           const std::string& where);
Cn0Model parse_cn0(const yaml::Reader& r, const YAML::Node& n);
/// errors.rover / errors.base: the class table of receiver_class (ideal: its thermal noise is
/// ideal_thermal), then the section's keys over it.
ReceiverErrors parse_receiver(const yaml::Reader& r, const YAML::Node& n, ReceiverErrors e,
                              const ThermalNoise& ideal_thermal, const std::string& where);
SurveyErrors parse_survey(const yaml::Reader& r, const YAML::Node& n);
/// The errors section (absent: every default) into s.
void parse_errors(const yaml::Reader& r, const YAML::Node& n, Scenario& s);

ClockParams parse_clock(const yaml::Reader& r, const YAML::Node& n, const std::string& where);
TrajectorySpec parse_trajectory(const yaml::Reader& r, const YAML::Node& n);
/// The imu section (imu_error_model_from_yaml keys); absent: the automotive preset. rate_hz and
/// seed come from the scenario's imu_rate_hz and seed, so they are refused here.
ImuErrorModel parse_imu(const yaml::Reader& r, const YAML::Node& n, double rate_hz, uint64_t seed);

/// A list of {start_s, duration_s} drive windows (outages, a pseudolite's rover_blocked) named
/// `where` in messages: durations > 0, inside the drive, sorted, no overlaps. Absent: empty.
std::vector<DriveWindow> parse_drive_windows(const yaml::Reader& r, const YAML::Node& n,
                                             const Scenario& s, const std::string& where);
/// rover_sky_mask: windows as above, each with a non-empty list of azimuth sectors (az in
/// [0, 360] deg, from != to, elevation in [-90, 90] deg). Absent: empty.
std::vector<SkyMaskWindow> parse_sky_mask(const yaml::Reader& r, const YAML::Node& n,
                                          const Scenario& s);

/// Nav file exists and reads; every GNSS epoch has >= 4 GPS satellites with a valid ephemeris;
/// no pseudolite uses a satellite id present in the nav file; PL ids and sats unique.
void check_against_nav(const yaml::Reader& r, const YAML::Node& root, const Scenario& s);
/// The manoeuvres fit into duration_s and make a valid trajectory.
void check_timing(const yaml::Reader& r, const YAML::Node& root, const Scenario& s);

}  // namespace plnav::sim::detail
