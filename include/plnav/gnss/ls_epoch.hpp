#pragma once
/// @file ls_epoch.hpp
/// From RINEX observations to least-squares epochs: undifferenced SPP (broadcast satellite
/// clock, TGD, Klobuchar, Saastamoinen) and single differences rover - base with the base at a
/// known position. Pseudolites are recognised by the RINEX satellite id of the PL config (those
/// ids are never used as real satellites). Behaviour, options and counts: docs/ls.md.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/gnss/ephemeris.hpp"
#include "plnav/gnss/least_squares.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/gnss/range_model.hpp"
#include "plnav/gnss/selection.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav {

/// Options of a least-squares run (one rover file, optionally one base file).
struct LsRunOptions {
  /// Pseudorange codes in order of preference; per system the first one the file's header has
  /// is used (e.g. {C1C} or {C1C, C1X}).
  std::vector<ObsCode> codes = {obs_code("C1C")};
  SelectionOptions selection;
  LsOptions ls;
  /// SPP models (ionosphere, troposphere, carrier). In single-difference mode the atmosphere is
  /// taken to cancel unless sd_model_atmosphere is true (then the modelled rover - base
  /// difference of I + T is applied, useful for baselines of tens of km).
  RangeModelOptions models;
  bool sd_model_atmosphere = false;
  /// Give the pseudolites their own bias unknown (clock group 1): in SPP the clock of
  /// unsynchronised PLs; in single differences (the PL clock cancels) a rover/base receiver
  /// hardware-delay difference between the GPS and the PL channels.
  bool estimate_pl_bias = false;
  /// Give every pseudolite its own clock unknown (clock group kPlClockGroupBase + its RINEX
  /// PRN): unsynchronised PLs with clocks of their own, whose rows then carry no position
  /// information within one epoch. The undifferenced tight coupling's LS start values when it
  /// estimates the PL clocks (tight.estimate_pl_clock). Takes precedence over estimate_pl_bias.
  bool pl_clock_per_pl = false;
  /// Give every non-GPS satellite system its own bias unknown (clock group 2 + system index):
  /// GPS-Galileo time offset and receiver inter-system biases. Only matters with --systems GE.
  bool estimate_system_bias = true;
  /// Carrier smoothing of the code (Hatch filter) over this many epochs, per receiver and
  /// satellite, with the phase of the same band and attribute (C1C -> L1C). 0 or 1: off.
  /// The filter restarts on loss of lock, missing phase, a gap above smoothing_max_gap_s, or a
  /// code-carrier jump over 10 m.
  int smoothing_epochs = 0;
  double smoothing_max_gap_s = 5.0;
  /// Rover and base epochs are paired when their time tags differ by at most this (s).
  double match_tolerance_s = 0.1;
  /// The approximate rover position is recomputed and the epoch solved again while the solution
  /// is farther than this (m) from the position the models were evaluated at.
  double relinearise_m = 50.0;
  /// Keep each epoch's selected rows in LsEpochResult::rows (the tightly coupled smoother's
  /// measurements), also for epochs without a position.
  bool keep_rows = false;
  /// When valid: Klobuchar coefficients used instead of LsInputs::klobuchar (the nav header's),
  /// for a nav file without ION ALPHA/BETA or GPSA/GPSB (`plnav ls --iono-coeffs`,
  /// experiment key ls.iono_coeffs; klobuchar_from_values()).
  KlobucharCoefficients klobuchar_override;
};

/// Why an epoch has no position, or that it has one. The CSV "status" column.
enum class LsEpochStatus : uint8_t {
  kOk,
  kChi2Flagged,  ///< Solution kept, χ² test failed (flag mode).
  kChi2Rejected,
  kTooFewSignals,
  kNoEphemeris,  ///< Too few signals, and some were lost for missing/unusable ephemeris.
  kSingularGeometry,
  kNotConverged,
  kNoBaseEpoch,  ///< Single differences: no base epoch within the match tolerance.
};
/// "ok", "chi2_flagged", "chi2_rejected", "too_few_signals", "no_ephemeris",
/// "singular_geometry", "not_converged", "no_base_epoch".
const char* to_string(LsEpochStatus s);
inline bool has_position(LsEpochStatus s) {
  return s == LsEpochStatus::kOk || s == LsEpochStatus::kChi2Flagged;
}

/// One rover epoch's outcome.
struct LsEpochResult {
  GpsTime time;  ///< Rover time tag (receiver time, GPS scale).
  LsEpochStatus status = LsEpochStatus::kTooFewSignals;
  LsSolution solution;  ///< Position fields meaningful when has_position(status).
  /// With LsRunOptions::keep_rows: the rows the selection kept in the final pass (models at
  /// that pass's approximate position), whatever the status.
  std::vector<LsMeasurement> rows;
  /// Rover and base epoch indices of the rows (SIZE_MAX for the base without one).
  size_t rover_epoch = SIZE_MAX, base_epoch = SIZE_MAX;
};

/// A whole run: one result per rover epoch, in rover order, and what was left out.
struct LsRun {
  std::vector<LsEpochResult> epochs;
  /// Signals left out, per reason, summed over epochs ("no_code", "not_at_base",
  /// "ephemeris_no_ephemeris", "ephemeris_unhealthy", "below_elev_mask", ...).
  std::map<std::string, long> skipped_signals;
  std::map<std::string, long> epochs_by_status;  ///< Count per LsEpochStatus word.
  /// The "ephemeris_*" signals of skipped_signals per satellite ("G10" -> epochs): which
  /// satellites a nav file lacks (or has unhealthy / out of validity).
  std::map<std::string, long> ephemeris_failures_by_signal;
  bool single_difference = false;
  /// Where the Klobuchar coefficients came from: "nav" (the nav header), "option"
  /// (LsRunOptions::klobuchar_override), "none" (neither had them), or "not_used" (the run
  /// models no ionosphere: single differences without sd_model_atmosphere, or ionosphere off).
  std::string iono_source;
  /// Epochs with a position solved without the ionosphere correction the run asked for (no
  /// coefficients in the nav file and no override): the counted warning of docs/ls.md.
  long epochs_without_iono = 0;
};

/// The inputs of a run. base may be null (SPP); then base_ecef_m is ignored.
struct LsInputs {
  const RinexObs* rover = nullptr;
  const RinexObs* base = nullptr;
  Eigen::Vector3d base_ecef_m = Eigen::Vector3d::Zero();  ///< Base antenna position, ECEF (m).
  const EphemerisStore* ephemeris = nullptr;
  KlobucharCoefficients klobuchar;
  const PlConfig* pl_config = nullptr;  ///< May be null: no pseudolites.
};

/// Solves every rover epoch. Throws InputError only for inconsistent inputs (no rover, no
/// ephemeris store, a selected PL name that the config does not have).
LsRun run_least_squares(const LsInputs& in, const LsRunOptions& opt);

/// Parses "C1C" or "C1C,C1X" (throws InputError on a code that is not 3 characters); what
/// names the input in the message ("--code" on the command line, a config's key path).
std::vector<ObsCode> parse_code_list(const std::string& text, const std::string& what = "--code");

}  // namespace plnav
