// `plnav run --seeds N --jobs J`: bad input. The byte equality of parallel and serial seeds is
// tests/slow/jobs_test.cpp's (nine simulated runs).
#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/campaign.hpp"

namespace plnav {
namespace {

TEST(Jobs, ZeroJobsIsAnError) {
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  exp::CampaignOptions opt;
  opt.seeds = 1;
  opt.jobs = 0;
  opt.work_dir = test::temp_dir("exp_jobs_0").string();
  EXPECT_THROW(exp::run_campaign(e, opt), InputError);
}

}  // namespace
}  // namespace plnav
