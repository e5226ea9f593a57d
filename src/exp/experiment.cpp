/// @file experiment.cpp
/// Strict loader of experiment files (keys and defaults: docs/run.md). Every error names the
/// experiment file and the line of the offending key, as the scenario loader does (it shares
/// the scenario loader's strict YAML reader).

#include "plnav/exp/experiment.hpp"

#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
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

std::string resolve(const std::string& dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : fs::path(dir) / path).lexically_normal().string();
}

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
    r_.check_keys(root,
                  {"name", "inputs", "base", "ls", "fgo", "evaluation", "configurations", "outputs",
                   "scenario", "seed", "receiver_class", "base_receiver_class"},
                  "the experiment");
    e_.name = r_.string(r_.require(root, "name", "the experiment"), "name");
    if (e_.name.empty() || e_.name.find('/') != std::string::npos)
      r_.fail(root["name"], "name must be a non-empty word without '/'");
    inputs(r_.require(root, "inputs", "the experiment"));
    e_.inputs_line = r_.key_line(root, "inputs");
    if (root["base"]) base(root["base"]);
    // The classes first: they are the defaults of the ls and fgo keys read below.
    const std::string rover =
        receiver_class_key(r_, root, "receiver_class", std::string(kDefaultReceiverClass));
    const std::string base = receiver_class_key(r_, root, "base_receiver_class", rover);
    e_.classes = receiver_pair_defaults(receiver_class(rover), receiver_class(base));
    ls(root["ls"]);
    fgo(root["fgo"]);
    evaluation(root["evaluation"]);
    e_.evaluation.line = r_.key_line(root, "evaluation");
    configurations(root["configurations"]);
    outputs(root["outputs"]);
    if (const YAML::Node s = root["scenario"]) {
      e_.scenario = file_path(s, "scenario");
      e_.scenario_line = yaml::line_of(s);
    }
    if (const YAML::Node s = root["seed"]) {
      const long v = r_.integer(s, "seed");
      if (v < 0) r_.fail(s, "seed must be >= 0");
      e_.seed = static_cast<uint64_t>(v);
    }
    return e_;
  }

 private:
  /// A path key: resolved against the experiment's folder; must exist when checking files.
  std::string file_path(const YAML::Node& n, const std::string& key) {
    const std::string p = r_.string(n, key);
    if (p.empty()) r_.fail(n, key + " must be a file name");
    const std::string full = resolve(e_.dir, p);
    std::error_code ec;  // the throwing overload names no key (e.g. "File name too long")
    if (check_files_ && !fs::is_regular_file(full, ec))
      r_.fail(n,
              key + ": file '" + full + "' does not exist" + (ec ? " (" + ec.message() + ")" : ""));
    return full;
  }

  void inputs(const YAML::Node& n) {
    r_.check_keys(n, {"rover_obs", "base_obs", "nav", "pl_config", "imu", "truth"}, "inputs");
    ExperimentInputs& in = e_.inputs;
    in.rover_obs = file_path(r_.require(n, "rover_obs", "inputs"), "rover_obs");
    if (n["base_obs"]) in.base_obs = file_path(n["base_obs"], "base_obs");
    const YAML::Node nav = r_.require(n, "nav", "inputs");
    if (nav.IsSequence()) {
      if (nav.size() == 0) r_.fail(nav, "nav must name at least one file");
      for (const auto& f : nav)
        in.nav.push_back(file_path(f, "nav"));
    } else {
      in.nav.push_back(file_path(nav, "nav"));
    }
    if (n["pl_config"]) in.pl_config = file_path(n["pl_config"], "pl_config");
    if (n["imu"]) in.imu = file_path(n["imu"], "imu");
    in.truth = file_path(r_.require(n, "truth", "inputs"), "truth");
  }

  void base(const YAML::Node& n) {
    const yaml::PositionKeys keys = yaml::PositionKeys::stem("", false);
    r_.check_keys(n, keys.names(), "base");
    yaml::PositionRules rules;
    rules.what = "base";
    const yaml::Position p = yaml::read_position(r_.at("base"), n, keys, rules);
    e_.base_ecef_m = p.ecef_m;
    e_.base_line = p.line;  // later messages (base vs the header) point at the value's key
  }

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
        v.custom(
            "iono_coeffs",  // Klobuchar a0..a3, b0..b3 (IS-GPS-200 units)
            {"", "", "Klobuchar coefficients instead of the nav file's",
             [&](const Reader& r, const YAML::Node&, const YAML::Node& val) {
               const Eigen::VectorXd c = r.numbers(val, 8, "iono_coeffs");
               try {
                 e_.ls.klobuchar_override = klobuchar_from_values({c.data(), c.data() + c.size()});
               } catch (const InputError& ex) {
                 r.fail(val, std::string("ls.iono_coeffs: ") + ex.what());
               }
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
    r_.check_keys(
        n, {"init", "tc", "ablations", "noise", "lever_arm_frd_m", "prior", "solver", "tight"},
        "fgo");
    if (const YAML::Node v = n["tc"]) e_.fgo.tc = r_.boolean(v, "tc (true or false)");
    if (const YAML::Node v = n["ablations"])
      e_.fgo.ablations = r_.boolean(v, "ablations (true or false)");
    if (const YAML::Node v = n["init"]) {
      const std::string s = r_.string(v, "init");
      if (s == "truth")
        e_.fgo.init_from_truth = true;
      else if (s == "auto")
        e_.fgo.init_from_truth = false;
      else
        r_.fail(v, "fgo init must be truth or auto");
    }
    // The option sections without 'init' (the fgo file's init section is a different thing);
    // the values are shared nodes, so the fgo parser's errors keep their lines.
    YAML::Node options(YAML::NodeType::Map);
    for (const auto& kv : n)
      if (kv.first.Scalar() != "init" && kv.first.Scalar() != "tc" &&
          kv.first.Scalar() != "ablations")
        options[kv.first] = kv.second;
    if (options.size() == 0) return;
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

  void evaluation(const YAML::Node& n) {
    EvaluationSettings& ev = e_.evaluation;
    if (!n) return;
    r_.check_keys(n, {"start_s", "duration_s", "reference", "plot_window_s"}, "evaluation");
    const Reader er = r_.at("evaluation");
    ev.start_s = er.number(n, "start_s", 0.0, yaml::nonneg(limits::kMaxDuration_s), "s");
    if (n["duration_s"])
      ev.duration_s =
          er.number(n["duration_s"], "duration_s", yaml::positive(limits::kMaxDuration_s), "s");
    if (const YAML::Node v = n["reference"]) {
      const std::string s = r_.string(v, "reference");
      if (s == "antenna")
        ev.reference = TruthReference::kAntenna;
      else if (s == "imu")
        ev.reference = TruthReference::kImu;
      else
        r_.fail(v, "reference must be antenna or imu");
    }
    ev.plot_window_s =
        er.number(n, "plot_window_s", ev.plot_window_s, yaml::nonneg(limits::kMaxDuration_s), "s");
  }

  void configurations(const YAML::Node& n) {
    if (!n) {
      e_.configurations = default_configurations();
      return;
    }
    if (!n.IsSequence() || n.size() == 0) r_.fail(n, "configurations must be a non-empty list");
    std::set<std::string> names;
    for (const auto& c : n) {
      r_.check_keys(c, {"name", "pls"}, "a configuration");
      SignalConfiguration sc;
      sc.line = yaml::line_of(c);
      sc.name = r_.string(r_.require(c, "name", "a configuration"), "name");
      if (sc.name.empty() || sc.name.find_first_of("/ ,") != std::string::npos)
        r_.fail(c["name"], "configuration name must be a word without '/', ' ' or ','");
      if (!names.insert(sc.name).second) r_.fail(c, "configuration '" + sc.name + "' twice");
      if (const YAML::Node p = c["pls"]) {
        if (!p.IsSequence()) r_.fail(p, "pls must be a list of pseudolite ids, e.g. [PL01]");
        for (const auto& id : p)
          sc.pls.push_back(r_.string(id, "pls"));
      }
      e_.configurations.push_back(sc);
    }
  }

  void outputs(const YAML::Node& n) {
    if (!n) return;
    r_.check_keys(n, {"dir", "plots", "kml", "trajectories"}, "outputs");
    OutputSettings& o = e_.outputs;
    if (n["dir"]) o.dir = resolve(e_.dir, r_.string(n["dir"], "dir"));
    if (n["plots"]) o.plots = r_.boolean(n["plots"], "plots");
    if (n["kml"]) o.kml = r_.boolean(n["kml"], "kml");
    if (n["trajectories"]) o.trajectories = r_.boolean(n["trajectories"], "trajectories");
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
