// `plnav merge RESULTS.json... --out DIR`: the results of separate jobs (e.g. the tasks of a job
// array, each `plnav run --seeds N --seed-offset K`) as one campaign: every seed's metrics are
// concatenated per configuration and algorithm, and the table, results.json/.md/.csv are
// recomputed from them (docs/run.md "Campaigns beyond one machine").
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/eval/results.hpp"

namespace plnav::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

ExperimentResults read_results(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "cannot open");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("not JSON: ") + e.what());
  }
  return results_from_json(j, path);
}

void run_merge(const MergeArgs& a) {
  ExperimentResults all;
  for (size_t k = 0; k < a.inputs.size(); ++k) {
    const ExperimentResults r = read_results(a.inputs[k]);
    if (k == 0) {
      all.experiment = r.experiment;
    } else if (r.experiment != all.experiment) {
      throw InputError(a.inputs[k], 0,
                       fmt::format("experiment '{}' differs from '{}' of {}", r.experiment,
                                   all.experiment, a.inputs[0]));
    }
    merge_results(all, r);
  }
  std::filesystem::create_directories(a.out);
  const std::filesystem::path d(a.out);
  write_text_file((d / "results.json").string(), results_json(all).dump(2) + "\n");
  write_text_file((d / "results.md").string(), results_markdown(all));
  write_text_file((d / "results.csv").string(), results_csv(all));
  std::cout << results_text(all)
            << fmt::format(
                   "merged {} file(s), {} seed(s): {}/results.json, results.md, "
                   "results.csv\n",
                   a.inputs.size(), all.seeds(), a.out)
            << std::flush;
  if (!std::cout) throw InputError("cannot write the table to standard output");
}

void setup_merge(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  app.add_option("results", a->inputs, "results.json files of plnav run (or plnav merge)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", a->out, "Output folder for the merged results")->required();
  app.callback([a] { run_merge(*a); });
}

const bool registered_merge = register_command(
    {"merge", "Merge results.json files of separate runs (seeds) into one table", &setup_merge});

}  // namespace
}  // namespace plnav::cli
