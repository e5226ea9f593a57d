// Fixed lag: an update without a usable solution (issue 10 item 4) keeps the window's states
// from before it, is counted and warned about, never silently accepted; a marginalisation that
// would give a non-finite prior is an InputError naming the node and the keys.
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>

#include <ceres/sized_cost_function.h>

#include "plnav/core/error.hpp"

#include "fgo/fixed_lag/window.hpp"

namespace plnav::fgo {
namespace {

/// A factor that cannot be evaluated (as a NaN-producing factor would): Ceres fails the solve.
class Unevaluable final : public ceres::SizedCostFunction<3, 9> {
 public:
  bool Evaluate(double const* const*, double*, double**) const override { return false; }
};

TEST(FixedLagUnusable, UpdateIsCountedWarnedAndStatesKept) {
  FgoOptions opt;
  detail::SlidingWindow w(opt, detail::WindowLayout{});
  auto node = std::make_unique<detail::WindowNode>();
  node->x.pose[6] = 1.0;
  for (int i = 0; i < 9; ++i)
    node->x.motion[i] = 0.5 * i;
  node->factors.push_back({std::make_unique<Unevaluable>(), nullptr, {{0, detail::kMotionBlock}}});
  w.nodes().push_back(std::move(node));
  SmootherReport report;
  for (int k = 0; k < detail::kUnusableWarnings + 3; ++k) {
    std::string message;
    ASSERT_FALSE(w.solve(report, &message));
    EXPECT_FALSE(message.empty());
    detail::count_unusable(10.0 + k, message, report);
  }
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(w.nodes().front()->x.motion[i], 0.5 * i);
  EXPECT_EQ(report.updates_unusable, detail::kUnusableWarnings + 3);
  // One warning each for the first kUnusableWarnings, then a single "only counted" line.
  ASSERT_EQ(report.warnings.size(), size_t(detail::kUnusableWarnings + 1));
  EXPECT_NE(report.warnings.front().find("t = 10.000 s has no usable solution"), std::string::npos);
  EXPECT_NE(report.warnings.back().find("updates_unusable"), std::string::npos);
}

/// Residual x[0] - 1000 (whitened) on the motion block at the state it was made for; at any
/// other state it cannot be evaluated (as a factor beyond its valid range): every LM step fails.
class OnlyAtStart final : public ceres::SizedCostFunction<1, 9> {
 public:
  explicit OnlyAtStart(double x0) : x0_(x0) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    if (x[0][0] != x0_) return false;
    r[0] = x[0][0] - 1000.0;
    if (jac && jac[0])
      for (int i = 0; i < 9; ++i)
        jac[0][i] = i == 0 ? 1.0 : 0.0;
    return true;
  }

 private:
  double x0_;
};

/// The same residual, evaluable at every state.
class Linear final : public ceres::SizedCostFunction<1, 9> {
 public:
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    r[0] = x[0][0] - 1000.0;
    if (jac && jac[0])
      for (int i = 0; i < 9; ++i)
        jac[0][i] = i == 0 ? 1.0 : 0.0;
    return true;
  }
};

/// One node at motion[0] = 2 (identity attitude) whose only factor is cost, on the motion block.
void add_node_at_2(detail::SlidingWindow& w, std::unique_ptr<ceres::CostFunction> cost) {
  auto node = std::make_unique<detail::WindowNode>();
  node->x.pose[6] = 1.0;
  node->x.motion[0] = 2.0;
  node->factors.push_back({std::move(cost), nullptr, {{0, detail::kMotionBlock}}});
  w.nodes().push_back(std::move(node));
}

TEST(FixedLagUnusable, UpdateWhoseEveryStepIsRejectedIsCountedAndStatesKept) {
  FgoOptions opt;
  opt.window_iterations = 4;
  detail::SlidingWindow w(opt, detail::WindowLayout{});
  add_node_at_2(w, std::make_unique<OnlyAtStart>(2.0));
  SmootherReport report;
  std::string message;
  // The start evaluates, so this is not the "cannot be evaluated at the start" path: the solve
  // tries steps, every one fails, and the update must not pass as a solution.
  ASSERT_FALSE(w.solve(report, &message));
  EXPECT_NE(message.find("every Levenberg-Marquardt step was rejected"), std::string::npos)
      << message;
  // window_iterations steps plus the 8 extra rejected ones the solver allows before giving up
  // (window_solve.cpp kMaxExtraRejected; the 12th radius, 1e10 / 2^66 ~ 1e-10, still gives a
  // step of ~1e-7 here, above parameter_tolerance, so no tolerance stop ends it earlier).
  EXPECT_EQ(report.iterations, 4 + 8);
  EXPECT_EQ(w.nodes().front()->x.motion[0], 2.0);
  detail::count_unusable(20.0, message, report);
  EXPECT_EQ(report.updates_unusable, 1);
  EXPECT_EQ(report.trust_warnings, 1);  // what --strict turns into an error
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings.front().find("t = 20.000 s has no usable solution"), std::string::npos);
  // The next update starts afresh, not from the radius the failed one shrank to ~1e-14 (from
  // which a step would be ~1e-11): the same residual, now evaluable everywhere, is linear, so
  // Gauss-Newton (radius 1e10: damping 1e-10 relative) reaches its minimum to ~1e-7 in one step.
  w.nodes().front()->factors.front().cost = std::make_unique<Linear>();
  ASSERT_TRUE(w.solve(report, &message));
  EXPECT_NEAR(w.nodes().front()->x.motion[0], 1000.0, 1e-6);
}

/// Residual x[0] - 1000 that evaluates anywhere until its Jacobian has been taken at a state
/// other than the start (an accepted step); from then on only at that state: every later step
/// of the update is rejected and the radius is driven down to where a step is below
/// parameter_tolerance.
class FreezesAfterFirstStep final : public ceres::SizedCostFunction<1, 9> {
 public:
  explicit FreezesAfterFirstStep(double x0) : x0_(x0) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    const double xi = x[0][0];
    if (frozen_at_ && xi != *frozen_at_) return false;
    r[0] = xi - 1000.0;
    if (jac && jac[0]) {
      if (xi != x0_) frozen_at_ = xi;
      for (int i = 0; i < 9; ++i)
        jac[0][i] = i == 0 ? 1.0 : 0.0;
    }
    return true;
  }

 private:
  double x0_;
  mutable std::optional<double> frozen_at_;
};

TEST(FixedLagUnusable, TinyRadiusFromARejectedRunDoesNotFreezeLaterUpdates) {
  FgoOptions opt;
  opt.window_iterations = 30;
  // Radius 1 halves the Gauss-Newton step of this linear residual (damping = Jacobi diagonal):
  // the first step goes from 2 to 501 and is accepted; every later step of the update fails.
  opt.initial_trust_region_radius = 1.0;
  detail::SlidingWindow w(opt, detail::WindowLayout{});
  add_node_at_2(w, std::make_unique<FreezesAfterFirstStep>(2.0));
  SmootherReport report;
  std::string message;
  ASSERT_TRUE(w.solve(report, &message)) << message;  // one accepted step: a usable update
  EXPECT_NEAR(w.nodes().front()->x.motion[0], 501.0, 1e-6);
  // The rejected run ended at radius ~4e-11, whose step (~2e-8) is below parameter_tolerance
  // (1e-8 x |x| ~ 5e-6). Carried as is, the next update stopped at once as converged and
  // stayed at 501 for ever (the reviewer's probe); floored at 1e-6 x the initial radius, it
  // grows x3 per accepted step and reaches the minimum of the now evaluable residual.
  w.nodes().front()->factors.front().cost = std::make_unique<Linear>();
  ASSERT_TRUE(w.solve(report, &message)) << message;
  EXPECT_NEAR(w.nodes().front()->x.motion[0], 1000.0, 1e-3);
}

/// A factor whose residual is NaN (as a diverged state's would be).
class NanResidual final : public ceres::SizedCostFunction<1, 9> {
 public:
  bool Evaluate(double const* const*, double* r, double** jac) const override {
    r[0] = std::numeric_limits<double>::quiet_NaN();
    if (jac && jac[0])
      for (int i = 0; i < 9; ++i)
        jac[0][i] = 0.0;
    return true;
  }
};

TEST(FixedLagUnusable, NonFiniteMarginalisationNamesTheNodeAndTheKeys) {
  FgoOptions opt;
  detail::SlidingWindow w(opt, detail::WindowLayout{});
  for (double t : {12.5, 13.5}) {
    auto node = std::make_unique<detail::WindowNode>();
    node->t_s = t;
    node->x.pose[6] = 1.0;
    w.nodes().push_back(std::move(node));
  }
  w.nodes().front()->factors.push_back(
      {std::make_unique<NanResidual>(), nullptr, {{0, detail::kMotionBlock}}});
  try {
    w.marginalise_front();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t = 12.500 s"), std::string::npos) << m;
    EXPECT_NE(m.find("factor 0 of the node (1 residuals)"), std::string::npos) << m;
    EXPECT_NE(m.find("not finite"), std::string::npos) << m;
    EXPECT_NE(m.find("noise.*"), std::string::npos) << m;
    EXPECT_NE(m.find("solver.window_nodes"), std::string::npos) << m;
  }
  EXPECT_EQ(w.nodes().size(), 2u);  // nothing was removed
}

}  // namespace
}  // namespace plnav::fgo
