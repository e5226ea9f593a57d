#include "plnav/plan/optimiser.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include "plnav/core/error.hpp"

namespace plnav::plan {
namespace {

/// A strictly better value (relative 1e-12, so that round-off does not trigger endless swaps).
bool better(double a, double b) {
  return a < b - 1e-12 * std::max(1.0, std::abs(b));
}

std::vector<int> complement(int n, const std::vector<int>& set) {
  std::vector<int> out;
  for (int c = 0; c < n; ++c)
    if (std::find(set.begin(), set.end(), c) == set.end()) out.push_back(c);
  return out;
}

/// Objectives of (set + one candidate) already computed, by set: greedy rounds, swap passes
/// and restarts evaluate the same (k-1)-sets again (e.g. greedy's last round is the first swap
/// pass's removal of the last site).
class Memo {
 public:
  explicit Memo(const Evaluator& ev) : ev_(ev) {}
  /// Objective of rest + c for each c in cands; st: the state of rest, or null to build it.
  std::vector<double> values(std::vector<int> rest, const std::vector<int>& cands,
                             const State* st) {
    std::sort(rest.begin(), rest.end());
    auto& known = memo_[rest];
    std::vector<int> missing;
    for (int c : cands)
      if (!known.count(c)) missing.push_back(c);
    if (!missing.empty()) {
      State built;
      if (!st) built = ev_.with(ev_.geometry().base, rest);
      const std::vector<double> v = ev_.objective_with_each(st ? *st : built, missing);
      for (size_t i = 0; i < missing.size(); ++i)
        known[missing[i]] = v[i];
    }
    std::vector<double> out;
    for (int c : cands)
      out.push_back(known[c]);
    return out;
  }

 private:
  const Evaluator& ev_;
  std::map<std::vector<int>, std::map<int, double>> memo_;
};

/// Enumerates sets of size k extending prefix (whose state is st) with indices >= start.
void enumerate(const Evaluator& ev, int n, int k, int start, const State& st,
               std::vector<int>& prefix, ChosenSet& best, bool& have) {
  if (static_cast<int>(prefix.size()) == k - 1) {
    std::vector<int> rest(static_cast<size_t>(n - start));
    std::iota(rest.begin(), rest.end(), start);
    const std::vector<double> v = ev.objective_with_each(st, rest);
    for (size_t i = 0; i < rest.size(); ++i) {
      if (!have || better(v[i], best.objective)) {
        best.sites = prefix;
        best.sites.push_back(rest[i]);
        best.objective = v[i];
        have = true;
      }
    }
    return;
  }
  const int need = k - static_cast<int>(prefix.size());
  for (int c = start; c <= n - need; ++c) {
    prefix.push_back(c);
    enumerate(ev, n, k, c + 1, ev.with(st, {c}), prefix, best, have);
    prefix.pop_back();
  }
}

ChosenSet exhaustive(const Evaluator& ev, int n, int k) {
  ChosenSet best;
  bool have = false;
  std::vector<int> prefix;
  enumerate(ev, n, k, 0, ev.geometry().base, prefix, best, have);
  return best;
}

/// Greedy forward selection from the given first site; steps gets the set after each addition.
ChosenSet greedy(const Evaluator& ev, Memo& memo, int n, int k, int first,
                 const std::vector<double>& alone, std::vector<ChosenSet>& steps) {
  ChosenSet cur;
  State st = ev.geometry().base;
  for (int r = 0; r < k; ++r) {
    const std::vector<int> free = complement(n, cur.sites);
    const std::vector<double> v = r == 0 ? alone : memo.values(cur.sites, free, &st);
    size_t bi = 0;
    for (size_t i = 1; i < free.size(); ++i)
      if (better(v[i], v[bi])) bi = i;
    if (r == 0) bi = size_t(first);
    cur.sites.push_back(free[bi]);
    cur.objective = v[bi];
    if (r + 1 < k) st = ev.with(st, {free[bi]});
    ChosenSet step = cur;
    std::sort(step.sites.begin(), step.sites.end());
    steps.push_back(step);
  }
  std::sort(cur.sites.begin(), cur.sites.end());
  return cur;
}

/// Best-improvement swaps (one site out, one in) until none improves.
ChosenSet swap_search(Memo& memo, int n, ChosenSet cur, int max_passes, int& swaps) {
  for (int pass = 0; pass < max_passes; ++pass) {
    const std::vector<int> free = complement(n, cur.sites);
    if (free.empty()) break;
    double best_v = cur.objective;
    int out_i = -1, in_c = -1;
    for (size_t i = 0; i < cur.sites.size(); ++i) {
      std::vector<int> rest = cur.sites;
      rest.erase(rest.begin() + std::ptrdiff_t(i));
      const std::vector<double> v = memo.values(rest, free, nullptr);
      for (size_t j = 0; j < free.size(); ++j) {
        if (better(v[j], best_v)) {
          best_v = v[j];
          out_i = static_cast<int>(i);
          in_c = free[j];
        }
      }
    }
    if (out_i < 0) break;
    cur.sites[size_t(out_i)] = in_c;
    std::sort(cur.sites.begin(), cur.sites.end());
    cur.objective = best_v;
    ++swaps;
  }
  return cur;
}

}  // namespace

const char* to_string(Method m) {
  switch (m) {
    case Method::kAuto:
      return "auto";
    case Method::kExhaustive:
      return "exhaustive";
    case Method::kGreedySwap:
      return "greedy_swap";
  }
  return "?";
}

double n_choose_k(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double r = 1.0;
  for (int i = 1; i <= k; ++i)
    r = r * double(n - k + i) / double(i);
  return r;
}

OptimiserResult optimise(const Evaluator& ev, const OptimiserOptions& opt) {
  const int n = static_cast<int>(ev.candidates().size());
  const int k = opt.k;
  if (k < 0 || k > n)
    throw InputError("plan: k = " + std::to_string(k) + " but only " + std::to_string(n) +
                     " candidate sites");
  OptimiserResult r;
  const long evals0 = ev.evaluations();
  const State& base = ev.geometry().base;
  r.objective_none = ev.stats(base).objective;
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  r.value_alone = ev.objective_with_each(base, all);
  r.combinations = n_choose_k(n, k);
  if (k == 0) {
    r.best.objective = r.objective_none;
    r.evaluations = ev.evaluations() - evals0;
    return r;
  }
  r.method = opt.method;
  if (r.method == Method::kAuto)
    r.method = r.combinations <= opt.exhaustive_max_combinations ? Method::kExhaustive
                                                                 : Method::kGreedySwap;
  if (r.method == Method::kExhaustive) {
    r.best = exhaustive(ev, n, k);
    r.steps.push_back(r.best);
  } else {
    // Restarts: greedy from each of the best `restarts` single sites, then swaps; the first
    // start is plain greedy. The max statistic especially has local optima one swap cannot
    // leave.
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return r.value_alone[size_t(a)] < r.value_alone[size_t(b)];
    });
    const int starts = std::clamp(opt.restarts, 1, n);
    r.restarts = starts;
    r.exact = r.combinations <= 1.0;
    Memo memo(ev);
    for (int s = 0; s < starts; ++s) {
      std::vector<ChosenSet> steps;
      int swaps = 0;
      const ChosenSet g = greedy(ev, memo, n, k, order[size_t(s)], r.value_alone, steps);
      const ChosenSet b = swap_search(memo, n, g, opt.max_swap_passes, swaps);
      if (swaps > 0) steps.push_back(b);
      if (s == 0 || better(b.objective, r.best.objective)) {
        r.best = b;
        r.steps = steps;
        r.swaps = swaps;
        r.best_start = s;
      }
    }
  }
  for (size_t i = 0; i < r.best.sites.size(); ++i) {
    std::vector<int> rest = r.best.sites;
    rest.erase(rest.begin() + std::ptrdiff_t(i));
    r.value_without.push_back(ev.stats(ev.with(base, rest)).objective);
  }
  r.evaluations = ev.evaluations() - evals0;
  return r;
}

}  // namespace plnav::plan
