#pragma once
/// @file experiment.hpp
/// An experiment file: which recording to process (rover/base RINEX, nav, pseudolite config,
/// IMU, truth), how to run the least squares and the factor graph on it, which signal
/// configurations to compare and which time window to evaluate. Keys, units and defaults:
/// docs/run.md. Paths in the file are relative to the experiment file's folder.
///
///   name: parking_lot
///   receiver_class: ublox                              # estimator defaults (docs/ls.md)
///   inputs: {rover_obs: rover.obs, base_obs: base.obs, nav: brdc0010.22n, pl_config: pl.yaml,
///            imu: imu.csv, truth: truth.csv}
///   base: {llh_deg_m: [48.0795, 11.6372, 545.0]}      # or ecef_m: [x, y, z]
///   ls: {max_gps: 4, elevation_mask_deg: 10}
///   fgo: {init: truth, solver: {position_cov_scale: 2}}  # or init: auto; false: LS only
///   evaluation: {start_s: 20, duration_s: 80, reference: antenna}
///   configurations:
///     - {name: GPS, pls: []}
///     - {name: GPS+2PL, pls: [PL01, PL02]}
///   scenario: scenario.yaml                            # optional: for --seeds
///
/// load_experiment checks the file itself (YAML syntax, unknown or missing keys, types, ranges,
/// files that do not exist, PL ids unknown to the PL config); check_experiment_data checks it
/// against the loaded recording (runner.hpp) (PL satellites absent from the rover RINEX, the
/// evaluation window outside the data, the data outside the nav file's validity). Both throw
/// plnav::InputError naming the experiment file and the line of the offending key.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/fgo/smoother.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/io/flagged_epochs.hpp"

namespace plnav::exp {

/// One signal configuration: the N highest GPS satellites plus the named pseudolites.
struct SignalConfiguration {
  std::string name;              ///< e.g. "GPS+2PL".
  std::vector<std::string> pls;  ///< Pseudolite ids of the PL config, e.g. {"PL01", "PL02"}.
  long line = 0;                 ///< Line of the entry in the experiment file.
};

/// The input files, as absolute or experiment-relative paths resolved at load time.
struct ExperimentInputs {
  std::string rover_obs;
  std::string base_obs;          ///< Empty: no base (undifferenced SPP).
  std::vector<std::string> nav;  ///< One or more RINEX nav files (merged).
  std::string pl_config;         ///< Empty: no pseudolites (then only PL-free configurations).
  std::string imu;               ///< plnav IMU CSV; empty: no FGO.
  std::string truth;             ///< plnav truth.csv.
};

/// Which truth point the estimates are compared with.
enum class TruthReference { kAntenna, kImu };

/// The evaluated window, relative to the first rover epoch.
struct EvaluationSettings {
  double start_s = 0.0;              ///< Seconds after the first rover epoch (settling).
  std::optional<double> duration_s;  ///< Absent: to the last rover epoch.
  TruthReference reference = TruthReference::kAntenna;
  double plot_window_s = 30.0;  ///< Extra trajectory plot of the last S seconds; 0: none.
  long line = 0;                ///< Line of the 'evaluation' key (0 when defaulted).
};

/// The experiments' satellite elevation mask when ls.elevation_mask_deg is absent (deg): the one
/// estimator default of plnav ls and plnav fuse (kDefaultElevationMaskDeg, rnx2rtkp's 15 deg;
/// issue 19 item 12). The experiment.yaml that `plnav simulate` writes states its mask.
inline constexpr double kExperimentElevationMaskDeg = kDefaultElevationMaskDeg;

/// The runner's default smoother options for a receiver class pair: the fgo module's defaults
/// with the automotive MEMS noise densities (ImuErrorModel::automotive, the data-sheet
/// densities, without any unmodelled error), the paper's lever arm, antenna 0.1249 m above the
/// IMU centre ([0, 0, -0.1249] m FRD), and position_cov_scale = the class pair's AR(1)
/// whitening factor (ReceiverPairDefaults::position_cov_scale; rule and figures: docs/run.md
/// "Position weighting").
fgo::FgoOptions default_fgo_options(const ReceiverPairDefaults& classes = default_receiver_pair());
/// The runner's default TC options for a receiver class pair (fgo::apply_receiver_classes).
fgo::TightOptions default_tight_options(
    const ReceiverPairDefaults& classes = default_receiver_pair());

/// Factor-graph settings ('fgo: true | false | {init: auto | truth, <fgo run-file keys>}').
struct FgoSettings {
  bool enabled = true;  ///< 'fgo: false' (or no imu input) runs LS only.
  /// 'init: auto' (default): automatic initialisation on the LS fixes (fgo::auto_initialise,
  /// its prior sigmas replace options.prior's position/velocity/attitude sigmas), as a user's
  /// run; 'init: truth': the truth at the first LS epoch with options.prior (the paper's
  /// evaluation).
  bool init_from_truth = false;
  /// Batch smoother options: default_fgo_options() overridden by the fgo module's run-file keys
  /// noise, lever_arm_frd_m, prior and solver given under 'fgo:' (docs/run.md, docs/fgo.md).
  fgo::FgoOptions options = default_fgo_options();
  /// Also run the tightly coupled smoother (single differences with a base, undifferenced
  /// without one): 'fgo: {tc: false}' turns it off. Its options are the fgo run file's 'tight'
  /// section (docs/fgo.md).
  bool tc = true;
  /// 'tc_solver: fixed-lag': the TC row from the fixed-lag smoother's causal states (default
  /// 'batch').
  bool tc_fixed_lag = false;
  /// 'ablations: true' (default): two more rows per configuration (docs/run.md "Ablations"):
  /// lc_doppler (FGO plus per-epoch Doppler LS velocity factors; SD or UD range rates) and
  /// tc_no_doppler (TC with tight.use_doppler false, needs tc).
  bool ablations = true;
  fgo::TightOptions tight = default_tight_options();
  /// The keys the experiment's fgo.tight section gives (they win over the undifferenced
  /// defaults, apply_undifferenced_defaults).
  std::vector<std::string> tight_keys;
  long line = 0;  ///< Line of the 'fgo' key in the experiment file.
};

/// What to write besides the results tables.
struct OutputSettings {
  std::string dir;           ///< Empty: out/<name>/ under the working directory.
  bool plots = true;         ///< SVG figures.
  bool kml = true;           ///< KML of truth, LS and FGO.
  bool trajectories = true;  ///< LS and FGO trajectory CSVs per configuration.
};

/// A loaded experiment.
struct Experiment {
  std::string path;  ///< The experiment file.
  std::string dir;   ///< Its folder (what relative paths are resolved against).
  std::string name;
  /// Estimator receiver classes (top-level receiver_class, default ublox; base_receiver_class,
  /// default the rover's; docs/run.md, docs/ls.md "Receiver classes"): the defaults of the LS
  /// weighting (ls.*sigma*), the LC position weighting (fgo.solver.position_cov_scale) and the
  /// TC options (fgo.tight); explicit keys override them. Never taken from the scenario.
  ReceiverPairDefaults classes = default_receiver_pair();
  ExperimentInputs inputs;
  /// 'use_base: false' (or `plnav run --no-base`): inputs.base_obs is not read; the run is
  /// undifferenced (LS = SPP, TC = TC-UD, LC+D on undifferenced range rates), as without
  /// base_obs. For a simulated scenario, which always writes a base.
  bool use_base = true;
  /// Base antenna position ECEF (m); absent: the base RINEX header's APPROX POSITION XYZ.
  std::optional<Eigen::Vector3d> base_ecef_m;
  long base_line = 0;  ///< Line of 'base' (for the check against the base file's header).
  /// LS options (codes, selection without PLs, sigmas, chi2). selection.pls is set per
  /// configuration by the runner.
  LsRunOptions ls;
  /// ls.chi2_flagged: LS epochs flagged by the χ² test in the FGO and the LS evaluation (used,
  /// skipped or down-weighted, as `plnav fuse` positions.chi2_flagged; docs/io.md).
  FlaggedEpochs chi2_flagged = kDefaultFlaggedEpochs;
  FgoSettings fgo;
  EvaluationSettings evaluation;
  std::vector<SignalConfiguration> configurations;
  OutputSettings outputs;
  std::string scenario;  ///< Resolved scenario file it was simulated from; empty: none.
  long scenario_line = 0;
  uint64_t seed = 1;     ///< Seed of the recording (base seed of --seeds).
  long inputs_line = 0;  ///< Line of 'inputs' (for data errors).
};

/// True when the run has no base: no inputs.base_obs, or use_base false (docs/run.md
/// "Without a base").
bool undifferenced(const Experiment& e);
/// The undifferenced defaults of the rover class (fgo::set_undifferenced_defaults) into
/// e.fgo.tight, for every such key that e.fgo.tight_keys does not name: the same rule as
/// `plnav fuse` without gnss.base (fgo::apply_undifferenced_defaults). The loaders call it
/// when undifferenced(e); call it again after setting use_base false.
void apply_undifferenced_defaults(Experiment& e);

/// One line naming the receiver classes and the resolved values they feed (LS sigmas, LC
/// position_cov_scale, TC Doppler sigma, clock densities, pseudorange inflation), explicit keys
/// applied: what a run log prints so that the estimator's assumptions are visible.
std::string describe_estimator_defaults(const Experiment& e);

/// The resolved experiment as YAML (printed where `plnav run` starts): every key of the file
/// with the value that runs — paths resolved (absolute when the experiment's folder is), the
/// receiver-class defaults and the fgo module's defaults applied, `fgo` as its map of
/// fgo.init/tc/ablations and the noise, lever_arm_frd_m, prior, solver and tight sections (the
/// whitening model as the position_cov_scale it set), `base` as ecef_m. load_experiment of this
/// text gives e back, every field (tests/exp/experiment_schema_test.cpp).
std::string describe_experiment(const Experiment& e);

/// The docs/run.md table of experiment keys (between its `<!-- BEGIN GENERATED experiment keys
/// -->` markers), generated from the keys' one declaration (src/exp/experiment_schema.cpp);
/// defaults those of a file without the key (receiver class ublox). Throws std::logic_error for
/// a key without a doc line.
std::string experiment_keys_markdown();

/// The four configurations of the paper: GPS, GPS+2PL (PL01, PL02), GPS+PL01, GPS+PL02.
std::vector<SignalConfiguration> default_configurations();

/// Loads and checks an experiment file (see file comment). Input files must exist.
Experiment load_experiment(const std::string& path);
/// As load_experiment, but input files need not exist (e.g. the shipped default before it is
/// simulated); the PL ids are checked only when the PL config exists.
Experiment load_experiment_unchecked_files(const std::string& path);

}  // namespace plnav::exp
