// `plnav fuse` with `coupling: tight` on the shipped default's simulated files: the run file's
// gnss section instead of a positions file, batch and fixed lag, checked against the truth;
// bad run files fail with the file and line.
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_runs.hpp"
#include "exp_fixture.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"
#include "tc_run_file.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

std::string tight_run_file(const fs::path& data, const std::string& extra) {
  return test::tc_default_run_file(data, "", "  pl_sigma_m: 1.8\n" + extra);
}

/// Mean 3D antenna error of the fused output against the truth, after the settling (s).
double mean_error_m(const fs::path& out, const fs::path& truth_file, double skip_s) {
  const std::vector<TrajectoryPoint> est = read_trajectory(out.string());
  const std::vector<TruthPoint> truth = read_truth_csv(truth_file.string());
  double sum = 0;
  long n = 0;
  const double t0 = truth.front().time.seconds() + skip_s;
  for (const TrajectoryPoint& p : est) {
    if (p.time.seconds() < t0) continue;
    for (const TruthPoint& t : truth)
      if (std::abs(t.time - p.time) < 1e-3) {
        sum += (t.p_ant_ecef_m - p.p_ecef_m).norm();
        ++n;
      }
  }
  return n ? sum / n : 1e9;
}

TEST(FuseTight, BatchAndFixedLagFromRinex) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_fuse_tight");
  for (const std::string mode : {"batch", "fixed-lag"}) {
    ASSERT_EQ(test::fuse_in(dir, tight_run_file(data, ""), "--mode " + mode), 0)
        << test::read_file(dir / "stderr.txt");
    const std::string log = test::read_file(dir / "stderr.txt");
    EXPECT_NE(log.find("coupling: tight"), std::string::npos) << log;
    EXPECT_NE(log.find("single-differenced pseudoranges"), std::string::npos) << log;
    const double err = mean_error_m(dir / "out.csv", data / "truth.csv", 30.0);
    std::printf("plnav fuse tight %s (GPS+2PL, auto init): mean 3D error %.2f m\n", mode.c_str(),
                err);
    // plnav run's TC row for GPS+2PL on the same seed 1 of the u-blox-class default is 3.54 m
    // (auto start; LS 6.67 m); measured here 3.59 m batch, 3.59 m fixed lag. Bound 4.0 m: the
    // measurement + 11 %, still far below LS.
    EXPECT_LT(err, 4.0) << mode;
  }
}

// Issue 21: no gnss.base is the undifferenced tight coupling (it was refused), GPS only here:
// the PL clock states are the smoothers' (RowBias::kPlClock).
TEST(FuseTight, WithoutABaseRunsUndifferenced) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_fuse_tight_ud");
  std::string yaml = tight_run_file(data, "");
  yaml = test::replace_once(yaml, "  base: " + (data / "base.obs").string() + "\n", "");
  yaml = test::replace_once(yaml, "pls: [PL01, PL02]", "pls: none");
  ASSERT_EQ(test::fuse_in(dir, yaml), 0) << test::read_file(dir / "stderr.txt");
  const std::string log = test::read_file(dir / "stderr.txt");
  EXPECT_NE(log.find("undifferenced pseudoranges"), std::string::npos) << log;
  EXPECT_EQ(log.find("an SPP of the base's observations"), std::string::npos)
      << log;  // no base check
  const double err = mean_error_m(dir / "out.csv", data / "truth.csv", 30.0);
  std::printf(
      "plnav fuse tight undifferenced (GPS, 4 satellites, auto init): mean 3D error %.2f m\n", err);
  // Bound: the metres of an SPP (broadcast clocks, Klobuchar, u-blox code noise, 4
  // satellites); a clock or bias wiring error gives tens of metres or more.
  EXPECT_LT(err, 10.0);
}

TEST(FuseTight, BadRunFilesNameTheProblem) {
  const fs::path data = test::simulated_default();
  const fs::path dir = test::temp_dir("exp_fuse_tight_bad");
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {tight_run_file(data, "tight: {clock_white_frequency_m_sqrt_s: 0}\n"),
       "run.yaml:13: tight.clock_white_frequency_m_sqrt_s: must be in [1e-15, 1000]"},
      {tight_run_file(data, "tight: {clock_random_walk_frequency_m_s_sqrt_s: -1}\n"),
       "clock_random_walk_frequency_m_s_sqrt_s: must be in [1e-15, 1000]"},
      {tight_run_file(data, "tight: {clock_drift: 1}\n"), "unknown key 'clock_drift' in tight"},
      {test::replace_once(tight_run_file(data, ""), "pls: [PL01, PL02]", "pls: [PL01, PL09]"),
       "PL09"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(test::fuse_in(dir, c.yaml), 0) << c.expect;
    const std::string err = test::read_file(dir / "stderr.txt");
    EXPECT_NE(err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in\n" << err;
  }
}

}  // namespace
}  // namespace plnav
