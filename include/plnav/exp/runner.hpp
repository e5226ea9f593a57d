#pragma once
/// @file runner.hpp
/// The experiment runner: per signal configuration, least squares (N highest GPS + the named
/// PLs), the factor-graph batch smoother on those positions and the IMU, and the evaluation of
/// both against the truth on the same epochs inside the evaluation window (DESIGN.md §5).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "plnav/eval/metrics.hpp"
#include "plnav/eval/results.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/gnss/ephemeris.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/imu/imu_data.hpp"
#include "plnav/io/flagged_epochs.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/nav_types.hpp"
#include "plnav/rinex/obs_types.hpp"

namespace plnav::exp {

/// Every input file of an experiment, read.
struct LoadedRecording {
  RinexObs rover;
  std::unique_ptr<RinexObs> base;  ///< Null without a base file.
  NavData nav;
  std::unique_ptr<EphemerisStore> ephemeris;
  PlConfig pl_config;  ///< Empty without a PL config.
  std::vector<ImuSample> imu;
  std::vector<TruthPoint> truth;
  Eigen::Vector3d base_ecef_m = Eigen::Vector3d::Zero();
};

/// Reads every input file of e and checks it against e (check_experiment_data).
LoadedRecording load_recording(const Experiment& e);

/// Checks the experiment against its recording: every PL satellite of every configuration is in
/// the rover (and base) RINEX, the evaluation window lies inside the rover data and the truth,
/// and the nav files hold valid GPS ephemerides over the evaluated window. Throws InputError
/// naming the experiment file and the line of the key concerned.
void check_experiment_data(const Experiment& e, const LoadedRecording& rec);

/// Truth as trajectory points of the evaluation's reference point (antenna or IMU centre), with
/// that point's velocity (for Hermite interpolation).
std::vector<TrajectoryPoint> truth_reference(const std::vector<TruthPoint>& truth,
                                             TruthReference ref);

/// LS epochs with a position as trajectory points (antenna, ENU std and DOPs); epochs flagged
/// by the χ² test evaluated or skipped by `flagged` (a down-weighted one with its std times
/// sqrt(kFlaggedCovScale)), counted into *counts when given: as read_trajectory does with the
/// chi2_flagged rows of the same run's `plnav ls` CSV (plnav evaluate).
std::vector<TrajectoryPoint> ls_trajectory(const LsRun& run,
                                           FlaggedEpochs flagged = kDefaultFlaggedEpochs,
                                           FlaggedEpochCounts* counts = nullptr);

/// Error statistics of FGO epochs where the LS has no position (a GNSS outage), inside the
/// evaluation window.
struct GapReport {
  long epochs = 0;        ///< Evaluated FGO epochs without an LS position.
  double mae_3d_m = 0.0;  ///< NaN without such epochs.
  double max_3d_m = 0.0;
  double mae_2d_m = 0.0;
  double max_2d_m = 0.0;
};

/// Consistency of a TC run (docs/fgo.md "Consistency checks"): post-fit χ²/dof per factor type
/// and the NEES of the antenna position against the truth.
struct Consistency {
  double pseudorange_chi2 = Metrics::kNaN;  ///< Σ r² / count of the pseudorange factors.
  double range_rate_chi2 = Metrics::kNaN;   ///< The same for the range-rate factors.
  long pseudorange_factors = 0, range_rate_factors = 0;
  /// Mean over the evaluated epochs (those of the table metrics) of eᵀ C⁻¹ e, e the ENU error
  /// against the truth and C the full 3x3 ENU batch covariance of the antenna position:
  /// expectation 3 (3 degrees of freedom) when the covariance is right. NaN without covariance.
  double nees = Metrics::kNaN;
  long nees_epochs = 0;
  bool ran = false;  ///< Filled (a TC batch run).
};

/// One factor-graph estimate of a configuration: loosely coupled (LS positions, results key
/// "fgo", label "FGO"), tightly coupled (pseudoranges, key "tc", label "TC") or one of their
/// ablations (key "lc_doppler", label "LC+D"; key "tc_no_doppler", label "TC-D").
struct FusedRun {
  std::vector<TrajectoryPoint> traj;  ///< Antenna, every node; empty when it did not run.
  ErrorSeries errors;                 ///< At the LS epochs inside the evaluation window.
  Metrics metrics;
  GapReport gap;        ///< At the epochs without an LS position.
  std::string summary;  ///< One line from the smoother (iterations, cost), for the log.
  /// Antenna position covariance (ENU, m²) per traj point; empty unless computed (TC).
  std::vector<Eigen::Matrix3d> cov_enu_m2;
  Consistency consistency;  ///< TC runs only (consistency.ran).
  bool ran() const { return !traj.empty(); }
};

/// Everything one configuration produced.
struct ConfigurationRun {
  SignalConfiguration config;
  std::vector<std::string> signals;  ///< For the results table: "GPS" + PL ids.
  LsRun ls;
  std::vector<TrajectoryPoint> ls_traj;  ///< Antenna, epochs with a position.
  ErrorSeries ls_errors;                 ///< Inside the evaluation window.
  Metrics ls_metrics;
  FusedRun lc;  ///< Loosely coupled FGO on the LS positions.
  FusedRun tc;  ///< Tightly coupled FGO on the pseudoranges of the same signals.
  /// Ablations (fgo.ablations, docs/run.md "Ablations"): lc plus Doppler LS velocity factors,
  /// and tc without its range-rate factors.
  FusedRun lc_doppler;
  FusedRun tc_no_doppler;
  /// Rover epochs whose selected signals number fewer than four (where LS has no fix).
  long epochs_below_4_signals = 0;
};

/// One seed's run.
struct SeedRun {
  uint64_t seed = 0;
  std::vector<ConfigurationRun> configurations;
  std::vector<TrajectoryPoint> truth;  ///< Reference point (see truth_reference).
  GpsTime t0;                          ///< First rover epoch.
  GpsTime window_start, window_end;    ///< Evaluated window.
};

/// Progress messages (to stderr in the CLI); may be empty.
using ProgressFn = std::function<void(const std::string&)>;

/// Runs every configuration of e on rec.
SeedRun run_experiment(const Experiment& e, const LoadedRecording& rec,
                       const ProgressFn& progress = {});

/// Adds one seed's metrics to results (configuration and algorithm entries created on first
/// use; "fgo", "lc_doppler", "tc", "tc_no_doppler" in that order, only when the run has them).
void add_to_results(const SeedRun& run, ExperimentResults& results);

}  // namespace plnav::exp
