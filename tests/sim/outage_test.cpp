// Rover GNSS outages (scenario key `outages`): the loader's checks, each bad value an InputError
// naming the file and line, and the written rover.obs holding every epoch but those in the
// outage while the base, the truth and the IMU run on.
#include <algorithm>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/error.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"
#include "scenario_files.hpp"

namespace plnav::sim {
namespace {

const std::string kExample = test::source_path("examples/parking_lot/");
const test::ScenarioFiles kOutageFiles{"outage_"};

/// The shipped example (settling 30 s, drive 80 s) with `outages_yaml` appended.
std::string example_with(const std::string& outages_yaml) {
  return test::parking_lot_scenario_text() + outages_yaml;
}

using test::line_of;

TEST(Outages, LoadSortedWithTheirLines) {
  const std::string t = example_with(
      "outages:\n  - {start_s: 50, duration_s: 5}\n  - {start_s: 10, duration_s: 10.5}\n");
  const Scenario s = load_scenario(kOutageFiles.write("ok", t));
  ASSERT_EQ(s.outages.size(), 2u);
  EXPECT_DOUBLE_EQ(s.outages[0].start_s, 10.0);
  EXPECT_DOUBLE_EQ(s.outages[0].duration_s, 10.5);
  EXPECT_EQ(s.outages[0].line, line_of(t, "start_s: 10"));
  EXPECT_DOUBLE_EQ(s.outages[1].start_s, 50.0);
  // Times are after the settling (30 s): [start + 40 s, start + 50.5 s) is out, its ends in.
  EXPECT_FALSE(s.in_outage(s.start + 39.0));
  EXPECT_TRUE(s.in_outage(s.start + 40.0));
  EXPECT_TRUE(s.in_outage(s.start + 50.0));
  EXPECT_FALSE(s.in_outage(s.start + 51.0));
  EXPECT_TRUE(s.in_outage(s.start + 84.0));
  EXPECT_FALSE(s.in_outage(s.start + 85.0));  // half-open: the end is tracked again
  // An outage may end exactly at the end of the drive (its last epoch stays).
  EXPECT_NO_THROW(load_scenario(kOutageFiles.write("to_end", example_with("outages: [{start_s: 70, "
                                                                          "duration_s: 10}]\n"))));
}

TEST(Outages, BadEntriesNameTheLine) {
  struct Case {
    const char* name;
    std::string yaml;
    std::string line_needle;  // the offending entry
    std::string message;
  };
  const std::vector<Case> cases = {
      {"unknown_key", "outages:\n  - {start_s: 40, length_s: 10}\n", "length_s", "unknown key"},
      {"missing", "outages:\n  - {start_s: 40}\n", "start_s: 40", "duration_s"},
      {"zero", "outages:\n  - {start_s: 40, duration_s: 0}\n", "duration_s: 0", "> 0"},
      {"negative_duration", "outages:\n  - {start_s: 40, duration_s: -3}\n", "duration_s: -3",
       "> 0"},
      {"negative_start", "outages:\n  - {start_s: -1, duration_s: 5}\n", "start_s: -1", "outside"},
      {"past_the_end", "outages:\n  - {start_s: 75, duration_s: 10}\n", "start_s: 75", "outside"},
      {"not_a_number", "outages:\n  - {start_s: 4x, duration_s: 10}\n", "start_s: 4x", "start_s"},
      {"overlap",
       "outages:\n  - {start_s: 40, duration_s: 10}\n  - {start_s: 49.5, duration_s: 2}\n",
       "start_s: 49.5", "overlap"},
      {"not_a_list", "outages: {start_s: 40, duration_s: 10}\n", "outages:", "list"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string t = example_with(c.yaml);
    const InputError e = kOutageFiles.load_error(c.name, t);
    EXPECT_EQ(e.line(), line_of(t, c.line_needle)) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
}

TEST(Outages, FirstEpochWithoutSettlingIsRefused) {
  const std::string t = std::regex_replace(example_with("outages: [{start_s: 0, duration_s: 5}]\n"),
                                           std::regex("settling_s: 30"), "settling_s: 0");
  EXPECT_THROW(load_scenario(kOutageFiles.write("first_epoch", t)), InputError);
}

TEST(Outages, RoverObsHasEveryEpochButTheOutage) {
  Scenario sc = load_scenario(kExample + "scenario.yaml");
  // Short recording (fast test): 5 s settling, 20 s drive, out from 8 s to 12 s of the drive.
  sc.settling_s = 5.0;
  sc.duration_s = 20.0;
  sc.trajectory.segments = {ManoeuvreSegment::speed_change(3.0, 6.0),
                            ManoeuvreSegment::cruise(14.0)};
  sc.outages = {OutageSpec{8.0, 4.0, 0}};
  const Simulation sim = simulate(sc);
  const auto dir = test::temp_dir("outage_files");
  write_simulation(sc, sim, dir.string());
  const RinexObs rover = read_rinex_obs((dir / "rover.obs").string());
  const RinexObs base = read_rinex_obs((dir / "base.obs").string());
  const std::vector<TruthPoint> truth = read_truth_csv((dir / "truth.csv").string());

  // Recording epochs k = 0..25 (1 Hz); the outage [5 + 8, 5 + 12) s drops k = 13..16.
  std::vector<long> rover_k;
  for (const ObsEpoch& e : rover.epochs)
    rover_k.push_back(std::lround(e.time - sc.start));
  std::vector<long> expected;
  for (long k = 0; k <= 25; ++k)
    if (k < 13 || k > 16) expected.push_back(k);
  EXPECT_EQ(rover_k, expected);
  EXPECT_EQ(rover.epochs.size(), sim.rover.clock_bias_m.size());
  // The base, the truth and the IMU are unaffected.
  EXPECT_EQ(base.epochs.size(), 26u);
  ASSERT_EQ(truth.size(), 26u);
  EXPECT_NEAR(truth[14].time - sc.start, 14.0, 1e-6);
  EXPECT_NEAR(sim.imu.samples.back().t_s - sim.imu.samples.front().t_s, 25.0, 0.01);

  // Re-acquisition after the outage is a new track: the pseudolite carrier ambiguity (phase
  // minus code in cycles jumps by the difference of two ambiguities drawn in [1e5, 1.1e6),
  // against < 1 cycle of noise and multipath change between neighbouring epochs).
  auto phase_minus_code = [&](const ObsEpoch& e) {
    for (const auto& s : e.sats)
      if (s.sat.to_string() == "E51")
        return s.values[1].value - s.values[0].value / l1_wavelength_m();
    return 0.0;
  };
  const auto after = std::find_if(rover.epochs.begin(), rover.epochs.end(),
                                  [&](const ObsEpoch& e) { return e.time - sc.start > 12.5; });
  ASSERT_NE(after, rover.epochs.end());
  EXPECT_LT(std::abs(phase_minus_code(*(after - 1)) - phase_minus_code(*(after - 2))), 50.0);
  EXPECT_GT(std::abs(phase_minus_code(*after) - phase_minus_code(*(after - 1))), 50.0);
}

}  // namespace
}  // namespace plnav::sim
