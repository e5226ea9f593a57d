#pragma once
// Field-by-field comparison of two PlanConfigs (the parse-back tests of the resolved plan
// configuration): every field a PLAN.yaml key sets, exactly. Not compared: the file name and
// the line numbers of keys, which differ between a file and its printed copy by design.
#include <gtest/gtest.h>

#include "plnav/plan/config.hpp"

namespace plan_test {

inline void expect_same_site(const plnav::plan::SiteSpec& a, const plnav::plan::SiteSpec& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.ecef_m, b.ecef_m) << a.id;
  EXPECT_EQ(a.enu_m, b.enu_m) << a.id;
  EXPECT_EQ(a.sigma_m, b.sigma_m) << a.id;
  ASSERT_EQ(a.sat.has_value(), b.sat.has_value()) << a.id;
  if (a.sat) {
    EXPECT_EQ(a.sat->to_string(), b.sat->to_string());
  }
  EXPECT_EQ(a.position_key, b.position_key) << a.id;
  EXPECT_EQ(a.position_given, b.position_given) << a.id;
}

inline void expect_same_sites(const std::vector<plnav::plan::SiteSpec>& a,
                              const std::vector<plnav::plan::SiteSpec>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    expect_same_site(a[i], b[i]);
}

inline void expect_same(const plnav::plan::PlanConfig& a, const plnav::plan::PlanConfig& b) {
  using namespace plnav::plan;
  EXPECT_EQ(a.nav_file, b.nav_file);
  EXPECT_EQ(a.origin.lat_deg, b.origin.lat_deg);
  EXPECT_EQ(a.origin.lon_deg, b.origin.lon_deg);
  EXPECT_EQ(a.origin.h_m, b.origin.h_m);
  EXPECT_EQ(a.origin_ecef_m, b.origin_ecef_m);
  ASSERT_EQ(a.base_enu_m.has_value(), b.base_enu_m.has_value());
  if (a.base_enu_m) {
    EXPECT_EQ(*a.base_enu_m, *b.base_enu_m);
  }
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.east_min_m, b.east_min_m);
  EXPECT_EQ(a.east_max_m, b.east_max_m);
  EXPECT_EQ(a.north_min_m, b.north_min_m);
  EXPECT_EQ(a.north_max_m, b.north_max_m);
  EXPECT_EQ(a.spacing_m, b.spacing_m);
  EXPECT_EQ(a.antenna_height_m, b.antenna_height_m);
  EXPECT_EQ(a.points_enu_m, b.points_enu_m);
  EXPECT_EQ(a.trajectory_file, b.trajectory_file);
  EXPECT_EQ(a.use_file_times, b.use_file_times);
  EXPECT_EQ(a.start.week, b.start.week);
  EXPECT_EQ(a.start.tow_s, b.start.tow_s);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.step_s, b.step_s);
  const GeometryOptions &ga = a.geometry, &gb = b.geometry;
  EXPECT_EQ(ga.max_gps, gb.max_gps);
  EXPECT_EQ(ga.elev_mask_rad, gb.elev_mask_rad);
  EXPECT_EQ(ga.weighted, gb.weighted);
  EXPECT_EQ(ga.sat_sigma_a_m, gb.sat_sigma_a_m);
  EXPECT_EQ(ga.sat_sigma_b_m, gb.sat_sigma_b_m);
  ASSERT_EQ(ga.rover_sky.size(), gb.rover_sky.size());
  for (size_t i = 0; i < ga.rover_sky.size(); ++i) {
    EXPECT_EQ(ga.rover_sky[i].az_from_rad, gb.rover_sky[i].az_from_rad);
    EXPECT_EQ(ga.rover_sky[i].az_to_rad, gb.rover_sky[i].az_to_rad);
    EXPECT_EQ(ga.rover_sky[i].elevation_rad, gb.rover_sky[i].elevation_rad);
  }
  EXPECT_EQ(a.pl_sigma_m, b.pl_sigma_m);
  expect_same_sites(a.fixed, b.fixed);
  expect_same_sites(a.candidates, b.candidates);
  expect_same_sites(a.candidate_sites, b.candidate_sites);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (size_t i = 0; i < a.segments.size(); ++i) {
    const SegmentSpec &x = a.segments[i], &y = b.segments[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.from_enu_m, y.from_enu_m);
    EXPECT_EQ(x.to_enu_m, y.to_enu_m);
    EXPECT_EQ(x.spacing_m, y.spacing_m);
    EXPECT_EQ(x.sigma_m, y.sigma_m);
  }
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (size_t i = 0; i < a.polygons.size(); ++i) {
    const PolygonSpec &x = a.polygons[i], &y = b.polygons[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.vertices_en_m, y.vertices_en_m);
    EXPECT_EQ(x.up_m, y.up_m);
    EXPECT_EQ(x.spacing_m, y.spacing_m);
    EXPECT_EQ(x.sigma_m, y.sigma_m);
  }
  EXPECT_EQ(a.min_distance_m, b.min_distance_m);
  EXPECT_EQ(a.max_distance_m, b.max_distance_m);
  EXPECT_EQ(a.objective.metric, b.objective.metric);
  EXPECT_EQ(a.objective.statistic, b.objective.statistic);
  EXPECT_EQ(a.objective.unsolvable_value, b.objective.unsolvable_value);
  const OptimiserOptions &oa = a.optimiser, &ob = b.optimiser;
  EXPECT_EQ(oa.k, ob.k);
  EXPECT_EQ(oa.method, ob.method);
  EXPECT_EQ(oa.exhaustive_max_combinations, ob.exhaustive_max_combinations);
  EXPECT_EQ(oa.max_swap_passes, ob.max_swap_passes);
  EXPECT_EQ(oa.restarts, ob.restarts);
  EXPECT_EQ(a.threads, b.threads);
}

}  // namespace plan_test
