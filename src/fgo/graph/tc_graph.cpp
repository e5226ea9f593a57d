#include "tc_graph.hpp"

#include <algorithm>
#include <cmath>

#include "plnav/core/error.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/median.hpp"

namespace plnav::fgo {

void TightOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("fuse: tight.") + name + " must be a finite number > 0 (got " +
                       std::to_string(v) + ")");
  };
  positive(clock_white_frequency_m_sqrt_s, "clock_white_frequency_m_sqrt_s");
  positive(clock_random_walk_frequency_m_s_sqrt_s, "clock_random_walk_frequency_m_s_sqrt_s");
  positive(prior_clock_m, "prior_clock_m");
  positive(prior_clock_drift_m_s, "prior_clock_drift_m_s");
  positive(pl_bias_rw_m_sqrt_s, "pl_bias_rw_m_sqrt_s");
  positive(prior_pl_bias_m, "prior_pl_bias_m");
  positive(system_bias_rw_m_sqrt_s, "system_bias_rw_m_sqrt_s");
  positive(prior_system_bias_m, "prior_system_bias_m");
  positive(pl_clock_rw_m_sqrt_s, "pl_clock_rw_m_sqrt_s");
  positive(prior_pl_clock_m, "prior_pl_clock_m");
  positive(loss_scale, "loss_scale");
  positive(doppler_sigma_m_s, "doppler_sigma_m_s");
  positive(pseudorange_sigma_scale, "pseudorange_sigma_scale");
  positive(phase_sigma_m, "phase_sigma_m");
  positive(phase_sigma_scale, "phase_sigma_scale");
  positive(phase_mp_sigma_m, "phase_mp_sigma_m");
  if (!(phase_mp_tau_s >= 0.0) || !std::isfinite(phase_mp_tau_s))
    throw InputError("fuse: tight.phase_mp_tau_s must be a finite number >= 0 (got " +
                     std::to_string(phase_mp_tau_s) + ")");
  if (!(ar_ratio_threshold >= 1.0) || !std::isfinite(ar_ratio_threshold))
    throw InputError("fuse: tight.ar_ratio_threshold must be a finite number >= 1 (got " +
                     std::to_string(ar_ratio_threshold) + ")");
  if (ar_prior_hold_updates < 0)
    throw InputError("fuse: tight.ar_prior_hold_updates must be >= 0 (got " +
                     std::to_string(ar_prior_hold_updates) + ")");
  if (!(phase_bridge_gap_s >= 0.0) || !std::isfinite(phase_bridge_gap_s))
    throw InputError("fuse: tight.phase_bridge_gap_s must be a finite number >= 0 (got " +
                     std::to_string(phase_bridge_gap_s) + ")");
  if (!(fixed_max_sigma_m >= 0.0) || !std::isfinite(fixed_max_sigma_m))
    throw InputError("fuse: tight.fixed_max_sigma_m must be a finite number >= 0 (got " +
                     std::to_string(fixed_max_sigma_m) + ")");
  if (fixed_min_dd < 1)
    throw InputError("fuse: tight.fixed_min_dd must be >= 1 (got " + std::to_string(fixed_min_dd) +
                     ")");
  if (ar_min_ambiguities < 1)
    throw InputError("fuse: tight.ar_min_ambiguities must be >= 1 (got " +
                     std::to_string(ar_min_ambiguities) + ")");
  if (!(ar_min_success_rate >= 0.0 && ar_min_success_rate <= 1.0))
    throw InputError("fuse: tight.ar_min_success_rate must be in [0, 1] (got " +
                     std::to_string(ar_min_success_rate) + ")");
}

void set_undifferenced_defaults(const ReceiverClass& rover, TightOptions& t) {
  t.clock_white_frequency_m_sqrt_s = rover.clock_white_frequency_m_sqrt_s;
  t.clock_random_walk_frequency_m_s_sqrt_s = rover.clock_random_walk_frequency_m_s_sqrt_s;
  t.doppler_sigma_m_s = rover.doppler_moving_m_s;
  t.pseudorange_sigma_scale =
      std::sqrt(ar1_variance_factor(rover.multipath_tau_s, kReceiverClassEpochInterval_s));
  t.prior_clock_drift_m_s = kUdPriorClockDrift_m_s;
}

namespace detail {

void validate_epochs(const std::vector<GnssEpoch>& epochs) {
  for (size_t k = 0; k < epochs.size(); ++k) {
    const GnssEpoch& e = epochs[k];
    const std::string where = "fuse: GNSS epoch " + std::to_string(k);
    if (!std::isfinite(e.t_s)) throw InputError(where + ": time is not finite");
    if (k > 0 && !(e.t_s > epochs[k - 1].t_s))
      throw InputError(where + ": time not strictly increasing");
    if (e.has_fix && !e.fix_p_ant_ecef_m.allFinite())
      throw InputError(where + ": LS position is not finite");
    for (const PseudorangeRow& s : e.pseudoranges) {
      if (!s.tx_ecef_m.allFinite() || !std::isfinite(s.observed_m) ||
          !std::isfinite(s.constant_m) || !(s.range_scale > 0.0) || !std::isfinite(s.range_scale))
        throw InputError(where + ", signal " + s.signal + ": pseudorange term not finite");
      if (!(s.sigma_m > 0.0) || !std::isfinite(s.sigma_m))
        throw InputError(where + ", signal " + s.signal + ": sigma must be > 0");
    }
    for (const PhaseRow& s : e.phases) {
      if (!s.tx_ecef_m.allFinite() || !std::isfinite(s.observed_m) ||
          !std::isfinite(s.constant_m) || !(s.range_scale > 0.0) || !std::isfinite(s.range_scale))
        throw InputError(where + ", phase " + s.arc + ": carrier-phase term not finite");
      if (!(s.sigma_m > 0.0) || !std::isfinite(s.sigma_m) || !(s.wavelength_m > 0.0) ||
          !std::isfinite(s.wavelength_m))
        throw InputError(where + ", phase " + s.arc + ": sigma and wavelength must be > 0");
    }
    for (const RangeRateRow& s : e.range_rates) {
      if (!s.tx_ecef_m.allFinite() || !s.tx_vel_m_s.allFinite() || !std::isfinite(s.observed_m_s) ||
          !std::isfinite(s.constant_m_s))
        throw InputError(where + ", signal " + s.signal + ": range-rate term not finite");
      if (!(s.sigma_m_s > 0.0) || !std::isfinite(s.sigma_m_s))
        throw InputError(where + ", signal " + s.signal + ": range-rate sigma must be > 0");
    }
  }
}

std::vector<double> epoch_times(const std::vector<GnssEpoch>& epochs) {
  std::vector<double> t;
  t.reserve(epochs.size());
  for (const GnssEpoch& e : epochs)
    t.push_back(e.t_s);
  return t;
}

std::vector<Anchor> anchors_of(const std::vector<GnssEpoch>& epochs) {
  std::vector<Anchor> a;
  a.reserve(epochs.size());
  for (const GnssEpoch& e : epochs)
    a.push_back({e.t_s, e.has_fix, e.fix_p_ant_ecef_m});
  return a;
}

bool clock_from_signals(const GnssEpoch& e, const Eigen::Vector3d& p_ant, double* clock_m) {
  std::vector<double> r;
  r.reserve(e.pseudoranges.size());
  // Undifferenced: a PL clock or a system bias can be ~1e5 m; the rows without one (GPS) give
  // the receiver clock when there are any.
  bool any_plain = false;
  for (const PseudorangeRow& s : e.pseudoranges)
    any_plain = any_plain || (s.bias != RowBias::kSystem && s.bias != RowBias::kPlClock);
  for (const PseudorangeRow& s : e.pseudoranges) {
    if (any_plain && (s.bias == RowBias::kSystem || s.bias == RowBias::kPlClock)) continue;
    r.push_back(clock_residual_m(s, p_ant));
  }
  if (r.empty()) return false;
  *clock_m = upper_median(std::move(r));
  return true;
}

std::vector<Eigen::Vector2d> interpolate_clocks(const std::vector<double>& t,
                                                const std::vector<double>& c,
                                                const std::vector<bool>& known) {
  const size_t n = t.size();
  std::vector<size_t> idx;
  for (size_t k = 0; k < n; ++k)
    if (known[k]) idx.push_back(k);
  std::vector<Eigen::Vector2d> out(n, Eigen::Vector2d::Zero());
  if (idx.empty()) return out;
  if (idx.size() == 1) {
    for (auto& o : out)
      o = Eigen::Vector2d(c[idx[0]], 0.0);
    return out;
  }
  size_t seg = 0;  // segment [idx[seg], idx[seg + 1]]
  for (size_t k = 0; k < n; ++k) {
    while (seg + 2 < idx.size() && idx[seg + 1] <= k)
      ++seg;
    const size_t a = idx[seg], b = idx[seg + 1];
    const double slope = (c[b] - c[a]) / (t[b] - t[a]);
    out[k] = Eigen::Vector2d(known[k] ? c[k] : c[a] + slope * (t[k] - t[a]), slope);
  }
  return out;
}

void report_clock_jumps(const std::vector<GnssEpoch>& epochs, TightResult& out) {
  SmootherReport& rep = out.smoother.report;
  for (const GnssEpoch& e : epochs) {
    const auto when = [&] { return GpsTime::from_seconds(e.t_s).to_string(1); };
    if (e.clock_reset && ++out.clock_resets <= 5)
      rep.warnings.push_back("receiver clock: the step at " + when() +
                             " could not be decided; the clock state restarts there" +
                             (out.clock_resets == 5 ? " (further ones only counted)" : ""));
    if (e.clock_jump_ms == 0) continue;
    out.clock_jump_times_s.push_back(e.t_s);
    out.clock_jump_steps_ms.push_back(e.clock_jump_ms);
    if (e.clock_jump_repaired) {
      ++out.clock_jumps_repaired;
      continue;
    }
    ++out.clock_jumps_unrepaired;
    ++rep.trust_warnings;
    rep.warnings.push_back("not trustworthy: a receiver clock jump of " +
                           std::to_string(e.clock_jump_ms) + " ms at " + when() +
                           " is not repaired (tight.clock_jumps: off): every pseudorange of the "
                           "epoch and after is off by that many times 299792.458 m");
  }
}

}  // namespace detail
}  // namespace plnav::fgo
