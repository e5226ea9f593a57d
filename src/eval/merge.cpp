/// @file merge.cpp
/// The results of separate jobs (plnav merge) as one campaign: per-seed entries ordered by
/// their seed numbers, a seed twice refused.

#include <algorithm>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include "plnav/core/error.hpp"
#include "plnav/eval/results.hpp"

namespace plnav {

namespace {

// Orders a's entries by seed number; a seed twice is an InputError.
void sort_by_seed(AlgResult& a, const std::string& config) {
  std::vector<size_t> idx(a.per_seed.size());
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::stable_sort(idx.begin(), idx.end(),
                   [&](size_t x, size_t y) { return a.seeds[x] < a.seeds[y]; });
  for (size_t k = 1; k < idx.size(); ++k)
    if (a.seeds[idx[k]] == a.seeds[idx[k - 1]])
      throw InputError(
          fmt::format("merge: seed {} twice in {} {}", a.seeds[idx[k]], config, a.alg));
  std::vector<Metrics> m;
  std::vector<uint64_t> s;
  for (size_t i : idx)
    m.push_back(a.per_seed[i]), s.push_back(a.seeds[i]);
  a.per_seed = std::move(m);
  a.seeds = std::move(s);
}

bool numbered(const AlgResult& a) {
  return a.seeds.size() == a.per_seed.size();
}

}  // namespace

void merge_results(ExperimentResults& into, const ExperimentResults& from) {
  for (const ConfigurationResult& c : from.configurations) {
    ConfigurationResult& dst = into.configuration(c.name, c.signals);
    for (const AlgResult& a : c.algs) {
      AlgResult& d = dst.alg(a.alg);
      if (!d.per_seed.empty() && !a.per_seed.empty() && numbered(d) != numbered(a))
        throw InputError(fmt::format(
            "merge: {} {}: entries with seed numbers merged with entries without", c.name, a.alg));
      const bool with_seeds = (d.per_seed.empty() || numbered(d)) && numbered(a);
      d.per_seed.insert(d.per_seed.end(), a.per_seed.begin(), a.per_seed.end());
      if (with_seeds) {
        d.seeds.insert(d.seeds.end(), a.seeds.begin(), a.seeds.end());
        sort_by_seed(d, c.name);
      }
    }
  }
}

namespace {

// Every seed number of a run, over all its configurations and algorithms.
std::vector<uint64_t> seeds_of(const ExperimentResults& r, bool& any_entry) {
  std::vector<uint64_t> all;
  any_entry = false;
  for (const ConfigurationResult& c : r.configurations)
    for (const AlgResult& a : c.algs) {
      any_entry = any_entry || !a.per_seed.empty();
      all.insert(all.end(), a.seeds.begin(), a.seeds.end());
    }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

}  // namespace

ExperimentResults merge_result_files(const std::vector<ResultsFile>& files) {
  ExperimentResults all;
  std::map<uint64_t, const std::string*> owner;  // seed -> file that brought it
  const ResultsFile* first_numbered = nullptr;
  const ResultsFile* first_plain = nullptr;
  for (size_t k = 0; k < files.size(); ++k) {
    const ResultsFile& f = files[k];
    if (k == 0) {
      all.experiment = f.results.experiment;
    } else if (f.results.experiment != all.experiment) {
      throw InputError(f.path, 0,
                       fmt::format("experiment '{}' differs from '{}' of {}", f.results.experiment,
                                   all.experiment, files[0].path));
    }
    bool any_entry = false;
    const std::vector<uint64_t> seeds = seeds_of(f.results, any_entry);
    if (any_entry) (seeds.empty() ? first_plain : first_numbered) = &f;
    if (first_plain && first_numbered)
      throw InputError(f.path, 0,
                       fmt::format("{} carries seed numbers and {} does not: results of plnav "
                                   "run --seeds merge only with their own kind",
                                   first_numbered->path, first_plain->path));
    for (const uint64_t s : seeds) {
      const auto [it, fresh] = owner.emplace(s, &f.path);
      if (!fresh)
        throw InputError(f.path, 0,
                         fmt::format("seed {} is in both {} and {} (the same run given twice, or "
                                     "a glob that also caught an earlier merged folder)",
                                     s, *it->second, f.path));
    }
    merge_results(all, f.results);
  }
  return all;
}

}  // namespace plnav
