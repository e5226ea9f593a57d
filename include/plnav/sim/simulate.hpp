#pragma once
/// @file simulate.hpp
/// A whole scenario simulation: trajectory, IMU, truth and both receivers' observations, and
/// the files `plnav simulate` writes (docs/simulate.md).

#include <string>
#include <vector>

#include "plnav/imu/imu_error_model.hpp"
#include "plnav/imu/trajectory.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/nav_types.hpp"
#include "plnav/sim/obs_sim.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav::sim {

/// The trajectory of a scenario: a hold of settling_s, the manoeuvres, then a hold until
/// settling_s + duration_s. Time origin: the scenario start (continuous GPS seconds).
Trajectory scenario_trajectory(const Scenario& sc);

/// True antenna position (ECEF, m) of the rover at a true GPS instant inside the recording:
/// p_imu + R_eb l_ant.
Eigen::Vector3d rover_antenna_ecef_m(const Scenario& sc, const Trajectory& traj, const GpsTime& t);

/// Truth at one instant (IMU centre, antenna, velocities, roll/pitch/yaw w.r.t. local NED).
TruthPoint truth_at(const Scenario& sc, const Trajectory& traj, const GpsTime& t);

/// Where the base and the pseudolites truly are and where the written files say they are
/// (survey errors, PL phase-centre offsets: Scenario::survey and the per-site keys).
struct SiteTruth {
  Eigen::Vector3d base_surveyed_ecef_m = Eigen::Vector3d::Zero();  ///< experiment.yaml's base.
  std::vector<Eigen::Vector3d> pl_phase_centre_ecef_m;  ///< True PL phase centres (signals).
  std::vector<Eigen::Vector3d> pl_surveyed_ecef_m;      ///< pl.yaml's positions.
};

/// The site errors of a scenario: the explicit values, the others drawn from the seed's survey
/// stream (N(0, sigma^2) per ENU axis at the origin). All zero: written = true positions.
SiteTruth draw_site_truth(const Scenario& sc);

/// Everything a scenario produces, in memory.
struct Simulation {
  NavData nav;
  SiteTruth sites;
  SimulatedReceiver rover, base;
  SimulatedImu imu;
  std::vector<TruthPoint> truth;  ///< At every GNSS epoch tag (rover outages included).
};

/// Options of a simulation run.
struct SimulateOptions {
  bool noise = true;  ///< False: no multipath and no thermal noise (clocks and IMU kept).
};

/// Simulates a loaded scenario.
Simulation simulate(const Scenario& sc, const SimulateOptions& opt = {});

/// Writes rover.obs, base.obs, the nav file (copied under its own name), imu.csv, truth.csv,
/// pl.yaml and experiment.yaml into out_dir (created). Returns the written file names.
/// Throws InputError when a file cannot be written.
std::vector<std::string> write_simulation(const Scenario& sc, const Simulation& sim,
                                          const std::string& out_dir);

/// The pl.yaml text (pl_config.hpp format) of the scenario's pseudolites at their surveyed
/// positions (sites; the one-argument form: the scenario's positions). It carries no
/// error-model value: no sigma, and clock_bias_m 0 (the receiver is not told the PL clocks).
std::string pl_config_yaml(const Scenario& sc, const SiteTruth& sites);
std::string pl_config_yaml(const Scenario& sc);
/// The experiment.yaml text (exp/experiment.hpp format) for the written files; the base at its
/// surveyed position. It carries no error-model value of the scenario.
std::string experiment_yaml(const Scenario& sc, const std::string& nav_file_name,
                            const SiteTruth& sites);
std::string experiment_yaml(const Scenario& sc, const std::string& nav_file_name);

}  // namespace plnav::sim
