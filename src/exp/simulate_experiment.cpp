/// @file simulate_experiment.cpp
/// Bridge to the simulator, and where the shipped default lives.

#include "plnav/exp/simulate_experiment.hpp"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "plnav/core/error.hpp"
#include "plnav/core/yaml_reader.hpp"

#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav::exp {

namespace fs = std::filesystem;

Experiment simulate_experiment(const std::string& scenario_path, std::optional<uint64_t> seed,
                               const std::string& out_dir) {
  sim::Scenario sc = sim::load_scenario(scenario_path);
  if (seed) sc.seed = *seed;
  const sim::Simulation s = sim::simulate(sc);
  sim::write_simulation(sc, s, out_dir);
  return load_experiment((fs::path(out_dir) / "experiment.yaml").string());
}

RunFileKind run_file_kind(const std::string& path) {
  const YAML::Node root = yaml::load_file(path);
  const auto has = [&](const char* k) { return root.IsMap() && root[k]; };
  const bool experiment = has("configurations") || has("inputs");
  const bool scenario = has("nav_file") || has("trajectory");
  if (experiment != scenario) return experiment ? RunFileKind::kExperiment : RunFileKind::kScenario;
  throw InputError(path, root.IsMap() ? yaml::line_of(root) : 0,
                   std::string(experiment ? "has keys of both" : "is neither") +
                       " an experiment (top-level 'configurations' and 'inputs', docs/run.md) " +
                       (experiment ? "and" : "nor") +
                       " a scenario (top-level 'nav_file' and 'trajectory', docs/simulate.md)");
}

Experiment with_inputs_of(const Experiment& e, const Experiment& recording) {
  Experiment out = e;
  out.inputs = recording.inputs;
  out.base_ecef_m = recording.base_ecef_m;
  out.seed = recording.seed;
  return out;
}

std::vector<std::string> default_example_candidates(const std::string& executable_path) {
  const fs::path rel = fs::path("examples") / "parking_lot";
  std::vector<std::string> out = {rel.string()};
  if (executable_path.empty()) return out;
  std::error_code ec;
  fs::path exe = fs::canonical(fs::path(executable_path), ec);
  if (ec) exe = fs::absolute(fs::path(executable_path), ec);
  const fs::path bin = exe.parent_path();
  for (const fs::path& c :
       {bin / ".." / "share" / "plnav" / rel, bin / ".." / rel, bin / ".." / ".." / rel})
    out.push_back(c.lexically_normal().string());
  return out;
}

std::string find_default_example(const std::string& executable_path) {
  for (const std::string& c : default_example_candidates(executable_path)) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(c) / "scenario.yaml", ec))
      return fs::path(c).lexically_normal().string();
  }
  return {};
}

bool inputs_exist(const Experiment& e) {
  const ExperimentInputs& in = e.inputs;
  std::vector<std::string> files = {in.rover_obs, in.base_obs, in.pl_config, in.imu, in.truth};
  files.insert(files.end(), in.nav.begin(), in.nav.end());
  for (const std::string& f : files)
    if (!f.empty() && !fs::is_regular_file(f)) return false;
  return true;
}

}  // namespace plnav::exp
