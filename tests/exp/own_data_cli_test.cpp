// Users' own data through `plnav fuse` (issue 8): the real rtklibexplorer walk started in motion
// with RTK fixes withheld 10 s every 30 s (positions.withhold, scored at output.at: positions),
// the fixed-lag lagged output, and clear errors for duplicate keys and a tab-separated IMU file.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "exp_fixture.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

const fs::path kWalkRun = fs::path(PLNAV_SOURCE_DIR) / "examples" / "walk" / "run.yaml";

int fuse(const fs::path& config, const fs::path& dir, const std::string& args = "") {
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  const std::string cmd = fmt::format("{} fuse --config {} --out {} {} > {} 2> {}", exe.string(),
                                      config.string(), (dir / "out.csv").string(), args,
                                      (dir / "stdout.txt").string(), (dir / "stderr.txt").string());
  return std::system(cmd.c_str());
}

/// The "withheld epochs: N scored, 2D mean A m, max B m, 3D mean X m, max Y m" lines of a log
/// (or with window = true the "withheld window K [a, b) s: ..." lines), in order, as
/// {N, 3D mean, 3D max, 2D mean, 2D max}.
std::vector<std::array<double, 5>> withheld_scores(const std::string& log, bool window = false) {
  std::vector<std::array<double, 5>> out;
  const std::regex re(std::string(window ? R"(withheld window \d+ \[[0-9.]+, [0-9.]+\) s: )"
                                         : R"(withheld epochs: )") +
                      R"((\d+) scored, 2D mean ([0-9.]+) m, max ([0-9.]+) m, 3D mean ([0-9.]+) m, )"
                      R"(max ([0-9.]+) m)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[4]), std::stod((*it)[5]),
                   std::stod((*it)[2]), std::stod((*it)[3])});
  return out;
}

/// A copy of the walk run file with one line replaced (or text appended), in dir.
fs::path walk_variant(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string t = test::read_file(kWalkRun);
  const fs::path data = fs::path(PLNAV_DATA_DIR) / "rtklibexplorer_gnss_imu" / "walk_0827";
  // Absolute data paths: the copy lives elsewhere.
  for (const char* f : {"imu_1730_sf.csv", "gnss_1730_sf.pos"}) {
    const std::string rel = std::string("../../tests/data/rtklibexplorer_gnss_imu/walk_0827/") + f;
    t.replace(t.find(rel), rel.size(), (data / f).string());
  }
  if (!from.empty()) {
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
  } else {
    t += to;
  }
  test::write_file(dir / "run.yaml", t);
  return dir / "run.yaml";
}

TEST(OwnData, WalkMovingStartBridgesWithheldOutages) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_cli");
  ASSERT_EQ(fuse(walk_variant(dir, "", ""), dir), 0) << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  // The start is 10 s into the walk at ~1.3 m/s: the moving path must be the one taken.
  EXPECT_NE(log.find("moving start"), std::string::npos) << log;
  const auto scores = withheld_scores(log);
  ASSERT_EQ(scores.size(), 1u) << log;
  // Three 10 s spans at 4 Hz: 120 withheld fixes, all scored at output.at positions.
  EXPECT_EQ(scores[0][0], 120);
  // Issue 8 acceptance: 3D mean in the outages <= 0.20 m with auto-init. Measured 0.136 m (max
  // 0.285 m, README); the bounds are 10 % above those figures.
  EXPECT_LE(scores[0][1], 0.15);
  EXPECT_LE(scores[0][2], 0.32);
  // output.at positions: one state per position epoch from start_s on, withheld ones included
  // (536 epochs, 90 before start_s).
  EXPECT_EQ(read_trajectory((dir / "out.csv").string()).size(), 446u);
  // Issue 19 item 10: 2D figures and one line per window, which add up to the total.
  const auto windows = withheld_scores(log, true);
  ASSERT_EQ(windows.size(), 3u) << log;
  double n = 0, sum_3d = 0, max_3d = 0;
  for (const auto& w : windows) {
    std::printf(
        "walk withheld window: %g fixes, 2D mean %.3f max %.3f m, 3D mean %.3f max %.3f m\n", w[0],
        w[3], w[4], w[1], w[2]);
    EXPECT_EQ(w[0], 40);    // 10 s at 4 Hz, half-open: the fix at start + 10 s is used
    EXPECT_LE(w[3], w[1]);  // 2D <= 3D
    EXPECT_LE(w[4], w[2]);
    n += w[0], sum_3d += w[0] * w[1], max_3d = std::max(max_3d, w[2]);
  }
  EXPECT_EQ(n, scores[0][0]);
  EXPECT_NEAR(sum_3d / n, scores[0][1], 0.001);  // the printed means are rounded to 1 mm
  EXPECT_EQ(max_3d, scores[0][2]);
  EXPECT_LE(scores[0][3], scores[0][1]);
}

// Issue 19 item 10: the windows (and start_s) count from the file's first epoch, before
// the quality filter: dropping the first 2 s by quality moves neither.
TEST(OwnData, WithholdWindowsCountFromTheFilesFirstEpoch) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_quality");
  // The first 8 epochs (2 s at 4 Hz, Q 1 in the file) get Q = 5, and skip_quality: [5] drops
  // them (the file has no other Q 5 epoch: 349 Q 1, 187 Q 2).
  std::string pos = test::read_file(data / "gnss_1730_sf.pos");
  size_t at = pos.find('\n') + 1;
  for (int k = 0; k < 8; ++k) {
    const size_t q = pos.find(" 1.0000000 ", at);
    pos.replace(q, 11, " 5.0000000 ");
    at = pos.find('\n', at) + 1;
  }
  test::write_file(dir / "walk.pos", pos);
  fs::path cfg = walk_variant(dir, "  sigma_h_m: 0.05", "  sigma_h_m: 0.05\n  skip_quality: [5]");
  std::string t = test::read_file(cfg);
  const std::string from = (data / "gnss_1730_sf.pos").string();
  t.replace(t.find(from), from.size(), (dir / "walk.pos").string());
  test::write_file(cfg, t);
  ASSERT_EQ(fuse(cfg, dir), 0) << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  EXPECT_NE(log.find("8 by quality"), std::string::npos) << log;
  // start_s 22.5 s after the file's first epoch: 90 epochs before it, 8 of them dropped.
  EXPECT_NE(log.find("82 epochs outside the window"), std::string::npos) << log;
  EXPECT_EQ(read_trajectory((dir / "out.csv").string()).size(), 446u);  // as without the filter
  const auto scores = withheld_scores(log);
  ASSERT_EQ(scores.size(), 1u) << log;
  EXPECT_EQ(scores[0][0], 120);
}

// Issue 19 items 11 and 12: solver.mode [batch, fixed-lag] on the walk writes the batch to
// --out and the fixed lag (causal and lagged) next to it; the expected first fixed-lag update
// without a solve is not reported as if it were a failure.
TEST(OwnData, BatchAndFixedLagInOneRun) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_both");
  const fs::path cfg = walk_variant(dir, "  at: positions", "  at: positions\n  fixed_lag: both");
  std::string t = test::read_file(cfg);
  t.replace(t.find("  mode: batch"), 13, "  mode: [batch, fixed-lag]");
  test::write_file(cfg, t);
  ASSERT_EQ(fuse(cfg, dir), 0) << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  const auto scores = withheld_scores(log);
  ASSERT_EQ(scores.size(), 3u) << log;  // batch, fixed-lag lagged, fixed-lag causal
  std::printf("walk both solvers: withheld 3D mean batch %.3f m, lagged %.3f m, causal %.3f m\n",
              scores[0][1], scores[1][1], scores[2][1]);
  for (const char* f : {"out.csv", "out_fixed_lag.csv", "out_fixed_lag_lagged.csv"})
    EXPECT_EQ(read_trajectory((dir / f).string()).size(), 446u) << f;
  EXPECT_EQ(log.find("without solve"), std::string::npos) << log;
  EXPECT_EQ(log.find("updates were predicted"), std::string::npos) << log;
  // Issue 19 item 15: a loosely coupled run has no clock state: the TC clock columns are there
  // and empty on every line.
  const std::string both = test::read_file(dir / "out.csv");
  std::istringstream lines(both);
  std::string line;
  std::getline(lines, line);
  EXPECT_TRUE(line.ends_with(",std_u_m,clock_m,clock_drift_m_s,signals_used")) << line;
  long rows = 0;
  while (std::getline(lines, line))
    rows += line.ends_with(",,,");
  EXPECT_EQ(rows, 446);
  // The batch of the two-solver run is the batch alone (the example run file as shipped).
  ASSERT_EQ(fuse(walk_variant(dir, "", ""), dir), 0);
  EXPECT_EQ(test::read_file(dir / "out.csv"), both);
}

TEST(OwnData, FixedLagLaggedOutputNoWorseThanCausal) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_lagged");
  const fs::path cfg = walk_variant(dir, "  at: positions", "  at: positions\n  fixed_lag: both");
  ASSERT_EQ(fuse(cfg, dir, "--mode fixed-lag"), 0) << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  const auto scores = withheld_scores(log);
  ASSERT_EQ(scores.size(), 2u) << log;  // lagged first, then causal
  std::printf("walk fixed lag: withheld 3D mean lagged %.3f m, causal %.3f m\n", scores[0][1],
              scores[1][1]);
  EXPECT_TRUE(fs::exists(dir / "out_lagged.csv"));
  // The lagged estimate has seen window_nodes - 1 later nodes: never worse than the causal one
  // by more than rounding of the printed figures.
  EXPECT_LE(scores[0][1], scores[1][1] + 0.001);
  EXPECT_EQ(read_trajectory((dir / "out_lagged.csv").string()).size(),
            read_trajectory((dir / "out.csv").string()).size());
}

TEST(OwnData, LaggedOutputNeedsFixedLag) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_lagged_batch");
  const fs::path cfg = walk_variant(dir, "  at: positions", "  at: positions\n  fixed_lag: lagged");
  EXPECT_NE(fuse(cfg, dir), 0);
  EXPECT_NE(test::read_file(dir / "stderr.txt").find("needs solver.mode fixed-lag"),
            std::string::npos);
}

TEST(OwnData, DuplicateKeyNamesItsLine) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_dup");
  // A second positions: block (today's silent mistake: the first one would be ignored).
  const fs::path cfg = walk_variant(dir, "", "positions:\n  file: other.pos\n");
  EXPECT_NE(fuse(cfg, dir), 0);
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("run.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("positions"), std::string::npos) << err;
  EXPECT_NE(err.find("duplicate key"), std::string::npos) << err;
}

TEST(OwnData, TabSeparatedImuWithoutTheOptionSaysSo) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_walk_tab");
  std::string imu = test::read_file(data / "imu_1730_sf.csv");
  for (char& ch : imu)
    if (ch == ',') ch = '\t';
  test::write_file(dir / "imu.tsv", imu);
  fs::path cfg = walk_variant(dir, "", "");
  std::string t = test::read_file(cfg);
  const std::string from = (data / "imu_1730_sf.csv").string();
  t.replace(t.find(from), from.size(), (dir / "imu.tsv").string());
  test::write_file(cfg, t);
  EXPECT_NE(fuse(cfg, dir), 0);
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("imu.tsv:"), std::string::npos) << err;
  EXPECT_NE(err.find("tab"), std::string::npos) << err;
}

}  // namespace
}  // namespace plnav
