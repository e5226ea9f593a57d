#pragma once
// Internal: a factor together with its attachment (cost function, robust loss, the blocks it
// touches as node-relative keys), the one value the tightly coupled graph (tc_graph.hpp) hands
// to both smoothers; the batch resolves the keys to its Ceres parameter blocks
// (batch_tight.cpp attach), the fixed-lag window to its nodes' blocks (window.hpp). GTSAM's
// factor = keys + error + noise, Ceres' ResidualBlock = cost + loss + blocks.
#include <memory>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

namespace plnav::fgo::detail {

/// Parameter blocks of a node, by kind. Bias states follow the clock: kind kBiasBlock + i is
/// the i-th bias state of the run (BiasStates, tc_graph.hpp), one scalar (m) each.
enum BlockKind : int { kPoseBlock = 0, kMotionBlock = 1, kClockBlock = 2, kBiasBlock = 3 };
/// Ambient and tangent size of a block kind (pose 7/6, motion 9, clock 2, every bias 1).
inline constexpr int block_size(int kind) {
  return kind == kPoseBlock ? 7 : kind == kMotionBlock ? 9 : kind == kClockBlock ? 2 : 1;
}
inline constexpr int block_tangent(int kind) {
  return kind == kPoseBlock ? 6 : block_size(kind);
}

/// A block key: (node offset from the node the factor belongs to: 0 or 1, block kind).
using BlockKey = std::pair<int, int>;

/// A factor and what it attaches to. The loss is not owned (the smoother owns one per run);
/// nullptr: plain least squares.
struct AttachedFactor {
  std::unique_ptr<ceres::CostFunction> cost;
  const ceres::LossFunction* loss = nullptr;
  std::vector<BlockKey> blocks;
};

}  // namespace plnav::fgo::detail
