// `plnav fuse` (coupling: tight) on the shipped default's simulated files with a 1 ms rover
// clock jump written into the rover RINEX: repaired and counted by default; with
// tight.clock_jumps off a trust warning, and --strict exits non-zero (batch and fixed lag: the
// fixed lag's own window check fires too).
#include <cstdlib>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_runs.hpp"
#include "common/clock_jump_inject.hpp"
#include "exp_fixture.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "tc_run_file.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

std::string jump_run_file(const fs::path& data, const fs::path& rover, const std::string& extra) {
  return test::tc_default_run_file(data, rover, "  pl_sigma_m: 1.8\n" + extra);
}

TEST(FuseClockJumps, RepairedByDefaultStrictFailsWhenOff) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_fuse_clock_jump");
  RinexObs rover = read_rinex_obs((data / "rover.obs").string());
  const GpsTime at = rover.epochs.front().time + 60.0;
  ASSERT_GT(test::inject_clock_jump(rover, at, 1), 0);
  write_rinex_obs((dir / "rover_jump.obs").string(), rover);
  const std::string clean = jump_run_file(data, data / "rover.obs", "");
  const std::string jump = jump_run_file(data, dir / "rover_jump.obs", "");
  const std::string off =
      jump_run_file(data, dir / "rover_jump.obs", "tight: {clock_jumps: off}\n");
  for (const std::string mode : {"batch", "fixed-lag"}) {
    // Clean: no jump, and under --strict no false alarm of the fixed-lag check.
    ASSERT_EQ(test::fuse_in(dir, clean, "--strict --mode " + mode), 0)
        << test::read_file(dir / "stderr.txt");
    EXPECT_NE(test::read_file(dir / "stderr.txt").find("clock jumps: none"), std::string::npos);
    // Repaired: counted, no trust warning, --strict passes.
    ASSERT_EQ(test::fuse_in(dir, jump, "--strict --mode " + mode), 0)
        << test::read_file(dir / "stderr.txt");
    std::string log = test::read_file(dir / "stderr.txt");
    EXPECT_NE(log.find("clock jumps: 1 repaired (t = " + at.to_string(1) + " +1 ms)"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("clock_jumps: repair"), std::string::npos) << log;  // resolved config
    // Off: still detected, a trust warning, --strict exits non-zero and writes nothing.
    fs::remove(dir / "out.csv");
    EXPECT_NE(test::fuse_in(dir, off, "--strict --mode " + mode), 0) << mode;
    log = test::read_file(dir / "stderr.txt");
    EXPECT_NE(log.find("clock jumps: 1 NOT repaired"), std::string::npos) << log;
    EXPECT_NE(log.find("--strict"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir / "out.csv"));
    if (std::string(mode) == "fixed-lag") {
      // The window check names the first bad update: the epoch of the jump.
      EXPECT_NE(log.find("fixed lag: at " + at.to_string(1)), std::string::npos) << log;
      EXPECT_EQ(log.find(" 0 inconsistency warnings"), std::string::npos) << log;  // counted
    }
  }
  // A bad value names the key.
  EXPECT_NE(test::fuse_in(
                dir, jump_run_file(data, data / "rover.obs", "tight: {clock_jumps: fix}\n"), ""),
            0);
  EXPECT_NE(test::read_file(dir / "stderr.txt").find("clock_jumps"), std::string::npos);
}

}  // namespace
}  // namespace plnav
