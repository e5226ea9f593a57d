// The options of the simulated world around the receiver classes: NLOS reception behind the
// rover's sky mask, survey errors of base and PL coordinates, PL phase-centre offsets, the
// removed pseudolites[].sigma_m key, and written files that carry no error-model value.
#include <cmath>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"
#include "scenario_files.hpp"

namespace plnav::sim {
namespace {
namespace sim_options_test {

const std::string kDir = test::source_path("examples/parking_lot/");
const double kLambda = kSpeedOfLight_m_s / kFreqL1_Hz;
const test::ScenarioFiles kSimOptionsFiles{"sim_options_"};

Scenario short_example() {
  Scenario sc = load_scenario(kDir + "scenario.yaml");
  sc.settling_s = 5.0;
  sc.duration_s = 20.0;
  sc.trajectory.segments = {ManoeuvreSegment::speed_change(3.0, 5.0),
                            ManoeuvreSegment::cruise(15.0)};
  return sc;
}

TEST(SimOptions, PseudoliteSigmaKeyIsAnEstimatorSetting) {
  const std::string t =
      std::regex_replace(test::parking_lot_scenario_text(), std::regex("    sat: E52\n"),
                         "    sat: E52\n    sigma_m: 1.8\n");
  const InputError e = kSimOptionsFiles.load_error("pl_sigma", t);
  EXPECT_EQ(e.line(), test::line_of(t, "sigma_m: 1.8"));
  EXPECT_NE(std::string(e.what()).find("ls.pl_sigma_m"), std::string::npos) << e.what();
}

TEST(SimOptions, GlobalThermalNeedsAnIdealReceiver) {
  const std::string th = "errors:\n  thermal: {doppler_sigma_hz: 0.1}\n";
  std::string t =
      std::regex_replace(test::parking_lot_scenario_text(), std::regex("errors:\n"), th);
  const InputError e = kSimOptionsFiles.load_error("thermal", t);
  EXPECT_EQ(e.line(), test::line_of(t, "thermal:"));
  EXPECT_NE(std::string(e.what()).find("errors.rover.thermal"), std::string::npos) << e.what();
  // With one ideal receiver it is that receiver's noise.
  t = std::regex_replace(t, std::regex("  base: .*\n    receiver_class: ublox"),
                         "  base:\n    receiver_class: ideal");
  const Scenario s = load_scenario(kSimOptionsFiles.write("thermal_ideal", t));
  EXPECT_DOUBLE_EQ(s.base_errors.thermal.doppler_sigma_hz, 0.1);
  EXPECT_EQ(s.rover_errors.doppler.model, DopplerNoiseModel::kFll);
}

TEST(SimOptions, ClassValuesOverriddenPerKey) {
  std::string t = std::regex_replace(
      test::parking_lot_scenario_text(), std::regex("  rover: .*\n    receiver_class: ublox\n"),
      "  rover:\n    receiver_class: ublox\n    doppler: {loop_bandwidth_hz: 5, multipath: "
      "{speed_gain: 0.1}}\n    thermal: {code_sigma_at_ref_m: 0.5}\n"
      "    clock: {h0_s: 8e-19, bias_m: 100}\n");
  const Scenario s = load_scenario(kSimOptionsFiles.write("override", t));
  const ReceiverErrors& r = s.rover_errors;
  EXPECT_DOUBLE_EQ(r.doppler.loop_bandwidth_hz, 5.0);
  EXPECT_DOUBLE_EQ(r.doppler.multipath.speed_gain, 0.1);
  EXPECT_DOUBLE_EQ(r.doppler.multipath.pl_factor, 2.0);  // the class value stays
  EXPECT_DOUBLE_EQ(r.thermal.code_sigma_at_ref_m, 0.5);
  EXPECT_DOUBLE_EQ(r.thermal.phase_sigma_m, 0.003);
  // sqrt(c^2 h0 / 2) with h0 = 8e-19: 2x the class value of h0 = 2e-19.
  EXPECT_NEAR(r.clock.bias_rw_m_sqrt_s, kSpeedOfLight_m_s * std::sqrt(4e-19), 1e-12);
  EXPECT_TRUE(r.clock_bias_given);
  EXPECT_FALSE(r.clock_drift_given);
  EXPECT_EQ(r.clock_class.behaviour, ClockBehaviour::kMsJumps);
  // A ms_jumps clock cannot start beyond 0.5 ms.
  t = std::regex_replace(t, std::regex("bias_m: 100"), "bias_m: 150000");
  EXPECT_EQ(kSimOptionsFiles.load_error("big_bias", t).line(), test::line_of(t, "bias_m: 150000"));
  t = std::regex_replace(t, std::regex("receiver_class: ublox\n    doppler"),
                         "receiver_class: trimble\n    doppler");
  EXPECT_EQ(kSimOptionsFiles.load_error("bad_class", t).line(), test::line_of(t, "trimble"));
}

TEST(SimOptions, BadClassKeysNameTheirLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"    nlos: {probability: 1.5}\n", "errors.rover.nlos.probability"},
      {"    doppler: {integration_s: 0}\n", "errors.rover.doppler.integration_s"},
      {"    doppler: {model: pll}\n", "errors.rover.doppler.model"},
      {"    doppler: {multipath: {speed: 1}}\n", "unknown key 'speed'"},
      {"    clock: {behaviour: jumpy}\n", "errors.rover.clock.behaviour"},
      {"    clock: {steering_tau_s: 0}\n", "errors.rover.clock.steering_tau_s"},
      {"    thermal: {phase_sigma_m: -1}\n", "errors.rover.thermal.phase_sigma_m"},
  };
  for (const auto& [entry, what] : cases) {
    const std::string t = std::regex_replace(test::parking_lot_scenario_text(),
                                             std::regex("  rover: .*\n    receiver_class: ublox\n"),
                                             "  rover:\n    receiver_class: ublox\n" + entry);
    const InputError e = kSimOptionsFiles.load_error("bad_class_key", t);
    EXPECT_EQ(e.line(), test::line_of(t, entry.substr(4, entry.size() - 5))) << entry;
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  const std::string t =
      std::regex_replace(test::parking_lot_scenario_text(), std::regex("errors:\n"),
                         "errors:\n  survey: {base_sigma_m: -0.1}\n");
  EXPECT_EQ(kSimOptionsFiles.load_error("bad_survey", t).line(), test::line_of(t, "survey:"));
}

TEST(SimOptions, WrittenFilesCarryNoErrorModelValue) {
  Scenario sc = short_example();
  sc.survey = {0.02, 0.03, 0.05};
  const SiteTruth sites = draw_site_truth(sc);
  for (const std::string& text :
       {pl_config_yaml(sc, sites), experiment_yaml(sc, "brdc0010.22n", sites)}) {
    const std::string body = std::regex_replace(text, std::regex("#[^\n]*\n"), "");
    for (const char* word : {"sigma", "tau", "drift", "multipath", "doppler", "thermal", "h0",
                             "receiver_class", "noise", "survey", "phase_centre"})
      EXPECT_EQ(body.find(word), std::string::npos) << word << " in\n" << body;
    // The one clock value is the a-priori 0 (the receiver is not told the PL clocks).
    EXPECT_EQ(std::regex_replace(body, std::regex("clock_bias_m: 0.0"), "").find("clock"),
              std::string::npos);
  }
}

TEST(SimOptions, SurveyErrorsGoToTheFilesOnly) {
  PLNAV_DATA_OR_SKIP(data, "igs_brdc_2022001");
  Scenario sc = short_example();
  const Eigen::Vector3d base_err(0.01, -0.02, 0.03), pl_err(-0.04, 0.0, 0.02);
  sc.base_survey_error_enu_m = base_err;
  sc.pseudolites[0].survey_error_enu_m = pl_err;
  const SiteTruth t = draw_site_truth(sc);
  const Eigen::Matrix3d R = EnuFrame(ecef_from_llh(sc.origin)).rot_enu_ecef();  // ENU <- ECEF
  EXPECT_LT((R * (t.base_surveyed_ecef_m - sc.base_ecef_m) - base_err).norm(), 1e-9);
  EXPECT_LT((R * (t.pl_surveyed_ecef_m[0] - sc.pseudolites[0].position_ecef_m) - pl_err).norm(),
            1e-9);
  EXPECT_EQ(t.pl_surveyed_ecef_m[1], sc.pseudolites[1].position_ecef_m);  // sigma 0: none
  EXPECT_EQ(t.pl_phase_centre_ecef_m[0], sc.pseudolites[0].position_ecef_m);
  const YAML::Node e = YAML::Load(experiment_yaml(sc, "nav", t));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(e["base"]["ecef_m"][i].as<double>(), t.base_surveyed_ecef_m[i], 1e-4);
  const YAML::Node p = YAML::Load(pl_config_yaml(sc, t));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(p["pseudolites"][0]["ecef_m"][i].as<double>(), t.pl_surveyed_ecef_m[0][i], 1e-4);
  // The observations do not depend on the survey: the signals come from the true positions.
  Scenario exact = sc;
  exact.base_survey_error_enu_m.reset();
  exact.pseudolites[0].survey_error_enu_m.reset();
  const Simulation a = simulate(sc, {.noise = false}), b = simulate(exact, {.noise = false});
  ASSERT_EQ(a.rover.obs.epochs.size(), b.rover.obs.epochs.size());
  for (size_t k = 0; k < a.rover.obs.epochs.size(); ++k)
    for (size_t i = 0; i < a.rover.obs.epochs[k].sats.size(); ++i)
      EXPECT_EQ(a.rover.obs.epochs[k].sats[i].values[0].value,
                b.rover.obs.epochs[k].sats[i].values[0].value);
}

TEST(SimOptions, DrawnSurveyErrorsHaveTheirSigma) {
  Scenario sc = short_example();
  sc.survey = {0.02, 0.0, 0.05};
  double base_sq = 0.0, pc_sq = 0.0;
  constexpr int kSeeds = 2000;
  const Eigen::Matrix3d R = EnuFrame(ecef_from_llh(sc.origin)).rot_enu_ecef();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.seed = static_cast<uint64_t>(seed);
    const SiteTruth t = draw_site_truth(sc);
    base_sq += (R * (t.base_surveyed_ecef_m - sc.base_ecef_m)).squaredNorm();
    pc_sq += (R * (t.pl_phase_centre_ecef_m[1] - sc.pseudolites[1].position_ecef_m)).squaredNorm();
    EXPECT_EQ(t.pl_surveyed_ecef_m[0], sc.pseudolites[0].position_ecef_m);  // pl_sigma_m 0
  }
  // 3 axes x 2000 seeds = 6000 samples: relative sigma of the sample sd 0.9 %; 4 % bound.
  EXPECT_NEAR(std::sqrt(base_sq / (3.0 * kSeeds)), 0.02, 0.04 * 0.02);
  EXPECT_NEAR(std::sqrt(pc_sq / (3.0 * kSeeds)), 0.05, 0.04 * 0.05);
}

TEST(SimOptions, PhaseCentreOffsetMovesTheSignalOnly) {
  PLNAV_DATA_OR_SKIP(data, "igs_brdc_2022001");
  Scenario sc = short_example();
  const Eigen::Vector3d off(0.3, -0.2, 0.1);
  sc.pseudolites[1].phase_centre_offset_enu_m = off;
  Scenario exact = sc;
  exact.pseudolites[1].phase_centre_offset_enu_m.reset();
  const Simulation a = simulate(sc, {.noise = false}), b = simulate(exact, {.noise = false});
  const Eigen::Vector3d pc = a.sites.pl_phase_centre_ecef_m[1];
  const Eigen::Vector3d arp = sc.pseudolites[1].position_ecef_m;
  EXPECT_EQ(a.sites.pl_surveyed_ecef_m[1], arp);  // pl.yaml keeps the surveyed antenna
  for (size_t k = 0; k < a.rover.obs.epochs.size(); ++k) {
    const Eigen::Vector3d r = a.truth[k].p_ant_ecef_m;
    for (size_t i = 0; i < a.rover.obs.epochs[k].sats.size(); ++i) {
      const auto& sa = a.rover.obs.epochs[k].sats[i];
      const double d = sa.values[0].value - b.rover.obs.epochs[k].sats[i].values[0].value;
      // Only E52 moves, by the change of the geometric range (the truth point is the epoch tag,
      // 5 us and < 0.1 mm of travel away from the reception instant).
      const double expect =
          sa.sat == sc.pseudolites[1].sat ? (pc - r).norm() - (arp - r).norm() : 0.0;
      EXPECT_NEAR(d, expect, 1e-3) << sa.sat.to_string();
    }
  }
}

TEST(SimOptions, NlosBehindTheSkyMask) {
  PLNAV_DATA_OR_SKIP(data, "igs_brdc_2022001");
  Scenario direct = short_example();
  for (ReceiverErrors* e : {&direct.rover_errors, &direct.base_errors})
    e->clock_bias_given = e->clock_drift_given = true;  // clocks at 0 + random walk
  Scenario masked = direct;
  // 5..15 s of the drive: everything below 80 deg hidden (G29 at 88 deg stays direct).
  SkyMaskWindow w;
  w.window = {5.0, 10.0, 0};
  w.sectors = {{0.0, 2.0 * kPi, 80.0 * kDegToRad}};
  masked.rover_sky_mask = {w};
  masked.rover_errors.nlos = {1.0, 10.0, 6.0};
  const Simulation a = simulate(masked, {.noise = false}), b = simulate(direct, {.noise = false});
  int reflected = 0;
  for (size_t k = 0; k < a.rover.obs.epochs.size(); ++k) {
    const auto& sa = a.rover.obs.epochs[k].sats;
    const auto& sb = b.rover.obs.epochs[k].sats;
    ASSERT_EQ(sa.size(), sb.size()) << "probability 1: every hidden satellite still received";
    for (size_t i = 0; i < sa.size(); ++i) {
      const double dp = sa[i].values[0].value - sb[i].values[0].value;
      const double t_drive = static_cast<double>(k) - 5.0;
      const bool hidden = sa[i].sat.sys == GnssSystem::kGps && t_drive >= 5.0 && t_drive < 15.0 &&
                          sa[i].values[3].value < sb[i].values[3].value;
      if (!hidden) {
        EXPECT_EQ(dp, 0.0) << k << " " << sa[i].sat.to_string();
        continue;
      }
      ++reflected;
      EXPECT_GT(dp, 0.0);  // a longer path
      EXPECT_NEAR(sb[i].values[3].value - sa[i].values[3].value, 6.0, 1e-3);
      // The phase carries the same excess (plus a new integer ambiguity: a new track).
      const double cycles = (sa[i].values[1].value - sb[i].values[1].value) - dp / kLambda;
      EXPECT_NEAR(cycles, std::round(cycles), 1e-3);
    }
  }
  EXPECT_GT(reflected, 40);  // ~7 satellites x 10 epochs
  // Probability 0: the hidden satellites are not received (the former behaviour).
  masked.rover_errors.nlos.probability = 0.0;
  const Simulation c = simulate(masked, {.noise = false});
  EXPECT_LT(c.rover.obs.epochs[12].sats.size(), b.rover.obs.epochs[12].sats.size());
}

}  // namespace sim_options_test
}  // namespace
}  // namespace plnav::sim
