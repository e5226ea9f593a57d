// phase_noise_measured (docs/rtk.md "Code noise from code minus phase"): the phase variance
// factor from the reported fixes' DD phase residuals. At a fix the integers are known, so the
// DD phase residual at the fixed position is the phase error less what the position absorbed:
// E[r'R⁻¹r] ≈ (m − 3)·k² over one epoch's m fixed DDs (kinematic: 3 position unknowns), k² the
// ratio of the true to the model's phase variance. An approximation: (m − 3) holds for a
// position estimated from this epoch's fixed DDs alone, while fix.p_ecef_m is the filter's
// position conditioned on the code and the dynamics too, which absorbs a little less of the
// phase error (the expectation lies between (m − 3)·k² and m·k², close to the former when the
// fixed phase dominates the position, as it does). A wrong fix leaves residuals of a sizeable
// fraction of a cycle, so it raises k² (more caution), never lowers it.
#include <algorithm>
#include <map>

#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// The factor is used from this many degrees of freedom on (relative sigma of k² ≈ √(2/20)).
constexpr double kPhnMinDof = 20.0;
/// Position unknowns the fixed DDs of one epoch also determine.
constexpr double kPhnPositionDof = 3.0;

}  // namespace

double RtkFilter::Impl::phase_noise_factor(int cls) const {
  if (cls < 0 || cls >= CodeNoiseModel::kClasses || phase_dof_[cls] < kPhnMinDof) return 1.0;
  return std::max(1.0, phase_chi2_[cls] / phase_dof_[cls]);
}

void RtkFilter::Impl::measure_phase_noise(const EngFix& fix) {
  const size_t m = fix.sig_k.size();
  if (static_cast<double>(m) <= kPhnPositionDof) return;
  // Per reference: R = diag(σ²_k) + σ²_ref·11ᵀ, R⁻¹r by Sherman–Morrison; each DD's share
  // r_i (R⁻¹r)_i goes to its signal's class with (m − 3)/m degrees of freedom.
  std::map<int, std::vector<size_t>> by_ref;
  for (size_t i = 0; i < m; ++i)
    by_ref[fix.sig_ref[i]].push_back(i);
  const double dof_each = (static_cast<double>(m) - kPhnPositionDof) / static_cast<double>(m);
  for (const auto& [ref, rows] : by_ref) {
    const EngSignal& sr = sig_[ref];
    std::vector<double> r(rows.size()), w(rows.size());
    double sum_rw = 0.0, sum_w = 0.0;
    for (size_t q = 0; q < rows.size(); ++q) {
      const size_t i = rows[q];
      const EngSignal& sk = sig_[fix.sig_k[i]];
      const double pred =
          predicted_sd_m(fix.sig_k[i], fix.p_ecef_m) - predicted_sd_m(ref, fix.p_ecef_m);
      r[q] = (sk.phase_sd_m - sr.phase_sd_m) - pred - sk.lambda_m * fix.z_cyc(static_cast<long>(i));
      w[q] = 1.0 / sk.var_phase_model_m2;
      sum_rw += r[q] * w[q];
      sum_w += w[q];
    }
    const double c = sum_rw / (1.0 / sr.var_phase_model_m2 + sum_w);
    for (size_t q = 0; q < rows.size(); ++q) {
      const EngSignal& sk = sig_[fix.sig_k[rows[q]]];
      const int cls = CodeNoiseModel::class_of(sk.sat->pseudolite, sk.sig->band);
      phase_chi2_[cls] += r[q] * w[q] * (r[q] - c);
      phase_dof_[cls] += dof_each;
    }
  }
}

}  // namespace plnav::rtk
