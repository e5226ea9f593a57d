#pragma once
// Internal: the integer resolution of the carrier-phase batch (batch_phase.cpp; docs/fgo.md
// "Carrier phase"): the stretches of a run between its blocked epochs (the conditional float
// DDs and the integer search: ../graph/phase_ar.hpp).
#include <vector>

#include <Eigen/Core>

#include "../graph/tc_phase.hpp"

namespace plnav::fgo::detail {

/// An epoch with fewer phase rows than this is blocked: it ends a stretch (issue 22's "4
/// signals": three position unknowns and the clock).
inline constexpr int kMinStretchPhaseRows = 4;

/// One stretch: a maximal run of epochs with at least kMinStretchPhaseRows phase rows, and the
/// DD basis rows that belong to it (the stretch where the row's two arcs share most epochs).
struct BpStretch {
  size_t first_epoch = 0, last_epoch = 0;
  std::vector<int> dd_rows;
};

/// The stretches of a run, in time order, those without a DD row left out. per_stretch false:
/// one stretch over the whole run holding every DD row. A row whose arcs share epochs only in
/// blocked epochs belongs to no stretch (float).
std::vector<BpStretch> bp_stretches(const std::vector<GnssEpoch>& epochs, const PhaseArcs& arcs,
                                    const DdBasis& basis, bool per_stretch);

}  // namespace plnav::fgo::detail
