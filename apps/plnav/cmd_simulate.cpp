// `plnav simulate SCENARIO.yaml --out DIR [--seed N] [--no-noise]`: simulates a scenario and
// writes the files of a recording plus an experiment file for `plnav run`. docs/simulate.md.
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "command.hpp"
#include "plnav/core/error.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav::cli {
namespace {

struct SimulateArgs {
  std::string scenario, out;
  std::optional<long long> seed;
  bool no_noise = false;
};

void run_simulate(const SimulateArgs& a) {
  sim::Scenario sc = sim::load_scenario(a.scenario);
  if (a.seed) {
    if (*a.seed < 0) throw InputError("--seed must be >= 0");
    sc.seed = static_cast<uint64_t>(*a.seed);
  }
  std::cerr << fmt::format(
      "plnav simulate: {} from {} for {:.0f} s (settling {:.0f} s + drive {:.0f} s), {} PLs, "
      "seed {}\n",
      sc.name, sc.start.to_string(0), sc.total_s(), sc.settling_s, sc.duration_s,
      sc.pseudolites.size(), sc.seed);
  const sim::Simulation s = sim::simulate(sc, {.noise = !a.no_noise});
  const auto files = sim::write_simulation(sc, s, a.out);
  std::cerr << fmt::format("plnav simulate: {} rover / {} base epochs, {} IMU samples -> {}\n",
                           s.rover.obs.epochs.size(), s.base.obs.epochs.size(),
                           s.imu.samples.size(), a.out);
  for (const auto& f : files)
    std::cerr << "  " << f << "\n";
  // The truth of the receivers' 1 ms clock jumps (receiver class ublox), for checking what an
  // estimator reports (docs/simulate.md "Receiver classes").
  for (const auto* rx : {&s.rover, &s.base}) {
    std::string jumps;
    for (const sim::ClockJump& j : rx->clock_jumps)
      jumps += fmt::format("{}{} {:+.0f} ms", jumps.empty() ? "" : ", ", j.tag.to_string(1),
                           j.step_m / 299792.458);
    std::cerr << fmt::format(
        "plnav simulate: {} clock jumps: {}\n", rx == &s.rover ? "rover" : "base",
        jumps.empty() ? "none" : std::to_string(rx->clock_jumps.size()) + " (" + jumps + ")");
  }
}

void setup_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  app.add_option("scenario", args->scenario, "Scenario YAML (docs/simulate.md)")->required();
  app.add_option("--out", args->out, "Output folder (created)")->required();
  app.add_option("--seed", args->seed, "Random seed (overrides the scenario's seed)");
  app.add_flag("--no-noise", args->no_noise,
               "No multipath and no thermal noise (receiver clocks and the IMU model kept)");
  app.callback([args] { run_simulate(*args); });
}

const bool registered_simulate = register_command(
    {"simulate", "Simulate a scenario: RINEX rover/base, IMU, truth, PL config, experiment",
     &setup_simulate});

}  // namespace
}  // namespace plnav::cli
