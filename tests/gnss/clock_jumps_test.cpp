// The causal clock-jump detector (plnav/gnss/clock_jumps.hpp) on synthetic coarse clocks: a
// drifting relative clock with metre-level noise per signal, steps of whole milliseconds
// injected at known epochs; the truth is the injected list.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "plnav/gnss/clock_jumps.hpp"

namespace plnav {
namespace {

/// Six signals per epoch: clock0 + drift t + per-signal offset (a GPS-PL bias for two of them)
/// + white noise; plus the injected steps (ms) from their epochs on.
struct Synthetic {
  double drift_m_s = -68.7;  // the F9P walk's drift (DESIGN.md §4c)
  double noise_m = 3.0;
  double pl_bias_m = 0.0;
  std::vector<std::pair<int, int>> steps;  // (epoch, ms)
  std::vector<double> offsets(int k, double t_s, std::mt19937& rng) const {
    std::normal_distribution<double> n(0.0, noise_m);
    double c = 1234.5 + drift_m_s * t_s;
    for (const auto& [at, ms] : steps)
      if (k >= at) c += ms * kClockJump_m;
    std::vector<double> o;
    for (int i = 0; i < 6; ++i)
      o.push_back(c + n(rng) + (i >= 4 ? pl_bias_m : 0.0));
    return o;
  }
};

std::vector<std::pair<int, int>> detect(const Synthetic& s, int epochs, double dt_s,
                                        std::vector<ClockJumpDecision>* all = nullptr) {
  std::mt19937 rng(7);
  ClockJumpDetector det;
  std::vector<std::pair<int, int>> found;
  for (int k = 0; k < epochs; ++k) {
    const ClockJumpDecision d = det.add(1e9 + k * dt_s, s.offsets(k, k * dt_s, rng));
    if (all) all->push_back(d);
    if (d.kind == ClockJumpKind::kJump) found.emplace_back(k, d.step_ms);
    if (d.kind == ClockJumpKind::kUndecidable) found.emplace_back(k, 0);
  }
  return found;
}

TEST(ClockJumps, FindsExactlyTheInjectedSteps) {
  Synthetic s;
  s.steps = {{40, +1}, {90, -1}, {91, +2}, {150, -1}};
  std::vector<ClockJumpDecision> all;
  const auto found = detect(s, 200, 1.0, &all);
  ASSERT_EQ(found, s.steps);
  // The running sum repairs the series: 0 before 40, 1, 0, 2, then 1 from 150 on.
  EXPECT_EQ(all[39].total_ms, 0);
  EXPECT_EQ(all[40].total_ms, 1);
  EXPECT_EQ(all[90].total_ms, 0);
  EXPECT_EQ(all[120].total_ms, 2);
  EXPECT_EQ(all[199].total_ms, 1);
  // Once the drift is fitted (from the third epoch on) the remainder is the noise (3 m per
  // signal, its median and slope): far below the 1 km budget.
  for (size_t k = 2; k < all.size(); ++k)
    EXPECT_LT(all[k].remainder_m, 30.0) << k;
}

TEST(ClockJumps, NoFalseJumpOnNoiseDriftOrABiasedPl) {
  Synthetic s;
  s.noise_m = 50.0;       // NLOS-level noise on every signal
  s.drift_m_s = 1500.0;   // a TCXO 5 ppm off
  s.pl_bias_m = 20000.0;  // unsynchronised PLs 67 us off GPS: the median is a GPS signal
  EXPECT_TRUE(detect(s, 300, 1.0).empty());
  s.steps = {{100, -1}};
  EXPECT_EQ(detect(s, 300, 1.0), s.steps);
}

TEST(ClockJumps, LongGapsWithAKnownDriftStillDecide) {
  // Ten epochs at 1 Hz (the drift is fitted), then 600 s gaps: 10 m/s x 600 s = 6 km of budget,
  // far below half a jump; the jump after the third gap is found.
  Synthetic s;
  std::mt19937 rng(3);
  ClockJumpDetector det;
  std::vector<double> t;
  for (int k = 0; k < 10; ++k)
    t.push_back(k);
  for (int k = 1; k <= 6; ++k)
    t.push_back(9.0 + 600.0 * k);
  s.steps = {{12, 1}};
  std::vector<std::pair<int, int>> found;
  for (size_t k = 0; k < t.size(); ++k) {
    const ClockJumpDecision d = det.add(t[k], s.offsets(int(k), t[k], rng));
    if (d.kind != ClockJumpKind::kNone) found.emplace_back(int(k), d.step_ms);
  }
  EXPECT_EQ(found, s.steps);
  // From the start, 600 s apart, the drift is never known: every step is undecidable.
  ClockJumpDetector fresh;
  fresh.add(0.0, {0.0});
  EXPECT_EQ(fresh.add(600.0, {600.0}).kind, ClockJumpKind::kUndecidable);
  EXPECT_EQ(fresh.add(1200.0, {1200.0}).kind, ClockJumpKind::kUndecidable);
}

TEST(ClockJumps, UndecidableWhenTheDriftIsUnknownOverALongGap) {
  // Two epochs 60 s apart with no drift known: 3000 m/s x 60 s = 180 km > half a jump.
  ClockJumpDetector det;
  EXPECT_EQ(det.add(0.0, {100.0, 101.0}).kind, ClockJumpKind::kNone);
  const ClockJumpDecision d = det.add(60.0, {100.0 + kClockJump_m, 101.0 + kClockJump_m});
  EXPECT_EQ(d.kind, ClockJumpKind::kUndecidable);
  EXPECT_NE(d.why.find("half a jump"), std::string::npos) << d.why;
  EXPECT_EQ(det.total_ms(), 0);
  // The reference restarts there: the next epoch (1 s later) is judged against it, no jump.
  EXPECT_EQ(det.add(61.0, {100.0 + kClockJump_m, 101.0 + kClockJump_m}).kind, ClockJumpKind::kNone);
}

TEST(ClockJumps, SignalsThatDisagreeAreUndecidable) {
  ClockJumpDetector det;
  for (int k = 0; k < 5; ++k)
    det.add(k, {10.0 * k, 10.0 * k + 1.0, 10.0 * k - 1.0, 10.0 * k + 2.0});
  // One signal 1 ms off on its own (a gross error of that signal): neither a jump nor a reset.
  EXPECT_EQ(det.add(5.0, {50.0, 51.0 + kClockJump_m, 49.0, 52.0}).kind, ClockJumpKind::kNone);
  // Two of four step by 1 ms, two do not: not a receiver clock reset, and not nothing.
  const ClockJumpDecision d = det.add(6.0, {60.0 + kClockJump_m, 61.0 + kClockJump_m, 59.0, 62.0});
  EXPECT_EQ(d.kind, ClockJumpKind::kUndecidable);
  EXPECT_NE(d.why.find("only 2 of the epoch's 4 signals"), std::string::npos) << d.why;
  EXPECT_EQ(det.total_ms(), 0);
  // An epoch without signals decides nothing and keeps the reference.
  EXPECT_EQ(det.add(7.0, {}).kind, ClockJumpKind::kNoSignals);
  // Garbage (a coarse clock 1e15 m off) is no clock reset.
  EXPECT_EQ(det.add(8.0, {1e15, 1e15, 1e15}).kind, ClockJumpKind::kUndecidable);
  EXPECT_EQ(det.total_ms(), 0);
}

TEST(ClockJumps, SeriesAndDescription) {
  std::vector<double> t, c;
  for (int k = 0; k < 50; ++k) {
    t.push_back(1.3e9 + k);
    c.push_back(-30.0 * k + (k >= 20 ? kClockJump_m : 0.0) + (k >= 35 ? -kClockJump_m : 0.0));
  }
  const std::vector<ClockJumpEvent> j = clock_jumps_in_series(t, c);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].step_ms, 1);
  EXPECT_DOUBLE_EQ(j[0].t_s, t[20]);
  EXPECT_EQ(j[1].step_ms, -1);
  const std::string d = describe_clock_jumps(j);
  EXPECT_EQ(d.substr(0, 5), "2 (t ") << d;
  EXPECT_NE(d.find("+1 ms"), std::string::npos) << d;
  EXPECT_NE(d.find("-1 ms"), std::string::npos) << d;
  EXPECT_EQ(describe_clock_jumps({}), "0");
}

}  // namespace
}  // namespace plnav
