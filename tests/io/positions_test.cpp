// read_positions on hand-written files of every format, the RTKLIB covariance convention
// against a hand computation, and the real RTKLIB .pos files in ../shared/data.

#include <cmath>

#include <gtest/gtest.h>

#include "io/io_test_util.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

using test::expect_input_error;
using test::write_file;

const char* kLsHeader =
    "gps_week,gps_tow_s,x_m,y_m,z_m,lat_deg,lon_deg,h_m,cxx,cyy,czz,cxy,cxz,cyz,clock_m,n_sat,"
    "n_pl,gdop,pdop,hdop,vdop,status\n";

TEST(Positions, LsCsvSkipsFailedEpochsAndCountsThem) {
  const auto dir = test::temp_dir("pos_ls").string();
  const auto f = write_file(dir, "ls.csv",
                            std::string(kLsHeader) +
                                "2320,100.0,4000000,1000000,4850090,49.821642799,14.036243468,99."
                                "9199,4,9,16,1,0.5,-2,3,4,0,"
                                "3,2.5,1.5,2,ok\n"
                                "2320,101.0,nan,nan,nan,,,,,,,,,,,3,0,,,,,too_few_signals\n"
                                "2320,102.0,4000001,1000000,4850090,49.821636135,14.036240098,100."
                                "5458,4,9,16,1,0.5,-2,3,4,0,"
                                "3,2.5,1.5,2,ok\n");
  PositionReadReport rep;
  const auto m = read_positions(f, {}, &rep);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(rep.format, PositionFormat::kPlnavLs);
  EXPECT_EQ(rep.data_lines, 3);
  EXPECT_EQ(rep.skipped_status, 1);
  EXPECT_EQ(m[0].time.week, 2320);
  EXPECT_DOUBLE_EQ(m[1].time.tow_s, 102.0);
  EXPECT_DOUBLE_EQ(m[1].p_ecef_m.x(), 4000001.0);
  EXPECT_TRUE(m[0].has_cov);
  EXPECT_EQ(m[0].quality, 0);
  // cxx,cyy,czz,cxy,cxz,cyz = 4,9,16,1,0.5,-2
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(2, 1), -2.0);
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(0, 2), 0.5);
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(1, 0), 1.0);
}

// At lat 0, lon 0 the ENU axes are east = +Y, north = +Z, up = +X (ECEF), so the ECEF covariance
// is a permutation of the ENU one: a hand computation without rotation matrices.
// chi2_flagged rows: the one option (flagged_epochs.hpp) uses, skips or down-weights them; the
// down-weighted covariance is the file's times kFlaggedCovScale (10, exact in binary: the factor
// multiplies small integers), the evaluated std times sqrt(10).
TEST(Positions, LsCsvFlaggedRowsFollowTheOneOption) {
  const auto dir = test::temp_dir("pos_ls_status").string();
  const std::string row =
      ",4000000,1000000,4850090,49.821642799,14.036243468,99.9199,4,9,16,1,0.5,-2,3,4,0,3,2.5,1.5,"
      "2,";
  const auto f =
      write_file(dir, "ls.csv",
                 std::string(kLsHeader) + "2320,1.0" + row + "ok\n2320,2.0" + row +
                     "chi2_flagged\n2320,3.0" + row + "OK\n2320,4.0" + row + "not_converged\n");
  PositionReadReport rep;
  const auto def = read_positions(f, {}, &rep);  // default: downweight; "OK" lower-cased
  ASSERT_EQ(def.size(), 3u);
  EXPECT_EQ(rep.skipped_status, 1);
  EXPECT_EQ(rep.flagged, (FlaggedEpochCounts{1, 0, 0, 1}));
  EXPECT_DOUBLE_EQ(def[1].cov_ecef_m2(0, 0), 40.0);
  EXPECT_DOUBLE_EQ(def[1].cov_ecef_m2(2, 1), -20.0);
  EXPECT_DOUBLE_EQ(def[0].cov_ecef_m2(0, 0), 4.0);
  PositionReadOptions o;
  o.chi2_flagged = FlaggedEpochs::kSkip;
  EXPECT_EQ(read_positions(f, o, &rep).size(), 2u);
  EXPECT_EQ(rep.flagged, (FlaggedEpochCounts{1, 0, 1, 0}));
  o.chi2_flagged = FlaggedEpochs::kUse;
  const auto used = read_positions(f, o, &rep);
  ASSERT_EQ(used.size(), 3u);
  EXPECT_EQ(rep.flagged, (FlaggedEpochCounts{1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(used[1].cov_ecef_m2(0, 0), 4.0);
  // positions.sigma_h_m/sigma_u_m replace the file's covariance; a down-weighted row keeps its
  // factor 10 relative to an ok row (the summary says "covariance x 10").
  PositionReadOptions ov;
  ov.sigma_override_h_m = 1.0;
  ov.sigma_override_u_m = 2.0;
  const auto over = read_positions(f, ov, &rep);
  ASSERT_EQ(over.size(), 3u);
  EXPECT_EQ(rep.flagged, (FlaggedEpochCounts{1, 0, 0, 1}));
  EXPECT_NEAR(over[1].cov_ecef_m2.trace(), 10.0 * over[0].cov_ecef_m2.trace(), 1e-9);
  EXPECT_NEAR(over[0].cov_ecef_m2.trace(), 1.0 + 1.0 + 4.0, 1e-9);  // a rotation keeps the trace

  TrajectoryReadReport tr;
  const auto t = read_trajectory(f, &tr);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(tr.flagged, (FlaggedEpochCounts{1, 0, 0, 1}));
  EXPECT_EQ(tr.skipped_status, 1);
  EXPECT_NEAR(t[1].p_std_m.x(), t[0].p_std_m.x() * std::sqrt(10.0), 1e-12);
  EXPECT_EQ(read_trajectory(f, &tr, FlaggedEpochs::kSkip).size(), 2u);
  EXPECT_EQ(tr.flagged, (FlaggedEpochCounts{1, 0, 1, 0}));
  try {  // an option, not a file: the message names the option
    (void)parse_flagged_epochs("down", "--chi2-flagged");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--chi2-flagged: expected use, skip or downweight"),
              std::string::npos)
        << e.what();
  }
}

// positions.max_pdop: rows above the cap are skipped and counted before the chi2_flagged rule
// (a skipped row is neither used nor down-weighted), as `plnav ls --max-pdop` leaves them out.
TEST(Positions, LsCsvMaxPdopSkipsAndCounts) {
  const auto dir = test::temp_dir("pos_ls_pdop").string();
  const std::string pos =
      ",4000000,1000000,4850090,49.821642799,14.036243468,99.9199,4,9,16,1,0.5,-2,3,4,0,";
  const auto f = write_file(dir, "ls.csv",
                            std::string(kLsHeader) + "2320,1.0" + pos + "3,2.5,1.5,2,ok\n" +
                                "2320,2.0" + pos + "9,8.0,5,6,ok\n" + "2320,3.0" + pos +
                                "9,6.0,5,3,chi2_flagged\n" + "2320,4.0" + pos + "3,6.0,1.5,2,ok\n");
  PositionReadOptions o;
  o.max_pdop = 6.0;  // the cap is inclusive: 6.0 is kept, 8.0 is not
  PositionReadReport rep;
  const auto m = read_positions(f, o, &rep);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(rep.skipped_pdop, 1);
  EXPECT_EQ(rep.flagged.downweighted, 1);
  o.max_pdop = 5.0;
  EXPECT_EQ(read_positions(f, o, &rep).size(), 1u);
  EXPECT_EQ(rep.skipped_pdop, 3);
  EXPECT_EQ(rep.flagged.flagged, 0);  // the flagged row went by its PDOP first
  o.max_pdop = 0.0;                   // off
  EXPECT_EQ(read_positions(f, o, &rep).size(), 4u);
  EXPECT_EQ(rep.skipped_pdop, 0);
  o.max_pdop = -1.0;
  expect_input_error([&] { (void)read_positions(f, o); }, 0, "max PDOP must be >= 0");
  o.max_pdop = 5.0;
  const auto pos_file = write_file(dir, "a.pos",
                                   "%  GPST  latitude(deg) longitude(deg)  height(m)   Q  ns   "
                                   "sdn(m) sde(m) sdu(m) sdne(m) sdeu(m) sdun(m) age(s) ratio\n"
                                   "2024/06/24 08:20:00.000 0.0 0.0 0.0 1 10 2.0 1.0 3.0 -0.5 "
                                   "0.3 0.4 0.00 9.9\n");
  expect_input_error([&] { (void)read_positions(pos_file, o); }, 0, "needs a plnav ls CSV");
}

TEST(Positions, RtklibSdColumnsToEcefCovarianceByHand) {
  const auto dir = test::temp_dir("pos_cov").string();
  // sdn=2 sde=1 sdu=3 sdne=-0.5 sdeu=0.3 sdun=0.4  ->  c_ne=-0.25, c_eu=0.09, c_un=0.16
  const auto f = write_file(dir, "a.pos",
                            "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix)\n"
                            "%  GPST  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m) "
                            "sde(m) sdu(m) sdne(m) sdeu(m) sdun(m) age(s) ratio\n"
                            "2024/06/24 08:20:00.000 0.0 0.0 0.0 1 10 2.0 1.0 3.0 -0.5 0.3 0.4 "
                            "0.00 9.9\n");
  const auto m = read_positions(f);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].p_ecef_m.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(m[0].p_ecef_m.y(), 0.0, 1e-6);
  const Eigen::Matrix3d& c = m[0].cov_ecef_m2;
  const double tol = 1e-9;           // rounding of the rotation only
  EXPECT_NEAR(c(0, 0), 9.0, tol);    // xx = uu = 3^2
  EXPECT_NEAR(c(1, 1), 1.0, tol);    // yy = ee = 1^2
  EXPECT_NEAR(c(2, 2), 4.0, tol);    // zz = nn = 2^2
  EXPECT_NEAR(c(0, 1), 0.09, tol);   // xy = ue = sign(0.3)*0.3^2
  EXPECT_NEAR(c(1, 2), -0.25, tol);  // yz = en = sign(-0.5)*0.5^2
  EXPECT_NEAR(c(0, 2), 0.16, tol);   // xz = un = 0.4^2
  EXPECT_NEAR(c(2, 1), c(1, 2), 0.0);
  EXPECT_EQ(m[0].quality, 1);
  // GPST calendar to week/tow: 2024-06-24 is Monday of GPS week 2320 -> tow 86400 + 30000.
  EXPECT_EQ(m[0].time.week, 2320);
  EXPECT_DOUBLE_EQ(m[0].time.tow_s, 116400.0);
}

TEST(Positions, RtklibSdToCovEnuInvertsSqvar) {
  const Eigen::Matrix3d c = rtklib_sd_to_cov_enu(2.0, 1.0, 3.0, -0.5, 0.3, 0.4);
  EXPECT_DOUBLE_EQ(c(0, 0), 1.0);    // ee
  EXPECT_DOUBLE_EQ(c(1, 1), 4.0);    // nn
  EXPECT_DOUBLE_EQ(c(1, 0), -0.25);  // en
  EXPECT_DOUBLE_EQ(c(2, 0), 0.09);   // ue
  EXPECT_DOUBLE_EQ(c(2, 1), 0.16);   // un
}

TEST(Positions, RtklibXyzFormWithWeekTowTime) {
  const auto dir = test::temp_dir("pos_xyz").string();
  const auto f = write_file(dir, "x.pos",
                            "%  GPST          x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   "
                            "sdx(m)   sdy(m)   sdz(m)  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n"
                            "2320 116400.500 -3976219.5 3382372.6 3652513.3 5 8 1.0 2.0 3.0 "
                            "-0.5 0.6 0.7 0.0 0.0\n");
  const auto m = read_positions(f);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].time.tow_s, 116400.5);
  EXPECT_DOUBLE_EQ(m[0].p_ecef_m.z(), 3652513.3);
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(0, 1), -0.25);  // sdxy
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(1, 2), 0.36);   // sdyz
  EXPECT_DOUBLE_EQ(m[0].cov_ecef_m2(2, 0), 0.49);   // sdzx
  EXPECT_EQ(m[0].quality, 5);
}

TEST(Positions, PlainCsvWithLlhAndSigmas) {
  const auto dir = test::temp_dir("pos_plain").string();
  const auto f = write_file(dir, "p.csv",
                            "# a comment\n"
                            "gps_s,lat_deg,lon_deg,h_m,sigma_e_m,sigma_n_m,sigma_u_m\n"
                            "1403000000.0,0,90,10,1,2,3\n"
                            "1403000001.0,0,90,10,,,\n");
  PositionReadReport rep;
  const auto m = read_positions(f, {}, &rep);
  EXPECT_EQ(rep.format, PositionFormat::kPlainCsv);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0].time.seconds(), 1403000000.0, 1e-6);
  // lat 0, lon 90: east = -X, north = +Z, up = +Y.
  EXPECT_NEAR(m[0].p_ecef_m.y(), 6378147.0, 1e-6);
  EXPECT_NEAR(m[0].cov_ecef_m2(0, 0), 1.0, 1e-9);
  EXPECT_NEAR(m[0].cov_ecef_m2(1, 1), 9.0, 1e-9);
  EXPECT_NEAR(m[0].cov_ecef_m2(2, 2), 4.0, 1e-9);
  EXPECT_TRUE(m[0].has_cov);
  EXPECT_FALSE(m[1].has_cov);
}

TEST(Positions, QualityFilterAndSigmaOverride) {
  const auto dir = test::temp_dir("pos_q").string();
  const auto f = write_file(dir, "q.csv",
                            "week,tow,x_m,y_m,z_m,quality\n"
                            "2000,1,6378137,0,0,1\n2000,2,6378137,0,0,2\n2000,3,6378137,0,0,5\n");
  PositionReadOptions o;
  o.keep_quality = {1, 2};
  o.skip_quality = {2};
  o.sigma_override_h_m = 0.5;
  o.sigma_override_u_m = 2.0;
  PositionReadReport rep;
  const auto m = read_positions(f, o, &rep);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(rep.skipped_quality, 2);
  EXPECT_EQ(m[0].quality, 1);
  EXPECT_TRUE(m[0].has_cov);
  EXPECT_NEAR(m[0].cov_ecef_m2(0, 0), 4.0, 1e-9);   // up = +X at lat 0 lon 0
  EXPECT_NEAR(m[0].cov_ecef_m2(1, 1), 0.25, 1e-9);  // east
}

TEST(Positions, SigmaScaleMultipliesCovariance) {
  const auto dir = test::temp_dir("pos_scale").string();
  const auto f = write_file(dir, "s.csv", "gps_s,x_m,y_m,z_m,sigma_m\n100,6378137,0,0,1.5\n");
  PositionReadOptions o;
  o.sigma_scale = 2.0;
  const auto m = read_positions(f, o);
  EXPECT_NEAR(m[0].cov_ecef_m2(2, 2), 9.0, 1e-9);  // (2 * 1.5)^2
}

TEST(Positions, RealMatrtklibStaticMeanMatchesReference) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  PositionReadReport rep;
  const auto m = read_positions((dir / "rover_rtk.pos").string(), {}, &rep);
  ASSERT_EQ(m.size(), 301u);
  EXPECT_EQ(rep.format, PositionFormat::kRtklibPos);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : m) {
    mean += x.p_ecef_m;
    EXPECT_EQ(x.quality, 1);
    ASSERT_TRUE(x.has_cov);
  }
  mean /= static_cast<double>(m.size());
  // rover_position.txt is that mean rounded to 1e-8 deg (<= 0.6 mm) and 1e-4 m (DATA.md).
  const Eigen::Vector3d ref = ecef_from_llh(Llh{35.13469901, 136.97757549, 104.8626});
  EXPECT_LT((EnuFrame(ref).enu_from_ecef(mean)).head<2>().norm(), 1e-3);
  EXPECT_LT(std::abs(EnuFrame(ref).enu_from_ecef(mean).z()), 2e-4);
  // The first epoch's sd columns: sdn=sde=0.0024, sdu=0.0069 m; rotation keeps them.
  const Eigen::Matrix3d c_enu = cov_enu_from_ecef(m[0].cov_ecef_m2, m[0].p_ecef_m);
  EXPECT_NEAR(std::sqrt(c_enu(1, 1)), 0.0024, 1e-9);
  EXPECT_NEAR(std::sqrt(c_enu(2, 2)), 0.0069, 1e-9);
  EXPECT_NEAR(c_enu(0, 1), 0.0008 * 0.0008, 1e-12);
  EXPECT_NEAR(c_enu(2, 1), -0.0024 * 0.0024, 1e-12);  // sdun = -0.0024
  EXPECT_EQ(m.front().time.week, 2320);
  EXPECT_DOUBLE_EQ(m.front().time.tow_s, 116400.0);
  EXPECT_DOUBLE_EQ(m.back().time.tow_s, 116700.0);
}

TEST(Positions, RealWalkFixedOnly) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  const std::string f = (dir / "walk_0827" / "gnss_1730_sf.pos").string();
  EXPECT_EQ(read_positions(f).size(), 536u);
  PositionReadOptions o;
  o.keep_quality = {1};
  PositionReadReport rep;
  EXPECT_EQ(read_positions(f, o, &rep).size(), 349u);  // DATA.md: 349 fixed / 187 float
  EXPECT_EQ(rep.skipped_quality, 187);
}

// ---- bad input: every kind gives an InputError naming file and line ----

TEST(PositionsBadInput, EmptyFileAndMissingFile) {
  const auto dir = test::temp_dir("pos_bad_empty").string();
  expect_input_error([&] { read_positions(write_file(dir, "e.csv", "")); }, 0, "empty file");
  expect_input_error([&] { read_positions(write_file(dir, "w.csv", "  \n\n")); }, 0, "empty");
  expect_input_error([&] { read_positions(dir + "/absent.pos"); }, 0, "cannot open");
}

TEST(PositionsBadInput, MissingHeader) {
  const auto dir = test::temp_dir("pos_bad_hdr").string();
  expect_input_error([&] { read_positions(write_file(dir, "a.csv", "1,2,3,4\n5,6,7,8\n")); }, 1,
                     "missing header");
  expect_input_error([&] { read_positions(write_file(dir, "b.csv", std::string(kLsHeader))); }, 0,
                     "no data lines");
}

TEST(PositionsBadInput, LsCsvWrongColumnsLettersNanUnsorted) {
  const auto dir = test::temp_dir("pos_bad_ls").string();
  const std::string ok =
      "2320,100.0,4000000,1000000,4850090,49.821642799,14.036243468,99.9199,4,9,16,1,0.5,-2,3,4,0,"
      "3,2.5,1.5,2,ok\n";
  expect_input_error(
      [&] { read_positions(write_file(dir, "c.csv", kLsHeader + ok + "2320,101.0,1,2\n")); }, 3,
      "expected 22 comma-separated columns, found 4");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "l.csv",
            kLsHeader + std::string("2320,100.0,4000000,1000000,48OOOOO,0,0,0,4,9,16,1,0.5,-2,3,"
                                    "4,0,3,2.5,1.5,2,ok\n")));
      },
      2, "z_m");
  expect_input_error(
      [&] {
        read_positions(
            write_file(dir, "n.csv",
                       kLsHeader + std::string("2320,100.0,nan,1000000,4850090,49.821642799,14."
                                               "036243468,99.9199,4,9,16,1,0.5,-2,3,4,0,"
                                               "3,2.5,1.5,2,ok\n")));
      },
      2, "not a finite number");
  expect_input_error(
      [&] {
        std::string late = ok;
        late.replace(5, 5, "099.0");
        read_positions(write_file(dir, "u.csv", kLsHeader + ok + late));
      },
      3, "does not increase");
  expect_input_error([&] { read_positions(write_file(dir, "d.csv", kLsHeader + ok + ok)); }, 3,
                     "does not increase");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "neg.csv",
            kLsHeader +
                std::string("2320,100.0,4000000,1000000,4850090,"
                            "49.821642799,14.036243468,99.9199,-4,9,16,1,0.5,-2,3,4,0,3,2.5,1.5,2,"
                            "ok\n")));
      },
      2, "positive definite");
}

TEST(PositionsBadInput, RtklibPosBadLines) {
  const auto dir = test::temp_dir("pos_bad_rtk").string();
  const std::string hdr =
      "%  GPST  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m) sde(m) sdu(m) sdne(m) "
      "sdeu(m) sdun(m) age(s) ratio\n";
  const std::string l1 = "2024/06/24 08:20:00.000 35.1 136.9 100.0 1 10 0.1 0.1 0.2 0 0 0 0 0\n";
  const std::string l2 = "2024/06/24 08:20:01.000 35.1 136.9 100.0 1 10 0.1 0.1 0.2 0 0 0 0 0\n";
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "a.pos", hdr + l1 + "2024/06/24 08:20:02.000 35.1 136.9\n"));
      },
      3, "fields");
  expect_input_error([&] { read_positions(write_file(dir, "b.pos", hdr + l2 + l1)); }, 3,
                     "does not increase");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "c.pos",
            hdr + "2024/06/24 08:20:00.000 35.1 13x.9 100.0 1 10 0.1 0.1 0.2 0 0 0 0 0\n"));
      },
      2, "not a finite number");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "d.pos",
            hdr + "2024/06/24 08:20:00.000 35.1 nan 100.0 1 10 0.1 0.1 0.2 0 0 0 0 0\n"));
      },
      2, "not a finite number");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "e.pos",
            hdr + "2024/13/24 08:20:00.000 35.1 136.9 100.0 1 10 0.1 0.1 0.2 0 0 0 0 0\n"));
      },
      2, "bad GPST time");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "f.pos",
            hdr + "2024/06/24 08:20:00.000 35.1 136.9 100.0 1 10 0.1 0.1 0.2 0.5 0 0 0 0\n"));
      },
      2, "positive definite");  // |c_ne| = 0.25 > sqrt(0.01*0.01)
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "g.pos", "%  JST  latitude(deg) longitude(deg) height(m) Q ns sdn(m)\n" + l1));
      },
      1, "GPST or UTC");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "h.pos",
            hdr + "2024/06/24 08:20:00.000 35.1 136.9 100.0 1.5 10 0.1 0.1 0.2 0 0 0 0 0\n"));
      },
      2, "quality");
  expect_input_error([&] { read_positions(write_file(dir, "i.pos", hdr)); }, 0, "no data lines");
}

TEST(PositionsBadInput, PlainCsvBadSigmasAndColumns) {
  const auto dir = test::temp_dir("pos_bad_plain").string();
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "a.csv", "gps_s,x_m,y_m,z_m,sigma_m\n1,6378137,0,0,0\n"));
      },
      2, "positive definite");
  expect_input_error(
      [&] {
        read_positions(write_file(
            dir, "b.csv", "gps_s,x_m,y_m,z_m,sigma_e_m,sigma_n_m,sigma_u_m\n1,6378137,0,0,1,,2\n"));
      },
      2, "some fields are empty");
  expect_input_error([&] { read_positions(write_file(dir, "c.csv", "gps_s,east,north\n1,2,3\n")); },
                     1, "position columns");
  expect_input_error(
      [&] {
        read_positions(write_file(dir, "d.csv", "week,tow,x_m,y_m,z_m\n2000,604800,1,2,3\n"));
      },
      2, "time of week");
  expect_input_error(
      [&] { read_positions(write_file(dir, "e.csv", "week,tow,x_m,y_m,z_m\n2000.5,10,1,2,3\n")); },
      2, "GPS week");
  expect_input_error(
      [&] { read_positions(write_file(dir, "f.csv", "gps_s,x_m,x_m,z_m\n1,2,3,4\n")); }, 1,
      "duplicate column");
}

TEST(PositionsBadInput, BadOptions) {
  const auto dir = test::temp_dir("pos_bad_opt").string();
  const auto f = write_file(dir, "a.csv", "gps_s,x_m,y_m,z_m\n1,6378137,0,0\n");
  PositionReadOptions o;
  o.sigma_scale = 0.0;
  EXPECT_THROW(read_positions(f, o), InputError);
  o = {};
  o.sigma_override_h_m = 1.0;
  EXPECT_THROW(read_positions(f, o), InputError);
  o = {};
  o.format = PositionFormat::kRtklibPos;
  EXPECT_THROW(read_positions(f, o), InputError);
}

}  // namespace
}  // namespace plnav
