// Scenario loading: the shipped example loads with the documented values, and every kind of bad
// scenario file gives an InputError naming the file and the offending line.
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/error.hpp"
#include "plnav/sim/scenario.hpp"
#include "scenario_files.hpp"

namespace plnav::sim {
namespace {
// Named so that a unity build (scripts/test.sh) can hold this file beside another test
// file of its folder with helpers of the same names.
namespace scenario_example {

const test::ScenarioFiles kScenarioFiles{"scenario_"};

using test::line_of;

TEST(Scenario, ExampleLoads) {
  const Scenario s = load_scenario(test::source_path("examples/parking_lot/scenario.yaml"));
  EXPECT_EQ(s.name, "parking_lot");
  EXPECT_EQ(s.start.week, 2190);
  EXPECT_DOUBLE_EQ(s.start.tow_s, 6 * 86400.0 + 18 * 3600.0 + 28 * 60.0);
  EXPECT_DOUBLE_EQ(s.total_s(), 110.0);
  EXPECT_EQ(s.pseudolites.size(), 2u);
  EXPECT_EQ(s.pseudolites[1].sat.to_string(), "E52");
  EXPECT_DOUBLE_EQ(s.rover_errors.sat_multipath.tau_s, 5.0);
  EXPECT_DOUBLE_EQ(s.base_errors.sat_multipath.sigma_m, 0.4);
  // u-blox-class receivers whose clock start is drawn from the seed (docs/simulate.md).
  for (const ReceiverErrors* e : {&s.rover_errors, &s.base_errors}) {
    EXPECT_EQ(e->receiver_class, ReceiverClass::kUblox);
    EXPECT_EQ(e->clock_class.behaviour, ClockBehaviour::kMsJumps);
    EXPECT_FALSE(e->clock_bias_given);
    EXPECT_EQ(e->doppler.model, DopplerNoiseModel::kFll);
  }
  EXPECT_DOUBLE_EQ(s.lever_arm_frd_m.z(), -0.1249);
  EXPECT_DOUBLE_EQ(s.imu.rate_hz, 200.0);
  // Base 105 m from the origin (ENU offset given in the file).
  EXPECT_NEAR((s.base_ecef_m - ecef_from_llh(s.origin)).norm(), std::hypot(60.0, 85.0, 12.0), 1e-6);
}

TEST(Scenario, UnknownKeyNamesTheLine) {
  std::string t = test::parking_lot_scenario_text();
  t = std::regex_replace(t, std::regex("settling_s: 30"), "settling_s: 30\nsettle_time_s: 5");
  const InputError e = kScenarioFiles.load_error("unknown_key", t);
  EXPECT_EQ(e.line(), line_of(t, "settle_time_s"));
  EXPECT_NE(std::string(e.what()).find("unknown key 'settle_time_s'"), std::string::npos);
}

TEST(Scenario, UnknownNestedKey) {
  std::string t = std::regex_replace(test::parking_lot_scenario_text(), std::regex("tau_s: 60"),
                                     "tau_s: 60, taus: 3");
  const InputError e = kScenarioFiles.load_error("nested_key", t);
  EXPECT_EQ(e.line(), line_of(t, "taus: 3"));
}

TEST(Scenario, MissingNavFile) {
  std::string t = std::regex_replace(test::parking_lot_scenario_text(), std::regex("nav_file: .*"),
                                     "nav_file: no_such_file.22n");
  const InputError e = kScenarioFiles.load_error("missing_nav", t);
  EXPECT_EQ(e.line(), line_of(t, "nav_file:"));
  EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
}

TEST(Scenario, PseudoliteIdClashesWithARealSatellite) {
  // G05 is in the IGS merged file: a PL may not pretend to be it.
  std::string t =
      std::regex_replace(test::parking_lot_scenario_text(), std::regex("sat: E52"), "sat: G05");
  const InputError e = kScenarioFiles.load_error("pl_clash", t);
  EXPECT_EQ(e.line(), line_of(t, "id: PL02"));
  EXPECT_NE(std::string(e.what()).find("real satellite"), std::string::npos);
}

TEST(Scenario, DuplicatePseudoliteSat) {
  std::string t =
      std::regex_replace(test::parking_lot_scenario_text(), std::regex("sat: E52"), "sat: E51");
  EXPECT_EQ(kScenarioFiles.load_error("pl_dup", t).line(), line_of(t, "id: PL02"));
}

TEST(Scenario, TimeOutsideNavValidity) {
  // The file's toe span ends 2022-01-01 23:59:44; 2 h later nothing is valid (max |t - toe|
  // is 2 h for the 4 h fit interval).
  for (const char* when :
       {"\"2022-01-02 02:30:00\"", "\"2021-12-31 21:00:00\"", "{week: 2191, tow_s: 10000}"}) {
    std::string t =
        std::regex_replace(test::parking_lot_scenario_text(), std::regex("start_time: .*"),
                           std::string("start_time: ") + when);
    const InputError e = kScenarioFiles.load_error("outside_nav", t);
    EXPECT_EQ(e.line(), line_of(t, "start_time:")) << when;
    EXPECT_NE(std::string(e.what()).find("outside the validity"), std::string::npos) << e.what();
  }
}

TEST(Scenario, BadValues) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"imu_rate_hz: 200", "imu_rate_hz: 50"},
      {"settling_s: 30", "settling_s: -1"},
      {"duration_s: 80", "duration_s: 8x"},
      {"sigma_m: 1.0, tau_s: 5", "sigma_m: 1.0, tau_s: 0"},
      {"origin_llh_deg_m: \\[48.0800, 11.6380, 603.0\\]", "origin_llh_deg_m: [48.08, 11.638]"},
      {"start_time: .*", "start_time: \"2022-01-01 25:00:00\""},
      {"duration_s: 80", "duration_s: 20"},  // the manoeuvres last longer than the drive
      {"- cruise: \\{duration_s: 12\\}", "- cruise: {duration_s: -12}"},
      {"- cruise: \\{duration_s: 12\\}", "- jump: {duration_s: 12}"},
      {"preset: automotive", "preset: tactical"},
      {"receiver_class: ublox", "receiver_class: trimble"},
      {"sat: E51", "sat: X51"},
      {"- cruise: \\{duration_s: 12\\}", "- cruise: 12"},
      {"heading_deg: 90", "heading_deg: [90]"},
      {"base:\n", "base: 5\n"},
      {"pseudolites:\n", "pseudolites: {a: 1}\n"},
  };
  for (const auto& [from, to] : cases) {
    const std::string t =
        std::regex_replace(test::parking_lot_scenario_text(), std::regex(from), to);
    ASSERT_NE(t, test::parking_lot_scenario_text()) << from;
    const InputError e = kScenarioFiles.load_error("bad_value", t);
    EXPECT_GT(e.line(), 0) << to << ": " << e.what();
  }
}

TEST(Scenario, YamlSyntaxErrorAndMissingFile) {
  const InputError e = kScenarioFiles.load_error("syntax", "name: [unclosed\nseed: 1\n");
  EXPECT_GT(e.line(), 0);
  EXPECT_THROW(load_scenario("/no/such/scenario.yaml"), InputError);
}

}  // namespace scenario_example
}  // namespace
}  // namespace plnav::sim
