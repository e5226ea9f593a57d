#pragma once
/// @file drive_chain.hpp
/// A batch chain (nodes and parameter blocks) built on the test drive, for the tests of the
/// banded covariances and solver: exact IMU samples, 1 Hz position fixes, the automotive
/// options, and the problem and manifold the chain's blocks live in.

#include <algorithm>
#include <limits>
#include <memory>
#include <utility>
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

/// ceres::Covariance (SPARSE_QR) of a chain's pose blocks (plus `extra` pairs), and the largest
/// relative difference of the pose covariances `band` (tangent space, one per node) from it:
/// max over the nodes of max|band_k − C_k| / max|C_k|.
struct CeresPoseCovariance {
  std::unique_ptr<ceres::Covariance> cov;  ///< null if Compute failed
  double worst_rel = std::numeric_limits<double>::infinity();
};
inline CeresPoseCovariance ceres_pose_covariance(
    ceres::Problem& problem, const detail::BatchChain& c,
    const std::vector<Eigen::Matrix<double, 6, 6>>& band,
    const std::vector<std::pair<const double*, const double*>>& extra = {}) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  CeresPoseCovariance out;
  out.cov = std::make_unique<ceres::Covariance>(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const auto& b : c.blocks)
    pairs.emplace_back(b.pose, b.pose);
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  if (!out.cov->Compute(pairs, &problem)) {
    out.cov.reset();
    return out;
  }
  double worst = 0.0;
  for (size_t k = 0; k < c.blocks.size(); ++k) {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
    out.cov->GetCovarianceBlockInTangentSpace(c.blocks[k].pose, c.blocks[k].pose, C.data());
    const Eigen::Matrix<double, 6, 6> ref = C;
    worst = std::max(worst, (band[k] - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  out.worst_rel = worst;
  return out;
}

}  // namespace plnav::fgo::test
