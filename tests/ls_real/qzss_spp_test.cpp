// QZSS broadcast orbits and clocks against the surveyed MatRTKLIB rover: at rover_position.txt
// the pseudorange residuals of the QZSS satellites, after the receiver clock from the GPS
// satellites' residuals and QZSS's own inter-system bias, are metres like GPS's. A wrong time
// scale (QZSST = GPST; 18 leap seconds would move a satellite by tens of km), a wrong toe, week
// or misread orbit or clock field would be off by kilometres or more.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "ls_real_common.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/median.hpp"
#include "plnav/gnss/ephemeris.hpp"

namespace plnav {
namespace {

/// Residual v = P - (|r_sat - r_truth| + model terms: -c dt_sv + TGD + I + T) of a kept LS row.
double qz_residual_m(const LsMeasurement& r, const Eigen::Vector3d& truth) {
  return r.observed_m - (r.tx_ecef_m - truth).norm() - r.correction_m;
}

TEST(QzssSpp, ResidualsAtTheSurveyedRoverAreMetresLikeGps) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::MosaicPair& m = test::mosaic_pair(dir);
  const EphemerisStore store(m.nav);
  LsInputs in;
  in.rover = &m.rover;
  in.ephemeris = &store;
  in.klobuchar = m.nav.klobuchar;
  LsRunOptions opt;
  opt.selection.systems = "GJ";
  opt.keep_rows = true;
  // No elevation mask in the LS, so that J02 (6.5° in these 5 minutes) gives rows too: its
  // record is one of the three of the file. The statistics below apply the 15° mask themselves.
  opt.selection.elev_mask_rad = 0.0;
  const LsRun run = run_least_squares(in, opt);
  ASSERT_EQ(run.epochs.size(), 301u);
  const double mask_rad = 15.0 * kDegToRad;
  // Per epoch the receiver clock is the median of the residuals of the GPS satellites above 15°.
  std::vector<double> gps_high_dev_m, gps_low_dev_m;  // low: 5°..15°
  std::map<int, std::vector<double>> qzs_dev_m;       // prn -> deviations from the GPS clock
  std::map<int, double> qzs_elev_rad;
  long epochs_with_qzss_bias = 0;
  for (const LsEpochResult& ep : run.epochs) {
    std::vector<double> gps;
    for (const LsMeasurement& r : ep.rows)
      if (r.id.sys == GnssSystem::kGps && r.elevation_rad >= mask_rad)
        gps.push_back(qz_residual_m(r, m.rover_truth));
    ASSERT_GE(gps.size(), 5u);
    const double clock_m = mean_of_two_median(gps);
    for (const LsMeasurement& r : ep.rows) {
      const double dev_m = qz_residual_m(r, m.rover_truth) - clock_m;
      if (r.id.sys == GnssSystem::kGps) {
        if (r.elevation_rad >= mask_rad) gps_high_dev_m.push_back(dev_m);
        if (r.elevation_rad >= 5.0 * kDegToRad && r.elevation_rad < mask_rad)
          gps_low_dev_m.push_back(dev_m);
      } else if (r.id.sys == GnssSystem::kQzss) {
        EXPECT_EQ(r.clock_group, 2 + static_cast<int>(GnssSystem::kQzss));  // own ISB unknown
        qzs_dev_m[r.id.prn].push_back(dev_m);
        qzs_elev_rad[r.id.prn] = r.elevation_rad;
      }
    }
    const auto& g = ep.solution.bias_groups;
    epochs_with_qzss_bias += std::find(g.begin(), g.end(), 6) != g.end();
  }
  EXPECT_EQ(epochs_with_qzss_bias, 301);  // the LS solves QZSS's own bias in every epoch
  // The 3 QZSS satellites of the file in every epoch: J02 low, J03 and J07 high.
  ASSERT_EQ(qzs_dev_m.size(), 3u);
  for (int prn : {2, 3, 7})
    ASSERT_EQ(qzs_dev_m[prn].size(), 301u) << prn;
  ASSERT_LT(qzs_elev_rad[2], mask_rad);
  ASSERT_GE(qzs_elev_rad[3], mask_rad);
  ASSERT_GE(qzs_elev_rad[7], mask_rad);
  const auto max_abs = [](const std::vector<double>& v, double offset) {
    double out = 0.0;
    for (double x : v)
      out = std::max(out, std::abs(x - offset));
    return out;
  };
  // QZSS's inter-system bias: the mean deviation of the two high satellites. QZSST is aligned
  // with GPST, so it is only the receiver's QZSS-GPS hardware delay difference.
  double isb_m = 0.0;
  for (int prn : {3, 7})
    for (double v : qzs_dev_m[prn])
      isb_m += v / (2.0 * 301.0);
  const double gps_high_max_m = max_abs(gps_high_dev_m, 0.0);
  const double gps_low_max_m = max_abs(gps_low_dev_m, 0.0);
  const double qzs_high_max_m =
      std::max(max_abs(qzs_dev_m[3], isb_m), max_abs(qzs_dev_m[7], isb_m));
  const double j02_max_m = max_abs(qzs_dev_m[2], isb_m);
  std::printf(
      "GPS deviations from the clock: max %.2f m above 15°, %.2f m at 5-15°; QZSS ISB "
      "%.2f m; max |dev - ISB| J03/J07 %.2f m, J02 (%.1f°) %.2f m\n",
      gps_high_max_m, gps_low_max_m, isb_m, qzs_high_max_m, qzs_elev_rad[2] / kDegToRad, j02_max_m);
  // Measured: GPS above 15° within 3.35 m (Klobuchar's residual ionosphere, multipath, code
  // noise), GPS at 5-15° (G14, 6-7°) 4.9 m; ISB -0.58 m; J03/J07 0.90 m; J02 6.4 m. Bounds: the
  // high QZSS satellites within 5 m (the GPS 3.35 m with 50 % margin), J02 within 10 m (the
  // low-elevation GPS 4.9 m doubled: at 6.5° the ionosphere's obliquity factor is ~2.6 and
  // multipath grows; G22 at 3° is off by 13 m), |ISB| < 2 m (a receiver's inter-system hardware
  // bias; a time-scale error of 1 µs would be 300 m).
  ASSERT_LT(gps_high_max_m, 5.0);  // the reference itself is sound
  EXPECT_LT(std::abs(isb_m), 2.0);
  EXPECT_LT(qzs_high_max_m, 5.0);
  EXPECT_LT(j02_max_m, 10.0);
}

}  // namespace
}  // namespace plnav
