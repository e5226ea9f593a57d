// `plnav plan` end to end through the built CLI (skips when it is not built; the environment
// variable PLNAV_CLI may point at another binary): one rule for the thread count on the
// command line and in the file, each statistic once on stdout, an unsolvable area exits 1.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "common/run_plnav.hpp"
#include "common/text_file.hpp"
#include "plan_test_util.hpp"

namespace plnav::plan {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int rc = 0;
  std::string log;  ///< stdout and stderr
};

/// Writes PLAN.yaml (a 3 x 3 grid, 4 epochs, 2 candidates, k = 1) plus `extra` and runs
/// `plnav plan` on it with `args`.
CliRun run_plan_cli(const std::string& name, const std::string& extra, const std::string& args) {
  const fs::path dir =
      fs::temp_directory_path() / ("plnav_plan_cli_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "PLAN.yaml")
      << "site: {origin_llh_deg_m: [48.08, 11.638, 603.0], nav_file: " << plan_test::nav_path()
      << "}\n"
      << "area: {grid: {east_m: [-20, 20], north_m: [-20, 20], spacing_m: 20}}\n"
      << "time: {start: \"2022-01-01 18:00:00\", duration_s: 1800, step_s: 600}\n"
      << "candidates:\n  k: 1\n"
      << "  sites: [{id: A, position_enu_m: [60, 60, 10]}, {id: B, position_enu_m: [15, -42, "
         "30]}]\n"
      << extra;
  const fs::path log = dir / "log.txt";
  CliRun r;
  r.rc = test::run_plnav_logged(
      "plan " + (dir / "PLAN.yaml").string() + " --out " + (dir / "out").string() + " " + args,
      log);
  r.log = test::read_file(log);
  fs::remove_all(dir);
  return r;
}

TEST(PlanCli, ThreadsSameRuleAndMessageAsTheFile) {
  PLNAV_CLI_OR_SKIP();
  const std::string rule = "must be an integer in [0, 256] (0 = all cores), got ";
  const CliRun cli = run_plan_cli("threads_cli", "", "--threads -2");
  EXPECT_NE(cli.rc, 0) << cli.log;  // was accepted
  EXPECT_NE(cli.log.find("--threads: " + rule + "-2"), std::string::npos) << cli.log;
  const CliRun file = run_plan_cli("threads_file", "optimiser: {threads: -1}\n", "");
  EXPECT_NE(file.rc, 0) << file.log;
  EXPECT_NE(file.log.find("optimiser.threads: " + rule + "-1"), std::string::npos) << file.log;
  EXPECT_EQ(run_plan_cli("threads_ok", "optimiser: {threads: 1}\n", "--threads 2").rc, 0);
}

TEST(PlanCli, StdoutEachStatisticOnce) {
  PLNAV_CLI_OR_SKIP();
  const CliRun r = run_plan_cli("stdout", "objective: {metric: vdop, statistic: mean}\n", "");
  ASSERT_EQ(r.rc, 0) << r.log;
  std::istringstream in(r.log);
  int set_lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<4 signals") == std::string::npos) continue;
    ++set_lines;
    const size_t first = line.find("mean");
    ASSERT_NE(first, std::string::npos) << line;
    EXPECT_EQ(line.find("mean", first + 1), std::string::npos) << "twice: " << line;
  }
  EXPECT_EQ(set_lines, 3) << r.log;
}

TEST(PlanCli, UnsolvableAreaExitsWithTheCause) {
  PLNAV_CLI_OR_SKIP();
  const CliRun r = run_plan_cli("unsolvable", "signals: {elevation_mask_deg: 89}\n", "");
  EXPECT_NE(r.rc, 0) << r.log;  // was rc 0 with a "best single"
  EXPECT_NE(r.log.find("nothing in the area is solvable"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("best single"), std::string::npos) << r.log;
}

}  // namespace
}  // namespace plnav::plan
