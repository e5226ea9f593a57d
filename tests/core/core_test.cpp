#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/sat_id.hpp"
#include "plnav/core/text.hpp"

namespace plnav {
namespace {

TEST(GpsTime, CalendarRoundTripAgainstKnownWeeks) {
  // 2024-06-24 08:20:00 GPST is week 2320, TOW 116400 (matrtklib DATA.md).
  const GpsTime t = GpsTime::from_calendar({2024, 6, 24, 8, 20, 0.0});
  EXPECT_EQ(t.week, 2320);
  EXPECT_DOUBLE_EQ(t.tow_s, 116400.0);
  // 2022-01-01 00:00 GPST is week 2190, TOW 518400 (IGS brdc DATA.md).
  const GpsTime u = GpsTime::from_calendar({2022, 1, 1, 0, 0, 0.0});
  EXPECT_EQ(u.week, 2190);
  EXPECT_DOUBLE_EQ(u.tow_s, 518400.0);
  const CalendarTime c = t.to_calendar();
  EXPECT_EQ(c.year, 2024);
  EXPECT_EQ(c.month, 6);
  EXPECT_EQ(c.day, 24);
  EXPECT_EQ(c.hour, 8);
  EXPECT_EQ(c.minute, 20);
  EXPECT_NEAR(c.second, 0.0, 1e-9);
  EXPECT_EQ(t.to_string(3), "2024/06/24 08:20:00.000");
}

TEST(GpsTime, WeekRolloverAndDifferences) {
  const GpsTime t = GpsTime::from_week_tow(2000, 604799.5) + 1.0;
  EXPECT_EQ(t.week, 2001);
  EXPECT_NEAR(t.tow_s, 0.5, 1e-12);
  EXPECT_NEAR(t - GpsTime::from_week_tow(2000, 604799.5), 1.0, 1e-12);
  EXPECT_TRUE(GpsTime::from_week_tow(2000, 1.0) < t);
  EXPECT_EQ(GpsTime::from_week_tow(2000, 59.9996).to_string(3), "2018/05/06 00:01:00.000");
}

// Absurd inputs (a corrupt file's toe of 1e20 s, a week of -2^31) must not overflow int
// arithmetic (UBSan in CI): differences are computed in double, out-of-range weeks saturate.
TEST(GpsTime, AbsurdValuesDoNotOverflow) {
  const GpsTime lo{std::numeric_limits<int>::min(), 0.0};
  const GpsTime hi{std::numeric_limits<int>::max(), 0.0};
  // (2^31 - 1) - (-2^31) weeks, exact in double.
  EXPECT_DOUBLE_EQ(hi - lo, 4294967295.0 * 604800.0);
  EXPECT_TRUE(lo < hi);
  EXPECT_TRUE(hi > lo);
  // A tow of 1e20 s or 1e308 s is ~1.7e14 weeks: beyond int, so the week saturates.
  for (const double tow : {1e20, 1e308, -1e20, -1e308}) {
    const GpsTime t = GpsTime::from_week_tow(2320, tow);
    EXPECT_EQ(t.week, tow > 0 ? std::numeric_limits<int>::max() : std::numeric_limits<int>::min())
        << tow;
    EXPECT_GE(t.tow_s, 0.0) << tow;
    EXPECT_LT(t.tow_s, 604800.0) << tow;
    EXPECT_EQ(tow > 0, t > GpsTime::from_week_tow(2320, 0.0)) << tow;
  }
  EXPECT_EQ((hi + 1e9).week, std::numeric_limits<int>::max());
  EXPECT_EQ((lo - 1e9).week, std::numeric_limits<int>::min());
  EXPECT_EQ(GpsTime::from_seconds(1e300).week, std::numeric_limits<int>::max());
  EXPECT_EQ(GpsTime::from_seconds(-1e300).week, std::numeric_limits<int>::min());
  // A non-finite tow stays non-finite (ephemeris selection reports it as a bad time), the week
  // is kept, and printing it does not convert NaN to int.
  const GpsTime nan_t = GpsTime::from_week_tow(2320, std::nan(""));
  EXPECT_EQ(nan_t.week, 2320);
  EXPECT_TRUE(std::isnan(nan_t.tow_s));
  EXPECT_TRUE(std::isinf(GpsTime::from_week_tow(2320, INFINITY).tow_s));
  EXPECT_EQ(nan_t.to_string(3), "invalid time (week 2320, tow nan)");
  EXPECT_EQ(GpsTime::from_seconds(std::nan("")).week, 0);
  // Ordinary values are untouched by the guards.
  EXPECT_EQ(GpsTime::from_week_tow(2320, -1.0).week, 2319);
  EXPECT_DOUBLE_EQ(GpsTime::from_week_tow(2320, -1.0).tow_s, 604799.0);
}

TEST(Geodesy, RoundTripAndEnuAxes) {
  const Llh llh{48.080, 11.638, 530.0};
  const Eigen::Vector3d p = ecef_from_llh(llh);
  const Llh back = llh_from_ecef(p);
  EXPECT_NEAR(back.lat_deg, llh.lat_deg, 1e-10);
  EXPECT_NEAR(back.lon_deg, llh.lon_deg, 1e-10);
  EXPECT_NEAR(back.h_m, llh.h_m, 1e-6);
  const EnuFrame enu(p);
  // 1 m up along the ellipsoid normal is ENU (0, 0, 1).
  const Eigen::Vector3d up = ecef_from_llh({48.080, 11.638, 531.0});
  EXPECT_NEAR((enu.enu_from_ecef(up) - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((enu.ecef_from_enu(enu.enu_from_ecef(up)) - up).norm(), 0.0, 1e-6);
}

TEST(Geodesy, NormalGravityMagnitudeAndDirection) {
  // Somigliana normal gravity at 45 deg latitude, h = 0: 9.80619920 m/s^2.
  const Eigen::Vector3d p = ecef_from_llh({45.0, 0.0, 0.0});
  const Eigen::Vector3d g = normal_gravity_ecef(p);
  EXPECT_NEAR(g.norm(), 9.806199, 2e-6);
  const Eigen::Vector3d down = -rot_enu_from_ecef({45.0, 0.0, 0.0}).row(2).transpose();
  EXPECT_NEAR(g.normalized().dot(down), 1.0, 1e-12);  // normal gravity is along the normal
}

TEST(Text, StrictNumbers) {
  double v = 0;
  EXPECT_EQ(parse_double(" 0.469126738608D-03", v), FieldStatus::kOk);
  EXPECT_DOUBLE_EQ(v, 0.469126738608e-3);
  EXPECT_EQ(parse_double("   ", v), FieldStatus::kBlank);
  EXPECT_EQ(parse_double("12.3x", v), FieldStatus::kInvalid);
  EXPECT_EQ(parse_double("nan", v), FieldStatus::kInvalid);
  EXPECT_EQ(parse_double("+1.5", v), FieldStatus::kOk);
  long i = 0;
  EXPECT_EQ(parse_int(" 42 ", i), FieldStatus::kOk);
  EXPECT_EQ(i, 42);
  EXPECT_EQ(parse_int("4 2", i), FieldStatus::kInvalid);
  // One sign only: "+-5" is not -5.
  EXPECT_EQ(parse_int("+-5", i), FieldStatus::kInvalid);
  EXPECT_EQ(parse_int("+5", i), FieldStatus::kOk);
  EXPECT_EQ(i, 5);
  EXPECT_EQ(parse_int("-5", i), FieldStatus::kOk);
  EXPECT_EQ(i, -5);
  EXPECT_EQ(split("a,,b", ",", false).size(), 3u);
  EXPECT_EQ(split("  a  b ", " ", true).size(), 2u);
  EXPECT_EQ(column("abc", 5, 3), "");
}

TEST(SatIdTest, ParseAndFormat) {
  EXPECT_EQ(SatId::parse("E51")->to_string(), "E51");
  EXPECT_EQ(SatId::parse("G 5")->to_string(), "G05");
  EXPECT_FALSE(SatId::parse("X01"));
  EXPECT_FALSE(SatId::parse("G00"));
}

TEST(InputErrorTest, NamesFileAndLine) {
  const InputError e("rover.obs", 17, "bad epoch");
  EXPECT_STREQ(e.what(), "rover.obs:17: bad epoch");
}

}  // namespace
}  // namespace plnav
