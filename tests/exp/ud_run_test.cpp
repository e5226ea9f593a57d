// Issue 21 acceptance bullet 2: `plnav run` on the simulated default without a base (use_base:
// false, `plnav run --no-base`): TC runs undifferenced (TC-UD) in every configuration with the
// rover class's undifferenced tight defaults, the two PL clocks estimated as random walks, and
// the bad-input cases of the PL clocks. Truth: the simulator's trajectory and, for the PL clocks,
// the scenario's clock lines (truth side, never given to the estimator).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// The simulated default (seed 1) as `plnav run --no-base` sets it up.
exp::Experiment without_base(const fs::path& experiment_yaml) {
  exp::Experiment e = exp::load_experiment(experiment_yaml.string());
  e.use_base = false;
  exp::apply_undifferenced_defaults(e);
  return e;
}

struct UdDefault {
  exp::Experiment e;
  exp::LoadedRecording rec;
  exp::SeedRun run;
  static const UdDefault& get() {
    static const UdDefault d = [] {
      UdDefault x;
      x.e = without_base(test::simulated_default() / "experiment.yaml");
      x.rec = exp::load_recording(x.e);
      x.run = exp::run_experiment(x.e, x.rec);
      return x;
    }();
    return d;
  }
};

TEST(UndifferencedRun, NoBaseReadAndTheRoverClassUdTightDefaults) {
  const UdDefault& d = UdDefault::get();
  EXPECT_TRUE(exp::undifferenced(d.e));
  EXPECT_EQ(d.rec.base, nullptr);
  fgo::TightOptions want = exp::default_tight_options(d.e.classes);
  fgo::set_undifferenced_defaults(receiver_class("ublox"), want);
  const fgo::TightOptions& t = d.e.fgo.tight;
  EXPECT_EQ(t.clock_white_frequency_m_sqrt_s, want.clock_white_frequency_m_sqrt_s);
  EXPECT_EQ(t.clock_random_walk_frequency_m_s_sqrt_s, want.clock_random_walk_frequency_m_s_sqrt_s);
  EXPECT_EQ(t.doppler_sigma_m_s, want.doppler_sigma_m_s);
  EXPECT_EQ(t.pseudorange_sigma_scale, want.pseudorange_sigma_scale);
  EXPECT_EQ(t.prior_clock_drift_m_s, fgo::kUdPriorClockDrift_m_s);
  // The rover's own clock, not the rover + base sum of single differences (sqrt 2 larger).
  const fgo::TightOptions sd = exp::default_tight_options(d.e.classes);
  EXPECT_NEAR(sd.clock_white_frequency_m_sqrt_s / t.clock_white_frequency_m_sqrt_s, std::sqrt(2.0),
              1e-9);
  EXPECT_TRUE(t.estimate_pl_clock);
}

TEST(UndifferencedRun, UseBaseFalseKeyAndExplicitTightKeysWin) {
  const fs::path dir = test::temp_dir("exp_ud_keys");
  std::string text = test::emitted();
  text = std::regex_replace(text, std::regex("\n(name: [^\n]*)\n"), "\n$1\nuse_base: false\n",
                            std::regex_constants::format_first_only);
  test::write_file(dir / "experiment.yaml",
                   text + "\nfgo:\n  tight:\n    doppler_sigma_m_s: 0.5\n");
  // Relative paths of the emitted file: read it from the simulated folder's copy.
  const fs::path file = test::simulated_default() / "ud_keys_experiment.yaml";
  fs::copy_file(dir / "experiment.yaml", file, fs::copy_options::overwrite_existing);
  const exp::Experiment e = exp::load_experiment(file.string());
  EXPECT_FALSE(e.use_base);
  EXPECT_EQ(e.fgo.tight.doppler_sigma_m_s, 0.5);  // explicit: kept
  const exp::Experiment& ud = UdDefault::get().e;
  EXPECT_EQ(e.fgo.tight.clock_white_frequency_m_sqrt_s,
            ud.fgo.tight.clock_white_frequency_m_sqrt_s);
  // The resolved experiment says use_base: false and loads back the same.
  const std::string described = exp::describe_experiment(e);
  EXPECT_NE(described.find("use_base: false"), std::string::npos);
}

// Seed 1 without a base, 3D MAE (m) at the LS epochs (this build):
//   GPS      LS 7.91  FGO 3.15  LC+D 3.06  TC-UD 3.07  TC-D 3.15
//   GPS+2PL  LS 4.89  FGO 1.47  LC+D 1.37  TC-UD 2.82  TC-D 2.90
//   GPS+PL01 LS 5.39  FGO 2.00  LC+D 1.96  TC-UD 2.82  TC-D 2.91
//   GPS+PL02 LS 6.94  FGO 3.82  LC+D 3.71  TC-UD 2.94  TC-D 3.01
// (PL clocks estimated, so the PL range rates are left out.) TC-UD is below LS (SPP) everywhere.
// Against LC+D one seed is not a relation: over 20 seeds (docs/fgo.md "Undifferenced: 20
// seeds") the means are TC-UD / LC+D 0.96-1.06 with PLs, and seed 1 with both PLs is the
// worst kind (2.06). The bound 2.2 x LC+D holds for seed 1 in every configuration and catches a
// TC-UD that breaks (an unestimated PL clock, wrong clock densities: several times LC+D).
TEST(UndifferencedRun, TcUdRunsEveryConfigurationBelowSppWithinBoundOfLcd) {
  const UdDefault& d = UdDefault::get();
  ASSERT_EQ(d.run.configurations.size(), 4u);
  for (const exp::ConfigurationRun& r : d.run.configurations) {
    ASSERT_TRUE(r.tc.ran()) << r.config.name << ": " << r.tc.summary;
    ASSERT_TRUE(r.lc_doppler.ran()) << r.config.name << ": " << r.lc_doppler.summary;
    ASSERT_TRUE(r.tc_no_doppler.ran()) << r.config.name;
    EXPECT_NE(r.tc.summary.find("tc (undifferenced)"), std::string::npos) << r.tc.summary;
    const double ls = r.ls_metrics.mae_3d_m, lc = r.lc.metrics.mae_3d_m,
                 lcd = r.lc_doppler.metrics.mae_3d_m, tc = r.tc.metrics.mae_3d_m,
                 tcd = r.tc_no_doppler.metrics.mae_3d_m;
    std::cout << fmt::format(
        "{}: 3D MAE LS {:.2f} FGO {:.2f} LC+D {:.2f} TC-UD {:.2f} TC-D {:.2f}\n", r.config.name, ls,
        lc, lcd, tc, tcd);
    EXPECT_LT(tc, ls) << r.config.name;
    EXPECT_LE(tc, 2.2 * lcd) << r.config.name;
  }
}

/// One configuration's TC-UD run with its diagnostics (bias states).
exp::TcDiagnostics tc_ud(const exp::Experiment& e, const exp::LoadedRecording& rec,
                         const std::vector<std::string>& pls) {
  LsRunOptions lo = e.ls;
  lo.selection.all_pls = false;
  lo.selection.pls = pls;
  lo.keep_rows = true;
  const LsInputs in = exp::ls_inputs(rec);
  const LsRun ls = run_least_squares(in, lo);
  exp::TcDiagnostics diag;
  std::string s;
  (void)exp::run_tc_stage(e, rec, in, lo, ls, s, nullptr, &diag);
  return diag;
}

TEST(UndifferencedRun, TwoPlClocksEstimatedAsRandomWalksAgainstTheSimulatedClocks) {
  const UdDefault& d = UdDefault::get();
  const exp::TcDiagnostics diag = tc_ud(d.e, d.rec, {"PL01", "PL02"});
  ASSERT_EQ(diag.bias_names, (std::vector<std::string>{"PL01", "PL02"}));
  for (RowBias k : diag.bias_kinds)
    EXPECT_EQ(k, RowBias::kPlClock);
  ASSERT_FALSE(diag.nodes.empty());
  ASSERT_EQ(diag.nodes.size(), diag.node_t_s.size());
  // Truth side: the scenario's PL clocks (bias + drift t + random walk); the estimator's
  // pl.yaml says clock_bias_m 0. Pseudorange = range + receiver clock - PL clock
  // (predict_pseudolite_range), the state enters with +: state = -PL clock.
  const sim::Scenario sc = sim::load_scenario(test::default_scenario().string());
  const double t0 = d.rec.rover.epochs.front().time.seconds();
  for (size_t i = 0; i < 2; ++i) {
    const auto& clk = sc.pseudolites[i].clock;
    double sum = 0.0, lo = 1e9, hi = -1e9;
    for (size_t k = 0; k < diag.nodes.size(); ++k) {
      const double est = -diag.nodes[k].bias_m.at(i);
      const double truth = clk.bias_m + clk.drift_m_s * (diag.node_t_s[k] - t0);
      sum += est - truth;
      lo = std::min(lo, diag.nodes[k].bias_m[i]), hi = std::max(hi, diag.nodes[k].bias_m[i]);
    }
    const double mean_err = sum / static_cast<double>(diag.nodes.size());
    std::cout << fmt::format(
        "{}: mean (estimate - simulated clock) {:.2f} m; state {:.2f}..{:.2f} m\n",
        diag.bias_names[i], mean_err, lo, hi);
    // A random walk, not a constant: the state moves over the run (seed 1: PL01 -5.25..1.39,
    // PL02 1.44..4.53 m). Its mean against the simulated clock: seed 1 0.05 m (PL01), -0.23 m
    // (PL02). Bound 1.5 m: the rover's PL multipath (1.5 m, tau 10 s) over the ~110 nodes
    // leaves ~0.5 m (1 sigma) in a mean, the clock's own random walk (0.02 m/sqrt(s)) 0.2 m.
    EXPECT_GT(hi - lo, 0.1) << diag.bias_names[i];
    EXPECT_LT(std::abs(mean_err), 1.5) << diag.bias_names[i];
  }
}

/// The GPS+2PL configuration alone, TC only (no ablations).
exp::Experiment two_pl_only(exp::Experiment e) {
  e.configurations = {{"GPS+2PL", {"PL01", "PL02"}, 0}};
  e.fgo.ablations = false;
  return e;
}

// Bad input 1: estimate_pl_clock false with the simulated pl.yaml. Its clock_bias_m: 0 is a
// known clock, so TC-UD runs, without PL clock states; but the simulated PL clocks are 1.5 m
// and -2 m with +-0.01 m/s drift (1.5 -> 2.6 m and -2 -> -3.1 m over the run), left in the PL
// pseudoranges. What it does: the pseudorange residuals carry it (chi2/dof up, seed 1 0.288 ->
// 0.331), the position hardly: a 2-3 m bias is under a third of the PL code sigma (ls pl_sigma_m
// 1.73 x pseudorange_sigma_scale 5.48 = 9.5 m); and a synchronised PL keeps its range rate, which
// an estimated PL clock leaves out. 3D MAE with both PLs, 20 seeds: 1.95 m known-zero against
// 2.61 estimated (PL01 alone 2.25 / 2.68, PL02 2.18 / 2.70); seed 1: 1.58 against 2.82.
// Asserted: it runs, no bias state, the residual chi2 grows, the position stays below SPP and
// within 1.5x the estimated-clock run (a cap: the known-zero run is the better one here).
TEST(UndifferencedRun, KnownZeroPlClocksRunTheSimulatedClocksStayInTheResiduals) {
  const UdDefault& d = UdDefault::get();
  exp::Experiment e = two_pl_only(d.e);
  e.fgo.tight.estimate_pl_clock = false;
  const exp::SeedRun fixed = exp::run_experiment(e, d.rec);
  const exp::ConfigurationRun& k = fixed.configurations.at(0);
  const exp::ConfigurationRun& est = test::configuration(d.run, "GPS+2PL");
  ASSERT_TRUE(k.tc.ran()) << k.tc.summary;
  EXPECT_NE(k.tc.summary.find("bias states: none"), std::string::npos) << k.tc.summary;
  std::cout << fmt::format(
      "GPS+2PL TC-UD: PL clocks estimated: 3D MAE {:.2f} m, pseudorange chi2/dof {:.3f}; taken "
      "as 0: {:.2f} m, {:.3f}\n",
      est.tc.metrics.mae_3d_m, est.tc.consistency.pseudorange_chi2, k.tc.metrics.mae_3d_m,
      k.tc.consistency.pseudorange_chi2);
  EXPECT_GT(k.tc.consistency.pseudorange_chi2, est.tc.consistency.pseudorange_chi2);
  EXPECT_LT(k.tc.metrics.mae_3d_m, k.ls_metrics.mae_3d_m);
  EXPECT_LT(k.tc.metrics.mae_3d_m, 1.5 * est.tc.metrics.mae_3d_m);
}

// Bad input 2: a pl.yaml without clock_bias_m and estimate_pl_clock false: no PL clock at all,
// the clear error names pl.yaml (its line) and the PL.
TEST(UndifferencedRun, PlYamlWithoutClockBiasIsAnErrorNamingFileAndPl) {
  const UdDefault& d = UdDefault::get();
  const fs::path dir = test::temp_dir("exp_ud_no_clock");
  const std::string pl = std::regex_replace(test::read_file(test::simulated_default() / "pl.yaml"),
                                            std::regex("\n *clock_bias_m:[^\n]*"), "");
  ASSERT_EQ(pl.find("clock_bias_m:"), std::string::npos);
  const fs::path pl_file = dir / "pl.yaml";
  test::write_file(pl_file, pl);
  exp::Experiment e = two_pl_only(d.e);
  e.inputs.pl_config = pl_file.string();
  e.fgo.tight.estimate_pl_clock = false;
  const exp::LoadedRecording rec = exp::load_recording(e);
  try {
    (void)exp::run_experiment(e, rec);
    FAIL() << "no error";
  } catch (const InputError& ex) {
    const std::string what = ex.what();
    EXPECT_NE(what.find(pl_file.string() + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("pseudolite PL01 has no clock_bias_m"), std::string::npos) << what;
    EXPECT_NE(what.find("estimate_pl_clock"), std::string::npos) << what;
  }
  // With the PL clock states (the default) the same file runs.
  e.fgo.tight.estimate_pl_clock = true;
  EXPECT_TRUE(exp::run_experiment(e, rec).configurations.at(0).tc.ran());
}

// `plnav run --no-base`: the same run through the binary (resolved experiment, summary line).
TEST(UndifferencedRun, CliNoBaseFlag) {
  const fs::path dir = test::temp_dir("exp_ud_cli");
  const fs::path plnav = fs::path(PLNAV_BINARY_DIR) / "plnav";
  const std::string cmd =
      fmt::format("{} run {} --no-base --out {} > {} 2> {}", plnav.string(),
                  (test::simulated_default() / "experiment.yaml").string(), (dir / "out").string(),
                  (dir / "stdout.txt").string(), (dir / "stderr.txt").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir / "stderr.txt");
  const std::string err = test::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find("\nuse_base: false\n"), std::string::npos);
  // The resolved tight section has the UD clock density (the rover's own), not the SD sum.
  const double ud = UdDefault::get().e.fgo.tight.clock_white_frequency_m_sqrt_s;
  EXPECT_NE(err.find(fmt::format("clock_white_frequency_m_sqrt_s: {}", schema::number_text(ud))),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("GPS+2PL: tc (undifferenced): "), std::string::npos);
  EXPECT_NE(err.find("bias states: PL01 (PL clock, random walk)"), std::string::npos);
  const std::string table = test::read_file(dir / "stdout.txt");
  EXPECT_NE(table.find("TC-D"), std::string::npos) << table;
  EXPECT_NE(table.find("LC+D"), std::string::npos) << table;
}

}  // namespace
}  // namespace plnav
