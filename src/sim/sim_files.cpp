// The YAML files `plnav simulate` writes next to the recording: pl.yaml (pl_config.hpp format)
// and experiment.yaml (exp/experiment.hpp format). Plain text emitted by hand so that the
// bytes are fixed (same seed, same files) and the comments survive.
#include <filesystem>

#include <fmt/format.h>

#include "plnav/sim/simulate.hpp"

namespace plnav::sim {

namespace {
std::string vec(const Eigen::Vector3d& v, int decimals) {
  return fmt::format("[{:.{}f}, {:.{}f}, {:.{}f}]", v[0], decimals, v[1], decimals, v[2], decimals);
}
}  // namespace

namespace {
/// The written positions equal to the true ones.
SiteTruth exact_sites(const Scenario& sc) {
  SiteTruth t;
  t.base_surveyed_ecef_m = sc.base_ecef_m;
  for (const auto& pl : sc.pseudolites) {
    t.pl_surveyed_ecef_m.push_back(pl.position_ecef_m);
    t.pl_phase_centre_ecef_m.push_back(pl.position_ecef_m);
  }
  return t;
}
}  // namespace

std::string pl_config_yaml(const Scenario& sc) {
  return pl_config_yaml(sc, exact_sites(sc));
}

std::string experiment_yaml(const Scenario& sc, const std::string& nav_file_name) {
  return experiment_yaml(sc, nav_file_name, exact_sites(sc));
}

std::string pl_config_yaml(const Scenario& sc, const SiteTruth& sites) {
  std::string s = fmt::format(
      "# Pseudolites of scenario {} (written by plnav simulate).\n"
      "# Positions are the surveyed transmitter antennas; the receiver is not told the\n"
      "# transmitters' true clock synchronisation error, so clock_bias_m is 0, and no sigma\n"
      "# is given: the pseudorange weight is the estimator's own setting (ls.pl_sigma_m).\n"
      "pseudolites:\n",
      std::filesystem::path(sc.path).filename().string());
  if (sc.pseudolites.empty()) return s + "  []\n";
  for (size_t i = 0; i < sc.pseudolites.size(); ++i) {
    const auto& pl = sc.pseudolites[i];
    s += fmt::format(
        "  - id: {}\n    sat: {}\n    ecef_m: {}\n    troposphere: {}\n"
        "    clock_bias_m: 0.0\n",
        pl.id, pl.sat.to_string(), vec(sites.pl_surveyed_ecef_m.at(i), 4),
        pl.troposphere ? "true" : "false");
  }
  return s;
}

std::string experiment_yaml(const Scenario& sc, const std::string& nav_file_name,
                            const SiteTruth& sites) {
  std::string s = fmt::format(
      "# Experiment over the files of scenario {} (written by plnav simulate, seed {}).\n"
      "# Paths are relative to this file. Keys: docs/run.md.\n"
      "name: {}\n"
      "seed: {}\n"
      "scenario: {}\n"
      "inputs:\n"
      "  rover_obs: rover.obs\n"
      "  base_obs: base.obs\n"
      "  nav: {}\n"
      "  pl_config: pl.yaml\n"
      "  imu: imu.csv\n"
      "  truth: truth.csv\n"
      "base:\n"
      "  ecef_m: {}\n"
      "ls:\n"
      "  max_gps: {}\n"
      "  elevation_mask_deg: {}\n"
      "evaluation:\n"
      "  start_s: {}\n"
      "  duration_s: {}\n"
      "  reference: antenna\n"
      "configurations:\n",
      std::filesystem::path(sc.path).filename().string(), sc.seed, sc.name, sc.seed,
      std::filesystem::absolute(sc.path).lexically_normal().string(), nav_file_name,
      vec(sites.base_surveyed_ecef_m, 4), sc.max_gps, sc.elevation_mask_deg, sc.settling_s,
      sc.duration_s);
  s += "  - {name: GPS, pls: []}\n";
  if (sc.pseudolites.empty()) return s;
  std::string all;
  for (const auto& pl : sc.pseudolites)
    all += (all.empty() ? "" : ", ") + pl.id;
  const std::string all_name =
      sc.pseudolites.size() == 2 ? "GPS+2PL" : fmt::format("GPS+{}PL", sc.pseudolites.size());
  if (sc.pseudolites.size() > 1) s += fmt::format("  - {{name: {}, pls: [{}]}}\n", all_name, all);
  for (const auto& pl : sc.pseudolites)
    s += fmt::format("  - {{name: GPS+{}, pls: [{}]}}\n", pl.id, pl.id);
  return s;
}

}  // namespace plnav::sim
