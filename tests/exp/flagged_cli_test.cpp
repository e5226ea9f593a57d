// One meaning of a χ²-flagged LS epoch, end to end through the three commands on one simulated
// recording (the default scenario, seed 1, configuration GPS+PL01): `plnav ls` writes the LS CSV
// with the experiment's LS settings; `plnav fuse` reads it (positions.chi2_flagged), `plnav
// evaluate` evaluates it (--chi2-flagged) and `plnav run` computes the same LS in memory
// (ls.chi2_flagged). For each of use, skip and downweight, the three print the same counts, and
// those counts are the file's own: its chi2_flagged rows (counted here from the text).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runs.hpp"
#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "exp_fixture.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

struct Counts {
  long flagged = -1, used = -1, skipped = -1, down = -1;
  bool operator==(const Counts&) const = default;
};

/// Every "chi2_flagged epochs: N (chi2_flagged MODE: U used, S skipped, D down-weighted" of a log.
std::vector<Counts> counts_in(const std::string& log, const std::string& mode) {
  std::vector<Counts> out;
  const std::regex re("chi2_flagged epochs: (\\d+) \\(chi2_flagged " + mode +
                      ": (\\d+) used, (\\d+) skipped, (\\d+) down-weighted");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back(
        {std::stol((*it)[1]), std::stol((*it)[2]), std::stol((*it)[3]), std::stol((*it)[4])});
  return out;
}

long count_of(const std::string& text, const std::string& needle) {
  long n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1))
    ++n;
  return n;
}

TEST(FlaggedCli, FuseRunAndEvaluateCountTheSameFlaggedEpochs) {
  if (!fs::exists(fs::path(PLNAV_BINARY_DIR) / "plnav")) GTEST_SKIP() << "CLI not built";
  const fs::path dir = test::temp_dir("flagged_cli");
  const fs::path sim = dir / "sim";
  ASSERT_EQ(test::run_plnav_logged(fmt::format("simulate {} --out {}",
                                               test::default_scenario().string(), sim.string()),
                                   dir / "sim.log"),
            0)
      << test::read_file(dir / "sim.log");
  // The experiment's LS settings (docs/run.md): base position, 4 highest GPS, 10 deg mask.
  const std::string exp_text = test::read_file(sim / "experiment.yaml");
  const std::string base = test::experiment_base_xyz(exp_text);
  ASSERT_FALSE(base.empty());
  const fs::path ls = dir / "ls.csv";
  ASSERT_EQ(test::experiment_ls(sim, base, "PL01", ls, dir / "ls.log"), 0)
      << test::read_file(dir / "ls.log");
  const std::string csv = test::read_file(ls);
  const long flagged = count_of(csv, ",chi2_flagged,"), ok = count_of(csv, ",ok,");
  // The scenario's multipath fails the 1e-3 test at about one epoch in ten (14 of 111 measured):
  // a file without flagged rows could not tell the modes apart.
  ASSERT_GE(flagged, 5);

  for (const std::string mode : {"use", "skip", "downweight"}) {
    SCOPED_TRACE(mode);
    const Counts want{flagged, mode == "use" ? flagged : 0, mode == "skip" ? flagged : 0,
                      mode == "downweight" ? flagged : 0};
    // plnav fuse on the LS CSV.
    test::write_file(dir / "fuse.yaml",
                     fmt::format("imu: {{file: {}}}\npositions: {{file: {}, chi2_flagged: {}}}\n"
                                 "lever_arm_frd_m: [0, 0, -0.1249]\n",
                                 (sim / "imu.csv").string(), ls.string(), mode));
    ASSERT_EQ(test::run_plnav_logged(
                  fmt::format("fuse --config {} --out {}", (dir / "fuse.yaml").string(),
                              (dir / "fused.csv").string()),
                  dir / "fuse.log"),
              0)
        << test::read_file(dir / "fuse.log");
    const auto fuse = counts_in(test::read_file(dir / "fuse.log"), mode);
    ASSERT_EQ(fuse.size(), 1u) << test::read_file(dir / "fuse.log");
    EXPECT_EQ(fuse[0], want);
    const std::string fuse_log = test::read_file(dir / "fuse.log");
    EXPECT_NE(
        fuse_log.find(fmt::format("{} position epochs used", mode == "skip" ? ok : ok + flagged)),
        std::string::npos)
        << fuse_log;

    // plnav evaluate on the same file: the evaluated epochs are the kept ones.
    const fs::path json = dir / "r.json";
    ASSERT_EQ(test::run_plnav_logged(
                  fmt::format("evaluate --truth {} --est {} --chi2-flagged {} --json {}",
                              (sim / "truth.csv").string(), ls.string(), mode, json.string()),
                  dir / "eval.log"),
              0)
        << test::read_file(dir / "eval.log");
    const auto eval = counts_in(test::read_file(dir / "eval.log"), mode);
    ASSERT_EQ(eval.size(), 1u) << test::read_file(dir / "eval.log");
    EXPECT_EQ(eval[0], want);
    const auto j = nlohmann::json::parse(test::read_file(json));
    EXPECT_EQ(j["configurations"][0]["ls"]["epochs"].get<long>(),
              mode == "skip" ? ok : ok + flagged);

    // plnav run on the recording, GPS+PL01 only, no TC: the LS line and the FGO summary.
    std::string e = test::replace_once(exp_text, "ls:\n", "ls:\n  chi2_flagged: " + mode + "\n");
    e = e.substr(0, e.find("configurations:")) +
        "fgo: {tc: false}\nconfigurations:\n  - {name: GPS+PL01, pls: [PL01]}\n" +
        "outputs: {plots: false, kml: false, trajectories: false}\n";
    test::write_file(sim / "exp.yaml", e);
    ASSERT_EQ(test::run_plnav_logged(fmt::format("run {} --out {}", (sim / "exp.yaml").string(),
                                                 (dir / "run").string()),
                                     dir / "run.log"),
              0)
        << test::read_file(dir / "run.log");
    const auto run = counts_in(test::read_file(dir / "run.log"), mode);
    // LS, FGO and the lc_doppler ablation (fgo.ablations, on by default; it needs no TC).
    ASSERT_EQ(run.size(), 3u) << test::read_file(dir / "run.log");
    EXPECT_EQ(run[0], want);
    EXPECT_EQ(run[1], want);
    EXPECT_EQ(run[2], want);
  }

  // positions.max_pdop in plnav fuse: the rows whose pdop column is above the cap (counted here
  // from the text) are skipped and counted, the others used.
  const double cap = 3.5;
  long above = 0, below = 0;
  {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    const auto cols = [](const std::string& l) {
      std::vector<std::string> f;
      std::stringstream ss(l);
      for (std::string x; std::getline(ss, x, ',');)
        f.push_back(x);
      return f;
    };
    const std::vector<std::string> head = cols(line);
    const size_t ip = std::find(head.begin(), head.end(), "pdop") - head.begin();
    ASSERT_LT(ip, head.size());
    while (std::getline(in, line)) {
      if (line.find(",ok,") == std::string::npos &&
          line.find(",chi2_flagged,") == std::string::npos)
        continue;
      (std::stod(cols(line)[ip]) > cap ? above : below) += 1;
    }
  }
  ASSERT_GT(above, 0);  // GPS+PL01's PDOP is 3.5-4.5 (docs/run.md table): both sides occur
  ASSERT_GT(below, 0);
  test::write_file(dir / "fuse.yaml",
                   fmt::format("imu: {{file: {}}}\npositions: {{file: {}, chi2_flagged: use, "
                               "max_pdop: {}}}\nlever_arm_frd_m: [0, 0, -0.1249]\n",
                               (sim / "imu.csv").string(), ls.string(), cap));
  ASSERT_EQ(
      test::run_plnav_logged(fmt::format("fuse --config {} --out {}", (dir / "fuse.yaml").string(),
                                         (dir / "fused.csv").string()),
                             dir / "fuse.log"),
      0)
      << test::read_file(dir / "fuse.log");
  const std::string log = test::read_file(dir / "fuse.log");
  EXPECT_NE(log.find(fmt::format("{} above positions.max_pdop {}", above, cap)), std::string::npos)
      << log;
  EXPECT_NE(log.find(fmt::format("{} position epochs used", below)), std::string::npos) << log;
}

}  // namespace
}  // namespace plnav
