// The undifferenced TC rows (plnav/gnss/signal_epochs.hpp) on the real rtklibexplorer walk (u-blox
// F9P rover, 4 Hz, real Doppler): at the RTK reference positions and velocities (RTKLIB .pos,
// Q = 1/2, cm-level, with ellipsoidal heights: gnss_1730_sf_ellh.pos, DATA.md; the 5 cm lever
// arm is below what is checked) the
// pseudorange residuals observed − constant − |tx − p| of one epoch must share one receiver clock,
// the range-rate residuals one clock drift, and the clock must move by that drift from epoch to
// epoch. And a u-blox 1 ms clock jump injected into the rover is found once and repaired.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/clock_jump_inject.hpp"
#include "common/test_data.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/core/median.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/signal_epochs.hpp"
#include "plnav/io/trajectory.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

/// The walk's undifferenced rows (RTKLIB's default Klobuchar set: the nav file has none).
std::vector<GnssEpoch> walk_rows(const RinexObs& rover, const NavData& nav, SignalRowCounts* cnt) {
  const EphemerisStore eph(nav);
  LsInputs in;
  in.rover = &rover;
  in.ephemeris = &eph;
  in.klobuchar = nav.klobuchar;
  LsRunOptions lo;
  lo.keep_rows = true;
  lo.klobuchar_override = parse_klobuchar(
      "0.1118E-07,-0.7451E-08,-0.5961E-07,0.1192E-06,"
      "0.1167E+06,-0.2294E+06,-0.1311E+06,0.1049E+07",
      "RTKLIB default");
  const LsRun ls = run_least_squares(in, lo);
  SignalRowOptions so;
  so.doppler_sigma_m_s = 0.1;
  return signal_epochs(ls, in, lo, so, cnt);
}

TEST(WalkUndifferencedRows, OneClockAndOneDriftAtTheRtkReference) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  const fs::path w = dir / "walk_0827";
  const RinexObs rover = read_rinex_obs((w / "gnss_1730.obs").string());
  const NavData nav = read_rinex_nav((w / "gnss_1730.nav").string());
  SignalRowCounts cnt;
  const std::vector<GnssEpoch> ep = walk_rows(rover, nav, &cnt);
  const std::vector<TrajectoryPoint> ref = read_trajectory((w / "gnss_1730_sf_ellh.pos").string());
  ASSERT_TRUE(ref.front().has_velocity);
  ASSERT_GT(ref.size(), 400u);
  std::vector<double> spreads, rate_spreads, clock_steps;
  double prev_t = 0.0, prev_clock = 0.0, prev_drift = 0.0;
  bool have_prev = false;
  size_t j = 0;
  std::map<std::string, double> per_signal;
  std::map<std::string, long> per_signal_n;
  for (const GnssEpoch& e : ep) {
    ASSERT_TRUE(e.undifferenced);
    while (j < ref.size() && ref[j].time.seconds() < e.t_s - 0.005)
      ++j;
    if (j == ref.size() || std::abs(ref[j].time.seconds() - e.t_s) > 0.005) {
      have_prev = false;
      continue;
    }
    if (e.pseudoranges.size() < 4 || e.range_rates.size() < 4) continue;
    const TrajectoryPoint& r = ref[j];
    std::vector<double> res, rate;
    for (const PseudorangeRow& p : e.pseudoranges)
      res.push_back(p.observed_m - p.constant_m -
                    p.range_scale * (p.tx_ecef_m - r.p_ecef_m).norm());
    for (const RangeRateRow& q : e.range_rates) {
      const Eigen::Vector3d u = (q.tx_ecef_m - r.p_ecef_m).normalized();
      rate.push_back(q.observed_m_s - (u.dot(q.tx_vel_m_s - r.v_ecef_m_s) - q.constant_m_s));
    }
    const double clock = upper_median(res), drift = upper_median(rate);
    for (size_t i = 0; i < res.size(); ++i) {
      per_signal[e.pseudoranges[i].signal] += res[i] - clock;
      ++per_signal_n[e.pseudoranges[i].signal];
    }
    double s = 0.0, sr = 0.0;
    for (double x : res)
      s = std::max(s, std::abs(x - clock));
    for (double x : rate)
      sr = std::max(sr, std::abs(x - drift));
    spreads.push_back(s);
    rate_spreads.push_back(sr);
    if (have_prev && e.t_s - prev_t < 0.3)  // consecutive 4 Hz epochs
      clock_steps.push_back(
          std::abs((clock - prev_clock) - 0.5 * (drift + prev_drift) * (e.t_s - prev_t)));
    prev_t = e.t_s;
    prev_clock = clock;
    prev_drift = drift;
    have_prev = true;
  }
  ASSERT_GT(spreads.size(), 400u);
  for (const auto& [sig, sum] : per_signal)
    std::cout << fmt::format("  {}: mean residual − epoch clock {:.2f} m over {} epochs\n", sig,
                             sum / double(per_signal_n[sig]), per_signal_n[sig]);
  std::cout << fmt::format(
      "walk UD rows at the RTK reference, {} epochs ({} pseudoranges, {} range rates, {} clock "
      "jumps): pseudorange |res − clock| median {:.2f} m, 95% {:.2f} m, max {:.2f} m; range "
      "rate |res − drift| median {:.3f} m/s, 95% {:.3f}, max {:.3f}; clock step − drift·dt "
      "median {:.3f} m, 95% {:.3f} m, max {:.3f} m\n",
      spreads.size(), cnt.pseudoranges, cnt.range_rates, cnt.clock_jumps.size(),
      upper_median(spreads), quantile(spreads, 0.95), quantile(spreads, 1.0),
      upper_median(rate_spreads), quantile(rate_spreads, 0.95), quantile(rate_spreads, 1.0),
      upper_median(clock_steps), quantile(clock_steps, 0.95), quantile(clock_steps, 1.0));
  // Measured (4 GPS satellites, F9P walking, broadcast orbits and clocks, RTKLIB's default
  // Klobuchar of 2004 in a 2025 solar-maximum sky): pseudorange 95% 10.4 m, set by G23 sitting
  // 9.6 m and G10 4.7 m below the median over the whole walk (G27 +3.1 m: per-satellite
  // ionosphere-model and broadcast errors, the SPP bias of examples/walk/README.md); range rate
  // 95% 0.57 m/s (walking multipath); clock step 95% 0.08 m per 0.25 s. A model error in the
  // rows (the sign of c·dt_sat, TGD, a missing Sagnac rotation: tens of m to km; the satellite
  // clock drift or velocity: m/s) exceeds each bound.
  EXPECT_LT(quantile(spreads, 0.95), 12.0);
  EXPECT_LT(quantile(rate_spreads, 0.95), 1.0);
  EXPECT_LT(quantile(clock_steps, 0.95), 1.0);
  EXPECT_TRUE(cnt.clock_jumps.empty()) << describe_clock_jumps(cnt.clock_jumps);
}

// u-blox receivers keep their clock within a window by 1 ms steps of code and phase (not of the
// Doppler): on the absolute clock of the undifferenced rows the detector finds the one injected
// and the repaired rows equal the clean ones (docs/fgo.md "Clock jumps").
TEST(WalkUndifferencedRows, InjectedClockJumpFoundOnceAndRepaired) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  const fs::path w = dir / "walk_0827";
  RinexObs rover = read_rinex_obs((w / "gnss_1730.obs").string());
  const NavData nav = read_rinex_nav((w / "gnss_1730.nav").string());
  SignalRowCounts clean_cnt, jump_cnt;
  const std::vector<GnssEpoch> clean = walk_rows(rover, nav, &clean_cnt);
  const GpsTime at = rover.epochs[rover.epochs.size() / 2].time;
  ASSERT_GT(test::inject_clock_jump(rover, at, 1), 0);
  const std::vector<GnssEpoch> jumped = walk_rows(rover, nav, &jump_cnt);
  EXPECT_TRUE(clean_cnt.clock_jumps.empty()) << describe_clock_jumps(clean_cnt.clock_jumps);
  ASSERT_EQ(jump_cnt.clock_jumps.size(), 1u) << describe_clock_jumps(jump_cnt.clock_jumps);
  EXPECT_NEAR(jump_cnt.clock_jumps[0].t_s, at.seconds(), 1e-3);
  EXPECT_EQ(jump_cnt.clock_jumps[0].step_ms, 1);
  ASSERT_EQ(clean.size(), jumped.size());
  long compared = 0, flagged = 0;
  for (size_t k = 0; k < clean.size(); ++k) {
    flagged += jumped[k].clock_jump_repaired ? 1 : 0;
    ASSERT_EQ(clean[k].pseudoranges.size(), jumped[k].pseudoranges.size()) << k;
    // Repaired: the clean pseudoranges (sums of ~2e7 m and 3e5 m steps: < 1 um of rounding).
    for (size_t i = 0; i < clean[k].pseudoranges.size(); ++i, ++compared)
      EXPECT_NEAR(jumped[k].pseudoranges[i].observed_m, clean[k].pseudoranges[i].observed_m, 1e-6)
          << k << " " << clean[k].pseudoranges[i].signal;
    // The Doppler does not jump: the range rates are untouched.
    ASSERT_EQ(clean[k].range_rates.size(), jumped[k].range_rates.size()) << k;
    for (size_t i = 0; i < clean[k].range_rates.size(); ++i)
      EXPECT_EQ(jumped[k].range_rates[i].observed_m_s, clean[k].range_rates[i].observed_m_s);
  }
  EXPECT_EQ(flagged, 1);
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace plnav
