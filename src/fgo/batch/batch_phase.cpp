// The carrier-phase stage of the tightly coupled batch (batch_phase.hpp; docs/fgo.md "Carrier
// phase"): float solve with one ambiguity per arc, the DD ambiguities' covariance (Ceres), LAMBDA
// with the ratio test and partial fixing, the fixed solve and its validation.
#include "batch_phase.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Dense>

#include "../band/batch_band.hpp"
#include "../graph/phase_ar.hpp"
#include "../graph/tc_phase.hpp"
#include "batch_phase_ar.hpp"
#include "batch_phase_label.hpp"
#include "plnav/core/median.hpp"
#include "plnav/fgo/tc_factors.hpp"

namespace plnav::fgo::detail {

namespace {

/// Sigma of a held DD ambiguity (cycles): tight enough to pin it, loose enough for the
/// solver's conditioning (1e-3 cycle = 0.2 mm on L1).
constexpr double kFixedDdSigma_cyc = 1e-3;
/// The fixed solve is rejected (float kept) when its phase χ²/factor exceeds the float one by
/// this factor plus kFixChi2Slack: a wrong integer shows as phase residuals of centimetres.
constexpr double kFixChi2Ratio = 2.0, kFixChi2Slack = 0.5;

/// The float arc ambiguities at the code-only solution: per arc the median of the values its
/// rows imply at their nodes' antenna positions and clocks.
void bp_initial_ambiguities(const BatchChain& c, const std::vector<Eigen::Vector2d>& clock,
                            const std::vector<GnssEpoch>& epochs,
                            const std::vector<size_t>& node_of_epoch, const FgoOptions& opt,
                            const PhaseArcs& arcs, std::vector<double>& amb) {
  std::vector<std::vector<double>> implied(arcs.arcs.size());
  for (size_t e = 0; e < epochs.size(); ++e) {
    if (epochs[e].phases.empty()) continue;
    const size_t k = node_of_epoch[e];
    const NavState s = state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m);
    const Eigen::Vector3d p_ant = antenna_position(s, opt.lever_arm_frd_m);
    for (const PhaseRow& r : epochs[e].phases)
      implied[size_t(arcs.index.at(r.arc))].push_back(implied_ambiguity_cyc(r, p_ant, clock[k][0]));
  }
  for (size_t i = 0; i < arcs.arcs.size(); ++i)
    amb[i] = implied[i].empty() ? 0.0 : upper_median(std::move(implied[i]));
}

/// Solves the whole problem (the band solver with the arcs as its border, else ceres::Solve);
/// returns the solver's iterations. amb_cov (optional): with the band solver, the covariance of
/// the arcs' ambiguities (amb order) at the solution (BandLm::global_covariance); else left empty.
int bp_solve(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
             const FgoOptions& opt, BpSolver& solver, std::vector<double>* amb = nullptr,
             Eigen::MatrixXd* amb_cov = nullptr) {
  const ceres::Solver::Options so = solver_options(opt, false);
  ceres::Solver::Summary summary;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  BandLm& lm = solver.lm;
  solver.band =
      opt.batch_band_solver && opt.batch_linear_solver == ceres::SPARSE_NORMAL_CHOLESKY &&
      lm.build(problem, ids, node_of_blocks(c, extras), 0, static_cast<int>(c.nodes.size()), true);
  if (solver.band)
    lm.solve(so, &summary);
  else
    ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("fuse: the carrier-phase batch solve failed: " + summary.message);
  if (solver.band && amb && amb_cov) {
    std::vector<double*> blocks;
    for (double& a : *amb)
      blocks.push_back(&a);
    if (!lm.global_covariance(blocks, amb_cov)) amb_cov->resize(0, 0);
  }
  return static_cast<int>(summary.iterations.size()) - 1;
}

/// Seconds since t.
double bp_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Covariance (cycles²) of the ambiguities of the arcs `used`: the float solve's (amb_cov, all
/// arcs, when not empty), else the band recursion with the arcs as the arrow's border
/// (band_arrow_covariances), else ceres::Covariance (SPARSE_QR).
bool bp_covariance(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
                   const FgoOptions& opt, std::vector<double>& amb, const std::vector<int>& used,
                   const Eigen::MatrixXd& amb_cov, Eigen::MatrixXd& Q) {
  std::vector<double*> globals;
  for (double& a : amb)
    globals.push_back(&a);
  Eigen::MatrixXd all = amb_cov;
  if (all.rows() == static_cast<long>(amb.size()) ||
      band_arrow_covariances(problem, c, extras, globals, nullptr, &all)) {
    const long n = static_cast<long>(used.size());
    Q.resize(n, n);
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j)
        Q(i, j) = all(used[size_t(i)], used[size_t(j)]);
    return Q.allFinite();
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = opt.num_threads;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t i = 0; i < used.size(); ++i)
    for (size_t j = i; j < used.size(); ++j)
      pairs.emplace_back(&amb[size_t(used[i])], &amb[size_t(used[j])]);
  if (!cov.Compute(pairs, &problem)) return false;
  const long n = static_cast<long>(used.size());
  Q.resize(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = i; j < n; ++j) {
      double v = 0.0;
      cov.GetCovarianceBlock(&amb[size_t(used[size_t(i)])], &amb[size_t(used[size_t(j)])], &v);
      Q(i, j) = Q(j, i) = v;
    }
  return Q.allFinite();
}

/// A phase factor and the epoch it belongs to (for the per-stretch χ²).
struct BpFactor {
  size_t epoch = 0;
  ceres::ResidualBlockId id = nullptr;
};

std::vector<ceres::ResidualBlockId> bp_ids(const std::vector<BpFactor>& f, size_t first = 0,
                                           size_t last = std::numeric_limits<size_t>::max()) {
  std::vector<ceres::ResidualBlockId> ids;
  for (const BpFactor& x : f)
    if (x.epoch >= first && x.epoch <= last) ids.push_back(x.id);
  return ids;
}

/// The float DDs of the basis and their covariance (cycles²); false when the covariance fails.
bool bp_float_dds(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
                  const FgoOptions& opt, std::vector<double>& amb, const Eigen::MatrixXd& amb_cov,
                  const DdBasis& basis, Eigen::VectorXd& a_dd, Eigen::MatrixXd& Q_dd) {
  const int m = static_cast<int>(basis.child.size());
  std::vector<int> used;
  for (int k = 0; k < m; ++k) {
    used.push_back(basis.child[size_t(k)]);
    used.push_back(basis.parent[size_t(k)]);
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  Eigen::MatrixXd Qa;
  if (!bp_covariance(problem, c, extras, opt, amb, used, amb_cov, Qa)) return false;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, static_cast<long>(used.size()));
  a_dd.resize(m);
  const auto col = [&](int arc) {
    return std::lower_bound(used.begin(), used.end(), arc) - used.begin();
  };
  for (int k = 0; k < m; ++k) {
    T(k, col(basis.child[size_t(k)])) = 1.0;
    T(k, col(basis.parent[size_t(k)])) = -1.0;
    a_dd[k] = amb[size_t(basis.child[size_t(k)])] - amb[size_t(basis.parent[size_t(k)])];
  }
  Q_dd = T * Qa * T.transpose();
  return true;
}

/// Per stretch in time order: LAMBDA on its DDs not yet fixed, conditioned on those fixed; an
/// accepted set is held and solved, and kept when the stretch's phase χ²/factor passes the
/// validation. Returns per basis row whether it is fixed; fills ar.
std::vector<bool> bp_fix_stretches(ceres::Problem& problem, const BatchChain& c,
                                   const NodeExtraBlocks& extras, const FgoOptions& opt,
                                   const TightOptions& tight, const std::vector<BpStretch>& st,
                                   const DdBasis& basis, const Eigen::VectorXd& a_dd,
                                   const Eigen::MatrixXd& Q_dd, const std::vector<BpFactor>& f,
                                   std::vector<double>& amb, BpSolver& solver,
                                   TightResult::AmbiguityResolution& ar,
                                   TightResult::PhaseTimes& times) {
  const size_t m = basis.child.size();
  std::vector<bool> fixed(m, false);
  std::vector<int> fixed_rows;
  std::vector<double> fixed_z;
  ar.stretches = static_cast<int>(st.size());
  ar.reason = st.empty() ? "no_dd" : "";
  std::string first_reason;
  for (const BpStretch& s : st) {
    std::vector<int> rows;
    for (int k : s.dd_rows)
      if (!fixed[size_t(k)]) rows.push_back(k);
    Eigen::VectorXd a_c;
    Eigen::MatrixXd Q_c;
    auto t0 = std::chrono::steady_clock::now();
    DdIntegerFix fix;
    if (dd_conditional(a_dd, Q_dd, fixed_rows, fixed_z, rows, a_c, Q_c))
      fix = resolve_dd_integers(a_c, Q_c, tight, tight.ar_min_success_rate);
    else
      fix.reason = "covariance_failed";
    times.lambda_s += bp_since(t0);
    if (!std::isfinite(ar.ratio) || (fix.accepted && fix.ratio < ar.ratio)) ar.ratio = fix.ratio;
    if (!fix.accepted) {
      if (first_reason.empty()) first_reason = fix.reason;
      continue;
    }
    const std::vector<ceres::ResidualBlockId> ids = bp_ids(f, s.first_epoch, s.last_epoch);
    const double chi2_before = chi2_per_factor(problem, ids);
    std::vector<ceres::ResidualBlockId> held;
    for (size_t i = 0; i < fix.rows.size(); ++i) {
      const int k = rows[size_t(fix.rows[i])];
      held.push_back(problem.AddResidualBlock(
          new AmbiguityDifferenceFactor(fix.z[static_cast<long>(i)], kFixedDdSigma_cyc), nullptr,
          &amb[size_t(basis.child[size_t(k)])], &amb[size_t(basis.parent[size_t(k)])]));
    }
    const std::vector<double> amb_before = amb;
    t0 = std::chrono::steady_clock::now();
    times.fixed_iterations += bp_solve(problem, c, extras, opt, solver);
    if (chi2_per_factor(problem, ids) > kFixChi2Ratio * chi2_before + kFixChi2Slack) {
      // Validation failed: this stretch's DD priors removed, solved again.
      for (ceres::ResidualBlockId id : held)
        problem.RemoveResidualBlock(id);
      amb = amb_before;
      times.fixed_iterations += bp_solve(problem, c, extras, opt, solver);
      times.fixed_solve_s += bp_since(t0);
      if (first_reason.empty()) first_reason = "validation";
      continue;
    }
    times.fixed_solve_s += bp_since(t0);
    ++ar.stretches_fixed;
    if (fix.ratio < ar.ratio || ar.stretches_fixed == 1) ar.ratio = fix.ratio;
    for (size_t i = 0; i < fix.rows.size(); ++i) {
      const int k = rows[size_t(fix.rows[i])];
      fixed[size_t(k)] = true;
      fixed_rows.push_back(k);
      fixed_z.push_back(fix.z[static_cast<long>(i)]);
    }
  }
  ar.accepted = ar.stretches_fixed > 0;
  ar.fixed = static_cast<int>(fixed_rows.size());
  if (!ar.accepted && ar.reason.empty())
    ar.reason = first_reason.empty() ? "too_few" : first_reason;
  return fixed;
}

/// The epochs' phase rows where a node observes the epoch, none elsewhere (no other field
/// copied): an epoch outside the IMU span has no node, and an arc seen only there would get an
/// ambiguity without a residual, which fails the ambiguity covariance and with it AR for the
/// whole run (review finding 6).
std::vector<GnssEpoch> bp_attached_phases(const BatchChain& c,
                                          const std::vector<GnssEpoch>& epochs) {
  std::vector<GnssEpoch> out(epochs.size());
  for (const Node& node : c.nodes) {
    if (node.fix < 0) continue;
    const size_t e = size_t(node.fix);
    out[e].t_s = epochs[e].t_s;
    out[e].phases = epochs[e].phases;
  }
  return out;
}

}  // namespace

void solve_carrier_phase(ceres::Problem& problem, const BatchChain& c,
                         const std::vector<Eigen::Vector2d>& clock,
                         const std::vector<GnssEpoch>& all_epochs, const FgoOptions& opt,
                         const TightOptions& tight, const ceres::LossFunction* loss,
                         const AttachAt& attach, NodeExtraBlocks& extras, std::vector<double>& amb,
                         std::vector<double>& mp, TightResult& out,
                         std::vector<Eigen::Matrix<double, 6, 6>>& pose_cov) {
  pose_cov.clear();
  const std::vector<GnssEpoch> epochs = bp_attached_phases(c, all_epochs);
  PhaseArcs arcs = phase_arcs(epochs);
  if (arcs.arcs.empty()) return;
  const size_t n = c.nodes.size();
  std::vector<size_t> node_of_epoch(epochs.size(), 0);
  for (size_t k = 0; k < n; ++k)
    if (c.nodes[k].fix >= 0) node_of_epoch[size_t(c.nodes[k].fix)] = k;
  amb.assign(arcs.arcs.size(), 0.0);
  bp_initial_ambiguities(c, clock, epochs, node_of_epoch, opt, arcs, amb);
  for (double& a : amb)
    problem.AddParameterBlock(&a, 1);
  out.phase_arcs = static_cast<int>(arcs.arcs.size());
  // The multipath states (tight.phase_mp_tau_s): node blocks of the band, like the clock (in
  // extras also for the caller's final covariance).
  MpLayout layout;
  const bool with_mp = tight.phase_mp_tau_s > 0.0;
  if (with_mp) {
    layout = mp_layout(arcs, node_of_epoch, tight);
    mp.assign(layout.size, 0.0);
    for (size_t i = 0; i < arcs.arcs.size(); ++i)
      for (size_t j = 0; j < layout.nodes[i]; ++j) {
        double* m = &mp[layout.offset[i] + j];
        problem.AddParameterBlock(m, 1);
        extras[layout.first_node[i] + j].push_back(m);
      }
    std::vector<double> t_s(n);
    for (size_t k = 0; k < n; ++k)
      t_s[k] = c.nodes[k].t_s;
    for (AttachedFactor& f : make_mp_factors(layout, t_s, tight.phase_mp_tau_s))
      attach(std::move(f), 0);
  }

  std::vector<BpFactor> factors;
  for (size_t k = 0; k < n; ++k) {
    if (c.nodes[k].fix < 0) continue;
    const size_t e = size_t(c.nodes[k].fix);
    for (AttachedFactor& f : make_phase_factors(epochs[e], arcs, c.origin_ecef_m, opt, loss,
                                                with_mp ? &layout : nullptr, k))
      factors.push_back({e, attach(std::move(f), k)});
    out.nodes[k].phases = static_cast<int>(epochs[e].phases.size());
    out.phase_factors += out.nodes[k].phases;
  }
  TightResult::PhaseTimes& times = out.phase_times;
  auto t0 = std::chrono::steady_clock::now();
  Eigen::MatrixXd amb_cov;  // of the float solution, from its band solve
  BpSolver solver;
  times.float_iterations = bp_solve(problem, c, extras, opt, solver, &amb, &amb_cov);
  times.float_solve_s = bp_since(t0);
  const std::vector<ceres::ResidualBlockId> ids = bp_ids(factors);
  out.phase_chi2_float = chi2_per_factor(problem, ids);
  out.phase_chi2_per_factor = out.phase_chi2_float;
  // Variance component estimation: χ² over its redundancy (the factors less one ambiguity per
  // arc), never below 1 (the label bound only ever gets stricter).
  const double dof = double(ids.size()) - double(arcs.arcs.size());
  if (tight.phase_variance_factor && dof > 0.0)
    out.phase_variance_factor = std::max(1.0, out.phase_chi2_float * double(ids.size()) / dof);
  for (const PhaseArc& a : arcs.arcs)
    out.phase_arc_names.push_back(a.name);
  out.arc_ambiguity_float_cyc = amb;
  out.arc_ambiguity_cyc = amb;
  out.arc_partner.assign(amb.size(), -1);
  out.arc_fixed.assign(amb.size(), false);

  TightResult::AmbiguityResolution& ar = out.ambiguity;
  ar.attempted = true;
  choose_dd_tree(arcs);
  const DdBasis basis = dd_basis(arcs);
  for (size_t i = 0; i < arcs.arcs.size(); ++i)
    out.arc_partner[i] = arcs.arcs[i].parent;
  ar.double_differences = static_cast<int>(basis.child.size());
  if (basis.child.empty()) {
    ar.reason = "no_dd";
    return;
  }
  Eigen::VectorXd a_dd;
  Eigen::MatrixXd Q_dd;
  t0 = std::chrono::steady_clock::now();
  const bool cov_ok = bp_float_dds(problem, c, extras, opt, amb, amb_cov, basis, a_dd, Q_dd);
  times.covariance_s = bp_since(t0);
  if (!cov_ok) {
    ar.reason = "covariance_failed";
    return;
  }
  const std::vector<BpStretch> st = bp_stretches(epochs, arcs, basis, tight.ar_per_stretch);
  const std::vector<bool> fixed = bp_fix_stretches(problem, c, extras, opt, tight, st, basis, a_dd,
                                                   Q_dd, factors, amb, solver, ar, times);
  if (!ar.accepted) return;
  out.phase_chi2_per_factor = chi2_per_factor(problem, ids);
  out.arc_ambiguity_cyc = amb;
  for (size_t k = 0; k < fixed.size(); ++k)
    if (fixed[k]) out.arc_fixed[size_t(basis.child[k])] = true;
  bp_label_nodes(problem, c, extras, epochs, opt, tight, arcs, basis, fixed, amb, solver, out,
                 pose_cov);
}

}  // namespace plnav::fgo::detail
