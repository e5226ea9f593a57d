// Fixed-lag smoother: sliding window of nodes, marginalisation of the oldest into a prior.
#include <chrono>
#include <deque>

#include <ceres/ceres.h>

#include "graph.hpp"
#include "marginalization.hpp"
#include "plnav/core/error.hpp"

namespace plnav::fgo {

using detail::StateBlocks;

struct FixedLagSmoother::Impl {
  struct Entry {
    double t_s = 0.0;
    StateBlocks x{};
    std::unique_ptr<PositionFactor> pos;         // at this node
    std::unique_ptr<ImuFactor> imu;              // this node -> next
    std::unique_ptr<BiasRandomWalkFactor> bias;  // this node -> next
  };
  FgoOptions opt;
  NavState init;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // local origin of the position blocks
  std::deque<std::unique_ptr<Entry>> win;
  std::unique_ptr<PriorFactor> prior;  // on win.front(): initial prior or marginalisation prior
  std::unique_ptr<ceres::LossFunction> loss;
  PoseManifold manifold;
  std::vector<NavState> marginalised;
  SmootherReport report;
  long fixes_seen = 0;
  double last_update_s = 0.0;

  void solve();
  void marginalise_front();
};

FixedLagSmoother::FixedLagSmoother(const FgoOptions& options, const NavState& init)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->opt = options;
  impl_->init = init;
  impl_->origin = init.p_ecef_m;
  impl_->loss = detail::make_loss(options);
}

FixedLagSmoother::~FixedLagSmoother() = default;

NavState FixedLagSmoother::add_node(double t_s, std::shared_ptr<Preintegration> pre,
                                    const PositionFix* fix) {
  Impl& m = *impl_;
  const auto start = std::chrono::steady_clock::now();
  auto e = std::make_unique<Impl::Entry>();
  e->t_s = t_s;
  if (m.win.empty()) {
    NavState x0 = m.init;
    x0.t_s = t_s;
    e->x = detail::blocks_from_state(x0, m.origin);
    m.prior = detail::make_prior_factor(x0, m.opt, m.origin);
  } else {
    if (!pre || !(pre->dt_s() > 0.0))
      throw std::invalid_argument("fixed lag: node needs a non-empty preintegration");
    Impl::Entry& last = *m.win.back();
    const NavState xl = detail::state_from_blocks(last.x, last.t_s, m.origin);
    e->x = detail::blocks_from_state(detail::predict(xl, *pre, m.opt, t_s), m.origin);
    last.imu = detail::make_imu_factor(pre, xl, m.opt);
    last.bias = detail::make_bias_factor(pre->dt_s(), m.opt);
  }
  if (fix) {
    e->pos = detail::make_position_factor(*fix, m.opt, m.origin);
    ++m.fixes_seen;
    ++m.report.positions_used;
  }
  m.win.push_back(std::move(e));
  if (m.fixes_seen >= 2) {
    m.solve();
  } else {
    ++m.report.updates_skipped;
  }
  if (static_cast<int>(m.win.size()) > m.opt.window_nodes) m.marginalise_front();
  m.last_update_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return latest();
}

void FixedLagSmoother::Impl::solve() {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (auto& e : win) {
    problem.AddParameterBlock(e->x.pose, 7, &manifold);
    problem.AddParameterBlock(e->x.motion, 9);
  }
  problem.AddResidualBlock(prior.get(), nullptr, win.front()->x.pose, win.front()->x.motion);
  for (size_t k = 0; k < win.size(); ++k) {
    Entry& e = *win[k];
    if (e.pos) problem.AddResidualBlock(e.pos.get(), loss.get(), e.x.pose);
    if (k + 1 == win.size()) continue;
    Entry& n = *win[k + 1];
    problem.AddResidualBlock(e.imu.get(), nullptr, e.x.pose, e.x.motion, n.x.pose, n.x.motion);
    problem.AddResidualBlock(e.bias.get(), nullptr, e.x.motion, n.x.motion);
  }
  const ceres::Solver::Options so = detail::solver_options(opt, true);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  report.iterations += static_cast<int>(summary.iterations.size()) - 1;
  report.final_cost = summary.final_cost;
}

void FixedLagSmoother::Impl::marginalise_front() {
  Entry& d = *win[0];
  Entry& k = *win[1];
  marginalised.push_back(detail::state_from_blocks(d.x, d.t_s, origin));
  std::vector<detail::MargTerm> terms;
  terms.push_back({prior.get(), nullptr, {0, 1}});
  if (d.pos) terms.push_back({d.pos.get(), loss.get(), {0}});
  terms.push_back({d.imu.get(), nullptr, {0, 1, 2, 3}});
  terms.push_back({d.bias.get(), nullptr, {1, 3}});
  double* blocks[4] = {d.x.pose, d.x.motion, k.x.pose, k.x.motion};
  prior = detail::marginalise(terms, blocks);
  win.pop_front();
}

NavState FixedLagSmoother::latest() const {
  const auto& e = *impl_->win.back();
  return detail::state_from_blocks(e.x, e.t_s, impl_->origin);
}

const std::vector<NavState>& FixedLagSmoother::marginalised() const {
  return impl_->marginalised;
}

std::vector<NavState> FixedLagSmoother::window() const {
  std::vector<NavState> out;
  for (const auto& e : impl_->win)
    out.push_back(detail::state_from_blocks(e->x, e->t_s, impl_->origin));
  return out;
}

const SmootherReport& FixedLagSmoother::report() const {
  return impl_->report;
}
double FixedLagSmoother::last_update_s() const {
  return impl_->last_update_s;
}

SmootherResult run_fixed_lag(const std::vector<ImuSample>& imu,
                             const std::vector<PositionFix>& fixes, const NavState& init,
                             const FgoOptions& opt, std::vector<NavState>* lagged) {
  SmootherResult res;
  detail::validate_inputs(imu, fixes, opt, res.report);
  const std::vector<detail::Node> nodes =
      detail::make_nodes(imu, detail::fix_times(fixes), opt, res.report);
  detail::ImuCursor cursor(imu);
  NavState x0 = init;
  if (init.t_s < nodes[0].t_s - 1e-6 && init.t_s >= imu.front().t_s) {
    auto p = cursor.integrate(init.t_s, nodes[0].t_s, init.bg_rad_s, init.ba_m_s2, opt.noise);
    x0 = detail::predict(init, *p, opt, nodes[0].t_s);
  }
  FixedLagSmoother fl(opt, x0);
  for (size_t k = 0; k < nodes.size(); ++k) {
    std::shared_ptr<Preintegration> pre;
    if (k > 0) {
      const NavState last = fl.latest();
      pre =
          cursor.integrate(nodes[k - 1].t_s, nodes[k].t_s, last.bg_rad_s, last.ba_m_s2, opt.noise);
    }
    const PositionFix* fix = nodes[k].fix >= 0 ? &fixes[nodes[k].fix] : nullptr;
    res.states.push_back(fl.add_node(nodes[k].t_s, pre, fix));
    res.has_position.push_back(fix != nullptr);
  }
  const SmootherReport& r = fl.report();
  res.report.updates_skipped = r.updates_skipped;
  res.report.iterations = r.iterations;
  res.report.final_cost = r.final_cost;
  if (lagged) {
    *lagged = fl.marginalised();
    for (const NavState& s : fl.window())
      lagged->push_back(s);
  }
  return res;
}

}  // namespace plnav::fgo
