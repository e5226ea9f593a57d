#pragma once
// Internal: the carrier-phase pieces of the tightly coupled batch (docs/fgo.md "Carrier
// phase"): the ambiguity arcs of a run, the double-difference basis (a spanning tree per
// system and band from a reference arc), the phase factors of an epoch as AttachedFactor values
// and the per-node "fixed" labels.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "attached_factor.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav::fgo::detail {

/// Block kind of arc i's ambiguity (cycles): kArcBlock + i. The node offset of such a key is
/// ignored: an arc's state is global to the run, not a node's.
inline constexpr int kArcBlock = 1 << 20;
/// Block kind of multipath state i (MpLayout, metres): kMpBlock + i, node offset ignored too.
inline constexpr int kMpBlock = 1 << 24;

/// One ambiguity arc (PhaseRow::arc): the epochs it spans and its place in the DD basis.
struct PhaseArc {
  std::string name;   ///< "G05/1/3".
  std::string group;  ///< DD group: system letter + band ("G1"); pseudolites "P1" (own group).
  double wavelength_m = 0.0;
  size_t first_epoch = 0, last_epoch = 0;
  int rows = 0;
  double elevation_sum_rad = 0.0;
  std::vector<size_t> epochs;  ///< Epoch indices with a row of this arc, increasing.
  /// DD partner on the way to the group's reference (-1: the reference, or no partner that
  /// shares an epoch with the arc: then float only).
  int parent = -1;
  bool reference = false;
};

/// Arcs in order of first appearance, and the index of each by name. InputError when one arc
/// name has two wavelengths or two groups.
struct PhaseArcs {
  std::vector<PhaseArc> arcs;
  std::map<std::string, int> index;
};
PhaseArcs phase_arcs(const std::vector<GnssEpoch>& epochs);

/// The DD basis: per group the reference is the arc with most rows (ties: higher mean
/// elevation); then, greedily, the arc sharing most epochs with an arc already in the tree
/// joins with that arc as its parent (a spanning tree, so N_i − N_parent are independent
/// integer combinations). Arcs sharing no epoch with the tree keep parent -1 (float only).
void choose_dd_tree(PhaseArcs& a);

/// The DD rows of the basis: dd[k] = N[child[k]] − N[parent[k]].
struct DdBasis {
  std::vector<int> child, parent;
};
DdBasis dd_basis(const PhaseArcs& a);

/// Per node, the fixed DD count (TightNodeInfo::fixed_dd) of the arcs present at its epoch:
/// arcs linked by fixed DDs (fixed[k] for basis row k) form components, each contributing its
/// arcs present minus one.
int fixed_dd_at_epoch(const GnssEpoch& e, const PhaseArcs& a, const DdBasis& b,
                      const std::vector<bool>& fixed);

/// The time-correlated carrier multipath states (tight.phase_mp_tau_s > 0; docs/fgo.md
/// "Time-correlated carrier multipath"): per arc one scalar (m) at every node from the node of
/// its first epoch to that of its last (gaps included, so every tie joins consecutive nodes and
/// the band solver keeps its structure), arc i's state at node k at offset[i] + k − first_node[i].
struct MpLayout {
  std::vector<size_t> first_node, nodes, offset;
  std::vector<double> sigma_m;  ///< Stationary sigma of the arc's state (m).
  size_t size = 0;
};
/// node_of_epoch[e]: the node observing epoch e. sigma: tight.phase_mp_sigma_m at the zenith, a
/// satellite arc's grown as sqrt((1 + 1/sin²el)/2) at its mean elevation (clamped at 5 deg).
MpLayout mp_layout(const PhaseArcs& arcs, const std::vector<size_t>& node_of_epoch,
                   const TightOptions& tight);
/// The prior N(0, sigma²) on each arc's first state and the ties m_{k+1} = rho m_k + w, rho =
/// exp(−dt/tau), var(w) = sigma²(1 − rho²), dt from node_t_s. No loss (a process model).
std::vector<AttachedFactor> make_mp_factors(const MpLayout& mp, const std::vector<double>& node_t_s,
                                            double tau_s);

/// The phase factors of one epoch on its node (offset 0): pose, clock, arc ambiguity, and with
/// mp the arc's multipath state at `node` (residual + m / sigma).
std::vector<AttachedFactor> make_phase_factors(const GnssEpoch& e, const PhaseArcs& arcs,
                                               const Eigen::Vector3d& origin_ecef_m,
                                               const FgoOptions& opt,
                                               const ceres::LossFunction* loss,
                                               const MpLayout* mp = nullptr, size_t node = 0);

/// (observed − constant − range_scale·|tx − p_ant| − clock) / λ of a row (cycles): the arc's
/// ambiguity implied by a position and clock.
double implied_ambiguity_cyc(const PhaseRow& r, const Eigen::Vector3d& p_ant_ecef_m,
                             double clock_m);

}  // namespace plnav::fgo::detail
