#pragma once
/// @file fuse_inputs.hpp
/// What `plnav fuse` reads before a solve (docs/fgo.md "`plnav fuse`", "Run file keys"): the
/// position fixes of a loosely coupled run with positions.withhold applied, the IMU file, and the
/// tightly coupled run's GNSS/PL measurements with gnss.withhold applied.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plnav/exp/tc_inputs.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/fgo/smoother.hpp"
#include "plnav/gnss/signal_rows.hpp"
#include "plnav/imu/imu_io.hpp"

namespace plnav::cli {

/// The position fixes of a loosely coupled run, split into those the smoother uses and those
/// positions.withhold keeps back (scored against the output, never used).
struct Fixes {
  std::vector<fgo::PositionFix> used, withheld;
  /// withheld[i] lies in positions.withhold[withheld_window[i]] (the first window holding it).
  std::vector<int> withheld_window;
  /// The positions file's velocity (ECEF, m/s) of withheld[i], when the file has velocities
  /// (an RTKLIB .pos with velocity columns): scored like the position, never used.
  std::vector<std::optional<Eigen::Vector3d>> withheld_v_ecef_m_s;
  /// Continuous GPS seconds of the origin of positions.start_s, end_s and withhold: the file's
  /// first epoch with a position, before keep_quality, skip_quality, max_pdop, chi2_flagged.
  double t0_s = 0.0;
};

/// The tightly coupled run's measurements: LS over the gnss section's files (its fixes start the
/// solver and the automatic initialisation), its selected rows as single differences with a
/// gnss.base, else undifferenced (SPP rows of the one receiver).
struct TightData {
  std::vector<GnssEpoch> epochs;
  std::vector<fgo::PositionFix> fixes;
  exp::TcInputCounts counts;
  /// gnss.withhold: the LS fixes of the withheld epochs (scored, not used) and their windows.
  Fixes withheld;
};

/// The positions file read with the run file's positions.* options: the fixes inside
/// positions.start_s/end_s, split by positions.withhold into used and withheld (counted on
/// stderr).
Fixes load_fixes(const fgo::FuseConfig& c);

/// The IMU file read with the run file's imu.* options; imu.time utc shifts to GPS time by the
/// leap seconds at the first sample.
ImuSamples load_imu(const fgo::FuseConfig& c);

/// The gnss section's RINEX files and PL config through LS (TightData); errors name
/// config_file when a file is missing from it.
TightData load_tight(const fgo::FuseConfig& c, const std::string& config_file);

}  // namespace plnav::cli
