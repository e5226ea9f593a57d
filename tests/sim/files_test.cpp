// The files `plnav simulate` writes: RINEX re-reads with the simulated values, the PL config
// loads, same seed gives the same bytes, another seed different noise.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/gnss/pl_config.hpp"
#include "plnav/io/truth.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav::sim {
namespace {

Scenario example(double duration_s = 20.0) {
  Scenario sc = load_scenario(test::source_path("examples/parking_lot/scenario.yaml"));
  // A short recording keeps the test fast; the manoeuvres are cut to fit.
  sc.settling_s = 5.0;
  sc.duration_s = duration_s;
  sc.trajectory.segments = {ManoeuvreSegment::speed_change(3.0, 6.0),
                            ManoeuvreSegment::cruise(duration_s - 6.0)};
  return sc;
}

TEST(SimFiles, RinexRereadsWithTheSimulatedValues) {
  PLNAV_DATA_OR_SKIP(data, "igs_brdc_2022001");
  const Scenario sc = example();
  const Simulation sim = simulate(sc);
  const auto dir = test::temp_dir("sim_files_reread");
  write_simulation(sc, sim, dir.string());
  for (const auto* rx : {&sim.rover, &sim.base}) {
    const std::string name = rx == &sim.rover ? "rover.obs" : "base.obs";
    const RinexObs back = read_rinex_obs((dir / name).string());
    ASSERT_EQ(back.epochs.size(), rx->obs.epochs.size());
    EXPECT_EQ(back.header.marker_name, rx->obs.header.marker_name);
    EXPECT_EQ(back.header.obs_types.at('E').size(), 4u);
    for (size_t k = 0; k < back.epochs.size(); ++k) {
      EXPECT_EQ(back.epochs[k].time - rx->obs.epochs[k].time, 0.0);
      ASSERT_EQ(back.epochs[k].sats.size(), rx->obs.epochs[k].sats.size());
      for (size_t i = 0; i < back.epochs[k].sats.size(); ++i) {
        const auto& a = back.epochs[k].sats[i];
        const auto& b = rx->obs.epochs[k].sats[i];
        EXPECT_EQ(a.sat, b.sat);
        // F14.3: values come back to the printed 0.5e-3 (plus the double's own rounding).
        for (size_t j = 0; j < 4; ++j)
          EXPECT_NEAR(a.values[j].value, b.values[j].value, 5.1e-4);
      }
    }
  }
  // Both PLs are tracked at every epoch (ground transmitters: no elevation mask).
  for (const auto& e : sim.rover.obs.epochs) {
    int pls = 0;
    for (const auto& s : e.sats)
      pls += s.sat.sys == GnssSystem::kGalileo;
    EXPECT_EQ(pls, 2);
  }
  const PlConfig pl = load_pl_config((dir / "pl.yaml").string());
  ASSERT_EQ(pl.pseudolites.size(), 2u);
  EXPECT_EQ(pl.pseudolites[0].id, "PL01");
  EXPECT_LT((pl.pseudolites[1].position_ecef_m - sc.pseudolites[1].position_ecef_m).norm(), 1e-3);
  const auto truth = read_truth_csv((dir / "truth.csv").string());
  ASSERT_EQ(truth.size(), sim.truth.size());
  EXPECT_LT((truth.back().p_ant_ecef_m - sim.truth.back().p_ant_ecef_m).norm(), 1e-3);
  EXPECT_TRUE(std::filesystem::exists(dir / "brdc0010.22n"));
  EXPECT_TRUE(std::filesystem::exists(dir / "experiment.yaml"));
}

TEST(SimFiles, SameSeedSameBytesOtherSeedOtherNoise) {
  PLNAV_DATA_OR_SKIP(data, "igs_brdc_2022001");
  Scenario sc = example(10.0);
  const auto d1 = test::temp_dir("sim_files_seed_a"), d2 = test::temp_dir("sim_files_seed_b"),
             d3 = test::temp_dir("sim_files_seed_c");
  write_simulation(sc, simulate(sc), d1.string());
  write_simulation(sc, simulate(sc), d2.string());
  sc.seed += 1;  // alone: the IMU seed follows it
  write_simulation(sc, simulate(sc), d3.string());
  for (const char* f :
       {"rover.obs", "base.obs", "imu.csv", "truth.csv", "pl.yaml", "experiment.yaml"}) {
    EXPECT_EQ(test::read_file(d1 / f), test::read_file(d2 / f)) << f;
  }
  EXPECT_NE(test::read_file(d1 / "rover.obs"), test::read_file(d3 / "rover.obs"));
  EXPECT_NE(test::read_file(d1 / "imu.csv"), test::read_file(d3 / "imu.csv"));
  EXPECT_EQ(test::read_file(d1 / "truth.csv"),
            test::read_file(d3 / "truth.csv"));  // truth has no noise
}

}  // namespace
}  // namespace plnav::sim
