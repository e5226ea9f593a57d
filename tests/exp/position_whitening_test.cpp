// fgo.solver.position_whitening (issue 9 item 3): the AR(1) inflation of the position
// covariances for time-correlated fixes, read by the one fgo config reader (plnav fuse run file
// and an experiment's fgo: section). The factor is checked against a closed form written
// differently (coth), against the variance of the mean of simulated Gauss-Markov errors, and
// its bad values are errors at file:line with the key path.
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/fgo/config.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

double scale_of(const std::string& solver_yaml) {
  return fgo::parse_fuse_config(YAML::Load("solver:\n" + solver_yaml), "run.yaml",
                                fgo::documented_fuse_defaults())
      .fgo.position_cov_scale;
}

/// (1 + rho) / (1 - rho) with rho = exp(-x) is coth(x / 2): an independent way to write it.
double coth_half(double x) {
  return 1.0 / std::tanh(0.5 * x);
}

TEST(PositionWhitening, FactorIsTheAr1VarianceOfTheMeanFactor) {
  // tau 5 s, fixes at 1 Hz: coth(0.1) = 10.0333; tau 10 s: coth(0.05) = 20.0167; tau 0.1 s:
  // rho = exp(-10) ~ 4.5e-5, nearly white: 1.00009. Relative 1e-12: double rounding only.
  for (const auto& [tau, dt] : {std::pair{5.0, 1.0}, {10.0, 1.0}, {0.1, 1.0}, {60.0, 0.2}}) {
    const double s = scale_of("  position_whitening: {tau_s: " + std::to_string(tau) +
                              ", interval_s: " + std::to_string(dt) + "}\n");
    EXPECT_NEAR(s, coth_half(dt / tau), 1e-12 * coth_half(dt / tau)) << tau << " " << dt;
  }
  EXPECT_NEAR(coth_half(0.2), 10.0333, 1e-4);  // the figure docs/run.md quotes
}

TEST(PositionWhitening, FactorMatchesSimulatedGaussMarkovErrors) {
  // 2000 runs of N = 1000 unit-variance AR(1) errors, rho = exp(-1/5): N Var(mean) against the
  // factor. Finite N lowers the expectation by 2 rho / (N (1 - rho)^2) = 0.050 (0.5 %); the
  // sample variance of 2000 means has a relative std of sqrt(2/2000) = 3.2 %: 10 % is 3 sigma.
  // A white-noise factor (1) or 1 / (1 - rho) = 5.5 is far outside.
  const double tau_s = 5.0, dt_s = 1.0;
  const double factor = scale_of("  position_whitening: {tau_s: 5, interval_s: 1}\n");
  const double rho = std::exp(-dt_s / tau_s);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01;
  const int runs = 2000, n = 1000;
  double sum_sq = 0.0;
  for (int r = 0; r < runs; ++r) {
    double e = n01(rng), sum = 0.0;  // stationary start: Var(e) = 1
    for (int k = 0; k < n; ++k) {
      sum += e;
      e = rho * e + std::sqrt(1.0 - rho * rho) * n01(rng);
    }
    sum_sq += (sum / n) * (sum / n);
  }
  const double n_var_mean = n * sum_sq / runs;  // the means have zero expectation
  EXPECT_NEAR(n_var_mean / factor, 1.0, 0.10) << n_var_mean << " vs " << factor;
}

TEST(PositionWhitening, ReplacesTheExperimentDefaultScale) {
  const fs::path dir = test::temp_dir("whitening_exp");
  const std::string base =
      "name: w\ninputs: {rover_obs: r.obs, nav: n.nav, imu: i.csv, truth: t.csv}\n"
      "configurations: [{name: GPS, pls: []}]\n";
  test::write_file(dir / "default.yaml", base);
  // The shipped default is the whitening model at the ublox class's tau, 15 s, at 1 Hz:
  // coth(1/30) = 30.011 (docs/run.md, docs/ls.md "Receiver classes").
  EXPECT_NEAR(exp::load_experiment_unchecked_files((dir / "default.yaml").string())
                  .fgo.options.position_cov_scale,
              coth_half(1.0 / 15.0), 1e-12);
  test::write_file(dir / "w.yaml",
                   base + "fgo:\n  solver:\n    position_whitening: {tau_s: 10, interval_s: 1}\n");
  EXPECT_NEAR(exp::load_experiment_unchecked_files((dir / "w.yaml").string())
                  .fgo.options.position_cov_scale,
              coth_half(0.1), 1e-12);
}

/// The error of a solver section: file run.yaml, its line and a text it must contain.
void expect_error(const std::string& solver_yaml, long line, const std::string& what) {
  try {
    (void)scale_of(solver_yaml);
    ADD_FAILURE() << solver_yaml << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "run.yaml") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(PositionWhitening, BadValuesAreErrorsAtTheirLine) {
  // Lines: "solver:" is line 1, the section's keys from line 2.
  expect_error("  position_cov_scale: 8\n  position_whitening: {tau_s: 5, interval_s: 1}\n", 3,
               "not both");
  expect_error("  position_whitening: {tau_s: 5}\n", 2, "interval_s");
  expect_error("  position_whitening: {interval_s: 1}\n", 2, "tau_s");
  expect_error("  position_whitening: {tau_s: 0, interval_s: 1}\n", 2,
               "solver.position_whitening.tau_s");
  expect_error("  position_whitening: {tau_s: 5, interval_s: 1e-9}\n", 2, "interval_s");
  expect_error("  position_whitening: {tau_s: 5, interval_s: 1, rho: 0.8}\n", 2, "rho");
  expect_error("  position_whitening: 10\n", 2, "must be a map");
  // tau 6e5 s at 10 Hz would inflate by 1.2e7: above the 1e6 limit of position_cov_scale.
  expect_error("  position_whitening: {tau_s: 6e5, interval_s: 0.1}\n", 2, "inflates");
}

}  // namespace
}  // namespace plnav
