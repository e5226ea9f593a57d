#include "plnav/core/gps_time.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace plnav {

namespace {
constexpr double kWeek_s = 604800.0;
// Week limits of the int representation, as double for range checks before conversion.
constexpr double kMaxWeek = static_cast<double>(std::numeric_limits<int>::max());
constexpr double kMinWeek = static_cast<double>(std::numeric_limits<int>::min());
// Days from 1970-01-01 to the GPS epoch 1980-01-06.
constexpr int64_t kGpsEpochDays = 3657;

// Inverse of days_from_civil (H. Hinnant's civil_from_days algorithm, public domain maths).
void civil_from_days(int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yoe + era * 400 + (m <= 2));
}
}  // namespace

int64_t days_from_civil(int year, int month, int day) {
  const int64_t y = year - (month <= 2);
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;
  const int64_t doy = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

GpsTime GpsTime::from_week_tow(int week, double tow_s) {
  if (!std::isfinite(tow_s)) return GpsTime{week, tow_s};
  if (tow_s >= kWeek_s || tow_s < 0.0) {
    const double w = std::floor(tow_s / kWeek_s);
    // The new week in double first: a tow of 1e20 s is 1.7e14 weeks, beyond int.
    double new_week = static_cast<double>(week) + w;
    tow_s -= w * kWeek_s;
    if (tow_s >= kWeek_s) {  // rounding at the boundary
      tow_s -= kWeek_s;
      new_week += 1.0;
    }
    if (new_week > kMaxWeek) return GpsTime{std::numeric_limits<int>::max(), 0.0};
    if (new_week < kMinWeek) return GpsTime{std::numeric_limits<int>::min(), 0.0};
    week = static_cast<int>(new_week);
  }
  return GpsTime{week, tow_s};
}

int days_in_month(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) return 0;
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return kDays[month - 1] + (month == 2 && leap ? 1 : 0);
}

GpsTime GpsTime::from_calendar(const CalendarTime& c) {
  const int64_t days = days_from_civil(c.year, c.month, c.day) - kGpsEpochDays;
  const int64_t week = days >= 0 ? days / 7 : (days - 6) / 7;
  const double tow =
      static_cast<double>(days - week * 7) * 86400.0 + c.hour * 3600.0 + c.minute * 60.0 + c.second;
  if (week > kMaxWeek) return GpsTime{std::numeric_limits<int>::max(), 0.0};
  if (week < kMinWeek) return GpsTime{std::numeric_limits<int>::min(), 0.0};
  return from_week_tow(static_cast<int>(week), tow);
}

GpsTime GpsTime::from_seconds(double gps_s) {
  if (!std::isfinite(gps_s)) return GpsTime{0, gps_s};
  return from_week_tow(0, gps_s);  // splits into weeks, saturating
}

double GpsTime::seconds() const {
  return week * kWeek_s + tow_s;
}

CalendarTime GpsTime::to_calendar() const {
  const double day_f = std::floor(tow_s / 86400.0);
  double sod = tow_s - day_f * 86400.0;
  CalendarTime c;
  civil_from_days(kGpsEpochDays + static_cast<int64_t>(week) * 7 + static_cast<int64_t>(day_f),
                  c.year, c.month, c.day);
  c.hour = static_cast<int>(sod / 3600.0);
  sod -= c.hour * 3600.0;
  c.minute = static_cast<int>(sod / 60.0);
  c.second = sod - c.minute * 60.0;
  return c;
}

std::string GpsTime::to_string(int decimals) const {
  if (!std::isfinite(tow_s)) return fmt::format("invalid time (week {}, tow {})", week, tow_s);
  // Round first so that 59.9996 prints as the next minute, not as 60.000.
  const double scale = std::pow(10.0, decimals);
  const GpsTime r = from_week_tow(week, std::round(tow_s * scale) / scale);
  const CalendarTime c = r.to_calendar();
  const int width = decimals > 0 ? decimals + 3 : 2;
  return fmt::format("{:04d}/{:02d}/{:02d} {:02d}:{:02d}:{:0{}.{}f}", c.year, c.month, c.day,
                     c.hour, c.minute, c.second, width, decimals);
}

}  // namespace plnav
