// The RTK filter's code noise measured from code minus phase (rtk_code_model.hpp; docs/rtk.md
// "Code noise from code minus phase").
#include "rtk_code_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plnav/core/constants.hpp"
#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// An arc enters the pooled estimate from this many samples on: the arc mean it is centred on
/// is then a tenth of a sample's variance for white noise (a shorter arc says little).
constexpr long kCmcMinArcSamples = 10;
/// ρ is clamped below this: g = (1 + ρ)/(1 − ρ) ≤ 199, a correlation time ≤ ~100 epochs (the
/// pooled arcs of a short run cannot measure a longer one).
constexpr double kCmcMaxRho = 0.99;
/// The estimate is used once the pooled arcs hold this many independent samples, Σ(n − g)/g
/// (the variance then has a relative standard deviation of about √(2/20) ≈ 0.3).
constexpr double kCmcMinIndependent = 20.0;
/// A CMC step beyond this (m) between consecutive epochs is no multipath (a receiver clock
/// jump of the code, an undetected large slip): the arc's sums start again there.
constexpr double kCmcMaxStep_m = 10.0;
/// An arc enters the variance once its centred sum has this many degrees of freedom, n − h(n).
constexpr double kCmcMinDof = 2.0;
/// Retired arcs kept per class (the most recent; older ones are dropped).
constexpr size_t kCmcMaxRetired = 1000;

/// Pass-1 sums: Σ over arcs of the centred Σ(y − ȳ)², Σ(y_k − ȳ)(y_k−1 − ȳ), samples, pairs.
struct CmcSums {
  double c0 = 0.0, c1 = 0.0, n = 0.0, np = 0.0;
};

/// Pass-2 sums of `count` arcs of length n: their centred Σ(y − ȳ)² and model variance sums.
struct CmcLength {
  double n = 0.0, count = 0.0, c0 = 0.0, var_model_m2 = 0.0;
  double x = 0.0, xx = 0.0, xc0 = 0.0;  ///< Σ x̄, Σ x̄², Σ x̄·c0 over the arcs (x̄ = Σx/n).
};

/// Σ(y − ȳ)² and Σ(y_k − ȳ)(y_k−1 − ȳ) of one arc.
void cmc_centred(const CmcArc& a, double* c0, double* c1) {
  const double m = a.s1 / static_cast<double>(a.n);
  *c0 = a.s2 - static_cast<double>(a.n) * m * m;
  *c1 = a.sp - m * (a.pa + a.pb) + static_cast<double>(a.np) * m * m;
}

/// Adds one arc to the pass-1 sums and returns its pass-2 entry.
CmcLength cmc_add(const CmcArc& a, CmcSums* s) {
  double c0 = 0.0, c1 = 0.0;
  cmc_centred(a, &c0, &c1);
  s->c0 += c0;
  s->c1 += c1;
  s->n += static_cast<double>(a.n);
  s->np += static_cast<double>(a.np);
  const double x = a.sx / static_cast<double>(a.n);
  return CmcLength{static_cast<double>(a.n), 1.0, c0, a.var_model_m2, x, x * x, x * c0};
}

/// Least squares of the arcs' centred sums c0 ≈ d·(a + b·x̄), d = n − h(n) their degrees of
/// freedom, with a, b ≥ 0 (one of them 0 when the free fit makes it negative or the arcs'
/// elevations cannot separate them).
void cmc_fit_elevation(double s_dd, double s_ddx, double s_ddxx, double s_dc0, double s_dxc0,
                       CmcEstimate* e) {
  const double det = s_dd * s_ddxx - s_ddx * s_ddx;
  double a = 0.0, b = 0.0;
  if (det > 1e-9 * s_dd * s_ddxx) {
    a = (s_ddxx * s_dc0 - s_ddx * s_dxc0) / det;
    b = (s_dd * s_dxc0 - s_ddx * s_dc0) / det;
  }
  if (!(det > 1e-9 * s_dd * s_ddxx) || b < 0.0) {
    a = s_dc0 / s_dd;
    b = 0.0;
  } else if (a < 0.0) {
    a = 0.0;
    b = s_dxc0 / s_ddxx;
  }
  e->a_m2 = std::max(a, 0.0);
  e->b_m2 = std::max(b, 0.0);
}

CmcEstimate cmc_pool(const CmcSums& s, const std::vector<CmcLength>& lengths) {
  CmcEstimate e;
  // Pass 1: the lag-1 correlation of the centred samples.
  if (!(s.c0 > 0.0) || s.np < 1.0) return e;
  e.rho = std::clamp((s.c1 / s.np) / (s.c0 / s.n), 0.0, kCmcMaxRho);
  const double g = (1.0 + e.rho) / (1.0 - e.rho);
  // Pass 2: the variance. Centring on the arc's own mean removes n·Var(ȳ) = s²·h(n) of
  // Σ(y − ȳ)², h(n) = 1 + 2 Σ_k (1 − k/n) ρ^k = g − 2ρ(1 − ρⁿ)/(n(1 − ρ)²) for AR(1), so
  // E[Σ(y − ȳ)²] = s²·(n − h(n)). Arcs of one length share h(n): one pow per length.
  double c0 = 0.0, dof = 0.0, vm = 0.0, n = 0.0;
  double s_dd = 0.0, s_ddx = 0.0, s_ddxx = 0.0, s_dc0 = 0.0, s_dxc0 = 0.0;
  for (const CmcLength& l : lengths) {
    const double na = l.n;
    const double h =
        g - 2.0 * e.rho * (1.0 - std::pow(e.rho, na)) / (na * (1.0 - e.rho) * (1.0 - e.rho));
    if (na - h < kCmcMinDof) continue;  // too short to say anything about s²
    c0 += l.c0;
    dof += l.count * (na - h);
    const double d = na - h;
    s_dd += l.count * d * d;
    s_ddx += d * d * l.x;
    s_ddxx += d * d * l.xx;
    s_dc0 += d * l.c0;
    s_dxc0 += d * l.xc0;
    vm += l.var_model_m2;
    n += l.count * na;
  }
  if (dof / g < kCmcMinIndependent || !(vm > 0.0)) return e;
  e.var_m2 = c0 / dof;
  e.var_model_m2 = vm / n;
  e.factor = std::max(1.0, e.var_m2 * g / e.var_model_m2);
  cmc_fit_elevation(s_dd, s_ddx, s_ddxx, s_dc0, s_dxc0, &e);
  e.valid = std::isfinite(e.factor) && std::isfinite(e.a_m2) && std::isfinite(e.b_m2);
  return e;
}

/// A noise class's suffix in the run's counts: "pl" (class 0), else "band<k>".
std::string cmc_class_name(int cls) {
  return cls == 0 ? "pl" : "band" + std::to_string(cls);
}

}  // namespace

void CodeNoiseModel::add(int key, long arc, int cls, long epoch, double cmc_m, double var_model_m2,
                         double x) {
  if (!std::isfinite(cmc_m) || !std::isfinite(var_model_m2) || !std::isfinite(x) || cls < 0 ||
      cls >= kClasses)
    return;
  auto it = live_.find(key);
  if (it != live_.end()) {
    const CmcArc& a = it->second.a;
    const bool same = a.arc == arc && it->second.cls == cls;
    if (!same || std::abs(cmc_m - a.first_m - a.last_y) > kCmcMaxStep_m) {
      retire(it->second);
      live_.erase(it);
      it = live_.end();
    }
  }
  bool continues = it != live_.end() && it->second.last_epoch + 1 == epoch;
  if (it == live_.end()) {
    Live l;
    l.cls = cls;
    l.a.arc = arc;
    l.a.first_m = cmc_m;
    it = live_.emplace(key, l).first;
    continues = false;
  }
  CmcArc& a = it->second.a;
  const double y = cmc_m - a.first_m;
  if (continues && a.n > 0) {
    ++a.np;
    a.sp += y * a.last_y;
    a.pa += y;
    a.pb += a.last_y;
  }
  ++a.n;
  a.s1 += y;
  a.s2 += y * y;
  a.last_y = y;
  a.var_model_m2 += var_model_m2;
  a.sx += x;
  it->second.last_epoch = epoch;
}

void CodeNoiseModel::retire(const Live& l) {
  if (l.a.n < kCmcMinArcSamples) return;
  // Running sums instead of a list re-pooled every epoch; the oldest arc beyond the cap is
  // subtracted again.
  Retired& r = retired_[l.cls];
  auto apply = [&r](const CmcArc& a, double sign) {
    CmcSums s;
    const CmcLength one = cmc_add(a, &s);
    r.c0 += sign * s.c0;
    r.c1 += sign * s.c1;
    r.n += sign * s.n;
    r.np += sign * s.np;
    LengthSums& b = r.by_length[a.n];
    b.count += sign > 0.0 ? 1 : -1;
    b.c0 += sign * one.c0;
    b.var_model_m2 += sign * one.var_model_m2;
    b.x += sign * one.x;
    b.xx += sign * one.xx;
    b.xc0 += sign * one.xc0;
    if (b.count == 0) r.by_length.erase(a.n);
  };
  apply(l.a, 1.0);
  r.order.push_back(l.a);
  if (r.order.size() > kCmcMaxRetired) {
    apply(r.order.front(), -1.0);
    r.order.pop_front();
  }
}

void CodeNoiseModel::end_epoch() {
  std::vector<CmcLength> lengths;
  for (int cls = 0; cls < kClasses; ++cls) {
    const Retired& r = retired_[cls];
    CmcSums s{r.c0, r.c1, r.n, r.np};
    lengths.clear();
    for (const auto& [n, b] : r.by_length)
      lengths.push_back(CmcLength{static_cast<double>(n), static_cast<double>(b.count), b.c0,
                                  b.var_model_m2, b.x, b.xx, b.xc0});
    for (const auto& [key, l] : live_)
      if (l.cls == cls && l.a.n >= kCmcMinArcSamples) lengths.push_back(cmc_add(l.a, &s));
    est_[cls] = cmc_pool(s, lengths);
  }
}

void RtkFilter::Impl::inflate_for_code_noise() {
  // The state so far was built with the code variance of the factor applied until now; when the
  // measured factor rises above every factor applied before, the information the code gave is
  // r = new / old times too optimistic. Scaling P by r is exact for what came from code and
  // conservative for what came from phase (both are deweighted). The code part runs with
  // code_noise measured, the phase part whenever a phase factor is in use: phase_correlation
  // (code_noise measured: its ρ is the CMC's) or phase_noise_measured (any code_noise).
  const bool code_measured = opt_.code_noise == CodeNoise::kMeasured;
  double r = 1.0;
  // code_noise_elevation: a class's factor differs per signal; the largest of this epoch's.
  double f_signal[CodeNoiseModel::kClasses] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  if (code_measured && opt_.code_noise_elevation) {
    for (const auto& s : sig_) {
      const int cls = CodeNoiseModel::class_of(s.sat->pseudolite, s.sig->band);
      f_signal[cls] = std::max(f_signal[cls], code_factor_of(s));
    }
  }
  for (int cls = 0; cls < CodeNoiseModel::kClasses; ++cls) {
    const double f = std::max(code_noise_.factor(cls, opt_.code_noise_prior_factor), f_signal[cls]);
    if (code_measured && f > code_factor_applied_[cls]) {
      r = std::max(r, f / code_factor_applied_[cls]);
      code_factor_applied_[cls] = f;
    }
    // phase_correlation: the phase information so far was white too (conservative likewise);
    // phase_noise_measured: its variance was the model's.
    const double g =
        (code_measured && opt_.phase_correlation ? code_noise_.correlation_factor(cls) : 1.0) *
        (opt_.phase_noise_measured ? phase_noise_factor(cls) : 1.0);
    if (g > phase_factor_applied_[cls]) {
      r = std::max(r, g / phase_factor_applied_[cls]);
      phase_factor_applied_[cls] = g;
    }
  }
  if (r > 1.0) {
    P_ *= r;
    count("code_noise_inflations");
  }
}

double eng_inv_sin2(const EngSignal& s) {
  if (s.sat->pseudolite) return 1.0;
  const double sn = std::sin(std::max(s.elevation_rad, 5.0 * kDegToRad));
  return 1.0 / (sn * sn);
}

double RtkFilter::Impl::code_factor_of(const EngSignal& s) const {
  const int cls = CodeNoiseModel::class_of(s.sat->pseudolite, s.sig->band);
  if (!opt_.code_noise_elevation || s.sat->pseudolite)  // PLs: no elevation model
    return code_noise_.factor(cls, opt_.code_noise_prior_factor);
  return code_noise_.factor_at(cls, opt_.code_noise_prior_factor, s.var_code_model_m2,
                               eng_inv_sin2(s));
}

void RtkFilter::Impl::measure_code_noise() {
  ++epoch_index_;
  for (const auto& s : sig_) {
    if (!s.phase || !s.code || s.state < 0) continue;
    code_noise_.add(s.key, arc_number_[s.key],
                    CodeNoiseModel::class_of(s.sat->pseudolite, s.sig->band), epoch_index_,
                    s.code_sd_m - s.phase_sd_m, s.var_code_model_m2, eng_inv_sin2(s));
  }
  code_noise_.end_epoch();
  if (opt_.code_noise == CodeNoise::kMeasured || opt_.phase_noise_measured)
    inflate_for_code_noise();
  // The factors in use now (× 100, for the run's summary and tests).
  for (int cls = 0; cls < CodeNoiseModel::kClasses; ++cls) {
    if (!code_noise_.estimate(cls).valid) continue;
    counts_["code_noise_factor_x100_" + cmc_class_name(cls)] =
        std::lround(100.0 * code_noise_.factor(cls, opt_.code_noise_prior_factor));
  }
  if (opt_.phase_noise_measured)  // max(1, k²) × 100 per class once fixes were measured
    for (int cls = 0; cls < CodeNoiseModel::kClasses; ++cls)
      if (phase_dof_[cls] > 0.0)
        counts_["phase_noise_factor_x100_" + cmc_class_name(cls)] =
            std::lround(100.0 * phase_noise_factor(cls));
}

}  // namespace plnav::rtk
