// The fixed-lag consistency check (docs/fgo.md "Warnings": the window's normalised chi-square
// per update, and the jump of the newest node beyond the IMU's reach) raises no false alarm on
// clean runs: the shipped default over three seeds and the garage example (its canyon
// stretches and outages), LC and TC fixed lag, GPS-only and GPS+2PL, truth start as plnav run.
// In tests/slow: sixteen smoother runs, 20 s under the sanitizers.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "exp/exp_fixture.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/simulate_experiment.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav {
namespace {

TEST(FixedLagCheck, NoFalseAlarmOnTheDefaultOverSeedsAndTheGarage) {
  const std::string garage =
      (std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml")
          .string();
  const std::vector<std::pair<std::string, uint64_t>> runs = {
      {test::default_scenario().string(), 1},
      {test::default_scenario().string(), 2},
      {test::default_scenario().string(), 3},
      {garage, 1}};
  for (const auto& [scenario, seed] : runs) {
    const exp::Experiment e =
        exp::simulate_experiment(scenario, seed,
                                 test::temp_dir("exp_fl_check_" + std::to_string(seed) +
                                                (scenario == garage ? "_garage" : ""))
                                     .string());
    const exp::LoadedRecording rec = exp::load_recording(e);
    const fgo::NavState init = exp::truth_nav_state(rec.truth.front());
    for (const bool pls : {false, true}) {
      LsRunOptions lo = e.ls;
      lo.selection.all_pls = false;
      lo.selection.pls =
          pls ? std::vector<std::string>{"PL01", "PL02"} : std::vector<std::string>{};
      lo.keep_rows = true;
      const LsInputs in = exp::ls_inputs(rec);
      const LsRun ls = run_least_squares(in, lo);
      const auto fixes = exp::ls_fixes(ls, e.chi2_flagged);
      const fgo::SmootherResult lc = fgo::run_fixed_lag(rec.imu, fixes, init, e.fgo.options);
      const fgo::TightResult tc = fgo::run_fixed_lag_tight(
          rec.imu, exp::tc_epochs(ls, in, lo, e.fgo.tight), init, e.fgo.options, e.fgo.tight);
      for (const fgo::SmootherReport* r : {&lc.report, &tc.smoother.report}) {
        const char* what = r == &lc.report ? "LC" : "TC";
        std::printf(
            "[ fixed-lag check ] %s seed %lu %-7s %s: window chi2 median %.3f, max %.3f, "
            "%ld updates above the limit (longest run %ld); largest move %.3g sigma\n",
            scenario == garage ? "garage" : "default", static_cast<unsigned long>(seed),
            pls ? "GPS+2PL" : "GPS", what, r->window_chi2_median, r->window_chi2_max,
            r->window_chi2_above, r->window_chi2_longest_run, r->window_jump_max_sigma);
        EXPECT_EQ(r->window_inconsistent, 0) << scenario << " seed " << seed << " " << what;
        EXPECT_EQ(r->window_jumps, 0) << scenario << " seed " << seed << " " << what;
        EXPECT_GT(r->window_chi2_median, 0.0);  // the check ran
      }
    }
  }
}

}  // namespace
}  // namespace plnav
