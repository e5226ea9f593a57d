#pragma once
/// @file clock_jump_inject.hpp
/// A u-blox-style receiver clock reset injected into observations in memory: from epoch time
/// `from` on, every C1C gains steps_ms · c·1 ms and every L1C steps_ms · c·1 ms / λ_L1 cycles
/// (code and phase alike); Doppler and time tags stay. That is a jump of the receiver clock by
/// steps_ms milliseconds (docs/reliability.md "Receiver clock jumps").

#include "plnav/core/constants.hpp"
#include "plnav/gnss/clock_jumps.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav::test {

/// Returns the number of pseudoranges changed.
inline long inject_clock_jump(RinexObs& obs, const GpsTime& from, int steps_ms) {
  const double jump_m = steps_ms * kClockJump_m;
  const double lambda_m = kSpeedOfLight_m_s / kFreqL1_Hz;
  long changed = 0;
  for (ObsEpoch& e : obs.epochs) {
    if (e.time < from - 1e-6) continue;
    for (SatObservations& s : e.sats) {
      const char letter = system_letter(s.sat.sys);
      const int c = obs.header.find(letter, obs_code("C1C"));
      const int l = obs.header.find(letter, obs_code("L1C"));
      if (c >= 0 && size_t(c) < s.values.size() && s.values[size_t(c)].valid()) {
        s.values[size_t(c)].value += jump_m;
        ++changed;
      }
      if (l >= 0 && size_t(l) < s.values.size() && s.values[size_t(l)].valid())
        s.values[size_t(l)].value += jump_m / lambda_m;
    }
  }
  return changed;
}

}  // namespace plnav::test
