#pragma once
// Shared by the factor tests: a seeded random source, random poses near Munich, and the check of
// a cost function's analytic Jacobians against ceres::GradientChecker in the tangent space.
#include <random>
#include <vector>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "plnav/core/geodesy.hpp"
#include "plnav/fgo/factors.hpp"
#include "plnav/imu/preintegration.hpp"

namespace plnav::fgo::test {

using Eigen::Quaterniond;
using Eigen::Vector3d;

struct Rng {
  std::mt19937 gen{42};
  double u(double a = -1.0, double b = 1.0) { return std::uniform_real_distribution<>(a, b)(gen); }
  Vector3d v(double s) { return Vector3d(u(), u(), u()) * s; }
};

inline void random_pose(Rng& rng, double* pose) {
  const Vector3d p = ecef_from_llh({48.08, 11.64, 500.0}) + rng.v(10.0);
  const Quaterniond q = so3::exp_quat(rng.v(3.0));
  Eigen::Map<Vector3d> mp(pose);
  Eigen::Map<Quaterniond> mq(pose + 3);
  mp = p;
  mq = q;
}

// Checks the cost function at the given blocks; pose blocks get a PoseManifold.
inline void expect_jacobians_ok(const ceres::CostFunction& f, std::vector<double*> blocks,
                                std::vector<bool> is_pose) {
  PoseManifold pm;
  std::vector<const ceres::Manifold*> manifolds;
  for (bool b : is_pose)
    manifolds.push_back(b ? &pm : nullptr);
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-7;
  ceres::GradientChecker checker(&f, &manifolds, nd);
  ceres::GradientChecker::ProbeResults res;
  checker.Probe(blocks.data(), 1e-5, &res);
  // Compare in the tangent space with a tolerance relative to the largest entry of each block
  // (entries that are exactly zero analytically come out ~1e-9 numerically).
  for (size_t k = 0; k < blocks.size(); ++k) {
    const Eigen::MatrixXd& A = res.local_jacobians[k];
    const Eigen::MatrixXd& N = res.local_numeric_jacobians[k];
    const double scale = std::max(1.0, N.cwiseAbs().maxCoeff());
    EXPECT_LT((A - N).cwiseAbs().maxCoeff() / scale, 2e-6) << "block " << k << "\nanalytic\n"
                                                           << A << "\nnumeric\n"
                                                           << N;
  }
}

}  // namespace plnav::fgo::test
