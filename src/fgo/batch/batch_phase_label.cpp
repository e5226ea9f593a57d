// The labels of the carrier-phase batch (batch_phase_label.hpp; docs/fgo.md "Carrier phase").
#include "batch_phase_label.hpp"

#include <algorithm>
#include <cmath>

namespace plnav::fgo::detail {

namespace {

/// The pose covariances of every node with the arcs marginalised at the problem's values: from
/// the last band solve's normal equations, taken from it (the same J^T J as
/// band_arrow_covariances evaluates there, without a second evaluation of every factor), else
/// band_arrow_covariances.
bool bpl_pose_covariances(ceres::Problem& problem, const BatchChain& c,
                          const NodeExtraBlocks& extras, BpSolver& solver, std::vector<double>& amb,
                          std::vector<Eigen::Matrix<double, 6, 6>>& poses) {
  if (solver.band) {
    std::vector<const double*> pose_blocks;
    for (const StateBlocks& b : c.blocks)
      pose_blocks.push_back(b.pose);
    BandArrow a;
    if (solver.lm.take_arrow(pose_blocks, a) && arrow_covariances(a, poses)) return true;
  }
  std::vector<double*> globals;
  for (double& a : amb)
    globals.push_back(&a);
  return band_arrow_covariances(problem, c, extras, globals, &poses, nullptr);
}

}  // namespace

/// The labels: a node is fixed with at least tight.fixed_min_dd fixed DDs among its arcs and,
/// with tight.fixed_max_sigma_m, a 3D formal sigma of its antenna position (scaled by the
/// phase variance factor) at most that bound.
void bp_label_nodes(ceres::Problem& problem, const BatchChain& c, const NodeExtraBlocks& extras,
                    const std::vector<GnssEpoch>& epochs, const FgoOptions& opt,
                    const TightOptions& tight, const PhaseArcs& arcs, const DdBasis& basis,
                    const std::vector<bool>& fixed, std::vector<double>& amb, BpSolver& solver,
                    TightResult& out, std::vector<Eigen::Matrix<double, 6, 6>>& poses) {
  poses.clear();
  bool have_cov = false;
  if (tight.fixed_max_sigma_m > 0.0)
    have_cov = bpl_pose_covariances(problem, c, extras, solver, amb, poses);
  for (size_t k = 0; k < c.nodes.size(); ++k) {
    if (c.nodes[k].fix < 0) continue;
    TightNodeInfo& info = out.nodes[k];
    info.fixed_dd = fixed_dd_at_epoch(epochs[size_t(c.nodes[k].fix)], arcs, basis, fixed);
    info.ambiguities_fixed = info.fixed_dd >= tight.fixed_min_dd;
    if (info.ambiguities_fixed && tight.fixed_max_sigma_m > 0.0) {
      if (have_cov) {
        const NavState s = state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m);
        const Eigen::Matrix3d C = antenna_cov_enu(s, poses[k], opt.lever_arm_frd_m);
        info.fixed_sigma_3d_m = std::sqrt(std::max(0.0, C.trace() * out.phase_variance_factor));
      }
      // Without a covariance (band recursion refused) no node is labelled fixed.
      if (!(info.fixed_sigma_3d_m <= tight.fixed_max_sigma_m)) {
        info.ambiguities_fixed = false;
        ++out.fixed_nodes_sigma_rejected;
      }
    }
    out.fixed_nodes += info.ambiguities_fixed ? 1 : 0;
  }
  if (!have_cov) poses.clear();
}

}  // namespace plnav::fgo::detail
