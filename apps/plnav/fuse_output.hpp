#pragma once
/// @file fuse_output.hpp
/// What `plnav fuse` writes after a solve (docs/fgo.md "Outputs"): the states at the output.at
/// times (a tightly coupled run with its clock columns, docs/io.md), the score of the fixes
/// withheld by positions.withhold (2D and 3D, in total and per window), and the file names of
/// the fixed-lag outputs.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuse_inputs.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::cli {

/// One set of states to write: states[k] with, for a tightly coupled run, clocks[k] (same
/// node) and, at the nodes, the position std (std_enu, may be null or empty).
struct StatesToWrite {
  const std::vector<fgo::NavState>* states = nullptr;
  const std::vector<Eigen::Vector3d>* std_enu = nullptr;
  const std::vector<fgo::TightNodeInfo>* clocks = nullptr;  ///< null: loosely coupled
};

/// Writes the states at the output.at points (the nodes, the IMU samples, the position epochs
/// used and withheld, or the times of a file) to out as format "csv" or "pos", and scores the
/// withheld fixes against them (position, and velocity where Fixes::withheld_v_ecef_m_s has
/// one). Position and velocity are of the antenna: v_ant = v + R_eb (omega_b × l_ant), omega_b
/// the gyro of the IMU sample at or before the time minus the state's gyro bias. Between nodes a TC
/// clock is the preceding node's clock advanced by its drift and signals_used is 0.
void write_states(const std::string& format, const fgo::FuseConfig& c,
                  const std::vector<ImuSample>& imu, const StatesToWrite& s, const Fixes& lc,
                  const std::string& out);

/// The output of the fixed-lag solver: --out itself, or with solver.mode [batch, fixed-lag]
/// <stem>_fixed_lag<ext> next to it (the batch writes --out).
std::string fixed_lag_path(const std::string& out, const fgo::FuseConfig& c);
/// output.fixed_lag lagged: the fixed-lag path itself; both: <stem>_lagged<ext> of it.
std::string lagged_path(const std::string& fixed_lag_out, const fgo::FuseConfig& c);

}  // namespace plnav::cli
