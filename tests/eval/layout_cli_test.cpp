// `plnav evaluate` with its own layout options (issue 19): --truth-*/--est-* read a headerless
// NED file in GPS week/tow; the missing-origin error names --origin (item 4); a reference and an
// estimate that do not overlap print both spans (item 2); bad option values are refused.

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
#include "plnav/core/gps_time.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

int evaluate_layout(const std::string& args, const fs::path& log) {
  return test::run_plnav_logged("evaluate " + args, log);
}

const Llh kEvalOrigin{48.08, 11.64, 520.0};

// Reference: ECEF plain CSV, 11 epochs east at 2 m/s. Estimate: the same epochs 3 m north,
// 4 m down as a headerless NED file "week tow n e d" (so 2D error 3 m, 3D 5 m exactly).
struct LayoutFiles {
  fs::path dir, ref, est_ned, est_enu_named;
};

LayoutFiles layout_files(const std::string& name, double est_shift_s = 0.0) {
  LayoutFiles f;
  f.dir = test::temp_dir(name);
  const EnuFrame fr(ecef_from_llh(kEvalOrigin));
  std::string ref = "gps_s,x_m,y_m,z_m\n", ned, enu = "gps_s,e_m,n_m,u_m\n";
  for (int i = 0; i <= 10; ++i) {
    const GpsTime t = GpsTime::from_week_tow(2190, 1000.0 + i);
    const Eigen::Vector3d p = fr.ecef_from_enu({2.0 * i, 0.0, 0.0});
    ref += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", t.seconds(), p.x(), p.y(), p.z());
    const GpsTime te = t + est_shift_s;
    ned += fmt::format("{} {:.3f} {:.4f} {:.4f} {:.4f}\n", te.week, te.tow_s, 3.0, 2.0 * i, 4.0);
    enu += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", te.seconds(), 2.0 * i, 3.0, -4.0);
  }
  f.ref = f.dir / "ref.csv";
  f.est_ned = f.dir / "est_ned.txt";
  f.est_enu_named = f.dir / "est_enu.csv";
  std::ofstream(f.ref) << ref;
  std::ofstream(f.est_ned) << ned;
  std::ofstream(f.est_enu_named) << enu;
  return f;
}

std::string origin_arg() {
  return fmt::format("--origin {},{},{}", kEvalOrigin.lat_deg, kEvalOrigin.lon_deg,
                     kEvalOrigin.h_m);
}

TEST(EvaluateLayout, HeaderlessNedWeekTowEstimate) {
  PLNAV_CLI_OR_SKIP();
  const LayoutFiles f = layout_files("eval_layout_ned");
  const fs::path log = f.dir / "log.txt", json = f.dir / "r.json";
  ASSERT_EQ(
      evaluate_layout(fmt::format("--truth {} --est {} --est-format ned --est-time week_tow "
                                  "--est-columns 0,1,2,3,4 {} --json {}",
                                  f.ref.string(), f.est_ned.string(), origin_arg(), json.string()),
                      log),
      0)
      << test::read_file(log);
  const auto e = nlohmann::json::parse(test::read_file(json))["configurations"][0]["est"];
  EXPECT_EQ(e["epochs"], 11);
  // 3 m north, 4 m down at every epoch; 1e-3 m: 4-decimal files, the local axes 20 m apart
  // differ by 3e-6 rad.
  EXPECT_NEAR(e["mae_2d_m"].get<double>(), 3.0, 1e-3);
  EXPECT_NEAR(e["mae_3d_m"].get<double>(), 5.0, 1e-3);
  // The same file with the default map (--est-format alone) reads the same.
  ASSERT_EQ(
      evaluate_layout(fmt::format("--truth {} --est {} --est-format ned --est-time week_tow "
                                  "{} --json {}",
                                  f.ref.string(), f.est_ned.string(), origin_arg(), json.string()),
                      log),
      0)
      << test::read_file(log);
  EXPECT_NEAR(nlohmann::json::parse(test::read_file(json))["configurations"][0]["est"]["mae_3d_m"]
                  .get<double>(),
              5.0, 1e-3);
}

// Item 4: evaluate's missing-origin error names --origin, not fuse's positions.origin_llh.
TEST(EvaluateLayout, MissingOriginNamesTheOriginOption) {
  PLNAV_CLI_OR_SKIP();
  const LayoutFiles f = layout_files("eval_layout_origin");
  const fs::path log = f.dir / "log.txt";
  EXPECT_NE(evaluate_layout(
                fmt::format("--truth {} --est {}", f.ref.string(), f.est_enu_named.string()), log),
            0);
  const std::string out = test::read_file(log);
  EXPECT_NE(out.find("--origin"), std::string::npos) << out;
  EXPECT_EQ(out.find("positions.origin_llh"), std::string::npos) << out;
}

// Item 2: an estimate a day off the reference fails and prints both spans and the options.
TEST(EvaluateLayout, NoOverlapPrintsBothSpans) {
  PLNAV_CLI_OR_SKIP();
  const LayoutFiles f = layout_files("eval_layout_span", 86400.0);
  const fs::path log = f.dir / "log.txt";
  const std::string args =
      fmt::format("--truth {} --est {} {}", f.ref.string(), f.est_enu_named.string(), origin_arg());
  EXPECT_NE(evaluate_layout(args, log), 0);
  const std::string out = test::read_file(log);
  EXPECT_NE(out.find("0 of the estimate epochs lie in the reference span"), std::string::npos)
      << out;
  EXPECT_NE(out.find("estimate starts 86400.000 s = 1.000 days after reference"), std::string::npos)
      << out;
  EXPECT_NE(out.find("reference GPS s 1324513000.000 .. 1324513010.000"), std::string::npos) << out;
  EXPECT_NE(out.find("--est-time-offset-s"), std::string::npos) << out;
  // --est-time-offset-s -86400 puts it back: 3D error 5 m.
  const fs::path json = f.dir / "r.json";
  ASSERT_EQ(evaluate_layout(args + " --est-time-offset-s -86400 --json " + json.string(), log), 0)
      << test::read_file(log);
  const auto e = nlohmann::json::parse(test::read_file(json))["configurations"][0]["est"];
  EXPECT_EQ(e["epochs"], 11);
  EXPECT_NEAR(e["mae_3d_m"].get<double>(), 5.0, 1e-3);
}

TEST(EvaluateLayout, BadLayoutOptionsAreRefused) {
  PLNAV_CLI_OR_SKIP();
  const LayoutFiles f = layout_files("eval_layout_bad");
  const fs::path log = f.dir / "log.txt";
  const std::string base =
      fmt::format("--truth {} --est {} {}", f.ref.string(), f.est_ned.string(), origin_arg());
  EXPECT_NE(evaluate_layout(base + " --est-format neu", log), 0);
  EXPECT_NE(test::read_file(log).find("--est-format"), std::string::npos) << test::read_file(log);
  EXPECT_NE(evaluate_layout(base + " --est-time tai", log), 0);
  EXPECT_NE(test::read_file(log).find("--est-time"), std::string::npos) << test::read_file(log);
  EXPECT_NE(evaluate_layout(base + " --est-format ned --est-columns 0,1,x,3", log), 0);
  EXPECT_NE(test::read_file(log).find("--est-columns: 'x' is not a column number"),
            std::string::npos)
      << test::read_file(log);
  // A column map without a frame.
  EXPECT_NE(evaluate_layout(base + " --est-columns 0,1,2,3", log), 0);
  EXPECT_NE(test::read_file(log).find("--est-columns needs the frame"), std::string::npos)
      << test::read_file(log);
}

}  // namespace
}  // namespace plnav
