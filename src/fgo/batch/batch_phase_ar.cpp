// The integer resolution of the carrier-phase batch (batch_phase_ar.hpp; docs/fgo.md "Carrier
// phase"): stretches, conditional float DDs.
#include "batch_phase_ar.hpp"

#include <algorithm>

#include <Eigen/Dense>

namespace plnav::fgo::detail {

std::vector<BpStretch> bp_stretches(const std::vector<GnssEpoch>& epochs, const PhaseArcs& arcs,
                                    const DdBasis& basis, bool per_stretch) {
  // Stretch index per epoch, -1 where blocked.
  std::vector<int> stretch_of(epochs.size(), -1);
  std::vector<BpStretch> all;
  for (size_t e = 0; e < epochs.size(); ++e) {
    const bool open = per_stretch ? epochs[e].phases.size() >= size_t(kMinStretchPhaseRows)
                                  : !epochs[e].phases.empty();
    if (!open) continue;
    const bool extends = per_stretch ? (e > 0 && stretch_of[e - 1] >= 0) : !all.empty();
    if (!extends) all.push_back({e, e, {}});
    all.back().last_epoch = e;
    stretch_of[e] = static_cast<int>(all.size()) - 1;
  }
  for (size_t k = 0; k < basis.child.size(); ++k) {
    const std::vector<size_t>& a = arcs.arcs[size_t(basis.child[k])].epochs;
    const std::vector<size_t>& b = arcs.arcs[size_t(basis.parent[k])].epochs;
    std::vector<size_t> shared;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
    std::vector<int> count(all.size(), 0);
    for (size_t e : shared)
      if (stretch_of[e] >= 0) ++count[size_t(stretch_of[e])];
    const auto best = std::max_element(count.begin(), count.end());
    if (best != count.end() && *best > 0)
      all[size_t(best - count.begin())].dd_rows.push_back(static_cast<int>(k));
  }
  std::vector<BpStretch> out;
  for (BpStretch& s : all)
    if (!s.dd_rows.empty()) out.push_back(std::move(s));
  return out;
}

void bp_conditional(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                    const std::vector<int>& fixed, const std::vector<double>& z_fixed,
                    const std::vector<int>& rows, Eigen::VectorXd& a_c, Eigen::MatrixXd& Q_c) {
  const long nr = static_cast<long>(rows.size()), nf = static_cast<long>(fixed.size());
  a_c.resize(nr);
  Q_c.resize(nr, nr);
  for (long i = 0; i < nr; ++i) {
    a_c[i] = a[rows[size_t(i)]];
    for (long j = 0; j < nr; ++j)
      Q_c(i, j) = Q(rows[size_t(i)], rows[size_t(j)]);
  }
  if (nf == 0) return;
  Eigen::MatrixXd Q_ff(nf, nf), Q_rf(nr, nf);
  Eigen::VectorXd d(nf);
  for (long i = 0; i < nf; ++i) {
    d[i] = a[fixed[size_t(i)]] - z_fixed[size_t(i)];
    for (long j = 0; j < nf; ++j)
      Q_ff(i, j) = Q(fixed[size_t(i)], fixed[size_t(j)]);
  }
  for (long i = 0; i < nr; ++i)
    for (long j = 0; j < nf; ++j)
      Q_rf(i, j) = Q(rows[size_t(i)], fixed[size_t(j)]);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Q_ff);
  a_c -= Q_rf * ldlt.solve(d);
  Q_c -= Q_rf * ldlt.solve(Q_rf.transpose());
}

}  // namespace plnav::fgo::detail
