#pragma once
/// @file drive_chain.hpp
/// A batch chain (nodes and parameter blocks) built on the test drive, for the tests of the
/// banded covariances and solver: exact IMU samples, 1 Hz position fixes, the automotive
/// options, and the problem and manifold the chain's blocks live in.

#include <vector>

#include <ceres/ceres.h>

#include "fgo/graph/graph.hpp"
#include "sim_drive.hpp"

namespace plnav::fgo::test {

struct DriveChain {
  /// The chain over [t0, t0 + span_s] of the 60 s drive: IMU at imu_hz (Hz), fixes with
  /// fix_sigma_m (m) of noise; no factor on the nodes yet.
  DriveChain(double span_s, double imu_hz, double fix_sigma_m)
      : traj(make_drive(60.0)),
        t0(traj.start_time_s()),
        imu(exact_imu_samples(traj, t0, t0 + span_s, imu_hz)),
        fixes(make_fixes(traj, t0, t0 + span_s, 1.0, fix_sigma_m)),
        opt(automotive_options()),
        problem(detail::chain_problem_options()),
        c(detail::build_batch_chain(imu, detail::fix_times(fixes), detail::anchors_of(fixes),
                                    truth_state(traj, t0), opt, report, problem, manifold)) {}
  Trajectory traj;
  double t0;
  std::vector<ImuSample> imu;
  std::vector<PositionFix> fixes;
  FgoOptions opt;
  SmootherReport report;
  ceres::Problem problem;
  PoseManifold manifold;
  detail::BatchChain c;
};

}  // namespace plnav::fgo::test
