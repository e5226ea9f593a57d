#pragma once
/// @file exp_fixture.hpp
/// The shipped default scenario simulated once per test binary (its files are the data of the
/// experiment tests), and small file helpers.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav::test {

inline std::filesystem::path default_scenario() {
  return std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "parking_lot" / "scenario.yaml";
}

/// Folder with the default scenario's simulated files and experiment.yaml (seed 1).
inline const std::filesystem::path& simulated_default() {
  static const std::filesystem::path dir = [] {
    const auto d = temp_dir("exp_default_sim");
    exp::simulate_experiment(default_scenario().string(), std::nullopt, d.string());
    return d;
  }();
  return dir;
}

/// Text of the experiment.yaml that the simulator wrote for the default scenario.
inline std::string emitted() {
  return read_file(simulated_default() / "experiment.yaml");
}

/// Replaces the first occurrence of `from` in text (fails the test when absent).
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The run of the signal configuration called name (std::runtime_error when there is none).
inline const exp::ConfigurationRun& configuration(const exp::SeedRun& run,
                                                  const std::string& name) {
  for (const auto& r : run.configurations)
    if (r.config.name == name) return r;
  throw std::runtime_error("no configuration " + name);
}

}  // namespace plnav::test
