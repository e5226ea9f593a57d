#pragma once
// Internal: the sliding window shared by the loosely and tightly coupled fixed-lag smoothers.
// Each node owns its parameter blocks and the factors that start at it (measurements on it,
// links to the next node); the front node carries the prior terms. Marginalising the front node
// linearises every factor touching it and eliminates its blocks by the Schur complement into one
// LinearPrior on the next node's blocks.
#include <deque>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "graph.hpp"

namespace plnav::fgo::detail {

/// Parameter blocks of a window node, by kind.
enum BlockKind : int { kPoseBlock = 0, kMotionBlock = 1, kClockBlock = 2, kBiasBlock = 3 };
inline constexpr int kBlockKinds = 4;
inline constexpr int kBlockSize[kBlockKinds] = {7, 9, 2, 1};
inline constexpr int kBlockTangent[kBlockKinds] = {6, 9, 2, 1};

/// A factor of the window: its blocks as (node offset from the owning node: 0 or 1, kind).
struct WindowFactor {
  std::unique_ptr<ceres::CostFunction> cost;
  const ceres::LossFunction* loss = nullptr;
  std::vector<std::pair<int, int>> blocks;
};

struct WindowNode {
  double t_s = 0.0;
  StateBlocks x{};
  double clock[2] = {0.0, 0.0};  // c·dt_rb (m), drift (m/s)
  double bias = 0.0;             // GPS–PL bias (m)
  std::vector<WindowFactor> factors;
  double* block(int kind);
};

/// Which optional blocks every node has.
struct WindowLayout {
  bool clock = false;
  bool bias = false;
  bool has(int kind) const {
    return kind < kClockBlock || (kind == kClockBlock && clock) || (kind == kBiasBlock && bias);
  }
};

/// Linear prior on a set of blocks: r = S (x [-] x0) + r0, with [-] the tangent difference
/// (pose: [p - p0, Log(R0^T R)]; others: x - x0). Blocks in the order given.
class LinearPrior final : public ceres::CostFunction {
 public:
  LinearPrior(std::vector<int> kinds, const std::vector<const double*>& x0, Eigen::MatrixXd S,
              Eigen::VectorXd r0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<int> kinds_;
  std::vector<std::vector<double>> x0_;
  Eigen::MatrixXd S_;
  Eigen::VectorXd r0_;
};

class SlidingWindow {
 public:
  SlidingWindow(const FgoOptions& opt, WindowLayout layout) : opt_(opt), layout_(layout) {}
  std::deque<std::unique_ptr<WindowNode>>& nodes() { return win_; }
  const std::deque<std::unique_ptr<WindowNode>>& nodes() const { return win_; }
  const WindowLayout& layout() const { return layout_; }
  /// Prior terms on the front node (offset 0).
  void add_prior(WindowFactor f) { prior_.push_back(std::move(f)); }
  /// One Levenberg-Marquardt solve of the window; adds iterations, sets final_cost.
  void solve(SmootherReport& report);
  /// Eliminates the front node into a LinearPrior on the next; returns the removed node.
  std::unique_ptr<WindowNode> marginalise_front();

 private:
  double* block_of(size_t node, const std::pair<int, int>& b);
  FgoOptions opt_;
  WindowLayout layout_;
  PoseManifold manifold_;
  std::deque<std::unique_ptr<WindowNode>> win_;
  std::vector<WindowFactor> prior_;
};

/// The prior of the first node (pose, motion) as a window prior term.
void add_nav_prior(SlidingWindow& w, const NavState& x0, const FgoOptions& opt,
                   const Eigen::Vector3d& origin_ecef_m);
/// The IMU and bias factors from `last` (state xl) to the next node, owned by `last`.
void add_imu_link(WindowNode& last, std::shared_ptr<const Preintegration> pre, const NavState& xl,
                  const FgoOptions& opt);

}  // namespace plnav::fgo::detail
