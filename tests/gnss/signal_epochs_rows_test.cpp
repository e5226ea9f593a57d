// signal_epochs() on hand-made LS rows: the undifferenced mapping of each row kind (GPS, Galileo
// with a system bias, a PL with and without a clock state) and its counted skips, with every
// number given here (the simulated-data checks are tests/exp/signal_epochs_test.cpp).
#include <cmath>

#include <gtest/gtest.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/gnss/signal_epochs.hpp"

namespace plnav {
namespace {

LsMeasurement row(GnssSystem sys, int prn, double doppler_hz, double sigma_m) {
  LsMeasurement m;
  m.id = SatId{sys, prn};
  m.tx_ecef_m = Eigen::Vector3d(2.0e7, 1.0e7 + prn, 1.0e7);
  m.observed_m = 2.2e7 + prn;
  m.correction_m = -150.0 + prn;  // −c·dt_sat + c·TGD + I + T
  m.doppler_rover_hz = doppler_hz;
  m.wavelength_m = kSpeedOfLight_m_s / kFreqL1_Hz;
  m.tx_vel_ecef_m_s = Eigen::Vector3d(1000.0, -2000.0, 3000.0);
  m.sat_clock_drift_m_s = 0.25;
  m.resolved_sigma_m = sigma_m;
  return m;
}

struct Case {
  PlConfig pl;
  LsRun run;
  LsInputs in;
  LsRunOptions opt;
  Case() {
    PseudoliteConfig p;
    p.id = "PL07";
    p.sat = SatId{GnssSystem::kGalileo, 57};
    p.line = 12;
    pl.path = "site/pl.yaml";
    pl.pseudolites.push_back(p);
    opt.keep_rows = true;
    in.pl_config = &pl;
    LsEpochResult e;
    e.time = GpsTime::from_seconds(1.0e9);
    e.status = LsEpochStatus::kOk;
    e.solution.p_ecef_m = Eigen::Vector3d(4.0e6, 8.0e5, 4.8e6);
    e.rows.push_back(row(GnssSystem::kGps, 5, -1200.0, 0.4));
    LsMeasurement gal = row(GnssSystem::kGalileo, 11, 300.0, 0.6);
    gal.clock_group = 2 + static_cast<int>(GnssSystem::kGalileo);
    e.rows.push_back(gal);
    LsMeasurement plr = row(GnssSystem::kGalileo, 57, 5.0, 1.7);
    plr.kind = TransmitterKind::kPseudolite;
    plr.pl = &pl.pseudolites[0];
    plr.tx_vel_ecef_m_s.setZero();
    plr.sat_clock_drift_m_s = 0.0;
    plr.tropo_per_m = 3e-4;
    plr.tropo_at_linearisation_m = 0.012;
    e.rows.push_back(plr);
    e.rows.push_back(row(GnssSystem::kGps, 9, std::nan(""), 0.5));    // no Doppler
    e.rows.push_back(row(GnssSystem::kGps, 12, 10.0, std::nan("")));  // no weight yet
    LsMeasurement glo = row(GnssSystem::kGps, 14, 10.0, 0.5);
    glo.wavelength_m = std::nan("");  // a band without a known carrier
    e.rows.push_back(glo);
    e.rover_epoch = 0;
    run.epochs.push_back(e);
  }
};

TEST(SignalEpochRows, UndifferencedRowKinds) {
  const Case c;
  SignalRowCounts cnt;
  SignalRowOptions o;
  o.doppler_sigma_m_s = 0.3;
  const std::vector<GnssEpoch> ep = signal_epochs(c.run, c.in, c.opt, o, &cnt);
  ASSERT_EQ(ep.size(), 1u);
  const GnssEpoch& e = ep[0];
  EXPECT_TRUE(e.undifferenced);
  EXPECT_TRUE(e.has_fix);
  ASSERT_EQ(e.pseudoranges.size(), 5u);  // G12 without a weight left out
  const PseudorangeRow& g = e.pseudoranges[0];
  EXPECT_EQ(g.signal, "G05");
  EXPECT_EQ(g.bias, RowBias::kNone);
  EXPECT_EQ(g.observed_m, 2.2e7 + 5);
  EXPECT_EQ(g.constant_m, -145.0);
  EXPECT_EQ(g.sigma_m, 0.4);  // the LS weight, no √2
  const PseudorangeRow& gal = e.pseudoranges[1];
  EXPECT_EQ(gal.bias, RowBias::kSystem);
  EXPECT_EQ(gal.bias_name, "E");
  const PseudorangeRow& pl = e.pseudoranges[2];
  EXPECT_EQ(pl.signal, "PL07");
  EXPECT_TRUE(pl.pseudolite);
  EXPECT_EQ(pl.bias, RowBias::kPlClock);
  EXPECT_EQ(pl.bias_name, "PL07");
  EXPECT_DOUBLE_EQ(pl.constant_m, -150.0 + 57 - 0.012);  // troposphere re-evaluated by range
  EXPECT_DOUBLE_EQ(pl.range_scale, 1.0003);
  // Range rates: G05, E11 (G09 without Doppler, G14 without wavelength counted; PL07 has a clock
  // state, and its oscillator offset no state: its range rate is left out and counted).
  ASSERT_EQ(e.range_rates.size(), 2u);
  const double lambda = kSpeedOfLight_m_s / kFreqL1_Hz;
  EXPECT_DOUBLE_EQ(e.range_rates[0].observed_m_s, -lambda * -1200.0);
  EXPECT_EQ(e.range_rates[0].constant_m_s, 0.25);  // c·(satellite clock drift)
  EXPECT_EQ(e.range_rates[0].sigma_m_s, 0.3);
  EXPECT_EQ(e.range_rates[0].tx_vel_m_s, Eigen::Vector3d(1000.0, -2000.0, 3000.0));
  EXPECT_EQ(cnt.skipped.at("doppler_pl_clock_drift_unknown"), 1);
  EXPECT_EQ(cnt.skipped.at("no_elevation"), 1);
  EXPECT_EQ(cnt.skipped.at("doppler_missing"), 1);
  EXPECT_EQ(cnt.skipped.at("doppler_no_wavelength"), 1);
  EXPECT_EQ(cnt.pseudoranges, 5);
  EXPECT_EQ(cnt.range_rates, 2);
}

TEST(SignalEpochRows, KnownPlClockNeedsClockBiasInPlYaml) {
  Case c;
  SignalRowOptions o;
  o.estimate_pl_clock = false;
  try {
    (void)signal_epochs(c.run, c.in, c.opt, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("site/pl.yaml:12"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PL07"), std::string::npos) << e.what();
  }
  c.pl.pseudolites[0].clock_bias_given = true;  // synchronised: its clock is in correction_m
  const std::vector<GnssEpoch> ep = signal_epochs(c.run, c.in, c.opt, o);
  EXPECT_EQ(ep[0].pseudoranges[2].bias, RowBias::kNone);
  // A synchronised PL keeps its range rate (PL: no velocity, no clock-drift constant).
  ASSERT_EQ(ep[0].range_rates.size(), 3u);
  EXPECT_EQ(ep[0].range_rates[2].constant_m_s, 0.0);
  EXPECT_TRUE(ep[0].range_rates[2].tx_vel_m_s.isZero());
  // The rows must have been kept.
  c.opt.keep_rows = false;
  EXPECT_THROW((void)signal_epochs(c.run, c.in, c.opt, o), InputError);
}

}  // namespace
}  // namespace plnav
