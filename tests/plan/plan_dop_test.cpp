// The planner's DOP: a hand-computed case and the incremental kernels against dop_from_geometry.
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "plan_test_util.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/plan/evaluator.hpp"
#include "plnav/plan/geometry.hpp"

namespace plnav::plan {
namespace {

// Receiver on the equator at longitude 0, height 0: ENU east = +y, north = +z, up = +x (ECEF),
// so every line of sight below is exact in floating point.
const Eigen::Vector3d kP(kWgs84A_m, 0.0, 0.0);

SkyEpoch hand_sky() {
  SkyEpoch e;
  const auto sat = [&](int prn, const Eigen::Vector3d& dir) {
    const Eigen::Vector3d x = kP + 2.0e7 * dir;
    e.sats.push_back({SatId{GnssSystem::kGps, prn}, x, x});
  };
  sat(1, {1, 0, 0});   // zenith
  sat(2, {0, 1, 0});   // east, on the horizon
  sat(3, {0, -1, 0});  // west
  sat(4, {0, 0, 1});   // north
  return e;
}

GeometryOptions hand_options() {
  GeometryOptions o;
  o.max_gps = 4;
  o.elev_mask_rad = -5.0 * kDegToRad;  // the horizon satellites are used
  return o;
}

// By hand, ENU rows g = [-u_e, -u_n, -u_u, 1]: zenith (0,0,-1,1), east (-1,0,0,1), west
// (1,0,0,1), north (0,-1,0,1). N = G^T G: Nee = 2; the (n, u, c) block [[1,0,-1],[0,1,-1],
// [-1,-1,4]] with inverse 1/2 [[3,1,1],[1,3,1],[1,1,1]]. Q: ee 1/2, nn 3/2, uu 3/2, cc 1/2:
// PDOP sqrt(3.5), HDOP sqrt(2), VDOP sqrt(1.5), GDOP 2.
// Plus a pseudolite 50 m south on the horizon, row (0,1,0,1): Nnn = 2, Nnc = 0, the (u, c)
// block [[1,-1],[-1,5]] with inverse 1/4 [[5,1],[1,1]]: Q ee 1/2, nn 1/2, uu 5/4, cc 1/4:
// PDOP 1.5, HDOP 1, VDOP sqrt(1.25), GDOP sqrt(2.5).
TEST(PlanDop, HandComputedFourSatellitesAndOnePseudolite) {
  const std::vector<SkyEpoch> sky = {hand_sky()};
  const std::vector<Transmitter> pl = {{"PL", kP + Eigen::Vector3d(0, 0, -50.0), 0.5}};
  const Geometry g = build_geometry({kP}, sky, false, {}, hand_options(), 1);
  ASSERT_EQ(g.n_samples(), 1u);
  EXPECT_EQ(g.base[0].n_signals, 4);
  const double tol = 1e-12;  // exact rows; only the 4x4 inverse rounds
  const struct {
    Metric m;
    double without, with;
  } cases[] = {{Metric::kPdop, std::sqrt(3.5), 1.5},
               {Metric::kHdop, std::sqrt(2.0), 1.0},
               {Metric::kVdop, std::sqrt(1.5), std::sqrt(1.25)},
               {Metric::kGdop, 2.0, std::sqrt(2.5)}};
  for (const auto& c : cases) {
    Objective obj;
    obj.metric = c.m;
    const Evaluator ev(g, pl, obj, hand_options(), 1);
    EXPECT_NEAR(ev.stats(g.base).objective, c.without, tol) << to_string(c.m);
    EXPECT_NEAR(ev.objective_with_each(g.base, {0})[0], c.with, tol) << to_string(c.m);
    EXPECT_NEAR(ev.stats(ev.with(g.base, {0})).objective, c.with, tol) << to_string(c.m);
  }
  // The same pseudolite as a fixed one goes into the base state.
  const Geometry gf = build_geometry({kP}, sky, false, pl, hand_options(), 1);
  const Evaluator evf(gf, {}, Objective{}, hand_options(), 1);
  EXPECT_NEAR(evf.stats(gf.base).objective, 1.5, tol);
  EXPECT_EQ(gf.base[0].n_signals, 5);
}

TEST(PlanDop, FewerThanFourSignalsIsPenalisedAndCounted) {
  SkyEpoch e = hand_sky();
  e.sats.pop_back();  // 3 satellites
  const std::vector<Transmitter> pl = {{"PL", kP + Eigen::Vector3d(0, 0, -50.0), 0.5}};
  const Geometry g = build_geometry({kP}, {e}, false, {}, hand_options(), 1);
  Objective obj;
  obj.unsolvable_value = 42.0;
  const Evaluator ev(g, pl, obj, hand_options(), 1);
  const SetStats s = ev.stats(g.base);
  EXPECT_EQ(s.objective, 42.0);
  EXPECT_EQ(s.lt4_share, 1.0);
  EXPECT_EQ(s.unsolvable_share, 1.0);
  // The pseudolite makes it solvable: zenith, east, west, south. N: ee 2, nn 1, uu 1, cc 4,
  // nc 1, uc -1; the same structure as the hand case above with the sign of n flipped: PDOP
  // sqrt(3.5).
  EXPECT_NEAR(ev.objective_with_each(g.base, {0})[0], std::sqrt(3.5), 1e-12);
  EXPECT_EQ(ev.stats(ev.with(g.base, {0})).lt4_share, 0.0);
}

// The incremental kernels (Sherman-Morrison from the base Q, the sky predicted once at the
// origin) against plnav's LS path per sample (satellites predicted at the point itself,
// dop_from_geometry) on the real sky of the default example.
TEST(PlanDop, IncrementalDopMatchesDopFromGeometryOnTheRealSky) {
  const EphemerisStore store(read_rinex_nav(plan_test::nav_path()));
  const EnuFrame f(ecef_from_llh(plan_test::origin()));
  std::vector<Eigen::Vector3d> pts;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      pts.push_back(f.ecef_from_enu({60.0 * i, 60.0 * j, 1.5}));
  std::vector<SkyEpoch> sky;
  const GpsTime t0 = GpsTime::from_calendar({2022, 1, 1, 18, 0, 0.0});
  for (int k = 0; k < 4; ++k)
    sky.push_back(sky_from_ephemeris(store, t0 + 900.0 * k, f.origin_ecef_m()));
  GeometryOptions opt;
  opt.max_gps = 4;
  opt.elev_mask_rad = 10.0 * kDegToRad;
  const std::vector<Transmitter> fixed = {{"F", f.ecef_from_enu({-66, -24, 3}), 0.5}};
  std::vector<Transmitter> cands;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-200.0, 200.0), h(2.0, 40.0);
  for (int c = 0; c < 3; ++c)
    cands.push_back({fmt::format("C{}", c), f.ecef_from_enu({u(rng), u(rng), h(rng)}), 0.5});
  const Geometry g = build_geometry(pts, sky, false, fixed, opt, 2);
  for (Metric m : {Metric::kPdop, Metric::kHdop, Metric::kVdop, Metric::kGdop}) {
    Objective obj;
    obj.metric = m;
    const Evaluator ev(g, cands, obj, opt, 2);
    const std::vector<double> fast = ev.sample_metric(ev.with(g.base, {0, 2}));
    for (size_t p = 0; p < pts.size(); ++p) {
      for (size_t e = 0; e < sky.size(); ++e) {
        const Dop d = plan_test::reference_dop(
            plan_test::satellite_rows(store, sky[e].time, pts[p], 4, opt.elev_mask_rad), pts[p],
            {fixed[0].ecef_m, cands[0].ecef_m, cands[2].ecef_m});
        const double ref = m == Metric::kPdop   ? d.pdop
                           : m == Metric::kHdop ? d.hdop
                           : m == Metric::kVdop ? d.vdop
                                                : d.gdop;
        // The sky predicted at the origin instead of each point moves a satellite by < 1 cm
        // over 170 m (a light-time change of ~0.5 us): 1e-9 of the DOP; allow 1e-7.
        EXPECT_NEAR(fast[p * sky.size() + e], ref, 1e-7 * ref) << to_string(m) << " p" << p;
      }
    }
  }
}

}  // namespace
}  // namespace plnav::plan
