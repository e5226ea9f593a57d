#pragma once
/// @file tight.hpp
/// Tightly coupled GNSS/PL + IMU smoothers (DESIGN.md §4b; model and keys: docs/fgo.md "Tight
/// coupling"). The nodes, IMU preintegration, IMU and bias factors and the prior are those of
/// the loosely coupled graph (smoother.hpp); instead of an LS position per epoch, every
/// single-differenced pseudorange (and optionally range rate) of an epoch is a factor on the
/// node's pose and on its relative receiver clock [c·dt_rb (m), drift (m/s)], linked from node
/// to node by a two-state clock process. An epoch with 1, 2 or 3 signals still adds its factors;
/// an epoch with none is an IMU-only node.
///
/// Frames and time as in smoother.hpp: ECEF (WGS84), FRD body, continuous GPS seconds.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/smoother.hpp"

namespace plnav::fgo {

/// One single-differenced (rover − base) pseudorange of an epoch, all rover-independent terms
/// evaluated (see SdPseudorangeData in tc_factors.hpp for the model).
struct SdPseudorange {
  std::string signal;       ///< "G05", "PL01": for messages and counts.
  bool pseudolite = false;  ///< Pseudolite rows get the GPS–PL bias when it is estimated.
  Eigen::Vector3d tx_ecef_m = Eigen::Vector3d::Zero();  ///< Transmitter (reception frame), m.
  double observed_m = 0.0;                              ///< P_rover − P_base (m).
  double constant_m = 0.0;   ///< Known terms: −(base range incl. Sagnac) (+ atmosphere) (m).
  double range_scale = 1.0;  ///< 1 + PL troposphere per metre; 1 for satellites.
  double sigma_m = 1.0;      ///< Sigma of the single difference (m): LS weighting.
};

/// One single-differenced range rate (m/s): observed = u·(v_tx − v_ant) − constant + drift.
struct SdRangeRate {
  std::string signal;
  Eigen::Vector3d tx_ecef_m = Eigen::Vector3d::Zero();   ///< Transmitter position (m).
  Eigen::Vector3d tx_vel_m_s = Eigen::Vector3d::Zero();  ///< ECEF velocity (m/s); PL: 0.
  double observed_m_s = 0.0;                             ///< −λ (D_rover − D_base) (m/s).
  double constant_m_s = 0.0;                             ///< u_base · v_tx (m/s).
  double sigma_m_s = 0.1;
};

/// All signals of one epoch (rover time tag, continuous GPS seconds).
struct GnssEpoch {
  double t_s = 0.0;
  std::vector<SdPseudorange> pseudoranges;
  std::vector<SdRangeRate> range_rates;
  /// An LS antenna position of this epoch when there is one: only to start the solver.
  bool has_fix = false;
  Eigen::Vector3d fix_p_ant_ecef_m = Eigen::Vector3d::Zero();
};

/// Options of the tight coupling on top of FgoOptions (defaults: docs/fgo.md).
struct TightOptions {
  /// Relative clock process (rover and base clocks together): white frequency noise density
  /// sqrt(q_wf) (m/sqrt(s)) and random-walk frequency noise density sqrt(q_rw) (m/s/sqrt(s)).
  double clock_white_frequency_m_sqrt_s = 0.1;
  double clock_random_walk_frequency_m_s_sqrt_s = 0.02;
  /// Prior sigmas of the first node's clock about its data-derived start (m, m/s).
  double prior_clock_m = 1000.0;
  double prior_clock_drift_m_s = 100.0;
  /// GPS–PL inter-system bias state (unsynchronised pseudolites): random walk density
  /// (m/sqrt(s)) and prior sigma (m) about zero.
  bool estimate_pl_bias = false;
  double pl_bias_rw_m_sqrt_s = 0.01;
  double prior_pl_bias_m = 100.0;
  /// Robust loss on the pseudorange (and range-rate) factors; its threshold in sigma. Huber
  /// (convex: safe from any start) at 2 sigma: a 6-sigma ranging error in an exactly
  /// determined epoch then moved the fused trajectory 1.35x its clean error, 1.6x at 3 sigma
  /// (tests/exp/tc_geometry_test.cpp).
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 2.0;
  /// Multiplies every pseudorange sigma (the LS weighting), as FgoOptions::position_cov_scale
  /// does for the LS covariance: white weights understate multipath that is correlated over
  /// seconds (a process with correlation time tau seen at 1 Hz carries about sqrt(1 + 2 tau)
  /// times fewer independent samples). Chosen on the default scenario's seeds 21-40 (GPS-only
  /// TC/FGO 3D MAE 0.76, 0.69, 0.63, 0.53 for 1, 1.5, 2, 3), not on the seeds the README
  /// reports; 2 rather than the best 3 so that the pseudoranges, not a MEMS IMU, still lead.
  double pseudorange_sigma_scale = 2.0;
  /// Use range-rate factors where both receivers recorded D1C for a used signal.
  bool use_doppler = true;
  /// Sigma of a single-differenced range rate (m/s): two receivers tracking with ~0.1 Hz of
  /// Doppler noise on L1 (0.019 m/s each).
  double doppler_sigma_m_s = 0.03;
  /// Throws InputError naming the option (densities and sigmas must be finite and > 0).
  void validate() const;
};

/// Per-node clock and signal counts of a tightly coupled run.
struct TightNodeInfo {
  double clock_m = 0.0;  ///< c·dt_rb (m).
  double clock_drift_m_s = 0.0;
  double pl_bias_m = 0.0;  ///< 0 unless estimated.
  int pseudoranges = 0;    ///< Pseudorange factors at the node.
  int range_rates = 0;
};

/// SmootherResult plus the clock states; states[k] and nodes[k] refer to the same node.
struct TightResult {
  SmootherResult smoother;
  std::vector<TightNodeInfo> nodes;
  long pseudorange_factors = 0, range_rate_factors = 0;
  /// Post-fit consistency of the batch (docs/fgo.md "Consistency checks"): per factor type the
  /// sum of the squared whitened residuals at the solution (without the robust loss) divided by
  /// the number of factors; about 1 (a little less: the states absorb part of the noise) when
  /// the sigmas are right, >> 1 when they are over-confident. NaN without such factors; the
  /// fixed-lag smoother leaves them NaN.
  double pseudorange_chi2_per_factor = std::numeric_limits<double>::quiet_NaN();
  double range_rate_chi2_per_factor = std::numeric_limits<double>::quiet_NaN();
};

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
