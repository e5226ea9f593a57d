// The 20-seed acceptance tests: the default scenario re-simulated with seeds 1..20; the
// paper's relations (relations.hpp) must hold in at least 90 % of the seeds, and TC against
// its ablations (LC+D, TC-D); the garage example likewise (~4 s + ~12 s in Release).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "exp/exp_fixture.hpp"
#include "exp/relations.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav {
namespace {

/// Mean 3D MAE over the seeds of one algorithm of one configuration.
double mean_mae(const ConfigurationResult& cr, const std::string& alg) {
  const AlgResult* a = cr.find_alg(alg);
  EXPECT_TRUE(a) << cr.name << " " << alg;
  return a ? aggregate(a->per_seed).mean.mae_3d_m : std::nan("");
}

/// TC <= 1.02 LC+D everywhere, <= 0.85 LC+D in `large_gain`, TC-D >= 0.95 FGO (tc_d_vs_fgo).
void expect_tc_against_ablations(const ExperimentResults& r,
                                 const std::vector<std::string>& large_gain,
                                 bool tc_d_vs_fgo = true) {
  for (const auto& cr : r.configurations) {
    const double fgo = mean_mae(cr, "fgo"), lcd = mean_mae(cr, "lc_doppler"),
                 tc = mean_mae(cr, "tc"), tcd = mean_mae(cr, "tc_no_doppler");
    std::cout << cr.name << ": mean 3D MAE FGO " << fgo << ", LC+D " << lcd << ", TC " << tc
              << ", TC-D " << tcd << " m; TC / LC+D " << tc / lcd << ", TC-D / FGO " << tcd / fgo
              << "\n";
    EXPECT_LE(tc, 1.02 * lcd) << cr.name;
    if (std::find(large_gain.begin(), large_gain.end(), cr.name) != large_gain.end()) {
      EXPECT_LE(tc, 0.85 * lcd) << cr.name;
    }
    if (tc_d_vs_fgo) {
      EXPECT_GE(tcd, 0.95 * fgo) << cr.name;
    }
  }
}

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

  // Issue 18: the gain of each fused run against its ablation, mean 3D MAE over the 20 seeds of
  // the u-blox-class default (honest receivers, estimator class defaults; README table):
  //   TC / LC+D  GPS 0.998, GPS+2PL 0.745, GPS+PL01 0.972, GPS+PL02 0.684;
  //   TC-D / FGO GPS 1.00, GPS+2PL 1.12, GPS+PL01 1.13, GPS+PL02 1.04 (the gain is the Doppler).
  // Asserted: TC at most 2 % worse than LC+D everywhere (the acceptance), at most 0.85
  // of it where the measured gain is large (GPS+2PL, GPS+PL02: measurement + 0.1), and TC
  // without range rates no better than 0.95 of FGO (no gain without Doppler; measured >= 1.00).
  expect_tc_against_ablations(c.results, {"GPS+2PL", "GPS+PL02"});
}

TEST(Seeds, GarageTcAgainstTheFairLcBaseline) {
  // The garage example (2-3 GPS satellites for 65 s): TC at most 2 % worse than LC+D in every
  // configuration, 20 seeds (measured TC / LC+D 0.99 GPS, 0.92 GPS+2PL, 0.80 GPS+PL01, 0.92
  // GPS+PL02), and better than FGO's dead reckoning where LS has no fix.
  const exp::Experiment e = exp::simulate_experiment(
      (std::filesystem::path(PLNAV_SOURCE_DIR) / "examples" / "parking_garage" / "scenario.yaml")
          .string(),
      std::nullopt, test::temp_dir("slow_garage_sim").string());
  exp::CampaignOptions opt;
  opt.seeds = 20;
  opt.jobs = 2;
  opt.work_dir = test::temp_dir("slow_garage_seeds").string();
  const exp::CampaignResult c = exp::run_campaign(e, opt);
  ASSERT_EQ(c.results.seeds(), 20);
  expect_tc_against_ablations(c.results, {}, /*tc_d_vs_fgo=*/false);
  for (const auto& [name, tc_gaps] : c.tc_gaps) {
    double tc = 0, lc = 0;
    long n = 0;
    for (const auto& [lname, lc_gaps] : c.gaps)
      if (lname == name)
        for (size_t k = 0; k < lc_gaps.size() && k < tc_gaps.size(); ++k)
          if (lc_gaps[k].epochs > 0) tc += tc_gaps[k].mae_3d_m, lc += lc_gaps[k].mae_3d_m, ++n;
    if (n == 0) continue;
    std::cout << name << ": epochs without LS, mean 3D MAE FGO " << lc / n << " m, TC " << tc / n
              << " m\n";
    EXPECT_LT(tc, lc) << name;
  }
}

}  // namespace
}  // namespace plnav
