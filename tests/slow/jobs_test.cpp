// `plnav run --seeds N --jobs J`: seeds run concurrently give the same results, byte for byte,
// as a serial run (every seed has its own random streams and folder; aggregation is in seed
// order). Three seeds of the default, serial against three threads, and a job array's slices
// merged. Here and not in tests/exp: nine simulated runs, 50 s under the sanitizers.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "exp/exp_fixture.hpp"
#include "plnav/eval/results.hpp"
#include "plnav/exp/campaign.hpp"

namespace plnav {
namespace {

/// The default's experiment; ablations: false where the test is about the merge, not the rows
/// (the ablation rows' byte equality across threads is ParallelSeedsGiveTheSameBytesAsSerial's).
exp::Experiment default_experiment(bool ablations) {
  exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  e.fgo.ablations = ablations;
  return e;
}

exp::CampaignResult run_with_jobs(int jobs, bool ablations = true) {
  const exp::Experiment e = default_experiment(ablations);
  exp::CampaignOptions opt;
  opt.seeds = 3;
  opt.jobs = jobs;
  opt.work_dir = test::temp_dir("exp_jobs_" + std::to_string(jobs)).string();
  return exp::run_campaign(e, opt);
}

TEST(Jobs, ParallelSeedsGiveTheSameBytesAsSerial) {
  const exp::CampaignResult serial = run_with_jobs(1);
  const exp::CampaignResult parallel = run_with_jobs(3);
  ASSERT_EQ(serial.results.seeds(), 3);
  const std::string a = exp::campaign_json(serial), b = exp::campaign_json(parallel);
  EXPECT_GT(a.size(), 1000u);  // a real table, not two empty documents
  EXPECT_EQ(a, b);
  // The first seed's run (trajectories, figures) is the first seed's in both.
  EXPECT_EQ(serial.first.seed, parallel.first.seed);
}

exp::CampaignResult run_slice(int seeds, int offset) {
  const exp::Experiment e = default_experiment(false);
  exp::CampaignOptions opt;
  opt.seeds = seeds;
  opt.seed_offset = offset;
  opt.jobs = 2;
  opt.work_dir = test::temp_dir("exp_slice_" + std::to_string(offset)).string();
  return exp::run_campaign(e, opt);
}

TEST(Jobs, MergedSlicesEqualOneCampaign) {
  // A job array's pattern (docs/run.md): seeds 1-2 in one job, seed 3 in another, merged
  // through results.json, equal the 3-seed campaign (per-seed metrics round-trip exactly).
  const exp::CampaignResult whole = run_with_jobs(2, false);
  const std::string d = test::temp_dir("exp_merge").string();
  ExperimentResults merged;
  for (const exp::CampaignResult& part : {run_slice(2, 0), run_slice(1, 2)}) {
    const nlohmann::json j = nlohmann::json::parse(results_json(part.results).dump());
    const ExperimentResults r = results_from_json(j, "slice.json");
    if (merged.experiment.empty()) merged.experiment = r.experiment;
    merge_results(merged, r);
  }
  ASSERT_EQ(merged.seeds(), 3);
  EXPECT_EQ(results_json(merged).dump(), results_json(whole.results).dump());
  EXPECT_EQ(results_markdown(merged), results_markdown(whole.results));
}

}  // namespace
}  // namespace plnav
