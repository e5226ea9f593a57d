#pragma once
/// @file signal_epochs.hpp
/// The one measurement-assembly path of the tightly coupled smoothers: from an LS run with its
/// rows kept (LsRunOptions::keep_rows) to GnssEpoch rows (plnav/gnss/signal_rows.hpp), single-
/// differenced when the run had a base, undifferenced (one receiver) otherwise. The rows are the
/// LS selection's final pass (same signals, same models, same weights as LS); the range rates
/// come from the Doppler of each code's own band and attribute (C1C -> D1C, C5Q -> D5Q) that the
/// LS rows carry. Model and keys: docs/fgo.md "Tight coupling".

#include <map>
#include <string>
#include <vector>

#include "plnav/gnss/clock_jumps.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/signal_rows.hpp"

namespace plnav {

/// What the rows carry besides the LS rows themselves (the TC run file maps tight.* onto it).
struct SignalRowOptions {
  /// Range-rate rows from the Doppler (tight.use_doppler).
  bool use_doppler = true;
  /// Sigma of a range-rate row (m/s), > 0: of the single difference, or of one receiver's
  /// range rate in undifferenced mode (tight.doppler_sigma_m_s).
  double doppler_sigma_m_s = 0.1;
  /// Remove detected receiver clock jumps from the pseudoranges and mark undecidable epochs
  /// as clock resets (tight.clock_jumps: repair); false: detect and report only.
  bool repair_clock_jumps = true;
  /// Undifferenced only: every pseudolite gets its own clock state (RowBias::kPlClock,
  /// bias_name its id; tight.estimate_pl_clock). False: the PL clock is known, pl.yaml's
  /// clock_bias_m in constant_m, and a PL without clock_bias_m is an InputError.
  bool estimate_pl_clock = true;
};

/// What the assembly left out and found.
struct SignalRowCounts {
  /// Rows or epochs left out, by reason: "no_base_epoch" (SD epochs), "doppler_missing" (no
  /// Doppler of the code's signal at the rover or the base: the pseudorange is kept),
  /// "doppler_no_wavelength" (a band without a known carrier, e.g. GLONASS FDMA),
  /// "no_elevation" (an undifferenced row without a weight: no position known yet).
  std::map<std::string, long> skipped;
  /// Satellite signals the LS run dropped for lack of a usable ephemeris, per satellite
  /// ("G10" -> epochs): a nav file without that satellite shows here by name.
  std::map<std::string, long> no_ephemeris;
  long pseudoranges = 0, range_rates = 0;
  long epochs_below_4 = 0;  ///< Epochs with fewer than four pseudoranges.
  /// Receiver clock jumps and undecidable epochs the path found (docs/fgo.md "Clock jumps"),
  /// in time order.
  std::vector<ClockJumpEvent> clock_jumps;
};

/// run must come from run_least_squares(in, opt) with opt.keep_rows (InputError otherwise).
/// One GnssEpoch per rover epoch (SD: per rover epoch with a base epoch), in rover order; LS
/// positions become GnssEpoch::has_fix (start values only).
///
/// Single differences (run.single_difference): rows as the LS rows (observed P_r − P_b,
/// constant −(base range) (+ atmosphere difference)), pseudolites RowBias::kPlHardware "PL" (a
/// rover/base receiver hardware-delay difference: the PL clock cancels), range rate
/// −λ (D_r − D_b) with constant u_base·v_tx.
///
/// Undifferenced: observed P_r, constant_m the SPP correction (−c·dt_sat + c·TGD + I + T;
/// Sagnac in tx_ecef_m), non-GPS satellites RowBias::kSystem named by the system letter ("E")
/// when LS estimates system biases (LsRunOptions::estimate_system_bias), pseudolites see
/// SignalRowOptions::estimate_pl_clock; range rate −λ D_r with constant c·(satellite clock
/// drift) (PL: 0). Rows without a weight (no position known yet) are skipped and counted.
///
/// Receiver clock jumps are detected causally in both modes (ClockJumpDetector on each epoch's
/// coarse clocks at the latest LS fix; undifferenced PL-clock rows, whose clock is unknown, are
/// not used for the detection) and, with repair, removed from every pseudorange.
std::vector<GnssEpoch> signal_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                     const SignalRowOptions& rows,
                                     SignalRowCounts* counts = nullptr);

}  // namespace plnav
