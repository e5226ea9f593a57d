#pragma once
/// @file receiver_class.hpp
/// Receiver classes on the estimator side (DESIGN.md §4c): the documented error figures the
/// least squares, the loosely coupled position weighting and the tight coupling assume for a
/// receiver they are not told more about. One table holds every figure of every class with its
/// unit, range and source (receiver_class_fields(); printed in docs/ls.md "Receiver classes" by
/// receiver_class_markdown(), a test keeps the two equal). The simulator has its own classes
/// (src/sim): no value here is read from a scenario.
///
/// Keys: `plnav ls --receiver-class`, `plnav fuse` `gnss.receiver_class` /
/// `gnss.base_receiver_class`, `plnav run` `receiver_class` / `base_receiver_class`. An explicit
/// option key (ls.sat_sigma_a_m, tight.doppler_sigma_m_s, ...) overrides the class value.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Node;
}

namespace plnav {

namespace yaml {
class Reader;
}

/// One receiver class: the per-receiver (undifferenced) figures of the table.
struct ReceiverClass {
  std::string name;
  double doppler_moving_m_s = 0.0;  ///< Range-rate sigma of a moving antenna (m/s).
  double doppler_static_m_s = 0.0;  ///< Range-rate sigma of a static antenna (m/s).
  /// Code weighting sigma^2 = a^2 + b^2 / sin^2(el) (m), and the pseudolite code sigma (m).
  double sat_sigma_a_m = 0.0, sat_sigma_b_m = 0.0, pl_sigma_m = 0.0;
  /// Receiver clock: white-frequency density sqrt(q_wf) (m/sqrt(s)) and random-walk-frequency
  /// density sqrt(q_rw) (m/s/sqrt(s)).
  double clock_white_frequency_m_sqrt_s = 0.0, clock_random_walk_frequency_m_s_sqrt_s = 0.0;
  /// Correlation time of the code error (multipath) of the rover antenna (s): first-order
  /// Gauss-Markov, the tau of the LC whitening and of the TC pseudorange inflation.
  double multipath_tau_s = 0.0;
};

/// The class names in table order; the first is the default ("ublox").
inline constexpr std::array<std::string_view, 3> kReceiverClassNames = {"ublox", "sdr", "geodetic"};
inline constexpr std::string_view kDefaultReceiverClass = kReceiverClassNames[0];
/// The class defaults assume one LS / TC epoch per second (s). Recordings at other rates set
/// solver.position_whitening and tight.pseudorange_sigma_scale themselves.
inline constexpr double kReceiverClassEpochInterval_s = 1.0;

/// One row of the table: a field of ReceiverClass with its value for each class.
struct ReceiverClassField {
  std::string_view name;  ///< Field name (also the option-key stem it feeds).
  std::string_view unit;
  double ReceiverClass::*member;
  std::array<double, kReceiverClassNames.size()> value;  ///< In kReceiverClassNames order.
  double min, max;  ///< Plausible range (a test checks every value lies in (min, max]).
  std::string_view meaning;
  std::string_view source;  ///< Data sheet, literature or measurement, per class.
};
const std::vector<ReceiverClassField>& receiver_class_fields();

/// The class named name; InputError listing the valid names when unknown.
ReceiverClass receiver_class(std::string_view name);
/// "ublox, sdr, geodetic".
std::string receiver_class_list();
/// Reads map[key] as a class name (absent: def); unknown names fail at file:line with the valid
/// names.
std::string receiver_class_key(const yaml::Reader& r, const YAML::Node& map, const std::string& key,
                               const std::string& def);

/// The variance factor of the mean of AR(1) samples (DESIGN.md §4, docs/run.md "Position
/// weighting"): errors first-order Gauss-Markov with correlation time tau_s, sampled every
/// interval_s, rho = exp(-interval_s / tau_s): (1 + rho) / (1 - rho) = coth(interval_s /
/// (2 tau_s)). Both arguments > 0.
double ar1_variance_factor(double tau_s, double interval_s);

/// The estimator's defaults for a rover and a base of given classes (single differences rover
/// minus base; without a base, SPP uses the rover's figures alone).
struct ReceiverPairDefaults {
  std::string rover_class, base_class;
  /// LS weighting per undifferenced pseudorange such that the single difference's sigma
  /// sqrt(2) * sigma equals sqrt(rover^2 + base^2): the RMS of the two classes (m).
  double sat_sigma_a_m = 0.0, sat_sigma_b_m = 0.0, pl_sigma_m = 0.0;
  /// Single-differenced range rate: sqrt(rover moving^2 + base static^2) (m/s).
  double sd_doppler_sigma_m_s = 0.0;
  /// Relative clock c(dt_r - dt_b): the rover's and base's densities add in variance.
  double sd_clock_white_frequency_m_sqrt_s = 0.0, sd_clock_random_walk_frequency_m_s_sqrt_s = 0.0;
  double multipath_tau_s = 0.0;  ///< The rover's (s).
  /// LC position covariance scale: ar1_variance_factor(tau, kReceiverClassEpochInterval_s).
  double position_cov_scale = 1.0;
  /// TC pseudorange sigma inflation: sqrt(position_cov_scale), the same AR(1) factor on a sigma.
  double pseudorange_sigma_scale = 1.0;
};
ReceiverPairDefaults receiver_pair_defaults(const ReceiverClass& rover, const ReceiverClass& base);
/// receiver_pair_defaults(kDefaultReceiverClass, kDefaultReceiverClass), computed once.
const ReceiverPairDefaults& default_receiver_pair();

/// The table as Markdown (one row per field, one column per class), as docs/ls.md holds it.
std::string receiver_class_markdown();

}  // namespace plnav
