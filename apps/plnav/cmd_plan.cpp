// `plnav plan PLAN.yaml [--out DIR]`: where to put the pseudolites. Keys and outputs:
// docs/plan.md.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::cli {
namespace {

struct PlanArgs {
  std::string config, out = "out/plan";
  int threads = -1;
};

void print_summary(const plan::PlanRun& run) {
  const auto& c = run.config;
  const auto& r = run.result;
  const std::string m = plan::to_string(c.objective.metric);
  const std::string st = plan::to_string(c.objective.statistic);
  std::cout << fmt::format(
      "plnav plan: {} points x {} epochs = {} samples, {} candidate sites ({} rejected by the "
      "distance constraints), k = {}\n",
      run.points_enu_m.size(),
      run.geometry.n_samples() / std::max<size_t>(1, run.points_enu_m.size()),
      run.geometry.n_samples(), run.candidates.size(), run.rejected.size(), c.optimiser.k);
  std::cout << fmt::format("objective: {} of {} ({}); samples without a solution count {:g}\n", st,
                           m, plan::metric_unit(c.objective.metric), c.objective.unsolvable_value);
  const auto line = [&](const std::string& what, const plan::SetStats& s) {
    std::cout << fmt::format(
        "  {:<28} {} {:8.3f}   mean {:8.3f}  p95 {:8.3f}  max {:8.3f}  "
        "<4 signals {:5.1f} %\n",
        what, st, s.objective, s.mean, s.p95, s.max, 100.0 * s.lt4_share);
  };
  line("no new pseudolite", run.none);
  if (run.best_single >= 0)
    line(fmt::format("best single: {}", run.candidates[size_t(run.best_single)].id),
         run.best_single_stats);
  std::string ids;
  for (int i : r.best.sites)
    ids += fmt::format("{}{}", ids.empty() ? "" : ", ", run.candidates[size_t(i)].id);
  if (c.optimiser.k > 0) line(fmt::format("chosen: {}", ids), run.chosen);
  std::cout << fmt::format(
      "method {}: {:g} combinations, {} swaps, {:.3g} sample evaluations; "
      "geometry {:.2f} s, optimiser {:.2f} s\n",
      plan::to_string(r.method), r.combinations, r.swaps, double(r.evaluations), run.geometry_s,
      run.optimise_s);
}

void run(const PlanArgs& a) {
  plan::PlanConfig cfg = plan::load_plan_config(a.config);
  if (a.threads >= 0) cfg.threads = a.threads;
  const plan::PlanRun run = plan::run_plan(cfg);
  const auto files = plan::write_plan_outputs(run, a.out);
  print_summary(run);
  std::cout << "wrote " << a.out << "/{";
  for (size_t i = 0; i < files.size(); ++i)
    std::cout << (i ? "," : "") << files[i];
  std::cout << "}\n";
}

void setup(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  app.add_option("config", a->config, "PLAN.yaml (docs/plan.md)")->required();
  app.add_option("--out", a->out, "Output folder")->capture_default_str();
  app.add_option("--threads", a->threads, "Threads (0 = all cores; default: the file's value)");
  app.callback([a] { run(*a); });
}

const bool registered_plan = register_command(
    {"plan", "Where to put the pseudolites: DOP maps and a site optimiser", &setup});

}  // namespace
}  // namespace plnav::cli
