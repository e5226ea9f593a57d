// Regressions found by the simulated RTK campaign (bench/rtk_sim_seeds.sh, docs/rtk.md
// "Simulated campaign"). The Doppler slip test had a fixed 0.75-cycle threshold, the quiet
// level of the Septentrio pair; a u-blox-class moving rover's Doppler (0.1-0.2 m/s white, the
// simulator's `ublox` class and the estimator's own TC Doppler sigma of 0.171 m/s) puts the
// residual at 0.5-1 cycle, and the test restarted ~30 % of the arcs at every epoch (garage
// seed 1: 454 Doppler "slips", none true), so the float never converged (fix rate 7 %). The
// threshold is now also 5 × the receiver's Doppler noise measured from the epoch
// (SlipOptions::doppler_noise_factor). Here: the real MatRTKLIB pair with that Doppler noise
// added to the rover (the truth: no slip in the file, checked by CycleSlip tests), then a
// 6-cycle slip injected.
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/rtk/cycle_slips.hpp"
#include "rtk/eng_real.hpp"

namespace plnav::rtk {
namespace {

/// The MatRTKLIB pair's GPS L1 carrier rows (LS defaults).
std::unique_ptr<test::EngPair> rsr_load(const std::filesystem::path& dir) {
  auto p = test::eng_matrtklib_read(dir);
  p->build_rows(1);
  return p;
}

/// White noise of sigma_m_s (m/s) on every rover Doppler (Hz = m/s / λ).
void rsr_add_doppler_noise(std::vector<CarrierEpoch>& ep, double sigma_m_s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma_m_s);
  for (CarrierEpoch& e : ep)
    for (CarrierSat& s : e.sats)
      for (CarrierSignal& g : s.signals)
        g.rover.doppler_hz += n(rng) / g.wavelength_m;
}

/// Doppler slips over the run, and whether (sat index 0's first signal) at epoch k was flagged.
long rsr_doppler_slips(const std::vector<CarrierEpoch>& ep, const SlipOptions& o, size_t k,
                       bool* flagged_at_k) {
  SlipDetector det(o);
  for (size_t i = 0; i < ep.size(); ++i) {
    const auto bits = det.update(ep[i]);
    if (i == k && flagged_at_k) *flagged_at_k = (bits[0][0] & kSlipDoppler) != 0;
  }
  const auto it = det.counts().find("doppler");
  return it == det.counts().end() ? 0 : it->second;
}

TEST(RtkSimRegression, DopplerTestFollowsTheReceiversDopplerNoise) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = rsr_load(dir);
  ASSERT_GT(p->epochs.size(), 100u);
  std::vector<CarrierEpoch> ep = p->epochs;
  // 0.15 m/s: the u-blox class's moving-rover Doppler level (0.79 cycle/s at L1).
  rsr_add_doppler_noise(ep, 0.15, 7);
  long tests = 0;
  for (size_t i = 1; i < ep.size(); ++i)
    for (const CarrierSat& s : ep[i].sats)
      tests += static_cast<long>(s.signals.size());
  SlipOptions fixed_only;
  fixed_only.doppler_noise_factor = 0.0;  // the old behaviour
  const long old_slips = rsr_doppler_slips(ep, fixed_only, 0, nullptr);
  const long new_slips = rsr_doppler_slips(ep, SlipOptions{}, 0, nullptr);
  // The trapezoid of two independent 0.15 m/s Dopplers has sigma 0.56 cycle: above 0.75 cycle
  // in ~18 % of the tests. Measured 2026-12-23 (2700 tests): old 461 (17 %), new 4 (0.15 %: the MAD
  // of 8-9 GPS L1 residuals is rough, so 5 of its sigmas is sometimes ~3.5 true sigmas). Bounds:
  // old > 10 % (the bug), new <= 0.5 %.
  std::cout << "Doppler slips, none true: fixed threshold " << old_slips << ", with the noise "
            << "scale " << new_slips << ", of " << tests << " tests\n";
  EXPECT_GT(old_slips, tests / 10) << old_slips << " of " << tests;
  EXPECT_LE(new_slips, tests / 200) << new_slips << " of " << tests;

  // A 6-cycle slip on the first signal at epoch 150 (6 × 0.19 m = 1.1 m against the 5-sigma
  // threshold 2.8 cycles) is still caught.
  const size_t k = 150;
  const SatId id = ep[k].sats[0].id;
  const int band = ep[k].sats[0].signals[0].band;
  for (size_t i = k; i < ep.size(); ++i)
    for (CarrierSat& s : ep[i].sats)
      if (s.id.index() == id.index())
        for (CarrierSignal& g : s.signals)
          if (g.band == band) g.rover.phase_cyc += 6.0;
  bool flagged = false;
  rsr_doppler_slips(ep, SlipOptions{}, k, &flagged);
  EXPECT_TRUE(flagged);
}

}  // namespace
}  // namespace plnav::rtk
