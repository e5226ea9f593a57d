// Fuzz targets: the YAML readers of the scenario (plnav simulate), the experiment (plnav run)
// and the plan config (plnav plan). Input files that a config names need not exist (the experiment
// is read with load_experiment_unchecked_files); siblings of the seed are linked next to the
// mutant.
#include "driver.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/sim/scenario.hpp"

int main(int argc, char** argv) {
  using plnav::fuzz::source_path;
  const std::string c = "fuzz/corpus/parking_lot/";
  const std::vector<plnav::fuzz::Target> targets = {
      {"scenario",
       "scenario.yaml",
       {source_path("examples/parking_lot/scenario.yaml"),
        source_path("examples/parking_garage/scenario.yaml")},
       [](const std::string& p) { (void)plnav::sim::load_scenario(p); }},
      {"experiment",
       "experiment.yaml",
       {source_path(c + "experiment.yaml"), source_path(c + "experiment_fgo.yaml")},
       [](const std::string& p) { (void)plnav::exp::load_experiment_unchecked_files(p); }},
      {"plan_config",
       "plan.yaml",
       {source_path("examples/parking_lot_plan/plan.yaml")},
       [](const std::string& p) { (void)plnav::plan::load_plan_config(p); }},
  };
  return plnav::fuzz::run_fuzz_main(argc, argv, targets);
}
