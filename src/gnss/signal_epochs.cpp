/// @file signal_epochs.cpp
/// LS rows (LsEpochResult::rows) -> the tightly coupled rows, single-differenced or
/// undifferenced, with the receiver clock-jump repair (plnav/gnss/signal_epochs.hpp).

#include "plnav/gnss/signal_epochs.hpp"

#include <cmath>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/pl_config.hpp"

namespace plnav {
namespace {

/// How far a stale approximate antenna (the latest LS fix) may be from the rover per second of
/// its age: 100 m/s, above any road vehicle (docs/reliability.md "Receiver clock jumps").
constexpr double kStaleFixSpeed_m_s = 100.0;
/// Before the first LS fix the base stands in for the rover: single differences assume a short
/// baseline (tens of km at most for a common atmosphere), so 50 km.
constexpr double kNoFixBudget_m = 50000.0;

/// The clock-jump step of the measurement path (docs/fgo.md "Clock jumps"): the epoch's coarse
/// clocks at the latest LS fix (SD: the base before the first fix) go to the causal detector;
/// with repair the accumulated steps are removed from the pseudoranges, and an undecidable epoch
/// resets the TC clock. Undifferenced, before any fix there is no antenna to take the coarse
/// clocks at: the detector sees no signals (keeps its reference).
class JumpRepair {
 public:
  JumpRepair(bool repair, bool undifferenced, const Eigen::Vector3d& base_ecef_m)
      : repair_(repair), have_p_(!undifferenced), p_(base_ecef_m) {}
  void apply(GnssEpoch& e, SignalRowCounts& cnt) {
    double budget_m = kNoFixBudget_m;
    if (e.has_fix) {
      p_ = e.fix_p_ant_ecef_m;
      t_fix_ = e.t_s;
      have_fix_ = have_p_ = true;
    }
    if (have_fix_) budget_m = kStaleFixSpeed_m_s * (e.t_s - t_fix_);
    std::vector<double> offsets;
    offsets.reserve(e.pseudoranges.size());
    for (const PseudorangeRow& s : e.pseudoranges) {
      if (!have_p_ || s.bias == RowBias::kPlClock) continue;  // no antenna / an unknown clock
      offsets.push_back(clock_residual_m(s, p_));
    }
    const ClockJumpDecision d = det_.add(e.t_s, offsets, budget_m);
    if (d.kind == ClockJumpKind::kJump || d.kind == ClockJumpKind::kUndecidable)
      cnt.clock_jumps.push_back({e.t_s, d.step_ms, d.kind});
    e.clock_jump_ms = d.step_ms;
    if (!repair_) return;
    e.clock_jump_repaired = d.kind == ClockJumpKind::kJump;
    e.clock_reset = d.kind == ClockJumpKind::kUndecidable;
    for (PseudorangeRow& s : e.pseudoranges)
      s.observed_m -= static_cast<double>(d.total_ms) * kClockJump_m;
  }

 private:
  bool repair_;
  bool have_p_;
  ClockJumpDetector det_;
  Eigen::Vector3d p_;
  double t_fix_ = 0.0;
  bool have_fix_ = false;
};

/// The terms both modes share: transmitter, observed, constant, troposphere scale, signal name.
PseudorangeRow common_row(const LsMeasurement& m) {
  PseudorangeRow p;
  p.signal = m.pl ? m.pl->id : m.id.to_string();
  p.pseudolite = m.kind == TransmitterKind::kPseudolite;
  p.tx_ecef_m = m.tx_ecef_m;
  p.observed_m = m.observed_m;
  // The rover-side PL troposphere is proportional to the range: re-evaluated in the factor.
  p.constant_m = m.correction_m - m.tropo_at_linearisation_m;
  p.range_scale = 1.0 + m.tropo_per_m;
  return p;
}

/// Single difference; sigma as LS weighted it, else (an LS row without an elevation) the
/// elevation at the base.
PseudorangeRow sd_pseudorange(const LsMeasurement& m, const LsInputs& in, const LsRunOptions& opt) {
  PseudorangeRow p = common_row(m);
  if (p.pseudolite) {
    p.bias = RowBias::kPlHardware;
    p.bias_name = "PL";
  }
  p.sigma_m = m.sigma_m;
  if (!(p.sigma_m > 0.0)) {
    double el = 0.0, az = 0.0;
    elevation_azimuth(in.base_ecef_m, m.tx_ecef_m, el, az);
    p.sigma_m = p.pseudolite ? opt.ls.pl_sigma_m * kSdSigmaFactor
                             : kSdSigmaFactor * satellite_sigma_m(opt.ls, el);
  }
  return p;
}

/// Undifferenced; false when the row has no weight (counted by the caller).
bool ud_pseudorange(const LsMeasurement& m, const LsInputs& in, const SignalRowOptions& o,
                    PseudorangeRow& p) {
  p = common_row(m);
  p.sigma_m = m.resolved_sigma_m;
  if (m.pl) {
    if (o.estimate_pl_clock) {
      p.bias = RowBias::kPlClock;
      p.bias_name = m.pl->id;
    } else if (!m.pl->clock_bias_given) {
      throw InputError(in.pl_config ? in.pl_config->path : "pl.yaml", m.pl->line,
                       "pseudolite " + m.pl->id +
                           " has no clock_bias_m: an undifferenced tight coupling needs the PL "
                           "clock (give clock_bias_m for a synchronised PL, or set "
                           "tight.estimate_pl_clock: true)");
    }
    // A known clock (clock_bias_m) is inside correction_m as −clock_bias_m (a PL ahead of GPS
    // shortens its pseudoranges); with a PL clock state the state is clock_bias_m − c·dt_pl.
  } else if (m.clock_group >= 2) {
    p.bias = RowBias::kSystem;
    p.bias_name = std::string(1, system_letter(m.id.sys));
  }
  return p.sigma_m > 0.0;
}

/// The range rate of row m, or false with the reason counted.
bool range_rate(const LsMeasurement& m, const std::string& signal, const LsInputs& in, bool sd,
                double sigma_m_s, RangeRateRow& rr, SignalRowCounts& cnt) {
  if (!std::isfinite(m.doppler_rover_hz) || (sd && !std::isfinite(m.doppler_base_hz))) {
    ++cnt.skipped["doppler_missing"];
    return false;
  }
  if (!std::isfinite(m.wavelength_m)) {
    ++cnt.skipped["doppler_no_wavelength"];
    return false;
  }
  rr.signal = signal;
  rr.tx_ecef_m = m.tx_ecef_m;
  rr.sigma_m_s = sigma_m_s;
  rr.tx_vel_m_s = m.tx_vel_ecef_m_s;
  if (sd) {
    rr.observed_m_s = -m.wavelength_m * (m.doppler_rover_hz - m.doppler_base_hz);
    if (m.kind == TransmitterKind::kSatellite)
      rr.constant_m_s = (m.tx_ecef_m - in.base_ecef_m).normalized().dot(rr.tx_vel_m_s);
  } else {
    rr.observed_m_s = -m.wavelength_m * m.doppler_rover_hz;
    rr.constant_m_s = m.sat_clock_drift_m_s;  // 0 for a pseudolite
  }
  return true;
}

}  // namespace

std::vector<GnssEpoch> signal_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                     const SignalRowOptions& o, SignalRowCounts* counts) {
  const bool sd = run.single_difference;
  if (sd && !in.base) throw InputError("signal rows: a single-difference run without a base");
  if (!opt.keep_rows) throw InputError("tight coupling: the LS run did not keep its rows");
  if (o.use_doppler && !(o.doppler_sigma_m_s > 0.0 && std::isfinite(o.doppler_sigma_m_s)))
    throw InputError("signal rows: the Doppler sigma must be finite and > 0 m/s");
  SignalRowCounts local;
  SignalRowCounts& cnt = counts ? *counts : local;
  cnt.no_ephemeris = run.ephemeris_failures_by_signal;
  std::vector<GnssEpoch> out;
  out.reserve(run.epochs.size());
  JumpRepair jumps(o.repair_clock_jumps, !sd, in.base_ecef_m);
  for (const LsEpochResult& r : run.epochs) {
    if (sd && (r.base_epoch == SIZE_MAX || r.rover_epoch == SIZE_MAX)) {
      ++cnt.skipped["no_base_epoch"];
      continue;
    }
    GnssEpoch e;
    e.t_s = r.time.seconds();
    e.undifferenced = !sd;
    if (has_position(r.status)) {
      e.has_fix = true;
      e.fix_p_ant_ecef_m = r.solution.p_ecef_m;
    }
    for (const LsMeasurement& m : r.rows) {
      PseudorangeRow p;
      if (sd) {
        p = sd_pseudorange(m, in, opt);
      } else if (!ud_pseudorange(m, in, o, p)) {
        ++cnt.skipped["no_elevation"];
        continue;
      }
      e.pseudoranges.push_back(p);
      RangeRateRow rr;
      // An unsynchronised PL's oscillator offset (a TCXO's 1e-6: 300 m/s) is in its undifferenced
      // Doppler and has no state: its range rate would pull the drift and the velocity.
      if (o.use_doppler && p.bias == RowBias::kPlClock) {
        ++cnt.skipped["doppler_pl_clock_drift_unknown"];
        continue;
      }
      if (o.use_doppler && range_rate(m, p.signal, in, sd, o.doppler_sigma_m_s, rr, cnt))
        e.range_rates.push_back(rr);
    }
    jumps.apply(e, cnt);
    cnt.pseudoranges += static_cast<long>(e.pseudoranges.size());
    cnt.range_rates += static_cast<long>(e.range_rates.size());
    if (e.pseudoranges.size() < 4) ++cnt.epochs_below_4;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace plnav
