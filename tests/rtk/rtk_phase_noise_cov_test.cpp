// phase_noise_measured, the effect a user relies on (docs/rtk.md "Code noise from code minus
// phase"; review 2 and 10 of the fourth carrier-phase session): when the measured phase factor
// k² rises, the reported position covariance grows with it from the very next epoch, because P
// is scaled at the fix that raised k² (before this fix, one epoch late: the next update used
// R × the new k² on the old P). Synthetic fixture of rtk_phase_noise_model_test.cpp (a static
// rover, white phase noise twice RTKLIB's model at the highest satellites: k² > 1 is the truth),
// two filters stepped side by side, option off and on.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plnav/rtk/rtk.hpp"
#include "rtk/eng_synthetic.hpp"

namespace plnav::rtk {
namespace {

long pnc_count(const RtkFilter& f, const char* key) {
  const std::map<std::string, long> c = f.counts();
  const auto it = c.find(key);
  return it == c.end() ? 0 : it->second;
}

TEST(RtkPhaseNoiseCov, CovarianceGrowsAtTheEpochAfterThePhaseFactorRises) {
  test::EngSynthOptions so;
  so.epochs = 120;
  so.phase_sigma_m = 0.006;  // as rtk_phase_noise_model_test.cpp: k² measured 1.19
  const test::EngSynth syn = test::eng_make_synth(so);
  RtkOptions o;
  o.code_noise = CodeNoise::kModel;
  RtkFilter off(syn.base_ecef_m, o);
  o.phase_noise_measured = true;
  RtkFilter on(syn.base_ecef_m, o);
  // The factor counter is written at an epoch's code-noise step from the fixes before it: its
  // first value above 100 at epoch s means k² rose at the fix of epoch s − 1.
  int s = -1;
  long k2_x100 = 0, inflations_at_rise = 0;
  double ratio_at_s = 0.0;
  std::vector<double> amb_var_ratio, amb_var_ratio_at_rise;  // per satellite, on / off
  for (size_t i = 0; i < syn.epochs.size(); ++i) {
    const RtkEpochSolution a = off.update(syn.epochs[i]);
    const RtkEpochSolution b = on.update(syn.epochs[i]);
    amb_var_ratio.clear();
    for (const test::EngSynthSat& sat : syn.sats) {
      const RtkAmbiguityState x = off.ambiguity(sat.id, 1), y = on.ambiguity(sat.id, 1);
      if (x.active && y.active && x.sigma_cyc > 0.0)
        amb_var_ratio.push_back((y.sigma_cyc * y.sigma_cyc) / (x.sigma_cyc * x.sigma_cyc));
    }
    if (s < 0 && pnc_count(on, "phase_noise_factor_x100_band1") > 100) {
      s = static_cast<int>(i);
      k2_x100 = pnc_count(on, "phase_noise_factor_x100_band1");
      ASSERT_GT(a.cov_ecef_m2.trace(), 0.0);
      ratio_at_s = b.cov_ecef_m2.trace() / a.cov_ecef_m2.trace();
      std::printf(
          "RtkPhaseNoiseCov: k² x100 %ld at epoch %d (risen at the fix of epoch %d, P inflated "
          "%ld times by then, SD ambiguity variance on/off then %.4f); quality %d/%d, trace(cov) "
          "on/off %.4f\n",
          k2_x100, s, s - 1, inflations_at_rise,
          amb_var_ratio_at_rise.empty() ? 0.0 : amb_var_ratio_at_rise.front(),
          static_cast<int>(a.quality), static_cast<int>(b.quality), ratio_at_s);
      break;
    }
    // Until k² rises the two runs are the same (the factor is 1 while under 20 dof): the
    // comparison at s is of the factor alone. 1e-12 relative: the same operations in the same
    // order give the same bits; the margin only guards against a compiler's contraction.
    EXPECT_EQ(a.quality, b.quality) << "epoch " << i;
    EXPECT_NEAR(b.cov_ecef_m2.trace(), a.cov_ecef_m2.trace(), 1e-12 * a.cov_ecef_m2.trace())
        << "epoch " << i;
    inflations_at_rise = pnc_count(on, "code_noise_inflations");
    amb_var_ratio_at_rise = amb_var_ratio;
  }
  ASSERT_GT(s, 0) << "k² never rose above 1";
  const double k2 = 1e-2 * static_cast<double>(k2_x100);
  // P was scaled at the fix that raised k² (epoch s − 1), not at epoch s: after that epoch every
  // SD ambiguity's variance (ar continuous: nothing after the scaling within the epoch) is k²
  // times the option-off one (before this fix: 1, the same P). 0.0051: the counter's rounding.
  EXPECT_EQ(inflations_at_rise, 1);
  ASSERT_FALSE(amb_var_ratio_at_rise.empty());
  for (double r : amb_var_ratio_at_rise)
    EXPECT_NEAR(r, k2, 0.0051);
  // At epoch s the reported (fixed) position covariance is ≈ k² × the option-off one: the prior
  // P × k² and this epoch's phase deweighted by k² (the dynamics' process noise, not scaled,
  // can only pull it below k²; at a fixed epoch this epoch's phase dominates). Scaled one epoch
  // late, P was scaled after an update that already used R × k², this epoch's phase deweighted
  // twice: 3.31 ≈ k⁴ measured before this fix. Bounds: at least half the rise, at most k².
  EXPECT_GT(ratio_at_s, 1.0 + 0.5 * (k2 - 1.0));
  EXPECT_LT(ratio_at_s, k2 + 0.0051);
}

}  // namespace
}  // namespace plnav::rtk
