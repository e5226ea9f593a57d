#pragma once
/// @file tc_run_file.hpp
/// The simulated default scenario's recording as a tightly coupled `plnav fuse` run file, for
/// the CLI tests of the TC path: GPS + PL01/PL02, the 4 highest GPS, 10° mask (the experiment's
/// LS), the scenario's lever arm.

#include <filesystem>
#include <string>

#include <fmt/format.h>

namespace plnav::test {

/// The run file on the recording in `data`, with the rover file `rover` (empty: data's
/// rover.obs) and `after_pls` appended after the gnss block's `pls` line (more gnss keys,
/// indented, then top-level sections).
inline std::string tc_default_run_file(const std::filesystem::path& data,
                                       const std::filesystem::path& rover,
                                       const std::string& after_pls) {
  return fmt::format(
      "imu: {{file: {0}/imu.csv}}\n"
      "lever_arm_frd_m: [0, 0, -0.1249]\n"
      "coupling: tight\n"
      "gnss:\n"
      "  rover: {1}\n"
      "  base: {0}/base.obs\n"
      "  nav: {0}/brdc0010.22n\n"
      "  pl_config: {0}/pl.yaml\n"
      "  max_gps: 4\n"
      "  elevation_mask_deg: 10\n"
      "  pls: [PL01, PL02]\n"
      "{2}",
      data.string(), rover.empty() ? data.string() + "/rover.obs" : rover.string(), after_pls);
}

}  // namespace plnav::test
