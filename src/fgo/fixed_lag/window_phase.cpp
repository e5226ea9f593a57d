// Carrier-phase slots of the fixed-lag window (window_phase.hpp): slots per signal, ties, new
// arcs and the IMU-predicted bridge across short gaps, the phase factors, the window's phase χ².
#include "window_phase.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "../graph/tc_phase.hpp"
#include "plnav/fgo/tc_factors.hpp"

namespace plnav::fgo::detail {

namespace {

/// "G05/1/3" -> "G05/1": the signal of an arc.
std::string wph_key(const std::string& arc) {
  const size_t slash = arc.rfind('/');
  return slash == std::string::npos ? arc : arc.substr(0, slash);
}

/// A bridge is tested at this many sigma of the predicted phase difference (two-sided false
/// rejection 6e-5 for a Gaussian), and only when the predicted sigma is at most λ/8: then a
/// one-cycle slip lands at least λ − 4σ ≥ 4σ from the prediction and is rejected.
constexpr double kBridgeSigmas = 4.0;
constexpr double kBridgeMaxSigma_cyc = 1.0 / 8.0;

}  // namespace

WindowPhase::WindowPhase(const std::vector<GnssEpoch>& epochs, int first_kind,
                         const FgoOptions& opt, const TightOptions& tight)
    : opt_(opt), tight_(tight), first_kind_(first_kind) {
  std::map<std::string, int> seen;
  for (const GnssEpoch& e : epochs)
    for (const PhaseRow& r : e.phases)
      if (seen.try_emplace(wph_key(r.arc), slots()).second) slot_key_.push_back(wph_key(r.arc));
  const size_t n = slot_key_.size();
  arc_name_.assign(n, "");
  gen_.assign(n, 0);
  offset_cyc_.assign(n, 0.0);
  last_row_t_s_.assign(n, -1e300);
  tie_index_.assign(n, -1);
  mp_sigma_cyc_.assign(n, 0.0);
  mp_tau_s_.assign(n, 0.0);
  held_age_.assign(n, 0);
  newest_elevation_rad_.assign(n, 0.0);
  newest_group_.assign(n, "");
}

void WindowPhase::release_holds(WindowNode& newest) {
  newest.factors.resize(newest.factors.size() - hold_factors_);
  hold_factors_ = 0;
}

double WindowPhase::tie_density(int s, double dt_s) const {
  const size_t u = size_t(s);
  if (!tight_.phase_multipath || !(mp_sigma_cyc_[u] > 0.0) || !(mp_tau_s_[u] > 0.0) ||
      !(dt_s > 0.0))
    return kArcTie_cyc_sqrt_s;
  // First-order Gauss-Markov m_{k+1} = ρ m_k + w: the step m_{k+1} − m_k has variance
  // 2 σ² (1 − ρ), ρ = exp(−Δt/τ); as a walk density over Δt. Never tighter than the constant
  // ambiguity's walk.
  const double var_cyc2 =
      2.0 * mp_sigma_cyc_[u] * mp_sigma_cyc_[u] * -std::expm1(-dt_s / mp_tau_s_[u]);
  return std::max(kArcTie_cyc_sqrt_s, std::sqrt(var_cyc2 / dt_s));
}

void WindowPhase::add_ties(WindowNode& last, double dt_s) {
  for (int s = 0; s < slots(); ++s) {
    tie_index_[size_t(s)] = static_cast<long>(last.factors.size());
    last.factors.push_back({std::make_unique<ScalarRandomWalkFactor>(dt_s, tie_density(s, dt_s)),
                            nullptr,
                            {{0, kind(s)}, {1, kind(s)}}});
  }
}

AttachedFactor WindowPhase::phase_factor(const PhaseRow& r, int slot, const Eigen::Vector3d& origin,
                                         const ceres::LossFunction* loss) const {
  SdPhaseData d;
  d.tx_local_m = r.tx_ecef_m - origin;
  d.observed_m = r.observed_m;
  // The state is N − offset (cycles): the offset's λ·offset moves into the known terms.
  d.constant_m = r.constant_m + r.wavelength_m * offset_cyc_[size_t(slot)];
  d.range_scale = r.range_scale;
  d.wavelength_m = r.wavelength_m;
  d.sigma_m = r.sigma_m;
  return {std::make_unique<SdPhaseFactor>(d, opt_.lever_arm_frd_m),
          loss,
          {{0, kPoseBlock}, {0, kClockBlock}, {0, kind(slot)}}};
}

namespace {

/// The residual (m) of a phase factor at the newest node's states and its tangent Jacobian
/// (m per tangent unit, 1 x dim).
bool wph_predict(SlidingWindow& sw, const AttachedFactor& f, double sigma_m, double* r_m,
                 Eigen::RowVectorXd& j_m) {
  WindowNode& n = *sw.nodes().back();
  const double* params[3] = {n.block(kPoseBlock), n.block(kClockBlock),
                             n.block(f.blocks[2].second)};
  double r = 0.0, jp[7], jc[2], ja[1];
  double* jac[3] = {jp, jc, ja};
  if (!f.cost->Evaluate(params, &r, jac)) return false;
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  PoseManifold().PlusJacobian(params[0], P.data());
  j_m.setZero(sw.dim());
  j_m.segment(sw.tangent_offset(kPoseBlock), 6) =
      sigma_m * Eigen::Map<Eigen::RowVectorXd>(jp, 7) * P;
  j_m.segment(sw.tangent_offset(kClockBlock), 2) = sigma_m * Eigen::Map<Eigen::RowVectorXd>(jc, 2);
  j_m[sw.tangent_offset(f.blocks[2].second)] = sigma_m * ja[0];
  *r_m = sigma_m * r;
  return std::isfinite(r) && j_m.allFinite();
}

}  // namespace

bool WindowPhase::bridge_ok(SlidingWindow& sw, const PhaseRow& r, int slot,
                            const Eigen::Vector3d& origin) {
  // The window's covariance of the newest node from the data before it (its own factors are
  // not attached yet): pose and clock propagated by the IMU and clock links, the slot by its
  // tie.
  if (!prediction_cov_ready_) {
    prediction_cov_ok_ = sw.newest_covariance(prediction_cov_);
    prediction_cov_ready_ = true;
  }
  if (!prediction_cov_ok_) return false;
  const Eigen::MatrixXd& cov = prediction_cov_;
  double r_m = 0.0;
  Eigen::RowVectorXd j;
  if (!wph_predict(sw, phase_factor(r, slot, origin, nullptr), r.sigma_m, &r_m, j)) return false;
  double var_m2 = r.sigma_m * r.sigma_m;
  // Against the best continuing arc at this node (its own observation, not a prediction): the
  // common clock cancels, only the pose, the two ambiguities and the two rows' noise remain.
  const PhaseRow* ref = nullptr;
  int ref_slot = -1;
  for (const auto& [row, s] : continuing_)
    if (!ref || row->sigma_m < ref->sigma_m) {
      ref = row;
      ref_slot = s;
    }
  if (ref) {
    double rr_m = 0.0;
    Eigen::RowVectorXd jr;
    if (!wph_predict(sw, phase_factor(*ref, ref_slot, origin, nullptr), ref->sigma_m, &rr_m, jr))
      return false;
    r_m -= rr_m;
    j -= jr;
    var_m2 += ref->sigma_m * ref->sigma_m;
  }
  const double sigma_m = std::sqrt(var_m2 + j * cov * j.transpose());
  return sigma_m <= kBridgeMaxSigma_cyc * r.wavelength_m &&
         std::abs(r_m) <= kBridgeSigmas * sigma_m;
}

void WindowPhase::add_epoch(SlidingWindow& sw, const GnssEpoch* e, const Eigen::Vector3d& origin,
                            const ceres::LossFunction* loss,
                            std::vector<AttachedFactor>& own_factors, TightResult& out) {
  auto& win = sw.nodes();
  WindowNode& node = *win.back();
  const size_t nb = static_cast<size_t>(first_kind_ - kBiasBlock);
  const double t_prev = win.size() > 1 ? win[win.size() - 2]->t_s : -1e300;
  PhaseNodeRecord rec;
  std::vector<int> cut;
  continuing_.clear();
  prediction_cov_ready_ = false;
  std::vector<std::pair<const PhaseRow*, int>> changed;
  if (e)
    for (const PhaseRow& r : e->phases) {
      const int s = static_cast<int>(std::find(slot_key_.begin(), slot_key_.end(), wph_key(r.arc)) -
                                     slot_key_.begin());
      if (arc_name_[size_t(s)] == r.arc && tie_index_[size_t(s)] >= 0)
        continuing_.push_back({&r, s});
      else
        changed.push_back({&r, s});
    }
  // A changed arc name after a gap (no row at the previous node, back within
  // tight.phase_bridge_gap_s) is tested against the prediction; else a new arc.
  std::vector<std::pair<const PhaseRow*, int>> bridged;
  const Eigen::Vector3d p_ant =
      antenna_position(state_from_blocks(node.x, node.t_s, origin), opt_.lever_arm_frd_m);
  for (const auto& [r, s] : changed) {
    const size_t u = size_t(s);
    const bool candidate = tight_.phase_bridge && !arc_name_[u].empty() && tie_index_[u] >= 0 &&
                           last_row_t_s_[u] < t_prev - 1e-6 &&
                           node.t_s - last_row_t_s_[u] <= tight_.phase_bridge_gap_s;
    if (candidate && bridge_ok(sw, *r, s, origin)) {
      ++out.phase_bridged;
      arc_name_[u] = r->arc;
      bridged.push_back({r, s});
      continue;
    }
    if (candidate) ++out.phase_bridge_rejected;
    // A new arc: its own generation, the tie from the previous node cut, the start value
    // implied by the predicted antenna and clock.
    ++gen_[u];
    held_age_[u] = 0;
    arc_name_[u] = r->arc;
    if (tie_index_[u] >= 0) cut.push_back(static_cast<int>(tie_index_[u]));
    tie_index_[u] = -1;
    const double n_cyc = implied_ambiguity_cyc(*r, p_ant, node.clock[0]);
    offset_cyc_[u] = std::round(n_cyc);
    node.bias[nb + u] = n_cyc - offset_cyc_[u];
  }
  if (!cut.empty()) {
    std::sort(cut.rbegin(), cut.rend());
    auto& prev = win[win.size() - 2]->factors;
    for (int i : cut)
      prev.erase(prev.begin() + i);
  }
  for (AttachedFactor& f : own_factors)
    node.factors.push_back(std::move(f));
  own_factors.clear();
  auto attach = [&](const PhaseRow& r, int s) {
    rec.arcs.push_back({s, gen_[size_t(s)]});
    rec.factor_index.push_back(node.factors.size());
    rec.slot_of_factor.push_back(s);
    node.factors.push_back(phase_factor(r, s, origin, loss));
    last_row_t_s_[size_t(s)] = node.t_s;
    newest_elevation_rad_[size_t(s)] = r.elevation_rad;
    mp_sigma_cyc_[size_t(s)] = tight_.phase_multipath_sigma_scale * r.sigma_m / r.wavelength_m;
    mp_tau_s_[size_t(s)] = r.pseudolite && tight_.pl_phase_multipath_tau_s > 0.0
                               ? tight_.pl_phase_multipath_tau_s
                               : tight_.phase_multipath_tau_s;
    std::string g = std::to_string(r.band);
    g.insert(g.begin(), r.pseudolite ? 'P' : r.system);
    newest_group_[size_t(s)] = g;
  };
  for (const auto& [r, s] : continuing_)
    attach(*r, s);
  for (const auto& [r, s] : changed)
    attach(*r, s);
  continuing_.clear();
  rec.gens = gen_;
  records_.push_back(std::move(rec));
}

void WindowPhase::add_first_priors(SlidingWindow& sw) {
  WindowNode& n = *sw.nodes().front();
  const size_t nb = static_cast<size_t>(first_kind_ - kBiasBlock);
  for (int s = 0; s < slots(); ++s)
    sw.add_prior(
        {std::make_unique<VectorPriorFactor<1>>(Eigen::Matrix<double, 1, 1>(n.bias[nb + size_t(s)]),
                                                Eigen::Matrix<double, 1, 1>(kSlotPrior_cyc)),
         nullptr,
         {{0, kind(s)}}});
}

double WindowPhase::window_chi2(SlidingWindow& sw) const {
  auto& win = sw.nodes();
  double sum = 0.0;
  long n = 0;
  for (size_t i = 0; i < records_.size() && i < win.size(); ++i)
    for (size_t j = 0; j < records_[i].factor_index.size(); ++j) {
      WindowNode& node = *win[i];
      const AttachedFactor& f = node.factors[records_[i].factor_index[j]];
      const double* params[3] = {node.block(kPoseBlock), node.block(kClockBlock),
                                 node.block(f.blocks[2].second)};
      double r = 0.0;
      if (!f.cost->Evaluate(params, &r, nullptr)) continue;
      sum += r * r;
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

int WindowPhase::fixed_dd_of(const std::vector<SlotArc>& arcs,
                             const std::vector<HeldDd>& held) const {
  std::vector<int> up(arcs.size());
  for (size_t i = 0; i < up.size(); ++i)
    up[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (up[size_t(i)] != i)
      i = up[size_t(i)] = up[size_t(up[size_t(i)])];
    return i;
  };
  auto index = [&](const SlotArc& a) {
    for (size_t i = 0; i < arcs.size(); ++i)
      if (arcs[i] == a) return static_cast<int>(i);
    return -1;
  };
  int n = 0;
  for (const HeldDd& h : held) {
    const int a = index(h.a), b = index(h.b);
    if (a < 0 || b < 0 || root(a) == root(b)) continue;
    up[size_t(root(a))] = root(b);
    ++n;  // each union joins two components: one more fixed DD among the node's arcs
  }
  return n;
}

void WindowPhase::report(SlidingWindow& sw, TightResult& out) const {
  if (sw.nodes().empty()) return;
  WindowNode& n = *sw.nodes().back();
  std::vector<int> index(slot_key_.size(), -1);
  for (size_t s = 0; s < slot_key_.size(); ++s) {
    if (arc_name_[s].empty()) continue;
    index[s] = static_cast<int>(out.phase_arc_names.size());
    out.phase_arc_names.push_back(arc_name_[s]);
    out.arc_ambiguity_cyc.push_back(n.block(kind(static_cast<int>(s)))[0] + offset_cyc_[s]);
  }
  out.arc_ambiguity_float_cyc = out.arc_ambiguity_cyc;
  out.arc_partner.assign(out.phase_arc_names.size(), -1);
  out.arc_fixed.assign(out.phase_arc_names.size(), false);
  for (const HeldDd& h : held_) {
    const int a = index[size_t(h.a.slot)], b = index[size_t(h.b.slot)];
    if (a < 0 || b < 0 || out.arc_fixed[size_t(a)]) continue;
    if (gen_[size_t(h.a.slot)] != h.a.gen || gen_[size_t(h.b.slot)] != h.b.gen) continue;
    out.arc_partner[size_t(a)] = b;
    out.arc_fixed[size_t(a)] = true;
  }
}

int WindowPhase::on_marginalise() {
  if (records_.empty()) return 0;
  const int n = holds_in_solve_ ? fixed_dd_of(records_.front().arcs, held_) : 0;
  records_.pop_front();
  return n;
}

}  // namespace plnav::fgo::detail
