// Issue 18: millisecond receiver clock jumps injected into the simulated default's RINEX in
// memory (common/clock_jump_inject.hpp: +c·1 ms on every C1C of one receiver from an epoch on),
// through the TC measurement path (exp::tc_epochs) into the TC batch and fixed lag, against the
// same run without the jumps and the simulator's truth.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "clock_jump_run.hpp"
#include "common/clock_jump_inject.hpp"
#include "exp_fixture.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/simulate_experiment.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/init.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

using test_jumps::Errors;
using test_jumps::run_tc;
using test_jumps::TcRun;

struct Default {
  exp::Experiment e;
  double t_eval_s = 0;  // start of the evaluated drive (continuous GPS s)
  GpsTime t_eval;
  static const Default& get() {
    static const Default d = [] {
      Default x;
      x.e = exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
      const exp::LoadedRecording rec = exp::load_recording(x.e);
      x.t_eval = rec.rover.epochs.front().time + x.e.evaluation.start_s;
      x.t_eval_s = x.t_eval.seconds();
      return x;
    }();
    return d;
  }
  static const TcRun& clean() {
    static const TcRun r = [] {
      const exp::LoadedRecording rec = exp::load_recording(get().e);
      return run_tc(get().e, rec);
    }();
    return r;
  }
};

/// The run with jumps against the clean one: the detector found exactly `expect` (times, ms),
/// every jump repaired, no error spike near a jump above 2x the run's error elsewhere, and the
/// mean error as without jumps.
void expect_repaired(const std::string& what, const TcRun& j, const TcRun& clean,
                     const std::vector<std::pair<double, int>>& expect) {
  ASSERT_EQ(j.counts.clock_jumps.size(), expect.size()) << what;
  for (size_t k = 0; k < expect.size(); ++k) {
    EXPECT_NEAR(j.counts.clock_jumps[k].t_s, expect[k].first, 1e-3) << what;
    EXPECT_EQ(j.counts.clock_jumps[k].step_ms, expect[k].second) << what;
  }
  EXPECT_EQ(j.batch.clock_jumps_repaired, long(expect.size())) << what;
  EXPECT_EQ(j.fl.clock_jumps_repaired, long(expect.size())) << what;
  EXPECT_EQ(j.batch.smoother.report.trust_warnings, clean.batch.smoother.report.trust_warnings);
  EXPECT_EQ(j.fl.smoother.report.trust_warnings, clean.fl.smoother.report.trust_warnings);
  for (const auto* pair : {&j.batch_err, &j.fl_err}) {
    const bool batch = pair == &j.batch_err;
    const Errors& e = *pair;
    const Errors& c = batch ? clean.batch_err : clean.fl_err;
    double near_max = 0, elsewhere = 0;
    for (const auto& [t, ms] : expect) {
      near_max = std::max(near_max, e.max(t - 2.0, t + 10.0));
    }
    elsewhere = e.max(-1e300, 1e300);  // over all epochs ...
    {
      // ... except those near a jump
      double m = 0;
      for (size_t k = 0; k < e.t_s.size(); ++k) {
        bool near = false;
        for (const auto& [t, ms] : expect)
          near = near || (e.t_s[k] >= t - 2.0 && e.t_s[k] < t + 10.0);
        if (!near) m = std::max(m, e.err_m[k]);
      }
      elsewhere = m;
    }
    const double mean = e.mean(-1e300, 1e300), mean_clean = c.mean(-1e300, 1e300);
    std::printf(
        "[ clock jumps ] %-34s %-9s 3D MAE %.3f m (clean %.3f m), max near the jumps %.3f m, "
        "elsewhere %.3f m\n",
        what.c_str(), batch ? "batch" : "fixed lag", mean, mean_clean, near_max, elsewhere);
    EXPECT_LE(near_max, 2.0 * elsewhere) << what << (batch ? " batch" : " fixed lag");
    // Close to the run without jumps: the repaired single differences equal the clean ones to
    // rounding (tests/ls_real/clock_jumps_real_test.cpp); what differs is the satellite
    // positions, computed at a transmit time 1 ms off from the stepped pseudorange while the
    // injected time tags stay (|range rate| x 1 ms, up to 0.8 m per satellite, a bias of the
    // injection, not of the repair). Measured 0.03-0.12 m on the idealised receivers, 0.14-0.23
    // m (4-6 % of a 3.5-3.8 m clean error) on the u-blox-class default with its honest
    // estimator sigmas; bound 10 % of the clean error, at least 0.2 m.
    EXPECT_LE(std::abs(mean - mean_clean), std::max(0.2, 0.1 * mean_clean)) << what;
  }
}

TEST(ClockJumps, CleanDefaultHasNone) {
  const TcRun& c = Default::clean();
  EXPECT_TRUE(c.counts.clock_jumps.empty());
  EXPECT_EQ(c.batch.clock_jumps_repaired + c.batch.clock_resets, 0);
  EXPECT_EQ(c.fl.smoother.report.window_inconsistent, 0);
  EXPECT_EQ(exp::clock_jump_summary(c.batch), "clock jumps: none");
}

TEST(ClockJumps, RoverAndBaseJumpsAreRepaired) {
  const Default& d = Default::get();
  struct Case {
    std::string what;
    std::vector<std::tuple<bool, double, int>> inject;  // rover?, seconds after t_eval, ms
    std::vector<std::pair<double, int>> expect;         // SD steps
  };
  const std::vector<Case> cases = {
      {"rover +1 ms", {{true, 40.0, 1}}, {{40.0, 1}}},
      {"base +1 ms", {{false, 40.0, 1}}, {{40.0, -1}}},
      {"rover +1 ms, rover -1 ms", {{true, 25.0, 1}, {true, 60.0, -1}}, {{25.0, 1}, {60.0, -1}}},
  };
  const TcRun& clean = Default::clean();
  for (const Case& c : cases) {
    exp::LoadedRecording rec = exp::load_recording(d.e);
    for (const auto& [rover, at_s, ms] : c.inject)
      ASSERT_GT(test::inject_clock_jump(rover ? rec.rover : *rec.base, d.t_eval + at_s, ms), 0);
    std::vector<std::pair<double, int>> expect;
    for (const auto& [at_s, ms] : c.expect)
      expect.emplace_back(d.t_eval_s + at_s, ms);
    const TcRun j = run_tc(d.e, rec);
    expect_repaired(c.what, j, clean, expect);
    EXPECT_NE(exp::clock_jump_summary(j.batch).find(std::to_string(expect.size()) + " repaired"),
              std::string::npos)
        << exp::clock_jump_summary(j.batch);
  }
}

TEST(ClockJumps, JumpDuringARoverOutage) {
  // The rover records nothing for 8 s; its clock resets in the middle: the first epoch after
  // the outage carries the step (8 s of drift uncertainty: 80 m of budget).
  const Default& d = Default::get();
  auto with_outage = [&](bool jump) {
    exp::LoadedRecording rec = exp::load_recording(d.e);
    const GpsTime from = d.t_eval + 45.0, to = d.t_eval + 53.0;
    std::erase_if(rec.rover.epochs,
                  [&](const ObsEpoch& e) { return e.time >= from - 1e-3 && e.time < to - 1e-3; });
    if (jump) test::inject_clock_jump(rec.rover, d.t_eval + 49.0, 1);
    return run_tc(d.e, rec);
  };
  const TcRun clean = with_outage(false);
  EXPECT_TRUE(clean.counts.clock_jumps.empty());
  expect_repaired("rover +1 ms inside an 8 s outage", with_outage(true), clean,
                  {{d.t_eval_s + 53.0, 1}});
}

TEST(ClockJumps, NotRepairedWarnsAndTheFixedLagCheckFires) {
  const Default& d = Default::get();
  exp::LoadedRecording rec = exp::load_recording(d.e);
  test::inject_clock_jump(rec.rover, d.t_eval + 40.0, 1);
  const TcRun j = run_tc(d.e, rec, fgo::ClockJumps::kOff);
  ASSERT_EQ(j.counts.clock_jumps.size(), 1u);  // still detected
  for (const fgo::TightResult* r : {&j.batch, &j.fl}) {
    EXPECT_EQ(r->clock_jumps_unrepaired, 1);
    EXPECT_GE(r->smoother.report.trust_warnings, 1);
    EXPECT_NE(exp::clock_jump_summary(*r).find("1 NOT repaired"), std::string::npos);
  }
  // The fixed lag's own consistency check sees the divergence (without the jump warning).
  const fgo::SmootherReport& fl = j.fl.smoother.report;
  std::printf(
      "[ clock jumps ] not repaired: fixed-lag window chi2 max %.3g, %ld updates above "
      "the limit (longest run %ld); 3D MAE batch %.1f m, fixed lag %.1f m\n",
      fl.window_chi2_max, fl.window_chi2_above, fl.window_chi2_longest_run,
      j.batch_err.mean(-1e300, 1e300), j.fl_err.mean(-1e300, 1e300));
  EXPECT_GE(fl.window_inconsistent, 1);
}

TEST(ClockJumps, JumpInACanyonEpochWithTwoOrThreeSignals) {
  // The garage example (examples/parking_garage): stretches with 2-3 signals where LS has no
  // fix; the rover clock resets at the first such epoch of the drive. The detector's
  // approximate antenna is then the latest LS fix (100 m/s x its age of budget).
  exp::Experiment e = exp::simulate_experiment(
      (fs::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml").string(),
      std::nullopt, test::temp_dir("exp_jump_garage").string());
  exp::LoadedRecording rec = exp::load_recording(e);
  const double t_eval = rec.rover.epochs.front().time.seconds() + e.evaluation.start_s;
  const TcRun clean = run_tc(e, rec);
  EXPECT_TRUE(clean.counts.clock_jumps.empty());
  // No false alarm of the fixed-lag window check through the canyon stretches either.
  const fgo::SmootherReport& fl = clean.fl.smoother.report;
  std::printf("[ clock jumps ] garage clean fixed lag: window chi2 median %.3f, max %.3f\n",
              fl.window_chi2_median, fl.window_chi2_max);
  EXPECT_EQ(fl.window_inconsistent, 0);
  // The canyon epoch: fewer than 4 pseudoranges and no LS fix (the pseudoranges of the TC
  // nodes are those LS selected).
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = false;
  lo.selection.pls = {"PL01", "PL02"};
  lo.keep_rows = true;
  const LsRun ls = run_least_squares(exp::ls_inputs(rec), lo);
  const LsEpochResult* canyon = nullptr;
  for (const LsEpochResult& r : ls.epochs)
    if (r.time.seconds() > t_eval + 5.0 && r.rows.size() >= 2 && r.rows.size() <= 3 &&
        !has_position(r.status)) {
      canyon = &r;
      break;
    }
  ASSERT_NE(canyon, nullptr);
  std::printf("[ clock jumps ] canyon epoch %s: %zu signals\n", canyon->time.to_string(1).c_str(),
              canyon->rows.size());
  test::inject_clock_jump(rec.rover, canyon->time, 1);
  expect_repaired("rover +1 ms in a 2-3 signal epoch", run_tc(e, rec), clean,
                  {{canyon->time.seconds(), 1}});
}

TEST(ClockJumps, UndecidableAfterALongGapResetsTheClock) {
  // The rover records its first epoch, then nothing for 60 s: no drift is known yet, so 60 s x
  // 3000 m/s of budget exceeds half a jump and the step across the gap cannot be decided,
  // jump (+1 ms at 30 s) or not. The epoch after the gap resets the TC clock; both runs agree.
  const Default& d = Default::get();
  auto with_gap = [&](bool jump) {
    exp::LoadedRecording rec = exp::load_recording(d.e);
    const GpsTime t0 = rec.rover.epochs.front().time;
    std::erase_if(rec.rover.epochs,
                  [&](const ObsEpoch& e) { return e.time >= t0 + 0.5 && e.time < t0 + 60.5; });
    if (jump) test::inject_clock_jump(rec.rover, t0 + 30.0, 1);
    return std::make_pair(run_tc(d.e, rec), (t0 + 61.0).seconds());
  };
  const auto [plain, t_gap] = with_gap(false);
  const auto [jumped, t_gap2] = with_gap(true);
  for (const TcRun* r : {&plain, &jumped}) {
    ASSERT_EQ(r->counts.clock_jumps.size(), 1u);
    EXPECT_EQ(r->counts.clock_jumps[0].kind, ClockJumpKind::kUndecidable);
    EXPECT_NEAR(r->counts.clock_jumps[0].t_s, t_gap, 1e-3);
    EXPECT_EQ(r->batch.clock_resets, 1);
    EXPECT_EQ(r->fl.clock_resets, 1);
    EXPECT_NE(exp::clock_jump_summary(r->batch).find("1 undecidable (clock state reset)"),
              std::string::npos)
        << exp::clock_jump_summary(r->batch);
  }
  for (const bool batch : {true, false}) {
    const Errors& a = batch ? plain.batch_err : plain.fl_err;
    const Errors& b = batch ? jumped.batch_err : jumped.fl_err;
    const double ma = a.mean(t_gap, 1e300), mb = b.mean(t_gap, 1e300);
    std::printf(
        "[ clock jumps ] 60 s gap at the start, reset: %-9s 3D MAE after it %.3f m "
        "(without the jump %.3f m), max %.3f m\n",
        batch ? "batch" : "fixed lag", mb, ma, b.max(t_gap, 1e300));
    // The reset leaves the clock to the signals: the jump makes no difference but the
    // satellite-time bias of the injection (see expect_repaired). u-blox-class default:
    // measured 0.38-0.42 m on 5.6-5.8 m (7-8 %); bound 10 % of the error without the jump.
    EXPECT_LE(std::abs(mb - ma), std::max(0.2, 0.1 * ma)) << (batch ? "batch" : "fixed lag");
  }
}

}  // namespace
}  // namespace plnav
