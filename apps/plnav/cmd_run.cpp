// `plnav run [EXPERIMENT.yaml | SCENARIO.yaml] [--out DIR] [--seeds N] [--no-base]`: LS and FGO for
// every signal configuration of an experiment, evaluated against the truth (docs/run.md). A
// scenario file is simulated into <out>/data and run as the experiment the simulator writes.
// Without a file: the shipped default examples/parking_lot/, simulated on the fly when its data
// files are absent.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/campaign.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/simulate_experiment.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav::cli {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string experiment, out;
  int seeds = 0;
  int jobs = 0;  ///< 0: one per core.
  int seed_offset = 0;
  bool quiet = false;
  bool no_base = false;  ///< --no-base: Experiment::use_base false (undifferenced).
};

std::string executable_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

/// The experiment to run and the output folder. The default example is simulated into
/// <out>/data when its own folder has no experiment.yaml with data.
exp::Experiment resolve_experiment(const RunArgs& a, std::string& out,
                                   const exp::ProgressFn& progress) {
  if (!a.experiment.empty() && exp::run_file_kind(a.experiment) == exp::RunFileKind::kScenario) {
    const sim::Scenario sc = sim::load_scenario(a.experiment);
    out = !a.out.empty() ? a.out : "out/" + sc.name;
    const std::string data = (fs::path(out) / "data").string();
    progress("simulating the scenario " + a.experiment + " into " + data);
    return exp::simulate_experiment(a.experiment, std::nullopt, data);
  }
  if (!a.experiment.empty()) {
    exp::Experiment e = exp::load_experiment(a.experiment);
    out = !a.out.empty() ? a.out : !e.outputs.dir.empty() ? e.outputs.dir : "out/" + e.name;
    return e;
  }
  const std::string exe = executable_path();
  const std::string dir = exp::find_default_example(exe);
  if (dir.empty()) {
    std::string looked;
    for (const std::string& c : exp::default_example_candidates(exe))
      looked += (looked.empty() ? "" : ", ") + c;
    throw InputError(
        "no experiment given and the shipped default examples/parking_lot/ was not "
        "found (looked in " +
        looked + "; cmake --install puts it under <prefix>/share/plnav/examples)");
  }
  const fs::path shipped = fs::path(dir) / "experiment.yaml";
  std::error_code ec;
  if (fs::is_regular_file(shipped, ec)) {
    exp::Experiment e = exp::load_experiment_unchecked_files(shipped.string());
    if (exp::inputs_exist(e)) {
      out = !a.out.empty() ? a.out : "out/" + e.name;
      return exp::load_experiment(shipped.string());
    }
  }
  const std::string scenario = (fs::path(dir) / "scenario.yaml").string();
  const sim::Scenario sc = sim::load_scenario(scenario);
  out = !a.out.empty() ? a.out : "out/" + sc.name;
  const std::string data = (fs::path(out) / "data").string();
  progress("simulating the default " + scenario + " into " + data);
  return exp::simulate_experiment(scenario, std::nullopt, data);
}

void print_gaps(const exp::CampaignResult& c) {
  auto print = [](const auto& all, const char* label) {
    for (const auto& [name, gaps] : all) {
      long n = 0;
      double mae = 0, mx = 0;
      for (const exp::GapReport& g : gaps) {
        if (g.epochs == 0) continue;
        n += g.epochs, mae += g.mae_3d_m * g.epochs, mx = std::max(mx, g.max_3d_m);
      }
      if (n == 0) continue;
      std::cout << fmt::format(
          "{}: {} evaluated epoch(s) without an LS position; {} 3D error there: mean {:.2f} m, "
          "max {:.2f} m\n",
          name, n, label, mae / n, mx);
    }
  };
  print(c.gaps, "FGO");
  print(c.lc_doppler_gaps, "LC+D");
  print(c.tc_gaps, "TC");
}

void run(const RunArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  const exp::ProgressFn progress = [&](const std::string& m) {
    if (a.quiet) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::cerr << fmt::format("plnav run [{:6.2f} s] {}\n", s, m);
  };
  if (a.seeds < 0) throw InputError("--seeds: must be >= 0");
  std::string out;
  exp::Experiment e = resolve_experiment(a, out, progress);
  if (a.no_base && e.use_base) {  // the base files stay on disk, unread (docs/run.md)
    e.use_base = false;
    exp::apply_undifferenced_defaults(e);
  }
  progress(fmt::format("experiment '{}' ({}), {} configuration(s), output {}", e.name, e.path,
                       e.configurations.size(), out));
  // Every key with the value that runs (docs/run.md "Keys"); it loads back as an experiment.
  if (!a.quiet) std::cerr << "plnav run: resolved experiment\n" << exp::describe_experiment(e);
  exp::CampaignOptions opt;
  opt.seeds = a.seeds;
  opt.seed_offset = a.seed_offset;
  if (a.jobs < 0) throw InputError("--jobs: must be >= 0 (0: one per core)");
  opt.jobs =
      a.jobs > 0 ? a.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  opt.work_dir = (fs::path(out) / "seeds").string();
  const exp::CampaignResult c = exp::run_campaign(e, opt, progress);
  progress("writing results");
  exp::write_campaign_outputs(e, c, out);
  std::cout << results_text(c.results);
  print_gaps(c);
  std::cout << fmt::format("results: {}/results.json, results.md, results.csv\n", out)
            << std::flush;
  if (!std::cout)
    throw std::runtime_error(std::string("cannot write the table to standard output: ") +
                             std::strerror(errno));
  progress("done");
}

/// A whole number >= 0 (at most INT_MAX, decimal digits only), checked on the option's text:
/// CLI11 alone would take an empty value (`--jobs ""`, an unset $SLURM_CPUS_PER_TASK) as 0.
CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty()) return "empty value: needs a whole number >= 0";
        int v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec == std::errc::result_out_of_range || (ec == std::errc() && v < 0))
          return "'" + s + "' is not a whole number in [0, " +
                 std::to_string(std::numeric_limits<int>::max()) + "]";
        if (ec != std::errc() || end != s.data() + s.size())
          return "'" + s + "' is not a whole number >= 0";
        // CLI11 converts with base 0 afterwards: 010 would be read as octal 8.
        if (s.size() > 1 && s[0] == '0') return "'" + s + "': no leading zeros";
        return {};
      },
      "INT>=0");
}

void setup_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  app.add_option("experiment", a->experiment,
                 "Experiment YAML, or a scenario YAML (simulated into <out>/data first; told "
                 "apart by its keys). Default: the shipped examples/parking_lot, simulated on "
                 "the fly when its data are absent");
  app.add_option("--out", a->out, "Output folder (default out/<experiment name>/)");
  app.add_option("--seeds", a->seeds,
                 "Re-simulate the experiment's scenario with N seeds (seed, seed+1, ...) and "
                 "report mean +- std")
      ->check(whole_number())
      ->capture_default_str();
  app.add_option("--jobs", a->jobs,
                 "Seeds run at once with --seeds (threads; 0 = one per core). The results are "
                 "the same bytes for any value")
      ->check(whole_number())
      ->capture_default_str();
  app.add_option("--seed-offset", a->seed_offset,
                 "With --seeds: start at the experiment's seed + this (job arrays, docs/run.md)")
      ->check(whole_number())
      ->capture_default_str();
  app.add_flag("--no-base", a->no_base,
               "Ignore the base station (use_base: false): LS is SPP, TC undifferenced (TC-UD), "
               "with every seed of --seeds too");
  app.add_flag("--quiet", a->quiet, "No progress messages on stderr");
  app.callback([a] { run(*a); });
}

const bool registered_run = register_command(
    {"run", "Run an experiment or a scenario: LS and FGO per signal configuration, evaluated",
     &setup_run});

}  // namespace
}  // namespace plnav::cli
