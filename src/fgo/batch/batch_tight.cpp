// Tightly coupled batch smoother: the IMU chain of the loosely coupled batch (build_batch_chain)
// plus a clock state and the bias states per node and one factor per signal, each attached
// from its AttachedFactor value (tc_graph.hpp).
#include <chrono>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "../graph/graph.hpp"
#include "../graph/tc_graph.hpp"
#include "../graph/tc_phase.hpp"
#include "batch_phase.hpp"
#include "plnav/core/error.hpp"

namespace plnav::fgo {

namespace detail {

double chi2_per_factor(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids) {
  if (ids.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (ceres::ResidualBlockId id : ids) {
    double cost = 0.0;
    if (!problem.EvaluateResidualBlock(id, false, &cost, nullptr, nullptr))
      return std::numeric_limits<double>::quiet_NaN();
    sum += 2.0 * cost;  // Ceres' cost is half the squared norm
  }
  return sum / static_cast<double>(ids.size());
}

}  // namespace detail

TightResult run_batch_tight(const std::vector<ImuSample>& imu, const std::vector<GnssEpoch>& epochs,
                            const NavState& init, const FgoOptions& opt,
                            const TightOptions& tight) {
  TightResult out;
  SmootherResult& res = out.smoother;
  const auto t_start = std::chrono::steady_clock::now();
  detail::validate_imu(imu, opt, res.report);
  tight.validate();
  detail::validate_epochs(epochs);

  ceres::Problem problem(detail::chain_problem_options());
  PoseManifold manifold;
  detail::BatchChain c =
      detail::build_batch_chain(imu, detail::epoch_times(epochs), detail::anchors_of(epochs), init,
                                opt, res.report, problem, manifold);
  const size_t n = c.nodes.size();

  // Clock start values: fitted at the initial antenna positions where an epoch has signals.
  std::vector<double> t(n), clock0(n, 0.0);
  std::vector<bool> known(n, false);
  for (size_t k = 0; k < n; ++k) {
    t[k] = c.nodes[k].t_s;
    if (c.nodes[k].fix < 0) continue;
    double ck = 0.0;
    if (detail::clock_from_signals(epochs[c.nodes[k].fix],
                                   antenna_position(c.x_init[k], opt.lever_arm_frd_m), &ck)) {
      clock0[k] = ck;
      known[k] = true;
    }
  }
  const std::vector<Eigen::Vector2d> cl = detail::interpolate_clocks(t, clock0, known);
  std::vector<Eigen::Vector2d> clock(cl.begin(), cl.end());
  // Bias states by row: every node carries every state of the run (tc_graph.hpp BiasState).
  std::vector<detail::BiasState> biases = detail::bias_states(epochs, tight);
  std::vector<size_t> node_of_epoch(epochs.size(), 0);
  for (size_t k = 0; k < n; ++k)
    if (c.nodes[k].fix >= 0) node_of_epoch[size_t(c.nodes[k].fix)] = k;
  detail::bias_starts_from_signals(
      epochs,
      [&](size_t e) { return antenna_position(c.x_init[node_of_epoch[e]], opt.lever_arm_frd_m); },
      biases);
  const size_t nb = biases.size();
  std::vector<double> bias(n * nb, 0.0);
  for (size_t k = 0; k < n; ++k) {
    problem.AddParameterBlock(clock[k].data(), kClockSize);
    for (size_t i = 0; i < nb; ++i) {
      bias[k * nb + i] = biases[i].start_m;
      problem.AddParameterBlock(&bias[k * nb + i], 1);
    }
  }
  // Every factor is attached through one function: its node-relative keys resolved to this
  // problem's blocks.
  std::vector<double> amb;  // carrier-phase arc ambiguities (cycles), sized once by the phase stage
  std::vector<double> mp;   // carrier multipath states (m), sized once by the phase stage
  auto block = [&](size_t k, const detail::BlockKey& key) -> double* {
    if (key.second >= detail::kMpBlock) return &mp[size_t(key.second - detail::kMpBlock)];
    if (key.second >= detail::kArcBlock) return &amb[size_t(key.second - detail::kArcBlock)];
    const size_t node = k + static_cast<size_t>(key.first);
    switch (key.second) {
      case detail::kPoseBlock:
        return c.blocks[node].pose;
      case detail::kMotionBlock:
        return c.blocks[node].motion;
      case detail::kClockBlock:
        return clock[node].data();
      default:
        return &bias[node * nb + static_cast<size_t>(key.second - detail::kBiasBlock)];
    }
  };
  auto attach = [&](detail::AttachedFactor&& f, size_t k) {
    std::vector<double*> blocks;
    for (const detail::BlockKey& key : f.blocks)
      blocks.push_back(block(k, key));
    return problem.AddResidualBlock(f.cost.release(), const_cast<ceres::LossFunction*>(f.loss),
                                    blocks);
  };
  for (detail::AttachedFactor& f : detail::make_first_priors(clock[0], tight, biases))
    attach(std::move(f), 0);
  for (size_t k = 0; k + 1 < n; ++k) {
    // An undecidable clock step (GnssEpoch::clock_reset): the clock restarts at that node.
    const int next = c.nodes[k + 1].fix;
    const bool clock_link = !(next >= 0 && epochs[size_t(next)].clock_reset);
    for (detail::AttachedFactor& f :
         detail::make_link_factors(t[k + 1] - t[k], clock_link, tight, biases))
      attach(std::move(f), k);
  }

  const std::unique_ptr<ceres::LossFunction> loss = detail::make_loss(tight.loss, tight.loss_scale);
  detail::ImuCursor cursor(imu);
  out.nodes.resize(n);
  std::vector<ceres::ResidualBlockId> pr_ids, rr_ids;  // for the consistency figures
  for (size_t k = 0; k < n; ++k) {
    if (c.nodes[k].fix < 0) continue;
    const Eigen::Vector3d omega_b = cursor.at(t[k]).gyro_rad_s - c.x0.bg_rad_s;
    detail::EpochFactors f = detail::make_epoch_factors(epochs[c.nodes[k].fix], c.origin_ecef_m,
                                                        omega_b, opt, tight, biases, loss.get());
    for (size_t i = 0; i < f.factors.size(); ++i)
      (int(i) < f.pseudoranges ? pr_ids : rr_ids).push_back(attach(std::move(f.factors[i]), k));
    out.nodes[k].pseudoranges = f.pseudoranges;
    out.nodes[k].range_rates = f.range_rates;
    out.pseudorange_factors += out.nodes[k].pseudoranges;
    out.range_rate_factors += out.nodes[k].range_rates;
  }

  // The chunked warm start of the loosely coupled batch, with each node's clock (and PL bias)
  // chunked and held with it: a long TC run starts its full solve near the solution too.
  detail::NodeExtraBlocks extras(n);
  for (size_t k = 0; k < n; ++k) {
    extras[k].push_back(clock[k].data());
    for (size_t i = 0; i < nb; ++i)
      extras[k].push_back(&bias[k * nb + i]);
  }
  detail::warm_start(problem, c, opt, res.report, extras);
  detail::solve_batch(problem, c, opt, t_start, res, extras);
  // The carrier-phase labels' pose covariances at the final values (empty without them).
  std::vector<Eigen::Matrix<double, 6, 6>> pose_cov;
  if (tight.carrier_phase) {
    // Phase factors on the solved code-only problem: float, integer fix, fixed solve.
    const auto t_phase = std::chrono::steady_clock::now();
    detail::solve_carrier_phase(problem, c, clock, epochs, opt, tight, loss.get(), attach, extras,
                                amb, mp, out, pose_cov);
    for (size_t k = 0; k < n; ++k)
      res.states[k] = detail::state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m);
    res.report.solve_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_phase).count();
  }
  // make_nodes counted every epoch inside the IMU span: report those whose signals were used
  // (as run_fixed_lag_tight does).
  res.report.positions_used = 0;
  for (size_t k = 0; k < n; ++k) {
    res.has_position[k] = out.nodes[k].pseudoranges > 0;
    res.report.positions_used += res.has_position[k] ? 1 : 0;
    out.nodes[k].clock_m = clock[k][0];
    out.nodes[k].clock_drift_m_s = clock[k][1];
    std::vector<const double*> values(nb);
    for (size_t i = 0; i < nb; ++i)
      values[i] = &bias[k * nb + i];
    detail::set_bias_info(biases, values.data(), out.nodes[k]);
  }
  out.pseudorange_chi2_per_factor = detail::chi2_per_factor(problem, pr_ids);
  out.range_rate_chi2_per_factor = detail::chi2_per_factor(problem, rr_ids);
  if (opt.compute_covariance) detail::batch_covariance(problem, c, opt, res, &extras, &pose_cov);
  detail::set_bias_names(biases, out);
  detail::report_clock_jumps(epochs, out);
  return out;
}

}  // namespace plnav::fgo
