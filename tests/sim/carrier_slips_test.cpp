// The simulator's carrier phase against its own truth (SimulatedReceiver::carrier_truth): a new
// arc (new integer ambiguity, LLI bit 0) at every re-acquisition after a sky-mask or PL
// blocking stretch, random slips at low C/N0 at the rate of the slip model, the unflagged
// share, half-cycle offsets of exactly 0.5 cycle under LLI bit 1, the carrier-multipath cap,
// and --no-noise without random carrier errors. Model: docs/simulate.md "Carrier phase, slips
// and LLI".
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/rinex/rinex_obs.hpp"
#include "plnav/sim/carrier_tracking.hpp"
#include "plnav/sim/scenario.hpp"
#include "plnav/sim/simulate.hpp"

namespace plnav::sim {
namespace {

const std::string kSimSlipGarage = test::source_path("examples/parking_garage/scenario.yaml");

/// Value index of L1C and S1C in the simulator's C1C L1C D1C S1C columns.
constexpr size_t kSimSlipL1 = 1, kSimSlipS1 = 3;

/// The garage with its carrier loop at low C/N0 (satellites 18..24 dB-Hz, PLs 20..24): random
/// slips at a rate a 180 s recording resolves (per-epoch probabilities 1e-3 .. 0.6).
Scenario sim_slip_low_cn0() {
  Scenario sc = load_scenario(kSimSlipGarage);
  sc.cn0.sat_zenith_dbhz = 24.0;
  sc.cn0.sat_horizon_dbhz = 18.0;
  sc.cn0.pl_at_ref_dbhz = 22.0;
  sc.cn0.pl_min_dbhz = 20.0;
  sc.cn0.pl_max_dbhz = 24.0;
  return sc;
}

/// L1C and LLI of sat at epoch k, or nullptr.
const ObsValue* sim_slip_phase(const SimulatedReceiver& r, size_t k, const SatId& sat) {
  for (const auto& s : r.obs.epochs[k].sats)
    if (s.sat == sat) return &s.values[kSimSlipL1];
  return nullptr;
}

/// Phase minus code (cycles) of sat at epoch k of r (NaN if absent). Noise-free, this is the
/// ambiguity minus 2 I / lambda: receiver clock, geometry and troposphere cancel.
double sim_slip_phase_minus_code(const SimulatedReceiver& r, size_t k, const SatId& sat) {
  for (const auto& s : r.obs.epochs[k].sats)
    if (s.sat == sat) return s.values[kSimSlipL1].value - s.values[0].value / l1_wavelength_m();
  return std::nan("");
}

const CarrierTruth* sim_slip_truth(const SimulatedReceiver& r, size_t k, const SatId& sat) {
  for (const auto& t : r.carrier_truth[k])
    if (t.sat == sat) return &t;
  return nullptr;
}

TEST(SimSlip, SkyMaskAndPlBlockingStartOneNewArcWithLliBit0) {
  const Scenario sc = load_scenario(kSimSlipGarage);
  const Simulation sim = simulate(sc, {.noise = false});  // no random carrier errors
  const SimulatedReceiver& rov = sim.rover;
  const SimulatedReceiver& base = sim.base;
  ASSERT_EQ(rov.obs.epochs.size(), base.obs.epochs.size());  // no outages in the garage
  ASSERT_EQ(rov.carrier_truth.size(), rov.obs.epochs.size());
  const SatId ref = *SatId::parse("G29");  // 88 deg: received throughout (README.md)
  int reacquisitions = 0, pl_reacquisitions = 0;
  std::map<int, bool> seen;
  for (size_t k = 0; k < rov.obs.epochs.size(); ++k) {
    ASSERT_NE(sim_slip_phase(rov, k, ref), nullptr) << k;
    for (size_t i = 0; i < rov.obs.epochs[k].sats.size(); ++i) {
      const SatId sat = rov.obs.epochs[k].sats[i].sat;
      const CarrierTruth& t = rov.carrier_truth[k][i];
      ASSERT_EQ(t.sat, sat);
      const bool present_before = k > 0 && sim_slip_phase(rov, k - 1, sat) != nullptr;
      const bool reacquired = !present_before && seen[sat.index()];
      const int lli = rov.obs.epochs[k].sats[i].values[kSimSlipL1].lli;
      // Without noise the LLI says exactly "re-acquired": a new arc after a gap, bit 0, and
      // nothing else (no random slip, no half cycle).
      EXPECT_EQ(t.new_arc, !present_before) << sat.to_string() << " epoch " << k;
      EXPECT_EQ(lli, reacquired ? kLliSlip : 0) << sat.to_string() << " epoch " << k;
      EXPECT_EQ(t.slip_cycles, 0);
      EXPECT_EQ(t.half_cycle, 0.0);
      seen[sat.index()] = true;
      if (!reacquired || sat == ref) continue;
      ++reacquisitions;
      if (sat.sys != GnssSystem::kGps) ++pl_reacquisitions;
      // DD (rover - base, sat - ref) of phase minus code: the DD ambiguity, plus the DD of
      // -2 I / lambda, which over the 105 m baseline is < 1e-3 cycles and changes by far less
      // across a gap of seconds. Its step over the gap is the truth's DD ambiguity step, an
      // integer.
      size_t j = k - 1;
      while (j > 0 && sim_slip_phase(rov, j, sat) == nullptr)
        --j;
      ASSERT_NE(sim_slip_phase(rov, j, sat), nullptr) << sat.to_string();
      auto dd = [&](size_t e) {
        return (sim_slip_phase_minus_code(rov, e, sat) - sim_slip_phase_minus_code(rov, e, ref)) -
               (sim_slip_phase_minus_code(base, e, sat) - sim_slip_phase_minus_code(base, e, ref));
      };
      const double step = dd(k) - dd(j);
      const double truth_step = sim_slip_truth(rov, k, sat)->ambiguity_cycles -
                                sim_slip_truth(rov, j, sat)->ambiguity_cycles;
      EXPECT_EQ(truth_step, std::round(truth_step));
      EXPECT_NE(truth_step, 0.0);  // two draws in [1e5, 1.1e6): equal with probability 1e-6
      EXPECT_NEAR(step, truth_step, 1e-3) << sat.to_string() << " epoch " << k;
      EXPECT_NEAR(step, std::round(step), 1e-3);
    }
  }
  std::cout << "garage rover re-acquisitions: " << reacquisitions << " (" << pl_reacquisitions
            << " PL)\n";
  // The garage's sky-mask windows hide and give back several satellites; PL02 comes back
  // once, after its rover_blocked window (drive 75..95 s).
  EXPECT_GE(reacquisitions, 4);
  EXPECT_EQ(pl_reacquisitions, 1);
  const SatId pl02 = sc.pseudolites[1].sat;
  const size_t k95 = static_cast<size_t>(std::lround(sc.settling_s + 95.0));
  EXPECT_EQ(sim_slip_phase(rov, k95 - 1, pl02), nullptr);
  ASSERT_NE(sim_slip_phase(rov, k95, pl02), nullptr);
  EXPECT_EQ(sim_slip_phase(rov, k95, pl02)->lli, kLliSlip);
}

TEST(SimSlip, ModelClosedForm) {
  CarrierTracking c;
  c.random_slips = true;
  c.pll_bandwidth_hz = 10.0;
  c.pll_integration_s = 0.02;
  // 20 dB-Hz = 100 Hz: sigma^2 = 10/100 (1 + 1/(2 * 0.02 * 100)) = 0.125 rad^2, rho = 2,
  // I0(2) = 2.2795853, T = pi^2 * 2 * 2.2795853^2 / 20 = 5.12875 s.
  EXPECT_NEAR(pll_phase_jitter_rad(c, 20.0), std::sqrt(0.125), 1e-12);
  EXPECT_NEAR(mean_time_between_slips_s(c, 20.0), 5.12875, 1e-4);
  EXPECT_NEAR(cycle_slip_probability(c, 20.0, 1.0), -std::expm1(-1.0 / 5.12875), 1e-5);
  // The asymptotic branch (rho > 50): against the library Bessel function, 1e-5 relative.
  for (double cn0 : {34.0, 37.0}) {
    const double s = pll_phase_jitter_rad(c, cn0);
    const double rho = 1.0 / (4.0 * s * s);
    ASSERT_GT(rho, 50.0);
    const double i0 = std::cyl_bessel_i(0.0, rho);
    const double t = kPi * kPi * rho * i0 * i0 / (2.0 * c.pll_bandwidth_hz);
    EXPECT_NEAR(mean_time_between_slips_s(c, cn0) / t, 1.0, 1e-5) << cn0;
  }
  // Steep below the K&H 15 deg rule of thumb, negligible at the scenarios' >= 30 dB-Hz.
  EXPECT_GT(cycle_slip_probability(c, 20.0, 1.0), 0.1);
  EXPECT_LT(cycle_slip_probability(c, 30.0, 1.0), 1e-9);
  c.random_slips = false;
  EXPECT_EQ(cycle_slip_probability(c, 15.0, 1.0), 0.0);
}

TEST(SimSlip, LowCn0SlipRateAndUnflaggedShareWithinBinomialBounds) {
  Scenario sc = sim_slip_low_cn0();
  sc.rover_errors.carrier.unflagged_fraction = 0.3;
  // No half-cycle corrections: their LLI bit 0 would hide which slips are unflagged.
  sc.rover_errors.carrier.half_cycle_probability = 0.0;
  const Simulation sim = simulate(sc);
  Scenario off = sc;
  off.rover_errors.carrier.random_slips = false;
  const Simulation ref = simulate(off);  // same streams: identical but for the slips
  const CarrierTracking& c = sc.rover_errors.carrier;
  const SimulatedReceiver& r = sim.rover;
  double expected = 0.0, variance = 0.0;
  long slips = 0, unflagged = 0;
  for (size_t k = 0; k < r.obs.epochs.size(); ++k) {
    for (size_t i = 0; i < r.obs.epochs[k].sats.size(); ++i) {
      const auto& s = r.obs.epochs[k].sats[i];
      const CarrierTruth& t = r.carrier_truth[k][i];
      if (!t.new_arc) {  // an arc's first epoch cannot slip
        // S1C carries the model C/N0 to 1e-3 dB: p to < 0.5 % relative.
        const double p = cycle_slip_probability(c, s.values[kSimSlipS1].value, 1.0);
        expected += p;
        variance += p * (1.0 - p);
      }
      if (t.slip_cycles != 0) {
        ++slips;
        EXPECT_LE(std::abs(t.slip_cycles), c.max_slip_cycles);
        EXPECT_EQ((s.values[kSimSlipL1].lli & kLliSlip) != 0, t.slip_flagged || t.new_arc);
        if (!t.slip_flagged) ++unflagged;
      }
      // The phase is the slip-free phase plus the integer slips of the arc so far.
      const ObsValue* p0 = sim_slip_phase(ref.rover, k, s.sat);
      ASSERT_NE(p0, nullptr);
      const double diff = s.values[kSimSlipL1].value - p0->value;
      EXPECT_NEAR(diff, t.ambiguity_cycles - sim_slip_truth(ref.rover, k, s.sat)->ambiguity_cycles,
                  1e-6);
      EXPECT_NEAR(diff, std::round(diff), 1e-6);
    }
  }
  std::cout << "slips " << slips << " (expected " << expected << " +- " << std::sqrt(variance)
            << "), unflagged " << unflagged << "\n";
  ASSERT_GT(expected, 100.0);  // the scenario resolves the rate
  // Independent Bernoulli trials: the count within 4 sigma of its mean (a false alarm 6e-5).
  EXPECT_NEAR(static_cast<double>(slips), expected, 4.0 * std::sqrt(variance) + 1.0);
  // Each slip unflagged with probability 0.3: binomial, 4 sigma.
  const double f = c.unflagged_fraction;
  EXPECT_NEAR(static_cast<double>(unflagged), f * slips, 4.0 * std::sqrt(slips * f * (1 - f)));
}

TEST(SimSlip, HalfCycleOffsetsAreExactlyHalfACycleUnderLliBit1) {
  const Scenario sc = load_scenario(kSimSlipGarage);
  const CarrierTracking& c = sc.rover_errors.carrier;
  ASSERT_EQ(c.half_cycle_probability, 0.5);  // the ublox class
  Scenario none = sc;
  none.rover_errors.carrier.half_cycle_probability = 0.0;
  const Simulation a = simulate(sc), b = simulate(none);  // same streams but the sign draws
  std::map<int, double> arc_start_s;
  int offset_epochs = 0, offset_arcs = 0, arcs = 0, corrections = 0;
  for (size_t k = 0; k < a.rover.obs.epochs.size(); ++k) {
    const double t_s = a.rover.obs.epochs[k].time - sc.start;
    for (size_t i = 0; i < a.rover.obs.epochs[k].sats.size(); ++i) {
      const auto& s = a.rover.obs.epochs[k].sats[i];
      const CarrierTruth& t = a.rover.carrier_truth[k][i];
      const ObsValue* pb = sim_slip_phase(b.rover, k, s.sat);
      ASSERT_NE(pb, nullptr);
      const int lli = s.values[kSimSlipL1].lli;
      // The only difference: +0.5 cycle exactly on the truth's offset epochs.
      EXPECT_NEAR(s.values[kSimSlipL1].value - pb->value, t.half_cycle, 1e-6);
      if (t.new_arc) {
        arc_start_s[s.sat.index()] = t_s;
        ++arcs;
        if (t.half_cycle != 0.0) ++offset_arcs;
      }
      const double age_s = t_s - arc_start_s[s.sat.index()];
      if (t.half_cycle != 0.0) {
        ++offset_epochs;
        EXPECT_EQ(t.half_cycle, 0.5);
        EXPECT_NE(lli & kLliHalfCycle, 0) << s.sat.to_string() << " epoch " << k;
      }
      // Bit 1 only while the sign may be unresolved, never after min + spread.
      if (lli & kLliHalfCycle) {
        EXPECT_LT(age_s, c.half_cycle_min_s + c.half_cycle_spread_s);
      }
      if (age_s < c.half_cycle_min_s - 1e-6) {
        EXPECT_NE(lli & kLliHalfCycle, 0);
      }
      // The correction of a wrong sign: bit 0, bit 1 cleared, at the first resolved epoch.
      if (k > 0 && !t.new_arc) {
        const CarrierTruth* prev = sim_slip_truth(a.rover, k - 1, s.sat);
        if (prev && prev->half_cycle != 0.0 && t.half_cycle == 0.0) {
          ++corrections;
          EXPECT_EQ(lli & kLliHalfCycle, 0);
          EXPECT_NE(lli & kLliSlip, 0);
        }
      }
    }
  }
  std::cout << "half-cycle arcs " << offset_arcs << " of " << arcs << ", " << offset_epochs
            << " epochs, " << corrections << " corrections\n";
  EXPECT_GT(offset_arcs, 0);
  EXPECT_LT(offset_arcs, arcs);
  // Each offset arc is corrected once unless it ends (or the recording does) before.
  EXPECT_LE(corrections, offset_arcs);
  EXPECT_GE(corrections, offset_arcs - 4);
  // 1..7 s per offset arc at 1 Hz.
  EXPECT_GE(offset_epochs, offset_arcs);
  EXPECT_LE(offset_epochs, 7 * offset_arcs);
}

TEST(SimSlip, PhaseMultipathNeverExceedsTheCap) {
  Scenario sc = load_scenario(kSimSlipGarage);
  const double cap = sc.rover_errors.carrier.multipath_cap_m;
  EXPECT_NEAR(cap, 0.25 * l1_wavelength_m(), 1e-12);  // lambda / 4 = 4.76 cm
  // 0.5 x the 0.5 m (satellites) / 0.8 m (PLs) code multipath: far beyond the cap.
  sc.rover_errors.phase_multipath_ratio = 0.5;
  Scenario no_mp = sc;
  no_mp.rover_errors.phase_multipath_ratio = 0.0;
  const Simulation a = simulate(sc), b = simulate(no_mp);
  long at_cap = 0, n = 0;
  for (size_t k = 0; k < a.rover.obs.epochs.size(); ++k) {
    for (size_t i = 0; i < a.rover.obs.epochs[k].sats.size(); ++i) {
      const auto& s = a.rover.obs.epochs[k].sats[i];
      const double m = a.rover.carrier_truth[k][i].multipath_m;
      const double diff_m =
          (s.values[kSimSlipL1].value - sim_slip_phase(b.rover, k, s.sat)->value) *
          l1_wavelength_m();
      EXPECT_NEAR(diff_m, m, 1e-6);  // phase values ~1e8 cycles: 1e-8 cycle resolution
      EXPECT_LE(std::abs(m), cap);
      EXPECT_LE(std::abs(diff_m), cap + 1e-6);
      if (std::abs(m) == cap) ++at_cap;
      ++n;
    }
  }
  // |0.5 M| > 4.76 cm for |M| > 0.095 m: most samples of a 0.5 m process.
  EXPECT_GT(at_cap, n / 2);
}

TEST(SimSlip, NoNoiseHasNoRandomCarrierErrors) {
  const Scenario sc = sim_slip_low_cn0();
  const Simulation sim = simulate(sc, {.noise = false});
  long signals = 0;
  for (size_t k = 0; k < sim.rover.obs.epochs.size(); ++k) {
    for (size_t i = 0; i < sim.rover.obs.epochs[k].sats.size(); ++i) {
      const CarrierTruth& t = sim.rover.carrier_truth[k][i];
      EXPECT_EQ(t.slip_cycles, 0);
      EXPECT_EQ(t.half_cycle, 0.0);
      EXPECT_EQ(sim.rover.obs.epochs[k].sats[i].values[kSimSlipL1].lli & kLliHalfCycle, 0);
      ++signals;
    }
  }
  EXPECT_GT(signals, 1000);  // the same scenario slips > 100 times with noise (test above)
}

TEST(SimSlip, LliDigitsSurviveTheRinexFileAndTheSeedGivesTheSameBytes) {
  Scenario sc = sim_slip_low_cn0();  // slips, half cycles and re-acquisitions all present
  const Simulation sim = simulate(sc);
  const auto dir = test::temp_dir("sim_slip_rinex");
  write_simulation(sc, sim, dir.string());
  const RinexObs back = read_rinex_obs((dir / "rover.obs").string());
  ASSERT_EQ(back.epochs.size(), sim.rover.obs.epochs.size());
  std::map<int, long> by_lli;
  for (size_t k = 0; k < back.epochs.size(); ++k) {
    ASSERT_EQ(back.epochs[k].sats.size(), sim.rover.obs.epochs[k].sats.size());
    for (size_t i = 0; i < back.epochs[k].sats.size(); ++i) {
      const auto& v = back.epochs[k].sats[i].values;
      EXPECT_EQ(v[kSimSlipL1].lli, sim.rover.obs.epochs[k].sats[i].values[kSimSlipL1].lli);
      EXPECT_EQ(v[0].lli, 0);  // LLI on the phase only (RINEX 3.04 Table A3, note 1)
      ++by_lli[v[kSimSlipL1].lli];
    }
  }
  EXPECT_GT(by_lli[kLliSlip], 0);
  EXPECT_GT(by_lli[kLliHalfCycle], 0);
  EXPECT_GT(by_lli[kLliSlip | kLliHalfCycle], 0);  // a re-acquired arc's first epoch
  const auto dir2 = test::temp_dir("sim_slip_rinex2");
  write_simulation(sc, simulate(sc), dir2.string());
  EXPECT_EQ(test::read_file(dir / "rover.obs"), test::read_file(dir2 / "rover.obs"));
  EXPECT_EQ(test::read_file(dir / "base.obs"), test::read_file(dir2 / "base.obs"));
}

TEST(SimSlip, ClassTablesAsDocumented) {
  // docs/simulate.md "Receiver classes": the carrier-loop rows.
  EXPECT_FALSE(receiver_class_values(ReceiverClass::kIdeal).carrier.random_slips);
  EXPECT_EQ(receiver_class_values(ReceiverClass::kIdeal).carrier.half_cycle_probability, 0.0);
  struct Row {
    ReceiverClass c;
    double bandwidth_hz, integration_s, other_deg, unflagged;
  };
  for (const Row& r : {Row{ReceiverClass::kUblox, 10.0, 0.02, 5.0, 0.1},
                       Row{ReceiverClass::kSdr, 35.0, 0.001, 5.0, 0.2},
                       Row{ReceiverClass::kGeodetic, 10.0, 0.02, 2.0, 0.05}}) {
    const CarrierTracking t = receiver_class_values(r.c).carrier;
    EXPECT_TRUE(t.random_slips);
    EXPECT_EQ(t.pll_bandwidth_hz, r.bandwidth_hz);
    EXPECT_EQ(t.pll_integration_s, r.integration_s);
    EXPECT_EQ(t.other_jitter_deg, r.other_deg);
    EXPECT_EQ(t.unflagged_fraction, r.unflagged);
    EXPECT_EQ(t.max_slip_cycles, 5);
    EXPECT_EQ(t.half_cycle_probability, 0.5);
    EXPECT_EQ(t.half_cycle_min_s, 1.0);
    EXPECT_EQ(t.half_cycle_spread_s, 6.0);
  }
}

TEST(SimSlip, CarrierKeysOverrideTheClassAndBadValuesNameTheirLine) {
  std::string text = test::read_file(kSimSlipGarage);
  text = std::regex_replace(text, std::regex("nav_file: \\.\\./"),
                            "nav_file: " + test::source_path("examples/"));
  auto with = [&](const std::string& entry) {
    return std::regex_replace(text, std::regex("  rover:\n    receiver_class: ublox\n"),
                              "  rover:\n    receiver_class: ublox\n    carrier: " + entry + "\n");
  };
  auto write = [](const std::string& name, const std::string& t) {
    const std::string p = (test::temp_dir("sim_slip_" + name) / "scenario.yaml").string();
    std::ofstream(p) << t;
    return p;
  };
  const Scenario sc = load_scenario(
      write("keys", with("{random_slips: false, unflagged_fraction: 0.4, max_slip_cycles: 2, "
                         "half_cycle_min_s: 3, multipath_cap_m: 0.02}")));
  const CarrierTracking& c = sc.rover_errors.carrier;
  EXPECT_FALSE(c.random_slips);
  EXPECT_EQ(c.unflagged_fraction, 0.4);
  EXPECT_EQ(c.max_slip_cycles, 2);
  EXPECT_EQ(c.half_cycle_min_s, 3.0);
  EXPECT_EQ(c.multipath_cap_m, 0.02);
  EXPECT_EQ(c.pll_bandwidth_hz, 10.0);  // the ublox class, not overridden
  EXPECT_TRUE(sc.base_errors.carrier.random_slips);
  for (const std::string bad : {"{unflagged_fraction: 1.5}", "{max_slip_cycles: 0}",
                                "{pll_bandwidth_hz: 0}", "{multipath_cap_m: 0}", "{slips: 1}"}) {
    const std::string t = with(bad);
    const std::string p = write("bad", t);
    try {
      load_scenario(p);
      ADD_FAILURE() << bad << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_EQ(e.line(), test::line_of(t, "carrier: " + bad)) << bad;
      EXPECT_NE(std::string(e.what()).find("carrier"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace plnav::sim
