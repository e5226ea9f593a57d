// The RTK filter's code noise measured from code minus phase (src/rtk/rtk_code_model.cpp),
// against the closed form of a first-order Gauss-Markov code error added to the synthetic
// fixture (tests/rtk/eng_synthetic.hpp): the factor the filter reports must be s²·(1 + ρ)/(1 − ρ)
// over the model's mean code variance.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "plnav/rtk/rtk.hpp"
#include "rtk/eng_synthetic.hpp"

namespace plnav::rtk {
namespace {

using test::eng_make_synth;
using test::EngSynthOptions;

/// Adds to every rover code a Gauss-Markov error of sigma s_m and time constant tau_s (each
/// signal its own), exact discretisation x_k = ρ x_k−1 + √(1 − ρ²) s w_k, ρ = exp(−Δt/τ).
void cn_add_gauss_markov(std::vector<CarrierEpoch>* epochs, double s_m, double tau_s, double dt_s,
                         unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> w(0.0, 1.0);
  const double rho = std::exp(-dt_s / tau_s);
  std::vector<double> x(64, 0.0);
  for (double& v : x)
    v = s_m * w(rng);  // stationary start
  for (CarrierEpoch& e : *epochs) {
    int k = 0;
    for (CarrierSat& s : e.sats)
      for (CarrierSignal& g : s.signals) {
        x[k] = rho * x[k] + std::sqrt(1.0 - rho * rho) * s_m * w(rng);
        g.rover.code_m += x[k++];
      }
  }
}

/// The model's mean SD code variance over every sample (m²): 2 (a² + b²/sin² el) × ratio².
double cn_model_var_m2(const std::vector<CarrierEpoch>& epochs, const RtkOptions& o) {
  double sum = 0.0;
  long n = 0;
  for (const CarrierEpoch& e : epochs)
    for (const CarrierSat& s : e.sats) {
      const double sin_el = std::sin(s.elevation_rad);
      sum += 2.0 * o.code_phase_ratio * o.code_phase_ratio *
             (o.phase_sigma_a_m * o.phase_sigma_a_m +
              o.phase_sigma_b_m * o.phase_sigma_b_m / (sin_el * sin_el)) *
             static_cast<double>(s.signals.size());
      n += static_cast<long>(s.signals.size());
    }
  return sum / static_cast<double>(n);
}

TEST(RtkCodeNoise, MeasuredFactorMatchesGaussMarkovAveraging) {
  EngSynthOptions so;
  so.epochs = 1200;
  so.code_sigma_m = 1e-3;  // white part negligible next to the Gauss-Markov one
  auto syn = eng_make_synth(so);
  const double s_m = 1.0, tau_s = 5.0;  // u-blox-class code multipath (docs/simulate.md)
  cn_add_gauss_markov(&syn.epochs, s_m, tau_s, so.dt_s, 11);
  RtkOptions o;
  o.ar = ArMode::kOff;
  const RtkRun run = run_rtk(syn.epochs, syn.base_ecef_m, o);
  const double rho = std::exp(-so.dt_s / tau_s);
  const double expected = s_m * s_m * (1.0 + rho) / (1.0 - rho) / cn_model_var_m2(syn.epochs, o);
  const double got = run.counts.at("code_noise_factor_x100_band1") / 100.0;
  std::printf("[ RTK figure ] code noise factor: measured %.2f, closed form %.2f\n", got, expected);
  // 12 arcs × 600 epochs ≈ 720 independent samples: the variance is known to ~5 % and ρ to
  // ~0.007 (g to ~4 %); 20 % is over 2.5 of the combined sigmas.
  EXPECT_NEAR(got, expected, 0.2 * expected);
}

TEST(RtkCodeNoise, WhiteCodeBelowTheModelKeepsTheModel) {
  EngSynthOptions so;
  so.epochs = 300;
  so.code_sigma_m = 0.2;  // SD variance 0.08 m², below the model's ≥ 0.36 m² at 80°
  const auto syn = eng_make_synth(so);
  RtkOptions o;
  const RtkRun run = run_rtk(syn.epochs, syn.base_ecef_m, o);
  // The factor is floored at 1: measured white code below the model does not tighten it.
  ASSERT_TRUE(run.counts.count("code_noise_factor_x100_band1"));
  EXPECT_EQ(run.counts.at("code_noise_factor_x100_band1"), 100);
  EXPECT_GE(run.first_fix_epoch, 0);
}

}  // namespace
}  // namespace plnav::rtk
