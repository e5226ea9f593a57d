#pragma once
/// @file atmosphere.hpp
/// Propagation delays (m, positive = the signal arrives later, so the pseudorange is longer):
/// Klobuchar broadcast ionosphere (IS-GPS-200 20.3.3.5.2.5), Saastamoinen troposphere with a
/// standard atmosphere, and a short-path troposphere for ground transmitters (pseudolites).
/// Equations, constants and validity limits: docs/models.md.

#include <string>
#include <vector>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/rinex/nav_types.hpp"

namespace plnav {

/// Klobuchar ionospheric group delay on GPS L1 / Galileo E1 (m) for a receiver at geodetic
/// position rx (only lat/lon are used), towards a satellite at elevation_rad / azimuth_rad
/// (azimuth from north through east), at GPS time t (the model uses the local time of the
/// ionospheric pierce point). Returns 0 when the coefficients are not valid or el <= 0.
/// Other carriers: multiply by (f_L1 / f)^2 (iono_scale_to()).
double klobuchar_delay_m(const KlobucharCoefficients& coef, const Llh& rx, double elevation_rad,
                         double azimuth_rad, const GpsTime& t);

/// Plausibility bounds of user-given Klobuchar coefficients: |alpha_n| <= 1e-4 s/semicircle^n
/// (broadcast values are ~1e-8 s; 1e-4 s is 30 km of delay) and |beta_n| <= 1e7 s/semicircle^n
/// (broadcast ~1e5 s). A value outside is a unit mistake (e.g. the 2^-30 scaling not applied).
inline constexpr double kMaxKlobucharAlpha = 1e-4;
inline constexpr double kMaxKlobucharBeta = 1e7;

/// Klobuchar coefficients from 8 numbers a0,a1,a2,a3,b0,b1,b2,b3 in IS-GPS-200 units (alpha in
/// s, s/semicircle, s/semicircle^2, s/semicircle^3; beta likewise), as RINEX ION ALPHA/BETA
/// writes them. Throws InputError for a count other than 8, a non-finite value or one outside
/// the bounds above.
KlobucharCoefficients klobuchar_from_values(const std::vector<double>& values);
/// The same from the text "a0,a1,a2,a3,b0,b1,b2,b3" (what names the option in errors).
KlobucharCoefficients parse_klobuchar(const std::string& text, const std::string& what);

/// Factor (f_L1 / f)^2 that scales an L1 group delay to carrier frequency f (Hz).
double iono_scale_to(double freq_hz);

/// Meteorological state of the air at one place.
struct Atmosphere {
  double pressure_hpa = 1013.25;  ///< Total pressure (hPa).
  double temperature_k = 288.15;  ///< Temperature (K).
  double water_vapour_hpa = 0.0;  ///< Partial pressure of water vapour (hPa).
};

/// Standard atmosphere at a height above the ellipsoid (m; heights below 0 are taken as 0):
/// p = 1013.25 (1 - 2.2557e-5 h)^5.2568 hPa, T = 288.15 - 6.5e-3 h K, and water vapour from the
/// relative humidity (0..1; default 0.7 as RTKLIB) via the saturation pressure
/// 6.108 exp((17.15 T - 4684) / (T - 38.45)) hPa.
Atmosphere standard_atmosphere(double height_m, double relative_humidity = 0.7);

/// Saastamoinen zenith delays (m) at latitude lat_rad and height_m for the given atmosphere.
struct ZenithDelay {
  double hydrostatic_m = 0.0;
  double wet_m = 0.0;
  double total_m() const { return hydrostatic_m + wet_m; }
};
ZenithDelay saastamoinen_zenith(const Atmosphere& atm, double lat_rad, double height_m);

/// Slant tropospheric delay (m) of a satellite signal: Saastamoinen zenith delay of the standard
/// atmosphere at the receiver, mapped with 1/cos(z) = 1/sin(el). Returns 0 for el <= 0 (the
/// model is not valid there; a pseudolite uses pseudolite_troposphere_m()) and for receiver
/// heights outside [-100 m, 10 km] (the standard atmosphere does not describe them).
double saastamoinen_delay_m(const Llh& rx, double elevation_rad, double relative_humidity = 0.7);

/// Surface refractivity N_s (N-units, (n-1) * 1e6) of an atmosphere (Smith-Weintraub):
/// 77.6 p/T + 3.73e5 e/T^2, p and e in hPa, T in K. About 320-330 at sea level, 70 % humidity.
double surface_refractivity(const Atmosphere& atm);

/// Tropospheric delay (m) over a short near-horizontal path (ground transmitter to receiver):
/// N_s * 1e-6 * range_m, N_s from the standard atmosphere at height_m (the mean height of the
/// two ends). No elevation enters: valid for any geometry below ~1 km height difference.
double pseudolite_troposphere_m(double range_m, double height_m, double relative_humidity = 0.7);

}  // namespace plnav
