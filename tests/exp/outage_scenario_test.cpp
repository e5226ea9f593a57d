// Issue 4: a scenario with a 10 s total GNSS outage. The shipped default with an `outages` entry
// in the middle of the drive is simulated by the simulator (no rover epochs in the gap; IMU,
// base and truth run on) and run through the experiment runner: FGO reports every epoch of the
// gap, LS none, and the FGO error in the gap is reported and bounded.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/exp/runner.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

constexpr double kGapStart_s = 40.0;  // after the start of the evaluated drive (80 s long)
constexpr double kGapLength_s = 10.0;

/// Dead-reckoning growth over the gap (m) from the automotive preset (docs/imu.md), taken
/// unestimated and from one end only (the smoother ties both ends, which roughly quarters it):
/// turn-on accel bias 5 mg over T = 10 s gives 0.5 b T^2 = 2.45 m; the 50 deg/h gyro turn-on
/// bias tilts the platform by w t, coupling g into the horizontal: g w T^3 / 6 = 0.40 m;
/// velocity random walk 0.1 m/s/sqrt(h) adds ~0.03 m (1 sigma) -- 0.15 m of margin for that.
double dead_reckoning_bound_m() {
  const double T = kGapLength_s, g = 9.81;
  const double b_a = 5e-3 * g;                    // m/s^2
  const double w_g = 50.0 / 3600.0 * M_PI / 180;  // rad/s
  return 0.5 * b_a * T * T + g * w_g * T * T * T / 6.0 + 0.15;
}

fs::path simulated_outage_scenario() {
  const fs::path dir = test::temp_dir("exp_outage_scenario");
  const fs::path example = test::default_scenario().parent_path();
  std::string yaml = test::read_file(test::default_scenario());
  yaml = test::replace_once(yaml, "nav_file: brdc0010.22n",
                            "nav_file: " + (example / "brdc0010.22n").string());
  yaml +=
      fmt::format("\noutages:\n  - {{start_s: {}, duration_s: {}}}\n", kGapStart_s, kGapLength_s);
  test::write_file(dir / "scenario.yaml", yaml);
  return dir;
}

TEST(OutageScenario, FgoBridgesTheGapLsDoesNot) {
  const fs::path dir = simulated_outage_scenario();
  const exp::Experiment e = exp::simulate_experiment((dir / "scenario.yaml").string(), std::nullopt,
                                                     (dir / "sim").string());
  const exp::LoadedRecording rec = exp::load_recording(e);
  const exp::SeedRun run = exp::run_experiment(e, rec);

  // The gap in receiver tags: the evaluation starts at the settling end (first rover epoch +
  // start_s); 1 Hz epochs at gap_from, ..., gap_from + 9 s are missing from the rover file.
  const GpsTime gap_from = run.window_start + kGapStart_s, gap_to = gap_from + kGapLength_s;
  auto in_gap = [&](const GpsTime& t) { return t >= gap_from - 1e-3 && t < gap_to - 1e-3; };
  EXPECT_EQ(std::count_if(rec.rover.epochs.begin(), rec.rover.epochs.end(),
                          [&](const ObsEpoch& ep) { return in_gap(ep.time); }),
            0);
  EXPECT_EQ(std::count_if(rec.truth.begin(), rec.truth.end(),
                          [&](const TruthPoint& p) { return in_gap(p.time); }),
            10);

  const double dr_m = dead_reckoning_bound_m();
  ASSERT_FALSE(run.configurations.empty());
  for (const exp::ConfigurationRun& r : run.configurations) {
    SCOPED_TRACE(r.config.name);
    ASSERT_FALSE(r.lc.traj.empty()) << "FGO did not run";
    const long ls_in_gap = std::count_if(r.ls_traj.begin(), r.ls_traj.end(),
                                         [&](const TrajectoryPoint& p) { return in_gap(p.time); });
    const long fgo_in_gap = std::count_if(r.lc.traj.begin(), r.lc.traj.end(),
                                          [&](const TrajectoryPoint& p) { return in_gap(p.time); });
    EXPECT_EQ(ls_in_gap, 0);
    EXPECT_EQ(fgo_in_gap, 10);
    // fgo_gap counts every evaluated FGO epoch without an LS position: the 10 of the outage plus
    // any epoch the LS could not solve elsewhere.
    EXPECT_GE(r.lc.gap.epochs, 10);
    ASSERT_TRUE(std::isfinite(r.lc.gap.mae_3d_m));
    ASSERT_TRUE(std::isfinite(r.lc.gap.max_3d_m));
    EXPECT_GT(r.lc.gap.max_3d_m, 0.0);
    // The bridge starts and ends at FGO states whose error is at most the FGO error with GNSS
    // (its max over the evaluated epochs); between them the error can grow by at most the
    // dead-reckoning bound. More means the inertial bridge failed.
    const double bound_m = r.lc.metrics.max_3d_m + dr_m;
    EXPECT_LT(r.lc.gap.max_3d_m, bound_m);
    std::cout << fmt::format(
        "{}: FGO in the gap ({} epochs): mean 3D {:.2f} m, max 3D {:.2f} m, max 2D {:.2f} m; "
        "FGO with GNSS max 3D {:.2f} m; bound {:.2f} m\n",
        r.config.name, r.lc.gap.epochs, r.lc.gap.mae_3d_m, r.lc.gap.max_3d_m, r.lc.gap.max_2d_m,
        r.lc.metrics.max_3d_m, bound_m);
  }
}

}  // namespace
}  // namespace plnav
