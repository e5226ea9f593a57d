/// @file tc_phase_rows.cpp
/// Carrier-phase rows of the tightly coupled batch (tight.carrier_phase; docs/fgo.md "Carrier
/// phase"): the carrier rows of the LS run (both receivers' phase per transmitter and band) as
/// single-differenced PhaseRow values on the TC epochs, a new arc whenever the slip detector
/// flags a signal. The graph never reads RINEX.

#include <algorithm>
#include <cmath>
#include <map>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/gnss/elevation_variance.hpp"
#include "plnav/rtk/cycle_slips.hpp"

namespace plnav::exp {

namespace {

/// Lowest elevation the weighting takes (rad): below it 1/sin² would explode.
constexpr double kTcpMinWeightElevation_rad = 5.0 * kDegToRad;

/// Sigma of the single difference (m): sqrt(2)·σ·sqrt(1 + 1/sin²el) (RTKLIB's error model with
/// a = b = σ, both receivers); a pseudolite, whose elevation says nothing of its path, the
/// zenith value sqrt(2)·σ·sqrt(2).
double tcp_sigma_m(const CarrierSat& s, double sigma_zenith_m) {
  if (s.pseudolite) return 2.0 * sigma_zenith_m;
  return std::sqrt(2.0 * elevation_variance_m2(sigma_zenith_m, sigma_zenith_m,
                                               kTcpMinWeightElevation_rad, s.elevation_rad));
}

/// Sigmas of the Doppler-predicted phase change at which the slip detector flags (a 1-in-15 000
/// false alarm for Gaussian noise); L1 wavelength (m) to express it in cycles.
constexpr double kSlipDopplerSigmas = 4.0;
constexpr double kTcpLambdaL1_m = 299792458.0 / 1575.42e6;
/// Time tags of the carrier and the TC epochs of one LS run agree to this (s).
constexpr double kTcpTimeMatch_s = 1e-6;

}  // namespace

rtk::SlipOptions slip_options(const fgo::TightOptions& tc) {
  rtk::SlipOptions o;
  // The Doppler test at the TC's own range-rate sigma (the receiver classes'): its default
  // 0.75 cycle is a geodetic receiver's quiet level; a u-blox class's Doppler (0.17 m/s single
  // difference) makes the Doppler-predicted phase change uncertain by ~0.9 cycle at 1 s, so
  // kSlipDopplerSigmas of that, never below the default.
  o.doppler_threshold_cyc =
      std::max(o.doppler_threshold_cyc, kSlipDopplerSigmas * tc.doppler_sigma_m_s / kTcpLambdaL1_m);
  // That threshold already follows the configured Doppler sigma; the per-epoch noise scale of
  // plnav rtk (a MAD over the epoch's signals) is too rough with the TC's few signals (4 GPS +
  // 2 PLs) and would hide a 7-cycle slip (TcPhaseRun.SevenCycleSlip...).
  o.doppler_noise_factor = 0.0;
  o.validate();
  return o;
}

void add_phase_rows(std::vector<GnssEpoch>& epochs, const LsRun& run, const LsInputs& in,
                    const LsRunOptions& opt, const fgo::TightOptions& tc, PhaseRowCounts* counts) {
  if (!in.base || !run.single_difference)
    throw InputError("tight.carrier_phase needs a base station (single differences)");
  PhaseRowCounts local;
  PhaseRowCounts& cnt = counts ? *counts : local;
  const std::vector<CarrierEpoch> carrier =
      carrier_epochs(run, in, opt, default_carrier_row_options(1));
  rtk::SlipDetector detector(slip_options(tc));
  std::map<std::string, int> arc_number;  // "G05/1" -> current arc number
  std::map<std::string, bool> restart;    // the next row of this signal starts a new arc
  size_t k = 0;                           // TC epoch cursor (both in rover order)
  for (const CarrierEpoch& ce : carrier) {
    // Every carrier epoch goes through the detector, matched or not: its history stays whole.
    const std::vector<std::vector<uint32_t>> bits = detector.update(ce);
    while (k < epochs.size() && epochs[k].t_s < ce.t_s - kTcpTimeMatch_s)
      ++k;
    const bool matched = k < epochs.size() && std::abs(epochs[k].t_s - ce.t_s) <= kTcpTimeMatch_s;
    if (!matched) ++cnt.skipped["no_match"];
    // A receiver clock jump (or an undecidable step) may step the phases too, by the same
    // c·1 ms on every signal, which the detector's common-mode removal cannot see: every arc
    // restarts there (counted "clock_jump").
    if (matched && (epochs[k].clock_jump_ms != 0 || epochs[k].clock_reset)) {
      for (auto& [key, n] : arc_number)
        restart[key] = true;
      ++cnt.slips["clock_jump"];
    }
    for (size_t i = 0; i < ce.sats.size(); ++i) {
      const CarrierSat& sat = ce.sats[i];
      for (size_t j = 0; j < sat.signals.size(); ++j) {
        const CarrierSignal& sig = sat.signals[j];
        const std::string name = (sat.pseudolite && sat.pl ? sat.pl->id : sat.id.to_string());
        const std::string key = name + "/" + std::to_string(sig.band);
        if (!sig.rover.has_phase() || !sig.base.has_phase()) {
          ++cnt.skipped["no_phase"];
          continue;
        }
        if (!(sig.wavelength_m > 0.0)) {
          ++cnt.skipped["no_wavelength"];
          continue;
        }
        const uint32_t b = bits[i][j];
        if (b & rtk::kSlipHalfCycle) {
          ++cnt.skipped["half_cycle"];
          restart[key] = true;
          continue;
        }
        auto [it, fresh] = arc_number.try_emplace(key, 0);
        if (fresh || b != 0 || restart[key]) {
          ++it->second;
          ++cnt.arcs;
          restart[key] = false;
        }
        if (!matched) continue;
        PhaseRow r;
        r.signal = name;
        r.pseudolite = sat.pseudolite;
        r.system = sat.pseudolite ? 'P' : system_letter(sat.id.sys);
        r.band = sig.band;
        r.arc = key + "/" + std::to_string(it->second);
        r.tx_ecef_m = sat.tx_rover_ecef_m;
        r.observed_m = sig.wavelength_m * (sig.rover.phase_cyc - sig.base.phase_cyc);
        r.range_scale = sat.range_scale;
        r.constant_m =
            -sat.range_scale * (sat.tx_base_ecef_m - in.base_ecef_m).norm() + sat.tx_clock_sd_m;
        r.wavelength_m = sig.wavelength_m;
        const auto code = std::find_if(epochs[k].pseudoranges.begin(), epochs[k].pseudoranges.end(),
                                       [&](const PseudorangeRow& p) { return p.signal == name; });
        if (code == epochs[k].pseudoranges.end()) {
          ++cnt.skipped["no_code_row"];
          continue;
        }
        r.sigma_m = tcp_sigma_m(sat, tc.phase_sigma_m) * tc.phase_sigma_scale;
        r.elevation_rad = sat.elevation_rad;
        epochs[k].phases.push_back(r);
        ++cnt.rows;
      }
    }
  }
  for (const auto& [name, n] : detector.counts())
    cnt.slips[name] += n;
}

}  // namespace plnav::exp
