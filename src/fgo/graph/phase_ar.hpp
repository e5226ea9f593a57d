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

}  // namespace plnav::fgo::detail
