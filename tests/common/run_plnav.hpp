#pragma once
/// @file run_plnav.hpp
/// Runs the built `plnav` binary (or any shell command) with stdout and stderr into one log file,
/// for the CLI tests; one copy, so that a unity build of tests/ sees one definition.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"

namespace plnav::test {

/// The plnav binary under test: the environment variable PLNAV_CLI when set, else the build's.
inline std::string plnav_cli_path() {
  if (const char* env = std::getenv("PLNAV_CLI")) return env;
  return (std::filesystem::path(PLNAV_BINARY_DIR) / "plnav").string();
}

/// `CMD > LOG 2>&1` through the shell; returns std::system's status (0 = exit 0).
inline int system_logged(const std::string& cmd, const std::filesystem::path& log) {
  return std::system(fmt::format("{} > {} 2>&1", cmd, log.string()).c_str());
}

/// `plnav ARGS > LOG 2>&1`; returns std::system's status (0 = exit 0).
inline int run_plnav_logged(const std::string& args, const std::filesystem::path& log) {
  return system_logged(fmt::format("{} {}", plnav_cli_path(), args), log);
}

}  // namespace plnav::test

/// Skips the test when the plnav binary (plnav_cli_path) is absent, except under CI=true
/// (test_data.hpp's in_ci), where that is a failure: in CI a skip would hide a test that never
/// ran. FAIL() and GTEST_SKIP() return from the test body.
#define PLNAV_CLI_OR_SKIP()                                                 \
  if (!std::filesystem::exists(::plnav::test::plnav_cli_path())) {          \
    if (::plnav::test::in_ci())                                             \
      FAIL() << "CLI not built in CI: " << ::plnav::test::plnav_cli_path(); \
    GTEST_SKIP() << "CLI not built: " << ::plnav::test::plnav_cli_path();   \
  }                                                                         \
  static_assert(true, "")
