// PLAN.yaml: pseudolite sites, candidate segments and polygons sampled at a spacing.
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/text.hpp"

namespace plnav::plan {
namespace {

using yaml::Reader;

/// Candidate sites from all forms together at most (keeps a typo in spacing_m from asking for
/// a billion candidates).
constexpr size_t kMaxCandidates = 100000;

double sigma_of(const Reader& r, const YAML::Node& n, const PlanConfig& c) {
  return r.number(n, "sigma_m", c.pl_sigma_m, {1e-3, 1e3}, "m");
}

SiteSpec at_enu(const PlanConfig& c, const std::string& id, const Eigen::Vector3d& enu,
                double sigma, long line) {
  const EnuFrame f(c.origin_ecef_m);
  SiteSpec s;
  s.id = id;
  s.enu_m = enu;
  s.ecef_m = f.ecef_from_enu(enu);
  s.sigma_m = sigma;
  s.line = line;
  return s;
}

void read_segment(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n, {"id", "from_enu_m", "to_enu_m", "spacing_m", "sigma_m"}, "a segment");
  const std::string id = r.text(r.require(n, "id", "a segment"), "id");
  const Eigen::Vector3d a = r.vec3(r.require(n, "from_enu_m", "a segment"), "from_enu_m");
  const Eigen::Vector3d b = r.vec3(r.require(n, "to_enu_m", "a segment"), "to_enu_m");
  check_datum(r, n["from_enu_m"], "segment " + id, a);
  check_datum(r, n["to_enu_m"], "segment " + id, b);
  const YAML::Node sp = r.require(n, "spacing_m", "a segment");
  const double spacing = r.number(sp, "spacing_m");
  if (!(spacing > 0.0)) r.fail(sp, "spacing_m must be > 0");
  const double len = (b - a).norm();
  if (len / spacing > double(kMaxCandidates)) r.fail(sp, "too many samples: increase spacing_m");
  // Evenly spaced, both ends included, no gap wider than spacing_m.
  const int n_pts = static_cast<int>(std::ceil(len / spacing - 1e-9)) + 1;
  const double sigma = sigma_of(r, n, c);
  for (int i = 0; i < n_pts; ++i) {
    const double f = n_pts == 1 ? 0.0 : double(i) / double(n_pts - 1);
    c.candidates.push_back(
        at_enu(c, fmt::format("{}_{:02d}", id, i + 1), a + f * (b - a), sigma, yaml::line_of(n)));
  }
}

bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;  // even-odd ray casting towards +east
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

void read_polygon(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n, {"id", "vertices_en_m", "up_m", "spacing_m", "sigma_m"}, "a polygon");
  const std::string id = r.text(r.require(n, "id", "a polygon"), "id");
  const YAML::Node vs = r.require(n, "vertices_en_m", "a polygon");
  if (!vs.IsSequence() || vs.size() < 3) r.fail(vs, "vertices_en_m needs at least 3 [e, n]");
  std::vector<Eigen::Vector2d> poly;
  for (const auto& v : vs) {
    poly.push_back(r.numbers(v, 2, "vertices_en_m entry"));
    check_datum(r, v, "polygon " + id, {poly.back().x(), poly.back().y(), 0.0});
  }
  const double up = r.number(r.require(n, "up_m", "a polygon"), "up_m");
  check_datum(r, n["up_m"], "polygon " + id, {poly[0].x(), poly[0].y(), up});
  const YAML::Node sp = r.require(n, "spacing_m", "a polygon");
  const double spacing = r.number(sp, "spacing_m");
  if (!(spacing > 0.0)) r.fail(sp, "spacing_m must be > 0");
  Eigen::Vector2d lo = poly[0], hi = poly[0];
  for (const auto& v : poly)
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double cells = ((hi.x() - lo.x()) / spacing + 1) * ((hi.y() - lo.y()) / spacing + 1);
  if (cells > double(kMaxCandidates)) r.fail(sp, "too many samples: increase spacing_m");
  // A lattice at spacing_m anchored half a step inside the bounding box.
  const double sigma = sigma_of(r, n, c);
  int count = 0;
  for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing) {
    for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing) {
      if (!inside(poly, {x, y})) continue;
      c.candidates.push_back(
          at_enu(c, fmt::format("{}_{:02d}", id, ++count), {x, y, up}, sigma, yaml::line_of(n)));
    }
  }
  if (count == 0) r.fail(sp, "polygon " + id + " has no sample inside: decrease spacing_m");
}

}  // namespace

void check_datum(const Reader& r, const YAML::Node& n, const std::string& what,
                 const Eigen::Vector3d& enu_m) {
  const double h = std::hypot(enu_m.x(), enu_m.y());
  if (h > kDatumHorizontal_m || std::abs(enu_m.z()) > kDatumVertical_m)
    r.fail(n, fmt::format("{} is {} km east/north and {} km up of the origin: outside "
                          "the local ENU datum of the area (limits {:g} km, {:g} km; swapped "
                          "lat/lon or wrong units?)",
                          what, format_number(h / 1e3), format_number(enu_m.z() / 1e3),
                          kDatumHorizontal_m / 1e3, kDatumVertical_m / 1e3));
}

SiteSpec read_site_spec(const Reader& r, const YAML::Node& n, const PlanConfig& c,
                        const std::string& what) {
  const yaml::PositionKeys keys = yaml::PositionKeys::stem("position_", true);
  std::vector<std::string> allowed = {"id", "sat", "sigma_m"};
  for (const std::string& k : keys.names())
    allowed.push_back(k);
  r.check_keys(n, allowed, "a " + what);
  const std::string id = r.text(r.require(n, "id", "a " + what), "id");
  // Every form lies in the area's local ENU datum (check_datum's limits).
  yaml::PositionRules rules;
  rules.what = what + " " + id;
  rules.origin_ecef_m = c.origin_ecef_m;
  rules.max_horizontal_m = kDatumHorizontal_m;
  rules.max_vertical_m = kDatumVertical_m;
  const yaml::Position pos = yaml::read_position(r, n, keys, rules);
  SiteSpec s = at_enu(c, id, EnuFrame(c.origin_ecef_m).enu_from_ecef(pos.ecef_m), sigma_of(r, n, c),
                      yaml::line_of(n));
  s.ecef_m = pos.ecef_m;
  if (const YAML::Node sat = n["sat"]) {
    s.sat = SatId::parse(r.text(sat, "sat"));
    if (!s.sat) r.fail(sat, "sat must be a RINEX satellite id such as E51");
  }
  return s;
}

void read_candidates(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  r.check_keys(n, {"k", "min_distance_m", "max_distance_m", "sites", "segments", "polygons"},
               "candidates");
  const YAML::Node kn = r.require(n, "k", "candidates");
  const long k = r.integer(kn, "k");
  c.k_line = yaml::line_of(kn);
  c.min_distance_m = r.number(n, "min_distance_m", 0.0, {0.0, 1e5}, "m");
  c.max_distance_m = r.number(n, "max_distance_m", 0.0, {0.0, 1e7}, "m");
  if (c.max_distance_m > 0.0 && c.max_distance_m <= c.min_distance_m)
    r.fail(n["max_distance_m"], "max_distance_m must exceed min_distance_m (0 = no limit)");
  const char* lists[] = {"sites", "segments", "polygons"};
  for (const char* key : lists) {
    const YAML::Node l = n[key];
    if (!l) continue;
    if (!l.IsSequence()) r.fail(l, std::string(key) + " must be a list");
    for (const auto& e : l) {
      if (std::string(key) == "sites")
        c.candidates.push_back(read_site_spec(r, e, c, "candidate site"));
      else if (std::string(key) == "segments")
        read_segment(r, e, c);
      else
        read_polygon(r, e, c);
      if (c.candidates.size() > kMaxCandidates) r.fail(e, "more than 100000 candidate sites");
    }
  }
  std::set<std::string> ids;
  for (const auto& s : c.fixed)
    ids.insert(s.id);
  for (const auto& s : c.candidates)
    if (!ids.insert(s.id).second)
      throw InputError(r.file(), s.line, "duplicate pseudolite id '" + s.id + "'");
  if (k < 0 || k > static_cast<long>(c.candidates.size()))
    r.fail(kn, fmt::format("k = {} but there are {} candidate sites (k must be 0..{})", k,
                           c.candidates.size(), c.candidates.size()));
  c.optimiser.k = static_cast<int>(k);
}

}  // namespace plnav::plan
