#pragma once
/// @file scenario_files.hpp
/// Scenario variants on disk for the sim tests: a text written as
/// <temp>/plnav_test_<prefix><name>_<pid>/scenario.yaml, and the InputError its load must raise.

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav::test {

struct ScenarioFiles {
  std::string prefix;  ///< of the temporary folder names (one per test file)

  /// Writes text as scenario.yaml in the (emptied) folder prefix + name; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (temp_dir(prefix + name) / "scenario.yaml").string();
    std::ofstream(p) << text;
    return p;
  }

  /// Loads text (written by write) and returns the InputError it must raise, which must name
  /// the file; a failure of the test when there is none.
  InputError load_error(const std::string& name, const std::string& text) const {
    const std::string p = write(name, text);
    try {
      sim::load_scenario(p);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p) << e.what();
      return e;
    }
    ADD_FAILURE() << name << ": no error";
    return InputError("none");
  }
};

}  // namespace plnav::test
