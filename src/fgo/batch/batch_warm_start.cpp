// Batch warm start (FgoOptions::warm_start_chunk_s, docs/fgo.md "Batch scale"). The starting
// attitudes of the batch are gyro dead reckoning from the initial state, about the initial
// biases: on a MEMS IMU the heading drifts by the gyro bias times the elapsed time (50 deg/h
// turn-on bias: ~200 deg after 4 h), and Levenberg-Marquardt does not recover from that on a
// run of hours (it stopped at the iteration cap, 78 m off, on bench_batch_scale 4). Solving
// the recording chunk by chunk, each chunk started from the solved state before it (estimated
// biases, corrected attitude), keeps every start within a chunk's drift of the solution; the
// full solve then only polishes. The work is linear in the nodes: each residual block is in
// exactly one chunk.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <ceres/ceres.h>

#include "../graph/graph.hpp"

namespace plnav::fgo::detail {

namespace {

/// The trust warning of chunks whose solve Ceres reported not usable (counted once).
void warn_failed_chunks(int failed, int chunks, const std::string& first, SmootherReport& report) {
  if (failed == 0) return;
  report.warnings.push_back("not trustworthy: " + std::to_string(failed) + " of " +
                            std::to_string(chunks) +
                            " warm-start chunks had no usable solve (first: " + first +
                            "); their nodes started the full solve from the IMU prediction "
                            "(solver.warm_start_chunk_s; 0 turns the warm start off)");
  ++report.trust_warnings;
}

/// Re-predicts nodes [a, b) from the (solved) node a - 1: attitude and biases always, position
/// and velocity where they did not come from the anchors.
void repredict(BatchChain& c, size_t a, size_t b, const FgoOptions& opt) {
  for (size_t k = a; k < b; ++k) {
    const NavState prev = state_from_blocks(c.blocks[k - 1], c.nodes[k - 1].t_s, c.origin_ecef_m);
    const NavState pred = predict(prev, *c.pre[k - 1], opt, c.nodes[k].t_s);
    NavState x = state_from_blocks(c.blocks[k], c.nodes[k].t_s, c.origin_ecef_m);
    x.q_eb = pred.q_eb;
    x.bg_rad_s = pred.bg_rad_s;
    x.ba_m_s2 = pred.ba_m_s2;
    if (!(c.anchored[k] & 1)) x.p_ecef_m = pred.p_ecef_m;
    if (!(c.anchored[k] & 2)) x.v_ecef_m_s = pred.v_ecef_m_s;
    // A non-finite prediction (it was finite from the initial values) keeps the old start.
    if (x.p_ecef_m.allFinite() && x.v_ecef_m_s.allFinite() && x.q_eb.coeffs().allFinite())
      c.blocks[k] = blocks_from_state(x, c.origin_ecef_m);
  }
}

}  // namespace

void warm_start(ceres::Problem& problem, BatchChain& c, const FgoOptions& opt,
                SmootherReport& report, const NodeExtraBlocks& extras) {
  const size_t n = c.nodes.size();
  if (!(opt.warm_start_chunk_s > 0.0) || n < 2 ||
      c.nodes.back().t_s - c.nodes.front().t_s <= opt.warm_start_chunk_s)
    return;
  const auto t0 = std::chrono::steady_clock::now();
  // Chunk boundaries: node indices where a new chunk starts.
  std::vector<size_t> starts = {0};
  for (size_t k = 1; k < n; ++k)
    if (c.nodes[k].t_s - c.nodes[starts.back()].t_s >= opt.warm_start_chunk_s) starts.push_back(k);
  starts.push_back(n);
  const size_t chunks = starts.size() - 1;
  std::vector<int> chunk_of_node(n);
  for (size_t i = 0; i < chunks; ++i)
    std::fill(chunk_of_node.begin() + static_cast<long>(starts[i]),
              chunk_of_node.begin() + static_cast<long>(starts[i + 1]), static_cast<int>(i));

  // Each residual block goes to the chunk of its newest node, if its oldest node is at most
  // one before that chunk (the IMU and bias factors into the chunk's first node).
  const std::unordered_map<const double*, int> node_of = node_of_blocks(c, extras);
  std::vector<ceres::ResidualBlockId> all;
  problem.GetResidualBlocks(&all);
  std::vector<std::vector<ceres::ResidualBlockId>> members(chunks);
  std::vector<double*> params;
  for (ceres::ResidualBlockId id : all) {
    problem.GetParameterBlocksForResidualBlock(id, &params);
    int lo = static_cast<int>(n), hi = -1;
    for (double* p : params) {
      const auto it = node_of.find(p);
      if (it == node_of.end()) continue;
      lo = std::min(lo, it->second);
      hi = std::max(hi, it->second);
    }
    if (hi < 0) continue;
    const int ch = chunk_of_node[static_cast<size_t>(hi)];
    if (lo + 1 < static_cast<int>(starts[static_cast<size_t>(ch)])) continue;
    members[static_cast<size_t>(ch)].push_back(id);
  }

  // Each chunk only starts the full solve, which converges from there in the same 2 iterations
  // whether a chunk was solved to the tolerance or for warm_start_max_iterations steps
  // (bench_batch_scale 1/4/10 h: warm-start iterations 20/74/181 -> 13/49/121, same MAE).
  ceres::Solver::Options so = solver_options(opt, false);
  so.max_num_iterations = opt.warm_start_max_iterations;
  std::string first_failure;
  auto count_chunk = [&](const ceres::Solver::Summary& summary, size_t a, size_t b) {
    ++report.warm_start_chunks;
    report.warm_start_iterations += static_cast<int>(summary.iterations.size()) - 1;
    // Ceres copies a solution back only when it is usable: the chunk then keeps its predicted
    // start values, and the full solve decides; counted and warned about.
    if (!summary.IsSolutionUsable() && report.warm_start_chunks_failed++ == 0) {
      char span[96];
      std::snprintf(span, sizeof span, "nodes at t = %.3f .. %.3f s", c.nodes[a].t_s,
                    c.nodes[b - 1].t_s);
      first_failure = std::string(span) + ": " + summary.message;
    }
  };
  for (size_t i = 0; i < chunks; ++i) {
    const size_t a = starts[i], b = starts[i + 1];
    if (a > 0) repredict(c, a, b, opt);
    ceres::Solver::Summary summary;
    // The band solver holds the node before the chunk (outside [a, b)) itself.
    if (band_solve(problem, members[i], node_of, static_cast<int>(a), static_cast<int>(b), opt, so,
                   &summary)) {
      count_chunk(summary, a, b);
      continue;
    }
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem sub(po);
    for (ceres::ResidualBlockId id : members[i]) {
      problem.GetParameterBlocksForResidualBlock(id, &params);
      for (double* p : params)
        if (!sub.HasParameterBlock(p)) {
          sub.AddParameterBlock(p, problem.ParameterBlockSize(p),
                                const_cast<ceres::Manifold*>(problem.GetManifold(p)));
          if (problem.IsParameterBlockConstant(p)) sub.SetParameterBlockConstant(p);
        }
      sub.AddResidualBlock(
          const_cast<ceres::CostFunction*>(problem.GetCostFunctionForResidualBlock(id)),
          const_cast<ceres::LossFunction*>(problem.GetLossFunctionForResidualBlock(id)), params);
    }
    if (a > 0) {
      std::vector<double*> before = {c.blocks[a - 1].pose, c.blocks[a - 1].motion};
      if (a - 1 < extras.size())
        before.insert(before.end(), extras[a - 1].begin(), extras[a - 1].end());
      for (double* p : before)
        if (sub.HasParameterBlock(p)) sub.SetParameterBlockConstant(p);
    }
    ceres::Solve(so, &sub, &summary);
    count_chunk(summary, a, b);
  }
  warn_failed_chunks(report.warm_start_chunks_failed, static_cast<int>(chunks), first_failure,
                     report);
  report.warm_start_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace plnav::fgo::detail
