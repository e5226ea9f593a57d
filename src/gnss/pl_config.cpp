/// @file pl_config.cpp
/// Strict YAML reader for pseudolite configurations: every key is known, every number is a
/// finite number, every position is on (or near) the ground.

#include <fstream>
#include <set>
#include <sstream>

#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/pl_config.hpp"

namespace plnav {

namespace {

/// One pseudolite entry {id, sat, llh_deg_m | ecef_m, troposphere?, sigma_m?, clock_bias_m?}.
PseudoliteConfig entry(const yaml::Reader& r, const YAML::Node& n) {
  if (!n.IsMap())
    r.fail(n, "each pseudolite must be a map of keys (id, sat, llh_deg_m|ecef_m, ...)");
  r.check_keys(n, {"id", "sat", "llh_deg_m", "ecef_m", "troposphere", "sigma_m", "clock_bias_m"},
               "a pseudolite");
  PseudoliteConfig pl;
  pl.line = yaml::line_of(n);
  if (!n["id"]) r.fail(n, "pseudolite without 'id'");
  pl.id = r.text(n["id"], "id");
  const yaml::Reader p = r.at("pseudolites[" + pl.id + "]");
  if (!n["sat"]) r.fail(n, "pseudolite " + pl.id + " without 'sat'");
  const auto sat = SatId::parse(p.text(n["sat"], "sat"));
  if (!sat)
    p.fail_key(n["sat"], "sat",
               "must be a RINEX satellite id such as E51, got '" + n["sat"].Scalar() + "'");
  pl.sat = *sat;

  // A ground transmitter, a mast or a tethered balloon (limits.hpp heights); anything else is
  // almost certainly a unit or axis mix-up (km vs m).
  yaml::PositionRules rules;
  rules.what = "pseudolite " + pl.id;
  const yaml::Position pos = yaml::read_position(p, n, yaml::PositionKeys::stem("", false), rules);
  pl.position_ecef_m = pos.ecef_m;
  pl.position_llh = pos.llh;
  pl.troposphere = p.boolean(n, "troposphere", pl.troposphere);
  if (n["sigma_m"])
    pl.sigma_m =
        p.number(n["sigma_m"], "sigma_m", yaml::positive(limits::kMaxPseudorangeSigma_m), "m");
  pl.clock_bias_m = p.number(n, "clock_bias_m", pl.clock_bias_m,
                             {-limits::kMaxClockBias_m, limits::kMaxClockBias_m}, "m");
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
