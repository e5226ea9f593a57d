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
#include "../graph/tc_phase.hpp"
#include "plnav/core/median.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "plnav/rtk/lambda.hpp"

namespace plnav::fgo::detail {

namespace {

/// Sigma of a held DD ambiguity (cycles): tight enough to pin it, loose enough for the
/// solver's conditioning (1e-3 cycle = 0.2 mm on L1).
constexpr double kFixedDdSigma_cyc = 1e-3;
/// A node is labelled fixed with at least this many fixed DDs among its arcs: three position
/// unknowns per epoch.
constexpr int kMinFixedDdPerNode = 3;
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
             const FgoOptions& opt, std::vector<double>* amb = nullptr,
             Eigen::MatrixXd* amb_cov = nullptr) {
  const ceres::Solver::Options so = solver_options(opt, false);
  ceres::Solver::Summary summary;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  BandLm lm;
  const bool band =
      opt.batch_band_solver && opt.batch_linear_solver == ceres::SPARSE_NORMAL_CHOLESKY &&
      lm.build(problem, ids, node_of_blocks(c, extras), 0, static_cast<int>(c.nodes.size()), true);
  if (band)
    lm.solve(so, &summary);
  else
    ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("fuse: the carrier-phase batch solve failed: " + summary.message);
  if (band && amb && amb_cov) {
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

/// The outcome of the integer search on the DD ambiguities.
struct BpFix {
  bool accepted = false;
  std::vector<int> rows;  ///< DD basis rows fixed.
  Eigen::VectorXd z;      ///< Their integers (cycles).
  double ratio = std::numeric_limits<double>::quiet_NaN();
  std::string reason;
};

/// LAMBDA with the ratio test on the full set; with ar_partial, the set shrinks by its
/// largest-variance DD until the test passes or fewer than ar_min_ambiguities remain.
BpFix bp_resolve(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q, const TightOptions& t) {
  BpFix out;
  const int m = static_cast<int>(a.size());
  std::vector<int> order(size_t(m), 0);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int p, int q) { return Q(p, p) < Q(q, q); });
  out.reason = "too_few";
  for (int n = m; n >= t.ar_min_ambiguities; --n) {
    Eigen::VectorXd as(n);
    Eigen::MatrixXd Qs(n, n);
    for (int i = 0; i < n; ++i) {
      as[i] = a[order[size_t(i)]];
      for (int j = 0; j < n; ++j)
        Qs(i, j) = Q(order[size_t(i)], order[size_t(j)]);
    }
    const rtk::LambdaResult r = rtk::lambda_search(as, 0.5 * (Qs + Qs.transpose()), 2);
    if (!r.ok) {
      out.reason = "lambda: " + r.reason;
    } else {
      if (n == m || !std::isfinite(out.ratio)) out.ratio = r.ratio;
      if (r.ratio >= t.ar_ratio_threshold) {
        out.accepted = true;
        out.ratio = r.ratio;
        out.rows.assign(order.begin(), order.begin() + n);
        out.z = r.candidates[0];
        out.reason.clear();
        return out;
      }
      out.reason = "ratio";
    }
    if (!t.ar_partial) break;
  }
  return out;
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

}  // namespace

void solve_carrier_phase(ceres::Problem& problem, const BatchChain& c,
                         const std::vector<Eigen::Vector2d>& clock,
                         const std::vector<GnssEpoch>& epochs, const FgoOptions& opt,
                         const TightOptions& tight, const ceres::LossFunction* loss,
                         const AttachAt& attach, const NodeExtraBlocks& extras,
                         std::vector<double>& amb, TightResult& out) {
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

  std::vector<ceres::ResidualBlockId> ids;
  for (size_t k = 0; k < n; ++k) {
    if (c.nodes[k].fix < 0) continue;
    for (AttachedFactor& f :
         make_phase_factors(epochs[size_t(c.nodes[k].fix)], arcs, c.origin_ecef_m, opt, loss))
      ids.push_back(attach(std::move(f), k));
    out.nodes[k].phases = static_cast<int>(epochs[size_t(c.nodes[k].fix)].phases.size());
    out.phase_factors += out.nodes[k].phases;
  }
  TightResult::PhaseTimes& times = out.phase_times;
  auto t0 = std::chrono::steady_clock::now();
  Eigen::MatrixXd amb_cov;  // of the float solution, from its band solve
  times.float_iterations = bp_solve(problem, c, extras, opt, &amb, &amb_cov);
  times.float_solve_s = bp_since(t0);
  out.phase_chi2_float = chi2_per_factor(problem, ids);
  out.phase_chi2_per_factor = out.phase_chi2_float;
  for (const PhaseArc& a : arcs.arcs)
    out.phase_arc_names.push_back(a.name);
  out.arc_ambiguity_float_cyc = amb;
  out.arc_ambiguity_cyc = amb;
  out.arc_partner.assign(amb.size(), -1);
  out.arc_fixed.assign(amb.size(), false);

  // The DD basis and the float DD ambiguities with their covariance.
  TightResult::AmbiguityResolution& ar = out.ambiguity;
  ar.attempted = true;
  choose_dd_tree(arcs);
  const DdBasis basis = dd_basis(arcs);
  for (size_t i = 0; i < arcs.arcs.size(); ++i)
    out.arc_partner[i] = arcs.arcs[i].parent;
  const int m = static_cast<int>(basis.child.size());
  ar.double_differences = m;
  if (m == 0) {
    ar.reason = "no_dd";
    return;
  }
  std::vector<int> used;
  for (int k = 0; k < m; ++k) {
    used.push_back(basis.child[size_t(k)]);
    used.push_back(basis.parent[size_t(k)]);
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  Eigen::MatrixXd Qa;
  t0 = std::chrono::steady_clock::now();
  const bool cov_ok = bp_covariance(problem, c, extras, opt, amb, used, amb_cov, Qa);
  times.covariance_s = bp_since(t0);
  if (!cov_ok) {
    ar.reason = "covariance_failed";
    return;
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, static_cast<long>(used.size()));
  Eigen::VectorXd a_dd(m);
  const auto col = [&](int arc) {
    return std::lower_bound(used.begin(), used.end(), arc) - used.begin();
  };
  for (int k = 0; k < m; ++k) {
    T(k, col(basis.child[size_t(k)])) = 1.0;
    T(k, col(basis.parent[size_t(k)])) = -1.0;
    a_dd[k] = amb[size_t(basis.child[size_t(k)])] - amb[size_t(basis.parent[size_t(k)])];
  }
  t0 = std::chrono::steady_clock::now();
  const BpFix fix = bp_resolve(a_dd, T * Qa * T.transpose(), tight);
  times.lambda_s = bp_since(t0);
  ar.ratio = fix.ratio;
  ar.reason = fix.reason;
  std::vector<bool> fixed(size_t(m), false);
  if (fix.accepted) {
    std::vector<ceres::ResidualBlockId> held;
    for (size_t i = 0; i < fix.rows.size(); ++i) {
      const int k = fix.rows[i];
      fixed[size_t(k)] = true;
      held.push_back(problem.AddResidualBlock(
          new AmbiguityDifferenceFactor(fix.z[static_cast<long>(i)], kFixedDdSigma_cyc), nullptr,
          &amb[size_t(basis.child[size_t(k)])], &amb[size_t(basis.parent[size_t(k)])]));
    }
    const std::vector<double> amb_float = amb;
    t0 = std::chrono::steady_clock::now();
    times.fixed_iterations = bp_solve(problem, c, extras, opt);
    const double chi2 = chi2_per_factor(problem, ids);
    if (chi2 > kFixChi2Ratio * out.phase_chi2_float + kFixChi2Slack) {
      // Validation failed: the float solution stays (the DD priors removed, solved again).
      for (ceres::ResidualBlockId id : held)
        problem.RemoveResidualBlock(id);
      amb = amb_float;
      times.fixed_iterations += bp_solve(problem, c, extras, opt);
      ar.reason = "validation";
      std::fill(fixed.begin(), fixed.end(), false);
    } else {
      ar.accepted = true;
      ar.fixed = static_cast<int>(fix.rows.size());
      out.phase_chi2_per_factor = chi2;
      for (int k : fix.rows)
        out.arc_fixed[size_t(basis.child[size_t(k)])] = true;
    }
    out.arc_ambiguity_cyc = amb;
    times.fixed_solve_s = bp_since(t0);
  }
  for (size_t k = 0; k < n; ++k) {
    if (c.nodes[k].fix < 0 || !ar.accepted) continue;
    TightNodeInfo& info = out.nodes[k];
    info.fixed_dd = fixed_dd_at_epoch(epochs[size_t(c.nodes[k].fix)], arcs, basis, fixed);
    info.ambiguities_fixed = info.fixed_dd >= kMinFixedDdPerNode;
    out.fixed_nodes += info.ambiguities_fixed ? 1 : 0;
  }
}

}  // namespace plnav::fgo::detail
