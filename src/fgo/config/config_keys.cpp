// Helpers of the run-file schema (config_keys.hpp).
#include <filesystem>

#include "config_keys.hpp"
#include "plnav/core/limits.hpp"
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

Custom withhold_key(std::vector<WithholdSpan>& spans, std::string_view doc) {
  return {"s", "list of {start_s >= 0, duration_s > 0}", doc,
          [&spans](const yaml::Reader& r, const YAML::Node&, const YAML::Node& n) {
            if (!n.IsSequence())
              r.fail_key(n, "withhold", "must be a list of {start_s, duration_s} maps");
            const yaml::Reader w = r.at("withhold");
            spans.clear();
            for (const YAML::Node& e : n) {
              if (!e.IsMap())
                w.fail_key(e, "withhold", "each entry must be a map {start_s, duration_s}");
              w.check_keys(e, {"start_s", "duration_s"});
              WithholdSpan span;
              span.start_s = w.number(w.require(e, "start_s"), "start_s",
                                      yaml::nonneg(limits::kMaxDuration_s), "s");
              span.duration_s = w.number(w.require(e, "duration_s"), "duration_s",
                                         yaml::positive(limits::kMaxDuration_s), "s");
              spans.push_back(span);
            }
          },
          [&spans] {
            if (spans.empty()) return std::optional<YAML::Node>();  // none: not printed
            YAML::Node list(YAML::NodeType::Sequence);
            list.SetStyle(YAML::EmitterStyle::Flow);
            for (const WithholdSpan& s : spans) {
              YAML::Node e(YAML::NodeType::Map);
              e.SetStyle(YAML::EmitterStyle::Flow);
              e["start_s"] = number_node(s.start_s);
              e["duration_s"] = number_node(s.duration_s);
              list.push_back(e);
            }
            return std::optional<YAML::Node>(list);
          }};
}

}  // namespace plnav::fgo::fuse_keys
