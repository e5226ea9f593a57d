// plnav evaluate's velocity error on the real walk (the loose coupling on 4 Hz RTK fixes against
// the RTK velocities of the same .pos), the velocity score of plnav fuse's withheld fixes, and
// the receiver clock plot of a tightly coupled run (written for TC, not for LC).
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "exp_fixture.hpp"
#include "tc_run_file.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

int plnav_cli(const std::string& args, const fs::path& dir, const std::string& log) {
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  return std::system(fmt::format("{} {} > {} 2> {}", exe.string(), args,
                                 (dir / (log + ".out")).string(), (dir / (log + ".err")).string())
                         .c_str());
}

/// The first "<what> RMS X m/s" figure after `after` in text; NaN when absent.
double figure_after(const std::string& text, const std::string& after, const std::string& what) {
  const size_t at = text.find(after);
  if (at == std::string::npos) return std::nan("");
  std::smatch m;
  const std::string rest = text.substr(at);
  if (!std::regex_search(rest, m, std::regex(what + " RMS ([0-9.]+) m/s"))) return std::nan("");
  return std::stod(m[1].str());
}

TEST(VelocityCli, WalkLooseCouplingAgainstRtkVelocities) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("exp_velocity_walk");
  const fs::path run = fs::path(PLNAV_SOURCE_DIR) / "examples" / "walk" / "run.yaml";
  ASSERT_EQ(
      plnav_cli(fmt::format("fuse --config {} --out {}", run.string(), (dir / "walk.csv").string()),
                dir, "fuse"),
      0)
      << test::read_file(dir / "fuse.err");
  const std::string fuse = test::read_file(dir / "fuse.err");
  const fs::path pos = data / "gnss_1730_sf.pos";
  ASSERT_EQ(plnav_cli(fmt::format("evaluate --truth {} --est {} --json {} --svg-dir {}",
                                  pos.string(), (dir / "walk.csv").string(),
                                  (dir / "r.json").string(), (dir / "svg").string()),
                      dir, "eval"),
            0)
      << test::read_file(dir / "eval.err");
  const std::string err = test::read_file(dir / "eval.err");
  const std::string out = test::read_file(dir / "eval.out");
  const double h_rms = figure_after(err, "velocity error (ENU)", "horizontal");
  const double d3_rms = figure_after(err, "velocity error (ENU)", "3D");
  const double held_rms = figure_after(fuse, "withheld epochs:", "horizontal");
  std::printf(
      "walk LC vs RTK velocities: horizontal RMS %.4f m/s, 3D RMS %.4f m/s; withheld "
      "fixes: horizontal RMS %.4f m/s\n",
      h_rms, d3_rms, held_rms);
  // Bound. The reference is the RTK .pos's own velocity, which is far noisier than its
  // positions while walking: against the central difference of its own 4 Hz positions it
  // scatters by 0.137 m/s RMS (0.014 m/s in the static first 12 s), the F9P walking Doppler
  // noise of DESIGN.md 4c (0.15-0.19 m/s). The fused velocity is within 0.080 m/s of those
  // position differences, so the figure below is mostly the reference's noise. Measured
  // (docs/evaluate.md "Velocity error"): horizontal 0.147 m/s, 3D 0.175 m/s over 446 epochs,
  // 0.122 m/s horizontal on the 120 withheld fixes. Bounds: about the measurement + 35 %
  // (0.20, 0.24, 0.17 m/s); a frame error (vn/ve swapped) gives ~1 m/s at the walk's
  // 1.2-1.8 m/s and fails them.
  EXPECT_LT(h_rms, 0.20) << err;
  EXPECT_LT(d3_rms, 0.24) << err;
  EXPECT_LT(held_rms, 0.17) << fuse;
  EXPECT_NE(out.find("velocity error (estimate - reference, ENU, m/s)"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(test::read_file(dir / "r.json"));
  EXPECT_NEAR(j["configurations"][0]["fgo"]["v_rmse_2d_m_s"].get<double>(), h_rms, 5e-4);
  // A loose run has no clock: no clock plot.
  EXPECT_TRUE(fs::exists(dir / "svg" / "error_2d.svg"));
  EXPECT_FALSE(fs::exists(dir / "svg" / "clock_walk_fgo.svg"));
  // The same .pos without its velocity columns (titles and fields cut after ratio): as the
  // reference, no velocity line, no velocity table and no error; as the estimate, a note.
  std::string cut;
  {
    std::istringstream in(test::read_file(pos));
    for (std::string l; std::getline(in, l);) {
      if (l[0] == '%') {
        cut += l.substr(0, l.find(" vn(m/s)")) + "\n";
        continue;
      }
      std::istringstream f(l);
      std::string w, line;
      for (int k = 0; k < 15 && f >> w; ++k)
        line += (k ? " " : "") + w;
      cut += line + "\n";
    }
  }
  test::write_file(dir / "no_vel.pos", cut);
  ASSERT_EQ(plnav_cli(fmt::format("evaluate --truth {} --est {}", (dir / "no_vel.pos").string(),
                                  (dir / "walk.csv").string()),
                      dir, "novel_ref"),
            0)
      << test::read_file(dir / "novel_ref.err");
  EXPECT_EQ(test::read_file(dir / "novel_ref.err").find("velocity error"), std::string::npos);
  EXPECT_EQ(test::read_file(dir / "novel_ref.out").find("velocity error"), std::string::npos);
  ASSERT_EQ(plnav_cli(fmt::format("evaluate --truth {} --est {}", pos.string(),
                                  (dir / "no_vel.pos").string()),
                      dir, "novel_est"),
            0);
  EXPECT_NE(test::read_file(dir / "novel_est.err")
                .find("no velocity error: the estimate has no velocities"),
            std::string::npos)
      << test::read_file(dir / "novel_est.err");
  // The RTK .pos against itself: zero velocity error (the reader and the metric agree).
  ASSERT_EQ(plnav_cli(fmt::format("evaluate --truth {0} --est {0}", pos.string()), dir, "self"), 0);
  EXPECT_NEAR(figure_after(test::read_file(dir / "self.err"), "velocity error", "horizontal"), 0.0,
              1e-12);
}

TEST(ClockPlotCli, WrittenForTightNotForLoose) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_clock_plot");
  const std::string yaml = test::tc_default_run_file(data, "", "  pl_sigma_m: 1.8\n");
  test::write_file(dir / "run.yaml", yaml);
  ASSERT_EQ(plnav_cli(fmt::format("fuse --config {} --out {}", (dir / "run.yaml").string(),
                                  (dir / "tc.csv").string()),
                      dir, "fuse"),
            0)
      << test::read_file(dir / "fuse.err");
  ASSERT_EQ(plnav_cli(fmt::format("evaluate --truth {} --est {} --svg-dir {}",
                                  (data / "truth.csv").string(), (dir / "tc.csv").string(),
                                  (dir / "svg").string()),
                      dir, "eval"),
            0)
      << test::read_file(dir / "eval.err");
  const std::string svg = test::read_file(dir / "svg" / "clock_tc_fgo.svg");
  EXPECT_NE(svg.find("clock drift (m/s)"), std::string::npos);
  EXPECT_NE(svg.find("clock (m)"), std::string::npos);
  EXPECT_NE(svg.find("data-label=\"clock_drift_m_s\""), std::string::npos);
  // The simulated truth has velocities: the TC run's velocity error is reported too.
  EXPECT_NE(test::read_file(dir / "eval.err").find("velocity error (ENU)"), std::string::npos);
}

}  // namespace
}  // namespace plnav
