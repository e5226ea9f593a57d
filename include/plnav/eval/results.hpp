#pragma once
/// @file results.hpp
/// Results of an experiment: configurations (signal sets) x algorithms (ls, fgo, ...) x seeds,
/// aggregated over seeds (mean, sample std), and their outputs: results.json (schema in
/// docs/evaluate.md), results.csv, and the paper's table as Markdown or terminal text.
///
/// Typical use by a runner:
///   ExperimentResults r{"parking_lot"};
///   r.configuration("GPS+2PL", {"G", "E51", "E52"}).alg("ls").per_seed.push_back(metrics);

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "plnav/eval/metrics.hpp"

namespace plnav {

/// One algorithm's metrics in one configuration, one entry per seed (or per run).
struct AlgResult {
  std::string alg;  ///< "ls", "fgo", or a user's name.
  std::vector<Metrics> per_seed;
  /// The simulation seed of each per_seed entry (plnav run --seeds), one per entry; empty when
  /// the entries have none (a run of one recording, plnav evaluate).
  std::vector<uint64_t> seeds;
};

struct ConfigurationResult {
  std::string name;                  ///< e.g. "GPS+2PL".
  std::vector<std::string> signals;  ///< e.g. {"GPS", "E51", "E52"}.
  std::vector<AlgResult> algs;       ///< In table order (ls before fgo).
  /// The named algorithm's results, created (appended) when absent.
  AlgResult& alg(const std::string& name);
  const AlgResult* find_alg(const std::string& name) const;
};

struct ExperimentResults {
  std::string experiment;
  std::vector<ConfigurationResult> configurations;
  /// The named configuration, created (appended, with signals) when absent.
  ConfigurationResult& configuration(const std::string& name,
                                     const std::vector<std::string>& signals = {});
  /// Largest number of seeds of any algorithm.
  int seeds() const;
};

/// The table label of an algorithm key: ls LS, fgo FGO, lc_doppler LC+D (loose coupling plus
/// Doppler LS velocities), tc TC, tc_no_doppler TC-D (TC without range rates); any other key
/// upper-cased.
std::string algorithm_label(const std::string& alg);
/// Table order of an algorithm key: the five above in that order (0-4), every other key 5.
int algorithm_rank(const std::string& alg);

/// Mean and sample standard deviation (n-1; 0 for a single seed) of every metric over seeds.
/// NaN values (e.g. no DOP) are left out of both; a metric NaN in every seed stays NaN.
struct AggregatedMetrics {
  int seeds = 0;
  Metrics mean;
  Metrics std;
};
AggregatedMetrics aggregate(const std::vector<Metrics>& per_seed);

/// results.json content (see docs/evaluate.md). NaN becomes null.
nlohmann::json results_json(const ExperimentResults& r);
/// Reads results.json back (its per_seed arrays with their seed numbers; the aggregated figures
/// are recomputed from them). InputError naming file when the document is not a plnav
/// results.json, when a seed number is not a non-negative integer, when only some entries of an
/// algorithm carry one, or when one repeats. Keys other than the eval schema's (e.g. plnav
/// run's fgo_gap) are ignored.
ExperimentResults results_from_json(const nlohmann::json& j, const std::string& file);
/// Appends from's seeds to into's, configuration by configuration and algorithm by algorithm
/// (creating what into lacks): the results of separate jobs as one campaign. When every entry
/// of both carries its seed number, each algorithm's entries are then ordered by seed (the
/// order of one plnav run --seeds over the same seeds, so the aggregates are the same bytes);
/// a seed in both is an InputError. Entries without seed numbers stay in the order given;
/// merging them with numbered ones is an InputError.
void merge_results(ExperimentResults& into, const ExperimentResults& from);

/// One results.json as read, and the file it came from (for messages).
struct ResultsFile {
  std::string path;
  ExperimentResults results;
};
/// The results of separate jobs (plnav merge) as one campaign, merge_results over files in
/// order. InputError naming the files when their experiments differ, when a seed is in two
/// files ("seed 7 is in both A and B": the same file twice, or a glob that also caught an
/// earlier merged folder), or when some files carry seed numbers and others not.
ExperimentResults merge_result_files(const std::vector<ResultsFile>& files);
/// The paper's table: signals | PDOP | HDOP | VDOP | alg | 2D MAE | 2D max | 3D MAE | 3D max,
/// metres and DOPs with 2 decimals; "mean ± std" when there is more than one seed.
std::string results_markdown(const ExperimentResults& r);
/// The same table aligned for a terminal (plain ASCII, "+-" for ±).
std::string results_text(const ExperimentResults& r);
/// The velocity error table (docs/evaluate.md "Velocity error"): signals | alg | epochs |
/// 2D RMS | 2D max | 3D RMS (m/s, 3 decimals; "mean ± std" with more than one seed), one row per
/// configuration x algorithm whose velocity metrics are defined (Metrics::v_epochs > 0). Empty
/// string when no algorithm has any (a reference or estimates without velocities).
std::string velocity_markdown(const ExperimentResults& r);
/// The same table aligned for a terminal, under a title line, "+-" for ±; empty when none.
std::string velocity_text(const ExperimentResults& r);
/// One row per configuration x algorithm with every metric (and *_std with seeds > 1).
std::string results_csv(const ExperimentResults& r);

/// Writes text to a file; plnav::InputError naming the file (and the system's reason) when it
/// cannot be opened or written, a full disk included (detected when the file is closed).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace plnav
