#include "plnav/imu/imu_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "imu_test_scenario.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/imu/imu_model.hpp"

namespace plnav {
namespace {

std::string write_file(const std::string& test, const std::string& text) {
  const auto p = test::temp_dir("imu_io_" + test) / "imu.txt";
  std::ofstream(p) << text;
  return p.string();
}

TEST(ImuIo, MountingRotationConvention) {
  // Identity, and the worked cases of the header / docs.
  EXPECT_LT((rot_body_from_sensor(0, 0, 0) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  const Eigen::Matrix3d R = rot_body_from_sensor(180, 0, -90);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);  // left
  EXPECT_LT((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);  // back
  EXPECT_LT((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);  // up
  // Z-Y-X order: pitch 90 then yaw 90 is not yaw then pitch. Yaw 90: sensor x = body right.
  EXPECT_LT(
      (rot_body_from_sensor(0, 0, 90) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
      1e-15);
  // Pitch 90 (nose up): sensor x = body up = -z.
  EXPECT_LT(
      (rot_body_from_sensor(0, 90, 0) * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm(),
      1e-15);
  const Eigen::Matrix3d M = rot_body_from_sensor(10, 20, 30);
  EXPECT_LT((M * M.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(ImuIo, CsvWriteReadRoundTripIsExact) {
  const Trajectory tr = test::scenario_drive();
  const auto imu = exact_imu_samples(tr, tr.start_time_s(), tr.start_time_s() + 2.0, 200.0);
  const std::string f = (test::temp_dir("imu_io_roundtrip") / "imu.csv").string();
  write_imu_csv(f, imu);
  const ImuSamples back = read_imu_csv(f);
  ASSERT_EQ(back.samples.size(), imu.size());
  EXPECT_EQ(back.report.header_lines, 1);
  EXPECT_TRUE(back.report.gaps.empty());
  for (size_t k = 0; k < imu.size(); ++k) {
    ASSERT_EQ(back.samples[k].t_s, imu[k].t_s);
    ASSERT_EQ(back.samples[k].gyro_rad_s, imu[k].gyro_rad_s);
    ASSERT_EQ(back.samples[k].accel_m_s2, imu[k].accel_m_s2);
  }
}

TEST(ImuIo, CsvOptionsUnitsOffsetRotationAndGaps) {
  const std::string f = write_file("opts",
                                   "# comment\n"
                                   "100.0 1 0 0 0 0 1 x\n"  // 8 columns; last one unused...
                                   "100.01 0 2 0 0 1 0 x\n");
  ImuTableOptions o;
  o.separator = Separator::kSpace;
  o.column_count = 7;
  // Letters in the 8th column: rejected even if unused, and column count differs.
  EXPECT_THROW(read_imu_csv(f, o), InputError);
  const std::string g = write_file("opts2",
                                   "t gx gy gz ax ay az\n"
                                   "100.0   1 0 0   0 0 1\n"
                                   "100.01  0 2 0   0 1 0\n"
                                   "100.5   0 0 0   0 0 0\n");
  o.gyro_unit = GyroUnit::kDegPerSecond;
  o.accel_unit = AccelUnit::kStandardGravity;
  o.time_offset_s = 1000.0;
  o.R_body_sensor = rot_body_from_sensor(180, 0, 0);
  const ImuSamples s = read_imu_csv(g, o);
  ASSERT_EQ(s.samples.size(), 3u);
  EXPECT_EQ(s.samples[0].t_s, 1100.0);
  EXPECT_NEAR(s.samples[0].gyro_rad_s.x(), kDegToRad, 1e-16);
  EXPECT_NEAR(s.samples[1].gyro_rad_s.y(), -2 * kDegToRad, 1e-16);  // roll 180 flips y and z
  EXPECT_NEAR(s.samples[0].accel_m_s2.z(), -9.80665, 1e-14);
  ASSERT_EQ(s.report.gaps.size(), 1u);  // 0.49 s > 0.1 s
  EXPECT_EQ(s.report.gaps[0].line, 4);
  EXPECT_NEAR(s.report.gaps[0].t_after_s - s.report.gaps[0].t_before_s, 0.49, 1e-9);
  EXPECT_EQ(s.report.header_lines, 1);
}

void expect_bad(const std::string& name, const std::string& body, long line,
                const std::string& what) {
  const std::string f = write_file(name, body);
  try {
    read_imu_csv(f);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), f) << name;
    EXPECT_EQ(e.line(), line) << name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << name << ": " << e.what();
  }
}

TEST(ImuIo, CsvBadInputNamesFileAndLine) {
  const std::string ok1 = "1.00,0,0,0,0,0,-9.8\n", ok2 = "1.01,0,0,0,0,0,-9.8\n";
  expect_bad("backwards", ok2 + ok1, 2, "backwards");
  expect_bad("duplicate", ok1 + ok1, 2, "duplicate time");
  expect_bad("nan", ok1 + "1.01,nan,0,0,0,0,-9.8\n", 2, "not a finite number");
  expect_bad("inf", ok1 + "1.01,0,inf,0,0,0,-9.8\n", 2, "not a finite number");
  expect_bad("columns", ok1 + "1.01,0,0,0,0,-9.8\n", 2,
             "expected 7 comma-separated columns, found 6");
  expect_bad("extra", ok1 + "1.01,0,0,0,0,0,-9.8,3\n", 2,
             "expected 7 comma-separated columns, found 8");
  expect_bad("letters", ok1 + "1.01,0,0,0.1x,0,0,-9.8\n", 2, "column 4");
  expect_bad("blank", ok1 + "1.01,0,,0,0,0,-9.8\n", 2, "column 3 is blank");
  expect_bad("late_header", ok1 + "t,gx,gy,gz,ax,ay,az\n", 2, "not a finite number");
  expect_bad("typo_first", "1.00x,0,0,0,0,0,-9.8\n", 1, "column 1");  // not taken as a header
  EXPECT_THROW(read_imu_csv("/nonexistent/imu.csv"), InputError);
  ImuTableOptions bad_cols;
  bad_cols.gyro_columns = {1, 2, 9};
  EXPECT_THROW(read_imu_csv(write_file("cols", ok1), bad_cols), InputError);
}

// An IMU file without data used to be accepted and failed much later as "no IMU samples",
// naming no file. Now the reader refuses it with the file named (line 0: the whole file).
TEST(ImuIo, FileWithoutDataIsRefusedWithItsName) {
  const std::string header =
      "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,"
      "accel_y_m_s2,accel_z_m_s2\n";
  expect_bad("empty", "", 0, "the file is empty");
  expect_bad("header_only", header, 0, "no IMU data lines in 1 line(s) (1 header");
  expect_bad("comments", "# made by hand\n\n" + header + "# nothing\n", 0,
             "in 4 line(s) (1 header, 3 comment or blank");
  ImuTableOptions skip;
  skip.skip_malformed_lines = true;
  const std::string all_bad = write_file("all_bad", "1.0,0,0\n1.1,0,0\n");
  try {
    read_imu_csv(all_bad, skip);
    ADD_FAILURE() << "all lines malformed: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), all_bad);
    EXPECT_NE(std::string(e.what()).find("2 malformed and skipped"), std::string::npos) << e.what();
  }
  const std::string one = write_file("inc_one", "100 0 0 0 0 0 -0.049\n");
  try {
    read_imu_increments(one);
    ADD_FAILURE() << "one increment line: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), one);
    EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_imu_increments(write_file("inc_empty", "")), InputError);
  // One data line after the header is data: still read.
  EXPECT_EQ(read_imu_csv(write_file("one_row", header + "1.0,0,0,0,0,0,-9.8\n")).samples.size(),
            1u);
}

TEST(ImuIo, SkipMalformedLinesIsCounted) {
  const std::string f = write_file("skip",
                                   "1.00,0,0,0,0,0,-9.8\n"
                                   "1.01,0,0,0,0,0\n"
                                   "1.02,0,0,0,0,0,-9.8\n"
                                   "1.03,0,abc,0,0,0,-9.8\n"
                                   "1.04,0,0,0,0,0,-9.8\n");
  ImuTableOptions o;
  o.skip_malformed_lines = true;
  const ImuSamples s = read_imu_csv(f, o);
  EXPECT_EQ(s.samples.size(), 3u);
  EXPECT_EQ(s.report.skipped_lines, 2);
  EXPECT_EQ(s.report.first_skipped_line, 2);
  // Time errors are never skipped.
  EXPECT_THROW(read_imu_csv(write_file("skip2", "1.0,0,0,0,0,0,0\n0.9,0,0,0,0,0,0\n"), o),
               InputError);
}

TEST(ImuIo, IncrementsReadWriteAndRates) {
  const Trajectory tr = test::scenario_drive();
  const double week = 2300;
  const auto incs =
      exact_imu_increments(tr, tr.start_time_s() + 20.0, tr.start_time_s() + 21.0, 200.0);
  const std::string f = (test::temp_dir("imu_io_inc") / "imu.txt").string();
  // Write with a leading start line (the reader drops the first line's values).
  std::vector<ImuIncrement> with_start = incs;
  ImuIncrement start = incs.front();
  start.t_s -= start.dt_s;
  with_start.insert(with_start.begin(), start);
  write_imu_increments(f, with_start, week * 604800.0);
  ImuIncrementOptions o;
  o.time_offset_s = week * 604800.0;
  const ImuIncrements back = read_imu_increments(f, o);
  ASSERT_EQ(back.increments.size(), incs.size());
  for (size_t k = 0; k < incs.size(); ++k) {
    // Times pass through seconds of week: exact to the rounding of t - week*604800 (~1e-7 s).
    EXPECT_NEAR(back.increments[k].t_s, incs[k].t_s, 5e-7);
    EXPECT_NEAR(back.increments[k].dt_s, 0.005, 1e-6);
    EXPECT_EQ(back.increments[k].dtheta_rad, incs[k].dtheta_rad);
    EXPECT_EQ(back.increments[k].dv_m_s, incs[k].dv_m_s);
  }
  // Mean rate over an interval = midpoint rate + dt^2/24 * second derivative: at 200 Hz
  // about 1e-6 * |f''|; this drive's second derivatives are below ~10 (rad/s^3, m/s^4).
  const auto rates = rates_from_increments(incs);
  double eg = 0, ea = 0;
  for (const ImuSample& r : rates) {
    const ImuSample e = exact_imu_sample(tr.state(r.t_s));
    eg = std::max(eg, (r.gyro_rad_s - e.gyro_rad_s).norm());
    ea = std::max(ea, (r.accel_m_s2 - e.accel_m_s2).norm());
  }
  EXPECT_LT(eg, 1e-5);
  EXPECT_LT(ea, 1e-4);
  // Bad increment files.
  EXPECT_THROW(read_imu_increments(write_file("inc_bad", "1 0 0 0 0 0\n")), InputError);
  EXPECT_THROW(read_imu_increments(write_file("inc_bad2", "1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n")),
               InputError);
}

// Implausible values used to pass: a 1e200 rad/s gyro aborted Ceres, a 1e10 m/s^2 accel gave a
// 13,000 km height. Now they are refused at the line (limits.hpp: 100 rad/s, 400 m/s^2).
TEST(ImuIo, ImplausibleRatesAreRefusedAtTheLine) {
  const std::string ok1 = "1.00,0,0,0,0,0,-9.8\n", ok2 = "1.01,0,0,0,0,0,-9.8\n";
  expect_bad("gyro_1e200", ok1 + ok2 + "1.02,1e200,0,0,0,0,-9.8\n", 3, "angular rate");
  expect_bad("accel_1e10", ok1 + "1.01,0,0,0,0,1e10,-9.8\n", 2, "specific force");
  // The magnitude is printed as the number it is (norm() overflowed: "|inf|", round 3).
  expect_bad("gyro_1e200_text", ok1 + "1.01,1e200,0,0,0,0,-9.8\n", 2, "|1e+200| rad/s");
  expect_bad("accel_1e200_text", ok1 + "1.01,0,0,0,0,1e200,-9.8\n", 2, "|1e+200| m/s^2");
  // Just inside the limits: read (|gyro| = 99 rad/s, |accel| = 399 m/s^2).
  EXPECT_EQ(read_imu_csv(write_file("edge", ok1 + "1.01,99,0,0,0,0,-399\n")).samples.size(), 2u);
  // 2000 deg/s read as rad/s would be far out: the unit switch decides. 5000 deg/s = 87 rad/s.
  const std::string deg = write_file("deg", "1.00,5000,0,0,0,0,-9.8\n");
  expect_bad("deg_as_rad", "1.00,5000,0,0,0,0,-9.8\n", 1, "gyro_unit");
  ImuTableOptions o;
  o.gyro_unit = GyroUnit::kDegPerSecond;
  EXPECT_NEAR(read_imu_csv(deg, o).samples[0].gyro_rad_s.x(), 5000 * kDegToRad, 1e-12);
  // Increments: the mean rate dtheta/dt is checked (1 rad in 5 ms = 200 rad/s).
  const std::string inc = write_file("inc_fast", "1.000 0 0 0 0 0 0\n1.005 1 0 0 0 0 -0.049\n");
  try {
    read_imu_increments(inc);
    ADD_FAILURE() << "fast increment: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("mean angular rate"), std::string::npos) << e.what();
  }
}

// A tab-separated file read with the default (comma) format: an error that says what was
// expected and what the line holds, at the first data line (the header is taken as a header).
TEST(ImuIo, TabSeparatedFileWithoutTheOptionSaysSo) {
  const std::string body =
      "t\tgx\tgy\tgz\tax\tay\taz\n1.00\t0\t0\t0\t0\t0\t-9.8\n1.01\t0\t0\t0\t0\t0\t-9.8\n";
  expect_bad("tabs", body, 2,
             "expected 7 comma-separated columns, found 1; the line contains tabs");
  ImuTableOptions o;
  o.separator = Separator::kTab;
  EXPECT_EQ(read_imu_csv(write_file("tabs_ok", body), o).samples.size(), 2u);
  o.separator = Separator::kAuto;  // no comma: runs of tabs/spaces
  EXPECT_EQ(read_imu_csv(write_file("tabs_auto", body), o).samples.size(), 2u);
}

// Increments written by plnav and read back through read_imu_csv (kind = increments) equal the
// exact rates at the interval midpoints within the discretisation (mean vs midpoint rate,
// dt^2/24 * f'' ~ 1e-6 * |f''| at 200 Hz, see IncrementsReadWriteAndRates).
TEST(ImuIo, IncrementFileReadAsRatesMatchesTheRates) {
  const Trajectory tr = test::scenario_drive();
  const double t0 = tr.start_time_s() + 20.0;
  auto incs = exact_imu_increments(tr, t0, t0 + 1.0, 200.0);
  ImuIncrement start = incs.front();
  start.t_s -= start.dt_s;
  incs.insert(incs.begin(), start);
  const std::string f = (test::temp_dir("imu_io_inc_rates") / "imu_inc.txt").string();
  write_imu_increments(f, incs);
  ImuTableOptions o = ImuTableOptions::kf_gins_increments();
  const ImuSamples s = read_imu_csv(f, o);
  ASSERT_EQ(s.samples.size(), incs.size() - 1);
  double eg = 0, ea = 0, et = 0;
  for (const ImuSample& r : s.samples) {
    const ImuSample e = exact_imu_sample(tr.state(r.t_s));
    eg = std::max(eg, (r.gyro_rad_s - e.gyro_rad_s).norm());
    ea = std::max(ea, (r.accel_m_s2 - e.accel_m_s2).norm());
  }
  for (size_t k = 0; k < s.samples.size(); ++k)
    et = std::max(et, std::abs(s.samples[k].t_s - (incs[k + 1].t_s - 0.5 * incs[k + 1].dt_s)));
  EXPECT_LT(eg, 1e-5);
  EXPECT_LT(ea, 1e-4);
  EXPECT_LT(et, 1e-6);  // midpoint times, to the shortest-form rounding of t
  // The same file with dtheta in degrees would be read 57x too small: units matter.
  o.gyro_unit = GyroUnit::kDegPerSecond;
  const ImuSamples d = read_imu_csv(f, o);
  EXPECT_NEAR(d.samples[10].gyro_rad_s.norm(), s.samples[10].gyro_rad_s.norm() * kDegToRad, 1e-12);
}

// The IMU examples of examples/own_data (README there) describe the same motion: rates
// (0.001, -0.002, 0.01) rad/s and specific force (0.05, -0.02, -9.806) m/s^2, as rates, as
// increments at 100 Hz and as a tab file in deg/s and g (written to 4-5 digits: 1e-4 relative).
TEST(ImuIo, OwnDataExamplesGiveTheSameRates) {
  auto ex = [](const std::string& n) {
    return (std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "own_data" / n).string();
  };
  const Eigen::Vector3d w(0.001, -0.002, 0.01), f(0.05, -0.02, -9.806);
  const double t0 = 2190 * 604800.0 + 1000.0;
  const ImuSamples a = read_imu_csv(ex("imu_plnav.csv"));
  ImuTableOptions ko = ImuTableOptions::kf_gins_increments();
  ko.time_offset_s = 2190 * 604800.0;
  const ImuSamples b = read_imu_csv(ex("imu_kf_gins.txt"), ko);
  ImuTableOptions to;
  to.separator = Separator::kTab;
  to.accel_columns = {1, 2, 3};
  to.gyro_columns = {4, 5, 6};
  to.accel_unit = AccelUnit::kStandardGravity;
  to.gyro_unit = GyroUnit::kDegPerSecond;
  to.time_offset_s = 2190 * 604800.0;
  const ImuSamples c = read_imu_csv(ex("imu_tab_deg_g.tsv"), to);
  for (const ImuSamples* s : {&a, &b, &c}) {
    ASSERT_EQ(s->samples.size(), 5u);
    EXPECT_NEAR(s->samples[0].t_s - t0, s == &b ? 0.005 : 0.0, 1e-6);  // increments: midpoints
    for (const ImuSample& m : s->samples) {
      EXPECT_LT((m.gyro_rad_s - w).norm(), 1e-4 * w.norm());
      EXPECT_LT((m.accel_m_s2 - f).norm(), 1e-4 * f.norm());
    }
  }
}

// The real rtklibexplorer walk: 20455 rows, 167 Hz, at rest at the start (|f| ~ g).
TEST(ImuIo, RtklibexplorerWalkFileReads) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  ImuTableOptions o = ImuTableOptions::rtklibexplorer_sf();
  o.R_body_sensor = rot_body_from_sensor(180, 0, -90);  // the walk's mounting (DATA.md)
  const ImuSamples s = read_imu_csv((dir / "walk_0827" / "imu_1730_sf.csv").string(), o);
  ASSERT_EQ(s.samples.size(), 20455u);
  // First sample 2025-08-28 17:30:40.961 GPST (DATA.md), to the 0.24 us rounding of t.
  const GpsTime t0 = GpsTime::from_calendar({2025, 8, 28, 17, 30, 40.961});
  EXPECT_NEAR(s.samples.front().t_s - t0.seconds(), 0.0, 1e-6);
  const double span = s.samples.back().t_s - s.samples.front().t_s;
  EXPECT_NEAR(span, 134.271, 0.01);  // ends 17:32:55.232
  // Static first second: mean |f| within 2 % of g (a consumer accelerometer's scale and bias
  // errors and the low-pass filter are below that), gyro mean < 0.02 rad/s, and with the
  // mounting rotation the specific force points up (-z in FRD).
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& m : s.samples) {
    if (m.t_s - s.samples.front().t_s > 1.0) break;
    f += m.accel_m_s2;
    w += m.gyro_rad_s;
    ++n;
  }
  f /= n;
  w /= n;
  EXPECT_NEAR(f.norm(), 9.80, 0.2);
  EXPECT_LT(f.z(), -9.5);
  EXPECT_LT(w.norm(), 0.02);
  // DATA.md: 6 ms device ticks with 6-9 ms jitter. Median interval in [5, 10] ms, no drop-out
  // (gap > 0.1 s).
  std::vector<double> dt;
  for (size_t k = 1; k < s.samples.size(); ++k)
    dt.push_back(s.samples[k].t_s - s.samples[k - 1].t_s);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  EXPECT_GT(dt[dt.size() / 2], 0.005);
  EXPECT_LT(dt[dt.size() / 2], 0.010);
  EXPECT_TRUE(s.report.gaps.empty());
  std::printf("walk: %zu samples, %.3f s, median dt %.4f s, static |f| %.4f m/s^2\n",
              s.samples.size(), span, dt[dt.size() / 2], f.norm());
}

}  // namespace
}  // namespace plnav
