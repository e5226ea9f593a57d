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
  LsRun run;
  std::vector<PositionMeasurement> reference;  // gnss_1730_sf.pos, all epochs (Q 1 and 2)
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
    x.reference = read_positions((dir / "gnss_1730_sf.pos").string());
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

TEST(WalkSpp, AgainstTheRtkReference) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu/walk_0827");
  const WalkSpp& w = walk_spp(dir);
  ASSERT_EQ(w.reference.size(), 536u);
  // The reference epochs are tagged .749 (the obs .748): match within 5 ms, no interpolation
  // (walking at <= 1.8 m/s, 1 ms is 2 mm).
  double sum3 = 0.0, max3 = 0.0, sum2 = 0.0, max2 = 0.0, sum_up = 0.0;
  long n = 0;
  size_t j = 0;
  for (const auto& e : w.run.epochs) {
    if (!has_position(e.status)) continue;
    while (j < w.reference.size() && w.reference[j].time - e.time < -0.005)
      ++j;
    if (j == w.reference.size() || std::abs(w.reference[j].time - e.time) > 0.005) continue;
    const Eigen::Vector3d& ref = w.reference[j].p_ecef_m;
    const Eigen::Vector3d d_enu =
        rot_enu_from_ecef(llh_from_ecef(ref)) * (e.solution.p_ecef_m - ref);
    const double e3 = d_enu.norm(), e2 = d_enu.head<2>().norm();
    sum3 += e3;
    sum2 += e2;
    sum_up += d_enu.z();
    max3 = std::max(max3, e3);
    max2 = std::max(max2, e2);
    ++n;
  }
  ASSERT_EQ(n, 528);
  const double mean3 = sum3 / n, mean2 = sum2 / n, mean_up = sum_up / n;
  std::printf(
      "[ LS figure ] walk SPP vs RTK: 3D mean %.3f max %.3f, 2D mean %.3f max %.3f, "
      "up mean %.3f m\n",
      mean3, max3, mean2, max2, mean_up);
  // Measured 20.88 / 28.24 m (3D mean / max), 8.49 / 10.95 m (2D), up -19.06 m (DATA.md). Four
  // satellites, exactly determined (PDOP 4.7, VDOP 4.0): every range error reaches the position
  // unchecked, and the 2004 fallback Klobuchar set is not this day's ionosphere, so the error is
  // a bias of metres (mostly down), not noise. The inputs are fixed files, so the bounds are the
  // measured figures + 10 % (as the README's figures), and the vertical bias must stay
  // negative and larger than 10 m: a wrong sign of a model or a lost correction moves it by
  // metres.
  EXPECT_LE(mean3, 23.0);
  EXPECT_LE(max3, 31.1);
  EXPECT_LE(mean2, 9.35);
  EXPECT_LE(max2, 12.1);
  EXPECT_LT(mean_up, -10.0);
  EXPECT_GT(mean_up, -21.0);
}

}  // namespace
}  // namespace plnav
