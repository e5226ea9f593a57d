#pragma once
// Internal: the carrier-phase stage of the tightly coupled batch (docs/fgo.md "Carrier
// phase"): phase factors and arc ambiguities added to the solved code-only problem, the float
// solve, LAMBDA on the DD ambiguities' covariance, the fixed solve.
#include <functional>
#include <vector>

#include <ceres/ceres.h>

#include "../graph/graph.hpp"
#include "../graph/tc_graph.hpp"

namespace plnav::fgo::detail {

/// Attaches an AttachedFactor at node k of the caller's problem (batch_tight.cpp).
using AttachAt = std::function<ceres::ResidualBlockId(AttachedFactor&&, size_t)>;

/// epochs[e] sits at node node_of_epoch[e]. amb receives one ambiguity (cycles) per arc; the
/// caller's attach resolves kArcBlock + i to &amb[i] (amb is sized here before any attach and
/// never resized after). Fills out.phase_*, out.ambiguity, out.fixed_nodes and the phase
/// fields of out.nodes; leaves the solution in the problem's blocks. Nothing happens without
/// phase rows; the phase rows of an epoch without a node (outside the IMU span) are ignored,
/// arcs included. extras: each node's clock and bias blocks (for the band covariance), the
/// node's multipath states appended here. mp: with
/// tight.phase_mp_tau_s > 0 the multipath states (m, MpLayout), sized here before any attach
/// (the caller's attach resolves kMpBlock + i to &mp[i]); empty otherwise. pose_cov: the pose
/// covariances that the labels computed at the values left in the problem, the arcs
/// marginalised (from the last band solve's normal equations: band_pose_covariances' result
/// there to rounding, 3e-13 relative on the 1 h bench), one per node, for the caller's final
/// covariance; empty when the labels computed none.
void solve_carrier_phase(ceres::Problem& problem, const BatchChain& c,
                         const std::vector<Eigen::Vector2d>& clock,
                         const std::vector<GnssEpoch>& epochs, const FgoOptions& opt,
                         const TightOptions& tight, const ceres::LossFunction* loss,
                         const AttachAt& attach, NodeExtraBlocks& extras, std::vector<double>& amb,
                         std::vector<double>& mp, TightResult& out,
                         std::vector<Eigen::Matrix<double, 6, 6>>& pose_cov);

}  // namespace plnav::fgo::detail
