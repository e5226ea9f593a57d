// `plnav plan PLAN.yaml [--out DIR]`: where to put the pseudolites. Keys and outputs:
// docs/plan.md.
#include <iostream>
#include <memory>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::cli {
namespace {

struct PlanArgs {
  std::string config, out = "out/plan";
  long threads = 0;
  CLI::Option* threads_option = nullptr;  ///< Counted when --threads was given.
};

void run(const PlanArgs& a) {
  plan::PlanConfig cfg = plan::load_plan_config(a.config);
  if (a.threads_option && a.threads_option->count() > 0) {
    // The same rule and message as PLAN.yaml optimiser.threads.
    const std::string problem = plan::threads_problem(a.threads);
    if (!problem.empty()) throw InputError("--threads: " + problem);
    cfg.threads = static_cast<int>(a.threads);
  }
  const plan::PlanRun run = plan::run_plan(cfg);
  const auto files = plan::write_plan_outputs(run, a.out);
  std::cout << plan::plan_summary(run);
  std::cout << "wrote " << a.out << "/{";
  for (size_t i = 0; i < files.size(); ++i)
    std::cout << (i ? "," : "") << files[i];
  std::cout << "}\n";
}

void setup(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  app.add_option("config", a->config, "PLAN.yaml (docs/plan.md)")->required();
  app.add_option("--out", a->out, "Output folder")->capture_default_str();
  a->threads_option = app.add_option("--threads", a->threads,
                                     "Threads, 0..256 (0 = all cores; default: the file's value)");
  app.callback([a] { run(*a); });
}

const bool registered_plan = register_command(
    {"plan", "Where to put the pseudolites: DOP maps and a site optimiser", &setup});

}  // namespace
}  // namespace plnav::cli
