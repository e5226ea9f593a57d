#pragma once
/// @file fgo_stage.hpp
/// The runner's bridge to the fgo module: LS positions (with their covariances) and the IMU
/// samples of the recording in, the batch-smoothed antenna trajectory out.

#include <string>
#include <vector>

#include "plnav/exp/runner.hpp"
#include "plnav/io/flagged_epochs.hpp"

namespace plnav::exp {

/// True when e asks for FGO and the recording has what it needs (IMU samples).
bool fgo_available(const Experiment& e, const LoadedRecording& rec);

/// Runs the batch smoother on the LS positions (chi2_flagged epochs as e.chi2_flagged says);
/// returns antenna positions at every state epoch (including epochs without an LS position,
/// e.g. in a GNSS outage). summary gets one log line.
std::vector<TrajectoryPoint> run_fgo_stage(const Experiment& e, const LoadedRecording& rec,
                                           const LsRun& ls, std::string& summary);

/// The LS epochs with a position as position fixes (antenna, LS covariance); epochs flagged by
/// the χ² test used, skipped or down-weighted by `flagged` (counted into *counts when given),
/// exactly as read_positions treats the chi2_flagged rows of the same run's `plnav ls` CSV.
std::vector<fgo::PositionFix> ls_fixes(const LsRun& ls,
                                       FlaggedEpochs flagged = kDefaultFlaggedEpochs,
                                       FlaggedEpochCounts* counts = nullptr);

/// True when the tightly coupled smoother can run too: e.fgo.tc and a base station.
bool tc_available(const Experiment& e, const LoadedRecording& rec);
/// The LS inputs of the recording (rover, base, nav, PL config).
LsInputs ls_inputs(const LoadedRecording& rec);
/// Runs the tightly coupled batch smoother on the pseudoranges the LS run (made with lo,
/// keep_rows) selected; same initialisation as run_fgo_stage. Antenna positions at every node.
/// below_4 (optional) gets the number of epochs with fewer than four signals.
std::vector<TrajectoryPoint> run_tc_stage(const Experiment& e, const LoadedRecording& rec,
                                          const LsInputs& in, const LsRunOptions& lo,
                                          const LsRun& ls, std::string& summary,
                                          long* below_4 = nullptr);

}  // namespace plnav::exp
