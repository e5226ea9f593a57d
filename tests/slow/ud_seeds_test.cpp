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

// Seeds 1..5, mean 3D MAE (m), this build: TC-UD / FGO 0.93 (GPS), 0.86 (GPS+2PL), 0.88
// (GPS+PL01), 0.75 (GPS+PL02); TC-D / FGO 1.00, 1.22, 1.10, 0.99. TC-UD / LC+D is no relation
// at 5 seeds (1.16 with both PLs; 0.88 over 20 seeds), so it is not asserted. Bounds: TC-UD
// below SPP in every seed (20 of 20 over 20 seeds), TC-UD <= FGO on the mean (the Doppler
// gain; worst measured 0.93), TC-D >= 0.95 FGO (without range rates no gain; worst 0.99).
TEST(UdSeeds, TcUdBelowSppEverySeedAndTheDopplerGainOverFgo) {
  exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  e.use_base = false;
  exp::apply_undifferenced_defaults(e);
  exp::CampaignOptions opt;
  opt.seeds = 5;
  opt.jobs = 2;
  opt.work_dir = test::temp_dir("exp_ud_seeds").string();
  const exp::CampaignResult c = exp::run_campaign(e, opt);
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
    std::cout << fmt::format("{}: TC-UD / FGO {:.3f}, TC-D / FGO {:.3f}\n", cr.name, t / fgo,
                             tcd / fgo);
    EXPECT_LE(t, fgo) << cr.name;
    EXPECT_GE(tcd, 0.95 * fgo) << cr.name;
  }
}

}  // namespace
}  // namespace plnav
