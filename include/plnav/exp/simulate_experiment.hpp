#pragma once
/// @file simulate_experiment.hpp
/// Simulating an experiment's recording through the simulator (plnav/sim/simulate.hpp): the
/// scenario is simulated, its files and experiment.yaml written into a folder, and that
/// experiment loaded.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plnav/exp/experiment.hpp"

namespace plnav::exp {

/// Simulates scenario_path (with seed when given, else the scenario's own seed) into out_dir and
/// loads the experiment.yaml written there.
Experiment simulate_experiment(const std::string& scenario_path, std::optional<uint64_t> seed,
                               const std::string& out_dir);

/// What a YAML file given to `plnav run` is, told by its top-level keys: an experiment
/// (`configurations` or `inputs`) or a scenario (`nav_file` or `trajectory`). Throws InputError
/// naming the file when it is neither (or has keys of both).
enum class RunFileKind { kExperiment, kScenario };
RunFileKind run_file_kind(const std::string& path);

/// e with the recording of `recording` (inputs, base position, seed): the settings
/// (configurations, LS, FGO, evaluation, outputs) stay e's.
Experiment with_inputs_of(const Experiment& e, const Experiment& recording);

/// Where the shipped default examples/parking_lot/ is looked for, in order: the working
/// directory (examples/parking_lot), then relative to the executable (symbolic links resolved):
/// <exe dir>/../share/plnav/examples/parking_lot (the `cmake --install` layout),
/// <exe dir>/../examples/parking_lot and <exe dir>/../../examples/parking_lot (a build folder
/// inside the source tree). No compiled-in path: an installed or copied plnav finds its own.
std::vector<std::string> default_example_candidates(const std::string& executable_path);
/// The first candidate folder that holds a scenario.yaml (the folder may also hold an
/// experiment.yaml with its data), lexically normalised; empty when none does.
std::string find_default_example(const std::string& executable_path);

/// True when every input file of e exists.
bool inputs_exist(const Experiment& e);

}  // namespace plnav::exp
