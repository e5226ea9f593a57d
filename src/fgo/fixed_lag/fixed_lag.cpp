// Fixed-lag smoother: sliding window of nodes, marginalisation of the oldest into a prior.
#include <algorithm>
#include <chrono>
#include <deque>

#include <ceres/ceres.h>

#include "../graph/graph.hpp"
#include "fixed_lag_check.hpp"
#include "plnav/core/error.hpp"
#include "window.hpp"

namespace plnav::fgo {

struct FixedLagSmoother::Impl {
  explicit Impl(const FgoOptions& o)
      : opt(o), window(o, detail::WindowLayout{}), check(o.window_nodes) {}
  FgoOptions opt;
  NavState init;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // local origin of the position blocks
  detail::SlidingWindow window;
  detail::WindowConsistency check;
  detail::JumpReach reach;
  std::unique_ptr<ceres::LossFunction> loss;
  std::vector<NavState> marginalised;
  double lagged_delay_s = 0.0;  // largest (newest time - node time) at a marginalisation
  std::vector<double> durations_s;
  mutable SmootherReport report;
  long fixes_seen = 0;
  double last_update_s = 0.0;
};

FixedLagSmoother::FixedLagSmoother(const FgoOptions& options, const NavState& init)
    : impl_(std::make_unique<Impl>(options)) {
  options.validate();
  impl_->init = init;
  impl_->origin = init.p_ecef_m;
  impl_->loss = detail::make_loss(options);
}

FixedLagSmoother::~FixedLagSmoother() = default;

NavState FixedLagSmoother::add_node(double t_s, std::shared_ptr<Preintegration> pre,
                                    const PositionFix* fix) {
  Impl& m = *impl_;
  const auto start = std::chrono::steady_clock::now();
  auto& win = m.window.nodes();
  auto e = std::make_unique<detail::WindowNode>();
  e->t_s = t_s;
  const bool first = win.empty();
  if (first) {
    NavState x0 = m.init;
    x0.t_s = t_s;
    e->x = detail::blocks_from_state(x0, m.origin);
    detail::add_nav_prior(m.window, x0, m.opt, m.origin);
  } else {
    if (!pre || !(pre->dt_s() > 0.0))
      throw std::invalid_argument("fixed lag: node needs a non-empty preintegration");
    detail::WindowNode& last = *win.back();
    const NavState xl = detail::state_from_blocks(last.x, last.t_s, m.origin);
    e->x = detail::blocks_from_state(detail::predict(xl, *pre, m.opt, t_s), m.origin);
    detail::add_imu_link(last, pre, xl, m.opt);
    m.reach.link(pre->covariance(), xl.q_eb.toRotationMatrix());
  }
  const Eigen::Vector3d p_pred_m(e->x.pose[0], e->x.pose[1], e->x.pose[2]);
  const double var_fix_m2 = fix ? fix->cov_ecef_m2.trace() / 3.0 * m.opt.position_cov_scale : 0.0;
  if (fix) {
    e->factors.push_back({detail::make_position_factor(*fix, m.opt, m.origin),
                          m.loss.get(),
                          {{0, detail::kPoseBlock}}});
    ++m.fixes_seen;
    ++m.report.positions_used;
  }
  win.push_back(std::move(e));
  if (m.fixes_seen >= 2) {
    std::string message;
    if (m.window.solve(m.report, &message)) {
      m.check.add(t_s, m.report.final_cost, detail::window_dof(m.window), m.report);
      const double* pose = win.back()->x.pose;
      if (!first)
        m.check.jump(t_s, Eigen::Vector3d(pose[0], pose[1], pose[2]) - p_pred_m,
                     m.reach.var_m2(t_s, var_fix_m2, m.opt), m.report);
    } else
      detail::count_unusable(t_s, message, m.report);
  } else {
    ++m.report.updates_skipped;
  }
  if (fix) m.reach.fix(t_s, var_fix_m2);
  if (static_cast<int>(win.size()) > m.opt.window_nodes) {
    const std::unique_ptr<detail::WindowNode> d = m.window.marginalise_front();
    m.marginalised.push_back(detail::state_from_blocks(d->x, d->t_s, m.origin));
    m.lagged_delay_s = std::max(m.lagged_delay_s, t_s - d->t_s);
  }
  m.last_update_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.durations_s.push_back(m.last_update_s);
  return latest();
}

NavState FixedLagSmoother::latest() const {
  const auto& e = *impl_->window.nodes().back();
  return detail::state_from_blocks(e.x, e.t_s, impl_->origin);
}

const std::vector<NavState>& FixedLagSmoother::marginalised() const {
  return impl_->marginalised;
}

std::vector<NavState> FixedLagSmoother::window() const {
  std::vector<NavState> out;
  for (const auto& e : impl_->window.nodes())
    out.push_back(detail::state_from_blocks(e->x, e->t_s, impl_->origin));
  return out;
}

const SmootherReport& FixedLagSmoother::report() const {
  detail::latency_stats(impl_->durations_s, impl_->report);
  impl_->check.finish(impl_->report);
  return impl_->report;
}
double FixedLagSmoother::last_update_s() const {
  return impl_->last_update_s;
}
double FixedLagSmoother::lagged_delay_s() const {
  return impl_->lagged_delay_s;
}

SmootherResult run_fixed_lag(const std::vector<ImuSample>& imu,
                             const std::vector<PositionFix>& fixes, const NavState& init,
                             const FgoOptions& opt, std::vector<NavState>* lagged) {
  SmootherResult res;
  detail::validate_inputs(imu, fixes, opt, res.report);
  // The gate predicts from init and judges a fix on what came before it, except a fix only the
  // constant-velocity check accepts: that one waits for the next fix (one epoch of look-ahead,
  // docs/fgo.md "Outlier gate"); a real-time gate would add it when the next one confirms it.
  const std::vector<bool> rejected = detail::gate_fixes(imu, fixes, init, opt, res.report);
  const std::vector<detail::Node> nodes =
      detail::make_nodes(imu, detail::fix_times(fixes), opt, res.report);
  detail::ImuCursor cursor(imu);
  FixedLagSmoother fl(opt, detail::state_at_first_node(init, nodes[0].t_s, cursor, imu, opt));
  for (size_t k = 0; k < nodes.size(); ++k) {
    std::shared_ptr<Preintegration> pre;
    if (k > 0) {
      const NavState last = fl.latest();
      pre =
          cursor.integrate(nodes[k - 1].t_s, nodes[k].t_s, last.bg_rad_s, last.ba_m_s2, opt.noise);
    }
    const int f = nodes[k].fix;
    const PositionFix* fix = f >= 0 && !rejected[static_cast<size_t>(f)] ? &fixes[f] : nullptr;
    res.states.push_back(fl.add_node(nodes[k].t_s, pre, fix));
    res.has_position.push_back(fix != nullptr);
  }
  const SmootherReport& r = fl.report();
  res.report.updates_skipped = r.updates_skipped;
  res.report.iterations = r.iterations;
  res.report.final_cost = r.final_cost;
  res.report.updates_unusable = r.updates_unusable;
  res.report.trust_warnings += r.trust_warnings;
  res.report.update_median_s = r.update_median_s;
  res.report.update_p99_s = r.update_p99_s;
  res.report.update_max_s = r.update_max_s;
  res.report.window_chi2_median = r.window_chi2_median;
  res.report.window_chi2_max = r.window_chi2_max;
  res.report.window_chi2_above = r.window_chi2_above;
  res.report.window_chi2_longest_run = r.window_chi2_longest_run;
  res.report.window_jump_max_sigma = r.window_jump_max_sigma;
  res.report.window_jumps = r.window_jumps;
  res.report.window_inconsistent = r.window_inconsistent;
  res.report.warnings.insert(res.report.warnings.end(), r.warnings.begin(), r.warnings.end());
  res.lagged = fl.marginalised();
  const std::vector<NavState> last_window = fl.window();
  res.lagged.insert(res.lagged.end(), last_window.begin(), last_window.end());
  res.lagged_delay_s = fl.lagged_delay_s();
  if (!last_window.empty())
    res.lagged_delay_s =
        std::max(res.lagged_delay_s, last_window.back().t_s - last_window.front().t_s);
  if (lagged) *lagged = res.lagged;
  return res;
}

}  // namespace plnav::fgo
