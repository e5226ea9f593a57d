/// @file models_test.cpp
/// Measurement models: Sagnac, Klobuchar, Saastamoinen, pseudolite range, the predicted
/// satellite pseudorange (forwards and backwards), and the independent check of the whole
/// satellite chain (ephemeris, clock, relativity, TGD, Sagnac, iono, tropo) against RTKLIB.

#include <cmath>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "gnss/ephemeris_test_data.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/range_model.hpp"
#include "plnav/rinex/rinex_nav.hpp"

namespace plnav {
namespace {

const GpsTime kModelsEpoch = GpsTime::from_week_tow(2320, 116400.0);  // 2024-06-24 08:20:00 GPST

/// base.nav header: GPSA / GPSB.
KlobucharCoefficients matrtklib_klobuchar() {
  KlobucharCoefficients k;
  k.alpha = {1.8626E-08, 2.2352E-08, -1.1921E-07, -5.9605E-08};
  k.beta = {1.2902E+05, 1.6384E+05, -1.9661E+05, -2.6214E+05};
  k.valid = true;
  return k;
}

// ---------------------------------------------------------------------------------------
// Independent reference: RTKLIB 2.4.3 (Debian package rtklib), single-point mode, L1 only,
// broadcast ephemeris, Klobuchar, Saastamoinen, GPS only, 10 deg mask:
//   rnx2rtkp -k spp.conf -y 2 -ts 2024/06/24 08:20:00 -te 2024/06/24 08:20:00 -o spp.pos
//            matrtklib_static_mosaic/rover.obs matrtklib_static_mosaic/base.nav   (one line)
// spp.conf: pos1-posmode=single pos1-frequency=l1 pos1-elmask=10 pos1-ionoopt=brdc
//   pos1-tropopt=saas pos1-sateph=brdc pos1-navsys=1 out-solformat=xyz out-solstat=residual
// From spp.pos.stat: $POS (ECEF m), $CLK (receiver clock, ns) and per satellite $SAT
// az, el (deg, 0.1 deg resolution) and the pseudorange residual resp (m) = P - predicted, with
// the predicted range computed by RTKLIB at that position and clock. C1C is copied from
// rover.obs (epoch 2024 06 24 08 20 0.0).
// ---------------------------------------------------------------------------------------
struct RtklibSat {
  const char* sat;
  double c1c_m, az_deg, el_deg, resp_m;
};
constexpr RtklibSat kRtklib[] = {
    {"G05", 20590792.555, 50.2, 67.6, -0.3035},  {"G11", 23573631.604, 158.6, 23.8, -0.3467},
    {"G13", 20102767.198, 8.1, 71.9, -0.0121},   {"G15", 20664819.743, 282.7, 56.6, 0.1076},
    {"G18", 23166110.669, 315.0, 28.8, -0.0990}, {"G20", 21276559.872, 99.1, 50.1, 0.4708},
    {"G24", 23721595.777, 198.6, 21.1, -0.2230}, {"G29", 24109858.185, 250.8, 17.6, 0.3902},
    {"G30", 23408126.844, 49.5, 27.1, -0.0329},
};
const Eigen::Vector3d kRtklibPos(-3817678.4461, 3562837.6535, 3650159.6408);
constexpr double kRtklibClock_ns = 266416.097;

TEST(RangeModel, PseudorangeResidualsMatchRtklib) {
  const EphemerisStore store(test::matrtklib_records());
  const double clock_m = kRtklibClock_ns * 1e-9 * kSpeedOfLight_m_s;
  for (const auto& ref : kRtklib) {
    const SatId sat = *SatId::parse(ref.sat);
    const RangePrediction p = predict_satellite_range(
        store, matrtklib_klobuchar(), sat, kModelsEpoch, kRtklibPos, clock_m, {}, ref.c1c_m);
    ASSERT_TRUE(p) << ref.sat;
    // RTKLIB prints resp to 0.1 mm, position to 0.1 mm and the clock to 1 ps (0.3 mm); its
    // standard atmosphere uses 273.16 K for 0 degC and its Klobuchar the reception time: all
    // below 1 mm. An error in the satellite position along the line of sight, the clock
    // polynomial, the relativistic term (up to ~10 m), TGD (~3 m), Sagnac (~30 m) or a model
    // (m level) would show here. Observed agreement: <= 0.12 mm on all 9; tolerance 1 mm.
    EXPECT_NEAR(ref.c1c_m - p.pseudorange_m, ref.resp_m, 1e-3) << ref.sat;
    // Angles: RTKLIB rounds to 0.1 deg.
    EXPECT_NEAR(p.elevation_rad * kRadToDeg, ref.el_deg, 0.051) << ref.sat;
    EXPECT_NEAR(p.azimuth_rad * kRadToDeg, ref.az_deg, 0.051) << ref.sat;
  }
}

// Galileo E1 (C1C), same command with pos1-navsys=8. RTKLIB chose the I/NAV records of
// matrtklib_galileo_rtklib_records() and, like plnav, BGD(E5b,E1) for E1 single frequency
// (with BGD(E5a,E1) instead, the residuals would differ by 0.07-0.42 m). Galileo clock from
// the third $CLK field.
constexpr RtklibSat kRtklibGalileo[] = {
    {"E04", 24647457.010, 260.5, 49.9, 0.1046},  {"E10", 24070278.579, 292.3, 62.4, 0.2155},
    {"E11", 24654283.565, 314.3, 36.8, -0.2205}, {"E12", 23883495.864, 222.0, 72.0, -0.2200},
    {"E19", 23978187.708, 30.6, 59.5, 0.0431},   {"E33", 26286221.126, 159.9, 26.2, 0.0619},
};
const Eigen::Vector3d kRtklibGalileoPos(-3817680.6565, 3562839.7589, 3650160.2035);
constexpr double kRtklibGalileoClock_ns = 266423.328;

TEST(RangeModel, GalileoPseudorangeResidualsMatchRtklib) {
  const EphemerisStore store(test::matrtklib_galileo_rtklib_records());
  const double clock_m = kRtklibGalileoClock_ns * 1e-9 * kSpeedOfLight_m_s;
  for (const auto& ref : kRtklibGalileo) {
    const SatId sat = *SatId::parse(ref.sat);
    const RangePrediction p = predict_satellite_range(
        store, matrtklib_klobuchar(), sat, kModelsEpoch, kRtklibGalileoPos, clock_m, {}, ref.c1c_m);
    ASSERT_TRUE(p) << ref.sat;
    EXPECT_EQ(p.sat.ephemeris->message, NavMessage::kGalileoInav);
    // Same error budget as for GPS; observed <= 0.1 mm.
    EXPECT_NEAR(ref.c1c_m - p.pseudorange_m, ref.resp_m, 1e-3) << ref.sat;
    EXPECT_NEAR(p.elevation_rad * kRadToDeg, ref.el_deg, 0.051) << ref.sat;
    EXPECT_NEAR(p.azimuth_rad * kRadToDeg, ref.az_deg, 0.051) << ref.sat;
  }
}

TEST(RangeModel, FromRinexFileMatchesRtklib) {
  // The same check through the RINEX reader and the store's own selection (one GPS record per
  // satellite in base.nav, so the choice is RTKLIB's). Over all 301 epochs x 9 satellites the
  // agreement with RTKLIB's residuals was 0.49 mm max, 0.19 mm RMS (GPS) and, with RTKLIB's
  // Galileo rule, 0.36 mm max over 1806 residuals (measured once, not repeated here).
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const NavData nav = read_rinex_nav((dir / "base.nav").string());
  const EphemerisStore store(nav);
  const double clock_m = kRtklibClock_ns * 1e-9 * kSpeedOfLight_m_s;
  for (const auto& ref : kRtklib) {
    const RangePrediction p =
        predict_satellite_range(store, nav.klobuchar, *SatId::parse(ref.sat), kModelsEpoch,
                                kRtklibPos, clock_m, {}, ref.c1c_m);
    ASSERT_TRUE(p) << ref.sat;
    EXPECT_NEAR(ref.c1c_m - p.pseudorange_m, ref.resp_m, 1e-3) << ref.sat;
  }
}

TEST(RangeModel, ForwardAndBackwardTransmitTimesAgree) {
  // Simulate a pseudorange (light-time iteration), then predict it again from that
  // measurement: the transmit time and the range must be the same.
  const EphemerisStore store(test::matrtklib_records());
  const double clock_m = 1234.5;
  RangeModelOptions opt;
  for (const auto& ref : kRtklib) {
    const SatId sat = *SatId::parse(ref.sat);
    const RangePrediction fwd = predict_satellite_range(store, matrtklib_klobuchar(), sat,
                                                        kModelsEpoch, kRtklibPos, clock_m, opt);
    ASSERT_TRUE(fwd);
    // The transmit-time helper sees the pseudorange without the atmosphere only as time;
    // feed it the range without I and T so both sides describe the same physics.
    const double p_vacuum = fwd.pseudorange_m - fwd.iono_m - fwd.tropo_m;
    const RangePrediction bwd = predict_satellite_range(
        store, matrtklib_klobuchar(), sat, kModelsEpoch, kRtklibPos, clock_m, opt, p_vacuum);
    ASSERT_TRUE(bwd);
    // 1e-10 s ~ 0.3 mm of satellite motion; the helper neglects only the L1-vs-carrier
    // group-delay difference (0 here, carrier is L1).
    EXPECT_NEAR(bwd.t_tx - fwd.t_tx, 0.0, 1e-10) << ref.sat;
    EXPECT_NEAR(bwd.pseudorange_m, fwd.pseudorange_m, 1e-3) << ref.sat;
    const auto t_tx = transmit_time_from_pseudorange(store, sat, kModelsEpoch, p_vacuum);
    ASSERT_TRUE(t_tx.has_value());
    EXPECT_NEAR(*t_tx - fwd.t_tx, 0.0, 1e-10);
    // The rotated satellite position reproduces the Sagnac-corrected range.
    EXPECT_NEAR((fwd.tx_ecef_rx_frame_m - kRtklibPos).norm(), fwd.geometric_range_m, 1e-3);
    // Sum of the parts.
    EXPECT_NEAR(fwd.pseudorange_m,
                fwd.geometric_range_m + clock_m - fwd.sat_clock_m + fwd.iono_m + fwd.tropo_m, 1e-6);
  }
}

TEST(RangeModel, FailuresAreReported) {
  const EphemerisStore store(test::matrtklib_records());
  const KlobucharCoefficients k = matrtklib_klobuchar();
  RangePrediction p =
      predict_satellite_range(store, k, *SatId::parse("G02"), kModelsEpoch, kRtklibPos, 0);
  EXPECT_EQ(p.failure, RangeFailure::kEphemeris);
  EXPECT_EQ(p.ephemeris_failure, EphemerisFailure::kNoEphemeris);
  p = predict_satellite_range(store, k, *SatId::parse("G05"), kModelsEpoch + 86400.0, kRtklibPos,
                              0);
  EXPECT_EQ(p.ephemeris_failure, EphemerisFailure::kOutOfValidity);
  p = predict_satellite_range(store, k, *SatId::parse("G05"), kModelsEpoch,
                              Eigen::Vector3d(std::nan(""), 0, 0), 0);
  EXPECT_EQ(p.failure, RangeFailure::kBadInput);
  p = predict_satellite_range(store, k, *SatId::parse("G05"), kModelsEpoch, kRtklibPos, 0, {},
                              1e30);
  EXPECT_EQ(p.failure, RangeFailure::kBadInput);
  p = predict_satellite_range(store, k, *SatId::parse("G05"), GpsTime{2320, INFINITY}, kRtklibPos,
                              0);
  EXPECT_EQ(p.failure, RangeFailure::kBadInput);
  // Earth centre (a least-squares start): a range, no atmosphere.
  p = predict_satellite_range(store, k, *SatId::parse("G05"), kModelsEpoch, Eigen::Vector3d::Zero(),
                              0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p.iono_m, 0.0);
  EXPECT_EQ(p.tropo_m, 0.0);
}

TEST(Sagnac, MagnitudeAndExactRotation) {
  const EphemerisStore store(test::matrtklib_records());
  double max_abs = 0.0;
  for (const auto& ref : kRtklib) {
    const RangePrediction p =
        predict_satellite_range(store, {}, *SatId::parse(ref.sat), kModelsEpoch, kRtklibPos, 0.0);
    // Bound: omega/c |r_s| |r_r| = 7.29e-5 / 3e8 * 26.6e6 * 6.37e6 = 41 m.
    EXPECT_LT(std::abs(p.sagnac_m), 41.5);
    max_abs = std::max(max_abs, std::abs(p.sagnac_m));
    // First-order formula vs the exact frame rotation over the flight time (difference is
    // second order, < 1 mm).
    const Eigen::Vector3d rot =
        rotate_to_reception_frame(p.sat.position_ecef_m, p.geometric_range_m / kSpeedOfLight_m_s);
    const double exact = (rot - kRtklibPos).norm() - (p.sat.position_ecef_m - kRtklibPos).norm();
    EXPECT_NEAR(p.sagnac_m, exact, 1e-3);
  }
  EXPECT_GT(max_abs, 5.0);  // a real geometry has Sagnac terms of several to tens of m
}

TEST(Klobuchar, HandComputedCase) {
  // Base station (35.1347 N, 136.9776 E), G05 at az 50.2, el 67.6 deg, tow 116400 s.
  // By hand (semicircles): psi = 0.0137/(0.37556+0.11) - 0.022 = 0.0062151;
  // phi_i = 0.195193 + psi cos(az) = 0.199171; lambda_i = 0.760987 + psi sin(az)/cos(pi phi_i)
  // = 0.766878; phi_m = phi_i + 0.064 cos(pi (lambda_i - 1.617)) = 0.142136;
  // t = 43200 lambda_i + 116400 mod 86400 = 63129.1 s; F = 1 + 16 (0.53 - 0.37556)^3 = 1.058944;
  // AMP = 1.92235e-8 s, PER = 147582.7 s, x = 2 pi (t - 50400)/PER = 0.541929;
  // T = F (5e-9 + AMP (1 - x^2/2 + x^4/24)) = 2.27353e-8 s = 6.8159 m.
  const Llh rx{35.134707705, 136.977577939, 104.853};
  const double d = klobuchar_delay_m(matrtklib_klobuchar(), rx, 67.6 * kDegToRad, 50.2 * kDegToRad,
                                     kModelsEpoch);
  EXPECT_NEAR(d, 6.8159, 1e-3);
  // Night (x beyond +-1.57): only the 5 ns floor times the obliquity F.
  const double night = klobuchar_delay_m(matrtklib_klobuchar(), rx, kPi / 2, 0.0,
                                         GpsTime::from_week_tow(2320, 86400.0 + 15 * 3600.0));
  const double f_zenith = 1.0 + 16.0 * std::pow(0.53 - 0.5, 3);
  EXPECT_NEAR(night, f_zenith * 5e-9 * kSpeedOfLight_m_s, 1e-6);
  // Other carriers scale with (f1/f)^2: L2 gets 1.6469 times L1.
  EXPECT_NEAR(iono_scale_to(kFreqL2_Hz), 1.646944, 1e-6);
  // Invalid coefficients or below the horizon: no delay.
  EXPECT_EQ(klobuchar_delay_m({}, rx, 1.0, 0.0, kModelsEpoch), 0.0);
  EXPECT_EQ(klobuchar_delay_m(matrtklib_klobuchar(), rx, -0.01, 0.0, kModelsEpoch), 0.0);
}

TEST(Saastamoinen, ZenithDelayAndMapping) {
  // Sea level, 45 deg: hydrostatic = 0.0022768 * 1013.25 / (1 - 0.00266 cos 90deg) = 2.30697 m.
  const ZenithDelay z = saastamoinen_zenith(standard_atmosphere(0.0), 45.0 * kDegToRad, 0.0);
  EXPECT_NEAR(z.hydrostatic_m, 0.0022768 * 1013.25, 1e-9);
  EXPECT_NEAR(z.hydrostatic_m, 2.307, 0.001);
  // Wet, 15 degC, 70 %: e = 0.7 * 6.108 exp((17.15*288.15-4684)/(288.15-38.45)) = 12.00 hPa,
  // 0.002277 (1255/288.15 + 0.05) e = 0.1204 m.
  EXPECT_NEAR(z.wet_m, 0.1204, 5e-4);
  const Llh sea{45.0, 10.0, 0.0};
  const double zenith = saastamoinen_delay_m(sea, kPi / 2);
  EXPECT_NEAR(zenith, z.total_m(), 1e-9);
  EXPECT_NEAR(saastamoinen_delay_m(sea, 30.0 * kDegToRad), 2.0 * zenith, 1e-9);  // 1/sin(30)=2
  // Pressure falls by ~12 % per km: delay at 1 km is ~0.88 of sea level.
  EXPECT_NEAR(saastamoinen_delay_m({45.0, 10.0, 1000.0}, kPi / 2) / zenith, 0.88, 0.02);
  EXPECT_EQ(saastamoinen_delay_m(sea, 0.0), 0.0);
  EXPECT_EQ(saastamoinen_delay_m(sea, -0.1), 0.0);
  EXPECT_EQ(saastamoinen_delay_m({45.0, 10.0, 20000.0}, 1.0), 0.0);
}

TEST(Pseudolite, RangeBelowHorizonWithShortPathTroposphere) {
  // Receiver at the Munich parking lot, PL 80 m north and 3 m lower (below the horizon).
  const Llh rx_llh{48.08, 11.64, 560.0};
  const Eigen::Vector3d rx = ecef_from_llh(rx_llh);
  const EnuFrame enu(rx);
  const Eigen::Vector3d pl = enu.ecef_from_enu({0.0, 80.0, -3.0});
  const double dist = std::hypot(80.0, 3.0);
  const PseudolitePrediction p = predict_pseudolite_range(pl, rx, 10.0, 4.0, true);
  EXPECT_LT(p.elevation_rad, 0.0);
  EXPECT_NEAR(p.elevation_rad, std::atan2(-3.0, 80.0), 1e-4);  // curvature: 80 m / 6371 km
  EXPECT_LT(std::abs(p.geometric_range_m - dist), 1e-3);       // Sagnac < 1 mm at 80 m
  // N_s at ~558 m from the standard atmosphere: about 300-330 N-units.
  const double ns = surface_refractivity(standard_atmosphere(558.5));
  EXPECT_GT(ns, 290.0);
  EXPECT_LT(ns, 330.0);
  EXPECT_NEAR(p.tropo_m, ns * 1e-6 * p.geometric_range_m, 1e-9);
  EXPECT_NEAR(p.pseudorange_m, p.geometric_range_m + 10.0 - 4.0 + p.tropo_m, 1e-9);
  const PseudolitePrediction dry = predict_pseudolite_range(pl, rx, 10.0, 4.0, false);
  EXPECT_EQ(dry.tropo_m, 0.0);
  EXPECT_NEAR((p.los_ecef - (pl - rx).normalized()).norm(), 0.0, 1e-12);
}

TEST(Atmosphere, SeaLevelRefractivity) {
  // Smith-Weintraub with 1013.25 hPa, 288.15 K, e = 12.0 hPa: 272.9 + 53.9 = 326.8 N-units.
  EXPECT_NEAR(surface_refractivity(standard_atmosphere(0.0)), 326.8, 0.5);
  // Dry air alone: 77.6 * 1013.25 / 288.15 = 272.87.
  EXPECT_NEAR(surface_refractivity(standard_atmosphere(0.0, 0.0)), 272.87, 0.01);
}

}  // namespace
}  // namespace plnav
