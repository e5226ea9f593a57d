#pragma once
/// @file config.hpp
/// The YAML run file of `plnav fuse` (every key, unit and default: docs/fgo.md). Data-sheet
/// units in the key names are converted to SI once, here. Unknown keys, wrong types and
/// invalid values raise InputError naming the file and line.

#include <functional>
#include <string>

#include "plnav/fgo/init.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/ls_schema.hpp"
#include "plnav/gnss/receiver_class.hpp"
#include "plnav/gnss/selection.hpp"
#include "plnav/imu/imu_io.hpp"
#include "plnav/io/positions.hpp"

namespace YAML {
class Node;
}
namespace plnav::schema {
class Visitor;
}

namespace plnav::fgo {

enum class InitMode { kAuto, kConfig, kReference };
enum class Coupling { kLoose, kTight };

/// The raw-observation inputs of a tightly coupled run (the `gnss:` section; docs/fgo.md).
/// Selection and weighting mean what they mean for `plnav ls` (docs/ls.md).
struct GnssInputs {
  std::string rover_file, base_file, pl_config_file;
  std::vector<std::string> nav_files;
  bool has_base_llh = false;
  Eigen::Vector3d base_llh_deg_m = Eigen::Vector3d::Zero();  ///< Absent: base header position.
  long base_llh_line = 0;  ///< Line of gnss.base_llh_deg_m in the run file (for messages).
  /// gnss.base_xyz_m: the base antenna in ECEF (m), the alternative to base_llh_deg_m (at
  /// most one of the two is given).
  bool has_base_xyz = false;
  Eigen::Vector3d base_xyz_m = Eigen::Vector3d::Zero();
  long base_xyz_line = 0;        ///< Line of gnss.base_xyz_m in the run file (for messages).
  std::vector<std::string> pls;  ///< PL ids to use; empty with all_pls = false: none.
  bool all_pls = true;
  /// Estimator receiver classes (plnav/gnss/receiver_class.hpp, docs/ls.md "Receiver
  /// classes"): gnss.receiver_class (rover) and gnss.base_receiver_class (default: the
  /// rover's). They set the defaults of the LS weighting below and of the tight section's
  /// doppler_sigma_m_s, clock densities and pseudorange_sigma_scale; explicit keys override.
  std::string receiver_class = std::string(kDefaultReceiverClass);
  std::string base_receiver_class = std::string(kDefaultReceiverClass);
  /// The shared LS keys (plnav/gnss/ls_schema.hpp: code, max_gps, elevation_mask_deg, the
  /// weighting; the sigmas default to the class pair's). Its run keys (chi2, ...) keep their
  /// defaults: TC runs the LS with the same defaults as plnav ls and experiments.
  LsKeys ls;
};

/// Where `plnav fuse` writes states (output.at; docs/fgo.md).
enum class OutputAt { kNodes, kPositions, kImu, kFile };
/// Which fixed-lag estimate `plnav fuse` writes (output.fixed_lag; docs/fgo.md).
enum class FixedLagOutput { kCausal, kLagged, kBoth };

/// A span of position epochs that is withheld from the smoother and scored instead
/// (positions.withhold; tight coupling: gnss.withhold, the GNSS epochs of the span): start_s
/// seconds after the first position (rover) epoch, duration_s long.
struct WithholdSpan {
  double start_s = 0.0, duration_s = 0.0;
};

struct FuseConfig {
  std::string imu_file, imu_format = "plnav_csv";  ///< plnav_csv | rtklibexplorer_sf | kf_gins
  /// How the IMU file is read: the format preset with the imu.* overrides applied (separator,
  /// kind, columns, units, time offset, mounting).
  ImuTableOptions imu_read;
  /// imu.time: utc adds GPS-UTC leap seconds at the file's first sample (io's table).
  bool imu_time_utc = false;
  /// How the positions file is read (format, quality filter, ENU/NED origin, sigma override).
  PositionReadOptions positions_read;
  std::vector<WithholdSpan> withhold;  ///< positions.withhold or gnss.withhold
  /// positions.start_s / end_s: use only epochs in [start_s, end_s] seconds after the file's
  /// first epoch (end 0 = to the end); a run can start mid-recording, e.g. in motion.
  double positions_start_s = 0.0, positions_end_s = 0.0;
  OutputAt output_at = OutputAt::kNodes;
  std::string output_at_file;  ///< output.at FILE: times (first column, GPS s) to write at.
  FixedLagOutput output_fixed_lag = FixedLagOutput::kCausal;
  Eigen::Vector3d imu_mounting_rpy_deg = Eigen::Vector3d::Zero();  ///< sensor -> FRD body
  std::string positions_file;
  double positions_sigma_h_m = 0.0, positions_sigma_u_m = 0.0;  ///< 0 = from the file
  std::string mode = "batch";                                   ///< batch | fixed-lag
  /// solver.mode [batch, fixed-lag]: plnav fuse runs both (mode is then "batch"); the fixed
  /// lag's output goes to <stem>_fixed_lag<ext> next to --out (docs/fgo.md).
  bool mode_both = false;
  Coupling coupling = Coupling::kLoose;  ///< loose: positions file; tight: gnss section
  GnssInputs gnss;
  TightOptions tight;
  InitMode init_mode = InitMode::kAuto;
  Eigen::Vector3d init_llh = Eigen::Vector3d::Zero();  ///< lat deg, lon deg, h m
  /// init.llh_deg_m given; init.mode config without it starts at the first fix in the IMU span.
  bool init_llh_given = false;
  Eigen::Vector3d init_vel_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d init_rpy_deg = Eigen::Vector3d::Zero();
  std::string reference_file;
  AutoInitOptions auto_init;
  bool output_imu_rate = false;
  FgoOptions fgo;
};

/// FuseDefaults' prior sigmas in SI.
PriorSigmas documented_prior_sigmas();
/// A FuseConfig with FuseDefaults' noise and prior (SI), the rest as declared above.
FuseConfig documented_fuse_defaults();

/// Loads and validates a run file. Relative file names are taken relative to the YAML file.
FuseConfig load_fuse_config(const std::string& path);
/// The same keys read from an already parsed node (e.g. the `fgo:` mapping of an experiment
/// file); file names the errors (with root's lines) and anchors relative paths; key_prefix is
/// the key path of root in its file (errors then name e.g. `fgo.solver.max_node_interval_s`).
/// Every key absent from root keeps its value in defaults.
/// load_fuse_config = this with documented_fuse_defaults().
FuseConfig parse_fuse_config(const YAML::Node& root, const std::string& file,
                             const FuseConfig& defaults, const std::string& key_prefix = {});
/// The covariance inflation of solver.position_whitening (docs/run.md "Position weighting"):
/// position errors as first-order Gauss-Markov with correlation time tau_s (s), fixes every
/// interval_s (s), so rho = exp(-interval_s / tau_s) and the mean of many fixes has
/// (1 + rho) / (1 - rho) times the variance that white fixes would give. Both arguments > 0.
/// (= ar1_variance_factor of plnav/gnss/receiver_class.hpp.)
double position_whitening_scale(double tau_s, double interval_s);
/// Sets the receiver-class defaults of a rover/base class pair (receiver_pair_defaults) into
/// the GNSS weighting of c.gnss and into c.tight (doppler_sigma_m_s, clock densities,
/// pseudorange_sigma_scale), and the class names into c.gnss. Keys read afterwards override.
void apply_receiver_classes(const ReceiverPairDefaults& d, FuseConfig& c);
/// coupling: tight without gnss.base (undifferenced, docs/fgo.md "Undifferenced"): the
/// set_undifferenced_defaults of the rover class (c.gnss.receiver_class) into c.tight, for
/// every such key the run file's tight section (tight_section, may be null) does not give.
/// parse_fuse_config calls it after reading the keys.
void apply_undifferenced_defaults(const YAML::Node& tight_section, FuseConfig& c);
/// The one rule behind it, for any reader of the tight keys (plnav run's experiment files
/// too): the set_undifferenced_defaults of the rover class into t, for every undifferenced
/// default key (clock_white_frequency_m_sqrt_s, clock_random_walk_frequency_m_s_sqrt_s,
/// doppler_sigma_m_s, pseudorange_sigma_scale, prior_clock_drift_m_s) for which
/// given(key) is false (the key is not in the file).
void apply_undifferenced_defaults(const ReceiverClass& rover,
                                  const std::function<bool(const char* key)>& given,
                                  TightOptions& t);
/// The resolved configuration as YAML (printed at the start of a run): every key of the run
/// file with the value that runs (the gnss and tight sections only for coupling: tight, the
/// positions keys but chi2_flagged only for loose). parse_fuse_config of this text gives c
/// back (relative file names stay relative to the working directory: parse it from there).
std::string describe(const FuseConfig& c);

/// The one declaration of every run-file key (name, field, range, unit, doc line; see
/// plnav/core/schema.hpp and "How to add a key" in plnav/core/yaml_reader.hpp), in file order.
/// parse_fuse_config reads through it, describe writes through it, and the docs/fgo.md key
/// tables are generated from it (fuse_keys_markdown).
void fuse_schema(schema::Visitor& v, FuseConfig& c);
/// The docs/fgo.md table of keys (between its `<!-- BEGIN GENERATED fuse keys -->` markers;
/// tight: the `fuse tight keys` table of coupling, tight.* and gnss.*), defaults
/// documented_fuse_defaults().
std::string fuse_keys_markdown(bool tight);

}  // namespace plnav::fgo
