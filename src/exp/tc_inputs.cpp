/// @file tc_inputs.cpp
/// LS rows (LsEpochResult::rows) -> PseudorangeRow; D1C -> RangeRateRow.

#include "plnav/exp/tc_inputs.hpp"

#include <cmath>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/clock_jumps.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav::exp {
namespace {

/// A single difference combines two pseudoranges of equal sigma (as LS: ls_epoch.cpp).
const double kSdSigmaFactor = std::sqrt(2.0);

double obs_value(const ObsEpoch& e, const SatId& sat, int column) {
  if (column < 0) return std::nan("");
  for (const SatObservations& s : e.sats)
    if (s.sat == sat)
      return static_cast<size_t>(column) < s.values.size() ? s.values[size_t(column)].value
                                                           : std::nan("");
  return std::nan("");
}

PseudorangeRow pseudorange_of(const LsMeasurement& m, const LsInputs& in, const LsRunOptions& opt) {
  PseudorangeRow p;
  p.signal = m.id.to_string();
  p.pseudolite = m.kind == TransmitterKind::kPseudolite;
  if (p.pseudolite) {
    p.bias = RowBias::kPlHardware;
    p.bias_name = "PL";
  }
  if (p.pseudolite && in.pl_config) {
    if (const PseudoliteConfig* pl = in.pl_config->find_sat(m.id)) p.signal = pl->id;
  }
  p.tx_ecef_m = m.tx_ecef_m;
  p.observed_m = m.observed_m;
  // The rover-side PL troposphere is proportional to the range: re-evaluated in the factor.
  p.constant_m = m.correction_m - m.tropo_at_linearisation_m;
  p.range_scale = 1.0 + m.tropo_per_m;
  p.sigma_m = m.sigma_m;
  if (!(p.sigma_m > 0.0)) {
    // LS left the weight to its per-iteration elevation: use the elevation at the base.
    double el = 0.0, az = 0.0;
    elevation_azimuth(in.base_ecef_m, m.tx_ecef_m, el, az);
    p.sigma_m = p.pseudolite ? opt.ls.pl_sigma_m * kSdSigmaFactor
                             : kSdSigmaFactor * satellite_sigma_m(opt.ls, el);
  }
  return p;
}

/// How far a stale approximate antenna (the latest LS fix) may be from the rover per second of
/// its age: 100 m/s, above any road vehicle (docs/reliability.md "Receiver clock jumps").
constexpr double kStaleFixSpeed_m_s = 100.0;
/// Before the first LS fix the base stands in for the rover: single differences assume a short
/// baseline (tens of km at most for a common atmosphere), so 50 km.
constexpr double kNoFixBudget_m = 50000.0;

/// The clock-jump step of the measurement path (docs/fgo.md "Clock jumps"): the epoch's coarse
/// clocks at the latest LS fix go to the causal detector; with repair the accumulated steps are
/// removed from the pseudoranges, and an undecidable epoch resets the TC clock.
class JumpRepair {
 public:
  JumpRepair(const fgo::TightOptions& tc, const Eigen::Vector3d& base_ecef_m)
      : repair_(tc.clock_jumps == fgo::ClockJumps::kRepair), p_(base_ecef_m) {}
  void apply(GnssEpoch& e, TcInputCounts& cnt) {
    double budget_m = kNoFixBudget_m;
    if (e.has_fix) {
      p_ = e.fix_p_ant_ecef_m;
      t_fix_ = e.t_s;
      have_fix_ = true;
    }
    if (have_fix_) budget_m = kStaleFixSpeed_m_s * (e.t_s - t_fix_);
    std::vector<double> offsets;
    offsets.reserve(e.pseudoranges.size());
    for (const PseudorangeRow& s : e.pseudoranges)
      offsets.push_back(s.observed_m - s.constant_m - s.range_scale * (s.tx_ecef_m - p_).norm());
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
  ClockJumpDetector det_;
  Eigen::Vector3d p_;
  double t_fix_ = 0.0;
  bool have_fix_ = false;
};

}  // namespace

std::vector<GnssEpoch> tc_epochs(const LsRun& run, const LsInputs& in, const LsRunOptions& opt,
                                 const fgo::TightOptions& tc, TcInputCounts* counts) {
  if (!in.base || !run.single_difference)
    throw InputError("tight coupling needs a base station (single differences): no base file");
  if (!opt.keep_rows) throw InputError("tight coupling: the LS run did not keep its rows");
  tc.validate();
  TcInputCounts local;
  TcInputCounts& cnt = counts ? *counts : local;
  const ObsCode d1c = obs_code("D1C");
  std::vector<GnssEpoch> out;
  out.reserve(run.epochs.size());
  JumpRepair jumps(tc, in.base_ecef_m);
  for (const LsEpochResult& r : run.epochs) {
    if (r.base_epoch == SIZE_MAX || r.rover_epoch == SIZE_MAX) {
      ++cnt.skipped["no_base_epoch"];
      continue;
    }
    GnssEpoch e;
    e.t_s = r.time.seconds();
    if (has_position(r.status)) {
      e.has_fix = true;
      e.fix_p_ant_ecef_m = r.solution.p_ecef_m;
    }
    const ObsEpoch& re = in.rover->epochs[r.rover_epoch];
    const ObsEpoch& be = in.base->epochs[r.base_epoch];
    for (const LsMeasurement& m : r.rows) {
      e.pseudoranges.push_back(pseudorange_of(m, in, opt));
      if (!tc.use_doppler) continue;
      const char letter = system_letter(m.id.sys);
      const double dr = obs_value(re, m.id, in.rover->header.find(letter, d1c));
      const double db = obs_value(be, m.id, in.base->header.find(letter, d1c));
      if (!std::isfinite(dr) || !std::isfinite(db)) {
        ++cnt.skipped["doppler_missing"];
        continue;
      }
      RangeRateRow rr;
      rr.signal = e.pseudoranges.back().signal;
      rr.tx_ecef_m = m.tx_ecef_m;
      rr.sigma_m_s = tc.doppler_sigma_m_s;
      const double lambda_m = kSpeedOfLight_m_s / kFreqL1_Hz;  // GPS L1 C/A and E1-like PLs
      rr.observed_m_s = -lambda_m * (dr - db);
      if (m.kind == TransmitterKind::kSatellite) {
        const Eigen::Vector3d to_sat = m.tx_ecef_m - in.base_ecef_m;
        const GpsTime t_tx = r.time - to_sat.norm() / kSpeedOfLight_m_s;
        const SatStateResult st = in.ephemeris->sat_state(m.id, t_tx);
        if (!st) {
          ++cnt.skipped["doppler_no_ephemeris"];
          continue;
        }
        rr.tx_vel_m_s = st.state->velocity_ecef_m_s;
        rr.constant_m_s = to_sat.normalized().dot(rr.tx_vel_m_s);
      }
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
