// PLAN.yaml: a valid file, and every kind of bad input named by file and line.
#include <filesystem>
#include <fstream>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "plan_test_util.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

// Line numbers matter: the bad-input tests replace one line and expect the error there.
std::string valid_text() {
  return "site:\n"                                          // 1
         "  origin_llh_deg_m: [48.0800, 11.6380, 603.0]\n"  // 2
         "  nav_file: " +
         plan_test::nav_path() +
         "\n"       // 3
         "area:\n"  // 4
         "  grid: {east_m: [-40, 40], north_m: [-40, 40], spacing_m: 20, antenna_height_m: 1.5}\n"  // 5
         "time:\n"                                                                    // 6
         "  start: \"2022-01-01 18:00:00\"\n"                                         // 7
         "  duration_s: 1800\n"                                                       // 8
         "  step_s: 600\n"                                                            // 9
         "signals:\n"                                                                 // 10
         "  max_gps: 4\n"                                                             // 11
         "  elevation_mask_deg: 15\n"                                                 // 12
         "  fixed_pseudolites:\n"                                                     // 13
         "    - {id: PL01, sat: E51, position_enu_m: [-66, -24, 3], sigma_m: 1.8}\n"  // 14
         "candidates:\n"                                                              // 15
         "  k: 2\n"                                                                   // 16
         "  min_distance_m: 5\n"                                                      // 17
         "  sites:\n"                                                                 // 18
         "    - {id: A, position_enu_m: [60, 60, 10]}\n"                              // 19
         "    - {id: B, position_enu_m: [-60, 60, 10]}\n"                             // 20
         "  segments:\n"                                                              // 21
         "    - {id: wall, from_enu_m: [-50, -70, 12], to_enu_m: [50, -70, 12], spacing_m: 25}\n"  // 22
         "objective: {metric: pdop, statistic: mean}\n";  // 23
}

std::string with_line(int line, const std::string& text) {
  std::istringstream in(valid_text());
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i)
    out += (i == line ? text : l) + "\n";
  return out;
}

void expect_error(const std::string& text, long line, const std::string& what) {
  try {
    (void)parse_plan_config(text, "PLAN.yaml", "");
    ADD_FAILURE() << "no error for: " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "PLAN.yaml") << what;
    EXPECT_EQ(e.line(), line) << what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(PlanConfig, ValidFile) {
  const PlanConfig c = parse_plan_config(valid_text(), "PLAN.yaml", "");
  EXPECT_EQ(c.area, AreaKind::kGrid);
  EXPECT_EQ(c.epochs().size(), 4u);  // 0, 600, 1200, 1800 s
  ASSERT_EQ(c.fixed.size(), 1u);
  EXPECT_NEAR(c.fixed[0].enu_m.x(), -66.0, 1e-6);
  EXPECT_EQ(c.fixed[0].sigma_m, 1.8);
  ASSERT_EQ(c.candidates.size(), 2u + 5u);  // 2 sites + 100 m wall at <= 25 m: 5 points
  EXPECT_EQ(c.candidates[2].id, "wall_01");
  EXPECT_NEAR(c.candidates[6].enu_m.x(), 50.0, 1e-6);
  EXPECT_EQ(c.optimiser.k, 2);
  EXPECT_EQ(c.objective.metric, Metric::kPdop);
  EXPECT_EQ(c.geometry.max_gps, 4);
}

TEST(PlanConfig, BadInputNamesTheLine) {
  expect_error(with_line(11, "  max_gpss: 4"), 11, "unknown key 'max_gpss'");
  expect_error(with_line(12, "  max_gps: 5"), 12, "duplicate key 'max_gps'");
  // A candidate given in LLH with latitude and longitude swapped lands ~4000 km away.
  expect_error(with_line(19, "    - {id: A, position_llh_deg_m: [11.6380, 48.0800, 610]}"), 19,
               "outside the local ENU datum");
  expect_error(with_line(16, "  k: 8"), 16, "k = 8 but there are 7 candidate sites");
  expect_error(with_line(5, "  grid: {east_m: [10, 10], north_m: [-40, 40], spacing_m: 20}"), 5,
               "empty area");
  expect_error(with_line(5, "  points_enu_m: []"), 5, "empty area");
  expect_error(with_line(8, "  duration_s: ten"), 8, "must be a finite number");
  expect_error(with_line(23, "objective: {metric: tdop}"), 23, "objective.metric: must be");
  expect_error(with_line(14, "    - {id: PL01, sat: E51, sigma_m: 1.8}"), 14, "needs exactly one");
  expect_error(with_line(20, "    - {id: A, position_enu_m: [-60, 60, 10]}"), 20,
               "duplicate pseudolite id 'A'");
  expect_error(with_line(7, "  start: \"2022-13-01 18:00:00\""), 7, "time.start must be");
  expect_error(with_line(2, "  origin_llh_deg_m: [48.08, 11.638]"), 2, "list of 3 numbers");
  expect_error("site: [\n", 2, "YAML syntax");  // the unclosed list ends at the end of file
  // Positions (yaml::read_position): two forms name both keys; origin and mask limits.hpp.
  expect_error(with_line(19,
                         "    - {id: A, position_enu_m: [60, 60, 10], position_ecef_m: "
                         "[4177320, 860957, 4727466]}"),
               19, "not both position_enu_m (line 19) and position_ecef_m (line 19)");
  expect_error(with_line(2, "  origin_llh_deg_m: [48.08, 11.638, 12000]"), 2,
               "site.origin_llh_deg_m: height 12000 m above the ellipsoid is outside [-1000, "
               "10000] m");
  expect_error(with_line(2, "  origin_llh_deg_m: [90.5, 11.638, 600]"), 2, "latitude 90.5 deg");
  expect_error(with_line(12, "  elevation_mask_deg: 89.5"), 12, "elevation_mask_deg: must be");
}

TEST(PlanConfig, SiteFormsGiveTheSamePoint) {
  // Site A written in LLH and in ECEF instead of ENU [60, 60, 10]: the same point to the
  // printed digits (LLH to 1e-10 deg ~ 1e-5 m, ECEF to 1e-6 m), so within 2e-5 m.
  const EnuFrame f(ecef_from_llh({48.08, 11.638, 603.0}));
  const Eigen::Vector3d x = f.ecef_from_enu({60.0, 60.0, 10.0});
  const Llh l = llh_from_ecef(x);
  for (const std::string& pos :
       {fmt::format("position_ecef_m: [{:.6f}, {:.6f}, {:.6f}]", x.x(), x.y(), x.z()),
        fmt::format("position_llh_deg_m: [{:.10f}, {:.10f}, {:.6f}]", l.lat_deg, l.lon_deg,
                    l.h_m)}) {
    const PlanConfig c =
        parse_plan_config(with_line(19, "    - {id: A, " + pos + "}"), "PLAN.yaml", "");
    EXPECT_LT((c.candidates[0].enu_m - Eigen::Vector3d(60.0, 60.0, 10.0)).norm(), 2e-5) << pos;
    EXPECT_LT((c.candidates[0].ecef_m - x).norm(), 2e-5) << pos;
  }
}

TEST(PlanConfig, TimeSpanOutsideTheNavValidity) {
  // The nav file holds 2022-01-01; a day later no record is within its 2 h validity.
  const PlanConfig c =
      parse_plan_config(with_line(7, "  start: \"2022-01-02 12:00:00\""), "PLAN.yaml", "");
  try {
    (void)run_plan(c);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);  // the time section (yaml-cpp marks a map at its first key)
    EXPECT_NE(std::string(e.what()).find("outside the nav validity"), std::string::npos);
  }
}

TEST(PlanConfig, DistanceConstraintsLeavingFewerThanK) {
  // Every candidate is closer than 100 m to some grid point.
  const PlanConfig c = parse_plan_config(with_line(17, "  min_distance_m: 100"), "PLAN.yaml", "");
  try {
    (void)run_plan(c);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 16);  // k
    EXPECT_NE(std::string(e.what()).find("meet the distance constraints"), std::string::npos);
  }
}

// One rule for the thread count, in the file and on the command line (tests/plan/
// plan_cli_test.cpp): 0 = all cores, up to 256; -1 was refused here while --threads -2 ran.
TEST(PlanConfig, ThreadsOneRule) {
  EXPECT_EQ(threads_problem(0), "");
  EXPECT_EQ(threads_problem(256), "");
  EXPECT_EQ(threads_problem(-2), "must be an integer in [0, 256] (0 = all cores), got -2");
  expect_error(valid_text() + "optimiser: {threads: -1}\n", 24,
               "optimiser.threads: must be an integer in [0, 256] (0 = all cores), got -1");
  expect_error(valid_text() + "optimiser: {threads: 257}\n", 24, "got 257");
  EXPECT_EQ(parse_plan_config(valid_text() + "optimiser: {threads: 3}\n", "PLAN.yaml", "").threads,
            3);
}

// An area where nothing can be solved is an error naming the cause, not a plan of
// meaningless values (it ran with rc 0 and a "best single" that was the first of equals).
TEST(PlanConfig, NothingSolvableIsAnError) {
  // No satellite above 89 deg, one fixed PL + k = 2: 3 signals at most.
  const std::string masked = with_line(12, "  elevation_mask_deg: 89");
  try {
    (void)run_plan(parse_plan_config(masked, "PLAN.yaml", ""));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();  // the area
    const std::string w = e.what();
    EXPECT_NE(w.find("nothing in the area is solvable"), std::string::npos) << w;
    EXPECT_NE(w.find("at most 0 GPS satellites pass signals.elevation_mask_deg (89 deg)"),
              std::string::npos)
        << w;
    EXPECT_NE(w.find("1 fixed pseudolite(s) and candidates.k = 2 that is 3 signals"),
              std::string::npos)
        << w;
  }
  // Enough signals (3 fixed + 1 new) but every transmitter and point in the origin's tangent
  // plane (up 0): the up column of every geometry vanishes, singular everywhere.
  std::string flat = valid_text();
  flat.replace(flat.find("antenna_height_m: 1.5"), 21, "antenna_height_m: 0");
  flat = std::regex_replace(flat, std::regex("elevation_mask_deg: 15"), "elevation_mask_deg: 89");
  flat = std::regex_replace(flat, std::regex(R"(    - \{id: PL01.*\n)"),
                            "    - {id: PL01, position_enu_m: [-66, -24, 0]}\n"
                            "    - {id: PL02, position_enu_m: [66, -50, 0]}\n"
                            "    - {id: PL03, position_enu_m: [0, 70, 0]}\n");
  flat = std::regex_replace(flat, std::regex(R"(\[(-?60), 60, 10\])"), "[$1, 60, 0]");
  flat = std::regex_replace(flat, std::regex(R"(-70, 12\])"), "-70, 0]");  // the wall
  flat = std::regex_replace(flat, std::regex("  k: 2"), "  k: 1");
  try {
    (void)run_plan(parse_plan_config(flat, "PLAN.yaml", ""));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing in the area is solvable with the chosen set"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlanConfig, EmptyTrajectoryFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("plnav_plan_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string truth = (dir / "truth.csv").string();
  {
    std::ofstream f(truth);
    f << "gps_week,gps_tow_s,imu_x_m,imu_y_m,imu_z_m,imu_lat_deg,imu_lon_deg,imu_h_m,ant_x_m,"
         "ant_y_m,ant_z_m,ant_lat_deg,ant_lon_deg,ant_h_m,imu_vx_m_s,imu_vy_m_s,imu_vz_m_s,"
         "ant_vx_m_s,ant_vy_m_s,ant_vz_m_s,roll_deg,pitch_deg,yaw_deg\n";
  }
  const PlanConfig c =
      parse_plan_config(with_line(5, "  trajectory_file: " + truth), "PLAN.yaml", "");
  try {
    (void)run_plan(c);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty area"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 5);  // the area section (marked at its first key)
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plnav::plan
