// Issue 18 acceptance: the simulator's own u-blox-class clock jumps (examples/clock_jumps: a
// rover jump in the open lot, a base jump while the rover is in the canyon), not injected ones.
// The TC batch and fixed lag run through every jump with no error spike above 2x their error
// elsewhere and count the jumps; with tight.clock_jumps off the jumps are trust warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "clock_jump_run.hpp"
#include "exp_fixture.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

using test_jumps::run_tc;

TEST(ClockJumpExample, SimulatedUbloxJumpsOnRoverAndBaseAreRepaired) {
  const fs::path scenario =
      fs::path(PLNAV_SOURCE_DIR) / "examples" / "clock_jumps" / "scenario.yaml";
  const fs::path dir = test::temp_dir("exp_clock_jump_example");
  const sim::Scenario sc = sim::load_scenario(scenario.string());
  const sim::Simulation s = sim::simulate(sc);
  sim::write_simulation(sc, s, dir.string());
  // The truth: one jump per receiver (the example's README table).
  ASSERT_EQ(s.rover.clock_jumps.size(), 1u);
  ASSERT_EQ(s.base.clock_jumps.size(), 1u);
  // Single differences rover - base: a rover step enters with its sign, a base step reversed.
  std::vector<std::pair<double, int>> truth = {
      {s.rover.clock_jumps[0].tag.seconds(),
       static_cast<int>(std::lround(s.rover.clock_jumps[0].step_m / 299792.458))},
      {s.base.clock_jumps[0].tag.seconds(),
       -static_cast<int>(std::lround(s.base.clock_jumps[0].step_m / 299792.458))}};
  std::sort(truth.begin(), truth.end());

  const exp::Experiment e = exp::load_experiment((dir / "experiment.yaml").string());
  const exp::LoadedRecording rec = exp::load_recording(e);
  const test_jumps::TcRun r = run_tc(e, rec, fgo::ClockJumps::kRepair);
  ASSERT_EQ(r.counts.clock_jumps.size(), truth.size());
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(r.counts.clock_jumps[k].t_s, truth[k].first, 1e-3);
    EXPECT_EQ(r.counts.clock_jumps[k].step_ms, truth[k].second);
  }
  for (const fgo::TightResult* res : {&r.batch, &r.fl}) {
    const bool batch = res == &r.batch;
    const test_jumps::Errors& errs = batch ? r.batch_err : r.fl_err;
    EXPECT_EQ(res->clock_jumps_repaired, 2);
    EXPECT_NE(exp::clock_jump_summary(*res).find("2 repaired"), std::string::npos)
        << exp::clock_jump_summary(*res);
    // "Near a jump": from 2 s before to 10 s after it (the fixed lag's 10-node window has
    // passed the jump by then); "elsewhere": every other evaluated node.
    double near = 0, elsewhere = 0, sum = 0;
    for (size_t k = 0; k < errs.t_s.size(); ++k) {
      const double t = errs.t_s[k], m = errs.err_m[k];
      const bool is_near = std::any_of(truth.begin(), truth.end(), [t](const auto& j) {
        return t >= j.first - 2.0 && t < j.first + 10.0;
      });
      (is_near ? near : elsewhere) = std::max(is_near ? near : elsewhere, m);
      sum += m;
    }
    ASSERT_FALSE(errs.t_s.empty());
    std::printf(
        "[ clock jump example ] %-9s 3D MAE %.3f m, max near the jumps %.3f m, "
        "elsewhere %.3f m\n",
        batch ? "batch" : "fixed lag", sum / double(errs.t_s.size()), near, elsewhere);
    EXPECT_LE(near, 2.0 * elsewhere) << (batch ? "batch" : "fixed lag");
  }
  // Repair off: both jumps still found, each a trust warning in batch and fixed lag.
  const test_jumps::TcRun off = run_tc(e, rec, fgo::ClockJumps::kOff);
  for (const fgo::TightResult* res : {&off.batch, &off.fl}) {
    EXPECT_EQ(res->clock_jumps_unrepaired, 2);
    EXPECT_GE(res->smoother.report.trust_warnings, 2);
  }
}

}  // namespace
}  // namespace plnav
