/// @file cycle_slips.cpp
/// Cycle-slip detection per (transmitter, band, receiver) from the carrier rows
/// (plnav/rtk/cycle_slips.hpp). Thresholds and their measured quiet levels: docs/rtk.md
/// "Cycle slips".

#include "plnav/rtk/cycle_slips.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plnav/core/error.hpp"
#include "plnav/core/median.hpp"

namespace plnav::rtk {
namespace {

constexpr double kSlipNaN = std::numeric_limits<double>::quiet_NaN();
/// Fewest contiguous signals of one receiver for its common mode (the median) to be removed:
/// with three, one slipped signal cannot move the median beyond the other two.
constexpr size_t kSlipMinCommonMode = 3;
/// Fewest contiguous signals for the epoch's own Doppler noise scale (a MAD of fewer values is
/// too rough; the receiver's last scale is kept instead).
constexpr size_t kSlipMinScale = 5;
/// MAD to standard deviation of a Gaussian.
constexpr double kSlipMadToSigma = 1.4826;

std::string slip_key(const SatId& id, int band, bool base) {
  return id.to_string() + "/" + std::to_string(band) + (base ? "/base" : "/rover");
}

/// Median of v (v non-empty); 0 with fewer than kSlipMinCommonMode values (no common mode).
double slip_common_mode(std::vector<double> v) {
  if (v.size() < kSlipMinCommonMode) return 0.0;
  return mean_of_two_median(std::move(v));
}

const CarrierObs& slip_obs(const CarrierSignal& s, bool base) {
  return base ? s.base : s.rover;
}

void slip_bump(std::map<std::string, double>& m, const char* name, double v) {
  double& x = m[name];
  x = std::max(x, v);
}

}  // namespace

/// One signal of one receiver at this epoch: its track (null: new arc or gap) and the raw test
/// statistics before the receiver's common mode is removed.
struct SlipDetector::Pending {
  size_t sat = 0, sig = 0;
  Track* track = nullptr;
  double dt_s = 0.0;
  bool contiguous = false;          ///< The track is from the previous epoch.
  double doppler_res_m = kSlipNaN;  ///< λ(ΔΦ + D̄·Δt) (m).
  double code_phase_jump_m = kSlipNaN;
};

SlipDetector::SlipDetector(const SlipOptions& opt) : opt_(opt) {
  opt_.validate();
}

std::vector<std::vector<uint32_t>> SlipDetector::update(const CarrierEpoch& e) {
  if (have_prev_epoch_) {
    const double dt = e.t_s - t_prev_epoch_s_;
    if (!(dt > 0.0))
      throw InputError("cycle slips: epoch times must increase (" + std::to_string(e.t_s) +
                       " after " + std::to_string(t_prev_epoch_s_) + ")");
    spacing_s_ = spacing_s_ > 0.0 ? std::min(spacing_s_, dt) : dt;
  }
  std::vector<std::vector<uint32_t>> bits(e.sats.size());
  for (size_t i = 0; i < e.sats.size(); ++i)
    bits[i].assign(e.sats[i].signals.size(), 0u);
  test_receiver(e, false, bits);
  test_receiver(e, true, bits);
  static const std::pair<uint32_t, const char*> kNames[] = {{kSlipLli, "lli"},
                                                            {kSlipHalfCycle, "half_cycle"},
                                                            {kSlipDoppler, "doppler"},
                                                            {kSlipGeometryFree, "geometry_free"},
                                                            {kSlipCodePhase, "code_phase"},
                                                            {kSlipGap, "gap"},
                                                            {kSlipNewArc, "new_arc"}};
  for (const auto& sat : bits)
    for (uint32_t b : sat)
      for (const auto& [bit, name] : kNames)
        if (b & bit) ++counts_[name];
  t_prev_epoch_s_ = e.t_s;
  have_prev_epoch_ = true;
  return bits;
}

void SlipDetector::test_receiver(const CarrierEpoch& e, bool base,
                                 std::vector<std::vector<uint32_t>>& bits) {
  std::vector<Pending> pend;
  // 1. Per signal: LLI, new arc, gap, and the raw Doppler and code-minus-phase statistics.
  for (size_t i = 0; i < e.sats.size(); ++i) {
    const CarrierSat& sat = e.sats[i];
    for (size_t j = 0; j < sat.signals.size(); ++j) {
      const CarrierSignal& s = sat.signals[j];
      if (!s.rover.has_phase() || !s.base.has_phase()) continue;  // history kept
      const CarrierObs& o = slip_obs(s, base);
      uint32_t b = 0;
      if (o.lli & 1) b |= kSlipLli;
      if (o.lli & 2) b |= kSlipHalfCycle;
      Pending p;
      p.sat = i;
      p.sig = j;
      const std::string key = slip_key(sat.id, s.band, base);
      const auto it = tracks_.find(key);
      const bool is_new = it == tracks_.end();
      Track& tr = is_new ? tracks_[key] : it->second;  // map nodes stay where they are
      if (is_new) {
        b |= kSlipNewArc;
      } else if (e.t_s - tr.t_s - spacing_s_ > opt_.max_gap_s) {
        b |= kSlipGap;
      } else {
        p.track = &tr;
        p.dt_s = e.t_s - tr.t_s;
        p.contiguous = have_prev_epoch_ && tr.t_s == t_prev_epoch_s_;
        // RINEX signs: the phase grows with the range, the Doppler is positive approaching.
        const double d_bar_hz = 0.5 * (o.doppler_hz + tr.doppler_hz);
        p.doppler_res_m = s.wavelength_m * (o.phase_cyc - tr.phase_cyc + d_bar_hz * p.dt_s);
        p.code_phase_jump_m = (o.code_m - s.wavelength_m * o.phase_cyc) - tr.code_minus_phase_m;
      }
      bits[i][j] |= b;
      pend.push_back(p);
    }
  }
  // 2. The receiver's common mode (its clock's frequency wander between the Doppler instants
  // and the phase interval; a clock jump): the median over the contiguous signals.
  std::vector<double> dop, cmp;
  for (const Pending& p : pend) {
    if (!p.contiguous) continue;
    if (std::isfinite(p.doppler_res_m)) dop.push_back(p.doppler_res_m);
    if (std::isfinite(p.code_phase_jump_m)) cmp.push_back(p.code_phase_jump_m);
  }
  const double dop_cm = slip_common_mode(dop), cmp_cm = slip_common_mode(cmp);
  double& dop_scale_m = doppler_scale_m_[base ? 1 : 0];
  if (dop.size() >= kSlipMinScale) {
    for (double& r : dop)
      r = std::abs(r - dop_cm);
    dop_scale_m = kSlipMadToSigma * slip_common_mode(dop);
  }
  for (const Pending& p : pend) {
    if (!p.track) continue;
    const CarrierSignal& s = e.sats[p.sat].signals[p.sig];
    if (std::isfinite(p.doppler_res_m)) {
      const double r = std::abs(p.doppler_res_m - (p.contiguous ? dop_cm : 0.0)) / s.wavelength_m;
      const double stat = r / std::max(1.0, p.dt_s);  // threshold scaled with the spacing
      slip_bump(max_stat_, "doppler_cyc", stat);
      const double noise_cyc = opt_.doppler_noise_factor * dop_scale_m / s.wavelength_m;
      if (stat > std::max(opt_.doppler_threshold_cyc, noise_cyc))
        bits[p.sat][p.sig] |= kSlipDoppler;
    }
    if (std::isfinite(p.code_phase_jump_m)) {
      const double jump = std::abs(p.code_phase_jump_m - (p.contiguous ? cmp_cm : 0.0));
      slip_bump(max_stat_, "code_phase_m", jump);
      if (jump > opt_.code_phase_threshold_m) bits[p.sat][p.sig] |= kSlipCodePhase;
    }
  }
  // 3. Geometry-free λ_a Φ_a − λ_b Φ_b per satellite, the first phased band a against each
  // other band b: a jump flags both.
  for (size_t k = 0; k < pend.size();) {
    size_t end = k;
    while (end < pend.size() && pend[end].sat == pend[k].sat)
      ++end;
    const CarrierSat& sat = e.sats[pend[k].sat];
    const CarrierSignal& a = sat.signals[pend[k].sig];
    const double la = a.wavelength_m * slip_obs(a, base).phase_cyc;
    for (size_t m = k + 1; m < end; ++m) {
      const CarrierSignal& b = sat.signals[pend[m].sig];
      const double gf = la - b.wavelength_m * slip_obs(b, base).phase_cyc;
      Track* tb = pend[m].track;
      if (pend[k].track && tb && tb->geometry_free_ref_band == a.band &&
          std::isfinite(tb->geometry_free_m) && pend[k].dt_s == pend[m].dt_s) {
        const double jump = std::abs(gf - tb->geometry_free_m);
        slip_bump(max_stat_, "geometry_free_m", jump);
        if (jump > opt_.geometry_free_threshold_m + opt_.geometry_free_rate_m_s * pend[m].dt_s) {
          bits[pend[k].sat][pend[k].sig] |= kSlipGeometryFree;
          bits[pend[m].sat][pend[m].sig] |= kSlipGeometryFree;
        }
      }
      Track& t = tracks_[slip_key(sat.id, b.band, base)];
      t.geometry_free_m = gf;
      t.geometry_free_ref_band = a.band;
    }
    Track& ta = tracks_[slip_key(sat.id, a.band, base)];
    ta.geometry_free_m = kSlipNaN;
    ta.geometry_free_ref_band = 0;
    k = end;
  }
  // 4. The new history.
  for (const Pending& p : pend) {
    const CarrierSat& sat = e.sats[p.sat];
    const CarrierSignal& s = sat.signals[p.sig];
    const CarrierObs& o = slip_obs(s, base);
    Track& t = tracks_[slip_key(sat.id, s.band, base)];
    t.t_s = e.t_s;
    t.phase_cyc = o.phase_cyc;
    t.doppler_hz = o.doppler_hz;
    t.code_minus_phase_m = o.code_m - s.wavelength_m * o.phase_cyc;
  }
}

}  // namespace plnav::rtk
