// Helpers of the run-file schema (config_keys.hpp).
#include <filesystem>

#include "config_keys.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/schema.hpp"

namespace plnav::fgo::fuse_keys {

using schema::Custom;
using schema::number_node;

YAML::Node vec3_node(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < 3; ++i)
    n.push_back(number_node(v[i]));
  return n;
}

Eigen::Vector3d read_llh(const yaml::Reader& r, const YAML::Node& map, const std::string& key) {
  return yaml::read_position(r, map, {key, "", ""}).llh_deg_m();
}

void read_base_position(const yaml::Reader& r, const YAML::Node& gnss, GnssInputs& g) {
  yaml::PositionRules rules;
  rules.required = false;
  rules.what = "the base";
  const yaml::Position p =
      yaml::read_position(r, gnss, {"base_llh_deg_m", "base_xyz_m", ""}, rules);
  if (p.form == yaml::PositionForm::kLlh) {
    g.base_llh_deg_m = p.llh_deg_m();
    g.has_base_llh = true;
    g.base_llh_line = p.line;
  } else if (p.form == yaml::PositionForm::kEcef) {
    g.base_xyz_m = p.ecef_m;
    g.has_base_xyz = true;
    g.base_xyz_line = p.line;
  }
}

Custom llh(const std::string& key, Eigen::Vector3d& v, std::string_view doc, bool* has,
           long* line) {
  return {"deg, deg, m", kLlhRange, doc,
          [key, &v, has, line](const yaml::Reader& r, const YAML::Node& map, const YAML::Node&) {
            v = read_llh(r, map, key);
            if (has) *has = true;
            if (line) *line = r.key_line(map, key);
          },
          [&v, has]() -> std::optional<YAML::Node> {
            if (has && !*has) return std::nullopt;
            return vec3_node(v);
          }};
}

void loss_key(schema::Visitor& v, RobustLoss& loss, std::string_view doc) {
  v.choice(
      "robust_loss", loss,
      {{"none", RobustLoss::kNone}, {"huber", RobustLoss::kHuber}, {"cauchy", RobustLoss::kCauchy}},
      doc);
}

std::string file_of(const yaml::Reader& r, const YAML::Node& n, const std::string& what) {
  const std::string p = r.string(n, what);
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  return (std::filesystem::path(r.file()).parent_path() / p).string();
}

}  // namespace plnav::fgo::fuse_keys
