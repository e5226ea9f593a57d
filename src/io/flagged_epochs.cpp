#include "plnav/io/flagged_epochs.hpp"

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/core/yaml_reader.hpp"

namespace plnav {

const char* to_string(FlaggedEpochs m) {
  switch (m) {
    case FlaggedEpochs::kUse:
      return "use";
    case FlaggedEpochs::kSkip:
      return "skip";
    case FlaggedEpochs::kDownweight:
      return "downweight";
  }
  return "?";
}

FlaggedEpochs parse_flagged_epochs(const std::string& word, const std::string& what) {
  for (FlaggedEpochs m : {FlaggedEpochs::kUse, FlaggedEpochs::kSkip, FlaggedEpochs::kDownweight})
    if (word == to_string(m)) return m;
  throw InputError(fmt::format("{}: expected use, skip or downweight, got '{}'", what, word));
}

FlaggedEpochs read_flagged_epochs_key(const yaml::Reader& r, const YAML::Node& map,
                                      const std::string& key, FlaggedEpochs def) {
  return parse_flagged_epochs(r.choice(map, key, to_string(def), {"use", "skip", "downweight"}),
                              r.path_of(key));
}

double FlaggedEpochCounts::take(FlaggedEpochs m) {
  ++flagged;
  switch (m) {
    case FlaggedEpochs::kUse:
      ++used;
      return 1.0;
    case FlaggedEpochs::kSkip:
      ++skipped;
      return 0.0;
    case FlaggedEpochs::kDownweight:
      ++downweighted;
      return kFlaggedCovScale;
  }
  return 0.0;
}

std::string FlaggedEpochCounts::describe(FlaggedEpochs m) const {
  return fmt::format(
      "chi2_flagged epochs: {} (chi2_flagged {}: {} used, {} skipped, {} down-weighted, "
      "covariance x {:g})",
      flagged, to_string(m), used, skipped, downweighted, kFlaggedCovScale);
}

}  // namespace plnav
