// The integer resolution of the carrier-phase batch (batch_phase_ar.hpp; docs/fgo.md "Carrier
// phase"): the stretches.
#include "batch_phase_ar.hpp"

#include <algorithm>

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

}  // namespace plnav::fgo::detail
