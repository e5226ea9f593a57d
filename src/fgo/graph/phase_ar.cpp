// The integer search on DD ambiguities shared by the carrier-phase batch and the fixed-lag
// window (phase_ar.hpp; docs/fgo.md "Carrier phase").
#include "phase_ar.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>

#include "plnav/rtk/lambda.hpp"

namespace plnav::fgo::detail {

double dd_bootstrap_success_rate(const Eigen::MatrixXd& Q) {
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (Q + Q.transpose()));
  if (llt.info() != Eigen::Success) return 0.0;
  const long n = Q.rows();
  double log_det = 0.0;
  for (long i = 0; i < n; ++i)
    log_det += 2.0 * std::log(llt.matrixL()(i, i));
  const double adop = std::exp(log_det / (2.0 * static_cast<double>(n)));
  const double p1 = std::erf(1.0 / (2.0 * adop) / std::sqrt(2.0));  // 2Φ(x) − 1 = erf(x/√2)
  return std::pow(p1, static_cast<double>(n));
}

DdIntegerFix resolve_dd_integers(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                 const TightOptions& t, double min_success_rate) {
  DdIntegerFix out;
  const int m = static_cast<int>(a.size());
  std::vector<int> order(size_t(m), 0);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int p, int q) { return Q(p, p) < Q(q, q); });
  out.reason = "too_few";
  for (int n = m; n >= t.ar_min_ambiguities; --n) {
    Eigen::VectorXd as(n);
    Eigen::MatrixXd Qs(n, n);
    for (int i = 0; i < n; ++i) {
      as[i] = a[order[size_t(i)]];
      for (int j = 0; j < n; ++j)
        Qs(i, j) = Q(order[size_t(i)], order[size_t(j)]);
    }
    const rtk::LambdaResult r = rtk::lambda_search(as, 0.5 * (Qs + Qs.transpose()), 2);
    if (!r.ok) {
      out.reason = "lambda: " + r.reason;
    } else {
      if (n == m || !std::isfinite(out.ratio)) out.ratio = r.ratio;
      const bool passes_ratio = r.ratio >= t.ar_ratio_threshold;
      const bool precise =
          min_success_rate <= 0.0 || dd_bootstrap_success_rate(Qs) >= min_success_rate;
      if (passes_ratio && precise) {
        out.accepted = true;
        out.ratio = r.ratio;
        out.rows.assign(order.begin(), order.begin() + n);
        out.z = r.candidates[0];
        out.reason.clear();
        return out;
      }
      if (passes_ratio) {
        out.reason = "success_rate";
      } else if (out.reason != "success_rate") {
        out.reason = "ratio";
      }
    }
    if (!t.ar_partial) break;
  }
  return out;
}

bool dd_conditional(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                    const std::vector<int>& known, const std::vector<double>& z_known,
                    const std::vector<int>& rows, Eigen::VectorXd& a_c, Eigen::MatrixXd& Q_c) {
  const long nr = static_cast<long>(rows.size()), nk = static_cast<long>(known.size());
  a_c.resize(nr);
  Q_c.resize(nr, nr);
  for (long i = 0; i < nr; ++i) {
    a_c[i] = a[rows[size_t(i)]];
    for (long j = 0; j < nr; ++j)
      Q_c(i, j) = Q(rows[size_t(i)], rows[size_t(j)]);
  }
  if (nk == 0) return true;
  Eigen::MatrixXd Q_kk(nk, nk), Q_rk(nr, nk);
  Eigen::VectorXd d(nk);
  for (long i = 0; i < nk; ++i) {
    d[i] = a[known[size_t(i)]] - z_known[size_t(i)];
    for (long j = 0; j < nk; ++j)
      Q_kk(i, j) = Q(known[size_t(i)], known[size_t(j)]);
  }
  for (long i = 0; i < nr; ++i)
    for (long j = 0; j < nk; ++j)
      Q_rk(i, j) = Q(rows[size_t(i)], known[size_t(j)]);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (Q_kk + Q_kk.transpose()));
  if (ldlt.info() != Eigen::Success) return false;
  a_c -= Q_rk * ldlt.solve(d);
  Q_c -= Q_rk * ldlt.solve(Q_rk.transpose());
  return true;
}

}  // namespace plnav::fgo::detail
