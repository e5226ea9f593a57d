// Carrier phase in the tightly coupled batch with GNSS epochs beyond the IMU span (docs/fgo.md
// "Carrier phase", review finding 6): the arcs are built from the epochs a node observes only,
// so a satellite seen only after the IMU ends adds no ambiguity without a residual (which
// failed the ambiguity covariance and with it the integer fix of the whole run). Independent
// truth: the exact trajectory, known integer SD ambiguities plus a non-integer receiver
// phase-bias difference, known relative clock.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "plnav/core/error.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using Eigen::Vector3d;
using test::kLever;

constexpr double kTpsLambdaL1_m = 299792458.0 / 1575.42e6;
constexpr double kTpsCodeSigma_m = 0.4, kTpsPhaseSigma_m = 0.005;

struct TpsData {
  std::vector<GnssEpoch> epochs;
  std::map<std::string, double> n_cyc;  ///< Arc -> its SD ambiguity as observed (cycles).
};

/// n epochs at 1 Hz from t0 of 7 satellites (8 from epoch `late_from` on: G08 rises); epochs
/// past the trajectory's end see the antenna where the trajectory ends.
TpsData tps_make(const Trajectory& traj, int n, int late_from) {
  const test::TcSky sky;  // its 8 satellites; the pseudolites are not used here
  const Vector3d& base = sky.base;
  std::mt19937 gen(5);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> ni(-50000, 50000);
  const double bias_cyc = 0.37;  // receivers' phase-bias difference: not an integer
  TpsData d;
  const double t0 = traj.start_time_s();
  for (int k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t_s = t0 + k;
    const double t_truth = std::min(e.t_s, traj.end_time_s());
    const Vector3d p_ant = antenna_position(test::truth_state(traj, t_truth), kLever);
    for (int i = 0; i < (k >= late_from ? 8 : 7); ++i) {
      const Vector3d& tx = sky.tx[size_t(i)];
      const std::string id = "G0" + std::to_string(i + 1);
      PseudorangeRow p;
      p.signal = id;
      p.tx_ecef_m = tx;
      p.constant_m = -(tx - base).norm();
      const double rho = (tx - p_ant).norm() + p.constant_m + 120.0 + 0.8 * k;
      p.observed_m = rho + kTpsCodeSigma_m * nd(gen);
      p.sigma_m = kTpsCodeSigma_m;
      e.pseudoranges.push_back(p);
      PhaseRow r;
      r.signal = id;
      r.arc = id + "/1/1";
      r.tx_ecef_m = tx;
      r.constant_m = p.constant_m;
      r.wavelength_m = kTpsLambdaL1_m;
      r.sigma_m = kTpsPhaseSigma_m;
      r.elevation_rad = sky.el_rad[size_t(i)];
      if (!d.n_cyc.count(r.arc)) d.n_cyc[r.arc] = ni(gen) + bias_cyc;
      r.observed_m = rho + kTpsLambdaL1_m * d.n_cyc[r.arc] + kTpsPhaseSigma_m * nd(gen);
      e.phases.push_back(r);
    }
    e.has_fix = true;  // an LS-like start: metres off
    e.fix_p_ant_ecef_m = p_ant + Vector3d(nd(gen), nd(gen), nd(gen));
    d.epochs.push_back(e);
  }
  return d;
}

TEST(TcPhaseSpan, AnArcSeenOnlyAfterTheImuEndsDoesNotDisableTheFix) {
  const Trajectory traj = test::make_drive(60.0);
  const double t0 = traj.start_time_s();
  const std::vector<ImuSample> imu = exact_imu_samples(traj, t0, traj.end_time_s(), 100.0);
  // 61 epochs in the IMU span and 6 after it; G08 is tracked from epoch 62 on, after the IMU.
  const TpsData d = tps_make(traj, 67, 62);
  TightOptions tight;
  tight.carrier_phase = true;
  const TightResult r = run_batch_tight(imu, d.epochs, test::truth_state(traj, t0),
                                        test::automotive_options(), tight);
  // The 7 arcs of the span; G08's arc has no node, so no ambiguity.
  EXPECT_EQ(r.phase_arcs, 7);
  for (const std::string& name : r.phase_arc_names)
    EXPECT_NE(name, "G08/1/1");
  ASSERT_TRUE(r.ambiguity.accepted) << r.ambiguity.reason;
  EXPECT_EQ(r.ambiguity.double_differences, 6);
  EXPECT_EQ(r.ambiguity.fixed, 6);
  // The fixed DDs are the true integers (a DD of the truth is an integer: the bias cancels).
  for (size_t i = 0; i < r.phase_arc_names.size(); ++i) {
    const int p = r.arc_partner[i];
    if (p < 0 || !r.arc_fixed[i]) continue;
    const double truth =
        d.n_cyc.at(r.phase_arc_names[i]) - d.n_cyc.at(r.phase_arc_names[size_t(p)]);
    EXPECT_NEAR(r.arc_ambiguity_cyc[i] - r.arc_ambiguity_cyc[size_t(p)], truth, 0.01)
        << r.phase_arc_names[i];
  }
  // Every node of the span labelled fixed, within 4 cm of the truth: SD phase sigma 5 mm and a
  // PDOP of ~2 give ~1 cm per epoch; 4 cm is 4 sigma (tests/fgo/tc_phase_test.cpp's bound).
  EXPECT_EQ(r.fixed_nodes, static_cast<long>(r.nodes.size()));
  for (const NavState& s : r.smoother.states)
    EXPECT_LT(
        (antenna_position(s, kLever) - antenna_position(test::truth_state(traj, s.t_s), kLever))
            .norm(),
        0.04);
}

TEST(TcPhaseSpan, SuccessRateOutsideZeroToOneIsRefused) {
  TightOptions t;
  t.ar_min_success_rate = 1.5;
  EXPECT_THROW(t.validate(), InputError);
  t.ar_min_success_rate = std::nan("");
  EXPECT_THROW(t.validate(), InputError);
  t.ar_min_success_rate = 0.0;  // the ratio test only
  EXPECT_NO_THROW(t.validate());
}

}  // namespace
}  // namespace plnav::fgo
