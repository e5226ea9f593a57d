// The RTK filter's post-fit test: after the float update every double-differenced phase
// residual at the updated state must lie within postfit_sigma_factor of its DD sigma; a phase
// beyond it (an undetected slip, a multipath jump) restarts its arc, worst first, and the
// update is redone from the prior. Model: docs/rtk.md "The estimator".
#include <algorithm>
#include <cmath>

#include "plnav/core/median.hpp"
#include "rtk_engine.hpp"

namespace plnav::rtk {
namespace {

/// Arcs restarted by the post-fit test per epoch, at most (each costs one more update): more
/// simultaneous undetected slips than this on converged arcs leave the epoch to the next one.
constexpr int kEngPostfitMaxRestarts = 4;

}  // namespace

double RtkFilter::Impl::sd_phase_residual_m(int i, const Eigen::VectorXd& x) const {
  const EngSignal& s = sig_[i];
  return s.phase_sd_m - predicted_sd_m(i, x.head<3>()) - s.lambda_m * x(s.state);
}

int RtkFilter::Impl::phase_outlier(const Eigen::VectorXd& x, double k_sigma,
                                   bool skip_fresh) const {
  // Per group: the DD residuals (signal − pivot) at x, the pivot being the phase reference
  // (else the highest other signal), each against its DD measurement sigma. After an update
  // the residual's variance R − HPHᵀ is below R, so a consistent phase fails k = 4 with
  // probability < 1e-4. When one fails, the culprit is the signal farthest from the group's
  // median SD residual (the median cancels the receiver clock difference and also exposes a
  // slipped pivot).
  int worst = -1;
  double worst_score = 0.0;
  std::vector<int> idx;
  std::vector<double> res;
  for (size_t g = 0; g < groups_.size(); ++g) {
    idx.clear();
    res.clear();
    int pivot = -1;
    for (size_t i = 0; i < sig_.size(); ++i) {
      const EngSignal& s = sig_[i];
      if (s.group != static_cast<int>(g) || !s.phase || (skip_fresh && s.fresh)) continue;
      const int ii = static_cast<int>(i);
      if (ii == groups_[g].ref_phase ||
          (pivot != groups_[g].ref_phase &&
           (pivot < 0 || s.elevation_rad > sig_[pivot].elevation_rad))) {
        pivot = ii;
      }
      idx.push_back(ii);
      res.push_back(sd_phase_residual_m(ii, x));
    }
    if (idx.size() < 2) continue;
    const size_t qp = static_cast<size_t>(std::find(idx.begin(), idx.end(), pivot) - idx.begin());
    bool fail = false;
    for (size_t q = 0; q < idx.size(); ++q) {
      const double sigma_m = std::sqrt(sig_[idx[q]].var_phase_sd_m2 + sig_[pivot].var_phase_sd_m2);
      fail = fail || (q != qp && std::abs(res[q] - res[qp]) > k_sigma * sigma_m);
    }
    if (!fail) continue;
    const double med = mean_of_two_median(res);
    for (size_t q = 0; q < idx.size(); ++q) {
      // Two arcs only: the median is their mean; the non-pivot one is taken.
      const double tie = q == qp ? 0.999 : 1.0;
      const double score = tie * std::abs(res[q] - med) / std::sqrt(sig_[idx[q]].var_phase_sd_m2);
      if (score > worst_score) {
        worst_score = score;
        worst = idx[q];
      }
    }
  }
  return worst;
}

void RtkFilter::Impl::restart_arc(int i, double t_s) {
  EngSignal& s = sig_[i];
  EngArc& a = arcs_[s.state - kEngPos];
  const bool half = a.half_cycle;
  close_arc(s.state - kEngPos);
  s.state = -1;
  s.phase = false;
  if (!s.code) return;
  const double phase_sd_cyc = s.phase_sd_m / s.lambda_m;
  const int slot = open_arc(s.key, t_s, phase_sd_cyc - s.code_sd_m / s.lambda_m,
                            opt_.initial_ambiguity_sigma_m / s.lambda_m);
  arcs_[slot].half_cycle = half;
  s.state = kEngPos + slot;
  s.phase = true;
  s.fresh = true;
}

int RtkFilter::Impl::float_update_postfit(double t_s, int* n_restarts) {
  if (!(opt_.postfit_sigma_factor > 0.0)) return float_update();
  const Eigen::VectorXd x0 = x_;
  const Eigen::MatrixXd p0 = P_;
  struct Restarted {
    int state;
    double init_cyc, var_cyc2;
  };
  std::vector<Restarted> restarted;
  int n_dd = float_update();
  for (int pass = 0; pass < kEngPostfitMaxRestarts && n_dd > 0; ++pass) {
    // Arcs that started this epoch fit anything: left out.
    const int worst = phase_outlier(x_, opt_.postfit_sigma_factor, true);
    if (worst < 0) break;
    // Back to the prior, with the arcs restarted so far at their new start (the state may
    // have grown beyond x0 by a restart).
    const long n0 = x0.size();
    x_.head(n0) = x0;
    x_.tail(x_.size() - n0).setZero();
    P_.setZero();
    P_.topLeftCorner(n0, n0) = p0;
    for (size_t i = 0; i < arcs_.size(); ++i) {
      if (arcs_[i].key >= 0) continue;  // a closed slot (restarted without code): no rows
      x_(kEngPos + static_cast<long>(i)) = 0.0;
      P_.row(kEngPos + static_cast<long>(i)).setZero();
      P_.col(kEngPos + static_cast<long>(i)).setZero();
    }
    for (const Restarted& r : restarted) {
      x_(r.state) = r.init_cyc;
      P_.row(r.state).setZero();
      P_.col(r.state).setZero();
      P_(r.state, r.state) = r.var_cyc2;
    }
    restart_arc(worst, t_s);
    const int k = sig_[worst].state;
    if (k >= 0) restarted.push_back(Restarted{k, x_(k), P_(k, k)});
    count("arc_restarted_postfit");
    ++*n_restarts;
    n_dd = float_update();
  }
  return n_dd;
}

}  // namespace plnav::rtk
