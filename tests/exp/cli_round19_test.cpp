// Issue 19 items 10, 11, 12, 14, 15, 16 through the plnav binary: withheld windows counted from
// the file's first epoch with 2D and per-window scores; solver.mode [batch, fixed-lag]; the TC
// summary's epoch count; one elevation-mask default; the unknown-command message and the
// capitalised --help; the TC clock columns of the trajectory CSV; `plnav run SCENARIO.yaml`.
#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_runs.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/text.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/selection.hpp"
#include "tc_run_file.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// A CSV file as rows of fields, the header's names mapped to column indices.
struct Csv {
  std::map<std::string, size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(size_t r, const std::string& name) const {
    return rows[r].at(col.at(name));
  }
};

Csv read_csv(const fs::path& p) {
  std::istringstream is(test::read_file(p));
  Csv c;
  std::string line;
  bool header = true;
  while (std::getline(is, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ','))
      f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (header) {
      for (size_t i = 0; i < f.size(); ++i)
        c.col[f[i]] = i;
      header = false;
    } else {
      c.rows.push_back(f);
    }
  }
  return c;
}

/// The simulated default as a TC run file (GPS+2PL, as tests/exp/tc_fuse_cli_test.cpp).
std::string tc_run_file(const std::string& extra) {
  return test::tc_default_run_file(test::simulated_default(), "", extra);
}

long count_of(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern))) return -1;
  return std::stol(m[1]);
}

// Item 14: the unknown command is named and the commands listed; every description in
// `plnav --help` starts with a capital letter.
TEST(Round19Cli, UnknownCommandIsNamedAndHelpIsCapitalised) {
  const fs::path dir = test::temp_dir("r19_cli_help");
  EXPECT_NE(test::plnav_in(dir, "foo"), 0);
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("unknown command 'foo'"), std::string::npos) << err;
  for (const char* c : {"evaluate", "fuse", "ls", "merge", "plan", "rtk", "run", "simulate"})
    EXPECT_NE(err.find(std::string("  ") + c + " "), std::string::npos) << c << "\n" << err;
  ASSERT_EQ(test::plnav_in(dir, "--help"), 0);
  const std::string help = test::read_file(dir / "stdout.txt");
  const std::regex line(R"(\n  ([a-z]+) +(\S))");
  int n = 0;
  for (auto it = std::sregex_iterator(help.begin(), help.end(), line); it != std::sregex_iterator();
       ++it, ++n)
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>((*it)[2].str()[0])))
        << (*it)[1] << ": " << (*it)[0];
  EXPECT_EQ(n, 8) << help;
}

// Item 12: one elevation-mask default for plnav ls, the TC run file and experiments.
TEST(Round19Cli, OneElevationMaskDefault) {
  const double fuse_deg = fgo::documented_fuse_defaults().gnss.ls.elevation_mask_deg;
  EXPECT_EQ(fuse_deg, kDefaultElevationMaskDeg);
  EXPECT_NEAR(SelectionOptions{}.elev_mask_rad, fuse_deg * kDegToRad, 1e-15);  // plnav ls
  // An experiment without ls.elevation_mask_deg (the emitted one minus that line), next to it
  // so that its relative file names resolve.
  const fs::path dir = test::simulated_default();
  std::string e = test::emitted();
  const std::regex mask_line(R"(\n *elevation_mask_deg: [0-9.]+)");
  ASSERT_TRUE(std::regex_search(e, mask_line));
  e = std::regex_replace(e, mask_line, "");
  test::write_file(dir / "experiment_no_mask.yaml", e);
  const exp::Experiment x = exp::load_experiment((dir / "experiment_no_mask.yaml").string());
  EXPECT_NEAR(x.ls.selection.elev_mask_rad, fuse_deg * kDegToRad, 1e-15);
}

// Items 11 and 15 (TC): the summary counts each epoch once, solver.mode [batch, fixed-lag]
// writes both outputs (the same bytes as two single runs), and the trajectory CSV holds the
// clock states and signal counts, checked against plnav ls on the same files.
TEST(Round19Cli, TightBothSolversClockColumnsAndEpochCount) {
  const fs::path dir = test::temp_dir("r19_tc_both");
  ASSERT_EQ(test::fuse_in(dir, tc_run_file("solver: {mode: [batch, fixed-lag]}\n")), 0)
      << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  EXPECT_NE(log.find("mode: [batch, fixed-lag]"), std::string::npos) << log;
  const long epochs = count_of(log, R"(plnav fuse: (\d+) GNSS epochs)");
  std::smatch m;
  std::vector<long> used;
  const std::regex re(R"((\d+) epochs with signals used)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it)
    used.push_back(std::stol((*it)[1]));
  ASSERT_EQ(used.size(), 2u) << log;
  std::printf("TC GNSS epochs %ld, epochs with signals used: batch %ld, fixed lag %ld\n", epochs,
              used[0], used[1]);
  // Every epoch of the default has signals inside the IMU span: once each, not twice (the
  // fixed lag printed 2 x the epochs before).
  EXPECT_EQ(used[0], used[1]);
  EXPECT_LE(used[1], epochs);
  EXPECT_GE(used[1], epochs - 2);
  EXPECT_EQ(log.find("without solve"), std::string::npos) << log;  // item 12

  const Csv batch = read_csv(dir / "out.csv"), lag = read_csv(dir / "out_fixed_lag.csv");
  ASSERT_EQ(batch.rows.size(), lag.rows.size());
  long with_signals = 0;
  for (size_t r = 0; r < batch.rows.size(); ++r)
    with_signals += std::stol(batch.at(r, "signals_used")) > 0;
  EXPECT_EQ(with_signals, used[0]);
  // The same bytes as the single runs.
  const std::string both_batch = test::read_file(dir / "out.csv");
  const std::string both_lag = test::read_file(dir / "out_fixed_lag.csv");
  ASSERT_EQ(test::fuse_in(dir, tc_run_file(""), "--mode batch"), 0);
  EXPECT_EQ(test::read_file(dir / "out.csv"), both_batch);
  ASSERT_EQ(test::fuse_in(dir, tc_run_file(""), "--mode fixed-lag"), 0);
  EXPECT_EQ(test::read_file(dir / "out.csv"), both_lag);

  // plnav ls with the same selection: the same signal count per epoch and nearly the same
  // relative clock c*dt_rb (LS solves it per epoch, the TC smooths it with the clock model).
  const fs::path d = test::simulated_default();
  ASSERT_EQ(test::plnav_in(dir, fmt::format("ls --rover {0}/rover.obs --base {0}/base.obs --nav "
                                            "{0}/brdc0010.22n --pl-config {0}/pl.yaml --max-gps 4 "
                                            "--elev-mask 10 --pls PL01,PL02 --out {1}",
                                            d.string(), (dir / "ls.csv").string())),
            0)
      << test::read_file(dir / "stderr.txt");
  const Csv ls = read_csv(dir / "ls.csv");
  std::map<std::string, size_t> ls_row;
  for (size_t r = 0; r < ls.rows.size(); ++r)
    if (ls.at(r, "status") == "ok") ls_row[ls.at(r, "gps_tow_s")] = r;
  std::vector<double> diff_m;
  long same_count = 0, compared = 0;
  double ls_min = 1e300, ls_max = -1e300;
  for (const Csv* c : {&batch, &lag})
    for (size_t r = 0; r < c->rows.size(); ++r) {
      const auto it = ls_row.find(fmt::format("{:.3f}", std::stod(c->at(r, "gps_tow_s"))));
      if (it == ls_row.end()) continue;
      const double lc = std::stod(ls.at(it->second, "clock_m"));
      ls_min = std::min(ls_min, lc), ls_max = std::max(ls_max, lc);
      diff_m.push_back(std::abs(std::stod(c->at(r, "clock_m")) - lc));
      same_count += std::stol(c->at(r, "signals_used")) ==
                    std::stol(ls.at(it->second, "n_sat")) + std::stol(ls.at(it->second, "n_pl"));
      ++compared;
    }
  ASSERT_GT(compared, 100);  // 2 x 86 epochs with an "ok" LS row (of 111) on seed 1
  std::sort(diff_m.begin(), diff_m.end());
  const double median = diff_m[diff_m.size() / 2];
  std::printf(
      "TC clock - LS clock: median |d| %.3f m over %ld epochs (LS clock spans %.1f m); "
      "signal count equal to LS's in %ld\n",
      median, compared, ls_max - ls_min, same_count);
  // The LS clock's error is of the order of its vertical error (LS 3D mean 6.7 m on this data,
  // docs/run.md); measured median 1.9 m (batch and fixed lag pooled). Bound 4 m: twice that,
  // and far below a wrong sign, unit or offset of the column (the clock spans ~6900 m).
  EXPECT_LT(median, 4.0);
  EXPECT_EQ(same_count, compared);  // the TC uses the LS rows' signals (tc_epochs)
  // The drift column is the clock's rate: the batch's finite difference agrees.
  double worst = 0.0;
  for (size_t r = 0; r + 1 < batch.rows.size(); ++r) {
    const double dt = std::stod(batch.at(r + 1, "gps_tow_s")) - std::stod(batch.at(r, "gps_tow_s"));
    const double rate =
        (std::stod(batch.at(r + 1, "clock_m")) - std::stod(batch.at(r, "clock_m"))) / dt;
    worst = std::max(worst, std::abs(rate - 0.5 * (std::stod(batch.at(r, "clock_drift_m_s")) +
                                                   std::stod(batch.at(r + 1, "clock_drift_m_s")))));
  }
  // Measured 0.09 m/s (the clock model's white frequency noise between nodes); 0.5 m/s is
  // far below any sign or unit error of the drift (~63 m/s here).
  EXPECT_LT(worst, 0.5);
}

TEST(Round19Cli, ModeListRefusesTwiceTheSameSolver) {
  const fs::path dir = test::temp_dir("r19_tc_mode_bad");
  EXPECT_NE(test::fuse_in(dir, tc_run_file("solver: {mode: [batch, batch]}\n")), 0);
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("run.yaml:12"), std::string::npos) << err;
  EXPECT_NE(err.find("[batch, fixed-lag]"), std::string::npos) << err;
}

// Item 16: a scenario file given to plnav run is simulated and run; a file that is neither
// an experiment nor a scenario is refused by name.
TEST(Round19Cli, RunSimulatesAScenarioFile) {
  const fs::path dir = test::temp_dir("r19_run_scenario");
  const fs::path garage =
      fs::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml";
  ASSERT_EQ(test::plnav_in(dir, fmt::format("run {} --out {} --quiet", garage.string(),
                                            (dir / "out").string())),
            0)
      << test::read_file(dir / "stderr.txt");
  EXPECT_TRUE(fs::exists(dir / "out" / "data" / "experiment.yaml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "results.json"));
  EXPECT_NE(test::read_file(dir / "stdout.txt").find("GPS+2PL"), std::string::npos);
  test::write_file(dir / "neither.yaml", "name: x\nfoo: 1\n");
  EXPECT_NE(test::plnav_in(dir, "run " + (dir / "neither.yaml").string()), 0);
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("neither.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("is neither an experiment"), std::string::npos) << err;
}

}  // namespace
}  // namespace plnav
