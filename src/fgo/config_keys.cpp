// Helpers of the run-file schema (config_keys.hpp).
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "config_keys.hpp"
#include "plnav/core/limits.hpp"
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

Eigen::Vector3d read_llh(const yaml::Reader& r, const YAML::Node& n, const std::string& key) {
  const Eigen::Vector3d v = r.vec3(n, key);
  if (std::abs(v.x()) > limits::kMaxAbsLatitude_deg)
    r.fail_key(n, key, fmt::format("latitude {:g} deg is outside [-90, 90] deg", v.x()));
  if (std::abs(v.y()) > limits::kMaxAbsLongitude_deg)
    r.fail_key(n, key, fmt::format("longitude {:g} deg is outside [-360, 360] deg", v.y()));
  if (v.z() < limits::kMinHeight_m || v.z() > limits::kMaxHeight_m)
    r.fail_key(n, key,
               fmt::format("height {:g} m is outside [{:g}, {:g}] m (docs/limits.md)", v.z(),
                           limits::kMinHeight_m, limits::kMaxHeight_m));
  return v;
}

Custom llh(const std::string& key, Eigen::Vector3d& v, std::string_view doc, bool* has,
           long* line) {
  return {"deg, deg, m", kLlhRange, doc,
          [key, &v, has, line](const yaml::Reader& r, const YAML::Node& map, const YAML::Node& n) {
            v = read_llh(r, n, key);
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
