// Experiment files through the strict reader: the fgo module's keys are named with their full
// path inside the experiment (fgo.solver.max_node_interval_s), limits and duplicate keys are
// refused at their line, and the FGO prior defaults are the documented values exactly.
#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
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

TEST(ExperimentLimits, BasePositionThroughTheOneReader) {
  const std::string text = test::read_file(test::simulated_default() / "experiment.yaml");
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  const size_t at = text.find("  ecef_m: ");
  ASSERT_NE(at, std::string::npos);
  const size_t end = text.find('\n', at) + 1;
  const auto with_base = [&](const std::string& lines) {
    return text.substr(0, at) + lines + text.substr(end);
  };
  // The same point as llh_deg_m (1e-10 deg ~ 1e-5 m, 1e-6 m printed): base_ecef_m within 2e-5 m.
  ASSERT_TRUE(e.base_ecef_m.has_value());
  const Llh l = llh_from_ecef(*e.base_ecef_m);
  const std::string llh =
      fmt::format("  llh_deg_m: [{:.10f}, {:.10f}, {:.6f}]\n", l.lat_deg, l.lon_deg, l.h_m);
  const fs::path p = test::simulated_default() / "base_llh.yaml";
  test::write_file(p, with_base(llh));
  const exp::Experiment g = exp::load_experiment(p.string());
  ASSERT_TRUE(g.base_ecef_m.has_value());
  EXPECT_LT((*g.base_ecef_m - *e.base_ecef_m).norm(), 2e-5);
  EXPECT_EQ(g.base_line, line_of(with_base(llh), "llh_deg_m"));
  // Both forms: refused at the later key, naming both with their lines.
  const std::string both = with_base(llh + text.substr(at, end - at));
  expect_error("base_both.yaml", both, "  ecef_m: ",
               fmt::format("not both base.llh_deg_m (line {}) and base.ecef_m (line {})",
                           line_of(both, "llh_deg_m"), line_of(both, "  ecef_m: ")));
  // Kilometres for metres: 6.4 km from the Earth's centre.
  expect_error("base_km.yaml", with_base("  ecef_m: [4177.3, 860.9, 4727.4]\n"), "ecef_m",
               "from the Earth's centre is not near the ground");
  expect_error("base_unknown.yaml", with_base("  sigma_m: 1\n"), "sigma_m",
               "unknown key 'sigma_m'");
}

TEST(ExperimentLimits, PriorDefaultsAreTheDocumentedValues) {
  const exp::Experiment e =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  EXPECT_EQ(e.fgo.options.prior.roll_pitch_rad, 2.0 * kDegToRad);
  EXPECT_EQ(e.fgo.options.prior.yaw_rad, 10.0 * kDegToRad);
}

}  // namespace
}  // namespace plnav
