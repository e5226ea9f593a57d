#pragma once
/// @file cli_runs.hpp
/// Runs of the built `plnav` for the exp CLI tests: a command with stdout and stderr into
/// dir/stdout.txt and dir/stderr.txt, a `plnav fuse` of a run file, and the LS of a simulated
/// recording with its experiment's LS settings.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <fmt/format.h>

#include "common/run_plnav.hpp"
#include "common/text_file.hpp"

namespace plnav::test {

/// `plnav ARGS > dir/stdout.txt 2> dir/stderr.txt`; returns std::system's status (0 = exit 0).
inline int plnav_in(const std::filesystem::path& dir, const std::string& args) {
  return std::system(fmt::format("{} {} > {} 2> {}", plnav_cli_path(), args,
                                 (dir / "stdout.txt").string(), (dir / "stderr.txt").string())
                         .c_str());
}

/// Writes yaml to dir/run.yaml and runs `plnav fuse --config dir/run.yaml --out dir/out.csv
/// ARGS` (plnav_in).
inline int fuse_in(const std::filesystem::path& dir, const std::string& yaml,
                   const std::string& args = "") {
  write_file(dir / "run.yaml", yaml);
  return plnav_in(dir, fmt::format("fuse --config {} --out {} {}", (dir / "run.yaml").string(),
                                   (dir / "out.csv").string(), args));
}

/// The base position "x,y,z" (ECEF, m) of an experiment.yaml text that plnav simulate wrote
/// (its `ecef_m: [x, y, z]`); "" when there is none.
inline std::string experiment_base_xyz(const std::string& experiment_text) {
  std::smatch m;
  if (!std::regex_search(experiment_text, m, std::regex("ecef_m: \\[([^\\]]+)\\]"))) return "";
  std::string base = m[1];
  base.erase(std::remove(base.begin(), base.end(), ' '), base.end());
  return base;
}

/// `plnav ls` of the simulated recording in sim with the experiment's LS settings (docs/run.md:
/// the base position base_xyz, the 4 highest GPS, 10 deg mask) and the PLs `pls` ("PL01,PL02"),
/// into ls_csv; stdout and stderr into log. Returns std::system's status.
inline int experiment_ls(const std::filesystem::path& sim, const std::string& base_xyz,
                         const std::string& pls, const std::filesystem::path& ls_csv,
                         const std::filesystem::path& log) {
  return run_plnav_logged(
      fmt::format("ls --rover {0}/rover.obs --base {0}/base.obs --base-xyz {1} --nav "
                  "{0}/brdc0010.22n --pl-config {0}/pl.yaml --pls {2} --max-gps 4 "
                  "--elev-mask 10 --out {3}",
                  sim.string(), base_xyz, pls, ls_csv.string()),
      log);
}

}  // namespace plnav::test
