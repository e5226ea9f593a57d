// `plnav fuse` with init.mode config and no init.llh_deg_m (issue 19 item 8): position from the
// first fix, attitude and velocity from the run file, and the log names the keys as they are
// spelt (init.velocity_ned_m_s).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// The walk example's run file with absolute data paths and its init section replaced.
fs::path walk_with_init(const fs::path& dir, const std::string& init_section) {
  std::string t = test::read_file(fs::path(PLNAV_SOURCE_DIR) / "examples" / "walk" / "run.yaml");
  const fs::path data = fs::path(PLNAV_DATA_DIR) / "rtklibexplorer_gnss_imu" / "walk_0827";
  for (const char* f : {"imu_1730_sf.csv", "gnss_1730_sf.pos"}) {
    const std::string rel = std::string("../../tests/data/rtklibexplorer_gnss_imu/walk_0827/") + f;
    t.replace(t.find(rel), rel.size(), (data / f).string());
  }
  const size_t a = t.find("init:\n"), b = t.find("solver:\n");
  t.replace(a, b - a, init_section);
  test::write_file(dir / "run.yaml", t);
  return dir / "run.yaml";
}

int fuse_walk(const fs::path& config, const fs::path& dir) {
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  return std::system(fmt::format("{} fuse --config {} --out {} > {} 2> {}", exe.string(),
                                 config.string(), (dir / "out.csv").string(),
                                 (dir / "stdout.txt").string(), (dir / "stderr.txt").string())
                         .c_str());
}

TEST(InitConfigCli, ConfigModeWithoutLlhStartsAtTheFirstFix) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  // The attitude and velocity to configure: the auto-initialised run's first state.
  const fs::path da = test::temp_dir("exp_init_config_auto");
  ASSERT_EQ(fuse_walk(walk_with_init(da, "init:\n  mode: auto\n"), da), 0)
      << test::read_file(da / "stderr.txt");
  const std::vector<TrajectoryPoint> ta = read_trajectory((da / "out.csv").string());
  ASSERT_FALSE(ta.empty());
  const TrajectoryPoint& a = ta.front();
  const Eigen::Vector3d v_ned = rot_ned_from_ecef(llh_from_ecef(a.p_ecef_m)) * a.v_ecef_m_s;
  const fs::path dc = test::temp_dir("exp_init_config_first_fix");
  const std::string init = fmt::format(
      "init:\n  mode: config\n  rpy_deg: [{:.4f}, {:.4f}, {:.4f}]\n  velocity_ned_m_s: [{:.4f}, "
      "{:.4f}, {:.4f}]\n",
      a.rpy_deg.x(), a.rpy_deg.y(), a.rpy_deg.z(), v_ned.x(), v_ned.y(), v_ned.z());
  ASSERT_EQ(fuse_walk(walk_with_init(dc, init), dc), 0) << test::read_file(dc / "stderr.txt");
  const std::string log = test::read_file(dc / "stderr.txt");
  EXPECT_NE(log.find("initialisation: config (position from the first fix, init.rpy_deg, "
                     "init.velocity_ned_m_s)"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("vel_ned"), std::string::npos) << log;
  const std::vector<TrajectoryPoint> tc = read_trajectory((dc / "out.csv").string());
  ASSERT_EQ(tc.size(), ta.size());
  // Both start at the first 4 Hz RTK fix (sigma 5 cm) with the same attitude and velocity:
  // the smoothed first states within 5 cm of each other (measured: see the printout).
  const double d = (tc.front().p_ecef_m - a.p_ecef_m).norm();
  std::printf("config (first fix) vs auto: first state %.4f m apart\n", d);
  EXPECT_LT(d, 0.05);
}

}  // namespace
}  // namespace plnav
