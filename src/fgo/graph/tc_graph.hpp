#pragma once
// Internal: pieces of the tightly coupled graph shared by its batch and fixed-lag smoothers
// (input checks, initial clocks, bias states, the factors of an epoch and of a link as
// AttachedFactor values that both smoothers attach the same way).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "attached_factor.hpp"
#include "graph.hpp"
#include "plnav/fgo/tc_factors.hpp"
#include "plnav/fgo/tight.hpp"

namespace plnav::fgo::detail {

/// Epochs strictly increasing in time, every value finite, sigmas > 0; InputError naming the
/// epoch and signal otherwise.
void validate_epochs(const std::vector<GnssEpoch>& epochs);
std::vector<double> epoch_times(const std::vector<GnssEpoch>& epochs);
std::vector<Anchor> anchors_of(const std::vector<GnssEpoch>& epochs);

/// c·dt_rb (m) that fits the epoch's pseudoranges best at a known antenna position (the median
/// of observed − modelled, robust to one bad signal); false without pseudoranges.
bool clock_from_signals(const GnssEpoch& e, const Eigen::Vector3d& p_ant_ecef_m, double* clock_m);

/// Initial [clock, drift] of every node from the known per-node clocks (known[k] false where
/// none): linear between known nodes, extrapolated with the nearest segment's slope outside.
std::vector<Eigen::Vector2d> interpolate_clocks(const std::vector<double>& t_s,
                                                const std::vector<double>& clock_m,
                                                const std::vector<bool>& known);

/// One scalar bias state of a run (RowBias, docs/fgo.md "Tight coupling"): rows with the same
/// bias_name share it. Every node of the run carries every state of the run (a fixed node
/// layout: the band structure of the fixed-lag window and the batch stay uniform; before its
/// first row a state is held by its prior and random walk only).
struct BiasState {
  std::string name;
  RowBias kind = RowBias::kNone;
  double rw_m_sqrt_s = 0.0;    ///< Random-walk density from node to node (m/sqrt(s)).
  double prior_sigma_m = 0.0;  ///< Prior sigma at the first node (m), about start_m.
  /// Start value and prior centre (m): 0, or for a PL clock the signals' value at its first
  /// epoch (bias_starts_from_signals).
  double start_m = 0.0;
  size_t first_epoch = 0;  ///< Index of the first epoch with a row of this name.
};

/// The row's bias is a state of the smoother: kPlHardware with tight.estimate_pl_bias, kSystem
/// always, kPlClock with tight.estimate_pl_clock (else its clock is in constant_m).
bool bias_estimated(const PseudorangeRow& row, const TightOptions& tight);
/// The run's bias states in first-seen order; InputError when one name has two kinds.
std::vector<BiasState> bias_states(const std::vector<GnssEpoch>& epochs, const TightOptions& tight);
/// Block kind (kBiasBlock + i) of the state named name; -1 if none.
int bias_block_kind(const std::vector<BiasState>& states, const std::string& name);
/// Sets start_m of every PL clock state: at its first epoch, the median over its rows of
/// observed − modelled − the receiver clock of that epoch's rows without an estimated bias, at
/// the antenna position p_ant_of(epoch index) (ECEF, m). Unchanged when the epoch has no row
/// without a bias.
void bias_starts_from_signals(const std::vector<GnssEpoch>& epochs,
                              const std::function<Eigen::Vector3d(size_t)>& p_ant_of,
                              std::vector<BiasState>& states);
/// Clock drift (m/s) that fits the epoch's range rates best for an antenna at p_ant (ECEF, m)
/// moving at v_ant (ECEF, m/s): the median of observed − modelled; false without range rates.
bool drift_from_signals(const GnssEpoch& e, const Eigen::Vector3d& p_ant_ecef_m,
                        const Eigen::Vector3d& v_ant_ecef_m_s, double* drift_m_s);

/// The factors of one epoch's signals on its node (offset 0; positions relative to origin):
/// pseudoranges on pose, clock [, their bias state], range rates on pose, motion, clock, each
/// with loss. omega_b: body rate at the epoch (rad/s, FRD) for the lever-arm velocity.
struct EpochFactors {
  std::vector<AttachedFactor> factors;
  int pseudoranges = 0, range_rates = 0;
};
EpochFactors make_epoch_factors(const GnssEpoch& e, const Eigen::Vector3d& origin_ecef_m,
                                const Eigen::Vector3d& omega_b_rad_s, const FgoOptions& opt,
                                const TightOptions& tight, const std::vector<BiasState>& biases,
                                const ceres::LossFunction* loss);
/// The process factors from a node (offset 0) to the next (offset 1), dt_s apart: the clock
/// (unless clock_link is false: a clock reset) and every bias state's random walk.
std::vector<AttachedFactor> make_link_factors(double dt_s, bool clock_link,
                                              const TightOptions& tight,
                                              const std::vector<BiasState>& biases);
/// The first node's priors (offset 0): clock about clock0 [m, m/s], each bias about start_m.
std::vector<AttachedFactor> make_first_priors(const Eigen::Vector2d& clock0,
                                              const TightOptions& tight,
                                              const std::vector<BiasState>& biases);
/// The bias values of a node's blocks into info (bias_m by state; pl_bias_m the first
/// kPlHardware state, 0 without one).
void set_bias_info(const std::vector<BiasState>& biases, const double* const* values,
                   TightNodeInfo& info);
/// Names and kinds of the states into out.
void set_bias_names(const std::vector<BiasState>& biases, TightResult& out);

/// Counts the epochs' receiver clock jumps into out (clock_jumps_*, docs/fgo.md "Clock jumps")
/// and warns: a jump left in the data (not repaired) is a trust warning of out.smoother.
void report_clock_jumps(const std::vector<GnssEpoch>& epochs, TightResult& out);

}  // namespace plnav::fgo::detail
