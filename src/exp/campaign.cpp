/// @file campaign.cpp
/// One experiment over its own recording or over N re-simulated seeds.

#include "plnav/exp/campaign.hpp"

#include <filesystem>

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

void add_gaps(const SeedRun& run, CampaignResult& c) {
  for (const ConfigurationRun& r : run.configurations) {
    add_gap(r.config.name, r.lc, c.gaps);
    add_gap(r.config.name, r.tc, c.tc_gaps);
  }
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
  for (int k = 0; k < opt.seeds; ++k) {
    const uint64_t seed = e.seed + static_cast<uint64_t>(k);
    const std::string dir =
        (std::filesystem::path(opt.work_dir) / fmt::format("seed_{}", seed)).string();
    if (progress) progress(fmt::format("seed {} ({}/{}): simulating", seed, k + 1, opt.seeds));
    const Experiment sim = simulate_experiment(e.scenario, seed, dir);
    const Experiment ek = with_inputs_of(e, sim);
    const LoadedRecording rec = load_recording(ek);
    SeedRun run = run_experiment(ek, rec, [&](const std::string& m) {
      if (progress) progress(fmt::format("seed {}: {}", seed, m));
    });
    run.seed = seed;
    add_to_results(run, c.results);
    add_gaps(run, c);
    if (k == 0) c.first = std::move(run);
  }
  return c;
}

}  // namespace plnav::exp
