// The summary `plnav plan` prints on stdout.
#include <fmt/format.h>

#include "plnav/plan/plan.hpp"

namespace plnav::plan {

std::string plan_summary(const PlanRun& run) {
  const PlanConfig& c = run.config;
  const OptimiserResult& r = run.result;
  const std::string m = to_string(c.objective.metric);
  const std::string st = to_string(c.objective.statistic);
  std::string o = fmt::format(
      "plnav plan: {} points x {} epochs = {} samples, {} candidate sites ({} rejected by the "
      "distance constraints), k = {}\n",
      run.points_enu_m.size(),
      run.geometry.n_samples() / std::max<size_t>(1, run.points_enu_m.size()),
      run.geometry.n_samples(), run.candidates.size(), run.rejected.size(), c.optimiser.k);
  o += fmt::format("objective: {} of {} ({}); samples without a solution count {:g}\n", st, m,
                   metric_unit(c.objective.metric), c.objective.unsolvable_value);
  // Each statistic once; the objective is the one named above.
  const auto line = [&](const std::string& what, const SetStats& s) {
    o += fmt::format("  {:<28} mean {:8.3f}  p95 {:8.3f}  max {:8.3f}  <4 signals {:5.1f} %\n",
                     what, s.mean, s.p95, s.max, 100.0 * s.lt4_share);
  };
  line("no new pseudolite", run.none);
  if (run.best_single >= 0)
    line(fmt::format("best single: {}", run.candidates[size_t(run.best_single)].id),
         run.best_single_stats);
  std::string ids;
  for (int i : r.best.sites)
    ids += fmt::format("{}{}", ids.empty() ? "" : ", ", run.candidates[size_t(i)].id);
  if (c.optimiser.k > 0) line(fmt::format("chosen: {}", ids), run.chosen);
  if (c.optimiser.k > 0 && r.method == Method::kExhaustive) {
    o += fmt::format("method exhaustive: all {:g} sets evaluated, the chosen set is optimal",
                     r.combinations);
  } else if (c.optimiser.k > 0) {
    o += fmt::format("method greedy_swap: {} start(s), {} swap(s)", r.restarts, r.swaps);
    if (!r.exact)
      o += fmt::format(
          "; the chosen set is a local optimum (no single swap improves it), not proven the "
          "best of the {:g} sets (optimiser.method: exhaustive evaluates them all)",
          r.combinations);
  } else {
    o += "k = 0: the fixed pseudolites evaluated";
  }
  o += fmt::format("; {:.3g} sample evaluations; geometry {:.2f} s, optimiser {:.2f} s\n",
                   double(r.evaluations), run.geometry_s, run.optimise_s);
  return o;
}

}  // namespace plnav::plan
