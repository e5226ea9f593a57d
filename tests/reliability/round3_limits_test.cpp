// Round 3 of the fuzz finds (issue 20, items 1, 3, 5, 6, 7 and the lower limits): every
// reproducer ends in an InputError at its input's file, line and key, not in a hang, a Ceres
// failure, a silently wrong result or a message with hundreds of digits.
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// Runs f, which must throw an InputError at file:line whose message contains every needle.
template <class F>
std::string expect_input_error(F f, const std::string& file, long line,
                               const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "accepted; expected an error naming " << needles.front();
  } catch (const InputError& e) {
    if (!file.empty()) {
      EXPECT_EQ(e.file(), file) << e.what();
    }
    EXPECT_EQ(e.line(), line) << e.what();
    for (const std::string& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << n << " in: " << e.what();
    return e.what();
  }
  return {};
}

fgo::FuseConfig parse_fuse(const std::string& text) {
  return fgo::parse_fuse_config(YAML::Load(text), "run.yaml", fgo::documented_fuse_defaults());
}

void expect_fuse_error(const std::string& text, long line, const std::string& key) {
  expect_input_error([&] { (void)parse_fuse(text); }, "run.yaml", line, {key});
}

// Item 1: 1e-300 s (and 1e-20 s) looped ~6e300 times in imu_window_stats; now refused at the
// key (limits::kMinWindow_s = 1 ms). The other windows of the run file with it.
TEST(Round3, StaticWindowBelowOneMsIsRefusedAtTheKey) {
  expect_fuse_error("init:\n  static_window_s: 1e-300\n", 2, "init.static_window_s");
  expect_fuse_error("init:\n  static_window_s: 1e-20\n", 2, "init.static_window_s");
  expect_fuse_error("init:\n  fit_window_s: 1e-300\n", 2, "init.fit_window_s");
  expect_fuse_error("solver:\n  max_imu_gap_s: 1e-300\n", 2, "solver.max_imu_gap_s");
  expect_fuse_error("solver:\n  warm_start_chunk_s: 1e-300\n", 2, "solver.warm_start_chunk_s");
  // The limit itself loads; 0 still switches the warm start off.
  EXPECT_EQ(parse_fuse("init:\n  static_window_s: 0.001\n").auto_init.static_window_s, 1e-3);
  EXPECT_EQ(parse_fuse("solver:\n  warm_start_chunk_s: 0\n").fgo.warm_start_chunk_s, 0.0);
}

// Item 7 and the deliverable: 1e-300 for a sigma, a sigma scale or a noise density reached
// Ceres ("Initial residual and Jacobian evaluation failed"); now every such key has a lower
// limit and names itself.
TEST(Round3, TinySigmasAndDensitiesAreRefusedAtTheKey) {
  for (const char* key :
       {"pseudorange_sigma_scale", "doppler_sigma_m_s", "prior_clock_m", "prior_clock_drift_m_s",
        "clock_white_frequency_m_sqrt_s", "clock_random_walk_frequency_m_s_sqrt_s",
        "pl_bias_rw_m_sqrt_s", "prior_pl_bias_m", "loss_scale"})
    expect_fuse_error(std::string("tight:\n  ") + key + ": 1e-300\n", 2,
                      std::string("tight.") + key);
  for (const char* key : {"gyro_arw_deg_sqrt_h", "accel_vrw_m_s_sqrt_h",
                          "gyro_bias_rw_deg_h_sqrt_h", "accel_bias_rw_mg_sqrt_h"})
    expect_fuse_error(std::string("noise:\n  ") + key + ": 1e-300\n", 2,
                      std::string("noise.") + key);
  for (const char* key : {"position_m", "velocity_m_s", "roll_pitch_deg", "yaw_deg",
                          "gyro_bias_deg_h", "accel_bias_mg"})
    expect_fuse_error(std::string("prior:\n  ") + key + ": 1e-300\n", 2,
                      std::string("prior.") + key);
  expect_fuse_error("solver:\n  position_cov_scale: 1e-300\n", 2, "solver.position_cov_scale");
  expect_fuse_error("solver:\n  loss_scale: 1e-300\n", 2, "solver.loss_scale");
  expect_fuse_error("gnss:\n  pl_sigma_m: 1e-300\n", 2, "gnss.pl_sigma_m");
  expect_fuse_error("gnss:\n  sat_sigma_a_m: 1e-300\n", 2, "gnss.sat_sigma_a_m");
  // Plausible small values still load: a geodetic receiver's 1 mm/s Doppler sigma.
  EXPECT_EQ(parse_fuse("tight:\n  doppler_sigma_m_s: 0.001\n").tight.doppler_sigma_m_s, 0.001);
}

// Item 7: a bad gnss.code read "--code: ..." as if it came from the command line.
TEST(Round3, TightCodeErrorNamesTheRunFileKey) {
  const std::string msg =
      expect_input_error([] { (void)parse_fuse("coupling: tight\ngnss:\n  code: C1\n"); },
                         "run.yaml", 3, {"gnss.code", "3-character"});
  EXPECT_EQ(msg.find("--code"), std::string::npos) << msg;
}

// The estimator's receiver-class table: every row has a positive lower limit, so no class
// value can be 0 or 1e-300 (the rows' min were 0).
TEST(Round3, ReceiverClassRowsHaveLowerLimits) {
  for (const ReceiverClassField& f : receiver_class_fields()) {
    EXPECT_GE(f.min, 1e-15) << f.name;
    for (const double v : f.value)
      EXPECT_GT(v, f.min) << f.name;
  }
}

// --- Planner (items 3, 6, date) -------------------------------------------------------------

std::string plan_text(const std::string& site_extra, const std::string& area,
                      const std::string& start) {
  return "site:\n"
         "  origin_llh_deg_m: [48.0800, 11.6380, 603.0]\n"
         "  nav_file: " +
         test::source_path("examples/parking_lot/brdc0010.22n\n") + site_extra + "area:\n" + area +
         "time:\n"
         "  start: \"" +
         start +
         "\"\n"
         "  duration_s: 1800\n"
         "  step_s: 600\n"
         "signals:\n"
         "  max_gps: 4\n"
         "candidates:\n"
         "  k: 1\n"
         "  sites:\n"
         "    - {id: A, position_enu_m: [60, 60, 10]}\n"
         "objective: {metric: pdop, statistic: mean}\n";
}

const std::string kGrid = "  grid: {east_m: [-40, 40], north_m: [-40, 40], spacing_m: 20}\n";

TEST(Round3, PlannerBaseOutsideTheDatumIsRefused) {
  for (const char* e : {"1e308", "1e7", "1e9"}) {
    const std::string t =
        plan_text(std::string("  base_enu_m: [") + e + ", 85, 12]\n", kGrid, "2022-01-01 18:00:00");
    expect_input_error([&] { (void)plan::parse_plan_config(t, "PLAN.yaml", ""); }, "PLAN.yaml", 4,
                       {"site.base_enu_m", "local ENU datum"});
  }
  // Inside the datum: loads.
  const std::string ok = plan_text("  base_enu_m: [-60, 85, 12]\n", kGrid, "2022-01-01 18:00:00");
  EXPECT_TRUE(plan::parse_plan_config(ok, "PLAN.yaml", "").base_enu_m.has_value());
}

// Item 6: the refusal of a 1e308 area point printed its distance with {:.1f}: 494 characters.
TEST(Round3, HugeNumbersArePrintedShortInMessages) {
  const std::string t = plan_text("", "  points_enu_m: [[1e308, 0, 0]]\n", "2022-01-01 18:00:00");
  const std::string msg =
      expect_input_error([&] { (void)plan::parse_plan_config(t, "PLAN.yaml", ""); }, "PLAN.yaml", 5,
                         {"area point", "1e+305 km"});
  EXPECT_LT(msg.size(), 300u) << msg;
  // A range message of the strict reader quotes a long literal as a short number too.
  const std::string digits(400, '9');
  const std::string m2 =
      expect_input_error([&] { (void)parse_fuse("init:\n  static_window_s: " + digits + "\n"); },
                         "run.yaml", 2, {"init.static_window_s"});
  EXPECT_LT(m2.size(), 300u) << m2;
}

// Item 7: 2022-02-30 was read as 2022-03-02.
TEST(Round3, InvalidCalendarDatesAreRefused) {
  const std::string t = plan_text("", kGrid, "2022-02-30 18:00:00");
  expect_input_error([&] { (void)plan::parse_plan_config(t, "PLAN.yaml", ""); }, "PLAN.yaml", 7,
                     {"time.start must be"});
  // A leap day is a date.
  EXPECT_NO_THROW(
      (void)plan::parse_plan_config(plan_text("", kGrid, "2024-02-29 18:00:00"), "PLAN.yaml", ""));
}

// --- RTKLIB .pos in UTC (item 7) -------------------------------------------------------------

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

const std::string kUtcHeader =
    "%  UTC  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m) sde(m) sdu(m) sdne(m) "
    "sdeu(m) sdun(m) age(s) ratio\n";

std::string pos_line(const std::string& time) {
  return time + " 48.0 11.6 600.0 1 10 2.0 1.0 3.0 0.0 0.0 0.0 0.00 9.9\n";
}

TEST(Round3, RtklibUtcErrorsQuoteTheFileAndSayUtc) {
  const fs::path dir = test::temp_dir("round3_pos");
  // An invalid date in a UTC file: "bad GPST time" before; and 2022/02/30 was accepted.
  const fs::path bad = write(dir, "bad.pos", kUtcHeader + pos_line("2022/02/30 00:00:00.000"));
  const std::string m1 = expect_input_error([&] { (void)read_positions(bad.string()); },
                                            bad.string(), 2, {"UTC", "'2022/02/30 00:00:00.000'"});
  EXPECT_EQ(m1.find("GPST"), std::string::npos) << m1;
  // Time going backwards: the message quotes the file's UTC text, not the converted GPS time
  // (which is 18 s later: 00:00:18).
  const fs::path back =
      write(dir, "back.pos",
            kUtcHeader + pos_line("2022/01/01 00:00:01.000") + pos_line("2022/01/01 00:00:00.000"));
  const std::string m2 =
      expect_input_error([&] { (void)read_positions(back.string()); }, back.string(), 3,
                         {"'2022/01/01 00:00:00.000'", "UTC", "'2022/01/01 00:00:01.000'"});
  EXPECT_EQ(m2.find("00:00:18"), std::string::npos) << m2;
}

// --- IMU magnitude (item 7) ------------------------------------------------------------------

TEST(Round3, ImuMagnitudeIsPrintedNotInf) {
  const fs::path dir = test::temp_dir("round3_imu");
  const fs::path f = write(dir, "imu.csv", "1.00,0,0,0,0,0,-9.8\n1.01,1e200,0,0,0,0,-9.8\n");
  const std::string m = expect_input_error([&] { (void)read_imu_csv(f.string()); }, f.string(), 2,
                                           {"|1e+200| rad/s"});
  EXPECT_EQ(m.find("inf"), std::string::npos) << m;
}

// --- Scenario (item 5) -----------------------------------------------------------------------

TEST(Round3, ScenarioGnssRateIsCheckedAtItsLine) {
  const std::string s = test::parking_lot_scenario_text();
  const std::string t =
      std::regex_replace(s, std::regex("gnss_rate_hz: 1\n"), "gnss_rate_hz: 1e-9\n",
                         std::regex_constants::format_first_only);
  ASSERT_NE(t, s);
  const fs::path dir = test::temp_dir("round3_scenario");
  const fs::path p = write(dir, "scenario.yaml", t);
  expect_input_error([&] { (void)sim::load_scenario(p.string()); }, p.string(),
                     test::line_of(t, "gnss_rate_hz: 1e-9"), {"gnss_rate_hz"});
  // A noise term of 1e-300 (not 0 = off) is refused too.
  const std::string t2 =
      std::regex_replace(s, std::regex("bias_rw_m_sqrt_s: [0-9.]+"), "bias_rw_m_sqrt_s: 1e-300",
                         std::regex_constants::format_first_only);
  ASSERT_NE(t2, s);
  const fs::path p2 = write(dir, "scenario2.yaml", t2);
  expect_input_error([&] { (void)sim::load_scenario(p2.string()); }, p2.string(),
                     test::line_of(t2, "bias_rw_m_sqrt_s: 1e-300"), {"bias_rw_m_sqrt_s"});
}

// Item 5: a failing write left an empty (or half-written) sim/ folder. Here the nav file to
// copy is missing, so the write fails after the RINEX files: nothing of the set may remain.
TEST(Round3, FailedSimulationWriteLeavesNoFolder) {
  const fs::path parent = test::temp_dir("round3_sim_out");
  const fs::path out = parent / "sim";
  fs::remove_all(out);
  sim::Scenario sc;
  sc.nav_file = (parent / "missing.22n").string();
  const sim::Simulation empty;
  EXPECT_ANY_THROW((void)sim::write_simulation(sc, empty, out.string()));
  EXPECT_FALSE(fs::exists(out)) << "left behind: " << out;
}

}  // namespace
}  // namespace plnav
