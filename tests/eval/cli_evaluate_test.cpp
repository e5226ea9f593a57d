// End-to-end `plnav evaluate` on hand-made files: a truth.csv, an ls CSV with 3-4-0 m errors and
// a failed epoch, a trajectory CSV. Runs the built CLI (skips when it is not built; the
// environment variable PLNAV_CLI may point at another binary).

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/table.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

// Truth moving east at 2 m/s from a Munich origin, 1 Hz, 11 epochs.
struct Case {
  fs::path dir, truth, ls, fgo;
};

Case make_case(const std::string& name) {
  Case c;
  c.dir = test::temp_dir(name);
  const EnuFrame f(ecef_from_llh(Llh{48.08, 11.638, 540.0}));
  std::vector<TruthPoint> truth;
  std::vector<TrajectoryPoint> fgo;
  std::string ls =
      "gps_week,gps_tow_s,x_m,y_m,z_m,lat_deg,lon_deg,h_m,cxx,cyy,czz,cxy,cxz,cyz,clock_m,n_sat,"
      "n_pl,gdop,pdop,hdop,vdop,status,chi2,redundancy\n";
  for (int i = 0; i <= 10; ++i) {
    TruthPoint t;
    t.time = GpsTime::from_week_tow(2190, 1000.0 + i);
    t.p_ant_ecef_m = f.ecef_from_enu(Eigen::Vector3d(2.0 * i, 0, 0));
    t.p_imu_ecef_m = f.ecef_from_enu(Eigen::Vector3d(2.0 * i, 0, -0.1249));
    t.v_ant_ecef_m_s = t.v_imu_ecef_m_s = f.rot_enu_ecef().transpose() * Eigen::Vector3d(2, 0, 0);
    truth.push_back(t);
    if (i == 5) {
      ls += "2190,1005.000,,,,,,,,,,,,,,3,0,,,,,too_few_signals,,\n";
    } else {
      // 3 m east, 4 m north (the ENU axes at the origin differ from those at 20 m east by
      // 3e-6 rad: negligible against the 1e-4 m tolerance below).
      const Eigen::Vector3d p = f.ecef_from_enu(Eigen::Vector3d(2.0 * i + 3.0, 4.0, 0.0));
      const Llh llh = llh_from_ecef(p);  // the reader cross-checks x/y/z with lat/lon/h
      ls += fmt::format(
          "2190,{:.3f},{:.4f},{:.4f},{:.4f},{:.9f},{:.9f},{:.4f},1,1,1,0,0,0,0,5,0,3,2,1.5,1.2,ok,"
          "0,1\n",
          1000.0 + i, p.x(), p.y(), p.z(), llh.lat_deg, llh.lon_deg, llh.h_m);
    }
    TrajectoryPoint q;
    q.time = t.time;
    q.p_ecef_m = f.ecef_from_enu(Eigen::Vector3d(2.0 * i, 0.0, 1.0));  // 1 m up
    fgo.push_back(q);
  }
  c.truth = c.dir / "truth.csv";
  c.ls = c.dir / "ls.csv";
  c.fgo = c.dir / "fgo.csv";
  write_truth_csv(c.truth.string(), truth);
  std::ofstream(c.ls) << ls;
  write_trajectory_csv(c.fgo.string(), fgo);
  return c;
}

int run(const std::string& args, const fs::path& log) {
  return test::run_plnav_logged("evaluate " + args, log);
}

TEST(CliEvaluate, MetricsJsonTablesPlotsKml) {
  PLNAV_CLI_OR_SKIP();
  const Case c = make_case("cli_eval");
  const fs::path out = c.dir / "out";
  const std::string args = fmt::format(
      "--truth {} --est {} --est {} --name GPS --name GPS --json {} --md {} --csv {} --svg-dir {} "
      "--kml {} --window-s 5",
      c.truth.string(), c.ls.string(), c.fgo.string(), (c.dir / "r.json").string(),
      (c.dir / "r.md").string(), (c.dir / "r.csv").string(), out.string(),
      (c.dir / "r.kml").string());
  ASSERT_EQ(run(args, c.dir / "log.txt"), 0) << test::read_file(c.dir / "log.txt");
  const nlohmann::json j = nlohmann::json::parse(test::read_file(c.dir / "r.json"));
  ASSERT_EQ(j["configurations"].size(), 1u);  // same name: one configuration, ls and fgo
  const auto& g = j["configurations"][0];
  EXPECT_EQ(g["ls"]["epochs"], 10);  // the failed epoch is skipped
  EXPECT_NEAR(g["ls"]["mae_2d_m"].get<double>(), 5.0, 1e-4);
  EXPECT_NEAR(g["ls"]["mae_3d_m"].get<double>(), 5.0, 1e-3);
  EXPECT_NEAR(g["fgo"]["mae_2d_m"].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(g["fgo"]["mae_3d_m"].get<double>(), 1.0, 1e-4);
  EXPECT_NEAR(g["mean_pdop"].get<double>(), 2.0, 1e-12);
  const std::string md = test::read_file(c.dir / "r.md");
  EXPECT_NE(md.find("| GPS | 2.00 | 1.50 | 1.20 | LS | 5.00 | 5.00 | 5.00 | 5.00 |"),
            std::string::npos)
      << md;
  EXPECT_NE(test::read_file(c.dir / "log.txt").find("signals"),
            std::string::npos);  // table printed
  for (const char* f : {"trajectory_enu.svg", "error_2d.svg", "error_3d.svg", "dop_GPS_ls.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(test::read_file(c.dir / "r.kml").find("<LineString>"), std::string::npos);
}

TEST(CliEvaluate, BadInputExitsWithFileAndLine) {
  PLNAV_CLI_OR_SKIP();
  const Case c = make_case("cli_eval_bad");
  std::string ls = test::read_file(c.ls);
  ls.replace(ls.find("ok,0,1"), 2, "ok,x");  // a letter where a number belongs: wrong fields
  std::ofstream(c.dir / "bad.csv") << ls;
  const fs::path log = c.dir / "log.txt";
  EXPECT_NE(
      run(fmt::format("--truth {} --est {}", c.truth.string(), (c.dir / "bad.csv").string()), log),
      0);
  EXPECT_NE(test::read_file(log).find("bad.csv:2:"), std::string::npos) << test::read_file(log);
  EXPECT_NE(
      run(fmt::format("--truth {} --est {} --name a --name b", c.truth.string(), c.ls.string()),
          log),
      0);
  EXPECT_NE(test::read_file(log).find("--name"), std::string::npos) << test::read_file(log);
}

// A full disk must fail the command with the file named, not exit 0 with a truncated file.
// Writing to /dev/full fails with ENOSPC; the outputs here are small enough to sit in the stream
// buffer until close, which is where the failure used to be lost.
TEST(CliEvaluate, WriteErrorsFailWithThePath) {
  PLNAV_CLI_OR_SKIP();
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const Case c = make_case("cli_eval_full");
  const fs::path log = c.dir / "log.txt";
  const std::string in = fmt::format("--truth {} --est {}", c.truth.string(), c.ls.string());
  for (const char* opt : {"--json", "--md", "--csv", "--kml"}) {
    EXPECT_NE(run(in + " " + opt + " /dev/full", log), 0) << opt << ": " << test::read_file(log);
    EXPECT_NE(test::read_file(log).find("/dev/full: write failed"), std::string::npos)
        << opt << ": " << test::read_file(log);
  }
  // The table on standard output.
  const std::string cmd =
      test::plnav_cli_path() + " evaluate " + in + " > /dev/full 2> " + log.string();
  EXPECT_NE(std::system(cmd.c_str()), 0) << test::read_file(log);
  EXPECT_NE(test::read_file(log).find("cannot write the table to standard output"),
            std::string::npos)
      << test::read_file(log);
  // And what used to work still does.
  EXPECT_EQ(run(in + " --json " + (c.dir / "ok.json").string(), log), 0) << test::read_file(log);
}

// The reference in a user's own format: plain CSV in local ENU metres with --origin, and an
// RTKLIB .pos; --from/--to restrict the evaluated epochs (WEEK:TOW or seconds from the first).
TEST(CliEvaluate, OwnReferenceFormatsAndTimeRange) {
  PLNAV_CLI_OR_SKIP();
  const Case c = make_case("cli_eval_own");
  // The same antenna truth as make_case: 2 m/s east from the Munich origin, 1 Hz.
  std::string enu = "gps_s,e_m,n_m,u_m\n";
  for (int i = 0; i <= 10; ++i)
    enu +=
        fmt::format("{:.3f},{},0,0\n", GpsTime::from_week_tow(2190, 1000.0 + i).seconds(), 2.0 * i);
  std::ofstream(c.dir / "ref_enu.csv") << enu;
  const fs::path log = c.dir / "log.txt";
  const std::string json = (c.dir / "r.json").string();
  auto ls_json = [&](const std::string& extra) {
    EXPECT_EQ(run(fmt::format("--truth {} --est {} --json {} {}", (c.dir / "ref_enu.csv").string(),
                              c.ls.string(), json, extra),
                  log),
              0)
        << test::read_file(log);
    return nlohmann::json::parse(test::read_file(json))["configurations"][0]["ls"];
  };
  // 10 ls epochs (one failed), each 5 m off horizontally: as against truth.csv.
  auto j = ls_json("--origin 48.08,11.638,540");
  EXPECT_EQ(j["epochs"], 10);
  EXPECT_NEAR(j["mae_2d_m"].get<double>(), 5.0, 1e-3);
  // Seconds from the first epoch (t = 1000): epochs 1002..1006 minus the failed 1005 = 4.
  EXPECT_EQ(ls_json("--origin 48.08,11.638,540 --from 2 --to 6")["epochs"], 4);
  // GPS week:tow.
  EXPECT_EQ(ls_json("--origin 48.08,11.638,540 --from 2190:1007")["epochs"], 4);
  // Without --origin the ENU file is refused with its name and the key to set.
  EXPECT_NE(
      run(fmt::format("--truth {} --est {}", (c.dir / "ref_enu.csv").string(), c.ls.string()), log),
      0);
  EXPECT_NE(test::read_file(log).find("ref_enu.csv:1: local ENU"), std::string::npos)
      << test::read_file(log);
  // An RTKLIB .pos reference written by plnav from the truth.csv's antenna points.
  std::vector<TrajectoryPoint> ref = read_trajectory(c.truth.string());
  write_trajectory_pos((c.dir / "ref.pos").string(), ref);
  EXPECT_EQ(run(fmt::format("--truth {} --est {} --json {}", (c.dir / "ref.pos").string(),
                            c.fgo.string(), json),
                log),
            0)
      << test::read_file(log);
  const auto g = nlohmann::json::parse(test::read_file(json))["configurations"][0]["fgo"];
  EXPECT_NEAR(g["mae_3d_m"].get<double>(), 1.0, 1e-3);  // 1 m up, as against truth.csv
  // A bad --from.
  EXPECT_NE(
      run(fmt::format("--truth {} --est {} --from 2190:x", c.truth.string(), c.ls.string()), log),
      0);
  EXPECT_NE(test::read_file(log).find("--from"), std::string::npos) << test::read_file(log);
}

// `plnav ls --base-xyz` and `--max-pdop` and the `used` column, on the GSI 0759/3040 pair
// (../shared/data/rtklib_gsi_0759_3040, 120 epochs, 3.3 km baseline).
TEST(CliLs, BaseXyzMaxPdopAndUsedColumn) {
  PLNAV_CLI_OR_SKIP();
  PLNAV_DATA_OR_SKIP(data, "rtklib_gsi_0759_3040");
  const fs::path dir = test::temp_dir("cli_ls_opts");
  const std::string in =
      fmt::format("--rover {} --base {} --nav {}", (data / "07590920.05o").string(),
                  (data / "30400920.05o").string(), (data / "07590920.05n").string());
  auto ls = [&](const std::string& extra, const fs::path& out) {
    const std::string cmd = test::plnav_cli_path() + " ls " + in + " " + extra + " --out " +
                            out.string() + " 2> " + (dir / "log.txt").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir / "log.txt");
  };
  // Base 3040's GSI coordinates (DATA.md) and the same point moved 10 m east.
  const Eigen::Vector3d b(-3978242.4348, 3382841.1715, 3649902.7667);
  const EnuFrame f(b);
  const Eigen::Vector3d b10 = f.ecef_from_enu(Eigen::Vector3d(10.0, 0.0, 0.0));
  ls(fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", b.x(), b.y(), b.z()), dir / "a.csv");
  ls(fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", b10.x(), b10.y(), b10.z()), dir / "b.csv");
  TrajectoryReadReport ra;
  const auto pa = read_trajectory((dir / "a.csv").string(), &ra);
  const auto pb = read_trajectory((dir / "b.csv").string());
  ASSERT_GT(pa.size(), 100u);
  ASSERT_EQ(pa.size(), pb.size());
  // Single differences: the rover moves with the base, up to the difference of the lines of
  // sight at rover and base (3.3 km / 20000 km = 1.7e-4 rad): 10 m * 1.7e-4 = 1.7 mm per
  // range, amplified by the geometry (PDOP). Bound: 2 * 1.7 mm * PDOP.
  for (size_t k = 0; k < pa.size(); ++k)
    EXPECT_LT(
        (f.rot_enu_ecef() * (pb[k].p_ecef_m - pa[k].p_ecef_m) - Eigen::Vector3d(10, 0, 0)).norm(),
        2 * 10.0 * (3335.4 / 2.0e7) * pa[k].pdop)
        << k << " pdop " << pa[k].pdop;
  // --max-pdop at the median PDOP: the epochs above it keep no position, and are counted.
  std::vector<double> pdop;
  for (const auto& p : pa)
    pdop.push_back(p.pdop);
  std::vector<double> sorted = pdop;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[sorted.size() / 2];
  const long below = std::count_if(pdop.begin(), pdop.end(), [&](double d) { return d <= cut; });
  ls(fmt::format("--max-pdop {}", cut), dir / "c.csv");
  TrajectoryReadReport rc;
  const auto pc = read_trajectory((dir / "c.csv").string(), &rc);
  // The CSV writes PDOP with 3 decimals; cut is one of the written values, so the comparison in
  // plnav (full precision) can differ only for epochs within 5e-4 of the cut.
  EXPECT_NEAR(static_cast<double>(pc.size()), static_cast<double>(below), 2.0);
  EXPECT_EQ(rc.skipped_status, ra.skipped_status + static_cast<long>(pa.size() - pc.size()));
  EXPECT_NE(test::read_file(dir / "log.txt").find("epochs with PDOP above"), std::string::npos);
  // used: one id per satellite/PL of the solution, n_sat + n_pl of them, GPS ids.
  const TextLines t = read_lines((dir / "a.csv").string());
  const TableHeader h(t.path, 1, t.lines[0]);
  const int cu = h.require("used"), cn = h.require("n_sat"), cs = h.require("status");
  long rows = 0;
  for (size_t i = 1; i < t.lines.size(); ++i) {
    const TableRow r = h.row(static_cast<long>(i) + 1, t.lines[i]);
    if (r.text(cs) != "ok") continue;
    const auto ids = split_fields(r.text(cu), Separator::kSpace);
    EXPECT_EQ(static_cast<long>(ids.size()), r.integer(cn)) << t.lines[i];
    for (const auto& id : ids)
      EXPECT_EQ(id.front(), 'G') << t.lines[i];
    ++rows;
  }
  EXPECT_GT(rows, 100);
  // Bad values.
  const std::string bad = test::plnav_cli_path() + " ls " + in + " --base-xyz 0,0,0 2> " +
                          (dir / "log.txt").string() + " > /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(test::read_file(dir / "log.txt").find("--base-xyz"), std::string::npos)
      << test::read_file(dir / "log.txt");
}

// `plnav run` whose table cannot be written to standard output fails (the default scenario,
// simulated into a temporary folder: ~0.6 s in Release).
TEST(CliRun, TableToFullStdoutFails) {
  PLNAV_CLI_OR_SKIP();
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const fs::path dir = test::temp_dir("cli_run_full");
  const fs::path log = dir / "log.txt";
  const std::string cmd = test::plnav_cli_path() + " run --quiet --out " + (dir / "out").string() +
                          " > /dev/full 2> " + log.string();
  EXPECT_NE(std::system(cmd.c_str()), 0) << test::read_file(log);
  EXPECT_NE(
      test::read_file(log).find("plnav run: error: cannot write the table to standard output"),
      std::string::npos)
      << test::read_file(log);
}

}  // namespace
}  // namespace plnav
