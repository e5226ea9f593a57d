#pragma once
/// @file tc_inputs.hpp
/// From an LS run to the tightly coupled smoother's measurements: per rover epoch with a base
/// epoch, the single-differenced pseudoranges that the LS selection kept (same signals, same
/// weights as LS, whether LS found a position or not) and, when both receivers recorded D1C
/// for them, the single-differenced range rates. Model: docs/fgo.md "Tight coupling".

#include <map>
#include <string>
#include <vector>

#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/clock_jumps.hpp"
#include "plnav/gnss/ls_epoch.hpp"

namespace plnav::exp {

/// What the conversion left out, by reason ("doppler_missing", "no_base_epoch", ...).
struct TcInputCounts {
  std::map<std::string, long> skipped;
  long pseudoranges = 0, range_rates = 0;
  long epochs_below_4 = 0;  ///< Epochs with fewer than four pseudoranges.
  /// Receiver clock jumps and undecidable epochs the measurement path found (docs/fgo.md
  /// "Clock jumps"), in time order.
  std::vector<ClockJumpEvent> clock_jumps;
};

/// run must come from run_least_squares(in, opt) with opt.keep_rows and a base (InputError
/// otherwise: "tight coupling needs a base station"). One GnssEpoch per rover epoch with a base
/// epoch, in rover order; LS positions become GnssEpoch::has_fix (start values only). Range
/// rates when tc.use_doppler, with sigma tc.doppler_sigma_m_s. Receiver clock jumps are
/// detected causally (ClockJumpDetector on each epoch's coarse clocks at the latest LS fix) and,
/// with tc.clock_jumps repair, removed from the pseudoranges (GnssEpoch::clock_jump_*).
std::vector<GnssEpoch> tc_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                 const fgo::TightOptions& tc, TcInputCounts* counts = nullptr);

/// The TC run's clock-jump line for a summary: "clock jumps: 2 repaired (t = ... +1 ms, ...)",
/// "clock jumps: 1 NOT repaired (tight.clock_jumps: off) (t = ...)", plus the clock resets;
/// "clock jumps: none" when there were none.
std::string clock_jump_summary(const fgo::TightResult& r);

}  // namespace plnav::exp
