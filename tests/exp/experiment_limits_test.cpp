// Experiment files through the strict reader: the fgo module's keys are named with their full
// path inside the experiment (fgo.solver.max_node_interval_s), limits and duplicate keys are
// refused at their line, and the FGO prior defaults are the documented values exactly.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

using test::line_of;

void expect_error(const std::string& name, const std::string& text, const std::string& needle,
                  const std::string& what) {
  const fs::path p = test::simulated_default() / name;
  test::write_file(p, text);
  try {
    exp::load_experiment(p.string());
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string()) << e.what();
    EXPECT_EQ(e.line(), line_of(text, needle)) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ExperimentLimits, KeysOutsideLimitsNameTheFullPath) {
  const std::string base = test::read_file(test::simulated_default() / "experiment.yaml");
  expect_error("lim_node.yaml", base + "fgo:\n  solver:\n    max_node_interval_s: 1e-9\n",
               "max_node_interval_s", "fgo.solver.max_node_interval_s");
  expect_error("lim_lever.yaml", base + "fgo:\n  lever_arm_frd_m: [0, 0, 1e10]\n",
               "lever_arm_frd_m", "fgo.lever_arm_frd_m[2]");
  expect_error("lim_dup.yaml", base + "fgo:\n  tc: false\n  tc: true\n", "tc: true",
               "duplicate key 'tc'");
  // The emitted file already has a seed: a second one is a duplicate, not a silent override.
  expect_error("lim_seed.yaml", base + "seed: 7\n", "seed: 7", "duplicate key 'seed'");
  std::string plot = base;
  const std::string ref = "  reference: antenna\n";
  ASSERT_NE(plot.find(ref), std::string::npos);
  plot.replace(plot.find(ref), ref.size(), ref + "  plot_window_s: 1e300\n");
  expect_error("lim_plot.yaml", plot, "plot_window_s", "evaluation.plot_window_s");
}

TEST(ExperimentLimits, PriorDefaultsAreTheDocumentedValues) {
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  EXPECT_EQ(e.fgo.options.prior.roll_pitch_rad, 2.0 * kDegToRad);
  EXPECT_EQ(e.fgo.options.prior.yaw_rad, 10.0 * kDegToRad);
}

}  // namespace
}  // namespace plnav
