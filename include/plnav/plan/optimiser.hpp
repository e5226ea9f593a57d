#pragma once
/// @file optimiser.hpp
/// Choosing k pseudolite sites among candidates: exhaustive enumeration of the C(n, k) sets when
/// they are few, else greedy forward selection followed by best-improvement swap local search.

#include <string>
#include <vector>

#include "plnav/plan/evaluator.hpp"

namespace plnav::plan {

enum class Method : uint8_t { kAuto, kExhaustive, kGreedySwap };
/// "auto", "exhaustive", "greedy_swap".
const char* to_string(Method m);

struct OptimiserOptions {
  int k = 2;  ///< Pseudolites to place (0: evaluate the fixed ones only).
  Method method = Method::kAuto;
  /// kAuto enumerates when C(n, k) is at most this, else greedy + swap.
  double exhaustive_max_combinations = 5000.0;
  int max_swap_passes = 50;  ///< Swap passes (one best swap each) before giving up.
  /// Greedy + swap runs, started from the 1st, 2nd, ... best single site (1: plain greedy).
  /// Plain greedy + swap stopped 3.7 % and 8.3 % above the optimum of mean VDOP (k = 2, 15 and
  /// 50 candidates) where 4 starts found it (docs/plan.md "Optimiser").
  int restarts = 4;
};

/// One chosen set and its objective.
struct ChosenSet {
  std::vector<int> sites;  ///< Candidate indices, increasing.
  double objective = 0.0;
};

struct OptimiserResult {
  Method method = Method::kAuto;  ///< The method that ran (never kAuto when k > 0).
  /// True when best is proven optimal (every k-subset was evaluated: exhaustive, k = 0 or
  /// C(n, k) = 1); false for greedy + swap, whose set is a local optimum (no single swap
  /// improves it), not necessarily the best.
  bool exact = true;
  int restarts = 0;  ///< Greedy + swap starts made (0 for exhaustive).
  ChosenSet best;    ///< k sites.
  /// Greedy: the set after each greedy step (sizes 1..k) and after the swaps; exhaustive: the
  /// best set of size k only.
  std::vector<ChosenSet> steps;
  std::vector<double> value_alone;  ///< Objective with each candidate alone (+ fixed PLs).
  double objective_none = 0.0;      ///< Objective without any candidate.
  /// Objective of best without each of its sites (same order as best.sites).
  std::vector<double> value_without;
  int swaps = 0;            ///< Improving swaps made in the run that gave best.
  int best_start = 0;       ///< Restart (0-based) that gave best.
  double combinations = 0;  ///< C(n, k).
  long evaluations = 0;     ///< Sample evaluations.
};

/// C(n, k) as a double (exact below 2^53).
double n_choose_k(int n, int k);

/// Runs the optimiser over all candidates of the evaluator, starting from the geometry's base
/// state (satellites + fixed pseudolites). k must not exceed the number of candidates.
OptimiserResult optimise(const Evaluator& ev, const OptimiserOptions& opt);

}  // namespace plnav::plan
