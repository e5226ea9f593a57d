// The rover's sky mask (scenario key rover_sky_mask) and a pseudolite's rover_blocked windows:
// the mask function on hand cases, the loader's checks (each bad value an InputError naming the
// file and line), and a short simulation whose rover RINEX lacks exactly the satellites the mask
// hides, recomputed here from the nav file, while the base keeps them.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"
#include "plnav/sim/sky_mask.hpp"
#include "scenario_files.hpp"

namespace plnav::sim {
namespace {

constexpr double kD = kDegToRad;
const std::string kExample = test::source_path("examples/parking_lot/");
const test::ScenarioFiles kSkyMaskFiles{"skymask_"};

TEST(SkySector, WrapsThroughNorthAndIsHalfOpen) {
  const SkySector s{300 * kD, 60 * kD, 40 * kD};
  EXPECT_TRUE(s.covers(300 * kD));
  EXPECT_TRUE(s.covers(359.9 * kD));
  EXPECT_TRUE(s.covers(0.0));
  EXPECT_TRUE(s.covers(59.9 * kD));
  EXPECT_FALSE(s.covers(60 * kD));  // the end is exclusive
  EXPECT_FALSE(s.covers(299.9 * kD));
  EXPECT_FALSE(s.covers(180 * kD));
  // Azimuths outside [0, 2 pi) are taken modulo 2 pi.
  EXPECT_TRUE(s.covers(-10 * kD));
  EXPECT_TRUE(s.covers(370 * kD));
  EXPECT_FALSE(s.covers(-70 * kD));  // = 290 deg
  const SkySector plain{0.0, 180 * kD, 60 * kD};
  EXPECT_TRUE(plain.covers(0.0));
  EXPECT_FALSE(plain.covers(180 * kD));
  EXPECT_FALSE(plain.covers(270 * kD));
  const SkySector all{0.0, 360 * kD, 20 * kD};  // the whole horizon, 360 deg included
  const SkySector all_reversed{360 * kD, 0.0, 20 * kD};
  for (double az : {0.0, 90.0, 359.999, 360.0}) {
    EXPECT_TRUE(all.covers(az * kD)) << az;
    EXPECT_TRUE(all_reversed.covers(az * kD)) << az;
  }
}

TEST(SkyMask, WindowEdgesSectorsAndGlobalMask) {
  const double g = 10 * kD;
  // Window [20, 80) s: walls to the east (60 deg) and the west (35 deg), a low sector (5 deg)
  // that must not lower the global mask, and an overlapping sector (max wins).
  SkyMaskWindow w{DriveWindow{20.0, 60.0, 0},
                  {SkySector{0.0, 180 * kD, 60 * kD}, SkySector{180 * kD, 360 * kD, 35 * kD},
                   SkySector{200 * kD, 220 * kD, 5 * kD}, SkySector{170 * kD, 190 * kD, 70 * kD}}};
  const SkyMask m(g, {w, SkyMaskWindow{DriveWindow{90.0, 5.0, 0}, {SkySector{0, 360 * kD, 0.5}}}});
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(-5.0, 90 * kD), g);    // settling: before the drive
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(19.999, 90 * kD), g);  // before the window
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(20.0, 90 * kD), 60 * kD);
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(79.999, 90 * kD), 60 * kD);
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(80.0, 90 * kD), g);  // half-open: the end is open sky
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 270 * kD), 35 * kD);
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 210 * kD), 35 * kD);  // 5 deg sector: no effect
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 175 * kD), 70 * kD);  // overlap: the maximum
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 185 * kD), 70 * kD);
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(92.0, 1.0), 0.5);  // second window, whole horizon
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(95.0, 1.0), g);
  EXPECT_TRUE(m.visible(50.0, 60 * kD, 90 * kD));  // on the mask counts as visible
  EXPECT_FALSE(m.visible(50.0, 59.9 * kD, 90 * kD));
  EXPECT_TRUE(m.visible(10.0, 10.0 * kD, 90 * kD));
  EXPECT_FALSE(m.visible(10.0, 9.9 * kD, 90 * kD));
  // No window: the global mask everywhere.
  const SkyMask open(g, {});
  EXPECT_DOUBLE_EQ(open.elevation_mask_rad(50.0, 1.0), g);
}

/// The shipped example (settling 30 s, drive 80 s) with `yaml` appended.
std::string example_with(const std::string& yaml) {
  return test::parking_lot_scenario_text() + yaml;
}

using test::line_of;

TEST(SkyMaskScenario, LoadsSortedInRadians) {
  const std::string t = example_with(
      "rover_sky_mask:\n"
      "  - start_s: 50\n    duration_s: 10\n    sectors:\n"
      "      - {az_from_deg: 300, az_to_deg: 60, elevation_deg: 45}\n"
      "  - start_s: 20\n    duration_s: 30\n    sectors:\n"
      "      - {az_from_deg: 0, az_to_deg: 180, elevation_deg: 60}\n"
      "      - {az_from_deg: 180, az_to_deg: 360, elevation_deg: -5}\n");
  const Scenario s = load_scenario(kSkyMaskFiles.write("ok", t));
  ASSERT_EQ(s.rover_sky_mask.size(), 2u);
  EXPECT_DOUBLE_EQ(s.rover_sky_mask[0].window.start_s, 20.0);  // sorted by start
  EXPECT_EQ(s.rover_sky_mask[0].window.line, line_of(t, "start_s: 20"));
  ASSERT_EQ(s.rover_sky_mask[0].sectors.size(), 2u);
  EXPECT_DOUBLE_EQ(s.rover_sky_mask[0].sectors[1].elevation_rad, -5 * kD);
  EXPECT_DOUBLE_EQ(s.rover_sky_mask[1].sectors[0].az_from_rad, 300 * kD);
  // Adjacent windows (the first ends where the second starts) are allowed.
  const SkyMask m = s.rover_sky();
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(49.0, 90 * kD), 60 * kD);
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 90 * kD), 10 * kD);  // az 90 not in 300..60
  EXPECT_DOUBLE_EQ(m.elevation_mask_rad(50.0, 10 * kD), 45 * kD);
  EXPECT_DOUBLE_EQ(s.base_sky().elevation_mask_rad(30.0, 90 * kD), 10 * kD);
}

TEST(SkyMaskScenario, BadEntriesNameTheLine) {
  struct Case {
    const char* name;
    std::string yaml;
    std::string line_needle;  // the offending node
    std::string message;
  };
  const std::string head = "rover_sky_mask:\n  - start_s: 20\n    duration_s: 10\n    sectors:\n";
  auto sector = [&](const std::string& s) { return head + "      - " + s + "\n"; };
  const std::vector<Case> cases = {
      {"az_high", sector("{az_from_deg: 0, az_to_deg: 361, elevation_deg: 30}"), "az_to_deg: 361",
       "[0, 360]"},
      {"az_negative", sector("{az_from_deg: -1, az_to_deg: 90, elevation_deg: 30}"),
       "az_from_deg: -1", "[0, 360]"},
      {"el_high", sector("{az_from_deg: 0, az_to_deg: 90, elevation_deg: 91}"), "elevation_deg: 91",
       "[-90, 90]"},
      {"el_low", sector("{az_from_deg: 0, az_to_deg: 90, elevation_deg: -90.5}"),
       "elevation_deg: -90.5", "[-90, 90]"},
      {"empty_sector", sector("{az_from_deg: 90, az_to_deg: 90, elevation_deg: 30}"),
       "az_from_deg: 90", "empty sector"},
      {"sector_key", sector("{az_from_deg: 0, az_to_deg: 90, height_deg: 30}"), "height_deg",
       "unknown key"},
      {"sector_missing", sector("{az_from_deg: 0, az_to_deg: 90}"), "az_from_deg: 0",
       "elevation_deg"},
      {"az_not_number", sector("{az_from_deg: east, az_to_deg: 90, elevation_deg: 30}"),
       "az_from_deg: east", "number"},
      {"negative_duration",
       "rover_sky_mask:\n  - start_s: 20\n    duration_s: -5\n    sectors: [{az_from_deg: 0, "
       "az_to_deg: 90, elevation_deg: 30}]\n",
       "start_s: 20", "> 0"},
      {"outside_drive",
       "rover_sky_mask:\n  - start_s: 75\n    duration_s: 10\n    sectors: [{az_from_deg: 0, "
       "az_to_deg: 90, elevation_deg: 30}]\n",
       "start_s: 75", "outside"},
      {"negative_start",
       "rover_sky_mask:\n  - start_s: -1\n    duration_s: 10\n    sectors: [{az_from_deg: 0, "
       "az_to_deg: 90, elevation_deg: 30}]\n",
       "start_s: -1", "outside"},
      {"window_key",
       "rover_sky_mask:\n  - start_s: 20\n    length_s: 10\n    sectors: [{az_from_deg: 0, "
       "az_to_deg: 90, elevation_deg: 30}]\n",
       "length_s", "unknown key"},
      {"no_sectors", "rover_sky_mask:\n  - {start_s: 20, duration_s: 10, sectors: []}\n",
       "start_s: 20", "non-empty"},
      {"missing_sectors", "rover_sky_mask:\n  - {start_s: 20, duration_s: 10}\n", "start_s: 20",
       "sectors"},
      {"overlap",
       "rover_sky_mask:\n"
       "  - {start_s: 20, duration_s: 10, sectors: [{az_from_deg: 0, az_to_deg: 90, "
       "elevation_deg: 30}]}\n"
       "  - {start_s: 29, duration_s: 10, sectors: [{az_from_deg: 0, az_to_deg: 90, "
       "elevation_deg: 30}]}\n",
       "start_s: 29", "overlap"},
      {"not_a_list", "rover_sky_mask: {start_s: 20, duration_s: 10}\n", "rover_sky_mask:", "list"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string t = example_with(c.yaml);
    const InputError e = kSkyMaskFiles.load_error(c.name, t);
    EXPECT_EQ(e.line(), line_of(t, c.line_needle)) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
}

/// The example with PL02's entry given extra lines (indented as its keys).
std::string with_pl02(const std::string& lines) {
  std::string t = example_with("");
  const std::string anchor = "    clock: {bias_m: -2.0";
  return t.insert(t.find(anchor), lines);
}

TEST(PseudoliteBlocked, LoadsAndRefusesBadWindows) {
  const std::string ok = with_pl02("    rover_blocked: [{start_s: 30, duration_s: 5}]\n");
  const Scenario s = load_scenario(kSkyMaskFiles.write("pl_ok", ok));
  ASSERT_EQ(s.pseudolites[1].rover_blocked.size(), 1u);
  EXPECT_DOUBLE_EQ(s.pseudolites[1].rover_blocked[0].duration_s, 5.0);
  EXPECT_TRUE(s.pseudolites[0].rover_blocked.empty());
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"    rover_blocked: [{start_s: 30, until_s: 5}]\n", "unknown key"},
      {"    rover_blocked: [{start_s: 78, duration_s: 5}]\n", "outside"},
      {"    rover_blocked: [{start_s: 30, duration_s: 0}]\n", "> 0"},
      {"    rover_blocked:\n      - {start_s: 30, duration_s: 5}\n      - {start_s: 34, "
       "duration_s: 5}\n",
       "overlap"},
  };
  for (const auto& [lines, message] : bad) {
    SCOPED_TRACE(lines);
    const std::string t = with_pl02(lines);
    const std::string p = kSkyMaskFiles.write("pl_bad", t);
    try {
      load_scenario(p);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p);
      const long first = line_of(t, "rover_blocked");
      EXPECT_GE(e.line(), first) << e.what();  // the entry's line (one of the list lines)
      EXPECT_LE(e.line(), first + 2) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("PL02"), std::string::npos) << e.what();
    }
  }
}

/// Signals of each epoch by time (s after the recording start, rounded), as RINEX ids.
std::map<long, std::set<std::string>> signals_by_time(const RinexObs& obs, const GpsTime& start) {
  std::map<long, std::set<std::string>> out;
  for (const ObsEpoch& e : obs.epochs)
    for (const auto& s : e.sats)
      out[std::lround(e.time - start)].insert(s.sat.to_string());
  return out;
}

TEST(SkyMaskSimulation, RoverLacksExactlyTheHiddenSatellites) {
  Scenario sc = load_scenario(kExample + "scenario.yaml");
  // Short recording (fast test): 5 s settling, 20 s drive; walls east (60 deg) and west
  // (35 deg) during drive times [5, 15) s; PL02 hidden from the rover during [8, 12) s.
  sc.settling_s = 5.0;
  sc.duration_s = 20.0;
  sc.trajectory.segments = {ManoeuvreSegment::speed_change(3.0, 6.0),
                            ManoeuvreSegment::cruise(14.0)};
  sc.rover_sky_mask = {
      SkyMaskWindow{DriveWindow{5.0, 10.0, 0},
                    {SkySector{0.0, 180 * kD, 60 * kD}, SkySector{180 * kD, 360 * kD, 35 * kD}}}};
  sc.pseudolites[1].rover_blocked = {DriveWindow{8.0, 4.0, 0}};
  const Simulation sim = simulate(sc);
  const auto dir = test::temp_dir("skymask_sim");
  write_simulation(sc, sim, dir.string());
  const RinexObs rover = read_rinex_obs((dir / "rover.obs").string());
  const RinexObs base = read_rinex_obs((dir / "base.obs").string());
  const std::vector<TruthPoint> truth = read_truth_csv((dir / "truth.csv").string());
  const auto rover_sig = signals_by_time(rover, sc.start);
  const auto base_sig = signals_by_time(base, sc.start);
  ASSERT_EQ(rover.epochs.size(), 26u);  // the mask removes signals, never epochs
  ASSERT_EQ(truth.size(), 26u);

  // Elevation and azimuth recomputed from the nav file: the broadcast orbit at the epoch minus
  // ~75 ms of flight. The simulator uses the exact transmit time, the Earth rotation during the
  // flight and the receiver clock (5 us): together < 1e-4 deg of direction, so a satellite more
  // than 0.01 deg from a mask edge is decided identically; closer ones are not judged.
  const NavData nav = read_rinex_nav(sc.nav_file);
  const EphemerisStore store(nav);
  const SkyMask sky = sc.rover_sky();
  const double global = sc.elevation_mask_deg * kD, margin = 0.01 * kD;
  int hidden = 0, judged = 0;
  std::set<std::string> hidden_sats;
  for (const TruthPoint& tp : truth) {
    const long k = std::lround(tp.time - sc.start);
    const double t_drive = sc.drive_time_s(tp.time);
    for (const SatId& sat : store.satellites()) {
      if (sat.sys != GnssSystem::kGps) continue;
      const SatStateResult st = store.sat_state(sat, tp.time - 0.075);
      if (!st) continue;
      double el_r, az_r, el_b, az_b;
      elevation_azimuth(tp.p_ant_ecef_m, st.state->position_ecef_m, el_r, az_r);
      elevation_azimuth(sc.base_ecef_m, st.state->position_ecef_m, el_b, az_b);
      const std::string id = sat.to_string();
      const double mask = sky.elevation_mask_rad(t_drive, az_r);
      if (std::abs(el_r - mask) > margin && std::abs(el_r - global) > margin) {
        ++judged;
        EXPECT_EQ(rover_sig.at(k).count(id) == 1, el_r >= mask) << id << " at " << t_drive;
        if (el_r >= global && el_r < mask) ++hidden, hidden_sats.insert(id);
      }
      if (std::abs(el_b - global) > margin) {
        EXPECT_EQ(base_sig.at(k).count(id) == 1, el_b >= global) << id << " base " << t_drive;
      }
    }
    // Pseudolites are not masked by the sky; PL02 (E52) is blocked for the rover only.
    EXPECT_EQ(rover_sig.at(k).count("E51"), 1u) << t_drive;
    EXPECT_EQ(rover_sig.at(k).count("E52") == 0, t_drive >= 8.0 - 1e-6 && t_drive < 12.0 - 1e-6)
        << t_drive;
    EXPECT_EQ(base_sig.at(k).count("E52"), 1u) << t_drive;
  }
  // The mask has something to hide (10 epochs in the window) and nearly every pair is judged.
  EXPECT_GE(hidden, 20);
  EXPECT_GE(hidden_sats.size(), 2u);
  EXPECT_GT(judged, 26 * 6);

  // A satellite hidden by the mask restarts its track when the window ends (drive time 15 s):
  // phase minus code (cycles) jumps by the difference of two ambiguities in [1e5, 1.1e6),
  // against < 50 cycles of multipath and noise change between neighbouring epochs.
  const std::string sat = *hidden_sats.begin();
  auto phase_minus_code = [&](long k) {
    for (const ObsEpoch& e : rover.epochs)
      if (std::lround(e.time - sc.start) == k)
        for (const auto& s : e.sats)
          if (s.sat.to_string() == sat)
            return s.values[1].value - s.values[0].value / l1_wavelength_m();
    ADD_FAILURE() << sat << " not in the rover epoch " << k;
    return 0.0;
  };
  ASSERT_EQ(rover_sig.at(9).count(sat), 1u);   // drive time 4 s: before the window, seen
  ASSERT_EQ(rover_sig.at(10).count(sat), 0u);  // drive time 5 s: hidden
  ASSERT_EQ(rover_sig.at(20).count(sat), 1u);  // drive time 15 s: seen again
  EXPECT_LT(std::abs(phase_minus_code(22) - phase_minus_code(21)), 50.0);
  EXPECT_GT(std::abs(phase_minus_code(20) - phase_minus_code(9)), 50.0);
}

}  // namespace
}  // namespace plnav::sim
