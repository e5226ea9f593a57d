// The acceptance tests on the shipped default (examples/parking_lot, seed 1): the
// relations of the paper's table, a 10 s total GNSS outage, and `plnav run` without argument.
// The numbers are compared with the simulated truth; the relations are the issue's.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "exp_fixture.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "relations.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

const exp::CampaignResult& default_run() {
  static const exp::CampaignResult c = [] {
    const exp::Experiment e =
        exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
    return exp::run_campaign(e, {});
  }();
  return c;
}

TEST(Acceptance, DefaultRunHasEveryConfigurationWithLsAndFgo) {
  const ExperimentResults& r = default_run().results;
  ASSERT_EQ(r.configurations.size(), 4u);
  for (const auto& c : r.configurations) {
    const AlgResult* ls = c.find_alg("ls");
    const AlgResult* fgo = c.find_alg("fgo");
    ASSERT_TRUE(ls && fgo) << c.name;
    // 80 s at 1 Hz evaluated: 81 epochs with both ends. LS solves nearly all of them (GPS+PL02
    // loses 9 to "not_converged" in the LS solver, a known LS issue): FGO is evaluated on
    // exactly the LS epochs.
    EXPECT_GE(ls->per_seed.at(0).epochs, 70) << c.name;
    EXPECT_LE(ls->per_seed.at(0).epochs, 81) << c.name;
    EXPECT_EQ(fgo->per_seed.at(0).epochs, ls->per_seed.at(0).epochs) << c.name;
  }
}

TEST(Acceptance, DefaultRunHoldsThePaperRelations) {
  const ExperimentResults& r = default_run().results;
  for (const std::string& f : test::failed_relations(r, 0))
    ADD_FAILURE() << f;
}

TEST(Acceptance, CampaignOutputsHaveTheSchema) {
  const fs::path dir = test::temp_dir("exp_outputs");
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  exp::write_campaign_outputs(e, default_run(), dir.string());
  const nlohmann::json j = nlohmann::json::parse(test::read_file(dir / "results.json"));
  EXPECT_EQ(j["experiment"], "parking_lot");
  EXPECT_EQ(j["seeds"], 1);
  ASSERT_EQ(j["configurations"].size(), 4u);
  for (const auto& c : j["configurations"]) {
    for (const char* k : {"name", "signals", "epochs", "mean_pdop", "mean_hdop", "mean_vdop"})
      EXPECT_TRUE(c.contains(k)) << k;
    for (const char* alg : {"ls", "fgo"})
      for (const char* k :
           {"mae_2d_m", "max_2d_m", "mae_3d_m", "max_3d_m", "rmse_3d_m", "p95_3d_m"})
        EXPECT_TRUE(c[alg][k].is_number()) << alg << " " << k;
  }
  for (const char* f :
       {"results.md", "results.csv", "trajectories.kml", "GPS_ls.csv", "GPS+2PL_fgo.csv",
        "GPS+PL01_enu.svg", "GPS+PL01_enu_last30s.svg", "GPS+PL02_error.svg", "GPS_dop.svg"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
}

// A 10 s total GNSS outage inside the evaluated drive: the rover receiver records nothing from
// 40 s to 50 s after the start of the evaluation window (what a receiver writes when every
// signal is blocked: no epochs). Made by cutting the simulated rover file, so the rest of the
// recording is bit-identical to the default.
TEST(Acceptance, TotalOutageIsBridgedByFgoOnly) {
  const fs::path dir = test::temp_dir("exp_outage");
  for (const auto& f : fs::directory_iterator(test::simulated_default()))
    fs::copy_file(f.path(), dir / f.path().filename());
  RinexObs rover = read_rinex_obs((dir / "rover.obs").string());
  const exp::Experiment e0 = exp::load_experiment((dir / "experiment.yaml").string());
  const GpsTime t0 = rover.epochs.front().time;
  const GpsTime gap_from = t0 + e0.evaluation.start_s + 40.0, gap_to = gap_from + 10.0;
  std::erase_if(rover.epochs, [&](const ObsEpoch& ep) {
    return ep.time >= gap_from - 1e-3 && ep.time < gap_to - 1e-3;
  });
  write_rinex_obs((dir / "rover.obs").string(), rover);
  const exp::Experiment e = exp::load_experiment((dir / "experiment.yaml").string());
  const exp::CampaignResult c = exp::run_campaign(e, {});
  for (const exp::ConfigurationRun& r : c.first.configurations) {
    SCOPED_TRACE(r.config.name);
    int ls_in_gap = 0, fgo_in_gap = 0;
    for (const TrajectoryPoint& p : r.ls_traj)
      ls_in_gap += p.time >= gap_from - 1e-3 && p.time < gap_to - 1e-3;
    for (const TrajectoryPoint& p : r.lc.traj)
      fgo_in_gap += p.time >= gap_from - 1e-3 && p.time < gap_to - 1e-3;
    EXPECT_EQ(ls_in_gap, 0);
    // 1 Hz epochs at gap_from, ..., gap_from + 9 s: FGO gives a state at each of them.
    EXPECT_EQ(fgo_in_gap, 10);
    // The gap report counts every evaluated FGO epoch without LS: the outage plus any epoch the
    // LS could not solve elsewhere.
    EXPECT_GE(r.lc.gap.epochs, 10);
    ASSERT_TRUE(std::isfinite(r.lc.gap.mae_3d_m));
    // A 10 s inertial bridge between smoothed ends: the error grows like 0.5 b t^2 with the
    // residual accel bias b (< 0.05 m/s^2 for the automotive IMU after estimation) over at
    // most 5 s from the nearer end (0.6 m), on top of the LS-level error at the ends (metres):
    // 15 m would mean the bridge failed, not a noisy end.
    EXPECT_LT(r.lc.gap.max_3d_m, 15.0);
    EXPECT_GT(r.lc.gap.max_3d_m, 0.0);
    std::cout << r.config.name << ": FGO in the gap: mean 3D " << r.lc.gap.mae_3d_m << " m, max 3D "
              << r.lc.gap.max_3d_m << " m\n";
  }
  const std::string json = exp::campaign_json(c);
  EXPECT_NE(json.find("fgo_gap"), std::string::npos);
}

TEST(Cli, RunWithoutArgumentWritesResults) {
  const fs::path dir = test::temp_dir("exp_cli");
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  if (!fs::is_regular_file(exe)) GTEST_SKIP() << "plnav binary not built: " << exe;
  // From a folder without examples/: the binary must find the shipped default by itself.
  const std::string cmd = "cd '" + dir.string() + "' && '" + exe.string() +
                          "' run --quiet --out '" + (dir / "out").string() + "' > stdout.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir / "stdout.txt");
  const nlohmann::json j = nlohmann::json::parse(test::read_file(dir / "out" / "results.json"));
  EXPECT_EQ(j["experiment"], "parking_lot");
  ASSERT_EQ(j["configurations"].size(), 4u);
  EXPECT_TRUE(j["configurations"][0]["ls"].contains("mae_3d_m"));
  EXPECT_TRUE(j["configurations"][0]["fgo"].contains("mae_3d_m"));
  // The table is printed.
  EXPECT_NE(test::read_file(dir / "stdout.txt").find("GPS+2PL"), std::string::npos);
}

TEST(Cli, RunWithABadExperimentFailsWithTheFileAndLine) {
  const fs::path dir = test::temp_dir("exp_cli_bad");
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  if (!fs::is_regular_file(exe)) GTEST_SKIP() << "plnav binary not built: " << exe;
  const fs::path bad = test::simulated_default() / "cli_bad.yaml";
  test::write_file(
      bad, test::read_file(test::simulated_default() / "experiment.yaml") + "colour: red\n");
  // fmt rather than operator+ chains: GCC 12 gives a false -Wrestrict on those.
  const std::string cmd =
      fmt::format("'{}' run '{}' --out '{}' > '{}' 2>&1", exe.string(), bad.string(),
                  (dir / "out").string(), (dir / "log.txt").string());
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string log = test::read_file(dir / "log.txt");
  EXPECT_NE(log.find(fmt::format("plnav run: error: {}:", bad.string())), std::string::npos) << log;
  EXPECT_NE(log.find("unknown key 'colour'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out" / "results.json"));
}

}  // namespace
}  // namespace plnav
