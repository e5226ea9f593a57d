#pragma once
/// @file tight.hpp
/// Tightly coupled GNSS/PL + IMU smoothers (DESIGN.md §4b; model and keys: docs/fgo.md "Tight
/// coupling"). The nodes, IMU preintegration, IMU and bias factors and the prior are those of
/// the loosely coupled graph (smoother.hpp); instead of an LS position per epoch, every
/// pseudorange (and optionally range rate) of an epoch is a factor on the node's pose and on its
/// receiver clock [c·dt (m), drift (m/s)] — relative, c·dt_rb, for single differences; the
/// rover's own, c·dt_r, for undifferenced rows — linked from node to node by a two-state clock
/// process, and on the row's bias state if it has one (TightOptions, "Bias states by row"). An
/// epoch with 1, 2 or 3 signals still adds its factors; an epoch with none is an IMU-only node.
///
/// Frames and time as in smoother.hpp: ECEF (WGS84), FRD body, continuous GPS seconds.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/smoother.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/gnss/signal_rows.hpp"

namespace plnav::fgo {

/// tight.clock_jumps: what the measurement path does with a detected receiver clock jump.
enum class ClockJumps {
  kRepair,  ///< Remove the steps from the pseudoranges; reset the clock where undecidable.
  kOff,     ///< Leave the data as it is; every detected jump is a trust warning.
};

/// Options of the tight coupling on top of FgoOptions (defaults: docs/fgo.md). The clock
/// densities, pseudorange_sigma_scale and doppler_sigma_m_s default to the estimator's
/// receiver class pair (plnav/gnss/receiver_class.hpp, default_receiver_pair(); table and
/// sources: docs/ls.md "Receiver classes"); run files choose the class with
/// gnss.receiver_class.
struct TightOptions {
  /// Relative clock process (rover and base clocks together, their variances add; undifferenced:
  /// the rover's own clock, set_undifferenced_defaults): white
  /// frequency noise density sqrt(q_wf) (m/sqrt(s)) and random-walk frequency noise density
  /// sqrt(q_rw) (m/s/sqrt(s)).
  double clock_white_frequency_m_sqrt_s = default_receiver_pair().sd_clock_white_frequency_m_sqrt_s;
  double clock_random_walk_frequency_m_s_sqrt_s =
      default_receiver_pair().sd_clock_random_walk_frequency_m_s_sqrt_s;
  /// Prior sigmas of the first node's clock about its data-derived start (m, m/s).
  double prior_clock_m = 1000.0;
  double prior_clock_drift_m_s = 100.0;
  /// Bias states by row (PseudorangeRow::bias, docs/fgo.md "Tight coupling"): one scalar per
  /// distinct bias_name at every node of the run, a random walk (density, m/sqrt(s)) from node to
  /// node with a prior sigma (m) at the first node.
  /// Single differences, RowBias::kPlHardware: the GPS–PL receiver hardware-delay difference,
  /// only with estimate_pl_bias; prior about 0.
  bool estimate_pl_bias = false;
  /// Undifferenced (no base), RowBias::kPlClock: estimate every pseudolite's clock as its own
  /// random-walk state, prior about the signals' value at its first epoch. False: the PL clocks
  /// are known (pl.yaml clock_bias_m), and a PL without a clock value is an error.
  bool estimate_pl_clock = true;
  double pl_bias_rw_m_sqrt_s = 0.01;
  double prior_pl_bias_m = 100.0;
  /// Undifferenced, RowBias::kSystem (always estimated): inter-system bias (Galileo − GPS time
  /// offset + receiver inter-system delay), nearly constant over hours: 2e-3 m/sqrt(s) lets it
  /// wander 0.12 m in an hour, 0.6 m in a day (why: docs/fgo.md "Undifferenced"); prior about 0.
  double system_bias_rw_m_sqrt_s = 2e-3;
  double prior_system_bias_m = 100.0;
  /// Undifferenced PL clock: random walk of the clock offset (m/sqrt(s)), for a free-running
  /// oscillator of OCXO to good TCXO class whose frequency offset is not modelled (why:
  /// docs/fgo.md "Undifferenced"), and its prior sigma (m) about the signals' start value.
  double pl_clock_rw_m_sqrt_s = 1.0;
  double prior_pl_clock_m = 1000.0;
  /// Robust loss on the pseudorange (and range-rate) factors; its threshold in sigma. Huber
  /// (convex: safe from any start) at 2 sigma; why 2: docs/fgo.md "Tight coupling".
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 2.0;
  /// Multiplies every pseudorange sigma (the LS weighting), as FgoOptions::position_cov_scale
  /// does for the LS covariance: white weights understate multipath that is correlated over
  /// seconds. Default: the square root of the AR(1) variance factor of the rover class's
  /// multipath correlation time at one epoch per second (ar1_variance_factor; the rule and
  /// its figures: docs/fgo.md "Tight coupling").
  double pseudorange_sigma_scale = default_receiver_pair().pseudorange_sigma_scale;
  /// Use range-rate factors from the Doppler of each used code's own band (D1C for C1C), where
  /// the rover (and the base, for single differences) recorded it.
  bool use_doppler = true;
  /// Sigma of a single-differenced range rate (m/s): the rover class's moving-antenna and the
  /// base class's static-antenna figure added in variance (undifferenced: the rover class's
  /// moving-antenna figure alone).
  double doppler_sigma_m_s = default_receiver_pair().sd_doppler_sigma_m_s;
  /// Receiver clock jumps (docs/fgo.md "Clock jumps"): repaired by default.
  ClockJumps clock_jumps = ClockJumps::kRepair;
  /// Carrier phase (docs/fgo.md "Carrier phase"; single differences only): every
  /// GnssEpoch::phases row is a factor on the node's pose and clock and on its arc's float
  /// ambiguity (cycles); after the float solve the double differences of the ambiguities are
  /// fixed by LAMBDA with the ratio test and solved again with them held (the batch once over
  /// the run; the fixed lag at every update, at the newest node).
  bool carrier_phase = false;
  /// Per-receiver zenith sigma of the carrier phase (m): a satellite's single difference gets
  /// sqrt(2)·phase_sigma_m·sqrt(1 + 1/sin²(elevation)) (RTKLIB's default error model, a = b =
  /// 0.003 m), a pseudolite the zenith value 2·phase_sigma_m. Used by the measurement path.
  double phase_sigma_m = 0.003;
  /// Multiplies every phase sigma. Carrier multipath comes from the same reflections as the
  /// code's and is correlated over the same time, so white weights over-count its epochs; the
  /// rover class's pseudorange_sigma_scale (5.48 for ublox) makes the covariance consistent
  /// (NEES ~5 instead of ~75) and, with fixed_max_sigma_m and ar_min_success_rate, removes
  /// every wrong fix of seeds 1–40, at the cost of the fixed share (docs/fgo.md "Carrier
  /// phase"). Default 1:
  /// the parking-lot figures of issue 22 (>= 90 % fixed) hold only unscaled.
  double phase_sigma_scale = 1.0;
  /// Ratio test: second-best over best squared norm of LAMBDA's candidates must reach this.
  double ar_ratio_threshold = 3.0;
  /// Partial fixing: when the full set fails the ratio test, drop the double differences of
  /// largest variance one by one down to ar_min_ambiguities and try again.
  bool ar_partial = true;
  int ar_min_ambiguities = 4;
  /// Both smoothers: an integer set (the batch's per stretch, conditioned on the DDs already
  /// fixed; the fixed lag's per update, conditioned on the held DDs with ar_condition_on_held)
  /// is accepted only when the bootstrapped
  /// success rate of its conditional float covariance (ADOP approximation, Teunissen) is at
  /// least this too (0 = no such test).
  double ar_min_success_rate = 0.999;
  /// Fixed lag only (docs/fgo.md "Carrier phase in the fixed lag"): when a signal's phase
  /// returns under a new arc name after a gap of at most phase_bridge_gap_s (s), the window
  /// predicts its phase from the IMU-propagated pose and its old ambiguity, and continues the
  /// old arc (ambiguity and fixed status kept) when the observation matches within 4 sigma of
  /// that prediction (and the sigma is at most λ/8); else the new arc starts float.
  bool phase_bridge = true;
  double phase_bridge_gap_s = 5.0;
  /// Fixed lag only: the integer search at each update runs on the DDs not yet held,
  /// conditioned on the held ones (a_c = a − Q_uh Q_hh⁻¹ (a_h − z_h), as the batch's per-stretch
  /// search), with partial fixing down to 1 DD when at least fixed_min_dd DDs are held at the
  /// node; false: one search on every DD at the node, the held ones joining afterwards.
  bool ar_condition_on_held = true;
  /// Fixed lag only: a held relation between two arcs enters the marginal prior (as the front
  /// node leaves the window) once both arcs have been held through this many consecutive
  /// validated updates; 0 = never (the holds stay at the newest node only). Default 0: with 5,
  /// the simulated campaigns' seeds 1-20 lost wrong fixes but the hold-out seeds 21-40 gained
  /// them (garage 38 -> 61 wrong epochs): a wrong set that passes the tests is then locked in
  /// (docs/fgo.md "Carrier phase in the fixed lag").
  int ar_prior_hold_updates = 0;
  /// Fixed lag only (docs/fgo.md "Carrier phase in the fixed lag", experiment, default off):
  /// carrier multipath is time-correlated, so an arc's slot is tied node to node not by the
  /// near-constant 1e-3 cycle/sqrt(s) walk but by the increment of a first-order Gauss-Markov
  /// multipath of sigma σ_mp = phase_multipath_sigma_scale · (the row's own phase sigma) and
  /// correlation time τ: var = 2 σ_mp² (1 − exp(−Δt/τ)) / λ² per step, so slow multipath is
  /// absorbed by the slot instead of averaged into the position. The fixed DDs are still held
  /// at integers at the newest node.
  bool phase_multipath = false;
  /// τ of the satellites' phase multipath (s): the rover receiver class's code multipath τ
  /// (receiver_class.cpp `multipath_tau_s`, ublox 15 s), as phase multipath comes from the same
  /// reflections.
  double phase_multipath_tau_s = default_receiver_pair().multipath_tau_s;
  /// τ of the pseudolites' phase multipath (s); 0: phase_multipath_tau_s.
  double pl_phase_multipath_tau_s = 0.0;
  /// σ_mp over the row's phase sigma (1: the row's sigma is all multipath).
  double phase_multipath_sigma_scale = 1.0;
  /// Integer resolution per stretch (docs/fgo.md "Carrier phase"): the run is cut at the epochs
  /// with fewer than 4 phase rows, each DD belongs to the stretch where its two arcs share most
  /// epochs, and LAMBDA (ratio test, partial fixing) runs per stretch in time order on that
  /// stretch's DDs conditioned on those already fixed, each accepted stretch validated by its own
  /// fixed solve. false: one LAMBDA on every DD of the run.
  bool ar_per_stretch = true;
  /// A node is labelled fixed with at least this many fixed DDs among its arcs (TightNodeInfo::
  /// fixed_dd): three position unknowns. 4 asks for one redundant DD as well (docs/fgo.md
  /// "Carrier phase": measured, no gain once fixed_max_sigma_m is on).
  int fixed_min_dd = 3;
  /// A node is labelled fixed only when the 3D formal sigma of its fixed antenna position
  /// (sqrt of the covariance's trace, scaled by the phase variance factor) is at most this (m);
  /// 0 = no bound (the DD count alone).
  double fixed_max_sigma_m = 0.03;
  /// Variance component estimation: the phase χ²/dof of the float solve (at least 1) scales the
  /// formal covariance of the fixed positions (TightResult::phase_variance_factor).
  bool phase_variance_factor = true;
  /// Batch, experiment (docs/fgo.md "Time-correlated carrier multipath"): a first-order
  /// Gauss-Markov multipath state per arc and node, m_{k+1} = rho m_k + w, rho = exp(-dt/tau),
  /// var(w) = sigma_mp²(1 − rho²), added to the arc's phase factors; the white phase sigma stays
  /// (thermal noise). phase_mp_tau_s: its correlation time (s), 0 = off (default); 15 s is the
  /// ublox/sdr class's code multipath_tau_s (code-minus-carrier autocorrelation).
  double phase_mp_tau_s = 0.0;
  /// Zenith sigma (m) of the single-differenced multipath state (a satellite's grows as
  /// sqrt((1 + 1/sin²el)/2) at the arc's mean elevation, a PL keeps it): 0.006 m is the
  /// zenith single difference of RTKLIB's error model (2·0.003 m), the correlated part taken
  /// as large as the model's total, as the receiver classes take the code's.
  double phase_mp_sigma_m = 0.006;
  /// Throws InputError naming the option (densities and sigmas must be finite and > 0).
  void validate() const;
};

/// Per-node clock and signal counts of a tightly coupled run.
struct TightNodeInfo {
  double clock_m = 0.0;  ///< c·dt_rb (single differences) or c·dt_r (undifferenced) (m).
  double clock_drift_m_s = 0.0;
  /// The bias states (m), in TightResult::bias_names order.
  std::vector<double> bias_m;
  /// The (first) RowBias::kPlHardware state, 0 without one: the SD accessor of earlier rounds.
  double pl_bias_m = 0.0;
  int pseudoranges = 0;  ///< Pseudorange factors at the node.
  int range_rates = 0;
  int phases = 0;  ///< Carrier-phase factors at the node.
  /// Fixed double-difference ambiguities among the node's phase arcs (Σ over the groups of
  /// fixed-connected arcs at the node minus one per group); ambiguities_fixed when ≥ 3.
  int fixed_dd = 0;
  bool ambiguities_fixed = false;
  /// 3D formal sigma (m) of the fixed antenna position with the phase variance factor; NaN
  /// when not computed (no fixed DD, or fixed_max_sigma_m 0).
  double fixed_sigma_3d_m = std::numeric_limits<double>::quiet_NaN();
};

/// SmootherResult plus the clock states; states[k] and nodes[k] refer to the same node.
struct TightResult {
  SmootherResult smoother;
  std::vector<TightNodeInfo> nodes;
  /// The bias states of the run (PseudorangeRow::bias_name, first-seen order) and their kinds.
  std::vector<std::string> bias_names;
  std::vector<RowBias> bias_kinds;
  /// Index of the state named name in bias_names (and TightNodeInfo::bias_m); -1 if none.
  int bias_index(const std::string& name) const {
    for (size_t i = 0; i < bias_names.size(); ++i)
      if (bias_names[i] == name) return static_cast<int>(i);
    return -1;
  }
  /// Fixed lag: the clock states of each node as it left the window (with smoother.lagged,
  /// same order); empty for the batch.
  std::vector<TightNodeInfo> lagged_nodes;
  long pseudorange_factors = 0, range_rate_factors = 0;
  /// Carrier phase (tight.carrier_phase): factors, arcs, and the integer resolution of the
  /// batch (docs/fgo.md "Carrier phase").
  long phase_factors = 0;
  int phase_arcs = 0;
  struct AmbiguityResolution {
    bool attempted = false, accepted = false;
    int double_differences = 0;  ///< DD ambiguities formed (arcs with an overlapping partner).
    int fixed = 0;               ///< Fixed and held in the final solve.
    double ratio = std::numeric_limits<double>::quiet_NaN();  ///< Of the accepted (or full) set.
    /// Why not accepted: "no_dd", "covariance_failed", "lambda: <reason>", "ratio", "validation".
    std::string reason;
    /// Stretches (tight.ar_per_stretch; 1 without it) with DDs, and those with a fix accepted.
    int stretches = 0, stretches_fixed = 0;
  } ambiguity;
  long fixed_nodes = 0;  ///< Nodes with TightNodeInfo::ambiguities_fixed.
  /// Wall time (s) of the carrier-phase stage's steps (batch; bench/tc_phase_bench.cpp): the
  /// float solve, the ambiguities' covariance, LAMBDA with the ratio test (all partial sets),
  /// the fixed solve (with the float re-solve when the validation undoes the fix); and the
  /// solver iterations of the float and fixed solves. Zero without phase rows.
  struct PhaseTimes {
    double float_solve_s = 0.0, covariance_s = 0.0, lambda_s = 0.0, fixed_solve_s = 0.0;
    int float_iterations = 0, fixed_iterations = 0;
  } phase_times;
  /// Nodes with enough fixed DDs left float by tight.fixed_max_sigma_m.
  long fixed_nodes_sigma_rejected = 0;
  /// The phase variance factor of the float solve (χ²/dof, at least 1; 1 when
  /// tight.phase_variance_factor is off).
  double phase_variance_factor = 1.0;
  /// Per arc (PhaseRow::arc, first-seen order): its float and final ambiguity (cycles), its DD
  /// partner (index into phase_arc_names; -1 for a group's reference or a float-only arc) and
  /// whether N − N_partner is fixed in the final solve.
  std::vector<std::string> phase_arc_names;
  std::vector<double> arc_ambiguity_float_cyc, arc_ambiguity_cyc;
  std::vector<int> arc_partner;
  std::vector<bool> arc_fixed;
  /// Fixed lag (docs/fgo.md "Carrier phase in the fixed lag"): returns after a gap continued by
  /// the IMU prediction (bridged) or started as a new arc (rejected); window updates with an AR
  /// attempt, with a validated fix, and with a fix released by the validation.
  long phase_bridged = 0, phase_bridge_rejected = 0;
  long ar_updates = 0, ar_fixed_updates = 0, ar_validation_failures = 0;
  /// Fixed lag: held relations carried into the marginal prior (ar_prior_hold_updates), and
  /// the times a held DD at the front node disagreed with the relation the prior already
  /// carries for its two arcs (the prior's integer from a set released or replaced since; it
  /// cannot be withdrawn, so the held one is not added): counted per marginalisation.
  long ar_prior_holds = 0, ar_prior_conflicts = 0;
  /// Phase χ² per factor (as pseudorange_chi2_per_factor) of the float and the final solve
  /// (fixed lag: of the window at the last update with an AR attempt).
  double phase_chi2_float = std::numeric_limits<double>::quiet_NaN();
  double phase_chi2_per_factor = std::numeric_limits<double>::quiet_NaN();
  /// Receiver clock jumps of the epochs (GnssEpoch::clock_jump_ms): repaired, left in the data
  /// (each one also a trust warning), and clock resets at undecidable epochs; with their epoch
  /// times (continuous GPS s) for the summary.
  long clock_jumps_repaired = 0, clock_jumps_unrepaired = 0, clock_resets = 0;
  std::vector<double> clock_jump_times_s;
  std::vector<int> clock_jump_steps_ms;
  /// Post-fit consistency of the batch (docs/fgo.md "Consistency checks"): per factor type the
  /// sum of the squared whitened residuals at the solution (without the robust loss) divided by
  /// the number of factors; about 1 (a little less: the states absorb part of the noise) when
  /// the sigmas are right, >> 1 when they are over-confident. NaN without such factors; the
  /// fixed-lag smoother leaves them NaN.
  double pseudorange_chi2_per_factor = std::numeric_limits<double>::quiet_NaN();
  double range_rate_chi2_per_factor = std::numeric_limits<double>::quiet_NaN();
};

/// The undifferenced defaults (GnssEpoch::undifferenced, no base) of the options that default
/// to a receiver class: the rover class's own clock densities (not the rover + base sum),
/// its moving-antenna range-rate sigma, its pseudorange_sigma_scale (the rover's multipath τ,
/// as for single differences), and a clock-drift prior wide enough for a free-running TCXO
/// (prior_clock_drift_m_s = kUdPriorClockDrift_m_s). The other fields of t are unchanged.
inline constexpr double kUdPriorClockDrift_m_s = 1000.0;
void set_undifferenced_defaults(const ReceiverClass& rover, TightOptions& t);

/// Batch TC smoother over the whole recording. epochs: strictly increasing time, finite values
/// (InputError otherwise). Nodes sit at every epoch inside the IMU span (has_position = it has
/// at least one pseudorange) plus extra nodes as in run_batch. init as in run_batch.
TightResult run_batch_tight(const std::vector<ImuSample>& imu, const std::vector<GnssEpoch>& epochs,
                            const NavState& init, const FgoOptions& options,
                            const TightOptions& tight);

/// Fixed-lag TC smoother: states[k] is the causal estimate at node k; lagged (optional) receives
/// each node's estimate as it leaves the window (the last window at the end).
TightResult run_fixed_lag_tight(const std::vector<ImuSample>& imu,
                                const std::vector<GnssEpoch>& epochs, const NavState& init,
                                const FgoOptions& options, const TightOptions& tight,
                                std::vector<NavState>* lagged = nullptr);

}  // namespace plnav::fgo
