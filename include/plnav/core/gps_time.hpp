#pragma once
/// @file gps_time.hpp
/// GPS time: week number and seconds of week. plnav never uses UTC or local time internally.

#include <cstdint>
#include <string>

namespace plnav {

/// A calendar date and time of day, in the GPS time scale (no leap seconds applied).
struct CalendarTime {
  int year = 1980;
  int month = 1;        ///< 1..12
  int day = 6;          ///< 1..31
  int hour = 0;         ///< 0..23
  int minute = 0;       ///< 0..59
  double second = 0.0;  ///< [0, 60)
};

/// Days of a month of the proleptic Gregorian calendar (28-31; 0 for a month outside 1..12):
/// date readers check day <= days_in_month(year, month), so 2022/02/30 is refused rather than
/// read as 2022/03/02.
int days_in_month(int year, int month);

/// An instant in GPS time. Kept as (week, tow) so that sub-microsecond differences survive:
/// a single double of GPS seconds since 1980 keeps only ~0.2 us.
///
/// Absurd values (a corrupt file's 1e20 s) never overflow: differences are computed in double,
/// a time beyond the int week range saturates at week INT_MAX or INT_MIN with tow 0, and a
/// non-finite tow stays non-finite (the "bad time" that ephemeris selection reports). Readers
/// check plausibility before building times; these guards only keep arithmetic defined.
struct GpsTime {
  int week = 0;        ///< GPS week since 1980-01-06 (no 1024 roll-over).
  double tow_s = 0.0;  ///< Seconds of week, normalised to [0, 604800) when finite.

  /// Builds a normalised time (tow may be outside [0, 604800) on input). Saturates at the int
  /// week limits; a NaN or infinite tow is returned unchanged with the given week.
  static GpsTime from_week_tow(int week, double tow_s);
  /// From a GPS-time calendar date (e.g. a RINEX epoch line with time system GPS).
  static GpsTime from_calendar(const CalendarTime& c);
  /// From continuous seconds since the GPS epoch 1980-01-06 00:00:00 (saturating as
  /// from_week_tow).
  static GpsTime from_seconds(double gps_s);

  /// Continuous seconds since the GPS epoch (precision ~0.2 us; use operator- for differences).
  double seconds() const;
  CalendarTime to_calendar() const;
  /// "YYYY/MM/DD hh:mm:ss.sss" as RTKLIB writes it; "invalid time (week W, tow T)" when tow is
  /// not finite.
  std::string to_string(int decimals = 3) const;

  /// t + dt_s.
  GpsTime operator+(double dt_s) const { return from_week_tow(week, tow_s + dt_s); }
  GpsTime operator-(double dt_s) const { return from_week_tow(week, tow_s - dt_s); }
  /// Difference in seconds, exact to the precision of tow. The week difference is taken in
  /// double (exact for any two int weeks), so extreme weeks cannot overflow.
  double operator-(const GpsTime& o) const {
    return (static_cast<double>(week) - static_cast<double>(o.week)) * 604800.0 + (tow_s - o.tow_s);
  }
  bool operator<(const GpsTime& o) const { return (*this - o) < 0.0; }
  bool operator>(const GpsTime& o) const { return (*this - o) > 0.0; }
  bool operator<=(const GpsTime& o) const { return (*this - o) <= 0.0; }
  bool operator>=(const GpsTime& o) const { return (*this - o) >= 0.0; }
};

/// Days since 1970-01-01 of a proleptic Gregorian date (valid for years 1900..2200).
int64_t days_from_civil(int year, int month, int day);

}  // namespace plnav
