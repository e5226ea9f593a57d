// BandLm stops where and as ceres::Solve stops (Ceres 2.1's TrustRegionMinimizer), on scalar
// problems built so that each of its stopping rules decides: the iteration cap before the
// gradient tolerance, no parameter tolerance before the first accepted step, the consecutive
// invalid step limit. Each case is solved by both from the same start; the reference is Ceres.
#include <gtest/gtest.h>

#include <unordered_map>
#include <vector>

#include <ceres/ceres.h>

#include "fgo/band/batch_band.hpp"

namespace plnav::fgo {
namespace {

/// r = w (a x - b).
struct Affine {
  double a, b, w;
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = T(w) * (T(a) * x[0] - T(b));
    return true;
  }
};

struct Run {
  double x = 0.0;
  ceres::Solver::Summary summary;
};

/// Solves the sum of `terms` over one scalar from x0, by ceres::Solve (band = false) or BandLm.
Run solve(const std::vector<Affine>& terms, double x0, const ceres::Solver::Options& so,
          bool band) {
  Run run;
  run.x = x0;
  ceres::Problem problem;
  for (const Affine& t : terms)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Affine, 1, 1>(new Affine(t)), nullptr,
                             &run.x);
  if (!band) {
    ceres::Solve(so, &problem, &run.summary);
    return run;
  }
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  const std::unordered_map<const double*, int> node_of{{&run.x, 0}};
  detail::BandLm lm;
  EXPECT_TRUE(lm.build(problem, ids, node_of, 0, 1));
  lm.solve(so, &run.summary);
  return run;
}

ceres::Solver::Options options() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  return so;
}

void expect_same_stop(const std::vector<Affine>& terms, double x0,
                      const ceres::Solver::Options& so) {
  const Run ceres_run = solve(terms, x0, so, false);
  const Run band_run = solve(terms, x0, so, true);
  EXPECT_EQ(band_run.summary.termination_type, ceres_run.summary.termination_type)
      << "band: " << band_run.summary.message << "\nceres: " << ceres_run.summary.message;
  EXPECT_EQ(band_run.summary.iterations.size(), ceres_run.summary.iterations.size());
  // Same steps from the same start: equal to rounding.
  EXPECT_NEAR(band_run.x, ceres_run.x, 1e-9 * (1.0 + std::abs(ceres_run.x)));
}

TEST(BatchBandStop, LastAllowedStepIsNoConvergenceEvenAtTheGradientTolerance) {
  // One Gauss-Newton step solves this linear problem (radius 1e16: no damping to speak of), so
  // the gradient tolerance is met right after the only allowed iteration; Ceres checks the cap
  // first and reports NO_CONVERGENCE, which the batch turns into the iteration-cap warning.
  ceres::Solver::Options so = options();
  so.max_num_iterations = 1;
  so.initial_trust_region_radius = 1e16;
  so.gradient_tolerance = 1e-10;
  so.function_tolerance = 1e-10;
  const std::vector<Affine> terms = {{1.0, 1000.0, 1.0}, {1.0, 1000.002, 1.0}};
  expect_same_stop(terms, 0.0, so);
  EXPECT_EQ(solve(terms, 0.0, so, true).summary.termination_type, ceres::NO_CONVERGENCE);
}

TEST(BatchBandStop, NoParameterToleranceBeforeTheFirstAcceptedStep) {
  // From x0 = 1000 the optimum is 1 mm away: a step far below parameter_tolerance * |x| (1e-2).
  // Ceres' x_norm is unset until a step is accepted, so it takes the step (cost 200 -> 100).
  ceres::Solver::Options so = options();
  so.initial_trust_region_radius = 1e16;
  so.parameter_tolerance = 1e-5;
  so.gradient_tolerance = 1e-10;
  so.function_tolerance = 1e-10;
  const std::vector<Affine> terms = {{1.0, 1000.0, 1e4}, {1.0, 1000.002, 1e4}};
  expect_same_stop(terms, 1000.0, so);
  EXPECT_NEAR(solve(terms, 1000.0, so, true).x, 1000.001, 1e-7);
}

TEST(BatchBandStop, ConsecutiveInvalidStepsFailAtTheLimit) {
  // A Jacobian of 1e200 overflows the normal equations: every step is invalid, and both give up
  // after max_num_consecutive_invalid_steps of them (the batch then throws).
  ceres::Solver::Options so = options();
  const std::vector<Affine> terms = {{1e200, 1.0, 1.0}};
  expect_same_stop(terms, 0.0, so);
  EXPECT_EQ(solve(terms, 0.0, so, true).summary.termination_type, ceres::FAILURE);
}

}  // namespace
}  // namespace plnav::fgo
