#pragma once
// Internal: the integer search on double-difference ambiguities shared by the carrier-phase
// batch (batch/batch_phase.cpp) and the fixed-lag window (fixed_lag/window_ar.cpp); docs/fgo.md
// "Carrier phase": LAMBDA with the ratio test, partial fixing, an optional bootstrap success-rate
// test.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/tight.hpp"

namespace plnav::fgo::detail {

/// The outcome of the integer search on a set of DD ambiguities.
struct DdIntegerFix {
  bool accepted = false;
  std::vector<int> rows;  ///< Positions (into the searched set) fixed.
  Eigen::VectorXd z;      ///< Their integers (cycles), in rows' order.
  /// LAMBDA's ratio of the accepted set; not accepted: of the full set, or of the first searched
  /// set LAMBDA solved.
  double ratio = std::numeric_limits<double>::quiet_NaN();
  /// Empty when accepted; else "too_few", "lambda: <why>", "ratio" or "success_rate" (a set
  /// passed the ratio test but not min_success_rate, and no smaller one passed both).
  std::string reason;
};

/// Success rate of integer bootstrapping (probability, 0..1) of DD ambiguities with covariance Q
/// (cycles²), approximated by the ADOP (Teunissen): P ≈ (2Φ(1 / (2·ADOP)) − 1)^n, ADOP =
/// det(Q)^(1/(2n)) cycles (invariant under LAMBDA's decorrelation). 0 when Q is not positive
/// definite.
double dd_bootstrap_success_rate(const Eigen::MatrixXd& Q);

/// LAMBDA with the ratio test (t.ar_ratio_threshold) on the float DDs a (cycles) with covariance
/// Q (cycles²); with t.ar_partial, the set shrinks by its largest-variance DD until the test
/// passes or fewer than t.ar_min_ambiguities remain. min_success_rate > 0: a set is accepted only
/// when dd_bootstrap_success_rate of its covariance is at least this too (both smoothers pass
/// tight.ar_min_success_rate); ≤ 0: no such test.
DdIntegerFix resolve_dd_integers(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                 const TightOptions& t, double min_success_rate = 0.0);

/// The float DDs `rows` of (a, Q) conditioned on the DDs `known` being the integers z_known:
/// a_c = a_r − Q_rk Q_kk⁻¹ (a_k − z_k), Q_c = Q_rr − Q_rk Q_kk⁻¹ Q_kr (cycles, cycles²; Q_kk
/// symmetrised first), the float of a solve with the known DDs held. Both smoothers' search
/// after a partial fix (the batch's later stretches, the fixed lag's held DDs). False when Q_kk
/// is not factorisable (a_c, Q_c then undefined).
bool dd_conditional(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                    const std::vector<int>& known, const std::vector<double>& z_known,
                    const std::vector<int>& rows, Eigen::VectorXd& a_c, Eigen::MatrixXd& Q_c);

}  // namespace plnav::fgo::detail
