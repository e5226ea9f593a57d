// `plnav rtk` end to end (the built binary): the real MatRTKLIB and GSI pairs, the .pos and
// CSV read back with plnav's own position reader and compared with rover_position.txt (the mean
// of RTKLIB's fixed solution, DATA.md) and
// RTKLIB's figures (examples/rtk/README.md); bad input.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/positions.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

// "LAT LON H" of a position file (base_position.txt, rover_position.txt).
std::string cli_llh_text(const fs::path& p) {
  std::string t = test::read_file(p);
  while (!t.empty() && (t.back() == '\n' || t.back() == ' '))
    t.pop_back();
  return t;
}

Eigen::Vector3d cli_ecef_of(const std::string& llh_text) {
  std::istringstream s(llh_text);
  Llh l;
  s >> l.lat_deg >> l.lon_deg >> l.h_m;
  return ecef_from_llh(l);
}

struct CliRun {
  int status = -1;
  std::string log;
  std::vector<PositionMeasurement> pos;
};

// plnav rtk with args (without --out), .pos read back when the run succeeded.
CliRun cli_rtk(const std::string& name, const std::string& args) {
  const fs::path dir = test::temp_dir("rtk_cli_run_" + name);
  CliRun r;
  const fs::path out = dir / "sol.pos", log = dir / "log.txt";
  r.status = test::run_plnav_logged("rtk " + args + " --out " + out.string(), log);
  r.log = test::read_file(log);
  if (r.status == 0) r.pos = read_positions(out.string());
  return r;
}

// The MatRTKLIB pair's inputs with the surveyed base position.
std::string cli_mosaic_args(const fs::path& d) {
  return "--rover " + (d / "rover.obs").string() + " --base " + (d / "base.obs").string() +
         " --nav " + (d / "base.nav").string() + " --base-pos '" +
         cli_llh_text(d / "base_position.txt") + "'";
}

struct CliFigures {
  long fixed = 0;
  int first_fix = -1;
  double mean_err_m = 0.0;
};

CliFigures cli_figures(const std::vector<PositionMeasurement>& pos, const Eigen::Vector3d& truth) {
  CliFigures f;
  for (size_t i = 0; i < pos.size(); ++i) {
    f.mean_err_m += (pos[i].p_ecef_m - truth).norm() / double(pos.size());
    if (pos[i].quality == 1) {
      ++f.fixed;
      if (f.first_fix < 0) f.first_fix = static_cast<int>(i);
    }
  }
  return f;
}

// Issue 22 acceptance on the MatRTKLIB pair (RTKLIB 2.4.3, examples/rtk/README.md: 301/301
// fixed from epoch 0; 3D mean 0.0045 m GPS L1, 0.0027 m GPS+GAL+QZS L1+L2 against
// rover_position.txt): fix rate >= RTKLIB's, first fix <= RTKLIB's + 2 epochs, 3D mean
// <= 0.010 m and <= RTKLIB's + 2 mm.
void cli_expect_mosaic(const CliRun& r, const fs::path& d, double rtklib_mean_m) {
  ASSERT_EQ(r.status, 0) << r.log;
  ASSERT_EQ(r.pos.size(), 301u) << r.log;
  const CliFigures f = cli_figures(r.pos, cli_ecef_of(cli_llh_text(d / "rover_position.txt")));
  EXPECT_EQ(f.fixed, 301) << r.log;
  EXPECT_GE(f.first_fix, 0);
  EXPECT_LE(f.first_fix, 2);
  EXPECT_LE(f.mean_err_m, 0.010);
  EXPECT_LE(f.mean_err_m, rtklib_mean_m + 0.002);
  // The summary counts what the file holds.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.log, m, std::regex(R"((\d+) epochs: fixed (\d+))"))) << r.log;
  EXPECT_EQ(std::stol(m[2]), f.fixed);
}

TEST(RtkCli, MosaicGpsL1KinematicMatchesRtklib) {
  PLNAV_DATA_OR_SKIP(d, "matrtklib_static_mosaic");
  const CliRun r = cli_rtk("gps_l1", cli_mosaic_args(d) + " --mode kinematic --systems G");
  cli_expect_mosaic(r, d, 0.0045);
}

TEST(RtkCli, MosaicAllSystemsL1L2KinematicMatchesRtklib) {
  PLNAV_DATA_OR_SKIP(d, "matrtklib_static_mosaic");
  const CliRun r =
      cli_rtk("gej_l1l2", cli_mosaic_args(d) + " --mode kinematic --systems GEJ --nfreq 2");
  cli_expect_mosaic(r, d, 0.0027);
}

TEST(RtkCli, CsvHoldsTheSameSolutionAsThePos) {
  PLNAV_DATA_OR_SKIP(d, "matrtklib_static_mosaic");
  const fs::path dir = test::temp_dir("rtk_cli_csv");
  const CliRun r = cli_rtk(
      "csv", cli_mosaic_args(d) + " --csv " + (dir / "sol.csv").string() + " --pos-form llh");
  ASSERT_EQ(r.status, 0) << r.log;
  const auto csv = read_positions((dir / "sol.csv").string());
  ASSERT_EQ(csv.size(), r.pos.size());
  for (size_t i = 0; i < csv.size(); ++i) {
    EXPECT_EQ(csv[i].quality, r.pos[i].quality) << i;
    // 4 decimals of ECEF (CSV) against 9 decimals of a degree / 4 of height (.pos llh): 0.2 mm.
    EXPECT_LT((csv[i].p_ecef_m - r.pos[i].p_ecef_m).norm(), 2e-4) << i;
  }
}

// GSI 0759 (base, header position) / 3040 (rover), RINEX 2.10, 3.3 km, L1+L2 at 30 s. RTKLIB
// (examples/rtk/README.md) fixes 115/115 output epochs kinematic; its static fix is
// (-3978242.2781, 3382841.1951, 3649902.6953). Issue 22: fix rate >= 95 % and the fixed static
// solution within 0.03 m of RTKLIB's.
std::string cli_gsi_args(const fs::path& d) {
  return "--rover " + (d / "30400920.05o").string() + " --base " + (d / "07590920.05o").string() +
         " --nav " + (d / "07590920.05n").string() + " --nfreq 2 --systems G";
}

TEST(RtkCli, GsiKinematicFixRate) {
  PLNAV_DATA_OR_SKIP(d, "rtklib_gsi_0759_3040");
  const CliRun r = cli_rtk("gsi_kin", cli_gsi_args(d) + " --mode kinematic");
  ASSERT_EQ(r.status, 0) << r.log;
  ASSERT_GE(r.pos.size(), 115u) << r.log;
  const CliFigures f = cli_figures(r.pos, Eigen::Vector3d::Zero());
  EXPECT_GE(double(f.fixed), 0.95 * double(r.pos.size())) << r.log;
  EXPECT_NE(r.log.find("APPROX POSITION"), std::string::npos);  // the header's base, warned
}

TEST(RtkCli, GsiStaticMatchesRtklibsStaticFix) {
  PLNAV_DATA_OR_SKIP(d, "rtklib_gsi_0759_3040");
  const CliRun r = cli_rtk("gsi_static", cli_gsi_args(d) + " --mode static");
  ASSERT_EQ(r.status, 0) << r.log;
  ASSERT_FALSE(r.pos.empty());
  const PositionMeasurement& last = r.pos.back();
  EXPECT_EQ(last.quality, 1) << r.log;
  const Eigen::Vector3d rtklib(-3978242.2781, 3382841.1951, 3649902.6953);
  EXPECT_LT((last.p_ecef_m - rtklib).norm(), 0.03);
}

// A rover RINEX 3 file with every phase field blanked (the observation type starts with 'L').
void cli_strip_phase(const fs::path& in, const fs::path& out) {
  std::ifstream f(in);
  std::ofstream o(out);
  std::map<char, std::vector<std::string>> types;
  char sys = 0;
  bool header = true;
  for (std::string l; std::getline(f, l);) {
    if (header) {
      if (l.find("SYS / # / OBS TYPES") != std::string::npos) {
        if (l[0] != ' ') sys = l[0];
        std::istringstream s(l.substr(7, 53));
        for (std::string t; s >> t;)
          types[sys].push_back(t);
      }
      header = l.find("END OF HEADER") == std::string::npos;
    } else if (!l.empty() && l[0] != '>' && types.count(l[0])) {
      const auto& t = types[l[0]];
      for (size_t k = 0; k < t.size(); ++k) {
        const size_t at = 3 + 16 * k;
        if (t[k][0] == 'L' && at < l.size())
          l.replace(at, std::min<size_t>(16, l.size() - at),
                    std::string(std::min<size_t>(16, l.size() - at), ' '));
      }
    }
    o << l << "\n";
  }
}

TEST(RtkCli, RoverWithoutPhaseFallsBackToCodeAndCountsIt) {
  PLNAV_DATA_OR_SKIP(d, "matrtklib_static_mosaic");
  const fs::path dir = test::temp_dir("rtk_cli_nophase");
  cli_strip_phase(d / "rover.obs", dir / "rover_nophase.obs");
  const std::string args = "--rover " + (dir / "rover_nophase.obs").string() + " --base " +
                           (d / "base.obs").string() + " --nav " + (d / "base.nav").string() +
                           " --base-pos '" + cli_llh_text(d / "base_position.txt") + "'";
  const CliRun r = cli_rtk("nophase", args);
  ASSERT_EQ(r.status, 0) << r.log;
  ASSERT_EQ(r.pos.size(), 301u);
  for (const PositionMeasurement& p : r.pos)
    ASSERT_EQ(p.quality, 4);  // code (DGPS) only: never fixed, never float
  EXPECT_NE(r.log.find("no signal has carrier phase"), std::string::npos) << r.log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.log, m, std::regex(R"(skipped no_phase (\d+))"))) << r.log;
  EXPECT_GT(std::stol(m[1]), 301);  // ~9 GPS signals an epoch
}

TEST(RtkCli, UnknownConfigKeyNamesFileAndLine) {
  const fs::path dir = test::temp_dir("rtk_cli_config");
  std::ofstream(dir / "rtk.yaml") << "mode: static\nar: continuous\nratio_treshold: 3\n";
  const CliRun r = cli_rtk("config", "--config " + (dir / "rtk.yaml").string() + " --print-config");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find((dir / "rtk.yaml").string() + ":3: unknown top-level key 'ratio_treshold'"),
            std::string::npos)
      << r.log;
}

TEST(RtkCli, BadModeAndMissingFilesAreRefused) {
  CliRun r = cli_rtk("mode", "--mode moving --rover a --base b --nav c");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find("--mode: expected kinematic or static, got 'moving'"), std::string::npos)
      << r.log;
  r = cli_rtk("missing", "--rover /nonexistent/rover.obs --base b.obs --nav c.nav");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find("/nonexistent/rover.obs"), std::string::npos) << r.log;
  r = cli_rtk("nobase", "--rover a.obs --nav c.nav");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find("--base is required"), std::string::npos) << r.log;
  r = cli_rtk("mask", "--min-fix-elevation-deg 100 --print-config");
  EXPECT_NE(r.log.find("--min-fix-elevation-deg: 100 is not in [0, 90] deg"), std::string::npos)
      << r.log;
}

TEST(RtkCli, BadBasePositionOrOutputFormIsRefused) {
  PLNAV_DATA_OR_SKIP(d, "matrtklib_static_mosaic");
  const std::string files = "--rover " + (d / "rover.obs").string() + " --base " +
                            (d / "base.obs").string() + " --nav " + (d / "base.nav").string();
  CliRun r = cli_rtk("base2", files + " --base-pos '35.13 136.97'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find("--base-pos: expected 3 numbers"), std::string::npos) << r.log;
  // 0.02 deg of latitude (2.2 km) from the header's position: beyond the 1 km of plnav ls.
  r = cli_rtk("base_far", files + " --base-pos '35.154707705 136.977577939 104.853'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.log.find("--base-pos"), std::string::npos) << r.log;
  r = cli_rtk("base_both", files + " --base-pos '35.13 136.97 100' --base-xyz '1 2 3'");
  EXPECT_NE(r.log.find("--base-pos and --base-xyz: give one of them"), std::string::npos) << r.log;
  r = cli_rtk("form", files + " --pos-form enu");
  EXPECT_NE(r.log.find("--pos-form: expected xyz or llh, got 'enu'"), std::string::npos) << r.log;
}

TEST(RtkCli, PrintedConfigurationReadsBackAsARunFile) {
  const fs::path dir = test::temp_dir("rtk_cli_print");
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  const std::string opts =
      " rtk --print-config --mode static --ar fix-and-hold --partial-fixing=false "
      "--min-fix-elevation-deg 12.5 --elev-mask 10 --systems GE --slips-max-gap-s 7";
  ASSERT_EQ(std::system((exe.string() + opts + " > " + (dir / "a.yaml").string()).c_str()), 0);
  const std::string a = test::read_file(dir / "a.yaml");
  EXPECT_NE(a.find("partial_fixing: false"), std::string::npos) << a;
  EXPECT_NE(a.find("min_fix_elevation_deg: 12.5"), std::string::npos) << a;
  EXPECT_NE(a.find("max_gap_s: 7"), std::string::npos) << a;
  ASSERT_EQ(std::system((exe.string() + " rtk --print-config --config " +
                         (dir / "a.yaml").string() + " > " + (dir / "b.yaml").string())
                            .c_str()),
            0);
  EXPECT_EQ(test::read_file(dir / "b.yaml"), a);
}

}  // namespace
}  // namespace plnav
