// Position layouts (issue 19 items 1-4): a headerless file read through a column map in every
// frame and time scale, checked against GeographicLib's local frame and the calendar; the
// "missing header" error that prints a header line that would work; the option names in errors.

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/io_test_util.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/position_layout.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

using test::expect_input_error;
using test::write_file;

const Llh kLayoutOrigin{48.08, 11.64, 520.0};

/// Runs f and expects an InputError containing needle (no file needed: option errors).
template <typename F>
void expect_option_error(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError ('" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

PositionReadOptions enu_unix_options() {
  PositionReadOptions o;
  o.local_origin = kLayoutOrigin;
  o.layout.frame = PositionFrame::kEnu;
  o.layout.time = PositionTimeScale::kUnixUtc;
  PositionColumns c;
  c.time = 0;
  c.position = {2, 1, 3};  // the file's x north, y east, z up, in ENU order
  o.layout.columns = c;
  return o;
}

// Unix 1640995200 is 2022-01-01 00:00:00 UTC; GPS - UTC was 18 s then, so the GPS calendar reads
// 00:00:18 (an independent route: the calendar, not the reader's offset arithmetic).
TEST(PositionLayout, HeaderlessUnixLocalFileReadsThroughAColumnMap) {
  const auto dir = test::temp_dir("layout_unix").string();
  const auto f = write_file(dir, "vlp.txt",
                            "# x north, y east, z up\n"
                            "1640995200.000  10.0 -5.0\t1.5\n"
                            "1640995200.250  11.0 -4.0 1.25\n");
  PositionReadReport rep;
  const auto m = read_positions(f, enu_unix_options(), &rep);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(rep.format, PositionFormat::kColumnMap);
  EXPECT_NEAR(m[0].time - GpsTime::from_calendar({2022, 1, 1, 0, 0, 18.0}), 0.0, 1e-6);
  EXPECT_NEAR(m[1].time - m[0].time, 0.25, 1e-6);
  const EnuFrame fr(ecef_from_llh(kLayoutOrigin));
  // east = y, north = x, up = z; 1e-6 m: the same tangent-plane rotation computed twice.
  EXPECT_LT((m[0].p_ecef_m - fr.ecef_from_enu({-5.0, 10.0, 1.5})).norm(), 1e-6);
  EXPECT_LT((m[1].p_ecef_m - fr.ecef_from_enu({-4.0, 11.0, 1.25})).norm(), 1e-6);
  EXPECT_FALSE(m[0].has_cov);
}

// Item 3: NED, ECEF and LLH files of the same point agree with the ENU one; a time offset
// shifts every epoch; sigma columns give a covariance along the frame's axes.
TEST(PositionLayout, EveryFrameGivesTheSamePoint) {
  const auto dir = test::temp_dir("layout_frames").string();
  const EnuFrame fr(ecef_from_llh(kLayoutOrigin));
  const Eigen::Vector3d enu(-5.0, 10.0, 1.5), p = fr.ecef_from_enu(enu);
  const Llh llh = llh_from_ecef(p);
  struct Case {
    PositionFrame frame;
    std::string line;
  };
  const Case cases[] = {
      {PositionFrame::kEnu, "1000.0,-5.0,10.0,1.5,0.1,0.2,0.3"},
      {PositionFrame::kNed, "1000.0,10.0,-5.0,-1.5,0.2,0.1,0.3"},
      {PositionFrame::kEcef,
       fmt::format("1000.0,{:.6f},{:.6f},{:.6f},0.1,0.2,0.3", p.x(), p.y(), p.z())},
      {PositionFrame::kLlh,
       fmt::format("1000.0,{:.10f},{:.10f},{:.6f},0.1,0.2,0.3", llh.lat_deg, llh.lon_deg, llh.h_m)},
  };
  for (const Case& c : cases) {
    PositionReadOptions o;
    o.local_origin = kLayoutOrigin;
    o.layout.frame = c.frame;
    o.layout.time_offset_s = 2.5;
    PositionColumns cols;
    cols.sigma = {4, 5, 6};
    o.layout.columns = cols;
    const auto m = read_positions(
        write_file(dir, std::string(position_frame_name(c.frame)) + ".csv", c.line + "\n"), o);
    ASSERT_EQ(m.size(), 1u);
    // 1e-5 m: the 6 decimals of metres and 10 of degrees (1e-5 m) written above.
    EXPECT_LT((m[0].p_ecef_m - p).norm(), 1e-5) << position_frame_name(c.frame);
    EXPECT_NEAR(m[0].time.seconds(), 1002.5, 1e-9);
    ASSERT_TRUE(m[0].has_cov);
    const Eigen::Matrix3d c_enu = cov_enu_from_ecef(m[0].cov_ecef_m2, p);
    if (c.frame == PositionFrame::kEcef) {
      EXPECT_NEAR(m[0].cov_ecef_m2(0, 0), 0.01, 1e-12);
      EXPECT_NEAR(m[0].cov_ecef_m2(2, 2), 0.09, 1e-12);
    } else {  // sigma east 0.1, north 0.2, up 0.3 in every local form
      EXPECT_NEAR(c_enu(0, 0), 0.01, 1e-9) << position_frame_name(c.frame);
      EXPECT_NEAR(c_enu(1, 1), 0.04, 1e-9) << position_frame_name(c.frame);
      EXPECT_NEAR(c_enu(2, 2), 0.09, 1e-9) << position_frame_name(c.frame);
    }
  }
}

// An explicit frame with no column map reads a headerless file with the default map (time,
// then the coordinates); week_tow takes two time columns; a header line is skipped (auto) or an
// error (none); read_trajectory reads the same layout.
TEST(PositionLayout, DefaultMapWeekTowAndHeaderModes) {
  const auto dir = test::temp_dir("layout_default").string();
  PositionReadOptions o;
  o.local_origin = kLayoutOrigin;
  o.layout.frame = PositionFrame::kNed;
  o.layout.time = PositionTimeScale::kGpsWeekTow;
  const auto f =
      write_file(dir, "wt.txt", "week tow north east down\n2190 604799.5 1 2 3\n2191 0.5 1 2 3\n");
  const auto m = read_positions(f, o);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].time.week, 2191);
  EXPECT_NEAR(m[1].time - m[0].time, 1.0, 1e-9);  // across the week roll-over
  TrajectoryReadOptions t;
  t.local_origin = kLayoutOrigin;
  t.layout = o.layout;
  const auto tr = read_trajectory(f, t);
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_LT((tr[0].p_ecef_m - m[0].p_ecef_m).norm(), 1e-9);
  // header none: the names line is data, and not a number.
  o.layout.header = HeaderMode::kNone;
  o.layout.columns = PositionColumns{1, 0, {2, 3, 4}, {-1, -1, -1}};
  expect_input_error([&] { read_positions(f, o); }, 1, "'tow' is not a finite number");
}

// Item 1: a file without a recognised header prints a first line that would work (in the
// file's own separator and column count) and the column-map keys.
TEST(PositionLayout, MissingHeaderPrintsAHeaderThatWorks) {
  const auto dir = test::temp_dir("layout_missing").string();
  const auto sp = write_file(dir, "vlp.txt", "1640995200.0 10.0 -5.0 1.5 7\n");
  expect_input_error([&] { read_positions(sp); }, 1, "'gps_s x_m y_m z_m col5'");
  expect_input_error([&] { read_positions(sp); }, 1, "'gps_s e_m n_m u_m col5'");
  expect_input_error([&] { read_positions(sp); }, 1,
                     "positions.columns {time: 0, position: [1, 2, 3]}");
  expect_input_error([&] { read_positions(sp); }, 1, "positions.format enu|ned|ecef|llh");
  expect_input_error([&] { read_positions(sp); }, 1, "unix_utc_s");
  const auto cm = write_file(dir, "plain.csv", "1000.0,4000000,1000000,4850000\n");
  expect_input_error([&] { read_trajectory(cm); }, 1, "'gps_s,x_m,y_m,z_m'");
  // A header of unknown names: the same hint.
  const auto names = write_file(dir, "names.csv", "t,a,b,c\n1000.0,4000000,1000000,4850000\n");
  expect_input_error([&] { read_positions(names); }, 1, "'gps_s,x_m,y_m,z_m'");
  // evaluate's names in its messages.
  TrajectoryReadOptions t;
  t.layout.names = {"--est-columns", "--est-time", "--est-time-offset-s",
                    "--est-format",  "--origin",   "0,1,2,3"};
  expect_input_error([&] { read_trajectory(cm, t); }, 1, "--est-columns 0,1,2,3");
}

// Item 4 at the library: the missing-origin error names the option of the caller.
TEST(PositionLayout, MissingOriginNamesTheCallersOption) {
  const auto dir = test::temp_dir("layout_origin").string();
  const auto f = write_file(dir, "enu.csv", "gps_s,e_m,n_m,u_m\n1000,1,2,3\n");
  TrajectoryReadOptions t;
  t.layout.names.origin = "--origin";
  expect_input_error([&] { read_trajectory(f, t); }, 1, "give --origin");
  expect_input_error([&] { read_positions(f); }, 1, "give positions.origin_llh");
  PositionReadOptions o = enu_unix_options();
  o.local_origin.reset();
  const auto g = write_file(dir, "vlp.txt", "1640995200.0 10.0 -5.0 1.5\n");
  expect_input_error([&] { read_positions(g, o); }, 0, "positions.origin_llh");
}

TEST(PositionLayout, BadLayoutsAndLinesAreNamed) {
  const auto dir = test::temp_dir("layout_bad").string();
  PositionReadOptions o = enu_unix_options();
  const auto short_line = write_file(dir, "short.txt", "1640995200.0 10.0 -5.0\n");
  expect_input_error([&] { read_positions(short_line, o); }, 1, "positions.columns names column 3");
  const auto gps = write_file(dir, "gps.txt", "1000.0 10.0 -5.0 1.5\n");
  expect_input_error([&] { read_positions(gps, o); }, 1, "is not between 1980 and 2200");
  const auto bad = write_file(dir, "bad.txt", "1640995200.0 10.0 x 1.5\n");
  expect_input_error([&] { read_positions(bad, o); }, 1, "column 2 (position): 'x'");
  const auto back = write_file(dir, "back.txt", "1640995201 1 2 3\n1640995200 1 2 3\n");
  expect_input_error([&] { read_positions(back, o); }, 2, "");
  // A header that disagrees with an explicit frame or time scale.
  PositionReadOptions h;
  h.local_origin = kLayoutOrigin;
  h.layout.frame = PositionFrame::kNed;
  const auto enu = write_file(dir, "enu.csv", "gps_s,e_m,n_m,u_m\n1000,1,2,3\n");
  expect_input_error([&] { read_positions(enu, h); }, 1, "positions.format ned but the header");
  h.layout.frame = PositionFrame::kFromHeader;
  h.layout.time = PositionTimeScale::kUnixUtc;
  expect_input_error([&] { read_positions(enu, h); }, 1, "positions.time unix_utc_s but");
  // A frame for an RTKLIB .pos.
  PositionReadOptions r;
  r.layout.frame = PositionFrame::kEnu;
  const auto pos = write_file(dir, "a.pos", "% GPST latitude(deg) longitude(deg) height(m)\n");
  expect_input_error([&] { read_positions(pos, r); }, 0, "this file is a RTKLIB .pos");
  r.layout.frame = PositionFrame::kFromHeader;
  r.layout.time = PositionTimeScale::kUnixUtc;
  expect_input_error([&] { read_positions(pos, r); }, 0,
                     "positions.time unix_utc_s is for a plain");
  // Layout checks (no file).
  PositionLayout l;
  l.columns = PositionColumns{};
  expect_option_error([&] { validate_layout(l); }, "positions.format enu, ned, ecef or llh");
  l.frame = PositionFrame::kEcef;
  l.columns->position = {1, 1, 2};
  expect_option_error([&] { validate_layout(l); }, "column 1 is named twice");
  l.columns->position = {1, 2, 3};
  l.time = PositionTimeScale::kGpsWeekTow;
  expect_option_error([&] { validate_layout(l); }, "week_tow needs a week column");
  l.time_offset_s = NAN;
  expect_option_error([&] { validate_layout(l); }, "positions.time_offset_s");
}

TEST(PositionLayout, ColumnListsOfTheCommandLine) {
  const PositionColumns c =
      parse_position_columns_list("0,2,1,3", PositionTimeScale::kUnixUtc, "x");
  EXPECT_EQ(c.time, 0);
  EXPECT_EQ(c.position, (std::array<int, 3>{2, 1, 3}));
  EXPECT_EQ(c.sigma[0], -1);
  const PositionColumns w =
      parse_position_columns_list("0,1,2,3,4,5,6,7", PositionTimeScale::kGpsWeekTow, "x");
  EXPECT_EQ(w.week, 0);
  EXPECT_EQ(w.time, 1);
  EXPECT_EQ(w.sigma, (std::array<int, 3>{5, 6, 7}));
  expect_option_error(
      [] { parse_position_columns_list("0,1,2", PositionTimeScale::kAuto, "--truth-columns"); },
      "--truth-columns: '0,1,2' has 3 columns; give TIME,P1,P2,P3");
  expect_option_error(
      [] { parse_position_columns_list("0,1,-2,3", PositionTimeScale::kAuto, "--est-columns"); },
      "'-2' is not a column number");
  EXPECT_EQ(parse_position_frame("ned"), PositionFrame::kNed);
  EXPECT_FALSE(parse_position_frame("neu"));
  EXPECT_EQ(parse_position_time("unix_utc_s"), PositionTimeScale::kUnixUtc);
}

// The leap seconds of the conversion: 2016-12-31 23:59:59 UTC was 17 s behind GPS, 2017-01-01
// 00:00:00 UTC 18 s (the last announced step).
TEST(PositionLayout, UnixUtcConversionAppliesTheLeapSecondInForce) {
  EXPECT_NEAR(
      gps_time_from_unix_utc(1483228799.0) - GpsTime::from_calendar({2017, 1, 1, 0, 0, 16.0}), 0.0,
      1e-6);
  EXPECT_NEAR(
      gps_time_from_unix_utc(1483228800.0) - GpsTime::from_calendar({2017, 1, 1, 0, 0, 18.0}), 0.0,
      1e-6);
}

}  // namespace
}  // namespace plnav
