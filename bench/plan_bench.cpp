// `plnav plan` wall time: the issue's case (100 x 100 grid, 60 epochs, 200 candidates, k = 2,
// greedy + swap) and the scaling with grid points and candidates. Plain timings (one run each:
// a case takes seconds), printed as a table.
//   bench_plan_bench [--quick] [--candidates] [--issue] [--threads N] [--restarts R]
// (--issue: the issue's case only; --restarts: greedy + swap starts, default OptimiserOptions')
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <string>

#include <fmt/format.h>

#include "plnav/core/constants.hpp"
#include "plnav/plan/plan.hpp"

namespace plnav::plan {
namespace {

/// The default example's site: an n x n grid at 2 m, `epochs` epochs 60 s apart from 17:30
/// GPST on 2022-01-01, `n_cand` candidates on a ring 120-300 m out at 3-30 m height.
int g_restarts = OptimiserOptions{}.restarts;

PlanConfig bench_config(int n, int epochs, int n_cand, int k, int threads, Method method) {
  PlanConfig c;
  c.path = "bench";
  c.nav_file = std::string(PLNAV_SOURCE_DIR) + "/examples/parking_lot/brdc0010.22n";
  c.origin = {48.08, 11.638, 603.0};
  c.origin_ecef_m = ecef_from_llh(c.origin);
  c.area = AreaKind::kGrid;
  c.spacing_m = 2.0;
  c.east_min_m = c.north_min_m = -(n - 1);
  c.east_max_m = c.north_max_m = n - 1;
  c.start = GpsTime::from_calendar({2022, 1, 1, 17, 30, 0.0});
  c.step_s = 60.0;
  c.duration_s = 60.0 * (epochs - 1);
  c.geometry.max_gps = 4;
  c.geometry.elev_mask_rad = 15.0 * kDegToRad;
  const EnuFrame f(c.origin_ecef_m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> az(0.0, 2.0 * kPi), r(120.0, 300.0), up(3.0, 30.0);
  for (int i = 0; i < n_cand; ++i) {
    SiteSpec s;
    s.id = fmt::format("C{}", 1000 + i);
    const double a = az(rng), d = r(rng);
    s.enu_m = {d * std::sin(a), d * std::cos(a), up(rng)};
    s.ecef_m = f.ecef_from_enu(s.enu_m);
    c.candidates.push_back(s);
  }
  c.optimiser.k = k;
  c.optimiser.method = method;
  c.optimiser.restarts = g_restarts;
  c.threads = threads;
  return c;
}

void run_case(int n, int epochs, int n_cand, int k, int threads,
              Method method = Method::kGreedySwap) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const PlanRun run = run_plan(bench_config(n, epochs, n_cand, k, threads, method));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;  // all threads
  std::printf("%6zu %6zu %8zu %5zu %2d %-12s %9.2f %9.2f %9.2f %8.2f %10.3g %8.1f %6.3f -> %6.3f\n",
              run.points_enu_m.size(), run.epochs.size(), run.geometry.n_samples(),
              run.candidates.size(), k, to_string(run.result.method), run.geometry_s,
              run.optimise_s, wall, cpu, double(run.result.evaluations),
              run.result.evaluations / run.optimise_s / 1e6, run.none.objective,
              run.chosen.objective);
  std::fflush(stdout);
}

}  // namespace
}  // namespace plnav::plan

int main(int argc, char** argv) {
  bool quick = false, candidates_only = false, issue_only = false;
  int threads = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    if (!std::strcmp(argv[i], "--candidates")) candidates_only = true;
    if (!std::strcmp(argv[i], "--issue")) issue_only = true;
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    if (!std::strcmp(argv[i], "--restarts") && i + 1 < argc)
      plnav::plan::g_restarts = std::max(1, std::atoi(argv[++i]));
  }
  std::printf("threads %d; mean PDOP objective; greedy + swap (%d starts) unless marked\n", threads,
              plnav::plan::g_restarts);
  std::printf("%6s %6s %8s %5s %2s %-12s %9s %9s %9s %8s %10s %8s %s\n", "points", "epochs",
              "samples", "cands", "k", "method", "geom_s", "optim_s", "wall_s", "cpu_s", "evals",
              "Meval/s", "mean PDOP none -> chosen");
  using plnav::plan::run_case;
  if (quick) {
    run_case(30, 20, 60, 2, threads);
    return 0;
  }
  if (issue_only) {
    run_case(100, 60, 200, 2, threads);
    return 0;
  }
  if (!candidates_only) {
    run_case(100, 60, 200, 2, threads);  // the issue's case
    for (int n : {25, 50, 71})           // grid points: 625, 2500, 5041 (then 10000 above)
      run_case(n, 60, 200, 2, threads);
  }
  for (int c : {50, 100, 400})  // candidates
    run_case(100, 60, c, 2, threads);
  // What `auto` would do with 50 candidates (C(50, 2) = 1225 <= 5000): enumerate.
  run_case(100, 60, 50, 2, threads, plnav::plan::Method::kExhaustive);
  return 0;
}
