// Failed runs leave earlier outputs untouched (issue 9 item 2), one test per CLI command that
// writes files: ls, fuse, evaluate, run, simulate, plan, merge. Each test writes a "previous
// output" into every file the command would write, runs the command on bad input so that it
// fails, and asserts a non-zero exit, an error naming the bad input, and every previous output
// byte-identical. Where the command reads several inputs, the bad one is read last (or the error
// is found after the expensive stage), so the failure comes as late as bad input can make it.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/run_plnav.hpp"
#include "exp_fixture.hpp"
#include "plnav/eval/results.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(PLNAV_SOURCE_DIR) / "fuzz" / "corpus" / "parking_lot";
const fs::path kNav = fs::path(PLNAV_SOURCE_DIR) / "examples" / "parking_lot" / "brdc0010.22n";

/// Runs `plnav <args>` with stdout and stderr into dir/log.txt; returns the exit status.
int plnav_logged_in(const std::string& args, const fs::path& dir) {
  return test::run_plnav_logged(args, dir / "log.txt");
}

/// Writes a distinct "previous output" into each of files (creating their folders) and returns
/// the texts, to compare after the failed run.
std::vector<std::string> write_previous(const std::vector<fs::path>& files) {
  std::vector<std::string> texts;
  for (const fs::path& f : files) {
    fs::create_directories(f.parent_path());
    texts.push_back(
        fmt::format("previous output of an earlier run: {}\nsecond line\n", f.string()));
    test::write_file(f, texts.back());
  }
  return texts;
}

/// Non-zero exit, the error names `input` (its file name), every previous file unchanged and no
/// other file added to the output folders.
void expect_failed_untouched(int status, const fs::path& dir, const std::string& input,
                             const std::vector<fs::path>& files,
                             const std::vector<std::string>& previous) {
  const std::string log = test::read_file(dir / "log.txt");
  EXPECT_NE(status, 0) << log;
  EXPECT_NE(log.find("error"), std::string::npos) << log;
  EXPECT_NE(log.find(input), std::string::npos) << "the error does not name " << input << ":\n"
                                                << log;
  for (size_t i = 0; i < files.size(); ++i) {
    ASSERT_TRUE(fs::exists(files[i])) << files[i] << " was removed";
    EXPECT_EQ(test::read_file(files[i]), previous[i]) << files[i] << " was changed";
  }
}

/// The number of entries in a folder (a failed run must not leave half-written files there).
size_t entries(const fs::path& d) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d))
    ++n;
  return n;
}

TEST(FailedRunOutputs, LsBadNavFileKeepsTheOutput) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_ls");
  // The nav file with a letter in a number field of its last record (read after the rover and
  // the base observations).
  std::string nav = test::read_file(kNav);
  const size_t last = nav.rfind("D-");
  ASSERT_NE(last, std::string::npos);
  nav[last - 1] = 'X';
  test::write_file(dir / "bad_nav.22n", nav);
  const std::vector<fs::path> out = {dir / "out" / "ls.csv"};
  const auto prev = write_previous(out);
  const int st = plnav_logged_in(
      fmt::format("ls --rover {0}/rover.obs --base {0}/base.obs --nav {1} "
                  "--pl-config {0}/pl.yaml --pls all --out {2}",
                  kCorpus.string(), (dir / "bad_nav.22n").string(), out[0].string()),
      dir);
  expect_failed_untouched(st, dir, "bad_nav.22n", out, prev);
  EXPECT_EQ(entries(dir / "out"), 1u);
}

/// A standstill of 10 s in continuous GPS seconds: a level FRD IMU at 100 Hz measuring only
/// gravity, and 1 Hz ECEF fixes of one point at 48.08 N 11.638 E with a 1.5 m sigma.
void write_standstill(const fs::path& dir) {
  std::string imu =
      "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,"
      "accel_z_m_s2\n";
  for (int k = 0; k <= 1000; ++k)
    imu += fmt::format("{:.3f},0,0,0,0,0,-9.807\n", 1324513000.0 + 0.01 * k);
  test::write_file(dir / "imu.csv", imu);
  std::string pos = "gps_s,x_m,y_m,z_m,sigma_m,quality\n";
  for (int k = 0; k <= 10; ++k)
    pos += fmt::format("{:.3f},4181690.9682,861268.5372,4723225.6994,1.5,5\n", 1324513000.0 + k);
  test::write_file(dir / "positions.csv", pos);
}

TEST(FailedRunOutputs, FuseBadTimesFileAfterTheSolveKeepsBothOutputs) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_fuse");
  write_standstill(dir);
  // output.at names a times file that is read only after the smoother has run; its second time
  // is a word. Fixed lag with output both: the lagged file and --out would be written.
  test::write_file(dir / "times.txt", "1324513001.0\nnoon\n");
  test::write_file(dir / "run.yaml", fmt::format("imu: {{file: {0}/imu.csv}}\n"
                                                 "positions: {{file: {0}/positions.csv}}\n"
                                                 "init: {{mode: config, llh_deg_m: [48.08, "
                                                 "11.638, 540], rpy_deg: [0, 0, 0]}}\n"
                                                 "solver: {{mode: fixed-lag, window_nodes: 4}}\n"
                                                 "output: {{at: {0}/times.txt, fixed_lag: both}}\n",
                                                 dir.string()));
  const fs::path out = dir / "out" / "fused.csv";
  // The lagged output's name: docs/fgo.md "output.fixed_lag" (stem + _lagged).
  const std::vector<fs::path> files = {out, dir / "out" / "fused_lagged.csv"};
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(
      fmt::format("fuse --config {} --out {}", (dir / "run.yaml").string(), out.string()), dir);
  expect_failed_untouched(st, dir, "times.txt:2", files, prev);
  // The smoother did run: the failure is the late one, not a config error.
  EXPECT_NE(test::read_file(dir / "log.txt").find("iterations"), std::string::npos)
      << test::read_file(dir / "log.txt");
  EXPECT_EQ(entries(dir / "out"), 2u);
}

TEST(FailedRunOutputs, EvaluateBadEstimateKeepsEveryOutput) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_evaluate");
  // Two estimates; the second (read last) has a letter in its x_m field on line 3.
  std::string ls = test::read_file(kCorpus / "ls.csv");
  const size_t line3 = ls.find('\n', ls.find('\n') + 1) + 1;
  const size_t x = ls.find(',', ls.find(',', line3) + 1) + 1;  // third field of line 3
  ls[x] = 'x';
  test::write_file(dir / "bad_est.csv", ls);
  const fs::path o = dir / "out";
  const std::vector<fs::path> files = {o / "r.json", o / "r.md", o / "r.csv", o / "r.kml",
                                       o / "svg" / "error_3d.svg"};
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(
      fmt::format("evaluate --truth {0}/truth.csv --est {0}/ls.csv --est {1} --json {2} --md {3} "
                  "--csv {4} --kml {5} --svg-dir {6}",
                  kCorpus.string(), (dir / "bad_est.csv").string(), files[0].string(),
                  files[1].string(), files[2].string(), files[3].string(), (o / "svg").string()),
      dir);
  expect_failed_untouched(st, dir, "bad_est.csv:3", files, prev);
  EXPECT_EQ(entries(o), 5u);
  EXPECT_EQ(entries(o / "svg"), 1u);
}

TEST(FailedRunOutputs, RunDataOutsideTheWindowKeepsTheResults) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_run");
  const fs::path o = dir / "out";
  // The corpus recording is cut to 28 s; its experiment evaluates 30-110 s: found only after
  // every input file has been read (check_experiment_data).
  std::string e = test::read_file(kCorpus / "experiment.yaml");
  for (const char* f : {"rover.obs", "base.obs", "pl.yaml", "imu.csv", "truth.csv"})
    e = test::replace_once(e, std::string(": ") + f, ": " + (kCorpus / f).string());
  e = test::replace_once(e, ": brdc0010.22n", ": " + kNav.string());
  e += fmt::format("outputs: {{dir: {}}}\n", o.string());
  test::write_file(dir / "late.yaml", e);
  const std::vector<fs::path> files = {o / "results.json", o / "results.md", o / "results.csv",
                                       o / "trajectories.kml", o / "GPS_ls.csv"};
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(fmt::format("run {} --quiet", (dir / "late.yaml").string()), dir);
  expect_failed_untouched(st, dir, "late.yaml", files, prev);
  EXPECT_EQ(entries(o), files.size());
}

TEST(FailedRunOutputs, SimulateBadScenarioKeepsTheRecording) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_simulate");
  std::string sc = test::read_file(test::default_scenario());
  sc = test::replace_once(sc, "nav_file: brdc0010.22n", "nav_file: " + kNav.string());
  // The last key of the file out of range (imu.bias_instability_tau_s must be positive).
  sc = test::replace_once(sc, "bias_instability_tau_s: 100", "bias_instability_tau_s: -100");
  test::write_file(dir / "bad_scenario.yaml", sc);
  const fs::path o = dir / "rec";
  std::vector<fs::path> files;
  for (const char* f : {"rover.obs", "base.obs", "brdc0010.22n", "imu.csv", "truth.csv", "pl.yaml",
                        "experiment.yaml"})
    files.push_back(o / f);
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(
      fmt::format("simulate {} --out {}", (dir / "bad_scenario.yaml").string(), o.string()), dir);
  expect_failed_untouched(st, dir, "bad_scenario.yaml", files, prev);
  EXPECT_EQ(entries(o), files.size());
}

TEST(FailedRunOutputs, PlanBadConfigKeepsThePlan) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_plan");
  std::string p =
      test::read_file(fs::path(PLNAV_SOURCE_DIR) / "examples" / "parking_lot_plan" / "plan.yaml");
  p = test::replace_once(p, "nav_file: ../parking_lot/brdc0010.22n", "nav_file: " + kNav.string());
  // The last section: an unknown optimiser method.
  p = test::replace_once(p, "method: auto", "method: guess");
  test::write_file(dir / "bad_plan.yaml", p);
  const fs::path o = dir / "plan";
  const std::vector<fs::path> files = {o / "plan.json", o / "pl.yaml", o / "grid.csv",
                                       o / "map_pdop_before.svg", o / "map_pdop_after.svg"};
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(
      fmt::format("plan {} --out {}", (dir / "bad_plan.yaml").string(), o.string()), dir);
  expect_failed_untouched(st, dir, "bad_plan.yaml", files, prev);
  EXPECT_EQ(entries(o), files.size());
}

TEST(FailedRunOutputs, MergeBadSecondResultsKeepsTheMerged) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("failed_merge");
  ExperimentResults r{"parking_lot", {}};
  Metrics m;
  m.epochs = 10;
  m.mae_3d_m = 1.0;
  r.configuration("GPS", {"GPS"}).alg("ls").per_seed.push_back(m);
  test::write_file(dir / "a.json", results_json(r).dump(2));
  // The second job's file is cut in the middle (a job killed while writing).
  const std::string b = results_json(r).dump(2);
  test::write_file(dir / "cut.json", b.substr(0, b.size() / 2));
  const fs::path o = dir / "merged";
  const std::vector<fs::path> files = {o / "results.json", o / "results.md", o / "results.csv"};
  const auto prev = write_previous(files);
  const int st = plnav_logged_in(fmt::format("merge {} {} --out {}", (dir / "a.json").string(),
                                             (dir / "cut.json").string(), o.string()),
                                 dir);
  expect_failed_untouched(st, dir, "cut.json", files, prev);
  EXPECT_EQ(entries(o), files.size());
}

}  // namespace
}  // namespace plnav
