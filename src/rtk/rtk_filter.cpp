// The RTK filter's epoch loop: time update (kinematic reset to the code fix or static), the
// single-difference ambiguity arcs (opened from Φ − P/λ, restarted on a slip, retired after a
// gap), the solution of each epoch and run_rtk. Model: docs/rtk.md "The estimator".
#include <algorithm>
#include <cmath>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/gnss/elevation_variance.hpp"
#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// Position sigma (m) of the first epoch's prior around the rows' code fix (RTKLIB's VAR_POS:
/// 30 m); kinematic mode then uses position_rw_m_sqrt_s.
constexpr double kEngInitialPositionSigma_m = 30.0;
/// Fewer phase double differences than this: the epoch is reported as the code fix (Q = 4).
constexpr int kEngMinPhaseDd = 4;
/// Slip bits that start a new arc (the half-cycle bit only makes the arc float-only).
constexpr uint32_t kEngRestartBits =
    kSlipLli | kSlipDoppler | kSlipGeometryFree | kSlipCodePhase | kSlipGap | kSlipNewArc;

/// Undifferenced phase variance (m²) of one receiver: σ² = a² + b²/sin²(el); PL: constant.
double eng_phase_var_m2(const RtkOptions& o, const CarrierSat& s) {
  if (s.pseudolite) return o.pl_phase_sigma_m * o.pl_phase_sigma_m;
  // Held at 5°: below that the model is not meant to be used (elevation masks).
  constexpr double kMinElevation_rad = 5.0 * kDegToRad;
  return elevation_variance_m2(o.phase_sigma_a_m, o.phase_sigma_b_m, kMinElevation_rad,
                               s.elevation_rad);
}

/// The rows' code fix, when it has a finite one.
bool eng_has_fix(const CarrierEpoch& e) {
  return e.has_fix && e.fix_p_ecef_m.allFinite();
}

/// True when a transmitter, or a band of one, appears twice in e.
bool eng_has_duplicates(const CarrierEpoch& e) {
  for (size_t i = 0; i < e.sats.size(); ++i) {
    const auto& sig = e.sats[i].signals;
    for (size_t j = 0; j < i; ++j)
      if (e.sats[j].id.index() == e.sats[i].id.index()) return true;
    for (size_t a = 0; a < sig.size(); ++a)
      for (size_t b = 0; b < a; ++b)
        if (sig[a].band == sig[b].band) return true;
  }
  return false;
}

/// Drops every later copy of a transmitter and of a band within one; returns the signals
/// dropped.
long eng_drop_duplicates(CarrierEpoch& e) {
  long dropped = 0;
  std::vector<CarrierSat> kept;
  for (CarrierSat& s : e.sats) {
    const auto same = [&s](const CarrierSat& k) { return k.id.index() == s.id.index(); };
    if (std::any_of(kept.begin(), kept.end(), same)) {
      dropped += static_cast<long>(s.signals.size());
      continue;
    }
    std::vector<CarrierSignal> bands;
    for (const CarrierSignal& g : s.signals) {
      const auto band = [&g](const CarrierSignal& k) { return k.band == g.band; };
      if (std::any_of(bands.begin(), bands.end(), band))
        ++dropped;
      else
        bands.push_back(g);
    }
    s.signals = std::move(bands);
    kept.push_back(std::move(s));
  }
  e.sats = std::move(kept);
  return dropped;
}

}  // namespace

RtkFilter::Impl::Impl(const Eigen::Vector3d& base, const RtkOptions& o)
    : opt_(o), base_ecef_m_(base), slips_(o.slips) {
  opt_.validate();
  for (double& f : code_factor_applied_)
    f = opt_.code_noise_prior_factor;  // the state starts with the prior's code variance
  if (!base.allFinite()) throw InputError("rtk: the base position is not finite");
  slot_of_key_.assign(kEngKeyCount, -1);
  arc_number_.assign(kEngKeyCount, 0);
  x_ = Eigen::VectorXd::Zero(kEngPos);
  P_ = Eigen::MatrixXd::Zero(kEngPos, kEngPos);
}

void RtkFilter::Impl::ensure_capacity(int slots) {
  const int n_old = static_cast<int>(x_.size());
  const int n_new = kEngPos + slots;
  if (n_new <= n_old) return;
  x_.conservativeResize(n_new);
  x_.tail(n_new - n_old).setZero();
  P_.conservativeResize(n_new, n_new);
  P_.rightCols(n_new - n_old).setZero();
  P_.bottomRows(n_new - n_old).setZero();
  arcs_.resize(slots);
}

int RtkFilter::Impl::open_arc(int key, double t_s, double init_cyc, double sigma_cyc) {
  int slot = -1;
  for (size_t i = 0; i < arcs_.size(); ++i) {
    if (arcs_[i].key < 0) {
      slot = static_cast<int>(i);
      break;
    }
  }
  if (slot < 0) {
    slot = static_cast<int>(arcs_.size());
    // Grow by blocks so that a new satellite rarely reallocates the state.
    ensure_capacity(slot + 16);
  }
  const int k = kEngPos + slot;
  arcs_[slot] = EngArc{key, t_s, false, 0};
  slot_of_key_[key] = slot;
  ++arc_number_[key];
  x_(k) = init_cyc;
  P_.row(k).setZero();
  P_.col(k).setZero();
  P_(k, k) = sigma_cyc * sigma_cyc;
  count("arcs_started");
  return slot;
}

void RtkFilter::Impl::close_arc(int slot) {
  EngArc& a = arcs_[slot];
  if (a.key < 0) return;
  slot_of_key_[a.key] = -1;
  a = EngArc{};
  const int k = kEngPos + slot;
  x_(k) = 0.0;
  P_.row(k).setZero();
  P_.col(k).setZero();
}

void RtkFilter::Impl::retire_old_arcs(double t_s) {
  for (size_t i = 0; i < arcs_.size(); ++i) {
    // A gap is time without phase beyond the data's own spacing (30 s data has no gap).
    if (arcs_[i].key >= 0 && t_s - arcs_[i].last_t_s - spacing_s_ > opt_.slips.max_gap_s) {
      close_arc(static_cast<int>(i));
      count("arcs_retired_gap");
    }
  }
}

void RtkFilter::Impl::predict(const CarrierEpoch& e, double dt_s) {
  if (!has_position_) {
    if (!eng_has_fix(e)) return;
    x_.head<3>() = e.fix_p_ecef_m;
    P_.topRows(kEngPos).setZero();
    P_.leftCols(kEngPos).setZero();
    P_.topLeftCorner<3, 3>().diagonal().setConstant(kEngInitialPositionSigma_m *
                                                    kEngInitialPositionSigma_m);
    has_position_ = true;
    return;
  }
  // position_rw_m_sqrt_s = 0 in kinematic mode: no process noise, as static.
  if (opt_.mode == Mode::kKinematic && opt_.position_rw_m_sqrt_s > 0.0) {
    // No motion model: the old position is marginalised out (rows and columns cleared) and
    // the new one starts at the code fix, within metres of the truth, as a linearisation point
    // with a prior much wider than the code double differences that follow.
    const double q_m2 = opt_.position_rw_m_sqrt_s * opt_.position_rw_m_sqrt_s * std::max(dt_s, 1.0);
    if (eng_has_fix(e)) {
      x_.head<3>() = e.fix_p_ecef_m;
      P_.topRows(kEngPos).setZero();
      P_.leftCols(kEngPos).setZero();
      P_.topLeftCorner<3, 3>().diagonal().setConstant(q_m2);
    } else {
      P_.topLeftCorner<3, 3>().diagonal().array() += q_m2;
    }
  }
  const double q_amb = opt_.ambiguity_rw_cyc_sqrt_s * opt_.ambiguity_rw_cyc_sqrt_s * dt_s;
  for (size_t i = 0; i < arcs_.size(); ++i) {
    if (arcs_[i].key >= 0) P_(kEngPos + i, kEngPos + i) += q_amb;
  }
}

void RtkFilter::Impl::collect(const CarrierEpoch& e, const std::vector<std::vector<uint32_t>>& bits,
                              int* n_slips) {
  sig_.clear();
  for (size_t i = 0; i < e.sats.size(); ++i) {
    const CarrierSat& sat = e.sats[i];
    if (!sat.tx_rover_ecef_m.allFinite() || !sat.tx_base_ecef_m.allFinite() ||
        !std::isfinite(sat.tx_clock_sd_m) || !std::isfinite(sat.range_scale) ||
        !std::isfinite(sat.elevation_rad)) {
      count("transmitters_bad_geometry");  // unusable row: left out, never poisons the state
      continue;
    }
    const double var_phase = eng_phase_var_m2(opt_, sat);
    for (size_t j = 0; j < sat.signals.size(); ++j) {
      const CarrierSignal& cs = sat.signals[j];
      if (cs.band < 0 || cs.band > 9) continue;
      EngSignal s;
      s.sat = &sat;
      s.sig = &cs;
      s.key = eng_signal_key(sat.id, cs.band);
      if (s.key < 0 || s.key >= kEngKeyCount) continue;
      s.lambda_m = cs.wavelength_m;
      s.elevation_rad = sat.elevation_rad;
      s.var_phase_sd_m2 = 2.0 * var_phase;
      s.var_phase_model_m2 = s.var_phase_sd_m2;
      if (opt_.phase_noise_measured)
        s.var_phase_sd_m2 *= phase_noise_factor(CodeNoiseModel::class_of(sat.pseudolite, cs.band));
      s.var_code_model_m2 = s.var_phase_model_m2 * opt_.code_phase_ratio * opt_.code_phase_ratio;
      s.var_code_sd_m2 = s.var_code_model_m2;
      s.var_phase_update_m2 = s.var_phase_sd_m2;
      if (opt_.code_noise == CodeNoise::kMeasured) {
        s.var_code_sd_m2 *= code_factor_of(s);
        if (opt_.phase_correlation)
          s.var_phase_update_m2 *=
              code_noise_.correlation_factor(CodeNoiseModel::class_of(sat.pseudolite, cs.band));
      }
      s.code = cs.rover.has_code() && cs.base.has_code() && std::isfinite(s.lambda_m);
      if (s.code) s.code_sd_m = cs.rover.code_m - cs.base.code_m;
      const uint32_t b = i < bits.size() && j < bits[i].size() ? bits[i][j] : 0u;
      const bool phase_both = cs.rover.has_phase() && cs.base.has_phase();
      if (phase_both && s.lambda_m > 0.0 && std::isfinite(s.lambda_m)) {
        const bool half =
            (b & kSlipHalfCycle) != 0 || (cs.rover.lli & 2) != 0 || (cs.base.lli & 2) != 0;
        int slot = slot_of_key_[s.key];
        bool restart = slot < 0 || (b & kEngRestartBits) != 0;
        // The flag cleared: the receiver may have corrected the phase by half a cycle.
        if (slot >= 0 && arcs_[slot].half_cycle && !half) {
          restart = true;
          count("half_cycle_cleared_restarts");
        }
        const double phase_sd_cyc = cs.rover.phase_cyc - cs.base.phase_cyc;
        if (restart) {
          if (slot >= 0) {
            close_arc(slot);
            ++*n_slips;
          }
          slot = -1;
          if (s.code) {
            const double sigma_cyc = opt_.initial_ambiguity_sigma_m / s.lambda_m;
            slot = open_arc(s.key, e.t_s, phase_sd_cyc - s.code_sd_m / s.lambda_m, sigma_cyc);
          } else {
            count("phase_without_code");  // no code to start the arc from: not used
          }
        }
        if (slot >= 0) {
          if (half) {
            arcs_[slot].half_cycle = true;
            count("half_cycle_signals");
          }
          s.phase = true;
          s.fresh = restart;
          s.state = kEngPos + slot;
          s.phase_sd_m = s.lambda_m * phase_sd_cyc;
        }
      }
      if (s.phase || s.code) sig_.push_back(s);
    }
  }
}

RtkEpochSolution RtkFilter::Impl::update(const CarrierEpoch& e) {
  RtkEpochSolution out;
  out.time = e.time;
  out.t_s = e.t_s;
  out.age_s = e.t_s - e.base_t_s;
  count("epochs");
  // A non-finite tag, or one not after the previous epoch's (equal included: the slip
  // detector needs a positive step), is skipped; a NaN never becomes last_t_s_.
  if (!std::isfinite(e.t_s) || (has_time_ && !(e.t_s > last_t_s_))) {
    count("epochs_bad_time");
    if (std::isfinite(e.t_s)) count("epochs_out_of_order");
    count("epochs_none");
    return out;
  }
  const double dt_s = has_time_ ? e.t_s - last_t_s_ : 0.0;
  if (dt_s > 0.0 && (spacing_s_ <= 0.0 || dt_s < spacing_s_)) spacing_s_ = dt_s;
  has_time_ = true;
  last_t_s_ = e.t_s;

  const auto bits = slips_.update(e);
  if (opt_.ar == ArMode::kInstantaneous) {
    for (size_t i = 0; i < arcs_.size(); ++i)
      close_arc(static_cast<int>(i));
  }
  retire_old_arcs(e.t_s);
  predict(e, dt_s);
  int n_slips = 0;
  collect(e, bits, &n_slips);
  out.n_slips = n_slips;

  bool any_phase = false;
  for (const auto& s : sig_)
    any_phase = any_phase || s.phase;
  if (!any_phase) count("epochs_no_phase");

  int n_dd = 0;
  if (has_position_) {
    form_groups();
    gate(e);
    choose_references();
    n_dd = float_update_postfit(e.t_s, &n_slips);
    out.n_slips = n_slips;
    if (!x_.allFinite() || !P_.allFinite()) {
      // Should not happen with finite rows; if it does, start over rather than carry NaN.
      count("filter_resets");
      reset_state();
      n_dd = 0;
    }
  }
  mark_arcs_seen(e.t_s);
  measure_code_noise();
  out.n_sats = count_transmitters();
  solve_epoch(e, n_dd, &out);
  return out;
}

void RtkFilter::Impl::reset_state() {
  for (size_t i = 0; i < arcs_.size(); ++i)
    close_arc(static_cast<int>(i));
  x_.setZero();
  P_.setZero();
  has_position_ = false;
}

void RtkFilter::Impl::mark_arcs_seen(double t_s) {
  for (const auto& s : sig_) {
    if (s.state < 0 || arcs_[s.state - kEngPos].key < 0) continue;
    EngArc& a = arcs_[s.state - kEngPos];
    a.last_t_s = t_s;
    ++a.epochs;
  }
}

int RtkFilter::Impl::count_transmitters() const {
  std::vector<int> sats;
  for (const auto& s : sig_) {
    if (!s.phase && !s.code) continue;
    const int idx = s.sat->id.index();
    if (std::find(sats.begin(), sats.end(), idx) == sats.end()) sats.push_back(idx);
  }
  return static_cast<int>(sats.size());
}

void RtkFilter::Impl::solve_epoch(const CarrierEpoch& e, int n_dd, RtkEpochSolution* out) {
  if (n_dd < kEngMinPhaseDd) {
    consecutive_fixed_ = 0;
    confirm_fix(nullptr);
    count("epochs_code_fallback");
    if (eng_has_fix(e)) {
      out->quality = Quality::kCode;
      out->p_ecef_m = e.fix_p_ecef_m;
      out->cov_ecef_m2 = e.fix_cov_m2;
      count("epochs_code");
    } else {
      count("epochs_none");
    }
    return;
  }
  out->quality = Quality::kFloat;
  out->p_ecef_m = x_.head<3>();
  out->cov_ecef_m2 = P_.topLeftCorner<3, 3>();
  if (opt_.ar != ArMode::kOff) {
    pending_fix_ = EngFix{};
    const EngFix fix = resolve();
    out->ratio = fix.ratio;
    if (!fix.fixed && pending_fix_.fixed)
      out->pending = eng_pending(pending_fix_, sig_, arc_number_);
    if (confirm_fix(fix.fixed ? &fix : nullptr)) {
      out->quality = Quality::kFixed;
      out->p_ecef_m = fix.p_ecef_m;
      out->cov_ecef_m2 = fix.cov_m2;
      out->n_fixed = fix.n;
      if (opt_.success_rate_lookback) out->fixed_dds = eng_fix_dds(fix, sig_, arc_number_);
      if (opt_.phase_noise_measured) {
        // k² may have risen with this fix: scale P now, so the next epoch's update (which
        // uses R × the new k², rtk_filter.cpp collect) starts from a state deweighted alike,
        // not one epoch later (inflate_for_code_noise scales only for a factor above every one
        // applied, so the call at the next epoch's measure_code_noise adds nothing twice).
        measure_phase_noise(fix);
        inflate_for_code_noise();
      }
      ++consecutive_fixed_;
      if (opt_.ar == ArMode::kFixAndHold && consecutive_fixed_ >= opt_.hold_min_fix_epochs) {
        hold(fix);
      }
    } else {
      consecutive_fixed_ = 0;
    }
  }
  count(out->quality == Quality::kFixed ? "epochs_fixed" : "epochs_float");
}

RtkFilter::RtkFilter(const Eigen::Vector3d& base_ecef_m, const RtkOptions& opt)
    : impl_(std::make_unique<Impl>(base_ecef_m, opt)) {}
RtkFilter::~RtkFilter() = default;
RtkFilter::RtkFilter(RtkFilter&&) noexcept = default;
RtkFilter& RtkFilter::operator=(RtkFilter&&) noexcept = default;

RtkEpochSolution RtkFilter::update(const CarrierEpoch& e) {
  // Entry guard (fuzz_rtk, tests/rtk/rtk_fuzz_regression_test.cpp): a transmitter or band twice
  // in the epoch keeps its first copy (one ambiguity state per signal). Bad time tags are
  // skipped and counted by Impl::update.
  Impl& f = *impl_;
  if (!eng_has_duplicates(e)) return f.update(e);
  CarrierEpoch once = e;
  f.count("duplicate_signals", eng_drop_duplicates(once));
  return f.update(once);
}

std::map<std::string, long> RtkFilter::counts() const {
  std::map<std::string, long> c = impl_->counts_;
  for (const auto& [name, n] : impl_->slips_.counts())
    c["slip_" + name] = n;
  return c;
}

RtkAmbiguityState RtkFilter::ambiguity(const SatId& id, int band) const {
  RtkAmbiguityState a;
  const int key = eng_signal_key(id, band);
  if (key < 0 || key >= kEngKeyCount) return a;
  a.arc = impl_->arc_number_[key];
  const int slot = impl_->slot_of_key_[key];
  if (slot < 0) return a;
  const int k = kEngPos + slot;
  a.active = true;
  a.value_cyc = impl_->x_(k);
  a.sigma_cyc = std::sqrt(std::max(impl_->P_(k, k), 0.0));
  return a;
}

}  // namespace plnav::rtk
