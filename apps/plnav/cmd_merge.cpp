// `plnav merge RESULTS.json... --out DIR`: the results of separate jobs (e.g. the tasks of a job
// array, each `plnav run --seeds N --seed-offset K`) as one campaign: every seed's metrics are
// collected per configuration and algorithm in seed order (whatever the order of the files), a
// seed in two files is refused, and the table, results.json/.md/.csv are recomputed from them
// (docs/run.md "Campaigns beyond one machine").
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
  std::vector<ResultsFile> files;
  for (const std::string& path : a.inputs)
    files.push_back({path, read_results(path)});
  // A seed in two files is refused there, naming both files and the seed.
  const ExperimentResults all = merge_result_files(files);
  // Entries without seed numbers (a run of one recording) cannot tell: the same file under two
  // names (a/results.json, ./a/results.json) is still the same run twice.
  for (size_t k = 1; k < a.inputs.size(); ++k) {
    std::error_code ek;
    const std::filesystem::path id = std::filesystem::weakly_canonical(a.inputs[k], ek);
    for (size_t i = 0; i < k && !ek; ++i) {
      std::error_code ei;
      if (std::filesystem::weakly_canonical(a.inputs[i], ei) == id && !ei)
        throw InputError(
            a.inputs[k], 0,
            fmt::format("given twice (also as {}): its runs would count twice", a.inputs[i]));
    }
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
