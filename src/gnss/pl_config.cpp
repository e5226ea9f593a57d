/// @file pl_config.cpp
/// Strict YAML reader for pseudolite configurations: every key is known, every number is a
/// finite number, every position is on (or near) the ground.

#include <fstream>
#include <set>
#include <sstream>

#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/pl_config.hpp"

namespace plnav {

namespace {

/// [x, y, z] as a flow list of shortest round-trip numbers.
YAML::Node pl_vec3_node(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < 3; ++i)
    n.push_back(schema::number_node(v[i]));
  return n;
}

/// The position of an entry in either form, read by yaml::read_position.
void read_pl_position(const yaml::Reader& p, const YAML::Node& n, PseudoliteConfig& pl) {
  // A ground transmitter, a mast or a tethered balloon (limits.hpp heights); anything else is
  // almost certainly a unit or axis mix-up (km vs m).
  yaml::PositionRules rules;
  rules.what = "pseudolite " + pl.id;
  const yaml::Position pos = yaml::read_position(p, n, yaml::PositionKeys::stem("", false), rules);
  pl.position_ecef_m = pos.ecef_m;
  pl.position_llh = pos.llh;
  pl.position_given_as_ecef = pos.form == yaml::PositionForm::kEcef;
}

/// The keys of one pseudolite entry, one declaration each (docs/models.md's table is generated
/// from it). The position is printed in the form it was given in, so it reads back exactly.
void pl_entry_schema(schema::Visitor& v, PseudoliteConfig& pl) {
  v.custom("id", {"text", "non-empty, unique", "required; unique name, e.g. `PL01` (`--pls PL01`)",
                  [&pl](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
                    pl.id = r.text(n, "id");
                  },
                  [&pl] { return std::optional<YAML::Node>(YAML::Node(pl.id)); }, "—"});
  v.custom(
      "sat",
      {"RINEX id", "e.g. `E51`, unique", "required; the satellite id the signal is recorded under",
       [&pl](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
         const auto sat = SatId::parse(r.text(n, "sat"));
         if (!sat)
           r.fail_key(n, "sat",
                      "must be a RINEX satellite id such as E51, got '" +
                          (n.IsScalar() ? n.Scalar() : std::string()) + "'");
         pl.sat = *sat;
       },
       [&pl] { return std::optional<YAML::Node>(YAML::Node(pl.sat.to_string())); }, "—"});
  v.custom("llh_deg_m",
           {"deg, deg, m", "\\|lat\\| <= 90, \\|lon\\| <= 360, h in [-1000, 50000]",
            "antenna phase centre: latitude, longitude, ellipsoidal height (WGS84); exactly one "
            "of `llh_deg_m` and `ecef_m`",
            [&pl](const yaml::Reader& r, const YAML::Node& n, const YAML::Node&) {
              read_pl_position(r, n, pl);
            },
            [&pl]() -> std::optional<YAML::Node> {
              if (pl.position_given_as_ecef) return std::nullopt;
              const Llh& l = pl.position_llh;
              return pl_vec3_node({l.lat_deg, l.lon_deg, l.h_m});
            },
            "—"});
  v.custom("ecef_m", {"m", "ECEF, a height in [-1000, 50000] m",
                      "antenna phase centre, ECEF WGS84 (instead of `llh_deg_m`)",
                      [&pl](const yaml::Reader& r, const YAML::Node& n, const YAML::Node&) {
                        read_pl_position(r, n, pl);
                      },
                      [&pl]() -> std::optional<YAML::Node> {
                        if (!pl.position_given_as_ecef) return std::nullopt;
                        return pl_vec3_node(pl.position_ecef_m);
                      },
                      "—"});
  v.boolean("troposphere", pl.troposphere,
            "apply `T_pl = N_s 1e-6 range` (the delay is real, ~0.3 mm per metre of path)");
  v.custom("sigma_m", {"m", "(0, 1e4]", "pseudorange standard deviation",
                       [&pl](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
                         pl.sigma_m = r.number(n, "sigma_m",
                                               yaml::positive(limits::kMaxPseudorangeSigma_m), "m");
                       },
                       [&pl]() -> std::optional<YAML::Node> {
                         if (!pl.sigma_m) return std::nullopt;
                         return schema::number_node(*pl.sigma_m);
                       },
                       "solver's PL sigma"});
  v.number("clock_bias_m", pl.clock_bias_m, {-limits::kMaxClockBias_m, limits::kMaxClockBias_m},
           "m",
           "transmitter clock `c dt_pl` (+ = ahead of GPS time); an undifferenced tight coupling "
           "without `tight.estimate_pl_clock` needs it");
}

/// One pseudolite entry {id, sat, llh_deg_m | ecef_m, troposphere?, sigma_m?, clock_bias_m?}.
PseudoliteConfig entry(const yaml::Reader& r, const YAML::Node& n) {
  if (!n.IsMap())
    r.fail(n, "each pseudolite must be a map of keys (id, sat, llh_deg_m|ecef_m, ...)");
  PseudoliteConfig pl;
  static const std::vector<std::string> names = [] {
    PseudoliteConfig d;
    schema::Catalogue c;
    pl_entry_schema(c, d);
    std::vector<std::string> out;
    for (const schema::KeyRow& row : c.rows())
      out.push_back(row.path);
    return out;
  }();
  r.check_keys(n, names, "a pseudolite");
  pl.line = yaml::line_of(n);
  if (!n["id"]) r.fail(n, "pseudolite without 'id'");
  pl.id = r.text(n["id"], "id");
  if (!n["sat"]) r.fail(n, "pseudolite " + pl.id + " without 'sat'");
  const std::string prefix = "pseudolites[" + pl.id + "]";
  schema::YamlRead(n, r.file(), prefix).run([&pl](schema::Visitor& v) { pl_entry_schema(v, pl); });
  pl.clock_bias_given = static_cast<bool>(n["clock_bias_m"]);
  // Neither position form given: read_position's "needs exactly one of" message.
  if (!n["llh_deg_m"] && !n["ecef_m"]) read_pl_position(r.at(prefix), n, pl);
  return pl;
}

PlConfig config(const yaml::Reader& r, const YAML::Node& root) {
  if (!root.IsMap() || !root["pseudolites"])
    r.fail(root, "expected a map with the key 'pseudolites'");
  r.check_keys(root, {"pseudolites"}, "the top level");
  const YAML::Node list = root["pseudolites"];
  if (!list.IsSequence()) r.fail(list, "'pseudolites' must be a list");
  PlConfig cfg;
  cfg.path = r.file();
  std::set<std::string> ids;
  std::set<int> sats;
  for (const auto& item : list) {
    PseudoliteConfig pl = entry(r, item);
    if (!ids.insert(pl.id).second) r.fail(item["id"], "duplicate pseudolite id " + pl.id);
    if (!sats.insert(pl.sat.index()).second)
      r.fail(item["sat"], "satellite id " + pl.sat.to_string() + " used by two pseudolites");
    cfg.pseudolites.push_back(std::move(pl));
  }
  return cfg;
}

}  // namespace

PlConfig parse_pl_config(const std::string& yaml_text, const std::string& source_name) {
  return config(yaml::Reader(source_name), yaml::load_text(yaml_text, source_name));
}

PlConfig load_pl_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open pseudolite configuration");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_pl_config(ss.str(), path);
}

std::string pl_config_yaml(const PlConfig& cfg) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (PseudoliteConfig pl : cfg.pseudolites) {
    schema::YamlWrite w;
    pl_entry_schema(w, pl);
    YAML::Node e = YAML::Load(w.str());
    if (!pl.clock_bias_given) e.remove("clock_bias_m");  // reads back as "not given"
    list.push_back(e);
  }
  YAML::Node root;
  root["pseudolites"] = list;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string pl_config_keys_markdown() {
  PseudoliteConfig d;
  schema::Catalogue c;
  pl_entry_schema(c, d);
  return c.markdown([](const std::string&) { return true; });
}

const PseudoliteConfig* PlConfig::find_id(const std::string& id) const {
  for (const auto& pl : pseudolites) {
    if (pl.id == id) return &pl;
  }
  return nullptr;
}

const PseudoliteConfig* PlConfig::find_sat(const SatId& sat) const {
  for (const auto& pl : pseudolites) {
    if (pl.sat == sat) return &pl;
  }
  return nullptr;
}

std::vector<PseudoliteConfig> PlConfig::subset(const std::vector<std::string>& ids) const {
  std::vector<PseudoliteConfig> out;
  for (const auto& id : ids) {
    const PseudoliteConfig* pl = find_id(id);
    if (!pl) {
      std::string known;
      for (const auto& p : pseudolites)
        known += (known.empty() ? "" : ", ") + p.id;
      throw InputError(path, 0, "unknown pseudolite '" + id + "' (configured: " + known + ")");
    }
    out.push_back(*pl);
  }
  return out;
}

}  // namespace plnav
