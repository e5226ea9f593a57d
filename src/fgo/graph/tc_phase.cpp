// Carrier-phase arcs, the DD basis and the phase factors of the tightly coupled batch
// (tc_phase.hpp; docs/fgo.md "Carrier phase").
#include "tc_phase.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "plnav/gnss/elevation_variance.hpp"

namespace plnav::fgo::detail {

namespace {

std::string tcp_group_of(const PhaseRow& r) {
  std::string g = std::to_string(r.band);
  g.insert(g.begin(), r.pseudolite ? 'P' : r.system);
  return g;
}

/// Epochs shared by two arcs (both epoch lists increasing).
int tcp_overlap(const PhaseArc& a, const PhaseArc& b) {
  if (a.last_epoch < b.first_epoch || b.last_epoch < a.first_epoch) return 0;
  int n = 0;
  size_t i = 0, j = 0;
  while (i < a.epochs.size() && j < b.epochs.size()) {
    if (a.epochs[i] == b.epochs[j]) {
      ++n;
      ++i;
      ++j;
    } else if (a.epochs[i] < b.epochs[j]) {
      ++i;
    } else {
      ++j;
    }
  }
  return n;
}

/// Union-find root with path halving.
int tcp_root(std::vector<int>& up, int i) {
  while (up[size_t(i)] != i) {
    up[size_t(i)] = up[size_t(up[size_t(i)])];
    i = up[size_t(i)];
  }
  return i;
}

/// The phase factor plus the arc's multipath state: residual + m / sigma. Blocks: pose (7),
/// clock (2), ambiguity (1, cycles), multipath (1, m).
class TcpPhaseMpFactor final : public ceres::SizedCostFunction<1, 7, 2, 1, 1> {
 public:
  TcpPhaseMpFactor(const SdPhaseData& d, const Eigen::Vector3d& lever)
      : phase_(d, lever), w_(1.0 / d.sigma_m) {}
  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    double* inner[3] = {jac ? jac[0] : nullptr, jac ? jac[1] : nullptr, jac ? jac[2] : nullptr};
    if (!phase_.Evaluate(x, residuals, jac ? inner : nullptr)) return false;
    residuals[0] += w_ * x[3][0];
    if (jac && jac[3]) jac[3][0] = w_;
    return true;
  }

 private:
  SdPhaseFactor phase_;
  double w_;
};

/// (m_next − rho m) / sigma_w. Blocks: m (1), m_next (1).
class TcpGmTieFactor final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  TcpGmTieFactor(double rho, double sigma_w) : rho_(rho), w_(1.0 / sigma_w) {}
  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    residuals[0] = w_ * (x[1][0] - rho_ * x[0][0]);
    if (jac && jac[0]) jac[0][0] = -w_ * rho_;
    if (jac && jac[1]) jac[1][0] = w_;
    return true;
  }

 private:
  double rho_, w_;
};

}  // namespace

MpLayout mp_layout(const PhaseArcs& arcs, const std::vector<size_t>& node_of_epoch,
                   const TightOptions& tight) {
  constexpr double kMinElevation_rad = 5.0 * kDegToRad;
  MpLayout mp;
  const size_t n = arcs.arcs.size();
  mp.first_node.resize(n);
  mp.nodes.resize(n);
  mp.offset.resize(n);
  mp.sigma_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const PhaseArc& a = arcs.arcs[i];
    const size_t lo = node_of_epoch[a.first_epoch], hi = node_of_epoch[a.last_epoch];
    mp.first_node[i] = lo;
    mp.nodes[i] = hi - lo + 1;
    mp.offset[i] = mp.size;
    mp.size += mp.nodes[i];
    double f = 1.0;
    if (a.group.front() != 'P')  // (1 + 1/sin²el)/2: the shared elevation model, 1 at the zenith
      f = std::sqrt(0.5 * elevation_variance_m2(1.0, 1.0, kMinElevation_rad,
                                                a.elevation_sum_rad / std::max(1, a.rows)));
    mp.sigma_m[i] = tight.phase_mp_sigma_m * f;
  }
  return mp;
}

std::vector<AttachedFactor> make_mp_factors(const MpLayout& mp, const std::vector<double>& t_s,
                                            double tau_s) {
  std::vector<AttachedFactor> f;
  for (size_t i = 0; i < mp.nodes.size(); ++i) {
    const int at = kMpBlock + static_cast<int>(mp.offset[i]);
    f.push_back({std::make_unique<VectorPriorFactor<1>>(Eigen::Matrix<double, 1, 1>::Zero(),
                                                        Eigen::Matrix<double, 1, 1>(mp.sigma_m[i])),
                 nullptr,
                 {{0, at}}});
    for (size_t j = 0; j + 1 < mp.nodes[i]; ++j) {
      const size_t k = mp.first_node[i] + j;
      const double dt = t_s[k + 1] - t_s[k];
      const double rho = std::exp(-dt / tau_s);
      // 1 − rho² as −expm1(−2 dt/tau): no cancellation when tau >> dt.
      const double sigma_w = mp.sigma_m[i] * std::sqrt(-std::expm1(-2.0 * dt / tau_s));
      const int m = at + static_cast<int>(j);
      f.push_back({std::make_unique<TcpGmTieFactor>(rho, sigma_w), nullptr, {{0, m}, {0, m + 1}}});
    }
  }
  return f;
}

PhaseArcs phase_arcs(const std::vector<GnssEpoch>& epochs) {
  PhaseArcs out;
  for (size_t k = 0; k < epochs.size(); ++k)
    for (const PhaseRow& r : epochs[k].phases) {
      const std::string where = "fuse: GNSS epoch " + std::to_string(k) + ", phase " + r.arc;
      if (!(r.wavelength_m > 0.0) || !std::isfinite(r.wavelength_m) || !(r.sigma_m > 0.0) ||
          !std::isfinite(r.observed_m) || !std::isfinite(r.constant_m) || !r.tx_ecef_m.allFinite())
        throw InputError(where + ": a phase term is not finite or not positive");
      auto [it, fresh] = out.index.try_emplace(r.arc, static_cast<int>(out.arcs.size()));
      if (fresh) {
        PhaseArc a;
        a.name = r.arc;
        a.group = tcp_group_of(r);
        a.wavelength_m = r.wavelength_m;
        a.first_epoch = k;
        out.arcs.push_back(a);
      }
      PhaseArc& a = out.arcs[size_t(it->second)];
      if (a.wavelength_m != r.wavelength_m || a.group != tcp_group_of(r))
        throw InputError(where + ": one arc with two wavelengths or signal groups");
      if (!a.epochs.empty() && a.epochs.back() == k)
        throw InputError(where + ": the arc has two rows in one epoch");
      a.epochs.push_back(k);
      a.last_epoch = k;
      ++a.rows;
      a.elevation_sum_rad += r.elevation_rad;
    }
  return out;
}

void choose_dd_tree(PhaseArcs& a) {
  std::map<std::string, std::vector<int>> groups;
  for (size_t i = 0; i < a.arcs.size(); ++i) {
    a.arcs[i].parent = -1;
    a.arcs[i].reference = false;
    groups[a.arcs[i].group].push_back(static_cast<int>(i));
  }
  const auto score = [&](int i) {
    const PhaseArc& x = a.arcs[size_t(i)];
    return std::make_pair(x.rows, x.elevation_sum_rad / std::max(1, x.rows));
  };
  for (auto& [name, members] : groups) {
    const int ref = *std::max_element(members.begin(), members.end(),
                                      [&](int p, int q) { return score(p) < score(q); });
    a.arcs[size_t(ref)].reference = true;
    std::vector<int> in_tree = {ref};
    std::vector<int> out(members.size());
    out.clear();
    for (int m : members)
      if (m != ref) out.push_back(m);
    // Prim's rule on the overlap: each step adds the arc most strongly tied to the tree.
    while (!out.empty()) {
      int best = -1, best_parent = -1, best_n = 0;
      size_t best_pos = 0;
      for (size_t p = 0; p < out.size(); ++p)
        for (int t : in_tree) {
          const int n = tcp_overlap(a.arcs[size_t(out[p])], a.arcs[size_t(t)]);
          if (n > best_n) {
            best = out[p];
            best_parent = t;
            best_n = n;
            best_pos = p;
          }
        }
      if (best < 0) break;  // the rest shares no epoch with the tree: float only
      a.arcs[size_t(best)].parent = best_parent;
      in_tree.push_back(best);
      out.erase(out.begin() + static_cast<long>(best_pos));
    }
  }
}

DdBasis dd_basis(const PhaseArcs& a) {
  DdBasis b;
  for (size_t i = 0; i < a.arcs.size(); ++i)
    if (a.arcs[i].parent >= 0) {
      b.child.push_back(static_cast<int>(i));
      b.parent.push_back(a.arcs[i].parent);
    }
  return b;
}

int fixed_dd_at_epoch(const GnssEpoch& e, const PhaseArcs& a, const DdBasis& b,
                      const std::vector<bool>& fixed) {
  std::vector<int> up(a.arcs.size());
  std::iota(up.begin(), up.end(), 0);
  for (size_t k = 0; k < b.child.size(); ++k)
    if (fixed[k]) up[size_t(tcp_root(up, b.child[k]))] = tcp_root(up, b.parent[k]);
  std::map<int, int> present;  // component root -> arcs of the epoch in it
  for (const PhaseRow& r : e.phases) {
    const auto it = a.index.find(r.arc);
    if (it != a.index.end()) ++present[tcp_root(up, it->second)];
  }
  int n = 0;
  for (const auto& [root, count] : present)
    n += count - 1;
  return n;
}

std::vector<AttachedFactor> make_phase_factors(const GnssEpoch& e, const PhaseArcs& arcs,
                                               const Eigen::Vector3d& origin, const FgoOptions& opt,
                                               const ceres::LossFunction* loss, const MpLayout* mp,
                                               size_t node) {
  std::vector<AttachedFactor> f;
  for (const PhaseRow& r : e.phases) {
    SdPhaseData d;
    d.tx_local_m = r.tx_ecef_m - origin;
    d.observed_m = r.observed_m;
    d.constant_m = r.constant_m;
    d.range_scale = r.range_scale;
    d.wavelength_m = r.wavelength_m;
    d.sigma_m = r.sigma_m;
    const int arc = arcs.index.at(r.arc);
    if (mp) {
      const size_t i = size_t(arc);
      const int m = kMpBlock + static_cast<int>(mp->offset[i] + (node - mp->first_node[i]));
      f.push_back({std::make_unique<TcpPhaseMpFactor>(d, opt.lever_arm_frd_m),
                   loss,
                   {{0, kPoseBlock}, {0, kClockBlock}, {0, kArcBlock + arc}, {0, m}}});
      continue;
    }
    f.push_back({std::make_unique<SdPhaseFactor>(d, opt.lever_arm_frd_m),
                 loss,
                 {{0, kPoseBlock}, {0, kClockBlock}, {0, kArcBlock + arc}}});
  }
  return f;
}

double implied_ambiguity_cyc(const PhaseRow& r, const Eigen::Vector3d& p_ant, double clock_m) {
  return (r.observed_m - r.constant_m - r.range_scale * (r.tx_ecef_m - p_ant).norm() - clock_m) /
         r.wavelength_m;
}

}  // namespace plnav::fgo::detail
