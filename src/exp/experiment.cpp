/// @file experiment.cpp
/// Strict loader of experiment files (keys and defaults: docs/run.md). The keys are read
/// through their one declaration (experiment_keys::experiment_schema, experiment_schema.cpp);
/// the `ls:` section through its reader below and the fgo module's sections through
/// fgo::parse_fuse_config, both called from their keys. Every error names the experiment file
/// and the line of the offending key.

#include "plnav/exp/experiment.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "experiment_keys.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/ls_schema.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/imu/imu_error_model.hpp"

namespace plnav::exp {
namespace {

namespace fs = std::filesystem;
using yaml::Reader;

class Loader {
 public:
  Loader(const std::string& path, bool check_files) : r_(path), check_files_(check_files) {
    e_.path = r_.file();
    e_.dir = fs::path(r_.file()).parent_path().string();
    if (e_.dir.empty()) e_.dir = ".";
  }

  Experiment load() {
    const YAML::Node root = yaml::load_file(r_.file());
    if (!root.IsMap()) throw InputError(r_.file(), 0, "an experiment file must be a map of keys");
    r_.check_keys(root, experiment_keys::top_level_names(), "the experiment");
    r_.require(root, "name", "the experiment");
    const YAML::Node inputs = r_.require(root, "inputs", "the experiment");
    e_.configurations = default_configurations();  // the default of the configurations key
    experiment_keys::ReadHooks hooks;
    hooks.check_files = check_files_;
    hooks.ls = [this](const YAML::Node& n) { ls(n); };
    hooks.fgo = [this](const YAML::Node& n) { fgo(n); };
    schema::YamlRead read(root, r_.file());
    read.run([&](schema::Visitor& v) { experiment_keys::experiment_schema(v, e_, hooks); });
    // Absent sections: their class-pair defaults (the classes are read by now).
    if (!root["ls"]) ls(root["ls"]);
    if (!root["fgo"]) fgo(root["fgo"]);
    for (const char* key : {"rover_obs", "nav", "truth"})
      r_.require(inputs, key, "inputs");
    if (undifferenced(e_)) apply_undifferenced_defaults(e_);
    e_.inputs_line = r_.key_line(root, "inputs");
    e_.evaluation.line = r_.key_line(root, "evaluation");
    return e_;
  }

 private:
  void ls(const YAML::Node& n) {
    // The LS keys: one schema with plnav ls and fuse (plnav/gnss/ls_schema.hpp).
    LsKeys k;
    set_class_defaults(k, e_.classes);
    if (n) {
      schema::YamlRead(n, r_.file(), "ls").run([&](schema::Visitor& v) {
        ls_schema(v, k);
        v.custom("chi2_flagged", {"", "", "use of χ²-flagged epochs (docs/run.md)",
                                  [&](const Reader& r, const YAML::Node& map, const YAML::Node&) {
                                    e_.chi2_flagged = read_flagged_epochs_key(
                                        r, map, "chi2_flagged", e_.chi2_flagged);
                                  },
                                  [] { return std::optional<YAML::Node>(); }});
      });
      if (!(k.sat_sigma_a_m + k.sat_sigma_b_m > 0.0))
        r_.fail(n, "sat_sigma_a_m and sat_sigma_b_m cannot both be 0");
    }
    apply_ls_keys(k, e_.ls, "ls.code");
    e_.ls.selection.all_pls = false;  // the configurations name their PLs
  }

  /// 'fgo:' is a flag or a map of the runner's 'init' plus the fgo module's run-file option
  /// sections, parsed by the fgo module itself (fgo::parse_fuse_config) on top of
  /// default_fgo_options(). Its input-file sections (imu, positions, output) have no meaning here.
  void fgo(const YAML::Node& n) {
    e_.fgo.options = default_fgo_options(e_.classes);
    e_.fgo.tight = default_tight_options(e_.classes);
    if (!n) return;
    e_.fgo.line = yaml::line_of(n);
    if (n.IsScalar()) {
      e_.fgo.enabled = r_.boolean(n, "fgo (true, false or a map)");
      return;
    }
    // fgo's own keys (init, tc, ablations) through their declarations; the option sections
    // (the fgo file's init section is a different thing) through the fgo module. The values
    // are shared nodes, so both keep their lines.
    std::vector<std::string> names(experiment_keys::kFuseSections.begin(),
                                   experiment_keys::kFuseSections.end());
    {
      schema::Catalogue cat;
      experiment_keys::fgo_own_keys(cat, e_.fgo);
      for (const schema::KeyRow& row : cat.rows())
        names.push_back(row.path);
    }
    r_.check_keys(n, names, "fgo");
    YAML::Node own(YAML::NodeType::Map), options(YAML::NodeType::Map);
    for (const auto& kv : n) {
      const auto& sections = experiment_keys::kFuseSections;
      const bool fuse =
          std::find(sections.begin(), sections.end(), kv.first.Scalar()) != sections.end();
      (fuse ? options : own)[kv.first] = kv.second;
    }
    schema::YamlRead(own, r_.file(), "fgo").run([this](schema::Visitor& v) {
      experiment_keys::fgo_own_keys(v, e_.fgo);
    });
    if (options.size() == 0) return;
    if (const YAML::Node t = options["tight"]; t && t.IsMap())
      for (const auto& kv : t)
        e_.fgo.tight_keys.push_back(kv.first.Scalar());
    fgo::FuseConfig defaults;
    defaults.fgo = e_.fgo.options;
    defaults.tight = e_.fgo.tight;
    fgo::FuseConfig c;
    try {
      c = fgo::parse_fuse_config(options, r_.file(), defaults, "fgo");
    } catch (const InputError& ex) {
      if (ex.line() > 0) throw;
      // A whole-options check (FgoOptions::validate): point at the 'fgo' key.
      const std::string what = ex.what(), prefix = r_.file() + ": ";
      throw InputError(r_.file(), e_.fgo.line,
                       what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
    }
    if (c.mode != "batch")
      r_.fail(n["solver"]["mode"], "fgo solver.mode: plnav run uses the batch smoother");
    e_.fgo.options = c.fgo;
    e_.fgo.tight = c.tight;
  }

  Reader r_;
  bool check_files_;
  Experiment e_;
};

/// Every PL id of every configuration must be in the PL config.
void check_pl_ids(const Experiment& e) {
  const bool any_pl = [&] {
    for (const auto& c : e.configurations)
      if (!c.pls.empty()) return true;
    return false;
  }();
  if (!any_pl) return;
  if (e.inputs.pl_config.empty())
    throw InputError(e.path, e.inputs_line,
                     "configurations use pseudolites but inputs has no pl_config");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(e.inputs.pl_config, ec)) return;  // unchecked-files mode
  const PlConfig pl = load_pl_config(e.inputs.pl_config);
  for (const auto& c : e.configurations) {
    for (const auto& id : c.pls) {
      if (pl.find_id(id)) continue;
      std::string have;
      for (const auto& p : pl.pseudolites)
        have += (have.empty() ? "" : ", ") + p.id;
      throw InputError(e.path, c.line,
                       "configuration '" + c.name + "': pseudolite '" + id + "' is not in " +
                           e.inputs.pl_config + " (it has: " + have + ")");
    }
  }
}

}  // namespace

fgo::FgoOptions default_fgo_options(const ReceiverPairDefaults& classes) {
  fgo::FgoOptions o;
  o.noise = ImuErrorModel::automotive().noise();
  o.prior = fgo::documented_prior_sigmas();  // docs/fgo.md values, converted once
  o.lever_arm_frd_m = Eigen::Vector3d(0.0, 0.0, -0.1249);
  o.position_cov_scale = classes.position_cov_scale;  // docs/run.md "Position weighting"
  return o;
}

fgo::TightOptions default_tight_options(const ReceiverPairDefaults& classes) {
  fgo::FuseConfig c;
  fgo::apply_receiver_classes(classes, c);
  return c.tight;
}

bool undifferenced(const Experiment& e) {
  return !e.use_base || e.inputs.base_obs.empty();
}

void apply_undifferenced_defaults(Experiment& e) {
  const std::vector<std::string>& keys = e.fgo.tight_keys;
  fgo::apply_undifferenced_defaults(
      receiver_class(e.classes.rover_class),
      [&keys](const char* k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); },
      e.fgo.tight);
}

std::string describe_estimator_defaults(const Experiment& e) {
  const fgo::TightOptions& t = e.fgo.tight;
  return fmt::format(
      "receiver_class: {} (base {}): ls {{sat_sigma_a_m: {:g}, sat_sigma_b_m: {:g}, pl_sigma_m: "
      "{:g}}}, fgo {{position_cov_scale: {:g}}}, tight {{doppler_sigma_m_s: {:g}, "
      "clock_white_frequency_m_sqrt_s: {:g}, clock_random_walk_frequency_m_s_sqrt_s: {:g}, "
      "pseudorange_sigma_scale: {:g}}}",
      e.classes.rover_class, e.classes.base_class, e.ls.ls.sat_sigma_a_m, e.ls.ls.sat_sigma_b_m,
      e.ls.ls.pl_sigma_m, e.fgo.options.position_cov_scale, t.doppler_sigma_m_s,
      t.clock_white_frequency_m_sqrt_s, t.clock_random_walk_frequency_m_s_sqrt_s,
      t.pseudorange_sigma_scale);
}

std::vector<SignalConfiguration> default_configurations() {
  return {{"GPS", {}, 0},
          {"GPS+2PL", {"PL01", "PL02"}, 0},
          {"GPS+PL01", {"PL01"}, 0},
          {"GPS+PL02", {"PL02"}, 0}};
}

Experiment load_experiment(const std::string& path) {
  Experiment e = Loader(path, true).load();
  check_pl_ids(e);
  return e;
}

Experiment load_experiment_unchecked_files(const std::string& path) {
  Experiment e = Loader(path, false).load();
  check_pl_ids(e);
  return e;
}

}  // namespace plnav::exp
