// SPP on the real rtklibexplorer walk (u-blox F9P, rover RINEX converted from its UBX with RTKLIB
// convbin; tests/data/rtklibexplorer_gnss_imu/DATA.md "Rover RINEX"): against RTKLIB rnx2rtkp
// epoch by epoch and against the walk's RTK reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/test_data.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

/// RTKLIB's fallback Klobuchar set (rtkcmn.c ionmodel(), ion_default "2004/1/1"), what rnx2rtkp
/// uses for a nav file without ION ALPHA/BETA (DATA.md "Ionosphere coefficients").
const std::vector<double> kRtklibDefaultKlobuchar = {1.118e-08, -7.451e-09, -5.961e-08, 1.192e-07,
                                                     1.167e+05, -2.294e+05, -1.311e+05, 1.049e+06};

struct WalkSpp {
  LsRun run, run_no_models;  // with / without the ionosphere and troposphere models
  /// gnss_1730_sf_ellh.pos (the RTK reference with ellipsoidal heights; DATA.md), all epochs.
  std::vector<PositionMeasurement> reference;
};

const WalkSpp& walk_spp(const std::filesystem::path& dir) {
  static const WalkSpp w = [&] {
    WalkSpp x;
    const RinexObs rover = read_rinex_obs((dir / "gnss_1730.obs").string());
    const NavData nav = read_rinex_nav((dir / "gnss_1730.nav").string());
    const EphemerisStore store(nav);
    LsInputs in;
    in.rover = &rover;
    in.ephemeris = &store;
    in.klobuchar = nav.klobuchar;
    LsRunOptions opt;  // GPS, C1C, 15 deg mask, Klobuchar + Saastamoinen: rnx2rtkp -p 0's set
    opt.klobuchar_override = klobuchar_from_values(kRtklibDefaultKlobuchar);
    x.run = run_least_squares(in, opt);
    opt.models.ionosphere = opt.models.troposphere = false;
    x.run_no_models = run_least_squares(in, opt);
    x.reference = read_positions((dir / "gnss_1730_sf_ellh.pos").string());
    return x;
  }();
  return w;
}

TEST(WalkSpp, EqualsRnx2rtkpEpochByEpoch) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu/walk_0827");
  const WalkSpp& w = walk_spp(dir);
  // 536 epochs; 528 with the 4 GPS satellites that have an ephemeris (G10 G23 G27 G32), 8 with
  // 3 (G23 without C1C at 17:32:15.248-16.998): rnx2rtkp -p 0 solves the same 528.
  ASSERT_EQ(w.run.epochs.size(), 536u);
  long solved = 0;
  for (const auto& e : w.run.epochs) {
    if (!has_position(e.status)) continue;
    ++solved;
    EXPECT_EQ(e.solution.n_sat, 4);
    EXPECT_EQ(e.solution.redundancy, 0);  // exactly determined: no χ² test possible
  }
  EXPECT_EQ(solved, 528);
  // rnx2rtkp 2.4.3 `-p 0 -e` (pos1-frequency=l1, elmask=15, navsys=1, ionoopt=brdc: its default
  // set, tropopt=saas), ECEF m, at three epochs (first, middle, last; its time tag is the receive
  // time minus the receiver clock, .750 for .748). Over all 528 epochs plnav - rnx2rtkp is
  // 0.5 mm mean, 4.6 mm max (DATA.md); 1 cm is RTKLIB's print resolution (0.1 mm) plus that
  // spread, while a missing model (ionosphere 3.5 m, troposphere metres) is 100x more.
  const std::map<double, Eigen::Vector3d> rtklib = {
      {408639.748, {-1276964.1961, -4717226.1267, 4087226.7024}},
      {408689.498, {-1276954.7958, -4717224.8829, 4087226.7436}},
      {408773.498, {-1276963.9977, -4717225.5556, 4087227.2135}}};
  int seen = 0;
  for (const auto& e : w.run.epochs) {
    for (const auto& [tow, p] : rtklib) {
      if (std::abs(e.time.tow_s - tow) > 1e-3) continue;
      ASSERT_TRUE(has_position(e.status)) << tow;
      EXPECT_LT((e.solution.p_ecef_m - p).norm(), 0.01) << tow;
      ++seen;
    }
  }
  EXPECT_EQ(seen, 3);
}

struct RefStats {
  long n = 0;
  double mean3_m = 0.0, max3_m = 0.0, mean2_m = 0.0, max2_m = 0.0, mean_up_m = 0.0;
};

/// ENU errors of the solved epochs against the reference. The reference epochs are tagged .749
/// (the obs .748): matched within 5 ms, no interpolation (walking at <= 1.8 m/s, 1 ms is 2 mm).
RefStats against(const LsRun& run, const std::vector<PositionMeasurement>& reference) {
  RefStats s;
  size_t j = 0;
  for (const auto& e : run.epochs) {
    if (!has_position(e.status)) continue;
    while (j < reference.size() && reference[j].time - e.time < -0.005)
      ++j;
    if (j == reference.size() || std::abs(reference[j].time - e.time) > 0.005) continue;
    const Eigen::Vector3d& ref = reference[j].p_ecef_m;
    const Eigen::Vector3d d = rot_enu_from_ecef(llh_from_ecef(ref)) * (e.solution.p_ecef_m - ref);
    s.mean3_m += d.norm();
    s.mean2_m += d.head<2>().norm();
    s.mean_up_m += d.z();
    s.max3_m = std::max(s.max3_m, d.norm());
    s.max2_m = std::max(s.max2_m, d.head<2>().norm());
    ++s.n;
  }
  if (s.n > 0) {
    s.mean3_m /= s.n;
    s.mean2_m /= s.n;
    s.mean_up_m /= s.n;
  }
  std::printf(
      "[ LS figure ] walk SPP vs RTK: %ld epochs, 3D mean %.3f max %.3f, 2D mean %.3f "
      "max %.3f, up mean %.3f m\n",
      s.n, s.mean3_m, s.max3_m, s.mean2_m, s.max2_m, s.mean_up_m);
  return s;
}

TEST(WalkSpp, AgainstTheRtkReference) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu/walk_0827");
  const WalkSpp& w = walk_spp(dir);
  ASSERT_EQ(w.reference.size(), 536u);
  const RefStats s = against(w.run, w.reference);
  ASSERT_EQ(s.n, 528);
  // Measured 9.00 / 11.89 m (3D mean / max), 8.49 / 10.95 m (2D), up +2.33 m (DATA.md). Four
  // satellites, exactly determined (PDOP 4.7, HDOP 2.4): every range error reaches the position
  // unchecked, and over 134 s the geometry and the range errors barely change, so the error is
  // a bias of metres (east 7.4, north 4.1 m), not noise (std 0.7 m horizontal, 1.9 m up). The
  // inputs are fixed files, so the bounds are the measured figures + 10 % (as the README's).
  EXPECT_LE(s.mean3_m, 9.9);
  EXPECT_LE(s.max3_m, 13.1);
  EXPECT_LE(s.mean2_m, 9.35);
  EXPECT_LE(s.max2_m, 12.1);
  EXPECT_LT(std::abs(s.mean_up_m), 3.5);
  // Without the atmosphere models the ranges are metres too long (Saastamoinen ~2 m at zenith at
  // 1580 m; the fallback ionosphere moves the height by 3.5 m) and the height goes up: measured
  // up +9.9 m, 3D mean 13.0 m. The models must bring the height down by more than 5 m.
  const RefStats none = against(w.run_no_models, w.reference);
  EXPECT_LT(s.mean_up_m, none.mean_up_m - 5.0);
  EXPECT_GT(none.mean3_m, s.mean3_m + 2.0);
}

}  // namespace
}  // namespace plnav
