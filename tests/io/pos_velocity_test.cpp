// RTKLIB .pos velocity columns (RTKLIB's outvel option): found by the names of the column-title
// line, in llh (vn ve vu: north, east, UP) and xyz form; none without them; a headerless file
// with more than 15 fields, a count that disagrees with the titles and a partial velocity set
// are errors naming the line. The clock columns of a plnav trajectory CSV read back.

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "io/io_test_util.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

using test::expect_input_error;
using test::write_file;

// The titles rnx2rtkp 2.4.3 b34 writes with out-outvel=on (checked against its output).
const std::string kLlhTitles =
    "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)  "
    " sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio    vn(m/s)    ve(m/s)    vu(m/s)      sdvn  "
    "   sdve     sdvu    sdvne    sdveu    sdvun\n";
const std::string kXyzTitles =
    "%  GPST                      x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   "
    "sdy(m)   sdz(m)  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio    vx(m/s)    vy(m/s)    vz(m/s)  "
    "    sdvx     sdvy     sdvz    sdvxy    sdvyz    sdvzx\n";
const std::string kPosLine =
    "2024/06/24 08:20:00.000   35.134734405  136.977586035   121.1342   5   9   4.4974   4.1002  "
    "10.1498   1.0121  -3.4424  -4.5072   0.00    0.0";
const std::string kVelCols =
    "    0.51000    0.17300   -0.02411   0.13507  0.12317  0.30502  0.03038 -0.10349 -0.13542";

TEST(PosVelocity, LlhColumnsByNameNorthEastUp) {
  const auto dir = test::temp_dir("pos_vel_llh").string();
  const auto t = read_trajectory(write_file(dir, "v.pos", kLlhTitles + kPosLine + kVelCols + "\n"));
  ASSERT_EQ(t.size(), 1u);
  ASSERT_TRUE(t[0].has_velocity);
  const Eigen::Vector3d v_enu = rot_enu_from_ecef(llh_from_ecef(t[0].p_ecef_m)) * t[0].v_ecef_m_s;
  EXPECT_NEAR(v_enu.x(), 0.173, 1e-9);     // ve
  EXPECT_NEAR(v_enu.y(), 0.51, 1e-9);      // vn
  EXPECT_NEAR(v_enu.z(), -0.02411, 1e-9);  // vu is up
  // read_positions carries it too (plnav fuse scores withheld fixes with it).
  const auto m = read_positions(dir + "/v.pos");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(m[0].has_velocity);
  EXPECT_LT((m[0].v_ecef_m_s - t[0].v_ecef_m_s).norm(), 1e-12);
}

TEST(PosVelocity, XyzColumnsAreEcef) {
  const auto dir = test::temp_dir("pos_vel_xyz").string();
  const std::string line =
      "2024/06/24 08:20:00.000  -3817690.1127   3562846.8131   3650170.9517   5   9   6.9424   "
      "7.9583   5.3409  -6.2905   5.1264  -4.4036   0.00    0.0    0.01538   -0.01672   -0.00970 "
      "  0.20859  0.23915  0.16048 -0.18904  0.15410 -0.13236\n";
  const auto t = read_trajectory(write_file(dir, "x.pos", kXyzTitles + line));
  ASSERT_EQ(t.size(), 1u);
  ASSERT_TRUE(t[0].has_velocity);
  EXPECT_NEAR(t[0].v_ecef_m_s.x(), 0.01538, 1e-12);
  EXPECT_NEAR(t[0].v_ecef_m_s.y(), -0.01672, 1e-12);
  EXPECT_NEAR(t[0].v_ecef_m_s.z(), -0.00970, 1e-12);
}

TEST(PosVelocity, NoVelocityWithoutTheColumns) {
  const auto dir = test::temp_dir("pos_vel_none").string();
  const std::string titles = kLlhTitles.substr(0, kLlhTitles.find("    vn(m/s)")) + "\n";
  const auto t = read_trajectory(write_file(dir, "n.pos", titles + kPosLine + "\n"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FALSE(t[0].has_velocity);
  // Headerless 15 fields: positions, no velocity.
  const auto h = read_trajectory(write_file(dir, "h.pos", kPosLine + "\n"));
  ASSERT_EQ(h.size(), 1u);
  EXPECT_FALSE(h[0].has_velocity);
}

// A second column-title line replaces the first one, velocity columns included: the data lines
// follow the second (no velocities here). The 2-minute fuzz run found the earlier reader keeping
// the first title's velocity columns and reading past the line's numbers (ASan).
TEST(PosVelocityBadInput, SecondTitleLineWithoutVelocitiesReplacesTheFirst) {
  const auto dir = test::temp_dir("pos_vel_two_titles").string();
  const std::string plain_titles = kLlhTitles.substr(0, kLlhTitles.find("    vn(m/s)")) + "\n";
  const auto t =
      read_trajectory(write_file(dir, "two.pos", kLlhTitles + plain_titles + kPosLine + "\n"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FALSE(t[0].has_velocity);
  // and the other way round: the velocity columns of the second title are read.
  const auto u = read_trajectory(
      write_file(dir, "two_v.pos", plain_titles + kLlhTitles + kPosLine + kVelCols + "\n"));
  ASSERT_EQ(u.size(), 1u);
  EXPECT_TRUE(u[0].has_velocity);
}

TEST(PosVelocityBadInput, HeaderlessOrOddFiles) {
  const auto dir = test::temp_dir("pos_vel_bad").string();
  // 24 fields without titles: the columns after ratio cannot be named.
  expect_input_error(
      [&] { (void)read_trajectory(write_file(dir, "a.pos", kPosLine + kVelCols + "\n")); }, 1,
      "24 fields without a column-title line");
  // Titles name 23 columns (24 fields), the line has 18.
  expect_input_error(
      [&] {
        (void)read_trajectory(write_file(dir, "b.pos", kLlhTitles + kPosLine + "  0.5 0.1 0.0\n"));
      },
      2, "18 fields; the column titles of line 1 name 24");
  // Only two of the three velocity titles.
  std::string partial = kLlhTitles;
  partial.replace(partial.find("vu(m/s)"), 7, "vz(m/s)");
  expect_input_error(
      [&] {
        (void)read_trajectory(write_file(dir, "c.pos", partial + kPosLine + kVelCols + "\n"));
      },
      1, "name 2 of the velocity columns vn(m/s) ve(m/s) vu(m/s)");
  // A velocity field that is not a number.
  std::string bad = kVelCols;
  bad.replace(bad.find("0.17300"), 7, "0.1x300");
  expect_input_error(
      [&] { (void)read_trajectory(write_file(dir, "d.pos", kLlhTitles + kPosLine + bad + "\n")); },
      2, "not a finite number");
}

TEST(TrajectoryClock, ClockColumnsReadBack) {
  const auto dir = test::temp_dir("traj_clock_read").string();
  std::vector<TrajectoryPoint> in(2);
  for (int i = 0; i < 2; ++i) {
    in[i].time = GpsTime::from_week_tow(2380, 100.0 + i);
    in[i].p_ecef_m = ecef_from_llh(Llh{40.1, -105.1, 1600.0});
  }
  in[0].has_clock = true;
  in[0].clock_m = -1234.5678;
  in[0].clock_drift_m_s = -68.71234;
  in[0].signals_used = 9;
  const std::string f = dir + "/t.csv";
  write_trajectory_csv(f, in);
  const auto out = read_trajectory(f);
  ASSERT_EQ(out.size(), 2u);
  ASSERT_TRUE(out[0].has_clock);
  EXPECT_NEAR(out[0].clock_m, -1234.5678, 1e-9);         // 4 decimals written
  EXPECT_NEAR(out[0].clock_drift_m_s, -68.71234, 1e-9);  // 5 decimals written
  EXPECT_EQ(out[0].signals_used, 9);
  EXPECT_FALSE(out[1].has_clock);  // a loose run's empty columns
}

}  // namespace
}  // namespace plnav
