#pragma once
/// @file flagged_epochs.hpp
/// One meaning of a least-squares epoch flagged by the χ² residual test (status "chi2_flagged":
/// the LS engine kept its position, Chi2Mode::kFlag) for every consumer: `plnav fuse`
/// (positions.chi2_flagged), `plnav run` (ls.chi2_flagged) and `plnav evaluate`
/// (--chi2-flagged). Values, default and the down-weight factor: docs/io.md ("χ²-flagged
/// epochs").

#include <string>

namespace YAML {
class Node;
}

namespace plnav {

namespace yaml {
class Reader;
}

/// What is done with an LS epoch whose χ² test failed.
enum class FlaggedEpochs {
  kUse,         ///< Used at its LS covariance (fuse, run) and evaluated, as an "ok" epoch.
  kSkip,        ///< Not used and not evaluated (counted).
  kDownweight,  ///< Used with its covariance times kFlaggedCovScale; evaluated.
};

/// The default of all three commands. A failed test says the a-priori sigmas understate this
/// epoch's errors; down-weighting keeps its geometry (skipping opens a gap, which 4-signal
/// configurations can least afford) without letting it pull the trajectory at full weight.
inline constexpr FlaggedEpochs kDefaultFlaggedEpochs = FlaggedEpochs::kDownweight;

/// Covariance factor (sigma x sqrt(10) = 3.16) of a down-weighted epoch. A flagged epoch has
/// v'Wv above the χ² quantile at 1 - 1e-3 (the LS default false alarm), so its a-posteriori
/// variance factor v'Wv/r is at least 10.8 (r = 1 redundant row), 6.9 (r = 2), 5.4 (r = 3),
/// 3.0 (r = 10): 10 is the factor of the typical 1-3 redundant rows of the paper's
/// configurations (the noisy per-epoch factor itself is not used, as LsOptions explains).
inline constexpr double kFlaggedCovScale = 10.0;

/// "use", "skip", "downweight".
const char* to_string(FlaggedEpochs m);
/// Parses one of the words above; InputError naming `what` (an option or key) otherwise.
FlaggedEpochs parse_flagged_epochs(const std::string& word, const std::string& what);
/// map[key] ("chi2_flagged") through the strict YAML reader (a choice of the three words), def
/// when absent.
FlaggedEpochs read_flagged_epochs_key(const yaml::Reader& r, const YAML::Node& map,
                                      const std::string& key, FlaggedEpochs def);

/// How many flagged epochs a consumer saw and what it did with them.
struct FlaggedEpochCounts {
  long flagged = 0;       ///< Epochs with status chi2_flagged (and a position).
  long used = 0;          ///< Used at the LS covariance.
  long skipped = 0;       ///< Not used.
  long downweighted = 0;  ///< Used with the covariance times kFlaggedCovScale.

  /// Counts one flagged epoch handled by mode m and returns its covariance factor
  /// (1, kFlaggedCovScale) or 0 when the epoch is to be skipped.
  double take(FlaggedEpochs m);
  /// "chi2_flagged epochs: 5 (mode downweight: 0 used, 0 skipped, 5 down-weighted, covariance
  /// x 10)".
  std::string describe(FlaggedEpochs m) const;
  bool operator==(const FlaggedEpochCounts&) const = default;
};

}  // namespace plnav
