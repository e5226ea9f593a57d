// phase_noise_measured with code_noise: model (docs/rtk.md "Code noise from code minus phase",
// review 24 finding 4): the phase variance factor k² raises the update's phase variance for any
// code_noise, so the state built with the model's variance must be scaled too (P inflated), as it
// is with code_noise measured. Synthetic fixture (tests/rtk/eng_synthetic.hpp): a static rover at
// a known baseline, white phase noise of a known sigma, twice RTKLIB's model at the highest
// satellites, so k² > 1 is the truth.
#include <cstdio>

#include <gtest/gtest.h>

#include "plnav/rtk/rtk.hpp"
#include "rtk/eng_synthetic.hpp"

namespace plnav::rtk {
namespace {

struct PnmRun {
  RtkRun run;
  long fixed = 0;
  double max_fixed_err_m = 0.0;  ///< Fixed epochs against the synthetic rover position.
};

PnmRun pnm_run(const test::EngSynth& syn, bool phase_noise_measured) {
  RtkOptions o;
  o.code_noise = CodeNoise::kModel;
  o.phase_noise_measured = phase_noise_measured;
  PnmRun p;
  p.run = run_rtk(syn.epochs, syn.base_ecef_m, o);
  for (const RtkEpochSolution& e : p.run.epochs) {
    if (e.quality != Quality::kFixed) continue;
    ++p.fixed;
    p.max_fixed_err_m = std::max(p.max_fixed_err_m, (e.p_ecef_m - syn.rover_ecef_m).norm());
  }
  const auto at = [&](const char* k) {
    const auto it = p.run.counts.find(k);
    return it == p.run.counts.end() ? -1L : it->second;
  };
  std::printf(
      "RtkPhaseNoiseModel phase_noise_measured=%d: %ld fixed, max error %.4f m, inflations %ld, "
      "phase factor x100 %ld\n",
      phase_noise_measured ? 1 : 0, p.fixed, p.max_fixed_err_m, at("code_noise_inflations"),
      at("phase_noise_factor_x100_band1"));
  return p;
}

TEST(RtkPhaseNoiseModel, PhaseFactorInflatesPWithTheCodeModel) {
  test::EngSynthOptions so;
  so.epochs = 120;
  // Per receiver 6 mm against RTKLIB's sqrt(a² + b²/sin² el), a = b = 3 mm: 4.3 mm at 80°
  // (k² 2.0), 5.2 mm at 45° (1.3), 9.3 mm at 20° (0.4); the DDs' r'R⁻¹r per dof lands between.
  so.phase_sigma_m = 0.006;
  const test::EngSynth syn = test::eng_make_synth(so);
  const PnmRun off = pnm_run(syn, false);
  const PnmRun on = pnm_run(syn, true);
  // code_noise model without phase_noise_measured: nothing measured, nothing inflated.
  EXPECT_EQ(off.run.counts.count("code_noise_inflations"), 0u);
  // With it: the factor measured from the fixes (measured 1.19), above 1 and below the highest
  // satellites' 2.0 (the 120-epoch sample has dof in the hundreds: relative sigma of k² under
  // 10 %), and P scaled for it at least once (before this fix: never with code_noise model).
  ASSERT_TRUE(on.run.counts.count("phase_noise_factor_x100_band1"));
  const long k2_x100 = on.run.counts.at("phase_noise_factor_x100_band1");
  EXPECT_GT(k2_x100, 100);
  EXPECT_LT(k2_x100, 200);
  ASSERT_TRUE(on.run.counts.count("code_noise_inflations"));
  EXPECT_GE(on.run.counts.at("code_noise_inflations"), 1);
  // Still right: fixed epochs within 6 cm of the synthetic rover (DD phase sigma ~1.2 cm,
  // single-epoch vertical DOP ~2-3 for this sky: ~3 cm 1-sigma at the worst geometry; measured
  // 4.1 cm, the same with the option off), and fixes at all.
  EXPECT_GT(on.fixed, 60);
  EXPECT_LT(on.max_fixed_err_m, 0.06);
}

}  // namespace
}  // namespace plnav::rtk
