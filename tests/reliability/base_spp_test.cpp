// Issue 20 item 4, the SPP comparison: the base position a run uses (given, or the header's
// APPROX POSITION XYZ) is compared with a single-point solution of the base's own observations
// and refused more than limits::kMaxBaseSppOffset_m (100 m) away, naming both (plnav ls and the
// tightly coupled plnav fuse). A header that is itself wrong is caught the same way.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "exp/exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/gnss/base_position.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// Runs cmd with stdout and stderr into log; returns the exit status and the log's text.
std::pair<int, std::string> run_logged(const std::string& cmd, const fs::path& log) {
  const int rc = test::system_logged(cmd, log);
  return {rc, test::read_file(log)};
}

/// A copy of a RINEX observation file whose APPROX POSITION XYZ is `p` (same line, same widths).
void write_with_header_position(const fs::path& from, const fs::path& to,
                                const Eigen::Vector3d& p) {
  std::ifstream in(from);
  std::ofstream out(to);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("APPROX POSITION XYZ") != std::string::npos)
      line = fmt::format("{:14.4f}{:14.4f}{:14.4f}", p.x(), p.y(), p.z()) + std::string(18, ' ') +
             "APPROX POSITION XYZ";
    out << line << "\n";
  }
}

/// The surveyed base of the MatRTKLIB pair (base_position.txt, DATA.md).
Eigen::Vector3d matrtklib_base() {
  return ecef_from_llh({35.134707705, 136.977577939, 104.8538});
}

// The SPP itself against the independent surveyed position: within 10 m (an SPP with broadcast
// orbits and clocks, Klobuchar and Saastamoinen is metre-level: docs/ls.md gives 4.16 m 3D
// mean on the rover of the same pair; the median of 20 epochs is no worse).
TEST(BaseSpp, MatRtklibBaseSppIsNearTheSurveyedPosition) {
  PLNAV_DATA_OR_SKIP(data, "matrtklib_static_mosaic");
  const RinexObs base = read_rinex_obs((data / "base.obs").string());
  const NavData nav = read_rinex_nav((data / "base.nav").string());
  const EphemerisStore eph(nav);
  LsInputs in;
  in.ephemeris = &eph;
  in.klobuchar = nav.klobuchar;
  const BaseSpp spp = base_spp(base, in, LsRunOptions{});
  ASSERT_TRUE(spp.valid);
  EXPECT_EQ(spp.epochs_tried, 20);
  EXPECT_EQ(spp.epochs_used, 20);
  const double d_m = (spp.p_ecef_m - matrtklib_base()).norm();
  std::printf("MatRTKLIB base: SPP median of %d epochs %.2f m from the surveyed position\n",
              spp.epochs_used, d_m);
  EXPECT_LT(d_m, 10.0);
}

TEST(BaseSpp, LsRefusesAGivenBaseFarFromItsSpp) {
  PLNAV_CLI_OR_SKIP();
  PLNAV_DATA_OR_SKIP(data, "matrtklib_static_mosaic");
  const fs::path dir = test::temp_dir("base_spp_ls");
  const std::string ls =
      fmt::format("{} ls --rover {} --base {} --nav {} --out {} ", test::plnav_cli_path(),
                  (data / "rover.obs").string(), (data / "base.obs").string(),
                  (data / "base.nav").string(), (dir / "a.csv").string());
  const EnuFrame f(matrtklib_base());
  // 300 m east: within the header check's 1 km, beyond the SPP's 100 m.
  const Eigen::Vector3d far = f.ecef_from_enu(Eigen::Vector3d(300.0, 0.0, 0.0));
  const auto [rc, m] = run_logged(
      ls + fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", far.x(), far.y(), far.z()), dir / "log");
  EXPECT_NE(rc, 0) << m;
  EXPECT_NE(m.find("--base-xyz: the base position"), std::string::npos) << m;
  EXPECT_NE(m.find("single-point solution (SPP)"), std::string::npos) << m;
  EXPECT_NE(m.find("35.13470"), std::string::npos) << m;  // the SPP's latitude
  EXPECT_FALSE(fs::exists(dir / "a.csv"));
  // The surveyed position passes and the note gives its distance.
  const Eigen::Vector3d b = matrtklib_base();
  const auto [rc2, m2] = run_logged(
      ls + fmt::format("--base-xyz {:.4f},{:.4f},{:.4f}", b.x(), b.y(), b.z()), dir / "log2");
  EXPECT_EQ(rc2, 0) << m2;
  EXPECT_NE(m2.find("plnav ls: base position"), std::string::npos) << m2;
  EXPECT_NE(m2.find("m from an SPP of the base's observations (median of 20 epochs"),
            std::string::npos)
      << m2;
}

// A wrong APPROX POSITION XYZ, 500 m (and 866 km) off, used because no position is given:
// before, only the generic "using the header" warning; now refused at the header's line.
TEST(BaseSpp, LsRefusesAWrongHeaderPosition) {
  PLNAV_CLI_OR_SKIP();
  PLNAV_DATA_OR_SKIP(data, "matrtklib_static_mosaic");
  const fs::path dir = test::temp_dir("base_spp_header");
  const EnuFrame f(matrtklib_base());
  for (const Eigen::Vector3d& enu :
       {Eigen::Vector3d(0.0, 500.0, 0.0), Eigen::Vector3d(0.0, 866e3, 0.0)}) {
    const fs::path base = dir / "base_wrong_header.obs";
    write_with_header_position(data / "base.obs", base, f.ecef_from_enu(enu));
    const auto [rc, m] =
        run_logged(fmt::format("{} ls --rover {} --base {} --nav {} --out {}",
                               test::plnav_cli_path(), (data / "rover.obs").string(), base.string(),
                               (data / "base.nav").string(), (dir / "a.csv").string()),
                   dir / "log");
    EXPECT_NE(rc, 0) << m;
    EXPECT_NE(m.find(base.string() + ":8: APPROX POSITION XYZ: the base position"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("single-point solution (SPP)"), std::string::npos) << m;
  }
}

// The tightly coupled plnav fuse on the simulated default: a gnss.base_llh_deg_m 300 m from the
// true base, and a base file whose header is 500 m off.
TEST(BaseSpp, FuseTightRefusesABaseFarFromItsSpp) {
  PLNAV_CLI_OR_SKIP();
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("base_spp_fuse");
  const RinexObs base = read_rinex_obs((data / "base.obs").string());
  ASSERT_TRUE(base.header.has_approx_position);
  const EnuFrame f(base.header.approx_position_ecef_m);
  const Llh far = llh_from_ecef(f.ecef_from_enu(Eigen::Vector3d(0.0, 300.0, 0.0)));
  const auto yaml = [&](const fs::path& base_file, const std::string& extra) {
    return fmt::format(
        "imu: {{file: {0}/imu.csv}}\n"
        "lever_arm_frd_m: [0, 0, -0.1249]\n"
        "coupling: tight\n"
        "gnss:\n"
        "  rover: {0}/rover.obs\n"
        "  base: {1}\n"
        "  nav: {0}/brdc0010.22n\n"
        "{2}",
        data.string(), base_file.string(), extra);
  };
  test::write_file(
      dir / "run.yaml",
      yaml(data / "base.obs", fmt::format("  base_llh_deg_m: [{:.9f}, {:.9f}, {:.3f}]\n",
                                          far.lat_deg, far.lon_deg, far.h_m)));
  const std::string fuse = fmt::format("{} fuse --config {} --out {}", test::plnav_cli_path(),
                                       (dir / "run.yaml").string(), (dir / "out.csv").string());
  const auto [rc, m] = run_logged(fuse, dir / "log");
  EXPECT_NE(rc, 0) << m;
  EXPECT_NE(m.find((dir / "run.yaml").string() + ":8: gnss.base_llh_deg_m: the base position"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("single-point solution (SPP)"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "out.csv"));

  const fs::path wrong = dir / "base_wrong_header.obs";
  write_with_header_position(data / "base.obs", wrong,
                             f.ecef_from_enu(Eigen::Vector3d(500.0, 0.0, 0.0)));
  test::write_file(dir / "run.yaml", yaml(wrong, ""));
  const long line = rinex_header_line(wrong.string(), "APPROX POSITION XYZ");
  ASSERT_GT(line, 0);
  const auto [rc2, m2] = run_logged(fuse, dir / "log2");
  EXPECT_NE(rc2, 0) << m2;
  EXPECT_NE(m2.find(fmt::format("{}:{}: APPROX POSITION XYZ", wrong.string(), line)),
            std::string::npos)
      << m2;
  EXPECT_FALSE(fs::exists(dir / "out.csv"));

  // The simulated base's own header passes (the simulator writes the true position there).
  test::write_file(dir / "run.yaml", yaml(data / "base.obs", ""));
  const auto [rc3, m3] = run_logged(fuse, dir / "log3");
  EXPECT_EQ(rc3, 0) << m3;
  EXPECT_NE(m3.find("plnav fuse: base position"), std::string::npos) << m3;
}

// plnav run: the experiment's 'base' 300 m from the simulated base (within the header check's
// 1 km) is refused at the base value's line; the emitted experiment itself loads.
TEST(BaseSpp, ExperimentRefusesABaseFarFromItsSpp) {
  const fs::path data = test::simulated_default();
  std::string text = test::emitted();
  const size_t at = text.find("base:\n  ecef_m:");
  ASSERT_NE(at, std::string::npos) << text;
  const size_t end = text.find('\n', at);  // end of the 'base:' line
  const RinexObs base = read_rinex_obs((data / "base.obs").string());
  const EnuFrame f(base.header.approx_position_ecef_m);
  const Eigen::Vector3d far = f.ecef_from_enu(Eigen::Vector3d(300.0, 0.0, 0.0));
  text = text.substr(0, end + 1) +
         fmt::format("  ecef_m: [{:.4f}, {:.4f}, {:.4f}]\n", far[0], far[1], far[2]) +
         text.substr(text.find('\n', end + 1) + 1);
  const fs::path file = data / "base_spp_far.yaml";  // relative paths: next to the data
  test::write_file(file, text);
  const long line = test::line_of(text, fmt::format("  ecef_m: [{:.4f}", far[0]));
  try {
    (void)exp::load_recording(exp::load_experiment(file.string()));
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.file(), file.string());
    EXPECT_EQ(ex.line(), line) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("single-point solution (SPP)"), std::string::npos)
        << ex.what();
  }
  fs::remove(file);
  EXPECT_NO_THROW(
      (void)exp::load_recording(exp::load_experiment((data / "experiment.yaml").string())));
}

}  // namespace
}  // namespace plnav
