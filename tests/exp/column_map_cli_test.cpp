// Issue 19 acceptance: a headerless local-frame positions file as indoor positioning systems
// write it (`unix_time_s x_m y_m z_m`, whitespace, x north, y east, z up about a stated origin,
// UTC) and its reference in the same layout go through `plnav fuse` (one run file) and `plnav
// evaluate` with no pre-edit, and give the same results to 1 mm as the same data converted (here,
// by GeographicLib's local frame and the leap-second table) to plain CSV in GPS seconds and ECEF.
// Also: positions that do not overlap the IMU print both spans (issue 19 item 2).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/run_plnav.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

// Origin of the local files: near the simulated parking lot, not at its first point (so the
// coordinates are not all small), stated with the decimals a user would write.
const Llh kVlpOrigin{48.0795, 11.6385, 520.0};

struct LayoutCase {
  fs::path dir, pos_local, ref_local, pos_csv, ref_csv;
};

// Unix UTC time stamp of a GPS time (the test's own inverse of the reader's conversion).
double unix_utc_of(const GpsTime& t) {
  const double leap = gps_minus_utc_s(t - 18.0);  // 18 s since 2017; the table confirms it
  return t.seconds() + 315964800.0 - leap;
}

// The simulated truth (antenna) as the reference, and 1 Hz fixes with a deterministic error of
// up to 0.3/0.3/0.5 m (closed-form, platform-independent) as the positions, each written twice.
LayoutCase make_layout_case() {
  LayoutCase c;
  c.dir = test::temp_dir("exp_column_map");
  const std::vector<TruthPoint> truth =
      read_truth_csv((test::simulated_default() / "truth.csv").string());
  const EnuFrame f(ecef_from_llh(kVlpOrigin));
  std::string pos_local, ref_local, pos_csv = "gps_s,x_m,y_m,z_m\n", ref_csv = pos_csv;
  auto add = [&](std::string& local, std::string& csv, const GpsTime& t,
                 const Eigen::Vector3d& p_ecef) {
    const Eigen::Vector3d enu = f.enu_from_ecef(p_ecef);
    // x north, y east, z up; 0.1 mm and 1 ms decimals in both files.
    local +=
        fmt::format("{:.3f}  {:.4f}\t{:.4f} {:.4f}\n", unix_utc_of(t), enu.y(), enu.x(), enu.z());
    csv += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", t.seconds(), p_ecef.x(), p_ecef.y(),
                       p_ecef.z());
  };
  int k = 0;
  for (const TruthPoint& p : truth) {
    add(ref_local, ref_csv, p.time, p.p_ant_ecef_m);
    if (std::abs(p.time.tow_s - std::round(p.time.tow_s)) > 1e-6) continue;
    ++k;
    const Eigen::Vector3d err_enu(0.3 * std::sin(1.7 * k), 0.3 * std::cos(2.3 * k),
                                  0.5 * std::sin(0.9 * k + 1.0));
    add(pos_local, pos_csv, p.time, f.ecef_from_enu(f.enu_from_ecef(p.p_ant_ecef_m) + err_enu));
  }
  c.pos_local = c.dir / "vlp_positions.txt";
  c.ref_local = c.dir / "vlp_reference.txt";
  c.pos_csv = c.dir / "positions.csv";
  c.ref_csv = c.dir / "reference.csv";
  test::write_file(c.pos_local, pos_local);
  test::write_file(c.ref_local, ref_local);
  test::write_file(c.pos_csv, pos_csv);
  test::write_file(c.ref_csv, ref_csv);
  return c;
}

std::string layout_run_file(const fs::path& imu, const std::string& positions) {
  return fmt::format(
      "imu: {{file: {}}}\npositions:\n{}  sigma_h_m: 0.3\n  sigma_u_m: 0.5\n"
      "lever_arm_frd_m: [0, 0, -0.1249]\n",
      imu.string(), positions);
}

/// The metrics of the one estimate of an evaluate results.json (alg: fgo for a trajectory CSV,
/// est for a plain or column-mapped file).
nlohmann::json layout_metrics(const fs::path& json, const char* alg) {
  return nlohmann::json::parse(test::read_file(json))["configurations"][0][alg];
}

TEST(ColumnMap, HeaderlessLocalUtcFileFusesAndEvaluatesAsItsPlainCsv) {
  if (!fs::exists(fs::path(PLNAV_BINARY_DIR) / "plnav")) GTEST_SKIP() << "CLI not built";
  const LayoutCase c = make_layout_case();
  const fs::path imu = test::simulated_default() / "imu.csv";
  // The layout as the user states it: columns 0-based, the coordinates in ENU order (east is
  // the file's y, column 2; north its x, column 1; up its z, column 3).
  test::write_file(
      c.dir / "local.yaml",
      layout_run_file(
          imu, fmt::format("  file: {}\n  format: enu\n  columns: {{time: 0, position: [2, 1, "
                           "3]}}\n  time: unix_utc_s\n  origin_llh: [{}, {}, {}]\n",
                           c.pos_local.string(), kVlpOrigin.lat_deg, kVlpOrigin.lon_deg,
                           kVlpOrigin.h_m)));
  test::write_file(c.dir / "csv.yaml",
                   layout_run_file(imu, fmt::format("  file: {}\n", c.pos_csv.string())));
  for (const char* r : {"local", "csv"})
    ASSERT_EQ(test::run_plnav_logged(fmt::format("fuse --config {0}/{1}.yaml --out {0}/{1}_out.csv",
                                                 c.dir.string(), r),
                                     c.dir / (std::string(r) + "_fuse.log")),
              0)
        << test::read_file(c.dir / (std::string(r) + "_fuse.log"));
  const auto a = read_trajectory((c.dir / "local_out.csv").string());
  const auto b = read_trajectory((c.dir / "csv_out.csv").string());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  double max_d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].time - b[i].time, 0.0, 1e-6);
    max_d = std::max(max_d, (a[i].p_ecef_m - b[i].p_ecef_m).norm());
  }
  // The two inputs differ only by their written decimals (0.1 mm): the fused trajectories by
  // less than the 1 mm of the acceptance.
  std::printf("column map: %zu fused states, largest difference local vs csv %.6f m\n", a.size(),
              max_d);
  EXPECT_LT(max_d, 1e-3);

  // plnav evaluate: the reference in the local layout against the fused local run, and the
  // fixes themselves as a second estimate (--est-* layout), vs the plain CSV forms.
  const std::string layout_t = "--truth-columns 0,2,1,3 --truth-time unix_utc_s --truth-format enu";
  const std::string layout_e = "--est-columns 0,2,1,3 --est-time unix_utc_s --est-format enu";
  const std::string origin =
      fmt::format("--origin {},{},{}", kVlpOrigin.lat_deg, kVlpOrigin.lon_deg, kVlpOrigin.h_m);
  struct Eval {
    std::string args;
    const char* name;
  };
  const Eval evals[] = {
      {fmt::format("--truth {} {} {} --est {}/local_out.csv", c.ref_local.string(), layout_t,
                   origin, c.dir.string()),
       "fused_local"},
      {fmt::format("--truth {} --est {}/csv_out.csv", c.ref_csv.string(), c.dir.string()),
       "fused_csv"},
      {fmt::format("--truth {} {} {} {} --est {}", c.ref_local.string(), layout_t, layout_e, origin,
                   c.pos_local.string()),
       "fixes_local"},
      {fmt::format("--truth {} --est {}", c.ref_csv.string(), c.pos_csv.string()), "fixes_csv"},
  };
  for (const Eval& e : evals)
    ASSERT_EQ(test::run_plnav_logged(
                  fmt::format("evaluate {} --json {}/{}.json", e.args, c.dir.string(), e.name),
                  c.dir / (std::string(e.name) + ".log")),
              0)
        << test::read_file(c.dir / (std::string(e.name) + ".log"));
  for (const char* kind : {"fused", "fixes"}) {
    const char* alg = kind[1] == 'u' ? "fgo" : "est";
    const auto l = layout_metrics(c.dir / fmt::format("{}_local.json", kind), alg);
    const auto p = layout_metrics(c.dir / fmt::format("{}_csv.json", kind), alg);
    EXPECT_EQ(l["epochs"], p["epochs"]) << kind;
    EXPECT_EQ(l["outside_truth"], p["outside_truth"]) << kind;
    for (const char* m : {"mae_2d_m", "max_2d_m", "rmse_2d_m", "mae_3d_m", "max_3d_m", "rmse_3d_m"})
      EXPECT_NEAR(l[m].get<double>(), p[m].get<double>(), 1e-3) << kind << " " << m;
    std::printf("%s: %d epochs, 3D RMSE local %.4f m, csv %.4f m\n", kind, l["epochs"].get<int>(),
                l["rmse_3d_m"].get<double>(), p["rmse_3d_m"].get<double>());
  }
  // Independent truth for the numbers themselves: the fixes' closed-form errors (k = 1..N, one
  // per fix; all inside the reference). 3D norms do not depend on the frame; the horizontal ones
  // differ between the origin's ENU and the point's by a tilt of ~2e-5 rad (100 m away): 1e-5 m.
  // 1e-3 m covers the files' 0.1 mm decimals.
  const auto fixes = layout_metrics(c.dir / "fixes_local.json", "est");
  const int n = fixes["epochs"].get<int>();
  double s2 = 0.0, s3 = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double e = 0.3 * std::sin(1.7 * k), nn = 0.3 * std::cos(2.3 * k),
                 u = 0.5 * std::sin(0.9 * k + 1.0);
    s2 += e * e + nn * nn;
    s3 += e * e + nn * nn + u * u;
  }
  EXPECT_NEAR(fixes["rmse_2d_m"].get<double>(), std::sqrt(s2 / n), 1e-3);
  EXPECT_NEAR(fixes["rmse_3d_m"].get<double>(), std::sqrt(s3 / n), 1e-3);
  // The fused antenna track is no worse than the fixes it was given.
  EXPECT_LT(layout_metrics(c.dir / "fused_local.json", "fgo")["rmse_3d_m"].get<double>(),
            fixes["rmse_3d_m"].get<double>());
}

// Item 2: positions a day off the IMU (a wrong offset) fail with both spans and the keys to set;
// before, the message was "fewer than two position epochs in the IMU span" with no span.
TEST(ColumnMap, PositionsOutsideTheImuSpanPrintBothSpans) {
  if (!fs::exists(fs::path(PLNAV_BINARY_DIR) / "plnav")) GTEST_SKIP() << "CLI not built";
  const LayoutCase c = make_layout_case();
  const fs::path imu = test::simulated_default() / "imu.csv";
  // The plain CSV with every time a day late (as a wrong day or time zone would make it).
  std::string late = "gps_s,x_m,y_m,z_m\n";
  for (const PositionMeasurement& m : read_positions(c.pos_csv.string()))
    late += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", m.time.seconds() + 86400.0, m.p_ecef_m.x(),
                        m.p_ecef_m.y(), m.p_ecef_m.z());
  test::write_file(c.dir / "late.csv", late);
  test::write_file(
      c.dir / "late.yaml",
      layout_run_file(imu, fmt::format("  file: {}\n", (c.dir / "late.csv").string())));
  EXPECT_NE(test::run_plnav_logged(
                fmt::format("fuse --config {0}/late.yaml --out {0}/late.csv", c.dir.string()),
                c.dir / "late.log"),
            0);
  const std::string log = test::read_file(c.dir / "late.log");
  EXPECT_NE(log.find("0 of the position epochs lie in the IMU span"), std::string::npos) << log;
  EXPECT_NE(log.find("IMU GPS s "), std::string::npos) << log;
  EXPECT_NE(log.find("position GPS s "), std::string::npos) << log;
  EXPECT_NE(log.find("86400.000 s = 1.000 days after IMU"), std::string::npos) << log;
  EXPECT_NE(log.find("GPST)"), std::string::npos) << log;  // the spans as dates too
  EXPECT_NE(log.find("positions.time_offset_s"), std::string::npos) << log;
  EXPECT_NE(log.find("positions.time gps_s"), std::string::npos) << log;
}

// Item 3 and the new keys: positions.format ned (and enu/ecef/llh) is accepted and sets the
// frame; positions.columns / time / time_offset_s / separator / header are read; a column map
// without a frame is refused at the section's line.
TEST(ColumnMap, RunFileLayoutKeys) {
  const fs::path dir = test::temp_dir("exp_column_map_keys");
  test::write_file(dir / "ned.yaml",
                   "imu: {file: imu.csv}\npositions:\n  file: p.txt\n  format: ned\n"
                   "  columns: {time: 1, week: 0, position: [4, 3, 2], sigma: [5, 6, 7]}\n"
                   "  time: week_tow\n  time_offset_s: -0.5\n  separator: tab\n  header: none\n"
                   "  origin_llh: [48, 11, 500]\n");
  const fgo::FuseConfig c = fgo::load_fuse_config((dir / "ned.yaml").string());
  const PositionLayout& l = c.positions_read.layout;
  EXPECT_EQ(l.frame, PositionFrame::kNed);
  EXPECT_EQ(c.positions_read.format, PositionFormat::kPlainCsv);
  EXPECT_EQ(l.time, PositionTimeScale::kGpsWeekTow);
  EXPECT_EQ(l.time_offset_s, -0.5);
  EXPECT_EQ(l.separator, Separator::kTab);
  EXPECT_EQ(l.header, HeaderMode::kNone);
  ASSERT_TRUE(l.columns);
  EXPECT_EQ(l.columns->week, 0);
  EXPECT_EQ(l.columns->time, 1);
  EXPECT_EQ(l.columns->position, (std::array<int, 3>{4, 3, 2}));
  EXPECT_EQ(l.columns->sigma, (std::array<int, 3>{5, 6, 7}));
  for (const char* f : {"enu", "ecef", "llh"}) {
    test::write_file(dir / "f.yaml", fmt::format("imu: {{file: imu.csv}}\npositions: {{file: "
                                                 "p.txt, format: {}}}\n",
                                                 f));
    EXPECT_STREQ(position_frame_name(
                     fgo::load_fuse_config((dir / "f.yaml").string()).positions_read.layout.frame),
                 f);
  }
  test::write_file(dir / "bad.yaml",
                   "imu: {file: imu.csv}\npositions:\n  file: p.txt\n  columns: {time: 0, "
                   "position: [1, 2, 3]}\n");
  try {
    fgo::load_fuse_config((dir / "bad.yaml").string());
    ADD_FAILURE() << "a column map without a frame was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("positions.format enu, ned, ecef or llh"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plnav
