#pragma once
/// @file pl_config.hpp
/// Pseudolite (ground transmitter) configuration, read from YAML. Format, keys, units and
/// defaults: docs/models.md ("Pseudolite configuration"); example: examples/pl_example.yaml.
///
///   pseudolites:
///     - id: PL01              # name used on the command line (--pls PL01)
///       sat: E51              # RINEX satellite id its signal is recorded under
///       llh_deg_m: [48.0801, 11.6402, 560.0]   # or ecef_m: [x, y, z]
///       troposphere: true     # optional, default true
///       sigma_m: 0.5          # optional, default: the solver's PL sigma
///       clock_bias_m: 0.0     # optional, c * dt_pl (m), default 0 (see clock_bias_given)
///
/// Every error (YAML syntax, unknown key, duplicate id or sat, both or neither position forms,
/// a non-number, a value out of range) throws plnav::InputError naming the file and line.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/core/geodesy.hpp"
#include "plnav/core/sat_id.hpp"

namespace plnav {

/// One ground transmitter.
struct PseudoliteConfig {
  std::string id;  ///< e.g. "PL01"; unique in a file.
  SatId sat;       ///< RINEX satellite id of its signal, e.g. E51; unique in a file.
  Eigen::Vector3d position_ecef_m = Eigen::Vector3d::Zero();  ///< Antenna phase centre, ECEF (m).
  Llh position_llh;               ///< The same point, geodetic (deg, deg, m ellipsoidal).
  bool troposphere = true;        ///< Apply the short-path troposphere (pseudolite_troposphere_m).
  std::optional<double> sigma_m;  ///< Measurement sigma (m); absent: the solver's default.
  double clock_bias_m = 0.0;      ///< Transmitter clock c * dt_pl (m), positive = ahead of GPS.
  /// The file gave clock_bias_m (a known, synchronised PL clock). Absent: 0 for least squares
  /// and single differences (where the PL clock cancels), but an undifferenced tight coupling
  /// without tight.estimate_pl_clock refuses the PL (plnav/gnss/signal_rows.hpp).
  bool clock_bias_given = false;
  long line = 0;  ///< Line of the entry in its file (1-based), for messages.
  /// The file gave `ecef_m` (else `llh_deg_m`): pl_config_yaml prints that form, so the
  /// position reads back bit for bit.
  bool position_given_as_ecef = false;
};

/// A pseudolite configuration file.
struct PlConfig {
  std::string path;
  std::vector<PseudoliteConfig> pseudolites;  ///< In file order.

  /// Entry by id / by satellite id; nullptr when absent.
  const PseudoliteConfig* find_id(const std::string& id) const;
  const PseudoliteConfig* find_sat(const SatId& sat) const;
  /// The entries named in ids, in that order. An unknown id throws InputError (naming the id
  /// and the ids the file has).
  std::vector<PseudoliteConfig> subset(const std::vector<std::string>& ids) const;
};

/// Reads a pseudolite configuration file. Throws InputError (file and line) on any error,
/// including a file that cannot be opened.
PlConfig load_pl_config(const std::string& path);
/// Parses configuration text; source_name is used in error messages as the file name.
PlConfig parse_pl_config(const std::string& yaml_text, const std::string& source_name);
/// cfg as pl.yaml text (every key of every entry, the position in the form it was read in):
/// parse_pl_config reads it back to the same entries (all fields but `line`).
std::string pl_config_yaml(const PlConfig& cfg);
/// The markdown table (| key | unit | default | range | meaning |) of an entry's keys, from the
/// declarations the reader uses (docs/models.md's generated table).
std::string pl_config_keys_markdown();

}  // namespace plnav
