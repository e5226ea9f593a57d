// Trajectory CSV and .pos writers round-trip through read_trajectory; truth.csv round trip;
// the readers' bad-input errors.

#include <sstream>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "io/io_test_util.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"

namespace plnav {
namespace {

using test::expect_input_error;
using test::write_file;

std::vector<TrajectoryPoint> sample_trajectory() {
  std::vector<TrajectoryPoint> v;
  const Eigen::Vector3d p0 = ecef_from_llh(Llh{48.08, 11.638, 540.0});
  for (int i = 0; i < 3; ++i) {
    TrajectoryPoint p;
    p.time = GpsTime::from_week_tow(2190, 518400.0 + 0.25 * i);
    p.p_ecef_m = p0 + Eigen::Vector3d(1.0, -2.0, 0.5) * i;
    p.v_ecef_m_s = Eigen::Vector3d(4.0, -8.0, 2.0);
    p.rpy_deg = Eigen::Vector3d(1.5, -2.25, 170.0 + i);
    p.ba_m_s2 = Eigen::Vector3d(0.01, -0.02, 0.03);
    p.bg_rad_s = Eigen::Vector3d(1e-4, -2e-4, 3e-4);
    p.p_std_m = Eigen::Vector3d(0.3, 0.4, 0.9);
    p.has_velocity = p.has_attitude = p.has_bias = p.has_std = true;
    v.push_back(p);
  }
  v[2].has_attitude = v[2].has_bias = false;  // absent groups are written empty
  return v;
}

TEST(Trajectory, CsvRoundTrip) {
  const auto dir = test::temp_dir("traj_csv").string();
  const auto in = sample_trajectory();
  const std::string f = dir + "/t.csv";
  write_trajectory_csv(f, in);
  TrajectoryReadReport rep;
  const auto out = read_trajectory(f, &rep);
  EXPECT_EQ(rep.format, TrajectoryFormat::kPlnavTrajectory);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_NEAR((out[i].time - in[i].time), 0.0, 1e-6);
    EXPECT_LT((out[i].p_ecef_m - in[i].p_ecef_m).norm(), 1e-4);  // 4 decimals written
    EXPECT_LT((out[i].v_ecef_m_s - in[i].v_ecef_m_s).norm(), 1e-5);
    EXPECT_LT((out[i].p_std_m - in[i].p_std_m).norm(), 1e-6);  // ENU order survives n,e,u columns
    EXPECT_EQ(out[i].has_attitude, in[i].has_attitude);
    EXPECT_EQ(out[i].has_bias, in[i].has_bias);
  }
  EXPECT_LT((out[0].rpy_deg - in[0].rpy_deg).norm(), 1e-6);
  EXPECT_LT((out[0].bg_rad_s - in[0].bg_rad_s).norm(), 1e-10);
  // The NED velocity columns: check one line by hand against the rotation.
  std::ostringstream os;
  write_trajectory_csv(os, {in[0]});
  const Eigen::Vector3d v_ned = rot_ned_from_ecef(llh_from_ecef(in[0].p_ecef_m)) * in[0].v_ecef_m_s;
  EXPECT_NE(os.str().find(fmt::format("{:.5f},{:.5f},{:.5f}", v_ned.x(), v_ned.y(), v_ned.z())),
            std::string::npos);
  EXPECT_EQ(os.str().substr(0, os.str().find('\n')), trajectory_csv_header());
}

// Issue 19 item 15: a tightly coupled point's clock columns are written with their decimals; a
// point without a clock (loosely coupled) leaves them empty; the reader reads them back.
TEST(Trajectory, ClockColumnsWrittenOrEmpty) {
  std::vector<TrajectoryPoint> in = sample_trajectory();
  in[0].clock_m = -120683.25412, in[0].clock_drift_m_s = 62.974461, in[0].signals_used = 6;
  in[0].has_clock = true;
  std::ostringstream os;
  write_trajectory_csv(os, in);
  std::istringstream lines(os.str());
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_TRUE(header.ends_with(",std_u_m,clock_m,clock_drift_m_s,signals_used")) << header;
  EXPECT_TRUE(first.ends_with(",-120683.2541,62.97446,6")) << first;
  EXPECT_TRUE(second.ends_with("0.900000,,,")) << second;  // std_u_m, then three empty fields
  const auto dir = test::temp_dir("traj_clock").string();
  write_trajectory_csv(dir + "/t.csv", in);
  const auto out = read_trajectory(dir + "/t.csv");
  ASSERT_EQ(out.size(), in.size());
  EXPECT_LT((out[0].p_ecef_m - in[0].p_ecef_m).norm(), 1e-4);
  // The reader reads them back (plnav evaluate plots a tight run's clock); empty: no clock.
  ASSERT_TRUE(out[0].has_clock);
  EXPECT_NEAR(out[0].clock_drift_m_s, 62.97446, 1e-9);
  EXPECT_FALSE(out[1].has_clock);
}

TEST(Trajectory, PosRoundTripThroughBothReaders) {
  const auto dir = test::temp_dir("traj_pos").string();
  const auto in = sample_trajectory();
  const std::string f = dir + "/t.pos";
  write_trajectory_pos(f, in, "plnav test");
  const auto out = read_trajectory(f);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_NEAR(out[i].time - in[i].time, 0.0, 5e-4);                // 3 decimals of seconds
    EXPECT_LT((out[i].p_ecef_m - in[i].p_ecef_m).norm(), 2e-4);      // 1e-9 deg, 1e-4 m
    EXPECT_LT((out[i].v_ecef_m_s - in[i].v_ecef_m_s).norm(), 2e-5);  // 5 decimals
    EXPECT_LT((out[i].p_std_m - in[i].p_std_m).norm(), 2e-6);
    EXPECT_EQ(out[i].quality, 5);
  }
  const auto m = read_positions(f);
  ASSERT_EQ(m.size(), 3u);
  const Eigen::Matrix3d c = cov_enu_from_ecef(m[0].cov_ecef_m2, m[0].p_ecef_m);
  EXPECT_NEAR(c(0, 0), 0.09, 1e-9);
  EXPECT_NEAR(c(2, 2), 0.81, 1e-9);
}

TEST(Trajectory, RealWalkPosHasVelocities) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  const auto t = read_trajectory((dir / "walk_0827" / "gnss_1730_sf.pos").string());
  ASSERT_EQ(t.size(), 536u);
  ASSERT_TRUE(t[0].has_velocity);
  // First line: vn=0.001, ve=-0.002, vu=0.027 m/s.
  const Eigen::Vector3d v_enu = rot_enu_from_ecef(llh_from_ecef(t[0].p_ecef_m)) * t[0].v_ecef_m_s;
  EXPECT_NEAR(v_enu.x(), -0.002, 1e-9);
  EXPECT_NEAR(v_enu.y(), 0.001, 1e-9);
  EXPECT_NEAR(v_enu.z(), 0.027, 1e-9);
  EXPECT_NEAR(t.back().time - t.front().time, 133.75, 1e-6);  // 17:30:39.749 .. 17:32:53.499
}

TEST(Trajectory, LsCsvIntoPointsWithDop) {
  const auto dir = test::temp_dir("traj_ls").string();
  const auto f = write_file(
      dir, "ls.csv",
      "gps_week,gps_tow_s,x_m,y_m,z_m,lat_deg,lon_deg,h_m,cxx,cyy,czz,cxy,cxz,cyz,clock_m,n_sat,"
      "n_pl,gdop,pdop,hdop,vdop,status\n"
      "2320,1.0,6378137,0,0,0,0,0,4,1,9,0,0,0,0,4,0,3,2.5,1.5,2,ok\n"
      "2320,2.0,,,,,,,,,,,,,,3,0,,,,,singular_geometry\n");
  TrajectoryReadReport rep;
  const auto t = read_trajectory(f, &rep);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(rep.skipped_status, 1);
  EXPECT_TRUE(t[0].has_dop);
  EXPECT_DOUBLE_EQ(t[0].pdop, 2.5);
  EXPECT_DOUBLE_EQ(t[0].vdop, 2.0);
  // At lat 0 lon 0: E = +Y (cyy=1), N = +Z (czz=9), U = +X (cxx=4) -> std (1, 3, 2).
  EXPECT_NEAR(t[0].p_std_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(t[0].p_std_m.y(), 3.0, 1e-9);
  EXPECT_NEAR(t[0].p_std_m.z(), 2.0, 1e-9);
}

TEST(Truth, RoundTripAndAsTrajectory) {
  const auto dir = test::temp_dir("truth").string();
  std::vector<TruthPoint> in(2);
  for (int i = 0; i < 2; ++i) {
    in[i].time = GpsTime::from_week_tow(2190, 100.0 + i);
    in[i].p_imu_ecef_m = ecef_from_llh(Llh{48.08, 11.638, 540.0 + i});
    in[i].p_ant_ecef_m = ecef_from_llh(Llh{48.08, 11.638, 540.1249 + i});
    in[i].v_imu_ecef_m_s = Eigen::Vector3d(1, 2, 3);
    in[i].v_ant_ecef_m_s = Eigen::Vector3d(1.1, 2.1, 3.1);
    in[i].rpy_deg = Eigen::Vector3d(0.5, -0.5, 90.0);
  }
  const std::string f = dir + "/truth.csv";
  write_truth_csv(f, in);
  const auto out = read_truth_csv(f);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_LT((out[1].p_ant_ecef_m - in[1].p_ant_ecef_m).norm(), 1e-4);
  EXPECT_LT((out[1].v_ant_ecef_m_s - in[1].v_ant_ecef_m_s).norm(), 1e-6);
  EXPECT_LT((out[1].rpy_deg - in[1].rpy_deg).norm(), 1e-6);
  TrajectoryReadReport rep;
  const auto t = read_trajectory(f, &rep);
  EXPECT_EQ(rep.format, TrajectoryFormat::kPlnavTruth);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_LT((t[0].p_ecef_m - in[0].p_ant_ecef_m).norm(), 1e-4);  // the antenna, not the IMU
  EXPECT_TRUE(t[0].has_velocity);
  EXPECT_THROW(read_positions(f), InputError);
}

TEST(TruthBadInput, EveryKind) {
  const auto dir = test::temp_dir("truth_bad").string();
  std::vector<TruthPoint> in(2);
  in[0].time = GpsTime::from_week_tow(2190, 100.0);
  in[1].time = GpsTime::from_week_tow(2190, 101.0);
  for (auto& p : in)
    p.p_imu_ecef_m = p.p_ant_ecef_m = ecef_from_llh(Llh{48, 11, 500});
  std::ostringstream os;
  write_truth_csv(os, in);
  const std::string good = os.str();
  const std::string hdr = good.substr(0, good.find('\n') + 1);
  const std::string l1 = good.substr(hdr.size(), good.find('\n', hdr.size()) + 1 - hdr.size());
  const std::string l2 = good.substr(hdr.size() + l1.size());
  expect_input_error([&] { read_truth_csv(write_file(dir, "a.csv", hdr)); }, 0, "no data lines");
  expect_input_error([&] { read_truth_csv(write_file(dir, "b.csv", l1 + l2)); }, 1,
                     "missing header");
  expect_input_error(
      [&] { read_truth_csv(write_file(dir, "b2.csv", "gps_week,gps_tow_s\n1,2\n")); }, 1,
      "missing column 'imu_x_m'");
  expect_input_error([&] { read_truth_csv(write_file(dir, "c.csv", hdr + l2 + l1)); }, 3,
                     "does not increase");
  expect_input_error([&] { read_truth_csv(write_file(dir, "d.csv", hdr + l1 + "2190,102,1\n")); },
                     3, "columns, found");
  std::string bad = l1;
  bad.replace(bad.find(",48.0"), 5, ",47.0");  // latitude column disagrees with ECEF
  expect_input_error([&] { read_truth_csv(write_file(dir, "e.csv", hdr + bad)); }, 2, "disagree");
  std::string nan = l1;
  nan.replace(nan.find(',', 10), 1, ",nan");
  expect_input_error([&] { read_truth_csv(write_file(dir, "f.csv", hdr + nan)); }, 2, "");
  expect_input_error([&] { read_truth_csv(write_file(dir, "g.csv", "")); }, 0, "empty file");
  EXPECT_FALSE(is_truth_csv_header(l1));  // a data line
  EXPECT_TRUE(is_truth_csv_header(truth_csv_header()));
}

TEST(TrajectoryBadInput, EveryKind) {
  const auto dir = test::temp_dir("traj_bad").string();
  std::ostringstream os;
  write_trajectory_csv(os, sample_trajectory());
  const std::string s = os.str();
  const size_t a = s.find('\n') + 1, b = s.find('\n', a) + 1, c = s.find('\n', b) + 1;
  const std::string hdr = s.substr(0, a), l1 = s.substr(a, b - a), l2 = s.substr(b, c - b);
  expect_input_error([&] { read_trajectory(write_file(dir, "a.csv", hdr)); }, 0, "no data lines");
  expect_input_error([&] { read_trajectory(write_file(dir, "b.csv", hdr + l2 + l1)); }, 3,
                     "does not increase");
  auto blank_field = [](const std::string& line, size_t k) {  // empties the k-th field
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');)
      f.push_back(x);
    f[k].clear();
    std::string r;
    for (size_t i = 0; i < f.size(); ++i)
      r += (i ? "," : "") + f[i];
    return r;
  };
  const std::string partial = blank_field(l1, 8);  // vx_m_s empty, vy/vz present
  expect_input_error([&] { read_trajectory(write_file(dir, "c.csv", hdr + partial)); }, 2,
                     "some fields are empty");
  std::string letters = l1;
  letters.replace(letters.find(',') + 1, 1, "x");
  expect_input_error([&] { read_trajectory(write_file(dir, "d.csv", hdr + letters)); }, 2,
                     "gps_tow_s");
  expect_input_error([&] { read_trajectory(write_file(dir, "e.csv", hdr + l1 + "1,2\n")); }, 3,
                     "columns, found");
  expect_input_error(
      [&] { read_trajectory(write_file(dir, "f.csv", "gps_s,x_m,y_m,z_m\n1,2,3,4\n")); }, 2,
      "far from the ellipsoid");  // plain CSV is read now; (2, 3, 4) m is no position
  expect_input_error([&] { read_trajectory(write_file(dir, "g.csv", "hello world\n")); }, 1,
                     "missing header");
}

TEST(Trajectory, WriterFailsOnUnwritablePath) {
  EXPECT_THROW(write_trajectory_csv("/nonexistent_dir/x.csv", {}), InputError);
  EXPECT_THROW(write_trajectory_pos("/nonexistent_dir/x.pos", {}), InputError);
  EXPECT_THROW(write_truth_csv("/nonexistent_dir/t.csv", {}), InputError);
}

}  // namespace
}  // namespace plnav
