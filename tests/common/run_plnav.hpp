#pragma once
/// @file run_plnav.hpp
/// Runs the built `plnav` binary with arguments, stdout and stderr into one log file (for CLI
/// tests; one copy, so that a unity build of tests/ sees one definition).

#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>

namespace plnav::test {

/// `plnav ARGS > LOG 2>&1`; returns std::system's status (0 = exit 0).
inline int run_plnav_logged(const std::string& args, const std::filesystem::path& log) {
  const std::filesystem::path exe = std::filesystem::path(PLNAV_BINARY_DIR) / "plnav";
  return std::system(fmt::format("{} {} > {} 2>&1", exe.string(), args, log.string()).c_str());
}

}  // namespace plnav::test
