// Issue 18 acceptance: the simulator's own u-blox-class clock jumps (examples/clock_jumps: a
// rover jump in the open lot, a base jump while the rover is in the canyon), not injected ones.
// The TC batch and fixed lag run through every jump with no error spike above 2x their error
// elsewhere and count the jumps; with tight.clock_jumps off the jumps are trust warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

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

struct ExampleRun {
  fgo::TightResult batch, fl;
  exp::TcInputCounts counts;
};

/// Per-node 3D antenna errors (m) at the truth epochs after from_s (continuous GPS s).
std::vector<std::pair<double, double>> node_errors(const std::vector<fgo::NavState>& states,
                                                   const exp::LoadedRecording& rec,
                                                   const Eigen::Vector3d& lever, double from_s) {
  std::vector<std::pair<double, double>> out;
  size_t j = 0;
  for (const fgo::NavState& s : states) {
    if (s.t_s < from_s) continue;
    while (j + 1 < rec.truth.size() && rec.truth[j + 1].time.seconds() <= s.t_s + 1e-3)
      ++j;
    if (std::abs(rec.truth[j].time.seconds() - s.t_s) > 1e-3) continue;
    out.emplace_back(s.t_s, (fgo::antenna_position(s, lever) - rec.truth[j].p_ant_ecef_m).norm());
  }
  return out;
}

ExampleRun run_example_tc(const exp::Experiment& e, const exp::LoadedRecording& rec,
                          fgo::ClockJumps mode) {
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = false;
  lo.selection.pls = {"PL01", "PL02"};
  lo.keep_rows = true;
  const LsInputs in = exp::ls_inputs(rec);
  const LsRun ls = run_least_squares(in, lo);
  fgo::TightOptions tight = e.fgo.tight;
  tight.clock_jumps = mode;
  ExampleRun r;
  const std::vector<fgo::GnssEpoch> epochs = exp::tc_epochs(ls, in, lo, tight, &r.counts);
  const TruthPoint& t0 = rec.truth.front();
  fgo::NavState init;
  init.t_s = t0.time.seconds();
  init.p_ecef_m = t0.p_imu_ecef_m;
  init.v_ecef_m_s = t0.v_imu_ecef_m_s;
  init.q_eb = fgo::q_eb_from_rpy(t0.rpy_deg, t0.p_imu_ecef_m);
  r.batch = fgo::run_batch_tight(rec.imu, epochs, init, e.fgo.options, tight);
  r.fl = fgo::run_fixed_lag_tight(rec.imu, epochs, init, e.fgo.options, tight);
  return r;
}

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
  const double from = rec.rover.epochs.front().time.seconds() + e.evaluation.start_s;
  const ExampleRun r = run_example_tc(e, rec, fgo::ClockJumps::kRepair);
  ASSERT_EQ(r.counts.clock_jumps.size(), truth.size());
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(r.counts.clock_jumps[k].t_s, truth[k].first, 1e-3);
    EXPECT_EQ(r.counts.clock_jumps[k].step_ms, truth[k].second);
  }
  for (const fgo::TightResult* res : {&r.batch, &r.fl}) {
    const bool batch = res == &r.batch;
    EXPECT_EQ(res->clock_jumps_repaired, 2);
    EXPECT_NE(exp::clock_jump_summary(*res).find("2 repaired"), std::string::npos)
        << exp::clock_jump_summary(*res);
    const auto err = node_errors(res->smoother.states, rec, e.fgo.options.lever_arm_frd_m, from);
    // "Near a jump": from 2 s before to 10 s after it (the fixed lag's 10-node window has
    // passed the jump by then); "elsewhere": every other evaluated node.
    double near = 0, elsewhere = 0, sum = 0;
    for (const auto& [t, m] : err) {
      const bool is_near = std::any_of(truth.begin(), truth.end(), [t = t](const auto& j) {
        return t >= j.first - 2.0 && t < j.first + 10.0;
      });
      (is_near ? near : elsewhere) = std::max(is_near ? near : elsewhere, m);
      sum += m;
    }
    ASSERT_FALSE(err.empty());
    std::printf(
        "[ clock jump example ] %-9s 3D MAE %.3f m, max near the jumps %.3f m, "
        "elsewhere %.3f m\n",
        batch ? "batch" : "fixed lag", sum / double(err.size()), near, elsewhere);
    EXPECT_LE(near, 2.0 * elsewhere) << (batch ? "batch" : "fixed lag");
  }
  // Repair off: both jumps still found, each a trust warning in batch and fixed lag.
  const ExampleRun off = run_example_tc(e, rec, fgo::ClockJumps::kOff);
  for (const fgo::TightResult* res : {&off.batch, &off.fl}) {
    EXPECT_EQ(res->clock_jumps_unrepaired, 2);
    EXPECT_GE(res->smoother.report.trust_warnings, 2);
  }
}

}  // namespace
}  // namespace plnav
