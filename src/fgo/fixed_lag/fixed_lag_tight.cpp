// Tightly coupled fixed-lag smoother: the loosely coupled sliding window (window.hpp) with a
// clock block and the run's bias states per node and the signal factors of each epoch, each
// added from its AttachedFactor value (tc_graph.hpp).
#include <algorithm>
#include <chrono>
#include <limits>

#include "../graph/graph.hpp"
#include "../graph/tc_graph.hpp"
#include "../graph/tc_phase.hpp"
#include "fixed_lag_check.hpp"
#include "plnav/core/error.hpp"
#include "window.hpp"
#include "window_phase.hpp"

namespace plnav::fgo {
namespace {

/// opt.compute_covariance: the antenna ENU covariance of the newest node as the window has it
/// after the update (the causal output's: float, or with the held DDs when fixed), for the
/// runner's NEES; NaN when not available (the runner skips it). Outside the update timing.
void flt_newest_cov(detail::SlidingWindow& sw, bool solved, const FgoOptions& opt,
                    SmootherResult& res) {
  Eigen::Matrix3d c_enu_m2 = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd cov;
  if (solved && sw.newest_covariance(cov)) {
    const int o = sw.tangent_offset(detail::kPoseBlock);
    const Eigen::Matrix<double, 6, 6> c_pose = cov.block<6, 6>(o, o);
    c_enu_m2 = detail::antenna_cov_enu(res.states.back(), c_pose, opt.lever_arm_frd_m);
  }
  res.p_ant_cov_enu_m2.push_back(c_enu_m2);
  res.p_ant_std_enu_m.push_back(c_enu_m2.diagonal().cwiseMax(0.0).cwiseSqrt());
}

}  // namespace

TightResult run_fixed_lag_tight(const std::vector<ImuSample>& imu,
                                const std::vector<GnssEpoch>& epochs, const NavState& init,
                                const FgoOptions& opt, const TightOptions& tight,
                                std::vector<NavState>* lagged) {
  TightResult out;
  SmootherResult& res = out.smoother;
  detail::validate_imu(imu, opt, res.report);
  tight.validate();
  detail::validate_epochs(epochs);
  const std::vector<detail::Node> nodes =
      detail::make_nodes(imu, detail::epoch_times(epochs), opt, res.report);
  // make_nodes counted every epoch inside the IMU span; a TC run reports the epochs whose
  // signals were used (counted below, as run_batch_tight does), not both.
  res.report.positions_used = 0;
  detail::ImuCursor cursor(imu);
  const NavState x0 = detail::state_at_first_node(init, nodes[0].t_s, cursor, imu, opt);
  const Eigen::Vector3d origin = x0.p_ecef_m;
  // Bias states by row: every node carries every state of the run (tc_graph.hpp BiasState),
  // their start values from the signals at the initial antenna position.
  std::vector<detail::BiasState> biases = detail::bias_states(epochs, tight);
  detail::bias_starts_from_signals(
      epochs, [&](size_t) { return antenna_position(x0, opt.lever_arm_frd_m); }, biases);
  const size_t nb = biases.size();
  // Carrier phase: one ambiguity slot per signal after the bias states (window_phase.hpp).
  static const std::vector<GnssEpoch> kNoEpochs;
  detail::WindowPhase phase(tight.carrier_phase ? epochs : kNoEpochs,
                            detail::kBiasBlock + static_cast<int>(nb), opt, tight);
  const size_t ns = static_cast<size_t>(phase.slots());
  // The arcs as the batch counts them (and its checks of every phase row: InputError).
  if (tight.carrier_phase)
    out.phase_arcs = static_cast<int>(detail::phase_arcs(epochs).arcs.size());
  detail::SlidingWindow sw(opt, {true, static_cast<int>(nb + ns)});
  const std::unique_ptr<ceres::LossFunction> loss = detail::make_loss(tight.loss, tight.loss_scale);
  auto& win = sw.nodes();
  std::vector<double> durations_s;  // per update: solve + marginalisation (s)
  detail::WindowConsistency check(opt.window_nodes);
  detail::JumpReach reach;
  // Clock start: fitted to the first epoch with signals at the initial antenna position (the
  // first node's prior is centred on it); no solve runs before a signal arrives.
  // Undifferenced: the drift too, from that epoch's range rates (a free-running receiver
  // clock drifts ~1e2 m/s).
  double clock0 = 0.0, drift0 = 0.0;
  for (const GnssEpoch& e : epochs)
    if (detail::clock_from_signals(e, antenna_position(x0, opt.lever_arm_frd_m), &clock0)) {
      if (e.undifferenced)
        detail::drift_from_signals(e, antenna_position(x0, opt.lever_arm_frd_m), x0.v_ecef_m_s,
                                   &drift0);
      break;
    }
  bool clock_seen = false;
  auto state_of = [&](const detail::WindowNode& n) {
    return detail::state_from_blocks(n.x, n.t_s, origin);
  };
  // The clock of a node as it leaves the window (nodes leave in order: the j-th is node j).
  auto bias_info = [&](const detail::WindowNode& n, TightNodeInfo& i) {
    std::vector<const double*> values(nb);
    for (size_t b = 0; b < nb; ++b)
      values[b] = &n.bias[b];
    detail::set_bias_info(biases, values.data(), i);
  };
  // A lagged node's `fixed`: its arcs under the holds validated at the update it left at.
  auto lagged_info = [&](const detail::WindowNode& n) {
    TightNodeInfo i = out.nodes[out.lagged_nodes.size()];
    i.fixed_dd = phase.on_marginalise();
    i.ambiguities_fixed = i.phases > 0 && i.fixed_dd >= tight.fixed_min_dd;
    i.clock_m = n.clock[0];
    i.clock_drift_m_s = n.clock[1];
    bias_info(n, i);
    out.lagged_nodes.push_back(i);
  };
  for (size_t k = 0; k < nodes.size(); ++k) {
    const double t = nodes[k].t_s;
    auto node = std::make_unique<detail::WindowNode>();
    node->t_s = t;
    NavState xk = x0;
    if (k == 0) {
      detail::add_nav_prior(sw, x0, opt, origin);
      node->clock[0] = clock0;
      node->clock[1] = drift0;
      for (const detail::BiasState& b : biases)
        node->bias.push_back(b.start_m);
      node->bias.resize(nb + ns, 0.0);
    } else {
      detail::WindowNode& last = *win.back();
      phase.release_holds(last);
      const NavState xl = state_of(last);
      auto pre = cursor.integrate(last.t_s, t, xl.bg_rad_s, xl.ba_m_s2, opt.noise);
      xk = detail::predict(xl, *pre, opt, t);
      const double dt = t - last.t_s;
      node->clock[0] = last.clock[0] + last.clock[1] * dt;
      node->clock[1] = last.clock[1];
      node->bias = last.bias;
      detail::add_imu_link(last, pre, xl, opt);
      reach.link(pre->covariance(), xl.q_eb.toRotationMatrix());
      // An undecidable clock step (GnssEpoch::clock_reset): no clock link into this node, whose
      // clock starts from its own signals at the predicted antenna.
      const GnssEpoch* e = nodes[k].fix >= 0 ? &epochs[size_t(nodes[k].fix)] : nullptr;
      const bool reset = e && e->clock_reset;
      if (reset)
        detail::clock_from_signals(*e, antenna_position(xk, opt.lever_arm_frd_m), &node->clock[0]);
      for (detail::AttachedFactor& f : detail::make_link_factors(dt, !reset, tight, biases))
        last.factors.push_back(std::move(f));
      phase.add_ties(last, dt);
    }
    node->x = detail::blocks_from_state(xk, origin);
    const Eigen::Vector3d p_pred_m(node->x.pose[0], node->x.pose[1], node->x.pose[2]);
    double var_epoch_m2 = -1.0;  // the jump check's measurement variance of this node
    TightNodeInfo info;
    std::vector<detail::AttachedFactor> own;  // the epoch's factors, attached after the bridge
    const GnssEpoch* epoch = nodes[k].fix >= 0 ? &epochs[size_t(nodes[k].fix)] : nullptr;
    if (epoch) {
      const GnssEpoch& e = epochs[size_t(nodes[k].fix)];
      var_epoch_m2 = detail::epoch_position_var_m2(e.pseudoranges, tight,
                                                   antenna_position(xk, opt.lever_arm_frd_m));
      const Eigen::Vector3d omega_b = cursor.at(t).gyro_rad_s - xk.bg_rad_s;
      detail::EpochFactors f =
          detail::make_epoch_factors(e, origin, omega_b, opt, tight, biases, loss.get());
      for (detail::AttachedFactor& a : f.factors)
        own.push_back(std::move(a));
      info.pseudoranges = f.pseudoranges;
      info.range_rates = f.range_rates;
      out.pseudorange_factors += info.pseudoranges;
      out.range_rate_factors += info.range_rates;
      if (info.pseudoranges > 0) {
        ++res.report.positions_used;
        clock_seen = true;
      }
    }
    if (k == 0)
      for (detail::AttachedFactor& f : detail::make_first_priors(
               Eigen::Vector2d(node->clock[0], node->clock[1]), tight, biases))
        sw.add_prior(std::move(f));
    win.push_back(std::move(node));
    // The phase rows after the node is in the window (the gap bridge predicts from it).
    phase.add_epoch(sw, tight.carrier_phase ? epoch : nullptr, origin, loss.get(), own, out);
    if (k == 0) phase.add_first_priors(sw);
    if (tight.carrier_phase && epoch) {
      info.phases = static_cast<int>(epoch->phases.size());
      out.phase_factors += info.phases;
    }
    const auto start = std::chrono::steady_clock::now();
    phase.begin_update();
    if (clock_seen) {
      std::string message;
      if (sw.solve(res.report, &message)) {
        check.add(t, res.report.final_cost, detail::window_dof(sw), res.report);
        const double* pose = win.back()->x.pose;
        if (k > 0)
          check.jump(t, Eigen::Vector3d(pose[0], pose[1], pose[2]) - p_pred_m,
                     reach.var_m2(t, std::max(0.0, var_epoch_m2), opt), res.report);
        if (info.phases > 0) phase.resolve(sw, res.report, out, info);
      } else
        detail::count_unusable(t, message, res.report);
    } else {
      ++res.report.updates_skipped;
    }
    if (var_epoch_m2 > 0.0 && info.pseudoranges > 0) reach.fix(t, var_epoch_m2);
    if (static_cast<int>(win.size()) > opt.window_nodes) {
      if (tight.carrier_phase) phase.carry_holds(*win.front(), out);
      const std::unique_ptr<detail::WindowNode> d = sw.marginalise_front();
      res.lagged.push_back(state_of(*d));
      lagged_info(*d);
      res.lagged_delay_s = std::max(res.lagged_delay_s, t - d->t_s);
    }
    durations_s.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    const detail::WindowNode& latest = *win.back();
    res.states.push_back(state_of(latest));
    if (opt.compute_covariance) flt_newest_cov(sw, clock_seen, opt, res);
    res.has_position.push_back(info.pseudoranges > 0);
    info.clock_m = latest.clock[0];
    info.clock_drift_m_s = latest.clock[1];
    bias_info(latest, info);
    out.fixed_nodes += info.ambiguities_fixed ? 1 : 0;
    out.nodes.push_back(info);
  }
  if (tight.carrier_phase) phase.report(sw, out);
  for (const auto& n : win) {
    res.lagged.push_back(state_of(*n));
    lagged_info(*n);
  }
  if (!win.empty())
    res.lagged_delay_s = std::max(res.lagged_delay_s, win.back()->t_s - win.front()->t_s);
  detail::latency_stats(std::move(durations_s), res.report);
  check.finish(res.report);
  detail::set_bias_names(biases, out);
  detail::report_clock_jumps(epochs, out);
  if (lagged) *lagged = res.lagged;
  return out;
}

}  // namespace plnav::fgo
