// The 20-seed acceptance test: the default scenario re-simulated with seeds 1..20; the
// paper's relations (relations.hpp) must hold in at least 90 % of the seeds (20
// simulations and 160 LS/FGO runs, ~6 s in Release on the 2-core machine), and TC against LC.
#include <chrono>
#include <iostream>

#include <gtest/gtest.h>

#include "exp/exp_fixture.hpp"
#include "exp/relations.hpp"
#include "plnav/exp/campaign.hpp"

namespace plnav {
namespace {

TEST(Seeds, RelationsHoldInNinetyPercentOfTwentySeeds) {
  const auto t_start = std::chrono::steady_clock::now();
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  exp::CampaignOptions opt;
  opt.seeds = 20;
  opt.jobs = 2;  // the same results as serial (jobs_test.cpp), half the wall time
  opt.work_dir = test::temp_dir("exp_seeds").string();
  const exp::CampaignResult c = exp::run_campaign(e, opt);
  ASSERT_EQ(c.results.seeds(), 20);
  int pass = 0;
  for (size_t k = 0; k < 20; ++k) {
    const auto fails = test::failed_relations(c.results, k);
    pass += fails.empty();
    for (const auto& f : fails)
      std::cout << "seed " << e.seed + k << ": " << f << "\n";
  }
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "relations hold in " << pass << " of 20 seeds (" << s << " s)\n"
            << results_text(c.results);
  EXPECT_GE(pass, 18);

  // Issue 7: the tightly coupled smoother on the same signals, mean 3D MAE over the 20 seeds:
  // at most the loosely coupled one's in every configuration, and at most 0.9 of it with GPS
  // alone (4 satellites, no redundancy: only the clock process, the range rates and the
  // sigma inflation for correlated multipath add information). Measured 0.75 with the truth
  // start; since issue 8/9 the default starts from the data (init: auto) on an IMU with
  // unmodelled scale factor, misalignment and Gauss-Markov bias: measured LC 5.07 m, TC 4.45 m,
  // ratio 0.877 (with init: truth on the same IMU: TC 3.90 / LC 5.19 = 0.75, so the auto start on
  // GPS-only fixes, PDOP 9, costs the TC 0.55 m). Bound 0.9: the measurement plus 2.5 %.
  for (const auto& cr : c.results.configurations) {
    const AlgResult* lc = cr.find_alg("fgo");
    const AlgResult* tc = cr.find_alg("tc");
    ASSERT_TRUE(lc && tc) << cr.name;
    const double lc_m = aggregate(lc->per_seed).mean.mae_3d_m,
                 tc_m = aggregate(tc->per_seed).mean.mae_3d_m;
    std::cout << cr.name << ": mean 3D MAE LC " << lc_m << " m, TC " << tc_m << " m (ratio "
              << tc_m / lc_m << ")\n";
    EXPECT_LE(tc_m, lc_m) << cr.name;
    if (cr.name == "GPS") {
      EXPECT_LE(tc_m, 0.9 * lc_m);
    }
  }
}

}  // namespace
}  // namespace plnav
