// PLAN.yaml signals.rover_sky_mask: the simulator's azimuth sectors of obstruction applied to
// the satellites of every DOP sample. Checked against the reference path (satellites predicted
// at the point, hidden by a condition written out here, selection by select_signals(), DOP by
// dop_from_geometry()).
#include <cmath>

#include <gtest/gtest.h>

#include "plan_test_util.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/plan/config.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

constexpr double kDeg = kDegToRad;

std::string plan_text(const std::string& signals_extra) {
  return "site:\n"
         "  origin_llh_deg_m: [48.0800, 11.6380, 603.0]\n"
         "  nav_file: " +
         plan_test::nav_path() +
         "\n"
         "area:\n"
         "  grid: {east_m: [-40, 40], north_m: [-30, 30], spacing_m: 20, antenna_height_m: 1.5}\n"
         "time: {start: \"2022-01-01 17:30:00\", duration_s: 7200, step_s: 600}\n"
         "signals:\n"
         "  max_gps: 4\n"
         "  elevation_mask_deg: 15\n"
         "  fixed_pseudolites:\n"
         "    - {id: PL01, position_enu_m: [-66, -24, 3]}\n"
         "    - {id: PL02, position_enu_m: [15, -42, 30]}\n" +
         signals_extra +
         "candidates:\n"
         "  k: 0\n"
         "  sites: [{id: A, position_enu_m: [60, 60, 10]}]\n";
}

// A wall north (300 .. 60 deg, wrapping through north) hiding everything below 40 deg and a
// building east (90 .. 180 deg) hiding everything up to the zenith.
const char* kMask =
    "  rover_sky_mask:\n"
    "    - {az_from_deg: 300, az_to_deg: 60, elevation_deg: 40}\n"
    "    - {az_from_deg: 90, az_to_deg: 180, elevation_deg: 90}\n";

bool hidden_by_the_mask(double az, double el) {
  const double a = az / kDeg, e = el / kDeg;
  return ((a >= 300.0 || a < 60.0) && e < 40.0) || (a >= 90.0 && a < 180.0);
}

TEST(PlanSkyMask, ReadFromThePlanFile) {
  const PlanConfig c = parse_plan_config(plan_text(kMask), "PLAN.yaml", "");
  ASSERT_EQ(c.geometry.rover_sky.size(), 2u);
  EXPECT_DOUBLE_EQ(c.geometry.rover_sky[0].az_from_rad, 300 * kDeg);
  EXPECT_DOUBLE_EQ(c.geometry.rover_sky[0].az_to_rad, 60 * kDeg);
  EXPECT_DOUBLE_EQ(c.geometry.rover_sky[1].elevation_rad, 90 * kDeg);
}

TEST(PlanSkyMask, SatellitesBehindTheMaskLeaveTheDop) {
  const PlanRun open = run_plan(parse_plan_config(plan_text(""), "PLAN.yaml", ""));
  const PlanRun masked = run_plan(parse_plan_config(plan_text(kMask), "PLAN.yaml", ""));
  const EphemerisStore store(read_rinex_nav(plan_test::nav_path()));
  const EnuFrame f(ecef_from_llh(plan_test::origin()));
  const std::vector<Eigen::Vector3d> pls = {f.ecef_from_enu({-66, -24, 3}),
                                            f.ecef_from_enu({15, -42, 30})};
  const std::vector<Transmitter> none;
  const std::vector<double> pdop =
      Evaluator(masked.geometry, none, masked.config.objective, masked.config.geometry, 1)
          .sample_metric(masked.geometry.base);
  const std::vector<double> pdop_open =
      Evaluator(open.geometry, none, open.config.objective, open.config.geometry, 1)
          .sample_metric(open.geometry.base);
  ASSERT_EQ(pdop.size(), masked.geometry.n_samples());
  size_t changed = 0, fewer_sats = 0;
  for (size_t p = 0; p < masked.geometry.n_points(); ++p) {
    const Eigen::Vector3d x = masked.geometry.points_ecef_m[p];
    for (size_t s = masked.geometry.point_begin[p]; s < masked.geometry.point_begin[p + 1]; ++s) {
      const GpsTime t = masked.epochs[masked.geometry.sample_epoch[s]];
      const auto rows = plan_test::satellite_rows(store, t, x, 4, 15 * kDeg, hidden_by_the_mask);
      EXPECT_EQ(masked.geometry.sample_n_sats[s], rows.size()) << s;
      const Dop d = plan_test::reference_dop(rows, x, pls);
      ASSERT_TRUE(d.valid()) << s;  // two PLs keep every sample solvable here
      // The kernels agree with dop_from_geometry to ~1e-9 (PlanDop); the sky is predicted once
      // at the origin, 50 m away, which moves a DOP by ~1e-9 too.
      EXPECT_NEAR(pdop[s], d.pdop, 1e-7 * d.pdop) << s;
      if (std::abs(pdop[s] - pdop_open[s]) > 1e-6 * pdop_open[s]) ++changed;
      if (masked.geometry.sample_n_sats[s] < open.geometry.sample_n_sats[s]) ++fewer_sats;
    }
  }
  // The mask matters: most samples change their satellites and PDOP, and some keep fewer than
  // 4 (measured: PDOP changed at 220 and fewer satellites at 20 of the 260 samples).
  std::printf("sky mask: PDOP changed at %zu, fewer satellites at %zu of %zu samples\n", changed,
              fewer_sats, masked.geometry.n_samples());
  EXPECT_GT(fewer_sats, 0u);
  EXPECT_GT(changed, masked.geometry.n_samples() / 2);
  EXPECT_GT(masked.none.mean, open.none.mean);
}

TEST(PlanSkyMask, BadSectorsNameTheLine) {
  const auto expect = [](const std::string& sector, const std::string& what) {
    const std::string text = plan_text("  rover_sky_mask:\n    - " + sector + "\n");
    try {
      (void)parse_plan_config(text, "PLAN.yaml", "");
      ADD_FAILURE() << "no error for " << sector;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 14) << e.what();  // the sector's line
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect("{az_from_deg: 0, az_to_deg: 361, elevation_deg: 30}", "[0, 360]");
  expect("{az_from_deg: 90, az_to_deg: 90, elevation_deg: 30}", "empty sector");
  expect("{az_from_deg: 0, az_to_deg: 90, elevation_deg: 91}", "[-90, 90]");
  expect("{az_from_deg: 0, az_to_deg: 90, height_deg: 30}", "unknown key");
}

}  // namespace
}  // namespace plnav::plan
