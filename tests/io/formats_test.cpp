// The position formats users have (issue 8 item 4) and the plausibility of their rows (issue 9):
// RTKLIB .pos written by rnx2rtkp in GPST and UTC, local ENU/NED CSV with an origin, tab
// separated plain files, round trips through plnav's writers, and the rows that used to become
// a trajectory 1e9 m away.

#include <cmath>
#include <filesystem>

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

std::string data_file(const std::string& name) {
  return (std::filesystem::path(PLNAV_SOURCE_DIR) / "tests" / "data" / "io" / name).string();
}

// Station 0759's GSI coordinates (../shared/data/rtklib_gsi_0759_3040/DATA.md).
const Eigen::Vector3d kStation0759(-3976219.5082, 3382372.5671, 3652512.9849);

// rnx2rtkp wrote the same 10 single-point solutions of station 0759 four times
// (tests/data/io/README.md): GPST calendar, GPST week/tow, UTC calendar, ECEF xyz.
TEST(RnxToRtkpPos, GpstUtcAndXyzFilesGiveTheSameFixes) {
  PositionReadReport rep;
  const auto gpst = read_positions(data_file("spp_gpst.pos"), {}, &rep);
  ASSERT_EQ(gpst.size(), 10u);
  EXPECT_EQ(rep.format, PositionFormat::kRtklibPos);
  const auto weektow = read_positions(data_file("spp_gpst_weektow.pos"));
  const auto utc = read_positions(data_file("spp_utc.pos"));
  const auto xyz = read_positions(data_file("spp_xyz.pos"));
  ASSERT_EQ(weektow.size(), gpst.size());
  ASSERT_EQ(utc.size(), gpst.size());
  ASSERT_EQ(xyz.size(), gpst.size());
  // First epoch 2005/04/02 00:00:00 GPST = 2005/04/01 23:59:47 UTC (GPS - UTC = 13 s in 2005).
  EXPECT_EQ(gpst[0].time.week, 1316);
  EXPECT_DOUBLE_EQ(gpst[0].time.tow_s, 518400.0);
  for (size_t k = 0; k < gpst.size(); ++k) {
    EXPECT_NEAR(utc[k].time - gpst[k].time, 0.0, 1e-9) << k;
    EXPECT_NEAR(weektow[k].time - gpst[k].time, 0.0, 1e-9) << k;
    // Same solution: llh written with 1e-9 deg (0.1 mm) and 1e-4 m, xyz with 1e-4 m.
    EXPECT_LT((utc[k].p_ecef_m - gpst[k].p_ecef_m).norm(), 1e-9) << k;
    EXPECT_LT((xyz[k].p_ecef_m - gpst[k].p_ecef_m).norm(), 1e-3) << k;
    EXPECT_EQ(gpst[k].quality, 5);
    ASSERT_TRUE(gpst[k].has_cov);
    // The ENU and the ECEF covariance RTKLIB wrote are the same matrix in two frames, to the
    // 4-decimal rounding of the sigma columns (1e-4 m on ~5 m sigmas: 1e-3 relative, 0.1 m^2).
    EXPECT_LT((xyz[k].cov_ecef_m2 - gpst[k].cov_ecef_m2).cwiseAbs().maxCoeff(), 0.1) << k;
  }
  // Broadcast-ephemeris single point positioning with sdu ~ 12.7 m: within 30 m (~2.5 sigma
  // up) of the surveyed station.
  for (const auto& m : gpst)
    EXPECT_LT((m.p_ecef_m - kStation0759).norm(), 30.0);
}

TEST(RnxToRtkpPos, QualityFilterCountsDroppedRows) {
  PositionReadOptions o;
  o.keep_quality = {1, 2};  // fixed and float only: rnx2rtkp -p 0 gave single (Q = 5) rows
  PositionReadReport rep;
  EXPECT_TRUE(read_positions(data_file("spp_gpst.pos"), o, &rep).empty());
  EXPECT_EQ(rep.skipped_quality, 10);
  o.keep_quality = {5};
  EXPECT_EQ(read_positions(data_file("spp_gpst.pos"), o, &rep).size(), 10u);
}

TEST(GpsMinusUtc, LeapSecondTable) {
  EXPECT_EQ(gps_minus_utc_s(GpsTime::from_calendar({1981, 6, 30, 23, 59, 59})), 0.0);
  EXPECT_EQ(gps_minus_utc_s(GpsTime::from_calendar({2005, 4, 1, 23, 59, 47})), 13.0);
  EXPECT_EQ(gps_minus_utc_s(GpsTime::from_calendar({2016, 12, 31, 23, 59, 59})), 17.0);
  EXPECT_EQ(gps_minus_utc_s(GpsTime::from_calendar({2025, 8, 28, 0, 0, 0})), 18.0);
}

// At lat 0, lon 0 on the ellipsoid (ECEF (a, 0, 0)) east = +Y, north = +Z, up = +X: the ECEF
// position of a local offset is known without rotation matrices.
TEST(LocalCsv, EnuAndNedColumnsWithAnOrigin) {
  const auto dir = test::temp_dir("io_local").string();
  const double a = 6378137.0;
  const std::string enu = write_file(dir, "enu.csv",
                                     "gps_s,e_m,n_m,u_m,sigma_h_m,sigma_u_m\n"
                                     "1000,100,200,10,0.5,1\n"
                                     "1001,-50,0,-3,0.5,1\n");
  const std::string ned = write_file(dir, "ned.csv",
                                     "gps_s\tn_m\te_m\td_m\n"  // tab-separated
                                     "1000\t200\t100\t-10\n"
                                     "1001\t0\t-50\t3\n");
  PositionReadOptions o;
  o.local_origin = Llh{0.0, 0.0, 0.0};
  const auto me = read_positions(enu, o);
  const auto mn = read_positions(ned, o);
  ASSERT_EQ(me.size(), 2u);
  ASSERT_EQ(mn.size(), 2u);
  EXPECT_LT((me[0].p_ecef_m - Eigen::Vector3d(a + 10, 100, 200)).norm(), 1e-6);
  EXPECT_LT((me[1].p_ecef_m - Eigen::Vector3d(a - 3, -50, 0)).norm(), 1e-6);
  EXPECT_LT((mn[0].p_ecef_m - me[0].p_ecef_m).norm(), 1e-6);
  EXPECT_LT((mn[1].p_ecef_m - me[1].p_ecef_m).norm(), 1e-6);
  // sigma_h 0.5 -> east (= Y) and north (= Z) variances 0.25, up (= X) 1.
  EXPECT_NEAR(me[0].cov_ecef_m2(1, 1), 0.25, 1e-6);
  EXPECT_NEAR(me[0].cov_ecef_m2(0, 0), 1.0, 1e-6);
  EXPECT_FALSE(mn[0].has_cov);
  expect_input_error([&] { read_positions(enu); }, 1, "origin");
  o.local_origin = Llh{0.0, 0.0, -5000.0};  // an origin 5 km below the ellipsoid
  expect_input_error([&] { read_positions(enu, o); }, 1, "ellipsoid");
}

// Round trips through plnav's own writers: a trajectory written as .pos and as CSV reads back
// as positions with the written precision (1e-9 deg ~ 0.1 mm, 1e-4 m).
TEST(RoundTrip, TrajectoryPosAndCsvReadBackAsPositions) {
  const auto dir = test::temp_dir("io_roundtrip").string();
  std::vector<TrajectoryPoint> tr(3);
  for (int k = 0; k < 3; ++k) {
    tr[k].time = GpsTime::from_week_tow(2300, 100.0 + k);
    tr[k].p_ecef_m = kStation0759 + Eigen::Vector3d(k * 1.5, -k * 0.7, k * 0.2);
    tr[k].p_std_m = Eigen::Vector3d(0.3, 0.4, 0.9);
    tr[k].has_std = true;
  }
  const std::string pos = (std::filesystem::path(dir) / "t.pos").string();
  const std::string csv = (std::filesystem::path(dir) / "t.csv").string();
  write_trajectory_pos(pos, tr);
  write_trajectory_csv(csv, tr);
  for (const std::string& f : {pos, csv}) {
    const auto m = read_positions(f);
    ASSERT_EQ(m.size(), 3u) << f;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m[k].time - tr[k].time, 0.0, 1e-3) << f;
      EXPECT_LT((m[k].p_ecef_m - tr[k].p_ecef_m).norm(), 1e-3) << f;
      const Eigen::Vector3d sd =
          cov_enu_from_ecef(m[k].cov_ecef_m2, m[k].p_ecef_m).diagonal().cwiseSqrt();
      EXPECT_LT((sd - tr[k].p_std_m).norm(), 1e-3) << f;
    }
  }
}

// These rows used to be fused into a trajectory 1e9 m away; now each is refused at its line.
TEST(Plausibility, PositionsFarFromTheEllipsoid) {
  const auto dir = test::temp_dir("io_plaus").string();
  const std::string hdr = "gps_s,x_m,y_m,z_m,sigma_m\n";
  const std::string ok = "100,-3976219.5,3382372.6,3652513.0,1\n";
  expect_input_error(
      [&] { read_positions(write_file(dir, "y.csv", hdr + ok + "101,-3976219.5,-1e10,0,1\n")); }, 3,
      "far from the ellipsoid");
  expect_input_error([&] { read_positions(write_file(dir, "z.csv", hdr + "100,0,0,0,1\n")); }, 2,
                     "far from the ellipsoid");
  expect_input_error(
      [&] { read_positions(write_file(dir, "w.csv", hdr + ok + "101,4294967296,0,0,1\n")); }, 3,
      "far from the ellipsoid");
  // 60 km up: near the Earth, above the 50 km limit.
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "h.csv", "gps_s,lat_deg,lon_deg,h_m\n100,35,139,60000\n"));
      },
      2, "60000 m from the ellipsoid");
  // Sigmas outside 1e-4 .. 1e4 m.
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "s.csv", hdr + "100,-3976219.5,3382372.6,3652513.0,1e5\n"));
      },
      2, "position sigma");
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "t.csv", hdr + "100,-3976219.5,3382372.6,3652513.0,1e-6\n"));
      },
      2, "position sigma");
  // A .pos row in metres where degrees belong (lat 3652513): out of range.
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "p.pos",
                                  "%  GPST  latitude(deg) longitude(deg)  height(m)   Q  ns   "
                                  "sdn(m) sde(m) sdu(m) sdne(m) sdeu(m) sdun(m)\n"
                                  "2320 100.0 35.1 139.6 -20000 5 7 1 1 1 0 0 0\n"));
      },
      2, "ellipsoid");
}

// The plnav ls CSV has x/y/z and lat/lon/h: swapped x_m and lon_deg columns went unnoticed.
TEST(Plausibility, LsCsvXyzMustAgreeWithLatLonH) {
  const auto dir = test::temp_dir("io_ls_swap").string();
  const std::string hdr =
      "gps_week,gps_tow_s,x_m,y_m,z_m,lat_deg,lon_deg,h_m,cxx,cyy,czz,cxy,cxz,cyz,clock_m,n_sat,"
      "n_pl,gdop,pdop,hdop,vdop,status\n";
  const Llh llh = llh_from_ecef(kStation0759);
  auto row = [&](double tow, const std::string& x, const std::string& lon) {
    return fmt::format(
        "2300,{},{},{:.4f},{:.4f},{:.9f},{},{:.4f},4,9,16,1,0.5,-2,3,8,0,2,1.8,1,"
        "1.5,ok\n",
        tow, x, kStation0759.y(), kStation0759.z(), llh.lat_deg, lon, llh.h_m);
  };
  const std::string x = fmt::format("{:.4f}", kStation0759.x());
  const std::string lon = fmt::format("{:.9f}", llh.lon_deg);
  EXPECT_EQ(read_positions(write_file(dir, "ok.csv", hdr + row(1, x, lon))).size(), 1u);
  // The header names swapped: the numbers of x_m and lon_deg trade places.
  std::string swapped_hdr = hdr;
  swapped_hdr.replace(swapped_hdr.find("x_m"), 3, "LON");
  swapped_hdr.replace(swapped_hdr.find("lon_deg"), 7, "x_m");
  swapped_hdr.replace(swapped_hdr.find("LON"), 3, "lon_deg");
  expect_input_error(
      [&] { read_positions(write_file(dir, "sw.csv", swapped_hdr + row(1, x, lon))); }, 2,
      "ellipsoid");  // x = 139.6 m: far from the ellipsoid, caught first
  // A 10 m edit of x only: near the ellipsoid, caught by the cross-check.
  const std::string x10 = fmt::format("{:.4f}", kStation0759.x() + 10.0);
  expect_input_error(
      [&] { read_positions(write_file(dir, "ed.csv", hdr + row(1, x, lon) + row(2, x10, lon))); },
      3, "disagree by 10");
}

// Every position example of examples/own_data describes the same 5 epochs (README there): each
// file reads and gives the same points (to the written decimals: 1e-4 m, 1e-9 deg ~ 0.1 mm).
TEST(OwnDataExamples, EveryPositionFormatGivesTheSamePoints) {
  auto ex = [](const std::string& n) {
    return (std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "own_data" / n).string();
  };
  PositionReadOptions o;
  o.local_origin = Llh{48.08, 11.638, 540.0};
  PositionReadReport rep;
  const auto ls = read_positions(ex("positions_plnav_ls.csv"), o, &rep);
  ASSERT_EQ(ls.size(), 5u);
  EXPECT_EQ(rep.skipped_status, 1);
  for (const char* f :
       {"positions_ecef.csv", "positions_llh.csv", "positions_enu.csv", "positions_ned.tsv"}) {
    const auto m = read_positions(ex(f), o);
    ASSERT_EQ(m.size(), 5u) << f;
    for (size_t k = 0; k < 5; ++k) {
      EXPECT_NEAR(m[k].time - ls[k].time, 0.0, 1e-6) << f;
      EXPECT_LT((m[k].p_ecef_m - ls[k].p_ecef_m).norm(), 1e-3) << f;
    }
  }
  // The headerless indoor-system layout (x north, y east, z up, Unix UTC; docs/io.md "Column
  // map"): the same points at the same GPS times.
  PositionReadOptions v = o;
  v.layout.frame = PositionFrame::kEnu;
  v.layout.time = PositionTimeScale::kUnixUtc;
  v.layout.columns = PositionColumns{0, -1, {2, 1, 3}, {-1, -1, -1}};
  const auto vlp = read_positions(ex("positions_vlp_unix.txt"), v);
  ASSERT_EQ(vlp.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(vlp[k].time - ls[k].time, 0.0, 1e-6);
    EXPECT_LT((vlp[k].p_ecef_m - ls[k].p_ecef_m).norm(), 1e-3);
  }
  const auto enu =
      read_trajectory(ex("positions_enu.csv"),
                      TrajectoryReadOptions{FlaggedEpochs::kSkip, o.local_origin, false, {}});
  ASSERT_EQ(enu.size(), 5u);
  EXPECT_TRUE(enu[0].has_attitude);
  EXPECT_DOUBLE_EQ(enu[0].rpy_deg.z(), 76.0);
  EXPECT_EQ(read_positions(ex("positions_rtklib_utc.pos")).size(), 10u);
  EXPECT_EQ(read_positions(ex("positions_rtklib_xyz.pos")).size(), 10u);
}

}  // namespace
}  // namespace plnav
