// BandLm's Levenberg-Marquardt step control (batch_band.hpp): Ceres 2.1's TrustRegionMinimizer
// with the LevenbergMarquardtStrategy, so that the banded batch takes the steps ceres::Solve
// takes and stops where it stops. The linear algebra is in batch_band.cpp.
#include "batch_band.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace plnav::fgo::detail {

using Eigen::VectorXd;

namespace {

/// A termination message in Ceres' wording, with its two figures.
std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

void BandLm::solve(const ceres::Solver::Options& so, ceres::Solver::Summary* summary) {
  ceres::Solver::Summary& sum = *summary;
  sum = ceres::Solver::Summary();
  sum.linear_solver_type_given = so.linear_solver_type;
  sum.linear_solver_type_used = so.linear_solver_type;
  sum.minimizer_type = ceres::TRUST_REGION;
  sum.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  sum.num_successful_steps = sum.num_unsuccessful_steps = 0;  // Summary() starts them at -1
  sum.num_threads_given = sum.num_threads_used = 1;
  sum.num_residuals = sum.num_residuals_reduced = residuals_;
  int params = 0, effective = 0;
  for (const Block& b : blocks_) {
    params += b.size;
    effective += b.tangent;
  }
  sum.num_parameters = sum.num_parameters_reduced = params;
  sum.num_effective_parameters = sum.num_effective_parameters_reduced = effective;
  sum.num_parameter_blocks = sum.num_parameter_blocks_reduced = static_cast<int>(blocks_.size());
  sum.num_residual_blocks = sum.num_residual_blocks_reduced = static_cast<int>(terms_.size());
  // Every block's values, in block order, to and from one buffer.
  auto save = [&](std::vector<double>& to) {
    to.clear();
    for (const Block& b : blocks_)
      to.insert(to.end(), b.x, b.x + b.size);
  };
  auto load = [&](const std::vector<double>& from) {
    size_t o = 0;
    for (const Block& b : blocks_) {
      std::copy_n(from.data() + o, b.size, b.x);
      o += static_cast<size_t>(b.size);
    }
  };
  // Ceres hands a solution back only when it is usable: a failed solve leaves the start values.
  std::vector<double> start;
  save(start);
  auto finish = [&](ceres::TerminationType type, const std::string& message) {
    sum.termination_type = type;
    sum.message = message;
    if (type == ceres::FAILURE) load(start);
  };
  auto push_iteration = [&](int iteration, double cost, bool successful) {
    ceres::IterationSummary it;
    it.iteration = iteration;
    it.cost = cost;
    it.step_is_successful = successful;
    sum.iterations.push_back(it);
    if (successful)
      ++sum.num_successful_steps;
    else
      ++sum.num_unsuccessful_steps;
  };

  double cost = 0.0;
  if (!evaluate(true, &cost)) {
    sum.initial_cost = sum.final_cost = cost;
    finish(ceres::FAILURE, "Initial residual and Jacobian evaluation failed.");
    return;
  }
  sum.initial_cost = sum.final_cost = cost;
  // Jacobi scaling, once from the first Jacobian's column norms (diag(J^T J) = diag H).
  scale_.resize(diag_.size());
  for (size_t i = 0; i < diag_.size(); ++i)
    scale_[i] = (1.0 + diag_[i].diagonal().array().sqrt()).inverse().matrix();
  scale_system();
  push_iteration(0, cost, true);
  double g_max = gradient_max_norm();
  if (g_max <= so.gradient_tolerance) {
    finish(ceres::CONVERGENCE, format("Gradient tolerance reached. Gradient max norm: %e <= %e",
                                      g_max, so.gradient_tolerance));
    return;
  }
  double radius = so.initial_trust_region_radius, decrease_factor = 2.0;
  int invalid_steps = 0;
  bool accepted_once = false;
  std::vector<VectorXd> dx;
  std::vector<double> saved;
  auto x_norm2 = [&] {
    double s = 0.0;
    for (const Block& b : blocks_)
      s += Eigen::Map<const VectorXd>(b.x, b.size).squaredNorm();
    return s;
  };
  auto restore = [&] { load(saved); };
  for (int iteration = 1;; ++iteration) {
    // Ceres checks these after every iteration (FinalizeIterationAndCheckIfMinimizerCanContinue).
    if (iteration > so.max_num_iterations) {
      finish(ceres::NO_CONVERGENCE, "Maximum number of iterations reached. Number of iterations: " +
                                        std::to_string(iteration - 1) + ".");
      return;
    }
    if (radius <= so.min_trust_region_radius) {
      finish(ceres::CONVERGENCE, format("Minimum trust region radius reached. Trust region "
                                        "radius: %e <= %e",
                                        radius, so.min_trust_region_radius));
      return;
    }
    const bool solved = step(radius, dx);
    const double model = solved ? model_decrease() : 0.0;
    if (!solved || !(model > 0.0)) {
      // An invalid step: Ceres' LM shrinks the radius as for a rejected one.
      // Ceres' HandleInvalidStep fails on the max_num_consecutive_invalid_steps-th in a row.
      if (++invalid_steps >= so.max_num_consecutive_invalid_steps) {
        finish(ceres::FAILURE,
               "Number of consecutive invalid steps more than "
               "Solver::Options::max_num_consecutive_invalid_steps: " +
                   std::to_string(so.max_num_consecutive_invalid_steps));
        return;
      }
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      push_iteration(iteration, cost, false);
      continue;
    }
    invalid_steps = 0;
    // Candidate point x [+] dx; the step norm is taken in the ambient space (Ceres).
    const double x_norm = std::sqrt(x_norm2());
    // All blocks saved before any moves: restore() must find every one even when a Plus fails.
    save(saved);
    double step_norm2 = 0.0;
    bool plus_ok = true;
    double out[kMaxDim];
    for (const Block& b : blocks_) {
      const double* d = dx[static_cast<size_t>(b.node)].data() + b.offset;
      if (b.manifold) {
        plus_ok = plus_ok && b.size <= kMaxDim && b.manifold->Plus(b.x, d, out);
        if (!plus_ok) break;
      } else {
        for (int j = 0; j < b.size; ++j)
          out[j] = b.x[j] + d[j];
      }
      for (int j = 0; j < b.size; ++j)
        step_norm2 += (out[j] - b.x[j]) * (out[j] - b.x[j]);
      std::copy_n(out, b.size, b.x);
    }
    double new_cost = std::numeric_limits<double>::max();
    if (!plus_ok || !evaluate(false, &new_cost)) new_cost = std::numeric_limits<double>::max();
    const double step_norm = std::sqrt(step_norm2);
    const double step_tolerance = so.parameter_tolerance * (x_norm + so.parameter_tolerance);
    // Ceres' x_norm_ is -1 until the first accepted step, so the parameter tolerance cannot end
    // a solve that has not moved yet (a short first step from a far-from-zero start, e.g. ECEF
    // metres, still gets its cost compared).
    if (plus_ok && accepted_once && step_norm <= step_tolerance) {
      restore();
      finish(ceres::CONVERGENCE,
             format("Parameter tolerance reached. Relative step_norm: %e <= %e.",
                    step_norm / (x_norm + so.parameter_tolerance), so.parameter_tolerance));
      return;  // Ceres records no iteration for this step either
    }
    const double cost_change = cost - new_cost;
    if (std::abs(cost_change) <= so.function_tolerance * cost) {
      restore();
      finish(ceres::CONVERGENCE, format("Function tolerance reached. |cost_change|/cost: %e <= %e",
                                        std::abs(cost_change) / cost, so.function_tolerance));
      return;
    }
    const double rho = cost_change / model;
    if (rho > so.min_relative_decrease) {
      cost = new_cost;
      if (!evaluate(true, &cost)) {
        finish(ceres::FAILURE, "Residual and Jacobian evaluation failed.");
        return;
      }
      scale_system();
      sum.final_cost = cost;
      radius = std::min(so.max_trust_region_radius,
                        radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      decrease_factor = 2.0;
      accepted_once = true;
      push_iteration(iteration, cost, true);
      // Ceres' order after every iteration: the iteration cap, then the gradient tolerance. A
      // last allowed step that also meets the gradient tolerance is still NO_CONVERGENCE there
      // (and raises the iteration-cap trust warning here too).
      if (iteration >= so.max_num_iterations) {
        finish(ceres::NO_CONVERGENCE,
               "Maximum number of iterations reached. Number of iterations: " +
                   std::to_string(iteration) + ".");
        return;
      }
      g_max = gradient_max_norm();
      if (g_max <= so.gradient_tolerance) {
        finish(ceres::CONVERGENCE, format("Gradient tolerance reached. Gradient max norm: %e <= %e",
                                          g_max, so.gradient_tolerance));
        return;
      }
      continue;
    }
    restore();
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    push_iteration(iteration, cost, false);
  }
}

}  // namespace plnav::fgo::detail
