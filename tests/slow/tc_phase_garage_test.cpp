// Issue 22's garage acceptance for the TC batch with carrier phase (docs/fgo.md "Carrier
// phase"): examples/parking_garage re-simulated with seeds 1..3, GPS + both PLs, the TC batch
// with tight.carrier_phase and its defaults; truth from the simulator. After the blocked
// stretch (75-94 s: 2 GPS + PL01, 3 signals) the ambiguities are re-fixed within 5 s of 4 phase
// signals returning, and no epoch labelled fixed is more than 0.10 m off (~2 s a seed in Release).
#include <cmath>
#include <iostream>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav {
namespace {

constexpr double kTcgWrongFixM = 0.10;  // issue 22: a fixed epoch > 0.10 m off is wrong
constexpr double kTcgRefixS = 5.0;      // issue 22: re-fixed within 5 s
constexpr int kTcgMaxGps = 4;           // the example's ls.max_gps: the GPS signals the TC uses
constexpr double kTcgSkipS = 30.0;      // scored after the first 30 s (the example's evaluation)

struct TcgScore {
  int fixed = 0, wrong = 0;
  double max_fixed_m = 0.0;
  std::vector<double> refix_s;  ///< Per blocked stretch; +inf: never re-fixed.
};

/// Phase signals of the configuration at a rover epoch as the TC keeps them: L1C phase without
/// the half-cycle flag (LLI bit 1), GPS capped at max_gps, plus the two PLs (E51, E52).
int tcg_phase_signals(const RinexObs& rover, const ObsEpoch& e) {
  int gps = 0, pl = 0;
  for (const SatObservations& s : e.sats) {
    const ObsValue* v = rover.get(e, s, obs_code("L1C"));
    if (!v || !v->valid() || (v->lli & 2)) continue;
    if (s.sat.sys == GnssSystem::kGps) ++gps;
    if (s.sat.sys == GnssSystem::kGalileo && (s.sat.prn == 51 || s.sat.prn == 52)) ++pl;
  }
  return std::min(gps, kTcgMaxGps) + pl;
}

TcgScore tcg_run(int seed) {
  const auto dir = test::temp_dir(fmt::format("tc_phase_garage_{}", seed));
  exp::Experiment e = exp::simulate_experiment(
      (std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml")
          .string(),
      uint64_t(seed), dir.string());
  e.fgo.tc = true;
  e.fgo.ablations = false;
  e.fgo.tight.carrier_phase = true;
  std::erase_if(e.configurations,
                [](const exp::SignalConfiguration& c) { return c.name != "GPS+2PL"; });
  EXPECT_EQ(e.configurations.size(), 1u);
  const exp::LoadedRecording rec = exp::load_recording(e);
  const exp::SeedRun run = exp::run_experiment(e, rec);
  const exp::FusedRun& tc = run.configurations.front().tc;

  std::map<long long, const TrajectoryPoint*> at;  // key: ms
  for (const TrajectoryPoint& p : tc.traj)
    at[std::llround(p.time.seconds() * 1e3)] = &p;
  std::map<long long, int> signals;
  for (const ObsEpoch& ep : rec.rover.epochs)
    signals[std::llround(ep.time.seconds() * 1e3)] = tcg_phase_signals(rec.rover, ep);
  TcgScore out;
  bool blocked = false;
  double back_s = std::numeric_limits<double>::quiet_NaN();
  const double t0 = rec.truth.front().time.seconds();
  for (const TruthPoint& t : rec.truth) {
    if (t.time.seconds() - t0 < kTcgSkipS) continue;  // the settling: arcs still starting
    const long long key = std::llround(t.time.seconds() * 1e3);
    const auto p = at.find(key);
    const bool fixed = p != at.end() && p->second->has_fixed && p->second->fixed;
    if (fixed) {
      const double err = (p->second->p_ecef_m - t.p_ant_ecef_m).norm();
      ++out.fixed;
      out.wrong += err > kTcgWrongFixM;
      out.max_fixed_m = std::max(out.max_fixed_m, err);
    }
    const int n = signals.count(key) ? signals[key] : 0;
    if (n < 4) {
      if (!std::isnan(back_s)) out.refix_s.push_back(std::numeric_limits<double>::infinity());
      back_s = std::numeric_limits<double>::quiet_NaN();
      blocked = true;
      continue;
    }
    if (blocked) blocked = false, back_s = t.time.seconds();
    if (!std::isnan(back_s) && fixed) {
      out.refix_s.push_back(t.time.seconds() - back_s);
      back_s = std::numeric_limits<double>::quiet_NaN();
    }
  }
  if (!std::isnan(back_s)) out.refix_s.push_back(std::numeric_limits<double>::infinity());
  std::cout << fmt::format("garage seed {}: {} fixed, {} wrong, max {:.4f} m, re-fix", seed,
                           out.fixed, out.wrong, out.max_fixed_m);
  for (double r : out.refix_s)
    std::cout << " " << r;
  std::cout << "\n  " << tc.summary << "\n";
  return out;
}

// Measured 2026-12-24 (docs/fgo.md "Carrier phase"): seeds 1, 2, 3 re-fix after 4, 3, 2 s, no
// wrong fix, fixed epochs at most 0.059 m off, 119-121 of 151 epochs fixed; 20 seeds
// (bench/tc_phase_seeds.sh): 19 of 20 stretches re-fixed within 5 s, 38 wrong-fix epochs in 3 seeds
// (not 1-3; none with tight.phase_sigma_scale 5.48, docs/fgo.md). The bounds
// are the (5 s, 0.10 m); "more than 30 fixed" says the fix is not refused outright.
TEST(TcPhaseGarage, RefixedWithinFiveSecondsWithoutAWrongFix) {
  for (int seed = 1; seed <= 3; ++seed) {
    const TcgScore s = tcg_run(seed);
    EXPECT_GT(s.fixed, 30) << "seed " << seed;  // the 56 s after the stretch: most fixed
    EXPECT_EQ(s.wrong, 0) << "seed " << seed;
    ASSERT_EQ(s.refix_s.size(), 1u) << "seed " << seed;  // one blocked stretch (75-94 s)
    EXPECT_LE(s.refix_s[0], kTcgRefixS) << "seed " << seed;
  }
}

}  // namespace
}  // namespace plnav
