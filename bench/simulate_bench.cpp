// Cost of the simulator's receiver classes (issue 18: <= 20 % of `plnav simulate` on the
// default): simulate() of examples/parking_lot with its ublox receivers against the same scenario
// with both receivers of class ideal (the code path before classes: white Doppler, given
// clock), and write_simulation() (the files plnav simulate writes). Also prints the clock jumps
// the default has over seeds 1..20 (a u-blox clock starts anywhere in +-0.5 ms).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace {

using plnav::sim::ReceiverClass;
using plnav::sim::Scenario;

Scenario default_scenario() {
  return plnav::sim::load_scenario(std::string(PLNAV_SOURCE_DIR) +
                                   "/examples/parking_lot/scenario.yaml");
}

/// The default with both receivers of class ideal, everything else (multipath, C/N0) the same.
Scenario ideal_scenario() {
  Scenario sc = default_scenario();
  for (auto* e : {&sc.rover_errors, &sc.base_errors}) {
    e->receiver_class = ReceiverClass::kIdeal;
    e->doppler = {};
    e->clock_class = {};
    e->clock = {};
  }
  return sc;
}

void simulate_only(benchmark::State& state, const Scenario& sc) {
  for (auto _ : state) {
    const plnav::sim::Simulation s = plnav::sim::simulate(sc);
    benchmark::DoNotOptimize(s.rover.obs.epochs.data());
  }
}

void BM_SimulateDefaultUblox(benchmark::State& s) {
  simulate_only(s, default_scenario());
}
void BM_SimulateDefaultIdeal(benchmark::State& s) {
  simulate_only(s, ideal_scenario());
}

void BM_SimulateAndWriteDefault(benchmark::State& state) {
  const Scenario sc = default_scenario();
  const std::string dir =
      (std::filesystem::temp_directory_path() / "plnav_simulate_bench").string();
  for (auto _ : state)
    plnav::sim::write_simulation(sc, plnav::sim::simulate(sc), dir);
}

BENCHMARK(BM_SimulateDefaultUblox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateDefaultIdeal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateAndWriteDefault)->Unit(benchmark::kMillisecond);

void print_jumps() {
  Scenario sc = default_scenario();
  int seeds_with = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    sc.seed = seed;
    const plnav::sim::Simulation s = plnav::sim::simulate(sc);
    const size_t n = s.rover.clock_jumps.size() + s.base.clock_jumps.size();
    seeds_with += n > 0;
    std::printf(
        "seed %2llu: rover b0 %+11.1f m d %+7.2f m/s, base b0 %+11.1f m d %+7.2f m/s, "
        "%zu rover / %zu base jumps\n",
        static_cast<unsigned long long>(seed), s.rover.clock_bias_m.front(),
        s.rover.clock_drift_m_s.front(), s.base.clock_bias_m.front(),
        s.base.clock_drift_m_s.front(), s.rover.clock_jumps.size(), s.base.clock_jumps.size());
  }
  std::printf("seeds 1..20 with a clock jump: %d\n", seeds_with);
}

}  // namespace

int main(int argc, char** argv) {
  print_jumps();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
