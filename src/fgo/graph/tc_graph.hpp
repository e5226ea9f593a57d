#pragma once
// Internal: pieces of the tightly coupled graph shared by its batch and fixed-lag smoothers
// (input checks, initial clocks, factor construction from a GnssEpoch).
#include <memory>
#include <vector>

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

/// The factors of one epoch's signals (positions relative to origin). omega_b: body rate at the
/// epoch (rad/s, FRD) for the lever-arm velocity of the range rates.
struct EpochFactors {
  std::vector<std::unique_ptr<ceres::CostFunction>> pseudoranges;  // pose, clock [, bias]
  std::vector<bool> on_bias;  // per pseudorange: has the bias block
  std::vector<std::unique_ptr<ceres::CostFunction>> range_rates;  // pose, motion, clock
};
EpochFactors make_epoch_factors(const GnssEpoch& e, const Eigen::Vector3d& origin_ecef_m,
                                const Eigen::Vector3d& omega_b_rad_s, const FgoOptions& opt,
                                const TightOptions& tight);

/// Counts the epochs' receiver clock jumps into out (clock_jumps_*, docs/fgo.md "Clock jumps")
/// and warns: a jump left in the data (not repaired) is a trust warning of out.smoother.
void report_clock_jumps(const std::vector<GnssEpoch>& epochs, TightResult& out);

}  // namespace plnav::fgo::detail
