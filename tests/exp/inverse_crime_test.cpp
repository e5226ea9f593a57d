// The inverse-crime guard of issue 18 item 2: the experiment runner never copies an error-model
// value of the scenario into the estimator. The default scenario is simulated, and again with
// every number of its error models perturbed (errors: thermal, C/N0, multipath, clocks;
// pseudolites' sigma and clock; the IMU's error model and preset); the estimator options the
// two written experiment.yaml files resolve to (LS weighting and selection, FGO noise, prior and
// position weighting, every TC option, and the PL sigmas as read from the written pl.yaml) must
// be bit-identical. By values, not by grepping the code. The receiver_class keys of experiment
// files are tested here too.
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/simulate_experiment.hpp"
#include "plnav/gnss/pl_config.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// A number times 1.3 (+0.01 so that a zero moves too); other scalars stay.
void perturb_scalar(YAML::Node n) {
  double v = 0.0;
  if (YAML::convert<double>::decode(n, v)) n = v * 1.3 + 0.01;
}

/// Every number under node perturbed; the IMU preset and the receiver classes swapped. Other
/// strings stay (model names, ids), and so does a seed.
void perturb(YAML::Node node) {
  if (node.IsScalar()) {
    perturb_scalar(node);
  } else if (node.IsMap()) {
    for (auto kv : node) {
      if (kv.first.Scalar() == "preset" && kv.second.IsScalar()) {
        kv.second = kv.second.Scalar() == "automotive" ? "adis16465" : "automotive";
      } else if (kv.first.Scalar() == "receiver_class" && kv.second.IsScalar()) {
        // The simulated receiver's class (its whole table of truth values) swapped too: the
        // estimator's class is the experiment's receiver_class, never the scenario's.
        kv.second = kv.second.Scalar() == "ublox" ? "sdr" : "ublox";
      } else if (kv.first.Scalar() != "seed") {
        perturb(kv.second);
      }
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i)
      perturb(node[i]);
  }
}

/// The scenario with its error models perturbed (geometry, trajectory, sky, timing kept).
std::string perturbed_scenario(const fs::path& dir) {
  YAML::Node sc = YAML::LoadFile(test::default_scenario().string());
  for (const char* section : {"errors", "imu"})
    if (sc[section]) perturb(sc[section]);
  // Every pseudolite key but its identity and surveyed position (sigma_m, clock, ...).
  for (auto pl : sc["pseudolites"])
    for (auto kv : pl) {
      const std::string key = kv.first.Scalar();
      if (key != "id" && key != "sat" && key.rfind("position", 0) != 0) perturb(kv.second);
    }
  fs::create_directories(dir);
  // The nav file is referenced relative to the scenario.
  fs::copy_file(test::default_scenario().parent_path() / sc["nav_file"].as<std::string>(),
                dir / sc["nav_file"].as<std::string>(), fs::copy_options::overwrite_existing);
  const fs::path out = dir / "scenario.yaml";
  YAML::Emitter em;
  em << sc;
  test::write_file(out, em.c_str());
  return out.string();
}

/// Every estimator option the runner resolves, as exact hex floats.
std::string estimator_options(const exp::Experiment& e) {
  std::string s;
  const auto add = [&s](const char* name, double v) { s += fmt::format("{} {:a}\n", name, v); };
  const LsRunOptions& l = e.ls;
  add("ls.sat_sigma_a_m", l.ls.sat_sigma_a_m);
  add("ls.sat_sigma_b_m", l.ls.sat_sigma_b_m);
  add("ls.pl_sigma_m", l.ls.pl_sigma_m);
  add("ls.min_weight_elevation_rad", l.ls.min_weight_elevation_rad);
  add("ls.chi2_false_alarm", l.ls.chi2_false_alarm);
  add("ls.chi2_mode", static_cast<double>(l.ls.chi2_mode));
  add("ls.max_gps", l.selection.max_gps);
  add("ls.elev_mask_rad", l.selection.elev_mask_rad);
  add("ls.smoothing_epochs", l.smoothing_epochs);
  add("ls.estimate_pl_bias", l.estimate_pl_bias);
  add("ls.match_tolerance_s", l.match_tolerance_s);
  const fgo::FgoOptions& o = e.fgo.options;
  add("fgo.gyro_noise", o.noise.gyro_noise_rad_s_sqrt_hz);
  add("fgo.accel_noise", o.noise.accel_noise_m_s2_sqrt_hz);
  add("fgo.gyro_bias_rw", o.noise.gyro_bias_rw_rad_s2_sqrt_hz);
  add("fgo.accel_bias_rw", o.noise.accel_bias_rw_m_s3_sqrt_hz);
  for (const double p : {o.prior.position_m, o.prior.velocity_m_s, o.prior.roll_pitch_rad,
                         o.prior.yaw_rad, o.prior.gyro_bias_rad_s, o.prior.accel_bias_m_s2})
    add("fgo.prior", p);
  add("fgo.position_cov_scale", o.position_cov_scale);
  add("fgo.loss_scale", o.loss_scale);
  add("fgo.gate_sigma", o.gate_sigma);
  for (int i = 0; i < 3; ++i)
    add("fgo.lever_arm", o.lever_arm_frd_m[i]);
  const fgo::TightOptions& t = e.fgo.tight;
  for (const double v :
       {t.clock_white_frequency_m_sqrt_s, t.clock_random_walk_frequency_m_s_sqrt_s, t.prior_clock_m,
        t.prior_clock_drift_m_s, t.pl_bias_rw_m_sqrt_s, t.prior_pl_bias_m, t.loss_scale,
        t.pseudorange_sigma_scale, t.doppler_sigma_m_s, t.system_bias_rw_m_sqrt_s,
        t.prior_system_bias_m, t.pl_clock_rw_m_sqrt_s, t.prior_pl_clock_m})
    add("tight", v);
  add("tight.doppler", t.use_doppler);
  add("tight.estimate_pl_bias", t.estimate_pl_bias);
  add("tight.estimate_pl_clock", t.estimate_pl_clock);
  s += "classes " + e.classes.rover_class + " " + e.classes.base_class + "\n";
  return s;
}

/// The PL sigma LS and TC use for each PL of the written pl.yaml (its sigma_m, else
/// ls.pl_sigma_m), and its clock bias.
std::string pl_sigmas(const exp::Experiment& e) {
  std::string s;
  for (const PseudoliteConfig& p : load_pl_config(e.inputs.pl_config).pseudolites)
    s +=
        fmt::format("{} {:a} {:a}\n", p.id, p.sigma_m.value_or(e.ls.ls.pl_sigma_m), p.clock_bias_m);
  return s;
}

/// The default scenario and its perturbed twin, simulated once (seed 1 both).
const std::pair<exp::Experiment, exp::Experiment>& simulated_pair() {
  static const std::pair<exp::Experiment, exp::Experiment> p = [] {
    const fs::path dir = test::temp_dir("inverse_crime");
    return std::pair{exp::simulate_experiment(test::default_scenario().string(), std::nullopt,
                                              (dir / "default").string()),
                     exp::simulate_experiment(perturbed_scenario(dir / "perturbed_scenario"),
                                              std::nullopt, (dir / "perturbed").string())};
  }();
  return p;
}

TEST(InverseCrime, EstimatorOptionsDoNotDependOnTheScenariosErrorModels) {
  const auto& [base, moved] = simulated_pair();
  // The perturbation reached the recording: the observations differ.
  ASSERT_NE(test::read_file(base.inputs.rover_obs), test::read_file(moved.inputs.rover_obs));
  EXPECT_EQ(estimator_options(base), estimator_options(moved));
  EXPECT_EQ(base.classes.rover_class, "ublox");
  // Control: the comparison sees an estimator-side change (another class) in the same files.
  const fs::path other = fs::path(base.path).parent_path() / "geodetic.yaml";
  test::write_file(other, test::read_file(base.path) + "receiver_class: geodetic\n");
  EXPECT_NE(estimator_options(exp::load_experiment(other.string())), estimator_options(base));
}

TEST(InverseCrime, PseudoliteSigmasDoNotComeFromTheScenario) {
  const auto& [base, moved] = simulated_pair();
  const std::string a = pl_sigmas(base), b = pl_sigmas(moved);
  // plnav simulate writes no PL weight into pl.yaml (issue 18): the LS / TC weight the PLs with
  // the estimator's ls.pl_sigma_m (receiver class), whatever the scenario's PL multipath.
  EXPECT_FALSE(
      std::regex_search(test::read_file(base.inputs.pl_config), std::regex("(^|\\n) *sigma_m:")));
  EXPECT_EQ(a, b);
}

TEST(ExperimentReceiverClass, KeysSetTheDefaultsAndExplicitKeysWin) {
  const fs::path dir = test::temp_dir("exp_receiver_class");
  const std::string head =
      "name: w\ninputs: {rover_obs: r.obs, base_obs: b.obs, nav: n.nav, imu: i.csv, truth: "
      "t.csv}\n"  // with a base: the class pair's single-difference defaults
      "configurations: [{name: GPS, pls: []}]\n";
  const auto load = [&](const std::string& file, const std::string& text) {
    test::write_file(dir / file, head + text);
    return exp::load_experiment_unchecked_files((dir / file).string());
  };
  const ReceiverClass geo = receiver_class("geodetic"), ub = receiver_class("ublox");
  const exp::Experiment g =
      load("g.yaml", "receiver_class: geodetic\nbase_receiver_class: ublox\n");
  EXPECT_EQ(g.classes.rover_class, "geodetic");
  EXPECT_EQ(g.classes.base_class, "ublox");
  EXPECT_NEAR(g.fgo.tight.doppler_sigma_m_s,
              std::hypot(geo.doppler_moving_m_s, ub.doppler_static_m_s), 1e-15);
  EXPECT_NEAR(g.ls.ls.sat_sigma_a_m,
              std::sqrt(0.5 * (geo.sat_sigma_a_m * geo.sat_sigma_a_m +
                               ub.sat_sigma_a_m * ub.sat_sigma_a_m)),
              1e-15);
  // geodetic's tau 5 s at 1 Hz: coth(0.1) = 10.03.
  EXPECT_NEAR(g.fgo.options.position_cov_scale, 1.0 / std::tanh(0.1), 1e-12);
  const exp::Experiment d = load("d.yaml", "");
  EXPECT_EQ(d.classes.rover_class, "ublox");
  EXPECT_EQ(d.classes.base_class, "ublox");
  EXPECT_EQ(d.fgo.options.position_cov_scale, default_receiver_pair().position_cov_scale);
  EXPECT_EQ(d.ls.ls.pl_sigma_m, default_receiver_pair().pl_sigma_m);
  // Explicit keys override the class, in the ls and fgo sections.
  const exp::Experiment x = load("x.yaml",
                                 "receiver_class: sdr\nls: {sat_sigma_a_m: 0.4, pl_sigma_m: 2}\n"
                                 "fgo: {solver: {position_cov_scale: 3}, tight: "
                                 "{doppler_sigma_m_s: 0.09, pseudorange_sigma_scale: 1.5}}\n");
  EXPECT_EQ(x.ls.ls.sat_sigma_a_m, 0.4);
  EXPECT_EQ(x.ls.ls.sat_sigma_b_m, receiver_class("sdr").sat_sigma_b_m);
  EXPECT_EQ(x.ls.ls.pl_sigma_m, 2.0);
  EXPECT_EQ(x.fgo.options.position_cov_scale, 3.0);
  EXPECT_EQ(x.fgo.tight.doppler_sigma_m_s, 0.09);
  EXPECT_EQ(x.fgo.tight.pseudorange_sigma_scale, 1.5);
  EXPECT_NEAR(x.fgo.tight.clock_random_walk_frequency_m_s_sqrt_s, std::hypot(0.2, 0.2),
              1e-15);  // sdr's, not overridden
  const std::string line = exp::describe_estimator_defaults(x);
  for (const char* want :
       {"receiver_class: sdr (base sdr)", "sat_sigma_a_m: 0.4", "pl_sigma_m: 2",
        "position_cov_scale: 3", "doppler_sigma_m_s: 0.09", "pseudorange_sigma_scale: 1.5",
        "clock_random_walk_frequency_m_s_sqrt_s: 0.282843"})
    EXPECT_NE(line.find(want), std::string::npos) << want << "\n" << line;
  // Unknown class: file:line and the valid names.
  test::write_file(dir / "bad.yaml", head + "receiver_class: novatel\n");
  try {
    exp::load_experiment_unchecked_files((dir / "bad.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown receiver class 'novatel' (valid: ublox, sdr, "
                                         "geodetic)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plnav
