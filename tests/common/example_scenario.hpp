#pragma once
/// @file example_scenario.hpp
/// The shipped example scenario (examples/parking_lot/scenario.yaml) as text, for the tests that
/// write a variant of it elsewhere: its relative nav_file made absolute (the example's
/// brdc0010.22n), so that the variant still finds it.

#include <regex>
#include <string>

#include "common/test_data.hpp"
#include "common/text_file.hpp"

namespace plnav::test {

inline std::string parking_lot_scenario_text() {
  const std::string s = read_file(source_path("examples/parking_lot/scenario.yaml"));
  return std::regex_replace(s, std::regex("nav_file: brdc0010.22n"),
                            "nav_file: " + source_path("examples/parking_lot/brdc0010.22n"));
}

}  // namespace plnav::test
