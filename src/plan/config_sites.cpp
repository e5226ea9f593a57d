// PLAN.yaml: pseudolite sites, candidate segments and polygons sampled at a spacing.
#include <cmath>
#include <functional>
#include <set>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/position_key.hpp"
#include "plnav/core/text.hpp"

namespace plnav::plan {
namespace {

using plan_keys::flow_node;
using plan_keys::flow_numbers;
using plan_keys::flow_vec3;
using yaml::Reader;

/// A site's or a sampled form's sigma_m: default signals.pl_sigma_m (read before the sites).
double sigma_of(const Reader& r, const YAML::Node& n, const PlanConfig& c) {
  return r.number(n, "sigma_m", c.pl_sigma_m,
                  {limits::kMinPlanPseudoliteSigma_m, limits::kMaxPlanSigma_m}, "m");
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
  SegmentSpec g;
  g.id = r.text(r.require(n, "id", "a segment"), "id");
  g.from_enu_m = r.vec3(r.require(n, "from_enu_m", "a segment"), "from_enu_m");
  g.to_enu_m = r.vec3(r.require(n, "to_enu_m", "a segment"), "to_enu_m");
  check_datum(r, n["from_enu_m"], "segment " + g.id, g.from_enu_m);
  check_datum(r, n["to_enu_m"], "segment " + g.id, g.to_enu_m);
  const YAML::Node sp = r.require(n, "spacing_m", "a segment");
  g.spacing_m = r.number(sp, "spacing_m");
  if (!(g.spacing_m > 0.0)) r.fail(sp, "spacing_m must be > 0");
  const Eigen::Vector3d &a = g.from_enu_m, &b = g.to_enu_m;
  const double len = (b - a).norm();
  if (len / g.spacing_m > double(kMaxCandidates))
    r.fail(sp, "too many samples: increase spacing_m");
  g.sigma_m = sigma_of(r, n, c);
  g.line = yaml::line_of(n);
  // Evenly spaced, both ends included, no gap wider than spacing_m.
  const int n_pts = static_cast<int>(std::ceil(len / g.spacing_m - 1e-9)) + 1;
  for (int i = 0; i < n_pts; ++i) {
    const double f = n_pts == 1 ? 0.0 : double(i) / double(n_pts - 1);
    c.candidates.push_back(
        at_enu(c, fmt::format("{}_{:02d}", g.id, i + 1), a + f * (b - a), g.sigma_m, g.line));
  }
  c.segments.push_back(g);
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
  PolygonSpec g;
  g.id = r.text(r.require(n, "id", "a polygon"), "id");
  const YAML::Node vs = r.require(n, "vertices_en_m", "a polygon");
  if (!vs.IsSequence() || vs.size() < 3) r.fail(vs, "vertices_en_m needs at least 3 [e, n]");
  std::vector<Eigen::Vector2d>& poly = g.vertices_en_m;
  for (const auto& v : vs) {
    poly.push_back(r.numbers(v, 2, "vertices_en_m entry"));
    check_datum(r, v, "polygon " + g.id, {poly.back().x(), poly.back().y(), 0.0});
  }
  g.up_m = r.number(r.require(n, "up_m", "a polygon"), "up_m");
  check_datum(r, n["up_m"], "polygon " + g.id, {poly[0].x(), poly[0].y(), g.up_m});
  const YAML::Node sp = r.require(n, "spacing_m", "a polygon");
  g.spacing_m = r.number(sp, "spacing_m");
  const double spacing = g.spacing_m;
  if (!(spacing > 0.0)) r.fail(sp, "spacing_m must be > 0");
  Eigen::Vector2d lo = poly[0], hi = poly[0];
  for (const auto& v : poly)
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double cells = ((hi.x() - lo.x()) / spacing + 1) * ((hi.y() - lo.y()) / spacing + 1);
  if (cells > double(kMaxCandidates)) r.fail(sp, "too many samples: increase spacing_m");
  g.sigma_m = sigma_of(r, n, c);
  g.line = yaml::line_of(n);
  // A lattice at spacing_m anchored half a step inside the bounding box.
  int count = 0;
  for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing) {
    for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing) {
      if (!inside(poly, {x, y})) continue;
      c.candidates.push_back(
          at_enu(c, fmt::format("{}_{:02d}", g.id, ++count), {x, y, g.up_m}, g.sigma_m, g.line));
    }
  }
  if (count == 0) r.fail(sp, "polygon " + g.id + " has no sample inside: decrease spacing_m");
  c.polygons.push_back(g);
}

YAML::Node site_node(const SiteSpec& s) {
  YAML::Node n = flow_node(YAML::NodeType::Map);
  n["id"] = s.id;
  if (s.sat) n["sat"] = s.sat->to_string();
  n[s.position_key] = flow_vec3(s.position_given);
  n["sigma_m"] = schema::number_node(s.sigma_m);
  return n;
}

/// A list of site entries (fixed_pseudolites, candidates.sites), printed one entry a line.
YAML::Node sites_node(const std::vector<SiteSpec>& sites) {
  YAML::Node list(YAML::NodeType::Sequence);
  if (sites.empty()) list.SetStyle(YAML::EmitterStyle::Flow);
  for (const SiteSpec& s : sites)
    list.push_back(site_node(s));
  return list;
}

/// Reads a list key; each entry through read(entry). The site readers take the Reader of the
/// whole file (their messages name "a candidate site", "position_enu_m", ... as before).
void read_list(const Reader& section, const YAML::Node& l, const std::string& key,
               const std::function<void(const Reader&, const YAML::Node&)>& read,
               const PlanConfig& c) {
  const Reader r(section.file());
  if (!l.IsSequence()) r.fail(l, key + " must be a list");
  for (const auto& e : l) {
    read(r, e);
    if (c.candidates.size() > kMaxCandidates) r.fail(e, "more than 100000 candidate sites");
  }
}

constexpr std::string_view kSiteKeys =
    "`id`, optional `sat` (RINEX id such as `E51`), one of `position_enu_m` / "
    "`position_llh_deg_m` / `position_ecef_m`, optional `sigma_m` (m, default "
    "`signals.pl_sigma_m`)";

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
  s.position_key = pos.key;
  s.position_given = r.vec3(n[pos.key], pos.key);  // the numbers as written
  if (const YAML::Node sat = n["sat"]) {
    s.sat = SatId::parse(r.text(sat, "sat"));
    if (!s.sat) r.fail(sat, "sat must be a RINEX satellite id such as E51");
  }
  return s;
}

schema::Custom fixed_pseudolites_key(PlanConfig& c) {
  static const std::string doc = "existing pseudolites: a list of " + std::string(kSiteKeys) +
                                 "; every form within the area's local datum";
  return {"", "list of site entries", doc,
          [&c](const Reader& r, const YAML::Node&, const YAML::Node& l) {
            c.fixed.clear();
            read_list(
                r, l, "fixed_pseudolites",
                [&c](const Reader& fr, const YAML::Node& e) {
                  c.fixed.push_back(read_site_spec(fr, e, c, "fixed pseudolite"));
                },
                c);
          },
          [&c] { return std::optional<YAML::Node>(sites_node(c.fixed)); }};
}

void candidates_section(schema::Visitor& v, PlanConfig& c) {
  static const std::string sites_doc =
      "single candidate sites, entries as `signals.fixed_pseudolites`: " + std::string(kSiteKeys);
  v.custom("k",
           {"", "integer in [0, candidates]",
            "pseudolites to place, at most the number of candidates (0: evaluate the fixed "
            "ones)",
            [&c](const Reader& r, const YAML::Node&, const YAML::Node& k) {
              // Checked against the candidates once they are read (check_candidates).
              c.optimiser.k =
                  static_cast<int>(r.integer(k, "k", 0, static_cast<long>(kMaxCandidates)));
              c.k_line = yaml::line_of(k);
            },
            [&c] { return std::optional<YAML::Node>(std::to_string(c.optimiser.k)); }, "required"});
  v.number("min_distance_m", c.min_distance_m, {0.0, kMaxMinDistance_m}, "m",
           "near-far: a candidate must be at least this far from **every** area point (0.1 m "
           "always applies); closer candidates are left out and listed in `plan.json`");
  v.number("max_distance_m", c.max_distance_m, {0.0, kMaxMaxDistance_m}, "m",
           "signal budget: at most this far from every area point (0 = no limit; else above "
           "`min_distance_m`)");
  v.custom("sites", {"", "list of site entries", sites_doc,
                     [&c](const Reader& r, const YAML::Node&, const YAML::Node& l) {
                       read_list(
                           r, l, "sites",
                           [&c](const Reader& fr, const YAML::Node& e) {
                             SiteSpec s = read_site_spec(fr, e, c, "candidate site");
                             c.candidate_sites.push_back(s);
                             c.candidates.push_back(std::move(s));
                           },
                           c);
                     },
                     [&c] { return std::optional<YAML::Node>(sites_node(c.candidate_sites)); }});
  v.custom(
      "segments",
      {"m", "list of segment entries",
       "`{id, from_enu_m, to_enu_m, spacing_m, sigma_m?}`: evenly spaced sites from one end to "
       "the other (no gap above `spacing_m`), named `id_01`, `id_02`, ...",
       [&c](const Reader& r, const YAML::Node&, const YAML::Node& l) {
         read_list(
             r, l, "segments",
             [&c](const Reader& fr, const YAML::Node& e) { read_segment(fr, e, c); }, c);
       },
       [&c] {
         YAML::Node list(YAML::NodeType::Sequence);
         if (c.segments.empty()) list.SetStyle(YAML::EmitterStyle::Flow);
         for (const SegmentSpec& g : c.segments) {
           YAML::Node n = flow_node(YAML::NodeType::Map);
           n["id"] = g.id;
           n["from_enu_m"] = flow_vec3(g.from_enu_m);
           n["to_enu_m"] = flow_vec3(g.to_enu_m);
           n["spacing_m"] = schema::number_node(g.spacing_m);
           n["sigma_m"] = schema::number_node(g.sigma_m);
           list.push_back(n);
         }
         return std::optional<YAML::Node>(list);
       }});
  v.custom(
      "polygons",
      {"m", "list of polygon entries",
       "`{id, vertices_en_m, up_m, spacing_m, sigma_m?}`: `vertices_en_m` at least 3 `[e, n]`; "
       "a lattice at `spacing_m`, starting half a step inside the bounding box, keeping the "
       "points inside the polygon, at ENU up `up_m` (rooftops), named `id_01`, ...",
       [&c](const Reader& r, const YAML::Node&, const YAML::Node& l) {
         read_list(
             r, l, "polygons",
             [&c](const Reader& fr, const YAML::Node& e) { read_polygon(fr, e, c); }, c);
       },
       [&c] {
         YAML::Node list(YAML::NodeType::Sequence);
         if (c.polygons.empty()) list.SetStyle(YAML::EmitterStyle::Flow);
         for (const PolygonSpec& g : c.polygons) {
           YAML::Node n = flow_node(YAML::NodeType::Map);
           n["id"] = g.id;
           YAML::Node vs = flow_node(YAML::NodeType::Sequence);
           for (const Eigen::Vector2d& p : g.vertices_en_m)
             vs.push_back(flow_numbers({p.x(), p.y()}));
           n["vertices_en_m"] = vs;
           n["up_m"] = schema::number_node(g.up_m);
           n["spacing_m"] = schema::number_node(g.spacing_m);
           n["sigma_m"] = schema::number_node(g.sigma_m);
           list.push_back(n);
         }
         return std::optional<YAML::Node>(list);
       }});
}

void check_candidates(const Reader& r, const YAML::Node& n, PlanConfig& c) {
  const YAML::Node kn = r.require(n, "k", "candidates");
  if (c.max_distance_m > 0.0 && c.max_distance_m <= c.min_distance_m)
    r.fail(n["max_distance_m"], "max_distance_m must exceed min_distance_m (0 = no limit)");
  std::set<std::string> ids;
  for (const auto& s : c.fixed)
    ids.insert(s.id);
  for (const auto& s : c.candidates)
    if (!ids.insert(s.id).second)
      throw InputError(r.file(), s.line, "duplicate pseudolite id '" + s.id + "'");
  const long k = c.optimiser.k;
  if (k < 0 || k > static_cast<long>(c.candidates.size()))
    r.fail(kn, fmt::format("k = {} but there are {} candidate sites (k must be 0..{})", k,
                           c.candidates.size(), c.candidates.size()));
}

}  // namespace plnav::plan
