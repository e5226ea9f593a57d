// Integer ambiguity resolution in the fixed-lag window (window_phase.hpp; docs/fgo.md "Carrier
// phase in the fixed lag"): after each float window solve, the double differences at the newest
// node (per system and band, the pseudolites their own group; reference the highest-elevation
// arc of the group there), their float values and covariance from the window's marginal
// covariance of the newest node, LAMBDA with the ratio test and partial fixing, together with
// the DDs held from earlier updates; the fixed set held at the newest node, solved, and released
// again when the phase χ² rises as for a wrong integer.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "../graph/phase_ar.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "window_phase.hpp"

namespace plnav::fgo::detail {

namespace {

/// Sigma of a held DD (cycles), and the validation rule and per-node "fixed" threshold: the
/// batch's values (src/fgo/batch/batch_phase.cpp, docs/fgo.md "Carrier phase").
constexpr double kWarHoldSigma_cyc = 1e-3;
constexpr double kWarChi2Ratio = 2.0, kWarChi2Slack = 0.5;
/// Every integer search's set needs a bootstrapped success rate (the ADOP approximation) of at
/// least tight.ar_min_success_rate (default 0.999, the batch's key); first fixes also need the same
/// integer set from the search at kWarConfirmUpdates consecutive updates. Why: on the simulated
/// drives the code is biased by metres for tens of seconds (the start of examples/parking_lot, seed
/// 1: 4-5 m while the window's position sigma is 0.1-0.5 m), so the float is far from the truth in
/// its own metric, and LAMBDA's ratio test (it compares the two best candidates only) passed wrong
/// sets at ratio 3-5 whose position sat 2.6-4.8 m off. Such a set changes from update to update as
/// the geometry moves the biased float; a right one stays. 5 updates (5 s at 1 Hz) removed every
/// fix > 0.15 m off on seed 1 of both drives (3: one left at 2.6 m); the success rate alone removed
/// the static-start ones only.
constexpr int kWarConfirmUpdates = 5;

/// The integer search on the free DDs (rows of a, Q) conditioned on the known ones held at
/// known_z (dd_conditional, ../graph/phase_ar.hpp: the float of a solve with the known ones
/// held). With at least t.fixed_min_dd known (a fixed position) partial
/// fixing may go down to one DD: a wrong integer of the new DD would then show against the
/// fixed ones in the validation instead of moving the whole solution. The result's rows index
/// a.
DdIntegerFix war_search_free(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                             const std::vector<int>& free_rows, const std::vector<int>& known_rows,
                             const std::vector<double>& known_z, const TightOptions& t) {
  DdIntegerFix fix;
  const long nf = static_cast<long>(free_rows.size()), nk = static_cast<long>(known_rows.size());
  if (nf == 0) {
    fix.reason = "all_held";
    return fix;
  }
  Eigen::VectorXd af;
  Eigen::MatrixXd Qff;
  if (!dd_conditional(a, Q, known_rows, known_z, free_rows, af, Qff)) {
    fix.reason = "covariance_failed";
    return fix;
  }
  TightOptions opt = t;
  if (nk >= t.fixed_min_dd) opt.ar_min_ambiguities = 1;
  fix = resolve_dd_integers(af, Qff, opt, t.ar_min_success_rate);
  for (int& r : fix.rows)
    r = free_rows[size_t(r)];
  return fix;
}

}  // namespace

WarPrior war_prior_check(WarRelations& prior, const HeldDd& held) {
  double z = 0.0;
  if (!prior.known(held.a.slot, held.b.slot, &z)) return WarPrior::kUnknown;
  return std::abs(z - held.z) >= 0.5 ? WarPrior::kConflicts : WarPrior::kAgrees;
}

void WindowPhase::update_ages(const std::vector<HeldDd>& held) {
  std::vector<bool> in(size_t(slots()), false);
  for (const HeldDd& h : held)
    for (const SlotArc& s : {h.a, h.b})
      if (gen_[size_t(s.slot)] == s.gen) in[size_t(s.slot)] = true;
  for (int s = 0; s < slots(); ++s)
    held_age_[size_t(s)] = in[size_t(s)] ? held_age_[size_t(s)] + 1 : 0;
}

void WindowPhase::carry_holds(WindowNode& front, TightResult& out) {
  if (tight_.ar_prior_hold_updates <= 0 || records_.empty()) return;
  const std::vector<long>& gens = records_.front().gens;
  auto at_front = [&](const HeldDd& h) {
    return gens[size_t(h.a.slot)] == h.a.gen && gens[size_t(h.b.slot)] == h.b.gen;
  };
  // The relations in the prior that still concern the front node's arcs (the others left with
  // their arcs' last nodes).
  in_prior_.erase(std::remove_if(in_prior_.begin(), in_prior_.end(),
                                 [&](const HeldDd& h) {
                                   return gens[size_t(h.a.slot)] > h.a.gen ||
                                          gens[size_t(h.b.slot)] > h.b.gen;
                                 }),
                  in_prior_.end());
  WarRelations prior(slots());
  for (const HeldDd& h : in_prior_)
    if (at_front(h)) prior.join(h.a.slot, h.b.slot, h.z);
  const int k = tight_.ar_prior_hold_updates;
  for (const HeldDd& h : held_) {
    const bool current = gen_[size_t(h.a.slot)] == h.a.gen && gen_[size_t(h.b.slot)] == h.b.gen;
    if (!current || !at_front(h) || held_age_[size_t(h.a.slot)] < k ||
        held_age_[size_t(h.b.slot)] < k)
      continue;
    const WarPrior p = war_prior_check(prior, h);
    // A relation cannot be taken back out of the marginal prior: a held DD that disagrees with
    // it (the prior's came from a set released or replaced since) is only counted.
    if (p == WarPrior::kConflicts) ++out.ar_prior_conflicts;
    if (p != WarPrior::kUnknown) continue;
    if (!prior.join(h.a.slot, h.b.slot, h.z)) continue;
    front.factors.push_back({std::make_unique<AmbiguityDifferenceFactor>(h.z, kWarHoldSigma_cyc),
                             nullptr,
                             {{0, kind(h.a.slot)}, {0, kind(h.b.slot)}}});
    in_prior_.push_back(h);
    ++out.ar_prior_holds;
  }
}

std::vector<WindowPhase::Dd> WindowPhase::newest_dds() const {
  std::map<std::string, std::vector<int>> groups;
  for (const SlotArc& a : records_.back().arcs)
    groups[newest_group_[size_t(a.slot)]].push_back(a.slot);
  std::vector<Dd> dds;
  for (auto& [g, members] : groups) {
    const int ref = *std::max_element(members.begin(), members.end(), [&](int p, int q) {
      return newest_elevation_rad_[size_t(p)] < newest_elevation_rad_[size_t(q)];
    });
    for (int s : members)
      if (s != ref) dds.push_back({s, ref});
  }
  return dds;
}

void WindowPhase::resolve(SlidingWindow& sw, SmootherReport& report, TightResult& out,
                          TightNodeInfo& info) {
  if (records_.empty()) return;
  if (records_.back().arcs.empty()) {  // an update without phase breaks every held run
    update_ages({});
    return;
  }
  TightResult::AmbiguityResolution& ar = out.ambiguity;
  const std::vector<Dd> dds = newest_dds();
  const int m = static_cast<int>(dds.size());
  if (m == 0) {
    update_ages({});
    return;
  }
  ar.attempted = true;
  ++out.ar_updates;
  ar.double_differences = std::max(ar.double_differences, m);
  WindowNode& newest = *sw.nodes().back();
  const double chi2_float = window_chi2(sw);
  out.phase_chi2_float = chi2_float;
  out.phase_chi2_per_factor = chi2_float;

  // Held relations of arcs still alive (their generation current).
  WarRelations held(slots());
  for (const HeldDd& h : held_)
    if (gen_[size_t(h.a.slot)] == h.a.gen && gen_[size_t(h.b.slot)] == h.b.gen)
      held.join(h.a.slot, h.b.slot, h.z);

  // The DDs at this node already known under the held relations, and the free ones.
  std::vector<int> known_rows, free_rows;
  std::vector<double> known_z;
  for (int i = 0; i < m; ++i) {
    double zh = 0.0;
    if (tight_.ar_condition_on_held && held.known(dds[size_t(i)].child, dds[size_t(i)].ref, &zh)) {
      known_rows.push_back(i);
      known_z.push_back(zh);
    } else {
      free_rows.push_back(i);
    }
  }
  DdIntegerFix fix;
  Eigen::MatrixXd cov;
  Eigen::VectorXd a(m);
  Eigen::MatrixXd Q(m, m);
  const bool have_cov = sw.newest_covariance(cov);
  if (have_cov) {
    for (int i = 0; i < m; ++i) {
      const int ci = sw.tangent_offset(kind(dds[size_t(i)].child)),
                ri = sw.tangent_offset(kind(dds[size_t(i)].ref));
      a[i] =
          newest.block(kind(dds[size_t(i)].child))[0] - newest.block(kind(dds[size_t(i)].ref))[0];
      for (int j = 0; j < m; ++j) {
        const int cj = sw.tangent_offset(kind(dds[size_t(j)].child)),
                  rj = sw.tangent_offset(kind(dds[size_t(j)].ref));
        Q(i, j) = cov(ci, cj) - cov(ci, rj) - cov(ri, cj) + cov(ri, rj);
      }
    }
    fix = war_search_free(a, Q, free_rows, known_rows, known_z, tight_);
  } else {
    fix.reason = "covariance_failed";
  }
  ar.ratio = fix.ratio;
  ar.reason = fix.reason;

  // The fixed set: LAMBDA's, then the held DDs it does not contradict (a contradiction: the
  // held set is dropped, the new search wins).
  WarRelations set(slots());
  std::vector<HeldDd> chosen;
  bool conflict = false;
  auto take = [&](const Dd& d, double z) {
    if (!set.join(d.child, d.ref, z)) return false;
    chosen.push_back({{d.child, gen_[size_t(d.child)]}, {d.ref, gen_[size_t(d.ref)]}, z});
    return true;
  };
  // Confirmation: a new integer set is taken only when the search gave the same set at
  // kWarConfirmUpdates consecutive updates.
  if (fix.accepted) {
    std::vector<HeldDd> found;
    for (size_t i = 0; i < fix.rows.size(); ++i) {
      const Dd& d = dds[size_t(fix.rows[i])];
      found.push_back(
          {{d.child, gen_[size_t(d.child)]}, {d.ref, gen_[size_t(d.ref)]}, fix.z[long(i)]});
    }
    // The same set whatever order the search lists it in (it sorts by variance, which two DDs
    // of similar variance swap from update to update).
    std::sort(found.begin(), found.end(), [](const HeldDd& x, const HeldDd& y) {
      return std::tie(x.a.slot, x.a.gen, x.b.slot, x.b.gen) <
             std::tie(y.a.slot, y.a.gen, y.b.slot, y.b.gen);
    });
    const bool same = found.size() == pending_.size() &&
                      std::equal(found.begin(), found.end(), pending_.begin(),
                                 [](const HeldDd& x, const HeldDd& y) {
                                   return x.a == y.a && x.b == y.b && x.z == y.z;
                                 });
    pending_count_ = same ? pending_count_ + 1 : 1;
    pending_ = found;
    if (pending_count_ < kWarConfirmUpdates) {
      fix.accepted = false;
      ar.reason = "confirming";
    }
  } else {
    pending_.clear();
    pending_count_ = 0;
  }
  if (fix.accepted)
    for (size_t i = 0; i < fix.rows.size(); ++i) {
      const Dd& d = dds[size_t(fix.rows[i])];
      double zh = 0.0;
      if (held.known(d.child, d.ref, &zh) && std::abs(zh - fix.z[long(i)]) > 0.5) conflict = true;
      take(d, fix.z[long(i)]);
    }
  // The held DDs at this node (validated earlier) join the set.
  if (!conflict)
    for (const Dd& d : dds) {
      double zh = 0.0;
      if (held.known(d.child, d.ref, &zh)) take(d, zh);
    }
  if (conflict) held_.clear();
  if (chosen.empty()) {
    update_ages({});
    return;
  }

  // Fixed solve with the set held at the newest node; validated against the float χ².
  std::vector<std::tuple<StateBlocks, double, double, std::vector<double>>> saved;
  for (const auto& n : sw.nodes())
    saved.emplace_back(n->x, n->clock[0], n->clock[1], n->bias);
  for (const HeldDd& h : chosen)
    newest.factors.push_back({std::make_unique<AmbiguityDifferenceFactor>(h.z, kWarHoldSigma_cyc),
                              nullptr,
                              {{0, kind(h.a.slot)}, {0, kind(h.b.slot)}}});
  hold_factors_ = chosen.size();
  const bool solved = sw.solve(report);
  const double chi2_fixed = solved ? window_chi2(sw) : 0.0;
  if (!solved || chi2_fixed > kWarChi2Ratio * chi2_float + kWarChi2Slack) {
    release_holds(newest);
    size_t i = 0;
    for (const auto& n : sw.nodes()) {
      std::tie(n->x, n->clock[0], n->clock[1], n->bias) = saved[i++];
    }
    held_.clear();
    update_ages({});
    ++out.ar_validation_failures;
    ar.reason = solved ? "validation" : "fixed_solve_failed";
    return;
  }
  // Held from now on: this set, and the relations of arcs that are not at this node (in a gap)
  // that it does not contradict.
  for (const HeldDd& h : held_) {
    const bool alive = gen_[size_t(h.a.slot)] == h.a.gen && gen_[size_t(h.b.slot)] == h.b.gen;
    if (alive && set.find(h.a.slot) != set.find(h.b.slot) && set.join(h.a.slot, h.b.slot, h.z))
      chosen.push_back(h);
  }
  held_ = chosen;
  update_ages(held_);
  holds_in_solve_ = true;
  ar.accepted = true;
  ar.fixed = static_cast<int>(hold_factors_);
  out.phase_chi2_per_factor = chi2_fixed;
  ++out.ar_fixed_updates;
  info.fixed_dd = fixed_dd_of(records_.back().arcs, held_);
  info.ambiguities_fixed = info.fixed_dd >= tight_.fixed_min_dd;
}

}  // namespace plnav::fgo::detail
