#pragma once
// The table of experiment-file keys (experiment_schema.cpp, experiment_fgo_keys.cpp): one
// declaration per key drives reading (experiment.cpp's Loader), the printed resolved
// experiment (describe_experiment) and the docs/run.md table (experiment_keys_markdown).

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "plnav/core/schema.hpp"
#include "plnav/exp/experiment.hpp"

namespace plnav::exp::experiment_keys {

/// What reading needs besides the fields. The `ls:` and `fgo:` sections are read by the
/// Loader's own functions (the LS options by their reader, the fgo module's sections by
/// fgo::parse_fuse_config), called from their keys; absent keys leave them uncalled.
struct ReadHooks {
  bool check_files = false;  ///< file keys must name existing files
  std::function<void(const YAML::Node&)> ls, fgo;
};

/// Every key of an experiment file, in file order. e.dir anchors relative paths.
void experiment_schema(schema::Visitor& v, Experiment& e, const ReadHooks& hooks);

/// The top-level key names (the experiment's unknown-key check, "in the experiment").
std::vector<std::string> top_level_names();

/// The fgo module's run-file sections an experiment's `fgo:` map accepts (read by
/// fgo::parse_fuse_config; printed and documented through fgo::fuse_schema).
inline constexpr std::array<std::string_view, 5> kFuseSections = {"noise", "lever_arm_frd_m",
                                                                  "prior", "solver", "tight"};
/// fgo's own keys: init (auto | truth), tc, ablations.
void fgo_own_keys(schema::Visitor& v, FgoSettings& f);
/// fgo_own_keys, then the kFuseSections keys of fgo::fuse_schema over f.options and f.tight.
void fgo_keys(schema::Visitor& v, FgoSettings& f);
/// The `fgo:` value printed: `false`, or the map of fgo_keys.
YAML::Node fgo_node(const FgoSettings& f);
/// The `ls:` value printed: every key the LS reader (experiment.cpp) accepts, as it resolved.
YAML::Node ls_node(const Experiment& e);

}  // namespace plnav::exp::experiment_keys
