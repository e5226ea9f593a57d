#pragma once
// Internal: the labels of the carrier-phase batch (batch_phase.cpp; docs/fgo.md "Carrier
// phase", step 6): per node whether its ambiguities are fixed (the fixed DDs among its arcs and
// the 3D formal sigma of its fixed antenna position), and the pose covariances that sigma
// comes from.
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "../band/batch_band.hpp"
#include "../graph/graph.hpp"
#include "../graph/tc_graph.hpp"
#include "../graph/tc_phase.hpp"

namespace plnav::fgo::detail {

/// The solver of the stage's solves: one BandLm for all (its buffers reused), and whether the
/// last solve was its (then its normal equations are those at the values left in the problem).
struct BpSolver {
  BandLm lm;
  bool band = false;
};

/// The labels: a node is fixed with at least tight.fixed_min_dd fixed DDs among its arcs and,
/// with tight.fixed_max_sigma_m, a 3D formal sigma of its antenna position (scaled by the
/// phase variance factor) at most that bound.
/// poses receives the pose covariances (one per node, the arcs marginalised) when the bound
/// needed them, else it is left empty.
void bp_label_nodes(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
                    const std::vector<GnssEpoch>& epochs, const FgoOptions& opt,
                    const TightOptions& tight, const PhaseArcs& arcs, const DdBasis& basis,
                    const std::vector<bool>& fixed, std::vector<double>& amb, BpSolver& solver,
                    TightResult& out, std::vector<Eigen::Matrix<double, 6, 6>>& poses);

}  // namespace plnav::fgo::detail
