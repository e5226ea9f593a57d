// Round 3 of the fuzz finds (issue 20, items 2 and 4) through the built CLI: `evaluate
// --from/--to` parse WEEK:TOW strictly, and a given base position far from the base file's
// APPROX POSITION XYZ is refused by `plnav fuse` (coupling tight) and `plnav ls`, naming both.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "exp/exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

// Item 2: --from 2147483648:0 cast the week to int (UB) and kept every epoch with rc 0; --to
// with the same value said "no epoch inside --from/--to".
TEST(Round3Cli, EvaluateWeekOutOfRangeIsAnErrorNamingTheOption) {
  PLNAV_CLI_OR_SKIP();
  const fs::path dir = test::temp_dir("round3_eval");
  const EnuFrame f(ecef_from_llh(Llh{48.08, 11.638, 540.0}));
  std::vector<TruthPoint> truth;
  std::vector<TrajectoryPoint> est;
  for (int i = 0; i <= 10; ++i) {
    TruthPoint t;
    t.time = GpsTime::from_week_tow(2190, 1000.0 + i);
    t.p_ant_ecef_m = t.p_imu_ecef_m = f.ecef_from_enu(Eigen::Vector3d(2.0 * i, 0, 0));
    t.v_ant_ecef_m_s = t.v_imu_ecef_m_s = f.rot_enu_ecef().transpose() * Eigen::Vector3d(2, 0, 0);
    truth.push_back(t);
    TrajectoryPoint q;
    q.time = t.time;
    q.p_ecef_m = f.ecef_from_enu(Eigen::Vector3d(2.0 * i, 0.0, 1.0));
    est.push_back(q);
  }
  write_truth_csv((dir / "truth.csv").string(), truth);
  write_trajectory_csv((dir / "est.csv").string(), est);
  const std::string base = fmt::format("{} evaluate --truth {} --est {} ", test::plnav_cli_path(),
                                       (dir / "truth.csv").string(), (dir / "est.csv").string());
  const fs::path log = dir / "log.txt";
  for (const std::string opt : {"--from", "--to"}) {
    for (const std::string v : {"2147483648:0", "1e300:0", "-1:0", "2190:604800", "2190:1e300"}) {
      EXPECT_NE(test::system_logged(base + opt + " " + v, log), 0)
          << opt << " " << v << ": " << test::read_file(log);
      const std::string m = test::read_file(log);
      EXPECT_NE(m.find(opt + ": "), std::string::npos) << opt << " " << v << ": " << m;
      EXPECT_EQ(m.find("no epoch inside"), std::string::npos) << m;
    }
    // Seconds from the first epoch beyond the longest recording.
    EXPECT_NE(test::system_logged(base + opt + " 1e300", log), 0) << test::read_file(log);
    EXPECT_NE(test::read_file(log).find(opt + ": "), std::string::npos) << test::read_file(log);
  }
  // Valid values still work: 4 epochs in [1002, 1005] s.
  EXPECT_EQ(test::system_logged(
                base + "--from 2190:1002 --to 2190:1005 --json " + (dir / "r.json").string(), log),
            0)
      << test::read_file(log);
}

/// `plnav fuse` of a tight run file on the simulated default whose gnss block ends with
/// base_line (a base position ~866 km from the base header): it must fail without an output.
struct R3FarBase {
  fs::path run_yaml;
  std::string log;
};
R3FarBase r3_fuse_far_base(const std::string& dir_name, const std::string& base_line) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir(dir_name);
  R3FarBase r{dir / "run.yaml", ""};
  test::write_file(r.run_yaml, fmt::format("imu: {{file: {0}/imu.csv}}\n"
                                           "lever_arm_frd_m: [0, 0, -0.1249]\n"
                                           "coupling: tight\n"
                                           "gnss:\n"
                                           "  rover: {0}/rover.obs\n"
                                           "  base: {0}/base.obs\n"
                                           "  nav: {0}/brdc0010.22n\n",
                                           data.string()) +
                                   base_line);
  const fs::path log = dir / "log.txt";
  EXPECT_NE(test::run_plnav_logged(fmt::format("fuse --config {} --out {}", r.run_yaml.string(),
                                               (dir / "out.csv").string()),
                                   log),
            0);
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
  r.log = test::read_file(log);
  return r;
}

// Item 4: gnss.base_llh_deg_m 866 km from the base header ran to a trajectory 866 km off.
TEST(Round3Cli, FuseTightRefusesABaseFarFromTheHeader) {
  PLNAV_CLI_OR_SKIP();
  // The default's base is near 48.08 N, 11.64 E; 7.8 deg of latitude north is ~866 km.
  const R3FarBase r =
      r3_fuse_far_base("round3_fuse_base", "  base_llh_deg_m: [55.88, 11.638, 600]\n");
  const std::string& m = r.log;
  EXPECT_NE(m.find(r.run_yaml.string() + ":8: gnss.base_llh_deg_m"), std::string::npos) << m;
  EXPECT_NE(m.find("APPROX POSITION XYZ"), std::string::npos) << m;
  EXPECT_NE(m.find("55.88"), std::string::npos) << m;
  EXPECT_NE(m.find("km from"), std::string::npos) << m;
}

// Issue 19 item 11: gnss.base_xyz_m (ECEF) is checked against the header as base_llh_deg_m is.
TEST(Round3Cli, FuseTightRefusesABaseXyzFarFromTheHeader) {
  PLNAV_CLI_OR_SKIP();
  const Eigen::Vector3d far = ecef_from_llh({55.88, 11.638, 600.0});  // ~866 km north
  const R3FarBase r = r3_fuse_far_base(
      "round3_fuse_base_xyz",
      fmt::format("  base_xyz_m: [{:.4f}, {:.4f}, {:.4f}]\n", far.x(), far.y(), far.z()));
  const std::string& m = r.log;
  EXPECT_NE(m.find(r.run_yaml.string() + ":8: gnss.base_xyz_m"), std::string::npos) << m;
  EXPECT_NE(m.find("APPROX POSITION XYZ"), std::string::npos) << m;
  EXPECT_NE(m.find("55.88"), std::string::npos) << m;
}

TEST(Round3Cli, LsRefusesABaseFarFromTheHeader) {
  PLNAV_CLI_OR_SKIP();
  PLNAV_DATA_OR_SKIP(data, "rtklib_gsi_0759_3040");
  const fs::path dir = test::temp_dir("round3_ls_base");
  const std::string in =
      fmt::format("{} ls --rover {} --base {} --nav {} --out {} ", test::plnav_cli_path(),
                  (data / "07590920.05o").string(), (data / "30400920.05o").string(),
                  (data / "07590920.05n").string(), (dir / "a.csv").string());
  const fs::path log = dir / "log.txt";
  // Base 3040's GSI coordinates (DATA.md) 2 km east: refused; 10 m east: accepted.
  const Eigen::Vector3d b(-3978242.4348, 3382841.1715, 3649902.7667);
  const EnuFrame f(b);
  const Eigen::Vector3d far = f.ecef_from_enu(Eigen::Vector3d(2000.0, 0.0, 0.0));
  EXPECT_NE(
      test::system_logged(
          in + fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", far.x(), far.y(), far.z()), log),
      0);
  EXPECT_NE(test::read_file(log).find("--base-xyz: the base position"), std::string::npos)
      << test::read_file(log);
  EXPECT_NE(test::read_file(log).find("APPROX POSITION XYZ"), std::string::npos)
      << test::read_file(log);
  const Llh l = llh_from_ecef(far);
  EXPECT_NE(
      test::system_logged(
          in + fmt::format("--base-llh {:.9f},{:.9f},{:.4f}", l.lat_deg, l.lon_deg, l.h_m), log),
      0);
  EXPECT_NE(test::read_file(log).find("--base-llh: the base position"), std::string::npos)
      << test::read_file(log);
  const Eigen::Vector3d near = f.ecef_from_enu(Eigen::Vector3d(10.0, 0.0, 0.0));
  EXPECT_EQ(
      test::system_logged(
          in + fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", near.x(), near.y(), near.z()), log),
      0)
      << test::read_file(log);
}

TEST(Round3, ExperimentRefusesABaseFarFromTheHeader) {
  // Item 4 for plnav run: the experiment's 'base' 866 km from the base file's header.
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("round3_exp_base");
  std::string text = test::read_file(data / "experiment.yaml");
  const size_t at = text.find("base:\n  ecef_m:");
  ASSERT_NE(at, std::string::npos) << text;
  const size_t end = text.find('\n', at);  // end of the 'base:' line
  const Eigen::Vector3d far = ecef_from_llh({55.88, 11.638, 600.0});
  text = text.substr(0, end + 1) +
         fmt::format("  ecef_m: [{:.4f}, {:.4f}, {:.4f}]\n", far[0], far[1], far[2]) +
         text.substr(text.find('\n', end + 1) + 1);
  // Paths in the experiment are relative to its folder: keep it next to the data.
  const fs::path file = data / "round3_far_base.yaml";
  { std::ofstream(file) << text; }
  long base_line = 0;  // the message points at the base position value
  {
    std::istringstream is(text);
    std::string line;
    for (long n = 1; std::getline(is, line); ++n)
      if (line.rfind("  ecef_m:", 0) == 0) base_line = n;  // the base value's line
  }
  try {
    const exp::Experiment e = exp::load_experiment(file.string());
    (void)exp::load_recording(e);
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    const std::string m = ex.what();
    EXPECT_EQ(ex.file(), file.string());
    EXPECT_EQ(ex.line(), base_line) << m;
    EXPECT_NE(m.find("APPROX POSITION XYZ"), std::string::npos) << m;
    EXPECT_NE(m.find("km from"), std::string::npos) << m;
  }
  fs::remove(file);
  (void)dir;
}

}  // namespace
}  // namespace plnav
