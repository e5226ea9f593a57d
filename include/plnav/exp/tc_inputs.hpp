#pragma once
/// @file tc_inputs.hpp
/// From an LS run to the tightly coupled smoother's measurements with the TC run's options:
/// fgo::TightOptions mapped onto the one assembly path in src/gnss (signal_epochs(),
/// plnav/gnss/signal_epochs.hpp: single differences with a base, undifferenced without).
/// Model: docs/fgo.md "Tight coupling".

#include <string>
#include <vector>

#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/signal_epochs.hpp"

namespace plnav::exp {

/// What the assembly left out and found (SignalRowCounts: "doppler_missing", "no_base_epoch",
/// per-satellite ephemeris failures, clock jumps).
using TcInputCounts = SignalRowCounts;

/// tight.use_doppler, doppler_sigma_m_s, clock_jumps (repair / off) and estimate_pl_clock as
/// SignalRowOptions; validates tc (InputError naming the option).
SignalRowOptions signal_row_options(const fgo::TightOptions& tc);

/// signal_epochs(run, in, opt, signal_row_options(tc), counts): run from run_least_squares(in,
/// opt) with opt.keep_rows; single differences when the run had a base, else undifferenced.
std::vector<GnssEpoch> tc_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                 const fgo::TightOptions& tc, TcInputCounts* counts = nullptr);

/// The TC run's clock-jump line for a summary: "clock jumps: 2 repaired (t = ... +1 ms, ...)",
/// "clock jumps: 1 NOT repaired (tight.clock_jumps: off) (t = ...)", plus the clock resets;
/// "clock jumps: none" when there were none.
std::string clock_jump_summary(const fgo::TightResult& r);

}  // namespace plnav::exp
