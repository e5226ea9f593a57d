// The one declaration of every experiment-file key (docs/run.md "Keys" is generated from it).
// Add a key here, in one line (see "How to add a key" in plnav/core/yaml_reader.hpp), then run
// scripts/update-docs-keys.sh. Checks across keys stay in experiment.cpp (check_pl_ids, the
// required keys).
#include <filesystem>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "experiment_keys.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/gnss/receiver_class.hpp"

namespace plnav::exp {
namespace experiment_keys {

namespace {

namespace fs = std::filesystem;
using schema::Custom;
using yaml::Reader;
using OptNode = std::optional<YAML::Node>;

std::string resolve(const std::string& dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : fs::path(dir) / path).lexically_normal().string();
}

/// A file key's value: resolved against the experiment's folder; must exist when checking.
std::string file_path(const Reader& r, const YAML::Node& n, const std::string& key,
                      const std::string& dir, bool check_files) {
  const std::string p = r.string(n, key);
  if (p.empty()) r.fail_key(n, key, "must be a file name");
  const std::string full = resolve(dir, p);
  std::error_code ec;  // the throwing overload names no key (e.g. "File name too long")
  if (check_files && !fs::is_regular_file(full, ec))
    r.fail_key(n, key,
               "file '" + full + "' does not exist" + (ec ? " (" + ec.message() + ")" : ""));
  return full;
}

OptNode text_or_none(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return YAML::Node(s);
}

/// An input file key (resolved, checked); empty: not given.
Custom file_key(const char* key, std::string& field, const Experiment& e, const ReadHooks& h,
                std::string_view doc, std::string_view default_text = "none") {
  return {"path",
          "",
          doc,
          [key, &field, &e, &h](const Reader& r, const YAML::Node&, const YAML::Node& v) {
            field = file_path(r, v, key, e.dir, h.check_files);
          },
          [&field] { return text_or_none(field); },
          default_text};
}

/// receiver_class / base_receiver_class: the class pair's defaults go into e before any other
/// key is read (read_first), so the ls and fgo keys read afterwards override them.
void read_classes(const Reader& r, const YAML::Node& map, Experiment& e) {
  const std::string rover =
      receiver_class_key(r, map, "receiver_class", std::string(kDefaultReceiverClass));
  const std::string base = receiver_class_key(r, map, "base_receiver_class", rover);
  e.classes = receiver_pair_defaults(receiver_class(rover), receiver_class(base));
}

void inputs_section(schema::Visitor& v, Experiment& e, const ReadHooks& h) {
  ExperimentInputs& in = e.inputs;
  v.custom("rover_obs",
           file_key("rover_obs", in.rover_obs, e, h, "rover RINEX 2/3 observations", "required"));
  v.custom("base_obs", file_key("base_obs", in.base_obs, e, h,
                                "base RINEX observations: single differences rover - base "
                                "(absent: undifferenced SPP)"));
  v.custom("nav",
           {"path", "a path or a non-empty list of paths", "broadcast navigation file(s), merged",
            [&e, &h](const Reader& r, const YAML::Node&, const YAML::Node& nav) {
              std::vector<std::string>& files = e.inputs.nav;
              files.clear();
              if (!nav.IsSequence()) {
                files.push_back(file_path(r, nav, "nav", e.dir, h.check_files));
                return;
              }
              if (nav.size() == 0) r.fail(nav, "nav must name at least one file");
              for (const YAML::Node& f : nav)
                files.push_back(file_path(r, f, "nav", e.dir, h.check_files));
            },
            [&in]() -> OptNode {
              if (in.nav.empty()) return std::nullopt;
              if (in.nav.size() == 1) return YAML::Node(in.nav[0]);
              YAML::Node list(YAML::NodeType::Sequence);
              list.SetStyle(YAML::EmitterStyle::Flow);
              for (const std::string& f : in.nav)
                list.push_back(f);
              return list;
            },
            "required"});
  v.custom("pl_config", file_key("pl_config", in.pl_config, e, h,
                                 "pseudolite configuration (docs/models.md); required when a "
                                 "configuration names PLs"));
  v.custom("imu", file_key("imu", in.imu, e, h, "plnav IMU CSV (docs/imu.md); absent: no FGO"));
  v.custom("truth", file_key("truth", in.truth, e, h, "plnav truth.csv (docs/io.md)", "required"));
}

void evaluation_section(schema::Visitor& v, EvaluationSettings& ev) {
  v.number("start_s", ev.start_s, yaml::nonneg(limits::kMaxDuration_s), "s",
           "window start after the first rover epoch (settling)");
  // The docs range of the optional duration, from the limit it is checked against.
  static const std::string duration_range = [] {
    const std::string r = yaml::positive(limits::kMaxDuration_s).describe("");
    return r.rfind("in ", 0) == 0 ? r.substr(3) : r;
  }();
  v.custom("duration_s", {"s", duration_range, "window length",
                          [&ev](const Reader& r, const YAML::Node&, const YAML::Node& d) {
                            ev.duration_s = r.number(d, "duration_s",
                                                     yaml::positive(limits::kMaxDuration_s), "s");
                          },
                          [&ev]() -> OptNode {
                            if (!ev.duration_s) return std::nullopt;
                            return schema::number_node(*ev.duration_s);
                          },
                          "to the last rover epoch"});
  v.choice("reference", ev.reference,
           {{"antenna", TruthReference::kAntenna}, {"imu", TruthReference::kImu}},
           "truth point the estimates are compared with");
  v.number("plot_window_s", ev.plot_window_s, yaml::nonneg(limits::kMaxDuration_s), "s",
           "extra trajectory figure of the last S s (0 = none)");
}

void read_configurations(const Reader& r, const YAML::Node& n, Experiment& e) {
  if (!n.IsSequence() || n.size() == 0) r.fail(n, "configurations must be a non-empty list");
  e.configurations.clear();
  std::set<std::string> names;
  for (const auto& c : n) {
    r.check_keys(c, {"name", "pls"}, "a configuration");
    SignalConfiguration sc;
    sc.line = yaml::line_of(c);
    sc.name = r.string(r.require(c, "name", "a configuration"), "name");
    if (sc.name.empty() || sc.name.find_first_of("/ ,") != std::string::npos)
      r.fail(c["name"], "configuration name must be a word without '/', ' ' or ','");
    if (!names.insert(sc.name).second) r.fail(c, "configuration '" + sc.name + "' twice");
    if (const YAML::Node p = c["pls"]) {
      if (!p.IsSequence()) r.fail(p, "pls must be a list of pseudolite ids, e.g. [PL01]");
      for (const auto& id : p)
        sc.pls.push_back(r.string(id, "pls"));
    }
    e.configurations.push_back(sc);
  }
}

YAML::Node configurations_node(const std::vector<SignalConfiguration>& cs) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const SignalConfiguration& c : cs) {
    YAML::Node one(YAML::NodeType::Map);
    one.SetStyle(YAML::EmitterStyle::Flow);
    one["name"] = c.name;
    YAML::Node pls(YAML::NodeType::Sequence);
    pls.SetStyle(YAML::EmitterStyle::Flow);
    for (const std::string& id : c.pls)
      pls.push_back(id);
    one["pls"] = pls;
    list.push_back(one);
  }
  return list;
}

void outputs_section(schema::Visitor& v, Experiment& e) {
  OutputSettings& o = e.outputs;
  v.custom("dir", {"path", "", "output folder (relative to the experiment file); `--out` overrides",
                   [&e](const Reader& r, const YAML::Node&, const YAML::Node& d) {
                     e.outputs.dir = resolve(e.dir, r.string(d, "dir"));
                   },
                   [&o] { return text_or_none(o.dir); }, "`out/<name>/`"});
  v.boolean("plots", o.plots, "SVG figures");
  v.boolean("kml", o.kml, "KML of truth, LS and FGO");
  v.boolean("trajectories", o.trajectories, "LS and FGO trajectory CSVs per configuration");
}

}  // namespace

void experiment_schema(schema::Visitor& v, Experiment& e, const ReadHooks& h) {
  v.custom("name", {"", "a word without `/`", "the experiment's name; output folder `out/<name>/`",
                    [&e](const Reader& r, const YAML::Node&, const YAML::Node& n) {
                      e.name = r.string(n, "name");
                      if (e.name.empty() || e.name.find('/') != std::string::npos)
                        r.fail(n, "name must be a non-empty word without '/'");
                    },
                    [&e] { return OptNode(YAML::Node(e.name)); }, "required"});
  v.custom("seed", {"", "integer >= 0", "seed of this recording (base seed of `--seeds`)",
                    [&e](const Reader& r, const YAML::Node&, const YAML::Node& s) {
                      const long x = r.integer(s, "seed");
                      if (x < 0) r.fail(s, "seed must be >= 0");
                      e.seed = static_cast<uint64_t>(x);
                    },
                    [&e] { return OptNode(YAML::Node(std::to_string(e.seed))); }});
  v.custom("scenario",
           {"path", "", "the scenario the recording was simulated from (needed by `--seeds`)",
            [&e, &h](const Reader& r, const YAML::Node&, const YAML::Node& s) {
              e.scenario = file_path(r, s, "scenario", e.dir, h.check_files);
              e.scenario_line = yaml::line_of(s);
            },
            [&e] { return text_or_none(e.scenario); }, "none"});
  v.custom(
      "receiver_class",
      {"",
       "`ublox`, `sdr`, `geodetic`",
       "the rover's estimator receiver class (docs/ls.md \"Receiver classes\"): the "
       "defaults of the ls sigmas, the LC position weighting (`fgo.solver."
       "position_cov_scale`) and `fgo.tight`; explicit keys override them",
       [&e](const Reader& r, const YAML::Node& map, const YAML::Node&) { read_classes(r, map, e); },
       [&e] { return OptNode(YAML::Node(e.classes.rover_class)); },
       {},
       true});
  v.custom("base_receiver_class",
           {"", "`ublox`, `sdr`, `geodetic`", "the base's class",
            [&e](const Reader& r, const YAML::Node& map, const YAML::Node&) {
              if (!map["receiver_class"]) read_classes(r, map, e);  // else read with it
            },
            [&e] { return OptNode(YAML::Node(e.classes.base_class)); }, "the rover's", true});
  v.section("inputs", [&] { inputs_section(v, e, h); });
  v.custom("base",
           {"m or deg, deg, m", "`{ecef_m: [x, y, z]}` or `{llh_deg_m: [lat, lon, h]}`",
            "base antenna position (ECEF or geodetic WGS84, through the one position reader); "
            "refused > 1 km from the base header and either > 100 m from an SPP of base_obs "
            "(docs/ls.md \"Base position\")",
            [&e](const Reader& r, const YAML::Node&, const YAML::Node& n) {
              const yaml::PositionKeys keys = yaml::PositionKeys::stem("", false);
              r.check_keys(n, keys.names(), "base");
              yaml::PositionRules rules;
              rules.what = "base";
              const yaml::Position p = yaml::read_position(r.at("base"), n, keys, rules);
              e.base_ecef_m = p.ecef_m;
              e.base_line = p.line;  // later messages (base vs the header) point at its key
            },
            [&e]() -> OptNode {
              if (!e.base_ecef_m) return std::nullopt;
              YAML::Node b(YAML::NodeType::Map);
              b.SetStyle(YAML::EmitterStyle::Flow);
              YAML::Node x(YAML::NodeType::Sequence);
              x.SetStyle(YAML::EmitterStyle::Flow);
              for (int i = 0; i < 3; ++i)
                x.push_back(schema::number_node((*e.base_ecef_m)[i]));
              b["ecef_m"] = x;
              return b;
            },
            "the base header's APPROX POSITION XYZ"});
  v.boolean("use_base", e.use_base,
            "`false`: inputs.base_obs is not read, the run is undifferenced (LS = SPP, TC = "
            "TC-UD with the rover class's undifferenced `fgo.tight` defaults; docs/run.md "
            "\"Without a base\"); `plnav run --no-base` sets it");
  v.custom("ls", {"", "a map (the `ls:` keys of the example above)",
                  "least-squares options: `max_gps`, `elevation_mask_deg`, `code`, `systems`, "
                  "`sat_sigma_a_m`, `sat_sigma_b_m`, `pl_sigma_m`, `chi2`, `chi2_false_alarm`, "
                  "`chi2_flagged`, `iono_coeffs`, `estimate_pl_bias`, `smoothing_epochs` "
                  "(docs/ls.md; defaults in the example above)",
                  [&h](const Reader&, const YAML::Node&, const YAML::Node& n) { h.ls(n); },
                  [&e] { return OptNode(ls_node(e)); }, "see the example"});
  v.custom("fgo", {"", "`true`, `false` or a map of the `fgo.*` keys",
                   "factor-graph settings: `false` runs LS only; a map sets the `fgo.*` keys "
                   "below",
                   [&h](const Reader&, const YAML::Node&, const YAML::Node& n) { h.fgo(n); },
                   [&e] { return OptNode(fgo_node(e.fgo)); }, "`true`"});
  v.section("evaluation", [&] { evaluation_section(v, e.evaluation); });
  v.custom("configurations",
           {"", "non-empty list of `{name, pls: [PL ids]}`",
            "signal configurations: the `max_gps` GPS satellites plus the named PLs; names are "
            "words without `/`, ` ` or `,`, each once",
            [&e](const Reader& r, const YAML::Node&, const YAML::Node& n) {
              read_configurations(r, n, e);
            },
            [&e] { return OptNode(configurations_node(e.configurations)); }});
  v.section("outputs", [&] { outputs_section(v, e); });
}

std::vector<std::string> top_level_names() {
  Experiment scratch;
  schema::Catalogue cat;
  experiment_schema(cat, scratch, ReadHooks{});
  std::vector<std::string> names;
  for (const schema::KeyRow& row : cat.rows()) {
    const std::string top = row.path.substr(0, row.path.find('.'));
    if (names.empty() || names.back() != top) names.push_back(top);
  }
  return names;
}

}  // namespace experiment_keys

std::string describe_experiment(const Experiment& e) {
  Experiment copy = e;  // the visitor takes fields by reference; the writer only reads them
  schema::YamlWrite out;
  experiment_keys::experiment_schema(out, copy, experiment_keys::ReadHooks{});
  return out.str();
}

std::string experiment_keys_markdown() {
  Experiment d;
  d.configurations = default_configurations();
  schema::Catalogue top, fgo;
  experiment_keys::experiment_schema(top, d, experiment_keys::ReadHooks{});
  fgo.section("fgo", [&] { experiment_keys::fgo_keys(fgo, d.fgo); });
  // The fgo.* rows right after the fgo row.
  std::set<std::string> head;
  for (const schema::KeyRow& r : top.rows()) {
    head.insert(r.path);
    if (r.path == "fgo") break;
  }
  const auto body = [](const std::string& table) {  // without the two header lines
    return table.substr(table.find('\n', table.find('\n') + 1) + 1);
  };
  return top.markdown([&head](const std::string& p) { return head.count(p) > 0; }) +
         body(fgo.markdown([](const std::string&) { return true; })) +
         body(top.markdown([&head](const std::string& p) { return head.count(p) == 0; }));
}

}  // namespace plnav::exp
