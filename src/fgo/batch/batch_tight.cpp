// Tightly coupled batch smoother: the IMU chain of the loosely coupled batch (build_batch_chain)
// plus a clock state per node and one factor per signal.
#include <chrono>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "../graph/graph.hpp"
#include "../graph/tc_graph.hpp"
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
  std::vector<double> bias(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    problem.AddParameterBlock(clock[k].data(), kClockSize);
    if (tight.estimate_pl_bias) problem.AddParameterBlock(&bias[k], 1);
  }
  problem.AddResidualBlock(
      new VectorPriorFactor<2>(clock[0],
                               Eigen::Vector2d(tight.prior_clock_m, tight.prior_clock_drift_m_s)),
      nullptr, clock[0].data());
  if (tight.estimate_pl_bias)
    problem.AddResidualBlock(
        new VectorPriorFactor<1>(Eigen::Matrix<double, 1, 1>::Zero(),
                                 Eigen::Matrix<double, 1, 1>::Constant(tight.prior_pl_bias_m)),
        nullptr, &bias[0]);
  for (size_t k = 0; k + 1 < n; ++k) {
    const double dt = t[k + 1] - t[k];
    // An undecidable clock step (GnssEpoch::clock_reset): the clock restarts at that node.
    const int next = c.nodes[k + 1].fix;
    if (!(next >= 0 && epochs[size_t(next)].clock_reset))
      problem.AddResidualBlock(new ClockFactor(dt, tight.clock_white_frequency_m_sqrt_s,
                                               tight.clock_random_walk_frequency_m_s_sqrt_s),
                               nullptr, clock[k].data(), clock[k + 1].data());
    if (tight.estimate_pl_bias)
      problem.AddResidualBlock(new ScalarRandomWalkFactor(dt, tight.pl_bias_rw_m_sqrt_s), nullptr,
                               &bias[k], &bias[k + 1]);
  }

  const std::unique_ptr<ceres::LossFunction> loss = detail::make_loss(tight.loss, tight.loss_scale);
  detail::ImuCursor cursor(imu);
  out.nodes.resize(n);
  std::vector<ceres::ResidualBlockId> pr_ids, rr_ids;  // for the consistency figures
  for (size_t k = 0; k < n; ++k) {
    if (c.nodes[k].fix < 0) continue;
    const Eigen::Vector3d omega_b = cursor.at(t[k]).gyro_rad_s - c.x0.bg_rad_s;
    detail::EpochFactors f =
        detail::make_epoch_factors(epochs[c.nodes[k].fix], c.origin_ecef_m, omega_b, opt, tight);
    for (size_t i = 0; i < f.pseudoranges.size(); ++i) {
      if (f.on_bias[i]) {
        pr_ids.push_back(problem.AddResidualBlock(f.pseudoranges[i].release(), loss.get(),
                                                  c.blocks[k].pose, clock[k].data(), &bias[k]));
      } else {
        pr_ids.push_back(problem.AddResidualBlock(f.pseudoranges[i].release(), loss.get(),
                                                  c.blocks[k].pose, clock[k].data()));
      }
    }
    for (auto& rr : f.range_rates)
      rr_ids.push_back(problem.AddResidualBlock(rr.release(), loss.get(), c.blocks[k].pose,
                                                c.blocks[k].motion, clock[k].data()));
    out.nodes[k].pseudoranges = static_cast<int>(f.pseudoranges.size());
    out.nodes[k].range_rates = static_cast<int>(f.range_rates.size());
    out.pseudorange_factors += out.nodes[k].pseudoranges;
    out.range_rate_factors += out.nodes[k].range_rates;
  }

  // The chunked warm start of the loosely coupled batch, with each node's clock (and PL bias)
  // chunked and held with it: a long TC run starts its full solve near the solution too.
  detail::NodeExtraBlocks extras(n);
  for (size_t k = 0; k < n; ++k) {
    extras[k].push_back(clock[k].data());
    if (tight.estimate_pl_bias) extras[k].push_back(&bias[k]);
  }
  detail::warm_start(problem, c, opt, res.report, extras);
  detail::solve_batch(problem, c, opt, t_start, res, extras);
  // make_nodes counted every epoch inside the IMU span: report those whose signals were used
  // (as run_fixed_lag_tight does).
  res.report.positions_used = 0;
  for (size_t k = 0; k < n; ++k) {
    res.has_position[k] = out.nodes[k].pseudoranges > 0;
    res.report.positions_used += res.has_position[k] ? 1 : 0;
    out.nodes[k].clock_m = clock[k][0];
    out.nodes[k].clock_drift_m_s = clock[k][1];
    out.nodes[k].pl_bias_m = bias[k];
  }
  out.pseudorange_chi2_per_factor = detail::chi2_per_factor(problem, pr_ids);
  out.range_rate_chi2_per_factor = detail::chi2_per_factor(problem, rr_ids);
  if (opt.compute_covariance) detail::batch_covariance(problem, c, opt, res, &extras);
  detail::report_clock_jumps(epochs, out);
  return out;
}

}  // namespace plnav::fgo
