#pragma once
/// @file campaign.hpp
/// A whole `plnav run`: one experiment over one or several noise seeds (re-simulated from the
/// experiment's scenario), aggregated into ExperimentResults, and written to an output folder
/// (file list: docs/run.md).

#include <string>
#include <vector>

#include "plnav/eval/results.hpp"
#include "plnav/exp/runner.hpp"

namespace plnav::exp {

struct CampaignOptions {
  /// 0: run the experiment's own recording once. N >= 1: simulate the experiment's scenario N
  /// times with seeds seed, seed + 1, ..., seed + N - 1 and run each.
  int seeds = 0;
  /// Folder for the simulated recordings (one sub-folder per seed).
  std::string work_dir;
  /// Seeds run concurrently (threads, >= 1). The results do not depend on it: every seed has
  /// its own random streams and files, and seeds are aggregated in seed order.
  int jobs = 1;
  /// Added to the experiment's seed: seeds seed + offset, ..., seed + offset + N - 1. Lets the
  /// tasks of a job array (docs/run.md) cover disjoint seed ranges.
  int seed_offset = 0;
};

/// Results of a campaign: the aggregated table and the first seed's run (for trajectories and
/// figures), plus per-seed runs' metrics in results. With seeds >= 1 every per-seed entry of
/// results carries its seed number (AlgResult::seeds, "seed" in results.json), so that the
/// results of separate jobs merge in seed order (merge_result_files, plnav merge).
struct CampaignResult {
  ExperimentResults results;
  SeedRun first;  ///< The experiment's own recording, or the first seed.
  /// FGO gap figures (epochs without LS), per configuration name, one entry per seed.
  std::vector<std::pair<std::string, std::vector<GapReport>>> gaps;
  std::vector<std::pair<std::string, std::vector<GapReport>>> tc_gaps;  ///< The same for TC.
  /// The same for the lc_doppler ablation (empty with fgo.ablations false).
  std::vector<std::pair<std::string, std::vector<GapReport>>> lc_doppler_gaps;
  /// TC consistency figures (χ²/dof per factor type, NEES), per configuration, one per seed.
  std::vector<std::pair<std::string, std::vector<Consistency>>> tc_consistency;
};

/// Runs e (see CampaignOptions). Throws InputError for --seeds without a scenario.
CampaignResult run_campaign(const Experiment& e, const CampaignOptions& opt,
                            const ProgressFn& progress = {});

/// results.json as written: the eval module's schema plus, per configuration with FGO,
/// "fgo_gap": {"epochs", "mae_2d_m", "max_2d_m", "mae_3d_m", "max_3d_m"} (means over seeds) —
/// the FGO error at epochs where the LS has no position (GNSS outages), and "tc_gap" the same
/// for the tightly coupled smoother; "tc_consistency": {"pseudorange_chi2_dof",
/// "range_rate_chi2_dof", "nees" (means over seeds, with *_std for several seeds),
/// "nees_epochs", "pseudorange_factors", "range_rate_factors" (means), "seeds"}.
std::string campaign_json(const CampaignResult& c);

/// Writes every output of the campaign into dir (created): results.json, results.md,
/// results.csv, per configuration <name>_ls.csv, <name>_fgo.csv and <name>_tc.csv, SVG figures
/// (<name>_enu.svg, <name>_enu_last<S>s.svg, <name>_error.svg, <name>_dop.svg) and
/// trajectories.kml, as the experiment's outputs settings allow.
void write_campaign_outputs(const Experiment& e, const CampaignResult& c, const std::string& dir);

}  // namespace plnav::exp
