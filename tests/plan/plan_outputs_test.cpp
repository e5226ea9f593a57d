// run_plan end to end on a small area: plan.json, pl.yaml (loadable by load_pl_config),
// grid.csv, the SVG maps, and the viridis colour map.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/text_file.hpp"
#include "plan_config_same.hpp"
#include "plan_test_util.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/plan/maps.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

TEST(PlanOutputs, SmallPlanWritesConsistentFiles) {
  const std::string text =
      "site:\n"
      "  origin_llh_deg_m: [48.0800, 11.6380, 603.0]\n"
      "  nav_file: " +
      plan_test::nav_path() +
      "\n"
      "  base_enu_m: [-60, 85, 12]\n"
      "area:\n"
      "  grid: {east_m: [-40, 40], north_m: [-30, 30], spacing_m: 10, antenna_height_m: 1.5}\n"
      "time: {start: \"2022-01-01 18:00:00\", duration_s: 3600, step_s: 600}\n"
      "signals:\n"
      "  fixed_pseudolites: [{id: PL01, sat: E51, position_enu_m: [-66, -24, 3], sigma_m: 1.8}]\n"
      "candidates:\n"
      "  k: 2\n"
      "  min_distance_m: 5\n"
      "  sites: [{id: A, position_enu_m: [60, 60, 10]}, {id: B, position_enu_m: [15, -42, 30]}]\n"
      "  polygons:\n"
      "    - {id: roof, vertices_en_m: [[50, -20], [80, -20], [80, 10], [50, 10]], up_m: 12, "
      "spacing_m: 10}\n";
  const PlanConfig c = parse_plan_config(text, "PLAN.yaml", "");
  const PlanRun run = run_plan(c);
  ASSERT_EQ(run.points_enu_m.size(), 9u * 7u);
  EXPECT_EQ(run.geometry.n_samples(), 63u * 7u);
  ASSERT_EQ(run.candidates.size(), 2u + 9u);          // 30 m square roof at 10 m: 3 x 3
  EXPECT_EQ(run.result.method, Method::kExhaustive);  // C(11, 2) = 55
  EXPECT_LT(run.chosen.objective, run.none.objective);
  EXPECT_LE(run.chosen.objective, run.best_single_stats.objective);
  EXPECT_NEAR(run.chosen.objective, run.result.best.objective, 1e-12);

  const auto dir =
      std::filesystem::temp_directory_path() / ("plnav_plan_out_" + std::to_string(::getpid()));
  const auto files = write_plan_outputs(run, dir.string());
  EXPECT_EQ(files.size(), 8u);
  // resolved.yaml: the configuration that ran, parsed back from the written file (the nav file
  // is named absolutely in both).
  plan_test::expect_same(load_plan_config((dir / "resolved.yaml").string()), run.config);

  // pl.yaml: the fixed PL, then the chosen sites, loadable and at the chosen positions.
  const PlConfig pl = load_pl_config((dir / "pl.yaml").string());
  ASSERT_EQ(pl.pseudolites.size(), 3u);
  EXPECT_EQ(pl.pseudolites[0].id, "PL01");
  EXPECT_EQ(pl.pseudolites[0].sat.to_string(), "E51");
  for (size_t i = 0; i < 2; ++i) {
    const SiteSpec& s = run.candidates[size_t(run.result.best.sites[i])];
    EXPECT_EQ(pl.pseudolites[i + 1].id, s.id);
    EXPECT_LT((pl.pseudolites[i + 1].position_ecef_m - s.ecef_m).norm(), 1e-4);  // 4 decimals
    EXPECT_NE(pl.pseudolites[i + 1].sat.to_string(), "E51");
  }

  const auto j = nlohmann::json::parse(test::read_file(dir / "plan.json"));
  EXPECT_EQ(j["method"], "exhaustive");
  EXPECT_EQ(j["optimal"], true);  // every set evaluated
  EXPECT_EQ(j["signals"]["elevation_mask_deg"], 15.0);
  EXPECT_TRUE(j["signals"]["rover_sky_mask"].empty());
  EXPECT_EQ(j["candidates"].size(), 11u);
  EXPECT_NEAR(j["chosen_set"]["objective"].get<double>(), run.chosen.objective, 1e-12);
  EXPECT_NEAR(j["improvement_over_no_new_pl"].get<double>(),
              run.none.objective - run.chosen.objective, 1e-12);
  for (const auto& cj : j["candidates"]) {
    if (cj["chosen"].get<bool>()) {
      EXPECT_GE(cj["loss_if_removed"].get<double>(), 0.0);
    }
  }

  // grid.csv: header + one row per point; the mean of the per-point means is the objective
  // (every point has the same number of epochs).
  std::istringstream csv(test::read_file(dir / "grid.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("e_m,n_m,u_m,lat_deg,lon_deg,h_m,pdop_mean_before,pdop_mean_after", 0), 0u);
  double sum = 0.0;
  size_t rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');)
      f.push_back(x);
    ASSERT_EQ(f.size(), 16u);  // position, PDOP/HDOP/VDOP before/after, shares
    sum += std::stod(f[7]);
    ++rows;
  }
  EXPECT_EQ(rows, 63u);
  EXPECT_NEAR(sum / double(rows), run.chosen.objective, 1e-8);  // 9 digits in the file

  const std::string svg = test::read_file(dir / "map_pdop_after.svg");
  EXPECT_NE(svg.find("class=\"colour-bar\""), std::string::npos);
  EXPECT_NE(svg.find("pdop, mean over epochs (unitless)"), std::string::npos);
  EXPECT_NE(svg.find("class=\"pl-chosen\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"base\""), std::string::npos);
  EXPECT_NE(test::read_file(dir / "map_lt4_before.svg").find("fewer than 4 signals (%)"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

/// Attribute `name` of the first element of `svg` at or after pos.
std::string attribute(const std::string& svg, size_t pos, const std::string& name) {
  const size_t a = svg.find(" " + name + "=\"", pos);
  if (a == std::string::npos) return "";
  const size_t b = a + name.size() + 3;
  return svg.substr(b, svg.find('"', b) - b);
}

// A site label near the right edge ran under the colour bar: every label stays inside the
// plot area (the first rect with a stroke), with 0.6 em per character, wider than the average
// glyph of a sans-serif font.
TEST(PlanMaps, LabelsStayInsideThePlotArea) {
  MapSpec s;
  for (int i = 0; i < 5; ++i)
    s.points_en_m.push_back({10.0 * i, 5.0 * i});
  s.values = {1, 2, 3, 4, 5};
  s.cell_m = 0.0;
  s.v_min = 1.0;
  s.v_max = 5.0;
  s.markers = {{{40.0, 20.0}, "lamp_east_on_the_far_wall", MapMarker::Kind::kChosen},
               {{40.0, -2.0}, "a_long_fixed_site_name", MapMarker::Kind::kFixed},
               {{0.0, 20.0}, "top_left", MapMarker::Kind::kBase},
               {{20.0, 10.0}, "middle", MapMarker::Kind::kChosen}};
  const std::string svg = render_map(s);
  const size_t frame = svg.find("<rect x=");
  ASSERT_NE(frame, std::string::npos);
  const double x0 = std::stod(attribute(svg, frame, "x")),
               y0 = std::stod(attribute(svg, frame, "y"));
  const double x1 = x0 + std::stod(attribute(svg, frame, "width"));
  const double bar = std::stod(attribute(svg, svg.find("class=\"colour-bar\""), "x"));
  ASSERT_LT(x1, bar);
  int labels = 0;
  for (size_t at = svg.find("class=\"marker-label\""); at != std::string::npos;
       at = svg.find("class=\"marker-label\"", at + 1), ++labels) {
    const double x = std::stod(attribute(svg, at, "x")), y = std::stod(attribute(svg, at, "y"));
    const double size = std::stod(attribute(svg, at, "font-size"));
    const size_t open = svg.find('>', at) + 1;
    const double width = 0.6 * size * double(svg.find('<', open) - open);
    const bool end = attribute(svg, at, "text-anchor") == "end";
    EXPECT_LE(end ? x : x + width, x1) << svg.substr(at, 120);
    EXPECT_GE(end ? x - width : x, x0) << svg.substr(at, 120);
    EXPECT_GE(y - size, y0) << svg.substr(at, 120);  // the baseline minus one em
  }
  EXPECT_EQ(labels, 4);
}

// The five-colour viridis palette (#440154, #3b528b, #21918c, #5ec962, #fde725 at 0, 1/4, 1/2,
// 3/4, 1), as matplotlib's table gives it.
TEST(PlanMaps, ViridisMatchesThePublishedTable) {
  const struct {
    double t, r, g, b;
  } anchors[] = {{0.0, 68 / 255.0, 1 / 255.0, 84 / 255.0},
                 {0.25, 59 / 255.0, 82 / 255.0, 139 / 255.0},
                 {0.5, 33 / 255.0, 145 / 255.0, 140 / 255.0},
                 {0.75, 94 / 255.0, 201 / 255.0, 98 / 255.0},
                 {1.0, 253 / 255.0, 231 / 255.0, 37 / 255.0}};
  for (const auto& a : anchors) {
    const auto c = viridis(a.t);
    EXPECT_NEAR(c[0], a.r, 0.02) << a.t;  // the polynomial fit's error
    EXPECT_NEAR(c[1], a.g, 0.02) << a.t;
    EXPECT_NEAR(c[2], a.b, 0.02) << a.t;
  }
  EXPECT_EQ(viridis_hex(-1.0), viridis_hex(0.0));  // clamped
}

}  // namespace
}  // namespace plnav::plan
