#pragma once
// Internal: carrier phase in the tightly coupled fixed-lag window (docs/fgo.md "Carrier phase in
// the fixed lag"). Every signal (transmitter + band, "G05/1") of the run owns one scalar
// ambiguity slot (cycles) at every node, after the run's bias states (block kind
// kBiasBlock + biases + slot): a near-constant random walk ties it from node to node, so the
// marginalisation carries an arc's information into the marginal prior like any bias state. A
// new arc of the signal (a slip, or a return after a gap that the IMU prediction does not
// confirm) cuts the tie at its first node. After each window solve the double differences at
// the newest node are fixed by LAMBDA on the window's marginal covariance and held at the
// newest node (window_ar.cpp).
#include <cmath>
#include <deque>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/tight.hpp"
#include "window.hpp"

namespace plnav::fgo::detail {

/// Random walk of an arc's ambiguity from node to node (cycles/sqrt(s)): 1e-3 cycle over a 1 s
/// step. The true SD ambiguity is constant; the walk only keeps the slot a node state that the
/// marginalisation treats like the bias states. Over a 10-node window it lets the ambiguity move
/// 3e-3 cycle (0.6 mm on L1), ~100x below the float sigma at which LAMBDA can fix, so it costs
/// no information; its weight (1e6 per cycle², against ~1e3 of one phase row, (λ/σ)²) keeps the
/// window's normal equations within the 13 decades the Jacobi-scaled Cholesky already handles.
inline constexpr double kArcTie_cyc_sqrt_s = 1e-3;
/// Prior sigma (cycles) of every slot at the first node, about its start value: a slot that no
/// arc has used yet must still have information (the band Cholesky needs it); 1e4 cycles
/// (1.9 km on L1) says nothing about an arc.
inline constexpr double kSlotPrior_cyc = 1e4;

/// A slot's arc at one node: the slot and its generation (incremented when a new arc cuts the
/// tie), so a held relation names the arc, not just the signal.
struct SlotArc {
  int slot = -1;
  long gen = 0;
  bool operator==(const SlotArc& o) const { return slot == o.slot && gen == o.gen; }
};

/// A held integer relation N_a − N_b = z (slot states, cycles).
struct HeldDd {
  SlotArc a, b;
  double z = 0.0;
};

/// Integer relations between slots as a weighted union-find: pot[x] = N_x − N_root(x).
struct WarRelations {
  std::vector<int> up;
  std::vector<double> pot;
  explicit WarRelations(int n) : up(size_t(n)), pot(size_t(n), 0.0) {
    std::iota(up.begin(), up.end(), 0);
  }
  int find(int x) {
    if (up[size_t(x)] == x) return x;
    const int r = find(up[size_t(x)]);
    pot[size_t(x)] += pot[size_t(up[size_t(x)])];
    up[size_t(x)] = r;
    return r;
  }
  /// N_a − N_b = z; false when it contradicts the relations already in.
  bool join(int a, int b, double z) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return std::abs(pot[size_t(a)] - pot[size_t(b)] - z) < 0.5;
    up[size_t(ra)] = rb;
    pot[size_t(ra)] = z - pot[size_t(a)] + pot[size_t(b)];
    return true;
  }
  /// N_a − N_b when known.
  bool known(int a, int b, double* z) {
    if (find(a) != find(b)) return false;
    *z = pot[size_t(a)] - pot[size_t(b)];
    return true;
  }
};

/// A held DD against the relations already in the marginal prior: not implied by them (it may
/// enter), the same integer, or another one (tight.ar_prior_hold_updates: counted in
/// TightResult::ar_prior_conflicts, since a relation cannot be taken back out of the prior).
enum class WarPrior { kUnknown, kAgrees, kConflicts };
/// Integer relations differ when they are 0.5 cycle or more apart (window_ar.cpp).
WarPrior war_prior_check(WarRelations& prior, const HeldDd& held);

/// Per window node: its arcs, every slot's generation there, and the indices of its phase
/// factors in WindowNode::factors.
struct PhaseNodeRecord {
  std::vector<SlotArc> arcs;
  std::vector<long> gens;
  std::vector<size_t> factor_index;
  std::vector<int> slot_of_factor;
};

class WindowPhase {
 public:
  /// Slots for every signal key of the epochs' phase rows (first-seen order); their block kinds
  /// start at first_kind (kBiasBlock + the run's bias states).
  WindowPhase(const std::vector<GnssEpoch>& epochs, int first_kind, const FgoOptions& opt,
              const TightOptions& tight);
  int slots() const { return static_cast<int>(slot_key_.size()); }
  /// Before a new node's links: drops the hold factors from the (previous) newest node.
  void release_holds(WindowNode& newest);
  /// After the links from the previous node: one tie per slot onto the new node.
  void add_ties(WindowNode& last, double dt_s);
  /// On the newest node (already in the window with its links, before its own signal factors
  /// are attached: call with them moved out): decides per phase row of e whether it continues
  /// its slot's arc (same name; or a return after a gap whose SD phase the window predicts),
  /// or starts a new arc (tie cut, start value implied by the predicted pose and clock). Then
  /// adds the phase factors. e may be nullptr (an IMU-only node).
  void add_epoch(SlidingWindow& sw, const GnssEpoch* e, const Eigen::Vector3d& origin_ecef_m,
                 const ceres::LossFunction* loss, std::vector<AttachedFactor>& own_factors,
                 TightResult& out);
  /// The first node's slot priors (after add_epoch on it).
  void add_first_priors(SlidingWindow& sw);
  /// After a successful float solve: AR at the newest node, the fixed solve, its validation;
  /// fills the newest node's phase info.
  void resolve(SlidingWindow& sw, SmootherReport& report, TightResult& out, TightNodeInfo& info);
  /// Before the update's window solve: no holds are in it yet (resolve() sets them when it
  /// fixes), so a node leaving after a solve without holds is not labelled fixed.
  void begin_update() { holds_in_solve_ = false; }
  /// As the front node leaves the window: its fixed-DD count under the holds validated and
  /// applied in this update's solve (0 when the solve had none: the lagged output's flag), and
  /// its record dropped.
  int on_marginalise();
  /// Before the front node is marginalised: the held relations whose two arcs have been held
  /// through tight.ar_prior_hold_updates validated updates and are the front node's arcs, and
  /// that the prior does not hold yet, as hold factors on the front node (so the marginal prior
  /// carries them).
  void carry_holds(WindowNode& front, TightResult& out);
  /// At the end of the run: per slot its last arc (TightResult::phase_arc_names), its ambiguity
  /// at the newest node (cycles, arc_ambiguity_cyc; the float field holds the same), and the
  /// held relations as partner / fixed flags.
  void report(SlidingWindow& sw, TightResult& out) const;
  /// Phase χ² per factor over the window (whitened, no robust loss).
  double window_chi2(SlidingWindow& sw) const;

 private:
  int kind(int slot) const { return first_kind_ + slot; }
  struct Dd {
    int child = -1, ref = -1;  // slots
  };
  std::vector<Dd> newest_dds() const;
  int fixed_dd_of(const std::vector<SlotArc>& arcs, const std::vector<HeldDd>& held) const;
  /// The returning row r on slot continues its arc: its observed phase, differenced with the
  /// best continuing arc's, within kBridgeSigmas of the window's prediction.
  bool bridge_ok(SlidingWindow& sw, const PhaseRow& r, int slot, const Eigen::Vector3d& origin);
  AttachedFactor phase_factor(const PhaseRow& r, int slot, const Eigen::Vector3d& origin,
                              const ceres::LossFunction* loss) const;

  FgoOptions opt_;
  TightOptions tight_;
  int first_kind_ = 0;
  std::vector<std::string> slot_key_;
  // Per slot: the current arc name, its generation, the integer offset of its state (cycles,
  // the state is N − offset so that it stays small for the solver's tolerances), the time of its
  // last row, and the index of its tie in the previous node's factors (-1: none).
  std::vector<std::string> arc_name_;
  std::vector<long> gen_;
  std::vector<double> offset_cyc_, last_row_t_s_;
  std::vector<long> tie_index_;
  // tight.phase_multipath: per slot the multipath sigma (cycles) and τ (s) of its last row.
  std::vector<double> mp_sigma_cyc_, mp_tau_s_;
  /// The tie's density (cycles/sqrt(s)) of slot s over a step of dt_s.
  double tie_density(int s, double dt_s) const;
  std::deque<PhaseNodeRecord> records_;
  std::vector<HeldDd> held_;     // validated at the last update
  std::vector<HeldDd> pending_;  // the search's set awaiting confirmation
  int pending_count_ = 0;
  // Per slot: validated updates in a row whose held set connected its current arc (reset by
  // a new arc or an update that does not hold it); the relations already in the marginal prior.
  std::vector<int> held_age_;
  std::vector<HeldDd> in_prior_;
  /// After an update: held_age_ + 1 for every slot whose current arc is in held, 0 for the
  /// others.
  void update_ages(const std::vector<HeldDd>& held);
  bool holds_in_solve_ = false;  // this update's window solution has the held set applied
  size_t hold_factors_ = 0;      // hold factors at the end of the newest node's factors
  std::vector<double> newest_elevation_rad_;  // per slot at the newest node
  std::vector<std::string> newest_group_;
  // Within add_epoch: the rows continuing their slot's arc, and the newest node's covariance
  // before its own factors (computed once, for the first bridge candidate).
  std::vector<std::pair<const PhaseRow*, int>> continuing_;
  Eigen::MatrixXd prediction_cov_;
  bool prediction_cov_ready_ = false, prediction_cov_ok_ = false;
};

}  // namespace plnav::fgo::detail
