// The experiment's 'fgo:' mapping: the fgo module's run-file option keys (noise, lever arm,
// prior, solver) reach the smoother options with their unit conversions, omitted keys keep the
// runner's defaults (automotive noise, the paper's lever arm), bad keys and values are errors at
// file:line, and the position covariance scale moves the FGO result the way the weighting says.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/imu/imu_error_model.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::simulated_default;
using test::write_file;

using test::emitted;

using test::line_of;

exp::Experiment load_with(const std::string& name, const std::string& text) {
  const fs::path p = simulated_default() / name;
  write_file(p, text);
  return exp::load_experiment(p.string());
}

void expect_error(const std::string& name, const std::string& text, long line,
                  const std::string& what) {
  const fs::path p = simulated_default() / name;
  write_file(p, text);
  try {
    exp::load_experiment(p.string());
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(FgoOptions, DefaultsAreAutomotiveNoiseAndThePaperLeverArm) {
  const ImuNoise automotive = ImuErrorModel::automotive().noise();
  for (const exp::Experiment& e :
       {exp::load_experiment((simulated_default() / "experiment.yaml").string()),
        load_with("fgo_true.yaml", emitted() + "fgo: true\n"),
        load_with("fgo_init_only.yaml", emitted() + "fgo: {init: auto}\n")}) {
    const fgo::FgoOptions& o = e.fgo.options;
    EXPECT_EQ(o.noise.gyro_noise_rad_s_sqrt_hz, automotive.gyro_noise_rad_s_sqrt_hz);
    EXPECT_EQ(o.noise.accel_noise_m_s2_sqrt_hz, automotive.accel_noise_m_s2_sqrt_hz);
    EXPECT_EQ(o.noise.gyro_bias_rw_rad_s2_sqrt_hz, automotive.gyro_bias_rw_rad_s2_sqrt_hz);
    EXPECT_EQ(o.noise.accel_bias_rw_m_s3_sqrt_hz, automotive.accel_bias_rw_m_s3_sqrt_hz);
    EXPECT_EQ(o.lever_arm_frd_m, Eigen::Vector3d(0.0, 0.0, -0.1249));
    // The default whitening, the ublox class's tau 15 s at 1 Hz: coth(1/30) = 30.011
    // (docs/run.md).
    EXPECT_NEAR(o.position_cov_scale, 30.011, 1e-3);
    EXPECT_EQ(o.loss, fgo::RobustLoss::kNone);
  }
}

TEST(FgoOptions, KeysReachTheOptionsInSiUnits) {
  const exp::Experiment e = load_with("fgo_keys.yaml", emitted() +
                                                           "fgo:\n"
                                                           "  init: auto\n"
                                                           "  noise:\n"
                                                           "    gyro_arw_deg_sqrt_h: 0.6\n"
                                                           "    accel_bias_rw_mg_sqrt_h: 0.2\n"
                                                           "  lever_arm_frd_m: [0.1, 0.0, -0.5]\n"
                                                           "  prior: {position_m: 2.5}\n"
                                                           "  solver:\n"
                                                           "    position_cov_scale: 4\n"
                                                           "    robust_loss: huber\n"
                                                           "    loss_scale: 2\n");
  EXPECT_FALSE(e.fgo.init_from_truth);
  const fgo::FgoOptions& o = e.fgo.options;
  // deg/sqrt(h) -> rad/s/sqrt(Hz): * pi/180 / 60; mg/sqrt(h) -> m/s^3/sqrt(Hz): * 1e-3 g / 60.
  EXPECT_NEAR(o.noise.gyro_noise_rad_s_sqrt_hz, 0.6 * std::numbers::pi / 180.0 / 60.0, 1e-15);
  EXPECT_NEAR(o.noise.accel_bias_rw_m_s3_sqrt_hz, 0.2e-3 * 9.80665 / 60.0, 1e-15);
  // Densities not named keep the automotive defaults.
  const ImuNoise automotive = ImuErrorModel::automotive().noise();
  EXPECT_EQ(o.noise.accel_noise_m_s2_sqrt_hz, automotive.accel_noise_m_s2_sqrt_hz);
  EXPECT_EQ(o.noise.gyro_bias_rw_rad_s2_sqrt_hz, automotive.gyro_bias_rw_rad_s2_sqrt_hz);
  EXPECT_EQ(o.lever_arm_frd_m, Eigen::Vector3d(0.1, 0.0, -0.5));
  EXPECT_EQ(o.prior.position_m, 2.5);
  EXPECT_EQ(o.position_cov_scale, 4.0);
  EXPECT_EQ(o.loss, fgo::RobustLoss::kHuber);
  EXPECT_EQ(o.loss_scale, 2.0);
}

TEST(FgoOptions, BadKeysAndValuesNameTheLine) {
  const std::string top = emitted() + "fgo: {init: truth, colour: red}\n";
  expect_error("fgo_bad_top.yaml", top, line_of(top, "colour"), "unknown key 'colour' in fgo");
  // The fgo run file's input sections name files: not experiment keys.
  const std::string imu = emitted() + "fgo:\n  imu: {file: imu.csv}\n";
  expect_error("fgo_bad_imu.yaml", imu, line_of(imu, "imu: {file"), "unknown key 'imu'");
  const std::string nested = emitted() + "fgo:\n  solver:\n    position_cov_scal: 2\n";
  expect_error("fgo_bad_nested.yaml", nested, line_of(nested, "position_cov_scal"),
               "unknown key 'position_cov_scal'");
  const std::string neg = emitted() + "fgo:\n  noise:\n    gyro_arw_deg_sqrt_h: -0.3\n";
  expect_error("fgo_bad_noise.yaml", neg, line_of(neg, "gyro_arw"), "must be > 0");
  const std::string lever = emitted() + "fgo:\n  lever_arm_frd_m: [0, 0]\n";
  expect_error("fgo_bad_lever.yaml", lever, line_of(lever, "lever_arm_frd_m: [0, 0]"),
               "expected [x, y, z]");
  const std::string loss = emitted() + "fgo:\n  solver: {robust_loss: tukey}\n";
  expect_error("fgo_bad_loss.yaml", loss, line_of(loss, "tukey"), "none, huber or cauchy");
  const std::string lag = emitted() + "fgo:\n  solver:\n    mode: fixed-lag\n";
  expect_error("fgo_bad_mode.yaml", lag, line_of(lag, "fixed-lag"), "batch smoother");
}

/// The GPS+2PL configuration of e, run.
exp::ConfigurationRun run_2pl(exp::Experiment e) {
  std::erase_if(e.configurations, [](const auto& c) { return c.name != "GPS+2PL"; });
  EXPECT_EQ(e.configurations.size(), 1u);
  const exp::LoadedRecording rec = exp::load_recording(e);
  exp::SeedRun run = exp::run_experiment(e, rec);
  return std::move(run.configurations.at(0));
}

/// Median antenna distance between the FGO state and the LS position over the LS epochs.
double median_fgo_minus_ls_m(const exp::ConfigurationRun& r) {
  std::vector<double> d;
  size_t j = 0;
  for (const TrajectoryPoint& ls : r.ls_traj) {
    while (j < r.lc.traj.size() && r.lc.traj[j].time - ls.time < -1e-3)
      ++j;
    if (j == r.lc.traj.size() || std::abs(r.lc.traj[j].time - ls.time) > 1e-3) continue;
    d.push_back((r.lc.traj[j].p_ecef_m - ls.p_ecef_m).norm());
  }
  if (d.empty()) return std::nan("");
  std::nth_element(d.begin(), d.begin() + long(d.size() / 2), d.end());
  return d[d.size() / 2];
}

exp::ConfigurationRun run_2pl_scaled(const std::string& scale) {
  return run_2pl(load_with("fgo_scale_" + scale + ".yaml",
                           emitted() + "fgo:\n  solver:\n    position_cov_scale: " + scale + "\n"));
}

TEST(FgoOptions, CovarianceScaleReachesTheSmoother) {
  const exp::ConfigurationRun def =
      run_2pl(exp::load_experiment((simulated_default() / "experiment.yaml").string()));
  // Position covariances x 1e-6 (sigmas / 1000): the position factors outweigh the IMU factors
  // and pull the smoothed antenna towards the LS positions. The median offset is the measure:
  // the largest one sits at fixes the outlier gate or the chi2 down-weighting sets aside
  // whatever their covariance (u-blox-class default, seed 1: median 3.28 m -> 1.39 m, max
  // 11.1 -> 24.1 m; scales 1e-1 .. 1e-4 give 3.04 .. 2.39 m: the batch's LM iterations do not
  // reach the exact limit FGO = LS and the automotive MEMS factors are tight at 1 Hz, so only
  // a clear shrink, below 0.8 of the default, is asserted).
  const exp::ConfigurationRun tight = run_2pl_scaled("1.0e-6");
  // x 1e4 (sigmas x 100): the positions barely constrain the IMU, so the smoothed trajectory
  // leaves the LS positions and follows the IMU from its start (seed 1: median |FGO - LS|
  // 3.27 m -> 5.66 m). Its error need not grow: with issue 19's robust initial heading the
  // ~110 s run bridges on the IMU alone (3D MAE 4.91 -> 4.47 m; it was 3.6 -> 5.3 m with the
  // old heading), so the distance from LS, not the error, is the measure here.
  const exp::ConfigurationRun weak = run_2pl_scaled("1.0e4");
  ASSERT_FALSE(def.lc.traj.empty());
  ASSERT_FALSE(tight.lc.traj.empty());
  ASSERT_FALSE(weak.lc.traj.empty());
  const double d_def = median_fgo_minus_ls_m(def), d_tight = median_fgo_minus_ls_m(tight),
               d_weak = median_fgo_minus_ls_m(weak);
  std::cout << "median |FGO - LS|: default " << d_def << " m, position_cov_scale 1e-6 " << d_tight
            << " m, 1e4 " << d_weak << " m; FGO 3D MAE: default " << def.lc.metrics.mae_3d_m
            << " m, scale 1e4 " << weak.lc.metrics.mae_3d_m << " m\n";
  EXPECT_LT(d_tight, 0.8 * d_def);
  // A scale that did not reach the smoother leaves the median at the default's.
  EXPECT_GT(d_weak, 1.3 * d_def);
  // LS does not depend on the fgo keys.
  EXPECT_EQ(tight.ls_metrics.mae_3d_m, def.ls_metrics.mae_3d_m);
}

}  // namespace
}  // namespace plnav
