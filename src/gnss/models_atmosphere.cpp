/// @file models_atmosphere.cpp
/// Klobuchar, Saastamoinen and the pseudolite short-path troposphere (equations in
/// docs/models.md).

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/text.hpp"
#include "plnav/gnss/atmosphere.hpp"

namespace plnav {

KlobucharCoefficients klobuchar_from_values(const std::vector<double>& v) {
  if (v.size() != 8)
    throw InputError(fmt::format(
        "Klobuchar coefficients: expected 8 numbers a0,a1,a2,a3,b0,b1,b2,b3, got {}", v.size()));
  KlobucharCoefficients k;
  for (size_t i = 0; i < 8; ++i) {
    const bool alpha = i < 4;
    const double bound = alpha ? kMaxKlobucharAlpha : kMaxKlobucharBeta;
    if (!std::isfinite(v[i]) || std::abs(v[i]) > bound)
      throw InputError(
          fmt::format("Klobuchar {}{} = {:g} is outside +-{:g} (IS-GPS-200 units: s/semicircle^n)",
                      alpha ? 'a' : 'b', i % 4, v[i], bound));
    (alpha ? k.alpha : k.beta)[i % 4] = v[i];
  }
  k.valid = true;
  return k;
}

KlobucharCoefficients parse_klobuchar(const std::string& text, const std::string& what) {
  std::vector<double> v;
  for (std::string_view f : split(trim(text), ",", false)) {
    double x = 0.0;
    if (parse_double(trim(f), x) != FieldStatus::kOk)
      throw InputError(fmt::format("{}: '{}' is not a number", what, f));
    v.push_back(x);
  }
  try {
    return klobuchar_from_values(v);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

double klobuchar_delay_m(const KlobucharCoefficients& coef, const Llh& rx, double elevation_rad,
                         double azimuth_rad, const GpsTime& t) {
  if (!coef.valid || elevation_rad <= 0.0) return 0.0;
  // The ICD works in semicircles (1 semicircle = pi rad).
  const double el_sc = elevation_rad / kPi;
  const double lat_sc = rx.lat_deg / 180.0, lon_sc = rx.lon_deg / 180.0;
  const double psi = 0.0137 / (el_sc + 0.11) - 0.022;  // Earth angle to the pierce point
  const double lat_i = std::clamp(lat_sc + psi * std::cos(azimuth_rad), -0.416, 0.416);
  const double lon_i = lon_sc + psi * std::sin(azimuth_rad) / std::cos(lat_i * kPi);
  const double lat_m = lat_i + 0.064 * std::cos((lon_i - 1.617) * kPi);  // geomagnetic

  double local_s = std::fmod(4.32e4 * lon_i + t.tow_s, 86400.0);
  if (local_s < 0.0) local_s += 86400.0;
  const double slant = 1.0 + 16.0 * std::pow(0.53 - el_sc, 3);

  double amp = 0.0, per = 0.0, pow_lat = 1.0;
  for (int k = 0; k < 4; ++k) {
    amp += coef.alpha[k] * pow_lat;
    per += coef.beta[k] * pow_lat;
    pow_lat *= lat_m;
  }
  amp = std::max(amp, 0.0);
  per = std::max(per, 72000.0);
  const double x = 2.0 * kPi * (local_s - 50400.0) / per;
  double delay_s = 5e-9;  // night-time constant
  if (std::abs(x) < 1.57) delay_s += amp * (1.0 - x * x / 2.0 + x * x * x * x / 24.0);
  return kSpeedOfLight_m_s * slant * delay_s;
}

double iono_scale_to(double freq_hz) {
  const double r = kFreqL1_Hz / freq_hz;
  return r * r;
}

Atmosphere standard_atmosphere(double height_m, double relative_humidity) {
  const double h = std::max(height_m, 0.0);
  Atmosphere a;
  a.pressure_hpa = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);
  a.temperature_k = 288.15 - 6.5e-3 * h;
  const double t = a.temperature_k;
  a.water_vapour_hpa = 6.108 * relative_humidity * std::exp((17.15 * t - 4684.0) / (t - 38.45));
  return a;
}

ZenithDelay saastamoinen_zenith(const Atmosphere& atm, double lat_rad, double height_m) {
  ZenithDelay z;
  // Saastamoinen's hydrostatic term with the gravity variation over latitude and height.
  z.hydrostatic_m = 0.0022768 * atm.pressure_hpa /
                    (1.0 - 0.00266 * std::cos(2.0 * lat_rad) - 0.00028 * height_m / 1e3);
  z.wet_m = 0.002277 * (1255.0 / atm.temperature_k + 0.05) * atm.water_vapour_hpa;
  return z;
}

double saastamoinen_delay_m(const Llh& rx, double elevation_rad, double relative_humidity) {
  if (elevation_rad <= 0.0 || rx.h_m < -100.0 || rx.h_m > 1e4) return 0.0;
  const double h = std::max(rx.h_m, 0.0);
  const ZenithDelay z =
      saastamoinen_zenith(standard_atmosphere(h, relative_humidity), rx.lat_deg * kDegToRad, h);
  return z.total_m() / std::sin(elevation_rad);
}

double surface_refractivity(const Atmosphere& atm) {
  const double t = atm.temperature_k;
  return 77.6 * atm.pressure_hpa / t + 3.73e5 * atm.water_vapour_hpa / (t * t);
}

double pseudolite_troposphere_m(double range_m, double height_m, double relative_humidity) {
  return surface_refractivity(standard_atmosphere(height_m, relative_humidity)) * 1e-6 * range_m;
}

}  // namespace plnav
