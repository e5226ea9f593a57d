// Integer ambiguity resolution of the RTK filter: DD float ambiguities and their covariance
// from the SD states, LAMBDA with the ratio test, partial fixing (lowest elevation dropped
// first), the conditional position update, the fix's validation by its DD phase residuals, and
// fix-and-hold. Strategy: docs/rtk.md "The estimator".
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "plnav/rtk/lambda.hpp"
#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// A DD phase residual at the fixed state beyond this many of its sigmas rejects the fix (4σ: a
/// correct fix fails it with probability < 1e-4 per residual under the Gaussian phase model).
constexpr double kEngFixResidualSigmas = 4.0;
/// The ratio reported when the best candidate fits exactly (RTKLIB caps its ratio likewise).
constexpr double kEngRatioCap = 999.9;

/// Partial fixing tries at most this many sets per epoch (the full one included): dropping
/// more than a few low satellites rarely rescues an epoch, and each try is a LAMBDA search.
constexpr int kEngMaxFixTries = 10;

enum class EngTry { kOk, kLambdaFailed, kRatio, kValidation };

}  // namespace

EngFix RtkFilter::Impl::resolve() {
  EngFix out;
  fix_culprit_ = -1;
  struct Cand {
    int k, r;
    double el;
  };
  std::vector<Cand> cand;
  for (size_t g = 0; g < groups_.size(); ++g) {
    // Each group's AR reference: its highest fixable signal (any choice gives the same set).
    auto fixable = [&](const EngSignal& s) {
      // A code-only signal has no arc state (state -1): test before indexing the arcs.
      if (!s.phase || s.state < kEngPos || s.group != static_cast<int>(g)) return false;
      const EngArc& a = arcs_[s.state - kEngPos];
      return !a.half_cycle && a.epochs >= opt_.min_lock_epochs &&
             (s.sat->pseudolite || s.elevation_rad >= opt_.min_fix_elevation_rad);
    };
    // Satellites before pseudolites, then the highest.
    auto score = [](const EngSignal& s) {
      return s.elevation_rad - (s.sat->pseudolite ? 2.0 : 0.0);
    };
    int ref = -1;
    for (size_t i = 0; i < sig_.size(); ++i) {
      if (fixable(sig_[i]) && (ref < 0 || score(sig_[i]) > score(sig_[ref]))) {
        ref = static_cast<int>(i);
      }
    }
    if (ref < 0) continue;
    for (size_t i = 0; i < sig_.size(); ++i) {
      if (static_cast<int>(i) != ref && fixable(sig_[i])) {
        cand.push_back(Cand{static_cast<int>(i), ref, sig_[i].elevation_rad});
      }
    }
  }
  std::stable_sort(cand.begin(), cand.end(),
                   [](const Cand& a, const Cand& b) { return a.el > b.el; });
  const size_t n_min = static_cast<size_t>(opt_.min_fix_ambiguities);
  if (cand.size() < n_min) {
    count("fix_too_few_ambiguities");
    return out;
  }
  EngTry last = EngTry::kOk;
  std::vector<int> sk, sr;
  int tries = 0;
  for (size_t n = cand.size(); n >= n_min && tries < kEngMaxFixTries; --n, ++tries) {
    sk.clear();
    sr.clear();
    // Lowest elevation first: LAMBDA's factorisation conditions from the last index, so the
    // most precise (highest) ambiguities last need fewer decorrelating permutations.
    for (size_t i = n; i-- > 0;) {
      sk.push_back(cand[i].k);
      sr.push_back(cand[i].r);
    }
    EngFix f;
    const bool ok = try_fix(sk, sr, n < cand.size(), &f);
    out.ratio = f.ratio;
    if (ok) {
      if (n < cand.size()) count("partial_fixes");
      return f;
    }
    last = f.n < 0 ? EngTry::kValidation : (f.ratio > 0.0 ? EngTry::kRatio : EngTry::kLambdaFailed);
    if (!opt_.partial_fixing) break;
  }
  // A held arc that does not fit: its hold was wrong (an undetected slip after it was held);
  // restarted from its code, the arc no longer carries the held integer.
  if (last == EngTry::kValidation && fix_culprit_ >= 0 &&
      arcs_[sig_[fix_culprit_].state - kEngPos].held_ref_key >= 0) {
    restart_arc(fix_culprit_, last_t_s_);
    count("hold_released");
  }
  count(last == EngTry::kValidation ? "fix_rejected_validation"
        : last == EngTry::kRatio    ? "fix_rejected_ratio"
                                    : "lambda_failed");
  return out;
}

bool RtkFilter::Impl::try_fix(const std::vector<int>& sk, const std::vector<int>& sr, bool partial,
                              EngFix* fix) {
  const int na = static_cast<int>(sk.size());
  Eigen::VectorXd a(na);
  Eigen::MatrixXd qa(na, na), qxa(3, na);
  for (int i = 0; i < na; ++i) {
    const int si = sig_[sk[i]].state, ri = sig_[sr[i]].state;
    a(i) = x_(si) - x_(ri);
    qxa.col(i) = P_.block<3, 1>(0, si) - P_.block<3, 1>(0, ri);
    for (int j = 0; j < na; ++j) {
      const int sj = sig_[sk[j]].state, rj = sig_[sr[j]].state;
      qa(i, j) = P_(si, sj) - P_(si, rj) - P_(ri, sj) + P_(ri, rj);
    }
  }
  const LambdaResult lam = lambda_search(a, qa, 2);
  count("lambda_calls");
  fix->ratio = 0.0;
  if (!lam.ok || lam.candidates.empty()) return false;
  fix->ratio = std::isnan(lam.ratio) ? 0.0 : std::min(lam.ratio, kEngRatioCap);
  if (!(lam.ratio >= opt_.ratio_threshold)) return false;
  // A success-rate failure is counted as a ratio failure; with success_rate_lookback the
  // epoch's first such set that validates is kept as pending (run_rtk may confirm it later).
  const bool sr_ok = lam.bootstrap_success_rate >= opt_.min_success_rate &&
                     !(partial && lam.bootstrap_success_rate < opt_.partial_min_success_rate);
  if (!sr_ok && !(opt_.success_rate_lookback && !pending_fix_.fixed)) return false;

  const Eigen::VectorXd& zc = lam.candidates[0];
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(qa);
  fix->p_ecef_m = x_.head<3>() - qxa * ldlt.solve(a - zc);
  fix->cov_m2 = P_.topLeftCorner<3, 3>() - qxa * ldlt.solve(qxa.transpose());
  fix->z_cyc = zc;
  fix->sig_k = sk;
  fix->sig_ref = sr;
  fix->n = na;
  // A set tried only as a lookback candidate must not name a culprit for the epoch's
  // hold release: the option relabels epochs after the run, it does not steer the filter.
  const int culprit_before = fix_culprit_;
  const bool valid = validate_fix(*fix, ldlt.solve(a - zc));
  if (!sr_ok) {
    fix_culprit_ = culprit_before;
    if (valid) {
      pending_fix_ = *fix;
      pending_fix_.fixed = true;
      pending_fix_.partial = partial;
    }
    return false;
  }
  if (!valid) {
    fix->n = -1;  // marks the reason for resolve()
    return false;
  }
  fix->fixed = true;
  return true;
}

bool RtkFilter::Impl::validate_fix(const EngFix& fix, const Eigen::VectorXd& w) {
  // The whole state conditioned on the fix, x − P_xa Q_a⁻¹ (â − z) (w = Q_a⁻¹ (â − z)): then
  // EVERY DD phase (fixed or not) must fit it within its own DD measurement sigma. A wrong
  // integer leaves a sizeable fraction of a wavelength on some fixed DD; a float arc with an
  // undetected slip, which the fixed subset would not see, leaves its slip on its own DD.
  const long n = x_.size();
  Eigen::VectorXd x_fix = x_;
  for (size_t i = 0; i < fix.sig_k.size(); ++i) {
    const int si = sig_[fix.sig_k[i]].state, ri = sig_[fix.sig_ref[i]].state;
    x_fix -= (P_.col(si) - P_.col(ri)).head(n) * w(static_cast<long>(i));
  }
  x_fix.head<3>() = fix.p_ecef_m;
  // Fresh arcs included: the fixed ones among them are tied to their integers in x_fix.
  const int culprit = phase_outlier(x_fix, kEngFixResidualSigmas, false);
  if (culprit >= 0 && fix_culprit_ < 0) fix_culprit_ = culprit;
  return culprit < 0;
}

bool RtkFilter::Impl::confirm_fix(const EngFix* fix) {
  if (fix == nullptr) {
    last_fix_.clear();
    fix_streak_ = 0;
    return false;
  }
  std::vector<EngFixedDd> now;
  for (size_t i = 0; i < fix->sig_k.size(); ++i) {
    const int k = sig_[fix->sig_k[i]].key, r = sig_[fix->sig_ref[i]].key;
    now.push_back(
        EngFixedDd{k, r, arc_number_[k], arc_number_[r], fix->z_cyc(static_cast<long>(i))});
  }
  // Agrees: the two sets share at least one DD of the same two arcs, and every shared DD has
  // the same integer (disjoint sets, e.g. after a reference change, do not confirm each other).
  bool agree = false;
  bool contradicts = false;
  for (const EngFixedDd& d : now)
    for (const EngFixedDd& p : last_fix_)
      if (d.key == p.key && d.ref_key == p.ref_key && d.arc == p.arc && d.ref_arc == p.ref_arc) {
        agree = true;
        contradicts = contradicts || d.z_cyc != p.z_cyc;
      }
  agree = agree && !contradicts;
  fix_streak_ = agree ? fix_streak_ + 1 : 1;
  last_fix_ = std::move(now);
  if (fix_streak_ < opt_.fix_confirm_epochs) {
    count("fix_unconfirmed");
    return false;
  }
  return true;
}

void RtkFilter::Impl::hold(const EngFix& fix) {
  // The fixed DD ambiguities as pseudo-observations of the SD states, sigma hold_sigma_cyc,
  // each arc's DD ONCE per (arc, reference arc): applied at every fixed epoch the held
  // information would pile up (σ/√N) until no phase could overrule a wrong hold.
  std::vector<int> rows;
  for (size_t i = 0; i < fix.sig_k.size(); ++i) {
    const EngArc& a = arcs_[sig_[fix.sig_k[i]].state - kEngPos];
    const EngSignal& ref = sig_[fix.sig_ref[i]];
    if (a.held_ref_key != ref.key || a.held_ref_arc != arc_number_[ref.key]) {
      rows.push_back(static_cast<int>(i));
    }
  }
  const int na = static_cast<int>(rows.size());
  if (na == 0) return;
  std::vector<int> cols;
  std::vector<int> ck(na), cr(na);
  auto col = [&](int state) {
    auto it = std::find(cols.begin(), cols.end(), state);
    if (it != cols.end()) return static_cast<int>(it - cols.begin());
    cols.push_back(state);
    return static_cast<int>(cols.size()) - 1;
  };
  for (int i = 0; i < na; ++i) {
    ck[i] = col(sig_[fix.sig_k[rows[i]]].state);
    cr[i] = col(sig_[fix.sig_ref[rows[i]]].state);
  }
  const int nc = static_cast<int>(cols.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(na, nc);
  Eigen::VectorXd v(na);
  for (int i = 0; i < na; ++i) {
    h(i, ck[i]) = 1.0;
    h(i, cr[i]) = -1.0;
    v(i) = fix.z_cyc(rows[i]) - (x_(cols[ck[i]]) - x_(cols[cr[i]]));
  }
  const Eigen::MatrixXd pht = P_(Eigen::all, cols) * h.transpose();
  Eigen::MatrixXd s = h * pht(cols, Eigen::all);
  s.diagonal().array() += opt_.hold_sigma_cyc * opt_.hold_sigma_cyc;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(s);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::MatrixXd k = ldlt.solve(pht.transpose()).transpose();
  x_ += k * v;
  P_.noalias() -= k * pht.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  for (int i = 0; i < na; ++i) {
    EngArc& a = arcs_[sig_[fix.sig_k[rows[i]]].state - kEngPos];
    const int ref_key = sig_[fix.sig_ref[rows[i]]].key;
    a.held_ref_key = ref_key;
    a.held_ref_arc = arc_number_[ref_key];
  }
  count("hold_updates");
}

}  // namespace plnav::rtk
