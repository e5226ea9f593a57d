// Issue 7, bad geometry: a few exactly determined epochs (4 clustered satellites, PDOP in the
// tens, one of them 3 m off) inside an open-sky drive. Their LS fixes are tens of metres off and
// pull the loosely coupled batch; the tightly coupled batch on the same signals must stay within
// 1.5x its own error without those epochs. Synthetic drive (exact trajectory, MEMS IMU errors,
// fixed transmitters, white 0.5 m pseudorange noise): the truth is known.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "fgo/sim_drive.hpp"
#include "plnav/fgo/tight.hpp"
#include "plnav/gnss/least_squares.hpp"

namespace plnav {
namespace {

using Eigen::Vector3d;
using fgo::test::kLever;

struct Case {
  std::vector<Vector3d> open, cluster;  // 8 satellites; 4 within ~20 deg of each other
  Vector3d base;
};

Case make_case(const Llh& origin) {
  Case c;
  const Vector3d o = ecef_from_llh(origin);
  const Eigen::Matrix3d R = rot_enu_from_ecef(origin).transpose();
  c.base = o + R * Vector3d(40.0, -25.0, 1.5);
  auto sat = [&](double el_deg, double az_deg) -> Vector3d {
    const double e = el_deg * kDegToRad, a = az_deg * kDegToRad;
    return o +
           R * Vector3d(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)) * 2.0e7;
  };
  const double el[8] = {75, 50, 35, 20, 60, 28, 42, 15},
               az[8] = {0, 70, 140, 200, 250, 300, 20, 110};
  for (int i = 0; i < 8; ++i)
    c.open.push_back(sat(el[i], az[i]));
  c.cluster = {sat(30, 80), sat(68, 110), sat(45, 155), sat(18, 122)};
  return c;
}

double error_m(const std::vector<fgo::NavState>& states, const Trajectory& traj) {
  double s = 0;
  for (const fgo::NavState& x : states)
    s += (fgo::antenna_position(x, kLever) -
          fgo::antenna_position(fgo::test::truth_state(traj, x.t_s), kLever))
             .norm();
  return s / states.size();
}

TEST(TightCoupling, ExactlyDeterminedBadFixesDoNotPullTc) {
  const Trajectory traj = fgo::test::make_drive(80.0);
  const double t0 = traj.start_time_s();
  ImuErrorModel m = ImuErrorModel::automotive();
  m.seed = 3;
  const std::vector<ImuSample> imu = simulate_imu(traj, m, t0, traj.end_time_s()).samples;
  const Case c = make_case({48.08, 11.64, 520.0});
  std::mt19937 gen(11);
  std::normal_distribution<double> nd(0.0, 0.5);
  auto bad = [](int k) { return k >= 40 && k < 46; };
  std::vector<GnssEpoch> with, without;
  std::vector<fgo::PositionFix> fixes_with, fixes_without;
  double max_bad_fix_m = 0.0, max_pdop = 0.0;
  for (int k = 0; k <= 80; ++k) {
    const double t = t0 + k;
    const Vector3d p_ant = fgo::antenna_position(fgo::test::truth_state(traj, t), kLever);
    GnssEpoch e;
    e.t_s = t;
    std::vector<LsMeasurement> rows;
    const std::vector<Vector3d>& sats = bad(k) ? c.cluster : c.open;
    for (size_t i = 0; i < sats.size(); ++i) {
      PseudorangeRow p;
      p.tx_ecef_m = sats[i];
      p.constant_m = -(sats[i] - c.base).norm();
      p.observed_m = (sats[i] - p_ant).norm() + p.constant_m + 100.0 + 0.5 * k + nd(gen) +
                     (bad(k) && i == 0 ? 3.0 : 0.0);  // one ranging error of 3 m
      p.sigma_m = 0.5;
      e.pseudoranges.push_back(p);
      LsMeasurement r;
      r.tx_ecef_m = p.tx_ecef_m;
      r.observed_m = p.observed_m;
      r.correction_m = p.constant_m;
      r.sigma_m = p.sigma_m;
      rows.push_back(r);
    }
    LsOptions lo;
    lo.initial_ecef_m = c.base;
    lo.chi2_mode = Chi2Mode::kOff;
    const LsSolution s = solve_least_squares(rows, lo);
    ASSERT_TRUE(has_position(s.status)) << k << " " << to_string(s.status);
    const fgo::PositionFix f{t, s.p_ecef_m, s.position_covariance()};
    e.has_fix = true;
    e.fix_p_ant_ecef_m = s.p_ecef_m;
    with.push_back(e);
    fixes_with.push_back(f);
    if (bad(k)) {
      max_bad_fix_m = std::max(max_bad_fix_m, (s.p_ecef_m - p_ant).norm());
      max_pdop = std::max(max_pdop, s.dop.pdop);
      e.pseudoranges.clear();  // without: an IMU-only node there
      e.has_fix = false;
    } else {
      fixes_without.push_back(f);
    }
    without.push_back(e);
  }
  fgo::FgoOptions opt = fgo::test::automotive_options();
  const fgo::NavState init = fgo::test::truth_state(traj, t0);
  fgo::TightOptions tight;
  // The synthetic noise is white with the sigma the factors are given: no inflation for
  // time-correlated multipath (pseudorange_sigma_scale is for that).
  tight.pseudorange_sigma_scale = 1.0;
  const double lc_with = error_m(fgo::run_batch(imu, fixes_with, init, opt).states, traj);
  const double lc_without = error_m(fgo::run_batch(imu, fixes_without, init, opt).states, traj);
  const double tc_with =
      error_m(fgo::run_batch_tight(imu, with, init, opt, tight).smoother.states, traj);
  const double tc_without =
      error_m(fgo::run_batch_tight(imu, without, init, opt, tight).smoother.states, traj);
  std::printf(
      "6 exactly determined epochs (PDOP up to %.0f, LS up to %.0f m off): mean 3D "
      "error LC %.2f m (without them %.2f), TC %.2f m (without them %.2f)\n",
      max_pdop, max_bad_fix_m, lc_with, lc_without, tc_with, tc_without);
  ASSERT_GT(max_pdop, 10.0);       // the case: PDOP in the tens ...
  ASSERT_GT(max_bad_fix_m, 20.0);  // ... and fixes tens of metres off
  EXPECT_LE(tc_with, 1.5 * tc_without);
}

}  // namespace
}  // namespace plnav
