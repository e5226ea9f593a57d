// The cycle-slip detectors on the real pairs: no false alarm over the clean MatRTKLIB (1 s,
// L1/L2/L5, E1/E5a/E5b) and GSI (30 s, L1/L2) files, whose only LLIs are the anti-spoofing bit
// on GSI L2 (bit 2, not a slip); then slips injected into copies of the rows (the truth: what
// was injected, where): the smallest slip each detector catches, a half cycle with LLI bit 1,
// 1e6 cycles, 10 cycles on GSI L2 only, gaps, and the refused inputs.
#include <cmath>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/gnss/carrier_rows.hpp"
#include "plnav/rtk/cycle_slips.hpp"
#include "rtk/eng_real.hpp"

namespace plnav::rtk {
namespace {

/// A pair's carrier rows under the LS defaults: MatRTKLIB with GPS + Galileo + QZSS, or GSI
/// with the roles swapped (rover 0759, base 3040 at its header position).
std::unique_ptr<test::EngPair> slip_load(const std::filesystem::path& dir, bool gsi, int nfreq) {
  std::unique_ptr<test::EngPair> p;
  if (gsi) {
    p = test::eng_read(dir / "07590920.05o", dir / "30400920.05o", dir / "07590920.05n");
    p->base_ecef_m = p->base.header.approx_position_ecef_m;
  } else {
    p = test::eng_matrtklib_read(dir);
    p->opt.selection.systems = "GEJ";
  }
  p->build_rows(nfreq);
  return p;
}

/// Where signal (id, band) is in epoch e: {sat, signal} indices, or {SIZE_MAX, SIZE_MAX}.
std::pair<size_t, size_t> slip_find(const CarrierEpoch& e, const SatId& id, int band) {
  for (size_t i = 0; i < e.sats.size(); ++i) {
    if (e.sats[i].id.index() != id.index()) continue;
    for (size_t j = 0; j < e.sats[i].signals.size(); ++j)
      if (e.sats[i].signals[j].band == band) return {i, j};
  }
  return {SIZE_MAX, SIZE_MAX};
}

/// Adds `cycles` to the rover phase of (id, band) from epoch `from` on.
void slip_inject(std::vector<CarrierEpoch>& ep, size_t from, const SatId& id, int band,
                 double cycles) {
  for (size_t k = from; k < ep.size(); ++k) {
    const auto [i, j] = slip_find(ep[k], id, band);
    if (i != SIZE_MAX) ep[k].sats[i].signals[j].rover.phase_cyc += cycles;
  }
}

/// The detector's bits at every epoch.
std::vector<std::vector<std::vector<uint32_t>>> slip_run(const std::vector<CarrierEpoch>& ep,
                                                         SlipDetector& det) {
  std::vector<std::vector<std::vector<uint32_t>>> out;
  for (const CarrierEpoch& e : ep)
    out.push_back(det.update(e));
  return out;
}

/// Signals (both receivers merged) that carry any bit other than kSlipNewArc.
long slip_flagged(const std::vector<std::vector<std::vector<uint32_t>>>& bits) {
  long n = 0;
  for (const auto& e : bits)
    for (const auto& s : e)
      for (uint32_t b : s)
        n += (b & ~uint32_t(kSlipNewArc)) != 0;
  return n;
}

TEST(CycleSlip, CleanMatrtklibPairRaisesNoFalseAlarm) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = slip_load(dir, false, 3);
  SlipDetector det;
  const auto bits = slip_run(p->epochs, det);
  // No LLI is set in these files (checked: every phase's LLI is 0); every signal starts one
  // arc at its first epoch and none restarts.
  EXPECT_EQ(slip_flagged(bits), 0);
  ASSERT_EQ(det.counts().size(), 1u);
  std::map<std::string, int> distinct;
  for (const CarrierEpoch& e : p->epochs)
    for (const CarrierSat& s : e.sats)
      for (const CarrierSignal& g : s.signals)
        distinct[s.id.to_string() + std::to_string(g.band)] = 1;
  EXPECT_EQ(det.counts().at("new_arc"), static_cast<long>(distinct.size()));
  // The quiet levels the defaults rest on (docs/rtk.md "Cycle slips"): measured 0.424 cycle,
  // 0.479 m, 0.0161 m.
  const auto& q = det.max_statistics();
  EXPECT_LT(q.at("doppler_cyc"), 0.5);
  EXPECT_LT(q.at("code_phase_m"), 1.0);
  EXPECT_LT(q.at("geometry_free_m"), 0.025);
}

TEST(CycleSlip, CleanGsiPairAtThirtySecondsRaisesNoFalseAlarm) {
  PLNAV_DATA_OR_SKIP(dir, "rtklib_gsi_0759_3040");
  const auto p = slip_load(dir, true, 2);
  SlipDetector det;
  const auto bits = slip_run(p->epochs, det);
  EXPECT_EQ(slip_flagged(bits), 0);  // LLI 4 (anti-spoofing) on L2 is no slip
  ASSERT_EQ(det.counts().size(), 1u);
  EXPECT_GT(det.counts().at("new_arc"), 10);
  // No Doppler in these files; the 30 s quiet levels: measured 1.574 m and 0.042 m (G19 at
  // 15° elevation, the ionosphere's trend), under 10 m and 0.05 + 0.002·30 = 0.11 m.
  const auto& q = det.max_statistics();
  EXPECT_EQ(q.count("doppler_cyc"), 0u);
  EXPECT_LT(q.at("code_phase_m"), 2.5);
  EXPECT_LT(q.at("geometry_free_m"), 0.06);
}

TEST(CycleSlip, SmallestSlipEachDetectorCatchesOnTheMatrtklibPair) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = slip_load(dir, false, 3);
  // Every signal of two epochs in turn (92 signals: GPS L1/L2/L5, Galileo E1/E5a/E5b, QZSS
  // L1/L2/L5 of J03 and J07 — 80 before the nav reader read QZSS records), the slip at the rover,
  // five epochs of history before it.
  struct Hits {
    long n = 0, doppler = 0, gf = 0, cp = 0;
  };
  std::map<double, Hits> hits;
  for (double x : {0.5, 1.0, 20.0, 60.0}) {
    for (size_t k : {100u, 200u}) {
      for (const CarrierSat& s : p->epochs[k].sats) {
        for (const CarrierSignal& g : s.signals) {
          std::vector<CarrierEpoch> ep(p->epochs.begin() + long(k) - 5,
                                       p->epochs.begin() + long(k) + 1);
          slip_inject(ep, 5, s.id, g.band, x);
          SlipDetector det;
          const auto bits = slip_run(ep, det);
          const auto [i, j] = slip_find(ep[5], s.id, g.band);
          const uint32_t b = bits[5][i][j];
          Hits& h = hits[x];
          ++h.n;
          h.doppler += (b & kSlipDoppler) != 0;
          h.gf += (b & kSlipGeometryFree) != 0;
          h.cp += (b & kSlipCodePhase) != 0;
          // Nothing on another satellite (the geometry-free test flags both bands of a pair:
          // a slip on the first band flags every band of its satellite).
          long others = slip_flagged(bits);
          for (uint32_t o : bits[5][i])
            others -= (o & ~uint32_t(kSlipNewArc)) != 0;
          EXPECT_EQ(others, 0);
        }
      }
    }
  }
  ASSERT_EQ(hits[1.0].n, 92);
  // Doppler (0.75 cycle): every 1-cycle slip, no half cycle (quiet level 0.42).
  EXPECT_EQ(hits[0.5].doppler, 0);
  EXPECT_EQ(hits[1.0].doppler, 92);
  // Geometry-free (5.2 cm at 1 s): every half cycle (9.5-12.7 cm on any band).
  EXPECT_EQ(hits[0.5].gf, 92);
  // Code minus phase (10 m): not 20 cycles (3.8-5.1 m), every 60 (11.4-15.3 m).
  EXPECT_EQ(hits[20.0].cp, 0);
  EXPECT_EQ(hits[60.0].cp, 92);
}

TEST(CycleSlip, MillionCycleJumpIsCaughtByDopplerAndCodeMinusPhase) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = slip_load(dir, false, 1);  // one band: no geometry-free help
  std::vector<CarrierEpoch> ep = p->epochs;
  const SatId id = ep[150].sats.at(0).id;
  slip_inject(ep, 150, id, 1, 1e6);
  SlipDetector det;
  const auto bits = slip_run(ep, det);
  const auto [i, j] = slip_find(ep[150], id, 1);
  EXPECT_TRUE(bits[150][i][j] & kSlipDoppler);
  EXPECT_TRUE(bits[150][i][j] & kSlipCodePhase);
  // The other signals' common mode (a median) does not follow the jump: nothing else flagged.
  EXPECT_EQ(slip_flagged(bits), 1);
  EXPECT_EQ(det.counts().at("doppler"), 1);
  EXPECT_EQ(det.counts().at("code_phase"), 1);
}

TEST(CycleSlip, HalfCycleFlagAndLossOfLockAreReportedEveryEpochTheyAreSet) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = slip_load(dir, false, 1);
  std::vector<CarrierEpoch> ep = p->epochs;
  const SatId id = ep[100].sats.at(1).id;
  slip_inject(ep, 100, id, 1, 0.5);
  for (size_t k = 100; k < 110; ++k) {
    const auto [i, j] = slip_find(ep[k], id, 1);
    ep[k].sats[i].signals[j].rover.lli = 2;  // half-cycle ambiguity (not resolved yet)
  }
  const SatId lost = ep[200].sats.at(2).id;
  const auto [li, lj] = slip_find(ep[200], lost, 1);
  ep[200].sats[li].signals[lj].base.lli = 1;  // loss of lock at the base, no phase change
  SlipDetector det;
  const auto bits = slip_run(ep, det);
  for (size_t k = 100; k < 110; ++k) {
    const auto [i, j] = slip_find(ep[k], id, 1);
    EXPECT_EQ(bits[k][i][j], uint32_t(kSlipHalfCycle)) << k;  // the Doppler misses 0.5 cycle
  }
  EXPECT_EQ(bits[200][li][lj], uint32_t(kSlipLli));
  EXPECT_EQ(det.counts().at("half_cycle"), 10);
  EXPECT_EQ(det.counts().at("lli"), 1);
  EXPECT_EQ(slip_flagged(bits), 11);
}

TEST(CycleSlip, TenCyclesOnGsiL2OnlyIsCaughtByGeometryFree) {
  PLNAV_DATA_OR_SKIP(dir, "rtklib_gsi_0759_3040");
  const auto p = slip_load(dir, true, 2);
  std::vector<CarrierEpoch> ep = p->epochs;
  const SatId id = ep[60].sats.at(0).id;
  slip_inject(ep, 60, id, 2, 10.0);  // 2.44 m: under the 10 m code-minus-phase threshold
  SlipDetector det;
  const auto bits = slip_run(ep, det);
  const auto [i, j1] = slip_find(ep[60], id, 1);
  const auto [i2, j2] = slip_find(ep[60], id, 2);
  ASSERT_EQ(i, i2);
  EXPECT_EQ(bits[60][i][j1], uint32_t(kSlipGeometryFree));  // both bands restart
  EXPECT_EQ(bits[60][i][j2], uint32_t(kSlipGeometryFree));
  EXPECT_EQ(slip_flagged(bits), 2);
}

TEST(CycleSlip, GapLongerThanMaxGapStartsANewArcAShortOneDoesNot) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto p = slip_load(dir, false, 1);
  std::vector<CarrierEpoch> ep = p->epochs;
  const SatId a = ep[100].sats.at(0).id, b = ep[100].sats.at(1).id;
  // a: no rover phase for 3 epochs (3 s gap of phase, under max_gap_s 5); b: for 8.
  for (size_t k = 100; k < 108; ++k) {
    for (const SatId& id : {a, b}) {
      if (id.index() == a.index() && k >= 103) continue;
      const auto [i, j] = slip_find(ep[k], id, 1);
      ep[k].sats[i].signals[j].rover.phase_cyc = std::nan("");
    }
  }
  SlipDetector det;
  const auto bits = slip_run(ep, det);
  const auto [ia, ja] = slip_find(ep[103], a, 1);
  EXPECT_EQ(bits[103][ia][ja], 0u);  // bridged: the Doppler over 4 s agrees
  const auto [ib, jb] = slip_find(ep[108], b, 1);
  EXPECT_EQ(bits[108][ib][jb], uint32_t(kSlipGap));
  EXPECT_EQ(slip_flagged(bits), 1);
  const auto [ia2, ja2] = slip_find(ep[101], a, 1);
  EXPECT_EQ(bits[101][ia2][ja2], 0u);  // no phase at one receiver: 0, history kept
}

TEST(CycleSlip, RefusesBadOptionsAndTimeGoingBack) {
  SlipOptions o;
  o.doppler_threshold_cyc = -1.0;
  EXPECT_THROW(SlipDetector{o}, InputError);
  o = SlipOptions{};
  o.geometry_free_rate_m_s = std::nan("");
  EXPECT_THROW(SlipDetector{o}, InputError);
  SlipDetector det;
  CarrierEpoch e;
  e.t_s = 100.0;
  (void)det.update(e);
  e.t_s = 99.0;
  EXPECT_THROW((void)det.update(e), InputError);
}

}  // namespace
}  // namespace plnav::rtk
