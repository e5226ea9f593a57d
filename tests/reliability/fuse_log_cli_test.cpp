// Issue 19 items 5 and 8 through the built CLI: the resolved configuration `plnav fuse` prints
// is a run file that parses back to the same options, and the init log names the key that
// exists (init.velocity_ned_m_s; it said init.vel_ned_m_s, which the reader refuses).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/fgo/config.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

std::string fuse_log_of(const std::string& args, const fs::path& log) {
  (void)test::run_plnav_logged("fuse " + args, log);
  return test::read_file(log);
}

TEST(FuseLogCli, PrintedConfigurationParsesBackAndInitNamesItsKeys) {
  PLNAV_CLI_OR_SKIP();
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu");
  const fs::path dir = test::temp_dir("fuse_log_cli");
  // The walk (examples/walk/run.yaml) for 20 s, started from a configured state at its first
  // fix (40.0966916 N, 105.1471665 W, 1601.435 m in gnss_1730_sf.pos).
  const std::string yaml = fmt::format(
      "imu:\n  file: {0}/walk_0827/imu_1730_sf.csv\n  format: rtklibexplorer_sf\n"
      "  mounting_rpy_deg: [180, 0, -90]\n"
      "lever_arm_frd_m: [0.0, -0.05, 0.0]\n"
      "positions:\n  file: {0}/walk_0827/gnss_1730_sf.pos\n  sigma_h_m: 0.05\n  end_s: 20\n"
      "prior: {{gyro_bias_deg_h: 2000}}\n"
      "init:\n  mode: config\n  llh_deg_m: [40.0966916, -105.1471665, 1601.435]\n"
      "  velocity_ned_m_s: [0, 0, 0]\n  rpy_deg: [0, 0, 0]\n",
      data.string());
  { std::ofstream(dir / "run.yaml") << yaml; }
  const std::string log = fuse_log_of(
      fmt::format("--config {} --out {}", (dir / "run.yaml").string(), (dir / "out.csv").string()),
      dir / "log.txt");
  EXPECT_NE(log.find("init.velocity_ned_m_s"), std::string::npos) << log;
  EXPECT_EQ(log.find("vel_ned"), std::string::npos) << log;
  // The printed configuration: from its title line to the first line of the run's report.
  const std::string title = "plnav fuse: resolved configuration\n";
  const size_t b = log.find(title);
  ASSERT_NE(b, std::string::npos) << log;
  const size_t e = log.find("\nplnav fuse: ", b + title.size());
  ASSERT_NE(e, std::string::npos) << log;
  const std::string printed = log.substr(b + title.size(), e + 1 - b - title.size());
  // Parsed from the working directory the file names were resolved against: the same options
  // as the run file, printed the same again.
  const fgo::FuseConfig from_log =
      fgo::parse_fuse_config(YAML::Load(printed), "printed.yaml", fgo::documented_fuse_defaults());
  const fgo::FuseConfig from_file = fgo::load_fuse_config((dir / "run.yaml").string());
  EXPECT_EQ(fgo::describe(from_log), printed);
  EXPECT_EQ(fgo::describe(from_file), printed);
  EXPECT_EQ(from_log.positions_end_s, 20.0);
  EXPECT_EQ(from_log.imu_read.column_count, 11);  // the rtklibexplorer_sf preset, printed
  EXPECT_EQ(from_log.init_mode, fgo::InitMode::kConfig);
}

}  // namespace
}  // namespace plnav
