// plnav run's ablation rows (fgo.ablations: lc_doppler, tc_no_doppler) and the TC consistency
// figures (chi2/dof per factor type, NEES) on the simulated default, against the simulator's
// truth; docs/run.md "Ablations", docs/fgo.md "Consistency checks".
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/eval/results.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/exp/runner.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

struct AblationInputs {
  exp::Experiment e;
  exp::LoadedRecording rec;
};

const AblationInputs& ablation_inputs() {
  static const AblationInputs x = [] {
    AblationInputs l;
    l.e = exp::load_experiment((test::simulated_default() / "experiment.yaml").string());
    l.rec = exp::load_recording(l.e);
    return l;
  }();
  return x;
}

const exp::SeedRun& ablation_default_run() {
  static const exp::SeedRun run = exp::run_experiment(ablation_inputs().e, ablation_inputs().rec);
  return run;
}

/// Mean norm (m/s) of the fused velocity (IMU centre) minus the truth's antenna velocity at the
/// evaluated epochs; the lever-arm term is below 0.02 m/s here (0.125 m x < 0.15 rad/s).
double mean_velocity_error(const exp::FusedRun& f, const exp::SeedRun& run) {
  double sum = 0.0;
  long n = 0;
  for (const TrajectoryPoint& p : f.traj) {
    if (p.time < run.window_start - 1e-3 || p.time > run.window_end + 1e-3) continue;
    for (const TrajectoryPoint& t : run.truth)
      if (std::abs(t.time - p.time) < 1e-3) {
        sum += (p.v_ecef_m_s - t.v_ecef_m_s).norm();
        ++n;
        break;
      }
  }
  return n ? sum / static_cast<double>(n) : std::nan("");
}

TEST(Ablations, DefaultRunHasBothRowsInTableOrder) {
  const exp::SeedRun& run = ablation_default_run();
  ASSERT_EQ(run.configurations.size(), 4u);
  for (const exp::ConfigurationRun& r : run.configurations) {
    ASSERT_TRUE(r.lc.ran() && r.lc_doppler.ran() && r.tc.ran() && r.tc_no_doppler.ran())
        << r.config.name;
    // The same epochs in the table metrics.
    EXPECT_EQ(r.lc_doppler.metrics.epochs, r.lc.metrics.epochs);
    EXPECT_EQ(r.tc_no_doppler.metrics.epochs, r.tc.metrics.epochs);
    // Every LS fix of the default has >= 4 range rates (4 GPS + the PLs): all get a velocity.
    EXPECT_NE(r.lc_doppler.summary.find("111 of 111 fixes with a Doppler velocity"),
              std::string::npos)
        << r.lc_doppler.summary;
    EXPECT_NE(r.tc_no_doppler.summary.find(" 0 range-rate factors"), std::string::npos)
        << r.tc_no_doppler.summary;
    EXPECT_EQ(r.tc_no_doppler.summary.find(" 0 pseudorange"), std::string::npos);
    // The Doppler reaches the smoothers: their velocity is closer to the truth. Seed 1 of the
    // u-blox-class default (issue 18: the simulator's Doppler has a speed-dependent multipath
    // rate, twice as large for PLs, which the estimator's one range-rate sigma does not know),
    // with issue 19's robust auto-init heading: LC+D / FGO 0.93 (GPS), 0.54 (GPS+2PL), 0.49
    // (GPS+PL01), but 1.39 with PL02 alone (its near-field range rate, weighted like a
    // satellite's, pulls the per-epoch velocity LS; the TC, which sees it next to the IMU,
    // gains); TC / TC-D 0.93, 0.55, 0.60, 0.77. (Before the init fix the GPS rows were 0.83 /
    // 0.84: part of the Doppler's gain there made up for a poor initial heading, which the runs
    // without Doppler no longer have.) Bound 0.97: a Doppler that did not reach the smoother
    // leaves the ratio at 1 (tc_no_doppler equals FGO to 1 %), the worst bounded row is 0.93;
    // PL02's LC+D velocity is printed, not bounded.
    const double v_lc = mean_velocity_error(r.lc, run);
    const double v_lcd = mean_velocity_error(r.lc_doppler, run);
    const double v_tcd = mean_velocity_error(r.tc_no_doppler, run);
    const double v_tc = mean_velocity_error(r.tc, run);
    std::printf("%s: mean velocity error FGO %.3f, LC+D %.3f, TC %.3f, TC-D %.3f m/s\n",
                r.config.name.c_str(), v_lc, v_lcd, v_tc, v_tcd);
    if (r.config.name != "GPS+PL02") {
      EXPECT_LT(v_lcd, 0.97 * v_lc) << r.config.name;
    }
    EXPECT_LT(v_tc, 0.97 * v_tcd) << r.config.name;
  }
  ExperimentResults res;
  res.experiment = "parking_lot";
  exp::add_to_results(run, res);
  const ConfigurationResult& c = res.configurations.front();
  ASSERT_EQ(c.algs.size(), 5u);
  const char* order[] = {"ls", "fgo", "lc_doppler", "tc", "tc_no_doppler"};
  for (size_t k = 0; k < 5; ++k)
    EXPECT_EQ(c.algs[k].alg, order[k]);
  const std::string table = results_text(res);
  EXPECT_NE(table.find("LC+D"), std::string::npos) << table;
  EXPECT_NE(table.find("TC-D"), std::string::npos) << table;
  // results.json keeps the keys and reads back in the same order.
  const ExperimentResults back = results_from_json(results_json(res), "mem");
  for (size_t k = 0; k < 5; ++k)
    EXPECT_EQ(back.configurations.front().algs[k].alg, order[k]);
}

TEST(Ablations, SwitchOffDropsTheRows) {
  const fs::path p = test::simulated_default() / "abl_off.yaml";
  test::write_file(p, test::emitted() + "fgo:\n  ablations: false\n");
  const exp::Experiment e = exp::load_experiment(p.string());
  EXPECT_FALSE(e.fgo.ablations);
  exp::Experiment one = e;
  one.configurations.resize(1);
  const exp::SeedRun run = exp::run_experiment(one, ablation_inputs().rec);
  EXPECT_TRUE(run.configurations[0].tc.ran());
  EXPECT_FALSE(run.configurations[0].lc_doppler.ran());
  EXPECT_FALSE(run.configurations[0].tc_no_doppler.ran());
  // Same TC and FGO as with the ablations on.
  EXPECT_EQ(run.configurations[0].tc.metrics.mae_3d_m,
            ablation_default_run().configurations[0].tc.metrics.mae_3d_m);
  EXPECT_EQ(run.configurations[0].lc.metrics.mae_3d_m,
            ablation_default_run().configurations[0].lc.metrics.mae_3d_m);
  EXPECT_TRUE(ablation_inputs().e.fgo.ablations);  // on by default
  const fs::path bad = test::simulated_default() / "abl_bad.yaml";
  const std::string text = test::emitted() + "fgo:\n  ablations: maybe\n";
  test::write_file(bad, text);
  try {
    exp::load_experiment(bad.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.file(), bad.string());
    EXPECT_NE(std::string(ex.what()).find("ablations"), std::string::npos) << ex.what();
  }
}

// Default sigmas: the chi2/dof (sum of squared whitened residuals / factor count) of both
// factor types is far from the > 5 of the warning. Range rates: about 1 less what the states
// absorb, more where the simulator's multipath rate exceeds the class sigma (seed 1 of the
// u-blox default: 1.12-1.72); bound [0.3, 3]. Pseudoranges: the class's AR(1) inflation
// (pseudorange_sigma_scale 5.48, docs/fgo.md) trades the white-noise chi2 for the variance
// of correlated multipath, so their chi2/dof sits well below 1 by design (measured 0.19-0.25;
// 1/5.48^2 = 0.033 for white errors of the class sigma); bound [0.1, 2].
TEST(Consistency, DefaultIsNearItsExpectationAndReported) {
  const exp::SeedRun& run = ablation_default_run();
  for (const exp::ConfigurationRun& r : run.configurations) {
    const exp::Consistency& c = r.tc.consistency;
    ASSERT_TRUE(c.ran) << r.config.name;
    std::printf("%s: chi2/dof pseudorange %.3f, range rate %.3f, NEES %.2f (%ld epochs)\n",
                r.config.name.c_str(), c.pseudorange_chi2, c.range_rate_chi2, c.nees,
                c.nees_epochs);
    EXPECT_GT(c.pseudorange_chi2, 0.1) << r.config.name;
    EXPECT_LT(c.pseudorange_chi2, 2.0) << r.config.name;
    EXPECT_GT(c.range_rate_chi2, 0.3) << r.config.name;
    EXPECT_LT(c.range_rate_chi2, 3.0) << r.config.name;
    EXPECT_EQ(r.tc.summary.find("chi2/dof 0"), std::string::npos);
    EXPECT_EQ(r.tc.summary.find("warning: range-rate"), std::string::npos) << r.tc.summary;
    // The NEES exists at every evaluated epoch (full covariance), is finite and positive.
    EXPECT_EQ(c.nees_epochs, r.tc.metrics.epochs) << r.config.name;
    EXPECT_TRUE(std::isfinite(c.nees) && c.nees > 0.0) << r.config.name;
    EXPECT_EQ(r.tc.cov_enu_m2.size(), r.tc.traj.size());
  }
  // results.json per configuration.
  exp::CampaignOptions opt;
  const exp::CampaignResult camp = exp::run_campaign(ablation_inputs().e, opt);
  const nlohmann::json j = nlohmann::json::parse(exp::campaign_json(camp));
  for (const auto& jc : j["configurations"]) {
    ASSERT_TRUE(jc.contains("tc_consistency")) << jc["name"];
    const auto& t = jc["tc_consistency"];
    EXPECT_TRUE(t["pseudorange_chi2_dof"].is_number());
    EXPECT_TRUE(t["range_rate_chi2_dof"].is_number());
    EXPECT_TRUE(t["nees"].is_number());
    EXPECT_EQ(t["nees_epochs"].get<long>(), 81);
    EXPECT_TRUE(jc.contains("lc_doppler") && jc.contains("tc_no_doppler"));
  }
}

// A range-rate sigma 30x too small (0.001 m/s against the simulated ~0.03 m/s) must show as
// chi2/dof >> 1 for the range rates (expected ~(0.03/0.001)^2 x 0.65 ~ 600 if nothing moved;
// asserted > 25, five times the warning level) and as the warning line in the TC summary.
TEST(Consistency, OverConfidentDopplerSigmaWarns) {
  exp::Experiment e = ablation_inputs().e;
  e.configurations.resize(2);  // GPS, GPS+2PL
  e.fgo.tight.doppler_sigma_m_s = 0.001;
  e.fgo.ablations = false;
  const exp::SeedRun run = exp::run_experiment(e, ablation_inputs().rec);
  for (const exp::ConfigurationRun& r : run.configurations) {
    const exp::Consistency& c = r.tc.consistency;
    std::printf("%s, doppler sigma 0.001 m/s: chi2/dof range rate %.1f, pseudorange %.2f\n",
                r.config.name.c_str(), c.range_rate_chi2, c.pseudorange_chi2);
    EXPECT_GT(c.range_rate_chi2, 25.0) << r.config.name;
    EXPECT_NE(r.tc.summary.find("warning: range-rate chi2/dof"), std::string::npos) << r.tc.summary;
    EXPECT_NE(r.tc.summary.find("tight.doppler_sigma_m_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace plnav
