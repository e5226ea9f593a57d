// No silent divergence through `plnav fuse` (docs/fgo.md "Fixed-lag consistency"): the LS
// positions of the shipped default (seed 1, GPS+2PL) with a 50 m step from 60 s on, loosely
// coupled fixed lag. The step is a warning naming the GPS time of the first bad update (the
// step's first epoch), counted in the summary line, and --strict exits non-zero without output;
// the clean file passes --strict (neither check fires).
#include <algorithm>
#include <cstdlib>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_runs.hpp"
#include "common/run_plnav.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// The LS CSV with an ECEF offset of (30, 40, 0) m (50 m) on the rows from t_step_tow_s on.
std::string with_step(const std::string& csv, double t_step_tow_s, double* first_tow_s) {
  std::istringstream is(csv);
  std::string line, out;
  std::getline(is, line);
  out += line + "\n";  // header: gps_week,gps_tow_s,x_m,y_m,z_m,...
  *first_tow_s = -1.0;
  while (std::getline(is, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');)
      f.push_back(x);
    const double tow = std::stod(f.at(1));
    if (*first_tow_s < 0.0) *first_tow_s = tow;
    if (tow >= t_step_tow_s && f.at(2) != "" && f.at(2) != "nan") {
      const Eigen::Vector3d p = Eigen::Vector3d(std::stod(f[2]), std::stod(f[3]), std::stod(f[4])) +
                                Eigen::Vector3d(30.0, 40.0, 0.0);
      const Llh llh = llh_from_ecef(p);  // the reader checks x,y,z against lat,lon,h
      f[2] = fmt::format("{:.4f}", p.x());
      f[3] = fmt::format("{:.4f}", p.y());
      f[5] = fmt::format("{:.9f}", llh.lat_deg);
      f[6] = fmt::format("{:.9f}", llh.lon_deg);
      f[7] = fmt::format("{:.4f}", llh.h_m);
    }
    for (size_t i = 0; i < f.size(); ++i)
      out += (i ? "," : "") + f[i];
    out += "\n";
  }
  return out;
}

TEST(FuseDivergence, PositionStepOf50mWarnsWithTheTimeAndFailsStrict) {
  if (!fs::exists(fs::path(PLNAV_BINARY_DIR) / "plnav")) GTEST_SKIP() << "CLI not built";
  const fs::path sim = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_fuse_divergence");
  const std::string exp_text = test::emitted();
  const std::string base = test::experiment_base_xyz(exp_text);
  ASSERT_FALSE(base.empty());
  const fs::path ls = dir / "ls.csv";
  ASSERT_EQ(test::experiment_ls(sim, base, "PL01,PL02", ls, dir / "ls.log"), 0)
      << test::read_file(dir / "ls.log");
  const std::string csv = test::read_file(ls);
  double t0_tow_s = 0.0;
  (void)with_step(csv, 1e9, &t0_tow_s);
  const double t_step_tow_s = t0_tow_s + 60.0;
  test::write_file(dir / "ls_step.csv", with_step(csv, t_step_tow_s, &t0_tow_s));
  auto run_file = [&](const fs::path& positions) {
    // Constant sigmas of 2 m / 4 m: the LS CSV's own covariances (u-blox-class sigmas) under-state
    // this recording's errors (fixed-lag window chi-square median 3.2, a run of 11 above 5: the
    // chi-square check warns on the clean file); with 2 / 4 m the clean median is 0.37.
    test::write_file(dir / "fuse.yaml",
                     fmt::format("imu: {{file: {}}}\npositions: {{file: {}, sigma_h_m: 2, "
                                 "sigma_u_m: 4}}\n"
                                 "lever_arm_frd_m: [0, 0, -0.1249]\nsolver: {{mode: fixed-lag}}\n",
                                 (sim / "imu.csv").string(), positions.string()));
    return fmt::format("fuse --strict --config {} --out {}", (dir / "fuse.yaml").string(),
                       (dir / "fused.csv").string());
  };
  // Clean: no false alarm of either check.
  ASSERT_EQ(test::run_plnav_logged(run_file(ls), dir / "clean.log"), 0)
      << test::read_file(dir / "clean.log");
  const std::string clean = test::read_file(dir / "clean.log");
  EXPECT_NE(clean.find(" 0 jumps; 0 inconsistency warnings"), std::string::npos) << clean;
  // Step: a warning at the first bad update, counted, --strict fails and writes nothing.
  fs::remove(dir / "fused.csv");
  EXPECT_NE(test::run_plnav_logged(run_file(dir / "ls_step.csv"), dir / "step.log"), 0);
  const std::string log = test::read_file(dir / "step.log");
  EXPECT_FALSE(fs::exists(dir / "fused.csv"));
  EXPECT_NE(log.find("--strict"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("; [1-9][0-9]* inconsistency warnings"))) << log;
  // Measured: the gate keeps the step fixes (re-anchored on the constant-velocity check); the
  // window's chi-square leaves 5 at the step's first epoch and stays above it for 31 updates,
  // the newest node's largest move is 2.9 sigma (the step is pulled in over several updates),
  // so the chi-square run is the warning, and it names the step's first epoch.
  const size_t at = log.find("fixed lag: at ");
  ASSERT_NE(at, std::string::npos) << log;
  const int week = std::stoi(csv.substr(csv.find('\n') + 1, 4));
  EXPECT_EQ(log.substr(at + 14, 21), GpsTime::from_week_tow(week, t_step_tow_s).to_string(1))
      << log;
}

}  // namespace
}  // namespace plnav
