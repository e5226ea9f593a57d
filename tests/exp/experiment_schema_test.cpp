// The experiment file's key table (src/exp/experiment_schema.cpp, issue 19): the printed
// resolved experiment (describe_experiment) is YAML that loads back to the same options, every
// field, and the docs/run.md key table is the one generated from the table.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/docs_table.hpp"
#include "common/fgo_options_same.hpp"
#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/fgo/config.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

void expect_same_tight(const fgo::TightOptions& ta, const fgo::TightOptions& tb) {
  EXPECT_EQ(ta.clock_white_frequency_m_sqrt_s, tb.clock_white_frequency_m_sqrt_s);
  EXPECT_EQ(ta.clock_random_walk_frequency_m_s_sqrt_s, tb.clock_random_walk_frequency_m_s_sqrt_s);
  EXPECT_EQ(ta.prior_clock_m, tb.prior_clock_m);
  EXPECT_EQ(ta.prior_clock_drift_m_s, tb.prior_clock_drift_m_s);
  EXPECT_EQ(ta.estimate_pl_bias, tb.estimate_pl_bias);
  EXPECT_EQ(ta.pl_bias_rw_m_sqrt_s, tb.pl_bias_rw_m_sqrt_s);
  EXPECT_EQ(ta.prior_pl_bias_m, tb.prior_pl_bias_m);
  EXPECT_EQ(ta.loss, tb.loss);
  EXPECT_EQ(ta.loss_scale, tb.loss_scale);
  EXPECT_EQ(ta.pseudorange_sigma_scale, tb.pseudorange_sigma_scale);
  EXPECT_EQ(ta.use_doppler, tb.use_doppler);
  EXPECT_EQ(ta.doppler_sigma_m_s, tb.doppler_sigma_m_s);
  EXPECT_EQ(ta.clock_jumps, tb.clock_jumps);
}

/// Every field an experiment key sets, one by one (not through describe_experiment: a key the
/// writer forgot, or wrote in another unit, shows here as the field it failed to carry).
void expect_same(const exp::Experiment& a, const exp::Experiment& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.classes.rover_class, b.classes.rover_class);
  EXPECT_EQ(a.classes.base_class, b.classes.base_class);
  EXPECT_EQ(a.classes.position_cov_scale, b.classes.position_cov_scale);
  EXPECT_EQ(a.inputs.rover_obs, b.inputs.rover_obs);
  EXPECT_EQ(a.inputs.base_obs, b.inputs.base_obs);
  EXPECT_EQ(a.inputs.nav, b.inputs.nav);
  EXPECT_EQ(a.inputs.pl_config, b.inputs.pl_config);
  EXPECT_EQ(a.inputs.imu, b.inputs.imu);
  EXPECT_EQ(a.inputs.truth, b.inputs.truth);
  ASSERT_EQ(a.base_ecef_m.has_value(), b.base_ecef_m.has_value());
  if (a.base_ecef_m) {
    EXPECT_EQ(*a.base_ecef_m, *b.base_ecef_m);
  }
  const LsRunOptions &la = a.ls, &lb = b.ls;
  EXPECT_EQ(la.codes, lb.codes);
  EXPECT_EQ(la.selection.systems, lb.selection.systems);
  EXPECT_EQ(la.selection.max_gps, lb.selection.max_gps);
  EXPECT_EQ(la.selection.elev_mask_rad, lb.selection.elev_mask_rad);
  EXPECT_EQ(la.selection.all_pls, lb.selection.all_pls);
  EXPECT_EQ(la.selection.pls, lb.selection.pls);
  EXPECT_EQ(la.ls.sat_sigma_a_m, lb.ls.sat_sigma_a_m);
  EXPECT_EQ(la.ls.sat_sigma_b_m, lb.ls.sat_sigma_b_m);
  EXPECT_EQ(la.ls.pl_sigma_m, lb.ls.pl_sigma_m);
  EXPECT_EQ(la.ls.chi2_mode, lb.ls.chi2_mode);
  EXPECT_EQ(la.ls.chi2_false_alarm, lb.ls.chi2_false_alarm);
  EXPECT_EQ(la.estimate_pl_bias, lb.estimate_pl_bias);
  EXPECT_EQ(la.smoothing_epochs, lb.smoothing_epochs);
  EXPECT_EQ(la.klobuchar_override.valid, lb.klobuchar_override.valid);
  EXPECT_EQ(la.klobuchar_override.alpha, lb.klobuchar_override.alpha);
  EXPECT_EQ(la.klobuchar_override.beta, lb.klobuchar_override.beta);
  EXPECT_EQ(a.chi2_flagged, b.chi2_flagged);
  EXPECT_EQ(a.fgo.enabled, b.fgo.enabled);
  EXPECT_EQ(a.fgo.init_from_truth, b.fgo.init_from_truth);
  EXPECT_EQ(a.fgo.tc, b.fgo.tc);
  EXPECT_EQ(a.fgo.ablations, b.fgo.ablations);
  ::plnav::test::expect_same_fgo_options(a.fgo.options, b.fgo.options);
  expect_same_tight(a.fgo.tight, b.fgo.tight);
  EXPECT_EQ(a.evaluation.start_s, b.evaluation.start_s);
  EXPECT_EQ(a.evaluation.duration_s, b.evaluation.duration_s);
  EXPECT_EQ(a.evaluation.reference, b.evaluation.reference);
  EXPECT_EQ(a.evaluation.plot_window_s, b.evaluation.plot_window_s);
  ASSERT_EQ(a.configurations.size(), b.configurations.size());
  for (size_t i = 0; i < a.configurations.size(); ++i) {
    EXPECT_EQ(a.configurations[i].name, b.configurations[i].name);
    EXPECT_EQ(a.configurations[i].pls, b.configurations[i].pls);
  }
  EXPECT_EQ(a.outputs.dir, b.outputs.dir);
  EXPECT_EQ(a.outputs.plots, b.outputs.plots);
  EXPECT_EQ(a.outputs.kml, b.outputs.kml);
  EXPECT_EQ(a.outputs.trajectories, b.outputs.trajectories);
}

exp::Experiment load_text(const std::string& name, const std::string& text) {
  const fs::path p = test::simulated_default() / name;
  test::write_file(p, text);
  return exp::load_experiment(p.string());
}

/// describe_experiment(e) loads back to e (every field) and prints itself again identically.
/// The print is loaded from another folder: its paths do not depend on where it is.
void expect_round_trip(const exp::Experiment& e) {
  const std::string text = exp::describe_experiment(e);
  const fs::path dir = test::temp_dir("experiment_schema_back");
  const fs::path p = dir / "printed.yaml";
  test::write_file(p, text);
  exp::Experiment back;
  try {
    back = exp::load_experiment(p.string());
  } catch (const std::exception& ex) {
    FAIL() << ex.what() << "\n" << text;
  }
  SCOPED_TRACE(text);
  expect_same(e, back);
  EXPECT_EQ(exp::describe_experiment(back), text);
}

/// A non-default value in every key the experiment reads (the base as LLH, printed as ECEF;
/// values whose SI form is not a short decimal: 12.5 deg, 0.37 deg/sqrt(h), 3.3 deg).
std::string non_default_experiment() {
  const exp::Experiment emitted =
      exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
  const Llh b = llh_from_ecef(emitted.base_ecef_m.value());
  return fmt::format(
      R"(name: round_trip
seed: 42
scenario: {}
receiver_class: sdr
base_receiver_class: geodetic
inputs:
  rover_obs: rover.obs
  base_obs: ./base.obs
  nav: [brdc0010.22n, brdc0010.22n]
  pl_config: pl.yaml
  imu: imu.csv
  truth: truth.csv
base:
{}
ls:
  max_gps: 6
  elevation_mask_deg: 12.5
  code: C1C,C1X
  systems: GE
  sat_sigma_a_m: 0.21
  sat_sigma_b_m: 0.33
  pl_sigma_m: 2.5
  chi2: reject
  chi2_false_alarm: 0.01
  chi2_flagged: skip
  iono_coeffs: [1.1e-8, 2.2e-8, -5.96e-8, -1.19e-7, 90112, 16384, -196608, -65536]
  estimate_pl_bias: true
  smoothing_epochs: 20
fgo:
  init: truth
  tc: false
  ablations: false
  noise: {{gyro_arw_deg_sqrt_h: 0.37, accel_vrw_m_s_sqrt_h: 0.07, gyro_bias_rw_deg_h_sqrt_h: 13.1,
          accel_bias_rw_mg_sqrt_h: 0.33}}
  lever_arm_frd_m: [0.1, -0.2, -0.3]
  prior: {{position_m: 2.5, velocity_m_s: 0.7, roll_pitch_deg: 3.3, yaw_deg: 17.7,
          gyro_bias_deg_h: 33.3, accel_bias_mg: 7.7}}
  solver:
    gate_sigma: 0
    gate_accel_sigma_m_s2: 2.5
    robust_loss: cauchy
    loss_scale: 2.5
    position_whitening: {{tau_s: 7, interval_s: 1}}
    max_node_interval_s: 0.5
    max_imu_gap_s: 0.07
    max_imu_gap_error_s: 3
    earth_rotation: false
    max_iterations: 44
    compute_covariance: true
    warm_start_chunk_s: 120
    warm_start_max_iterations: 3
    keep_imu_samples: true
    build_threads: 2
  tight:
    clock_white_frequency_m_sqrt_s: 0.9
    prior_clock_m: 500
    estimate_pl_bias: true
    robust_loss: cauchy
    doppler: false
    pseudorange_sigma_scale: 2.75
    clock_jumps: off
evaluation:
  start_s: 12.5
  duration_s: 60
  reference: imu
  plot_window_s: 0
configurations:
  - {{name: A, pls: [PL02, PL01]}}
  - {{name: B, pls: []}}
outputs:
  dir: out_round_trip
  plots: false
  kml: false
  trajectories: false
)",
      test::default_scenario().string(),
      fmt::format("  llh_deg_m: [{:.10f}, {:.10f}, {:.4f}]", b.lat_deg, b.lon_deg, b.h_m));
}

TEST(ExperimentSchema, NonDefaultExperimentPrintsAndLoadsBack) {
  const exp::Experiment e = load_text("schema_non_default.yaml", non_default_experiment());
  // The fixture is not the defaults (else the test could not fail): spot checks.
  EXPECT_EQ(e.classes.base_class, "geodetic");
  EXPECT_EQ(e.ls.selection.elev_mask_rad, 12.5 * kDegToRad);
  EXPECT_TRUE(e.ls.klobuchar_override.valid);
  EXPECT_EQ(e.chi2_flagged, FlaggedEpochs::kSkip);
  EXPECT_EQ(e.fgo.options.prior.roll_pitch_rad, 3.3 * kDegToRad);
  EXPECT_EQ(e.fgo.options.position_cov_scale, fgo::position_whitening_scale(7.0, 1.0));
  EXPECT_FALSE(e.fgo.tight.use_doppler);
  EXPECT_EQ(e.inputs.nav.size(), 2u);
  EXPECT_EQ(e.inputs.base_obs, (test::simulated_default() / "base.obs").string());
  ASSERT_TRUE(e.base_ecef_m.has_value());
  expect_round_trip(e);
  const std::string text = exp::describe_experiment(e);
  for (const char* want :
       {"elevation_mask_deg: 12.5\n", "roll_pitch_deg: 3.3\n", "gyro_arw_deg_sqrt_h: 0.37\n",
        "receiver_class: sdr\n", "base_receiver_class: geodetic\n", "chi2_flagged: skip\n",
        "init: truth\n", "pseudorange_sigma_scale: 2.75\n", "- {name: A, pls: [PL02, PL01]}",
        "code: C1C,C1X\n", "ecef_m: ["})
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
}

TEST(ExperimentSchema, EmittedAndMinimalExperimentsPrintAndLoadBack) {
  // The simulator's file, and one with every optional key absent (defaults, no base, no
  // duration, the default configurations), and fgo: false.
  expect_round_trip(exp::load_experiment((test::simulated_default() / "experiment.yaml").string()));
  const std::string minimal =
      "name: minimal\ninputs: {rover_obs: rover.obs, nav: brdc0010.22n, pl_config: pl.yaml, "
      "truth: truth.csv}\n";
  const exp::Experiment m = load_text("schema_minimal.yaml", minimal);
  EXPECT_FALSE(m.base_ecef_m.has_value());
  EXPECT_FALSE(m.evaluation.duration_s.has_value());
  expect_round_trip(m);
  const std::string printed = exp::describe_experiment(m);
  // "\nbase:": the top-level key (use_base: true is printed).
  for (const char* absent : {"\nbase:", "duration_s", "base_obs", "dir:", "iono_coeffs"})
    EXPECT_EQ(printed.find(absent), std::string::npos) << absent << "\n" << printed;
  const exp::Experiment off = load_text("schema_fgo_off.yaml", minimal + "fgo: false\n");
  EXPECT_FALSE(off.fgo.enabled);
  expect_round_trip(off);
  EXPECT_NE(exp::describe_experiment(off).find("fgo: false\n"), std::string::npos);
}

TEST(ExperimentSchema, KeyErrorsKeepFileLineAndKeyPath) {
  const std::string base = test::emitted();
  const auto expect_error = [](const std::string& name, const std::string& text, long line,
                               const std::string& what) {
    try {
      load_text(name, text);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const long lines = static_cast<long>(std::count(base.begin(), base.end(), '\n'));
  expect_error("schema_bad_top.yaml", base + "colour: red\n", lines + 1,
               "unknown key 'colour' in the experiment");
  expect_error("schema_bad_out.yaml", base + "outputs:\n  plot: false\n", lines + 2,
               "unknown key 'plot' in outputs");
  expect_error("schema_bad_plots.yaml", base + "outputs:\n  plots: yes\n", lines + 2,
               "outputs.plots: must be true or false");
  expect_error("schema_bad_tc.yaml", base + "fgo:\n  tc: 1\n", lines + 2,
               "fgo.tc: must be true or false");
  expect_error("schema_bad_fgo_key.yaml", base + "fgo:\n  imu: {file: x}\n", lines + 2,
               "unknown key 'imu' in fgo");
  expect_error("schema_bad_class.yaml", base + "receiver_class: phone\n", lines + 1,
               "unknown receiver class 'phone'");
  expect_error("schema_bad_start.yaml", test::replace_once(base, "start_s: 30", "start_s: -1"),
               test::line_of(base, "start_s"), "evaluation.start_s");
  expect_error("schema_no_truth.yaml", test::replace_once(base, "  truth: truth.csv\n", ""),
               test::line_of(base, "  rover_obs:"), "missing key 'truth' in inputs");
}

TEST(ExperimentSchema, DocsTableIsTheGeneratedOne) {
  // Regenerate with scripts/update-docs-keys.sh (PLNAV_UPDATE_DOCS=1 build/tests/test_exp
  // --gtest_filter='ExperimentSchema.Docs*').
  std::string table;
  ASSERT_NO_THROW(table = exp::experiment_keys_markdown());  // a key without a doc line throws
  ::plnav::test::expect_docs_table("run.md", "experiment keys", table);
  // Every section's keys are rows, the fgo module's with the experiment's defaults.
  for (const char* row :
       {"| `name` |", "| `inputs.rover_obs` |", "| `inputs.nav` |", "| `base` |", "| `ls` |",
        "| `fgo` |", "| `fgo.init` |", "| `fgo.tc` |", "| `fgo.noise.gyro_arw_deg_sqrt_h` |",
        "| `fgo.lever_arm_frd_m` |", "| `fgo.solver.position_cov_scale` |",
        "| `fgo.tight.prior_clock_m` |", "| `evaluation.plot_window_s` |", "| `configurations` |",
        "| `outputs.trajectories` |"})
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  for (const char* absent :
       {"`fgo.imu", "`fgo.positions", "`fgo.gnss", "`fgo.output", "`fgo.coupling`"})
    EXPECT_EQ(table.find(absent), std::string::npos) << absent;
  EXPECT_NE(table.find("`[0, 0, -0.1249]`"), std::string::npos) << "the experiment's lever arm";
}

TEST(ExperimentSchema, PlnavRunPrintsTheResolvedExperiment) {
  const fs::path exe = fs::path(PLNAV_BINARY_DIR) / "plnav";
  if (!fs::exists(exe)) GTEST_SKIP() << "CLI not built";
  // A window past the data stops the run after the print (at load_recording), in a second.
  const std::string text =
      test::replace_once(non_default_experiment(), "duration_s: 60", "duration_s: 100000");
  const exp::Experiment e = load_text("schema_cli.yaml", text);
  const fs::path dir = test::temp_dir("experiment_schema_cli");
  const std::string cmd = fmt::format("'{}' run '{}' --out '{}' > '{}' 2>&1", exe.string(),
                                      (test::simulated_default() / "schema_cli.yaml").string(),
                                      (dir / "out").string(), (dir / "log.txt").string());
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string log = test::read_file(dir / "log.txt");
  const std::string head = "plnav run: resolved experiment\n";
  const size_t at = log.find(head);
  ASSERT_NE(at, std::string::npos) << log;
  std::string printed;
  std::istringstream in(log.substr(at + head.size()));
  for (std::string line; std::getline(in, line) && line.rfind("plnav run", 0) != 0;)
    printed += line + "\n";
  EXPECT_EQ(printed, exp::describe_experiment(e));
  test::write_file(dir / "printed.yaml", printed);
  expect_same(e, exp::load_experiment((dir / "printed.yaml").string()));
}

}  // namespace
}  // namespace plnav
