#pragma once
// The RTK filter's measured code noise (docs/rtk.md "Code noise from code minus phase"): per
// arc the single-difference code minus phase, CMC = (P_r − P_b) − λ(Φ_r − Φ_b), is the code
// error of both receivers (multipath + noise) plus a constant (the arc's ambiguity), free of
// geometry, clocks and troposphere. Pooled over the arcs of one class (satellites per band,
// pseudolites),
// its variance s² and lag-1 correlation ρ give the white-noise variance that averages like the
// correlated error: a first-order Gauss-Markov (AR(1)) error of variance s² averaged over N
// samples has the variance of the mean of N white samples of variance s²·(1 + ρ)/(1 − ρ)
// (≈ s²·2τ/Δt for τ ≫ Δt). The filter's code variance is the elevation model times the factor
// max(1, s²·g / σ²_model), g = (1 + ρ)/(1 − ρ).

#include <array>
#include <deque>
#include <map>
#include <unordered_map>
#include <vector>

namespace plnav::rtk {

/// Running sums of one arc's CMC samples y (m, relative to the arc's first sample).
struct CmcArc {
  long arc = 0;                         ///< The signal's arc number these sums belong to.
  long n = 0;                           ///< Samples.
  double first_m = 0.0;                 ///< The first CMC (m): y = CMC − first.
  double last_y = 0.0;                  ///< The previous sample's y.
  double s1 = 0.0, s2 = 0.0;            ///< Σy, Σy².
  long np = 0;                          ///< Consecutive pairs.
  double sp = 0.0, pa = 0.0, pb = 0.0;  ///< Σ y_k y_k−1, Σ y_k, Σ y_k−1 over the pairs.
  double var_model_m2 = 0.0;            ///< Σ of the model's SD code variance per sample.
  double sx = 0.0;                      ///< Σ x, x = 1/sin²(elevation) per sample.
};

/// Pooled estimate of one class.
struct CmcEstimate {
  bool valid = false;
  double rho = 0.0;           ///< Lag-1 correlation, clamped to [0, kCmcMaxRho].
  double var_m2 = 0.0;        ///< s², the CMC variance (mean removal corrected).
  double var_model_m2 = 0.0;  ///< Mean model SD code variance of the samples used.
  double factor = 1.0;        ///< max(1, s²·g / σ²_model), g = (1 + ρ)/(1 − ρ).
  /// The variance as a function of elevation, s²(el) = a + b/sin²(el) (m², a, b ≥ 0), fitted
  /// to the arcs' centred sums at their mean 1/sin²(el) (satellite classes; PLs: b = 0).
  double a_m2 = 0.0, b_m2 = 0.0;
};

class CodeNoiseModel {
 public:
  /// Classes: 0 pseudolites, 1..9 satellites by band digit (L1, L2, L5, ... have their own
  /// code noise). class_of() gives a signal's.
  static constexpr int kClasses = 10;
  static int class_of(bool pseudolite, int band) { return pseudolite ? 0 : band; }

  /// One sample of signal `key` in arc `arc` (class cls) at epoch number `epoch` (counting
  /// up by one per filter epoch): CMC (m) and the model's SD code variance (m²).
  /// x = 1/sin²(elevation) of the sample (1 for a PL: no elevation model).
  void add(int key, long arc, int cls, long epoch, double cmc_m, double var_model_m2,
           double x = 1.0);
  /// Recomputes the pooled estimates from the live arcs and the retired arcs' running sums
  /// (once per epoch).
  void end_epoch();
  /// The variance factor of class cls (`prior` until the estimate is valid).
  double factor(int cls, double prior) const { return est_[cls].valid ? est_[cls].factor : prior; }
  const CmcEstimate& estimate(int cls) const { return est_[cls]; }
  /// The variance factor of a signal of class cls with model SD code variance var_model_m2 at
  /// x = 1/sin²(el) from the elevation fit: max(1, g·(a + b·x)/var_model_m2) (`prior` until the
  /// estimate is valid).
  double factor_at(int cls, double prior, double var_model_m2, double x) const {
    const CmcEstimate& e = est_[cls];
    if (!e.valid || !(var_model_m2 > 0.0)) return prior;
    const double g = (1.0 + e.rho) / (1.0 - e.rho);
    const double f = g * (e.a_m2 + e.b_m2 * x) / var_model_m2;
    return f > 1.0 ? f : 1.0;
  }
  /// g = (1 + ρ)/(1 − ρ) of class cls's measured lag-1 correlation (1 until it is valid).
  double correlation_factor(int cls) const {
    return est_[cls].valid ? (1.0 + est_[cls].rho) / (1.0 - est_[cls].rho) : 1.0;
  }

 private:
  struct Live {
    int cls = 0;
    long last_epoch = 0;
    CmcArc a;
  };
  /// The retired arcs of one arc length n: their count and sums of the centred Σ(y − ȳ)² and
  /// of the model variance (the mean-removal correction h(n) depends on n and ρ only).
  struct LengthSums {
    long count = 0;
    double c0 = 0.0, var_model_m2 = 0.0;
    double x = 0.0, xx = 0.0, xc0 = 0.0;  ///< Σ x̄, Σ x̄², Σ x̄·c0 (x̄: the arc's mean x).
  };
  /// One class's retired arcs as running sums (pass 1: lag-1 sums; pass 2: per length), and
  /// the order they came in, so that the oldest beyond the cap is subtracted again.
  struct Retired {
    double c0 = 0.0, c1 = 0.0, n = 0.0, np = 0.0;
    std::map<long, LengthSums> by_length;
    std::deque<CmcArc> order;
  };
  void retire(const Live& l);
  std::unordered_map<int, Live> live_;  ///< Per signal key: its current arc.
  std::array<Retired, kClasses> retired_;
  std::array<CmcEstimate, kClasses> est_{};
};

}  // namespace plnav::rtk
