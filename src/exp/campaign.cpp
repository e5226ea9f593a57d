/// @file campaign.cpp
/// One experiment over its own recording or over N re-simulated seeds.

#include "plnav/exp/campaign.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/exp/simulate_experiment.hpp"

namespace plnav::exp {
namespace {

using Gaps = std::vector<std::pair<std::string, std::vector<GapReport>>>;

void add_gap(const std::string& name, const FusedRun& f, Gaps& gaps) {
  if (!f.ran()) return;
  auto it = std::find_if(gaps.begin(), gaps.end(), [&](const auto& g) { return g.first == name; });
  if (it == gaps.end()) {
    gaps.push_back({name, {}});
    it = std::prev(gaps.end());
  }
  it->second.push_back(f.gap);
}

void add_consistency(const std::string& name, const FusedRun& f, CampaignResult& c) {
  if (!f.consistency.ran) return;
  auto& all = c.tc_consistency;
  auto it = std::find_if(all.begin(), all.end(), [&](const auto& g) { return g.first == name; });
  if (it == all.end()) {
    all.push_back({name, {}});
    it = std::prev(all.end());
  }
  it->second.push_back(f.consistency);
}

void add_gaps(const SeedRun& run, CampaignResult& c) {
  for (const ConfigurationRun& r : run.configurations) {
    add_gap(r.config.name, r.lc, c.gaps);
    add_gap(r.config.name, r.tc, c.tc_gaps);
    add_gap(r.config.name, r.lc_doppler, c.lc_doppler_gaps);
    add_consistency(r.config.name, r.tc, c);
  }
}

/// Adds a seed's metrics to c.results with its seed number on every entry it appended.
void add_seed_to_results(const SeedRun& run, ExperimentResults& results) {
  add_to_results(run, results);
  for (ConfigurationResult& cr : results.configurations)
    for (AlgResult& a : cr.algs)
      while (a.seeds.size() < a.per_seed.size())
        a.seeds.push_back(run.seed);
}

/// Simulates and runs seed number k (seed e.seed + k) in its own folder under opt.work_dir.
SeedRun run_seed(const Experiment& e, const CampaignOptions& opt, int k, const ProgressFn& say) {
  const uint64_t seed = e.seed + static_cast<uint64_t>(opt.seed_offset) + static_cast<uint64_t>(k);
  const std::string dir =
      (std::filesystem::path(opt.work_dir) / fmt::format("seed_{}", seed)).string();
  say(fmt::format("seed {} ({}/{}): simulating", seed, k + 1, opt.seeds));
  const Experiment sim = simulate_experiment(e.scenario, seed, dir);
  const Experiment ek = with_inputs_of(e, sim);
  const LoadedRecording rec = load_recording(ek);
  SeedRun run = run_experiment(
      ek, rec, [&](const std::string& m) { say(fmt::format("seed {}: {}", seed, m)); });
  run.seed = seed;
  return run;
}

}  // namespace

CampaignResult run_campaign(const Experiment& e, const CampaignOptions& opt,
                            const ProgressFn& progress) {
  CampaignResult c;
  c.results.experiment = e.name;
  if (opt.seeds <= 0) {
    if (progress) progress("reading " + e.inputs.rover_obs + " and the other inputs");
    const LoadedRecording rec = load_recording(e);
    c.first = run_experiment(e, rec, progress);
    add_to_results(c.first, c.results);
    add_gaps(c.first, c);
    return c;
  }
  if (e.scenario.empty()) {
    throw InputError(e.path, 0,
                     "--seeds needs the scenario the experiment was simulated from ('scenario' "
                     "key)");
  }
  if (opt.seed_offset < 0)
    throw InputError("--seed-offset: must be >= 0 (got " + std::to_string(opt.seed_offset) + ")");
  if (opt.jobs < 1) throw InputError("--jobs: must be >= 1 (got " + std::to_string(opt.jobs) + ")");
  // Seeds run in batches of `jobs` threads; each batch is aggregated in seed order, so the
  // results equal a serial run's and at most `jobs` runs are held in memory at once.
  std::mutex progress_mutex;
  const ProgressFn say = [&](const std::string& m) {
    if (!progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress(m);
  };
  for (int k0 = 0; k0 < opt.seeds; k0 += opt.jobs) {
    const int n = std::min(opt.jobs, opt.seeds - k0);
    std::vector<SeedRun> runs(static_cast<size_t>(n));
    std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
    const auto one = [&](int i) {
      try {
        runs[static_cast<size_t>(i)] = run_seed(e, opt, k0 + i, say);
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    };
    if (n == 1) {
      one(0);
    } else {
      std::vector<std::thread> pool;
      for (int i = 0; i < n; ++i)
        pool.emplace_back(one, i);
      for (std::thread& t : pool)
        t.join();
    }
    for (int i = 0; i < n; ++i) {
      if (errors[static_cast<size_t>(i)]) std::rethrow_exception(errors[static_cast<size_t>(i)]);
      SeedRun& run = runs[static_cast<size_t>(i)];
      add_seed_to_results(run, c.results);
      add_gaps(run, c);
      if (k0 + i == 0) c.first = std::move(run);
    }
  }
  return c;
}

}  // namespace plnav::exp
