#pragma once
// Internal: the integer resolution of the carrier-phase batch (batch_phase.cpp; docs/fgo.md
// "Carrier phase"): the stretches of a run between its blocked epochs and the float DDs of a
// stretch conditioned on the DDs already fixed (the integer search: ../graph/phase_ar.hpp).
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

/// The float DDs `rows` of (a, Q) conditioned on the DDs `fixed` being the integers z_fixed:
/// a_c = a_r − Q_rf Q_ff⁻¹ (a_f − z_f), Q_c = Q_rr − Q_rf Q_ff⁻¹ Q_fr (cycles, cycles²).
void bp_conditional(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                    const std::vector<int>& fixed, const std::vector<double>& z_fixed,
                    const std::vector<int>& rows, Eigen::VectorXd& a_c, Eigen::MatrixXd& Q_c);

}  // namespace plnav::fgo::detail
