// Carrier phase in the tightly coupled batch with GNSS epochs beyond the IMU span (docs/fgo.md
// "Carrier phase", review finding 6): the arcs are built from the epochs a node observes only,
// so a satellite seen only after the IMU ends adds no ambiguity without a residual (which
// failed the ambiguity covariance and with it the integer fix of the whole run). Independent
// truth: the exact trajectory, known integer SD ambiguities plus a non-integer receiver
// phase-bias difference, known relative clock.
#include <gtest/gtest.h>

#include <cmath>

#include "phase_sim.hpp"
#include "plnav/core/error.hpp"
#include "plnav/fgo/tight.hpp"
#include "tc_drive.hpp"

namespace plnav::fgo {
namespace {

using test::kLever;

/// n epochs at 1 Hz from the trajectory's start of TcSky's first 7 satellites (8 from epoch
/// `late_from` on: G08 rises; no pseudolites); epochs past the trajectory's end see the antenna
/// where the trajectory ends (phase_sim.hpp).
test::PhaseSimData tps_make(const Trajectory& traj, int n, int late_from) {
  test::PhaseSimOptions o;
  o.n_tx = 8;  // the satellites; the pseudolites are not used here
  o.rise_tx = 7;
  o.rise_epoch = late_from;
  o.integer_at_first_row = true;
  o.clamp_to_trajectory = true;
  return test::phase_sim_generate(traj, test::TcSky{}, traj.start_time_s(), n, o, 5);
}

TEST(TcPhaseSpan, AnArcSeenOnlyAfterTheImuEndsDoesNotDisableTheFix) {
  const Trajectory traj = test::make_drive(60.0);
  const double t0 = traj.start_time_s();
  const std::vector<ImuSample> imu = exact_imu_samples(traj, t0, traj.end_time_s(), 100.0);
  // 61 epochs in the IMU span and 6 after it; G08 is tracked from epoch 62 on, after the IMU.
  const test::PhaseSimData d = tps_make(traj, 67, 62);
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
  EXPECT_EQ(test::phase_sim_check_dd(r, d).fixed, 6);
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
