/// @file receiver_class.cpp
/// The estimator's receiver-class table (docs/ls.md "Receiver classes"): every figure with its
/// unit, range and source in one row.

#include "plnav/gnss/receiver_class.hpp"

#include <cmath>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/yaml_reader.hpp"

namespace plnav {

namespace {

using RC = ReceiverClass;

/// The min of every row is the lower plausibility limit of its kind (limits.hpp: 1 um range
/// sigma, 1 um/s range-rate sigma, 1e-15 SI noise density, 1 ms correlation time), so no row
/// can be set to 1e-300; the max its upper one.
/// The measurements on the real recordings (bench/receiver_class_cmc.py, DESIGN.md §4c) and
/// the literature figures behind every value; columns ublox, sdr, geodetic.
const std::vector<ReceiverClassField> kFields = {
    {"doppler_moving_m_s",
     "m/s",
     &RC::doppler_moving_m_s,
     {0.17, 0.10, 0.05},
     limits::kMinVelocitySigma_m_s,
     10.0,
     "range-rate sigma of one moving receiver (undifferenced)",
     "ublox: u-blox F9P handheld walk, residuals against RTK after the epoch's clock drift, "
     "0.15-0.19 m/s, white at 1 Hz (DESIGN.md §4c); sdr, geodetic: no moving recording at hand, "
     "2x and 4x their static figure (assumed: a moving antenna is several times worse)"},
    {"doppler_static_m_s",
     "m/s",
     &RC::doppler_static_m_s,
     {0.02, 0.05, 0.012},
     limits::kMinVelocitySigma_m_s,
     10.0,
     "range-rate sigma of one static receiver (the base)",
     "ublox: F9P static 0.018 m/s (DESIGN.md §4c); sdr: FLL thermal noise (Kaplan & Hegarty, "
     "Understanding GPS, 2nd ed., ch. 5) at T = 20 ms, B_n = 2 Hz, 40 dB-Hz: 0.23 Hz = "
     "0.043 m/s; geodetic: Septentrio mosaic-X5 static pair, 0.017 m/s single-differenced / "
     "sqrt(2) (DESIGN.md §4c)"},
    {"sat_sigma_a_m",
     "m",
     &RC::sat_sigma_a_m,
     {0.15, 0.6, 0.12},
     limits::kMinRangeSigma_m,
     100.0,
     "code sigma, constant term a of a^2 + b^2/sin^2(el)",
     "code-minus-carrier RMS (bench/receiver_class_cmc.py): ublox, F9P walk 0.21 m at "
     "45-50 dB-Hz = sqrt(2) a at zenith; geodetic, mosaic-X5 pair 0.13 m at 45-50 dB-Hz and "
     "0.48 m at 35-40 dB-Hz = 4 a at 15 deg; sdr: DLL thermal noise (Kaplan & Hegarty ch. 5), "
     "B_L = 2 Hz, d = 0.5 chip, T = 1 ms, 48 dB-Hz: 0.84 m = sqrt(2) a"},
    {"sat_sigma_b_m",
     "m",
     &RC::sat_sigma_b_m,
     {0.15, 0.6, 0.12},
     limits::kMinRangeSigma_m,
     100.0,
     "code sigma, elevation term b",
     "b = a (the equal-term shape of RTKLIB's default error model)"},
    {"pl_sigma_m",
     "m",
     &RC::pl_sigma_m,
     {1.73, 6.91, 1.38},
     limits::kMinRangeSigma_m,
     1000.0,
     "pseudolite code sigma",
     "no PL recording at hand: the class's satellite sigma at the weighting's 5 deg clamp, "
     "a sqrt(1 + 1/sin^2(5 deg)), as PLs arrive at or below the horizon with ground multipath"},
    {"clock_white_frequency_m_sqrt_s",
     "m/sqrt(s)",
     &RC::clock_white_frequency_m_sqrt_s,
     {0.1, 0.1, 0.1},
     limits::kMinNoiseDensity,
     1e3,
     "receiver clock white-frequency density sqrt(q_wf)",
     "TCXO h0 = 2e-19 (Brown & Hwang, Introduction to Random Signals and Applied Kalman "
     "Filtering, clock model): c sqrt(h0/2) = 0.095 m/sqrt(s)"},
    {"clock_random_walk_frequency_m_s_sqrt_s",
     "m/s/sqrt(s)",
     &RC::clock_random_walk_frequency_m_s_sqrt_s,
     {0.3, 0.2, 0.2},
     limits::kMinNoiseDensity,
     1e3,
     "receiver clock random-walk-frequency density sqrt(q_rw)",
     "sdr, geodetic: TCXO h-2 = 2e-20 (Brown & Hwang): c sqrt(2 pi^2 h-2) = 0.19 m/s/sqrt(s); "
     "ublox: the F9P walk's drift changes up to 0.8 m/s epoch to epoch (DESIGN.md §4c) as "
     "3 sigma over 1 s"},
    {"multipath_tau_s",
     "s",
     &RC::multipath_tau_s,
     {15.0, 15.0, 5.0},
     limits::kMinWindow_s,
     86400.0,
     "correlation time of the code error (LC whitening tau, TC inflation)",
     "code-minus-carrier autocorrelation (bench/receiver_class_cmc.py): F9P walk 0.66 at 1 s, "
     "0.53 at 5 s, 0.36 at 10 s: tau 15-20 s for the correlated part (a lower bound: each arc "
     "is detrended over <= 134 s); mosaic-X5 static 0.60 at 3 s, 0.32 at 5 s: tau 5 s; sdr: "
     "no recording, the u-blox figure (the antenna's surroundings set it)"},
};

double rms(double a, double b) {
  return std::sqrt(0.5 * (a * a + b * b));
}

}  // namespace

const std::vector<ReceiverClassField>& receiver_class_fields() {
  return kFields;
}

std::string receiver_class_list() {
  std::string s;
  for (const std::string_view n : kReceiverClassNames)
    s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

ReceiverClass receiver_class(std::string_view name) {
  for (size_t k = 0; k < kReceiverClassNames.size(); ++k) {
    if (kReceiverClassNames[k] != name) continue;
    ReceiverClass c;
    c.name = std::string(name);
    for (const ReceiverClassField& f : kFields)
      c.*f.member = f.value[k];
    return c;
  }
  throw InputError(
      fmt::format("unknown receiver class '{}' (valid: {})", name, receiver_class_list()));
}

std::string receiver_class_key(const yaml::Reader& r, const YAML::Node& map, const std::string& key,
                               const std::string& def) {
  const YAML::Node n = map[key];
  if (!n) return def;
  const std::string v = r.text(n, key);
  for (const std::string_view name : kReceiverClassNames)
    if (name == v) return v;
  r.fail_key(n, key,
             fmt::format("unknown receiver class '{}' (valid: {})", v, receiver_class_list()));
}

double ar1_variance_factor(double tau_s, double interval_s) {
  const double rho = std::exp(-interval_s / tau_s);
  // 1 - rho as -expm1(-dt/tau): no cancellation when tau >> dt.
  return (1.0 + rho) / -std::expm1(-interval_s / tau_s);
}

ReceiverPairDefaults receiver_pair_defaults(const ReceiverClass& rover, const ReceiverClass& base) {
  ReceiverPairDefaults d;
  d.rover_class = rover.name;
  d.base_class = base.name;
  d.sat_sigma_a_m = rms(rover.sat_sigma_a_m, base.sat_sigma_a_m);
  d.sat_sigma_b_m = rms(rover.sat_sigma_b_m, base.sat_sigma_b_m);
  d.pl_sigma_m = rms(rover.pl_sigma_m, base.pl_sigma_m);
  d.sd_doppler_sigma_m_s = std::hypot(rover.doppler_moving_m_s, base.doppler_static_m_s);
  d.sd_clock_white_frequency_m_sqrt_s =
      std::hypot(rover.clock_white_frequency_m_sqrt_s, base.clock_white_frequency_m_sqrt_s);
  d.sd_clock_random_walk_frequency_m_s_sqrt_s = std::hypot(
      rover.clock_random_walk_frequency_m_s_sqrt_s, base.clock_random_walk_frequency_m_s_sqrt_s);
  d.multipath_tau_s = rover.multipath_tau_s;
  d.position_cov_scale = ar1_variance_factor(d.multipath_tau_s, kReceiverClassEpochInterval_s);
  d.pseudorange_sigma_scale = std::sqrt(d.position_cov_scale);
  return d;
}

const ReceiverPairDefaults& default_receiver_pair() {
  static const ReceiverPairDefaults d = [] {
    const ReceiverClass c = receiver_class(kDefaultReceiverClass);
    return receiver_pair_defaults(c, c);
  }();
  return d;
}

std::string receiver_class_markdown() {
  std::string s = "| field | unit |";
  for (const std::string_view n : kReceiverClassNames)
    s += fmt::format(" `{}` |", n);
  s += " meaning | source |\n|---|---|";
  for (size_t k = 0; k < kReceiverClassNames.size(); ++k)
    s += "---|";
  s += "---|---|\n";
  for (const ReceiverClassField& f : kFields) {
    s += fmt::format("| `{}` | {} |", f.name, f.unit);
    for (const double v : f.value)
      s += fmt::format(" {:g} |", v);
    s += fmt::format(" {} | {} |\n", f.meaning, f.source);
  }
  return s;
}

}  // namespace plnav
