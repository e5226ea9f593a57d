// Issue 21: the simulated default without a base (TC-UD) over a few seeds (CI budget: 5 seeds,
// ~2 s in Release; the 20-seed table is docs/fgo.md "Undifferenced: 20 seeds", not run here).
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "exp/exp_fixture.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav {
namespace {

double mean_mae(const ConfigurationResult& cr, const std::string& alg) {
  const AlgResult* a = cr.find_alg(alg);
  EXPECT_TRUE(a) << cr.name << " " << alg;
  return a ? aggregate(a->per_seed).mean.mae_3d_m : std::nan("");
}

/// The 5-seed campaign of the simulated default without a base; known_pl_clocks: the PLs taken
/// as synchronised (tight.estimate_pl_clock false: pl.yaml's clock_bias_m 0, against the
/// simulator's 1.5 m / -2 m clocks with drift, which the estimator is not told).
exp::CampaignResult ud_campaign(bool known_pl_clocks, const char* dir) {
  exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  e.use_base = false;
  exp::apply_undifferenced_defaults(e);
  e.fgo.tight.estimate_pl_clock = !known_pl_clocks;
  exp::CampaignOptions opt;
  opt.seeds = 5;
  opt.jobs = 2;
  opt.work_dir = test::temp_dir(dir).string();
  return exp::run_campaign(e, opt);
}

// Seeds 1..5, mean 3D MAE (m), 2026-12-23, PL clocks estimated (the default): TC-UD / FGO 0.93
// (GPS), 1.12 (GPS+2PL), 1.02 (GPS+PL01), 0.92 (GPS+PL02); TC-D / FGO 1.00, 1.22, 1.10, 0.99;
// TC-UD / TC-D 0.93, 0.92, 0.93, 0.93. An unsynchronised PL's range rate carries its oscillator
// offset, which has no state, so it is left out: the PLs give TC-UD their pseudoranges only,
// through a clock state each, and TC-UD is not below FGO with PLs (docs/fgo.md "Undifferenced:
// 20 seeds"). What is asserted: TC-UD below SPP in every seed (20 of 20 over 20 seeds), the
// Doppler's gain over its own ablation TC-UD <= 0.97 TC-D (worst 0.93), and TC-D >= 0.95 FGO
// (without range rates no gain; worst 0.985).
TEST(UdSeeds, TcUdBelowSppEverySeedAndTheDopplerGainOverItsAblation) {
  const exp::CampaignResult c = ud_campaign(false, "exp_ud_seeds");
  ASSERT_EQ(c.results.seeds(), 5);
  for (const ConfigurationResult& cr : c.results.configurations) {
    const AlgResult* ls = cr.find_alg("ls");
    const AlgResult* tc = cr.find_alg("tc");
    ASSERT_TRUE(ls && tc) << cr.name;
    ASSERT_EQ(tc->per_seed.size(), 5u) << cr.name;
    for (size_t k = 0; k < 5; ++k)
      EXPECT_LT(tc->per_seed[k].mae_3d_m, ls->per_seed[k].mae_3d_m) << cr.name << " seed " << k;
    const double fgo = mean_mae(cr, "fgo"), t = mean_mae(cr, "tc"),
                 tcd = mean_mae(cr, "tc_no_doppler");
    std::cout << fmt::format("{}: TC-UD / FGO {:.3f}, TC-D / FGO {:.3f}, TC-UD / TC-D {:.3f}\n",
                             cr.name, t / fgo, tcd / fgo, t / tcd);
    EXPECT_LE(t, 0.97 * tcd) << cr.name;
    EXPECT_GE(tcd, 0.95 * fgo) << cr.name;
  }
}

// The same seeds with the PLs taken as synchronised (their range rates used, their clocks the
// pl.yaml value): TC-UD / FGO 0.93 (GPS), 0.77, 0.73, 0.77 with PLs: the PLs add velocity
// through their Doppler. Bound 0.97 (the GPS row is the same run as above, 0.93).
TEST(UdSeeds, KnownPlClocksAddThePlDoppler) {
  const exp::CampaignResult c = ud_campaign(true, "exp_ud_seeds_known");
  ASSERT_EQ(c.results.seeds(), 5);
  for (const ConfigurationResult& cr : c.results.configurations) {
    const double fgo = mean_mae(cr, "fgo"), t = mean_mae(cr, "tc");
    std::cout << fmt::format("{} (known PL clocks): TC-UD / FGO {:.3f}\n", cr.name, t / fgo);
    EXPECT_LE(t, 0.97 * fgo) << cr.name;
  }
}

}  // namespace
}  // namespace plnav
