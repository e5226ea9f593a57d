// Fixed lag: an update without a usable solution (issue 10 item 4) keeps the window's states
// from before it, is counted and warned about, never silently accepted; a marginalisation that
// would give a non-finite prior is an InputError naming the node and the keys.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include <ceres/sized_cost_function.h>

#include "plnav/core/error.hpp"

#include "fgo/window.hpp"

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
