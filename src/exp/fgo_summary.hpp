#pragma once
/// @file fgo_summary.hpp
/// Internal: parts of the fgo stage's TC summary line (fgo_stage.cpp) that scripts parse, here
/// so tests can pin their wording (tests/exp/tc_summary_wording_test.cpp).
#include <string>

#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav::exp::detail {

/// The carrier-phase part of a TC summary: rows, arcs, slips, the integer fix, fixed nodes; for
/// the fixed lag its per-update AR counts, and with tight.ar_prior_hold_updates "N held
/// relations into the prior, M prior conflicts" (bench/tc_phase_fl_seeds.sh reads N and M from
/// fields 1 and 7 of that phrase).
std::string carrier_phase_summary(const fgo::TightResult& r, const PhaseRowCounts& pc);

}  // namespace plnav::exp::detail
