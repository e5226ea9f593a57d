// The undifferenced TC rows (plnav/gnss/signal_epochs.hpp) on the real rtklibexplorer walk (u-blox
// F9P rover, 4 Hz, real Doppler): at the RTK reference positions and velocities (RTKLIB
// gnss_1730_sf.pos, Q = 1/2, cm-level; the 5 cm lever arm is below what is checked) the
// pseudorange residuals observed − constant − |tx − p| of one epoch must share one receiver clock,
// the range-rate residuals one clock drift, and the clock must move by that drift from epoch to
// epoch. Needs the walk's raw GNSS (gnss_1730.obs / gnss_1730.nav: `convbin -r ubx -v 3.04 -od
// -os` of gnss_1730.ubx) in the data folder; skipped while those files are absent.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/core/gps_time.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/signal_epochs.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

struct RefPoint {
  double t_s = 0.0;
  Eigen::Vector3d p_ecef_m, v_ecef_m_s;
};

/// RTKLIB .pos with velocities: GPST date time, lat lon h, Q, ns, 6 sigmas, age, ratio, vn ve vu.
std::vector<RefPoint> read_pos(const fs::path& path) {
  std::vector<RefPoint> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream is(line);
    CalendarTime c;
    char sep = 0;
    std::string date, time;
    double q = 0, skip = 0, vn = 0, ve = 0, vu = 0;
    Llh l;
    is >> date >> time >> l.lat_deg >> l.lon_deg >> l.h_m >> q;
    for (int i = 0; i < 9; ++i)
      is >> skip;
    is >> vn >> ve >> vu;
    if (!is || q > 2) continue;
    std::istringstream ds(date), ts(time);
    ds >> c.year >> sep >> c.month >> sep >> c.day;
    ts >> c.hour >> sep >> c.minute >> sep >> c.second;
    RefPoint r;
    r.t_s = GpsTime::from_calendar(c).seconds();
    r.p_ecef_m = ecef_from_llh(l);
    r.v_ecef_m_s = rot_enu_from_ecef(l).transpose() * Eigen::Vector3d(ve, vn, vu);
    out.push_back(r);
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

TEST(WalkUndifferencedRows, OneClockAndOneDriftAtTheRtkReference) {
  PLNAV_DATA_OR_SKIP(dir, "rtklibexplorer_gnss_imu");
  const fs::path w = dir / "walk_0827";
  if (!fs::exists(w / "gnss_1730.obs") || !fs::exists(w / "gnss_1730.nav"))
    GTEST_SKIP() << "the walk's raw GNSS (gnss_1730.obs, gnss_1730.nav) is not in " << w;
  const RinexObs rover = read_rinex_obs((w / "gnss_1730.obs").string());
  const NavData nav = read_rinex_nav((w / "gnss_1730.nav").string());
  const EphemerisStore eph(nav);
  LsInputs in;
  in.rover = &rover;
  in.ephemeris = &eph;
  in.klobuchar = nav.klobuchar;
  LsRunOptions lo;
  lo.keep_rows = true;
  // The nav file has no ION ALPHA/BETA: RTKLIB's default Klobuchar set (rtkcmn.c ion_default).
  lo.klobuchar_override = parse_klobuchar(
      "0.1118E-07,-0.7451E-08,-0.5961E-07,0.1192E-06,"
      "0.1167E+06,-0.2294E+06,-0.1311E+06,0.1049E+07",
      "RTKLIB default");
  const LsRun ls = run_least_squares(in, lo);
  SignalRowOptions so;
  so.doppler_sigma_m_s = 0.1;
  SignalRowCounts cnt;
  const std::vector<GnssEpoch> ep = signal_epochs(ls, in, lo, so, &cnt);
  const std::vector<RefPoint> ref = read_pos(w / "gnss_1730_sf.pos");
  ASSERT_GT(ref.size(), 400u);
  std::vector<double> spreads, rate_spreads, clock_steps;
  double prev_t = 0.0, prev_clock = 0.0, prev_drift = 0.0;
  bool have_prev = false;
  size_t j = 0;
  std::map<std::string, double> per_signal;
  std::map<std::string, long> per_signal_n;
  for (const GnssEpoch& e : ep) {
    ASSERT_TRUE(e.undifferenced);
    while (j < ref.size() && ref[j].t_s < e.t_s - 0.005)
      ++j;
    if (j == ref.size() || std::abs(ref[j].t_s - e.t_s) > 0.005) {
      have_prev = false;
      continue;
    }
    if (e.pseudoranges.size() < 4 || e.range_rates.size() < 4) continue;
    const RefPoint& r = ref[j];
    std::vector<double> res, rate;
    for (const PseudorangeRow& p : e.pseudoranges)
      res.push_back(p.observed_m - p.constant_m -
                    p.range_scale * (p.tx_ecef_m - r.p_ecef_m).norm());
    for (const RangeRateRow& q : e.range_rates) {
      const Eigen::Vector3d u = (q.tx_ecef_m - r.p_ecef_m).normalized();
      rate.push_back(q.observed_m_s - (u.dot(q.tx_vel_m_s - r.v_ecef_m_s) - q.constant_m_s));
    }
    const double clock = median(res), drift = median(rate);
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
      spreads.size(), cnt.pseudoranges, cnt.range_rates, cnt.clock_jumps.size(), median(spreads),
      quantile(spreads, 0.95), quantile(spreads, 1.0), median(rate_spreads),
      quantile(rate_spreads, 0.95), quantile(rate_spreads, 1.0), median(clock_steps),
      quantile(clock_steps, 0.95), quantile(clock_steps, 1.0));
  // Measured (4 GPS satellites, F9P walking, broadcast orbits and clocks, RTKLIB's default
  // Klobuchar): pseudorange 95% 8.7 m, set by G23 sitting 8 m below the others over the whole
  // walk (G10 −0.1, G27 −0.4, G32 +3.1 m: broadcast orbit/clock and ionosphere-model errors of
  // one satellite); range rate 95% 0.56 m/s (walking multipath); clock step 95% 0.43 m per
  // 0.25 s. A model error in the rows (the sign of c·dt_sat, TGD, a missing Sagnac rotation:
  // tens of m to km; the satellite clock drift or velocity: m/s) exceeds each bound.
  EXPECT_LT(quantile(spreads, 0.95), 12.0);
  EXPECT_LT(quantile(rate_spreads, 0.95), 1.0);
  EXPECT_LT(quantile(clock_steps, 0.95), 1.0);
  EXPECT_TRUE(cnt.clock_jumps.empty()) << describe_clock_jumps(cnt.clock_jumps);
}

}  // namespace
}  // namespace plnav
