/// @file tc_inputs.cpp
/// The TC run options (fgo::TightOptions) onto the one measurement-assembly path
/// (plnav/gnss/signal_epochs.hpp), and the clock-jump summary line.

#include "plnav/exp/tc_inputs.hpp"

namespace plnav::exp {

SignalRowOptions signal_row_options(const fgo::TightOptions& tc) {
  tc.validate();
  SignalRowOptions o;
  o.use_doppler = tc.use_doppler;
  o.doppler_sigma_m_s = tc.doppler_sigma_m_s;
  o.repair_clock_jumps = tc.clock_jumps == fgo::ClockJumps::kRepair;
  o.estimate_pl_clock = tc.estimate_pl_clock;
  return o;
}

std::vector<GnssEpoch> tc_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                 const fgo::TightOptions& tc, TcInputCounts* counts) {
  return signal_epochs(run, in, opt, signal_row_options(tc), counts);
}

std::string clock_jump_summary(const fgo::TightResult& r) {
  std::vector<ClockJumpEvent> jumps;
  for (size_t k = 0; k < r.clock_jump_times_s.size(); ++k)
    jumps.push_back({r.clock_jump_times_s[k], r.clock_jump_steps_ms[k], ClockJumpKind::kJump});
  if (jumps.empty() && r.clock_resets == 0) return "clock jumps: none";
  std::string s = "clock jumps: ";
  if (r.clock_jumps_unrepaired > 0)
    s += std::to_string(r.clock_jumps_unrepaired) + " NOT repaired (tight.clock_jumps: off)";
  if (r.clock_jumps_repaired > 0)
    s += (r.clock_jumps_unrepaired > 0 ? ", " : "") + std::to_string(r.clock_jumps_repaired) +
         " repaired";
  if (!jumps.empty()) {
    const std::string list = describe_clock_jumps(jumps);
    s += list.substr(list.find(' '));
  }
  if (r.clock_resets > 0)
    s += (jumps.empty() ? "" : ", ") + std::to_string(r.clock_resets) +
         " undecidable (clock state reset)";
  return s;
}

}  // namespace plnav::exp
