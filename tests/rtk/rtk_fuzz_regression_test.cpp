// The `plnav rtk` path on damaged copies of the 20-epoch MatRTKLIB slice of fuzz/corpus/rtk
// (fuzz_rtk's seeds): the hand-made cases of issue 22's fuzzing brief and the findings of
// fuzz_rtk, each with its clear outcome (a counted skip or an InputError naming the file),
// never a crash, an exception without a file, or a fix away from the surveyed rover. A wrong
// integer moves this 1 m baseline solution by a good fraction of a wavelength (19-25 cm), while
// the slice's correct fixes lie within 2 cm of the surveyed point (RTKLIB's own scatter,
// DATA.md: sdu 7 mm), hence the 5 cm bound of rtk_bad_input_test.cpp.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/rtk/rtk.hpp"
#include "plnav/rtk/rtk_schema.hpp"
#include "rtk/eng_real.hpp"

namespace plnav::rtk {
namespace {

constexpr double kFzWrongFix_m = 0.05;

/// The seed pair as read from fuzz/corpus/rtk, with the data set's navigation file and base.
const test::EngPair& fz_pair(const std::filesystem::path& dir) {
  static const std::unique_ptr<test::EngPair> p = [&dir] {
    auto q = test::eng_read(test::source_path("fuzz/corpus/rtk/rover20.obs"),
                            test::source_path("fuzz/corpus/rtk/base20.obs"), dir / "base.nav");
    q->base_ecef_m = test::eng_matrtklib_base();
    return q;
  }();
  return *p;
}

/// What one run of the path gives.
struct FzResult {
  std::vector<CarrierEpoch> epochs;
  CarrierRowCounts rows;
  RtkRun run;
};

/// plnav rtk's library path (fuzz/fuzz_rtk.cpp): two bands of GPS + Galileo + QZSS, the
/// data set's base position, default options but ar.
FzResult fz_run(const test::EngPair& p, const RinexObs& rover, const RinexObs& base,
                ArMode ar = ArMode::kContinuous) {
  RtkConfig c;
  c.nfreq = 2;
  c.ls.systems = "GEJ";
  c.rtk.ar = ar;
  const LsRunOptions opt = rtk_ls_run_options(c);
  const LsInputs in = p.inputs(rover, base);
  const LsRun ls = run_least_squares(in, opt);
  FzResult r;
  r.epochs = carrier_epochs(ls, in, opt, default_carrier_row_options(c.nfreq), &r.rows);
  r.run = run_rtk(r.epochs, in.base_ecef_m, c.rtk);
  return r;
}

long fz_count(const std::map<std::string, long>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? 0 : it->second;
}

long fz_fixed(const RtkRun& run) {
  long n = 0;
  for (const auto& e : run.epochs)
    n += e.quality == Quality::kFixed ? 1 : 0;
  return n;
}

/// Epochs labelled fixed farther than kFzWrongFix_m from the surveyed rover.
long fz_wrong_fixes(const RtkRun& run) {
  long n = 0;
  for (const auto& e : run.epochs)
    if (e.quality == Quality::kFixed &&
        (e.p_ecef_m - test::eng_matrtklib_rover()).norm() > kFzWrongFix_m)
      ++n;
  return n;
}

/// Index of satellite `id` ("G05") in epoch e, -1 if absent.
int fz_sat(const ObsEpoch& e, const char* id) {
  for (size_t i = 0; i < e.sats.size(); ++i)
    if (e.sats[i].sat.to_string() == id) return static_cast<int>(i);
  return -1;
}

/// The clean slice fixes (the reference every damaged run is held against).
TEST(RtkFuzz, CleanSliceFixes) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  const FzResult r = fz_run(p, p.rover, p.base);
  ASSERT_EQ(r.run.epochs.size(), 20u);
  EXPECT_EQ(fz_wrong_fixes(r.run), 0);
  EXPECT_GE(fz_fixed(r.run), 15);  // RTKLIB fixes all 20 (instantaneous AR)
}

/// The seed file's text with one change, written to a temporary folder; returns the path.
std::string fz_write(const std::string& name, const std::string& text) {
  const auto d = test::temp_dir("rtk_fuzz_" + name);
  const std::string path = (d / name).string();
  std::ofstream(path) << text;
  return path;
}

/// Hand check: a phase of 9,999,999,999.999 cycles (the largest F14.3 value) on one rover
/// satellite (both bands) from epoch 10 on: the code − phase detector restarts its arcs, the
/// run never fixes wrongly.
TEST(RtkFuzz, LargestF143PhaseNeverWrongFix) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  RinexObs rover = p.rover;
  long changed = 0;
  for (size_t k = 10; k < rover.epochs.size(); ++k) {
    const int i = fz_sat(rover.epochs[k], "G13");
    ASSERT_GE(i, 0);
    for (size_t v : {1u, 4u}) {  // L1C, L2W
      rover.epochs[k].sats[size_t(i)].values[v].value = 9999999999.999;
      ++changed;
    }
  }
  const FzResult r = fz_run(p, rover, p.base);
  const FzResult clean = fz_run(p, p.rover, p.base);
  EXPECT_EQ(changed, 20);
  for (size_t k = 0; k < 10; ++k)
    EXPECT_EQ(r.run.epochs[k].quality, clean.run.epochs[k].quality) << k;
  EXPECT_EQ(fz_wrong_fixes(r.run), 0);
  EXPECT_GE(
      fz_count(r.run.counts, "slip_code_phase") + fz_count(r.run.counts, "innovation_rejected"),
      2);  // both bands restarted at epoch 10
  // The frozen phase restarts G13's arcs at every epoch (code − phase and Doppler detectors);
  // the others then fix only part of the time (11 of the 20 epochs against 20 in the clean
  // run, measured; docs/reliability.md): fewer fixes, never a wrong one.
  EXPECT_GE(fz_fixed(r.run), 10);
  EXPECT_GE(fz_count(r.run.counts, "slip_code_phase"), 20);
}

/// Hand check: a phase wider than F14.3 (15 characters) in the text shifts the columns: the
/// reader refuses the file, naming it and the line.
TEST(RtkFuzz, OverflowingPhaseColumnIsInputError) {
  const std::string src = test::source_path("fuzz/corpus/rtk/rover20.obs");
  std::string text = test::read_file(src);
  const std::string field = "108205345.40907";  // G05 L1C of epoch 1, with LLI/SSI " 7"
  const size_t at = text.find(field);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, field.size(), "12345678901.23407");
  const std::string path = fz_write("rover.obs", text);
  try {
    (void)read_rinex_obs(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":"), std::string::npos) << e.what();
  }
}

/// Hand check: the base has phase but no code for G05, on L1 (C1C blank at every epoch) or on
/// L2 (C2W blank). L1: the LS single differences start from C1C, so G05 has no LS row and is
/// left out of the carrier epochs altogether (LS count); L2: the band is left out of G05
/// (counted no_code), its L1 stays. Neither fixes wrongly.
TEST(RtkFuzz, PhaseWithoutCodeAtOneReceiverIsCounted) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  for (size_t code : {0u, 3u}) {  // C1C, C2W
    RinexObs base = p.base;
    for (ObsEpoch& e : base.epochs) {
      const int i = fz_sat(e, "G05");
      ASSERT_GE(i, 0);
      e.sats[size_t(i)].values[code].value = std::nan("");  // the phase kept
    }
    const FzResult r = fz_run(p, p.rover, base);
    EXPECT_EQ(fz_count(r.rows.skipped, "no_code"), code == 0 ? 0 : 20);
    long g05 = 0;
    for (const CarrierEpoch& e : r.epochs)
      for (const CarrierSat& s : e.sats)
        if (s.id.to_string() == "G05") {
          ++g05;
          ASSERT_EQ(s.signals.size(), 1u);
          EXPECT_EQ(s.signals[0].band, 1);
        }
    EXPECT_EQ(g05, code == 0 ? 0 : 20);
    EXPECT_EQ(fz_wrong_fixes(r.run), 0);
    EXPECT_GE(fz_fixed(r.run), 15);
  }
}

/// Hand check: every rover satellite flags loss of lock (LLI 1) at epoch 10: every phased
/// signal restarts there (counted slip_lli), and no epoch is fixed wrongly, in any AR mode.
TEST(RtkFuzz, LossOfLockOnEverySatelliteNeverWrongFix) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  RinexObs rover = p.rover;
  for (SatObservations& s : rover.epochs[10].sats)
    for (ObsValue& v : s.values)
      v.lli |= 1;
  for (ArMode ar : {ArMode::kContinuous, ArMode::kInstantaneous, ArMode::kFixAndHold}) {
    const FzResult r = fz_run(p, rover, p.base, ar);
    long phased = 0;
    for (const CarrierSat& s : r.epochs[10].sats)
      for (const CarrierSignal& g : s.signals)
        phased += g.rover.has_phase() && g.base.has_phase() ? 1 : 0;
    EXPECT_GE(phased, 30);
    EXPECT_GE(fz_count(r.run.counts, "slip_lli"), phased) << to_string(ar);
    // Instantaneous AR forgets every arc at every epoch: nothing left to restart.
    EXPECT_EQ(r.run.epochs[10].n_slips, ar == ArMode::kInstantaneous ? 0 : phased) << to_string(ar);
    EXPECT_EQ(fz_wrong_fixes(r.run), 0) << to_string(ar);
  }
}

/// Hand check: the base's epochs 100 s after the rover's (beyond the 0.1 s pairing tolerance):
/// no epoch pairs (counted no_base_epoch), an empty run, no exception.
TEST(RtkFuzz, BaseEpochsFarFromTheRoverAreCounted) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  RinexObs base = p.base;
  for (ObsEpoch& e : base.epochs)
    e.time = e.time + 100.0;
  const FzResult r = fz_run(p, p.rover, base);
  EXPECT_EQ(fz_count(r.rows.skipped, "no_base_epoch"), 20);
  EXPECT_TRUE(r.run.epochs.empty());
}

/// Hand check: a satellite twice in one rover epoch (the reader takes such a file; here G13 of
/// epoch 8 repeated, and the base's G05 of epoch 12): the carrier rows keep the first
/// (counted duplicate_satellite), and the epochs fix as the clean run does.
TEST(RtkFuzz, DuplicatedSatelliteKeptOnce) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  RinexObs rover = p.rover, base = p.base;
  rover.epochs[8].sats.push_back(rover.epochs[8].sats[size_t(fz_sat(rover.epochs[8], "G13"))]);
  base.epochs[12].sats.push_back(base.epochs[12].sats[size_t(fz_sat(base.epochs[12], "G05"))]);
  const FzResult clean = fz_run(p, p.rover, p.base);
  const FzResult r = fz_run(p, rover, base);
  // The LS pairs by the rover: its repeated G13 gives a second LS row (measured), the base's
  // repeated G05 none; the carrier rows keep G13 once.
  EXPECT_EQ(fz_count(r.rows.skipped, "duplicate_satellite"), 1);
  ASSERT_EQ(r.run.epochs.size(), clean.run.epochs.size());
  for (size_t k = 0; k < r.epochs.size(); ++k) {
    EXPECT_EQ(r.epochs[k].sats.size(), clean.epochs[k].sats.size()) << k;
    EXPECT_EQ(r.run.epochs[k].quality, clean.run.epochs[k].quality) << k;
  }
  EXPECT_EQ(fz_wrong_fixes(r.run), 0);
}

/// Guard at RtkFilter::update: an epoch with the previous one's time tag (an API caller's
/// repeated epoch; the slip detector threw an InputError that named no file) is skipped and
/// counted, the run carries on as the clean one.
TEST(RtkFuzz, RepeatedEpochTimeIsSkipped) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  const FzResult clean = fz_run(p, p.rover, p.base);
  std::vector<CarrierEpoch> epochs = clean.epochs;
  epochs.insert(epochs.begin() + 6, epochs[5]);
  epochs[7].t_s = std::nan("");
  const Eigen::Vector3d base = ecef_from_llh({35.134707705, 136.977577939, 104.853});
  RtkOptions o;
  const RtkRun run = run_rtk(epochs, base, o);
  ASSERT_EQ(run.epochs.size(), 21u);
  // Both skipped for their time tag; of those the finite repeated one is out of order.
  EXPECT_EQ(fz_count(run.counts, "epochs_bad_time"), 2);
  EXPECT_EQ(fz_count(run.counts, "epochs_out_of_order"), 1);
  EXPECT_EQ(run.epochs[6].quality, Quality::kNone);
  EXPECT_EQ(run.epochs[7].quality, Quality::kNone);
  EXPECT_EQ(fz_wrong_fixes(run), 0);
  EXPECT_GE(fz_fixed(run), fz_fixed(clean.run) - 2);
}

/// Guard at RtkFilter::update: a transmitter given twice in a CarrierEpoch (and a band twice
/// within one) keeps its first copy, counted; the epoch fixes as the clean one.
TEST(RtkFuzz, DuplicatedSignalsInACarrierEpochAreDropped) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  const FzResult clean = fz_run(p, p.rover, p.base);
  std::vector<CarrierEpoch> epochs = clean.epochs;
  epochs[8].sats.push_back(epochs[8].sats[0]);
  epochs[9].sats[1].signals.push_back(epochs[9].sats[1].signals[0]);
  const Eigen::Vector3d base = ecef_from_llh({35.134707705, 136.977577939, 104.853});
  const RtkRun run = run_rtk(epochs, base, RtkOptions{});
  EXPECT_EQ(fz_count(run.counts, "duplicate_signals"),
            static_cast<long>(epochs[8].sats[0].signals.size()) + 1);
  for (size_t k = 0; k < run.epochs.size(); ++k)
    EXPECT_EQ(run.epochs[k].quality, clean.run.epochs[k].quality) << k;
}

/// Guard in carrier_rows: a value beyond what a RINEX field holds (an in-memory RinexObs:
/// 1e300 codes of opposite sign at the two receivers, whose difference overflows to inf) is
/// taken as blank and counted, never reaching the filter.
TEST(RtkFuzz, ImplausibleValueIsBlank) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  RinexObs rover = p.rover, base = p.base;
  for (size_t k = 4; k < 8; ++k) {
    rover.epochs[k].sats[size_t(fz_sat(rover.epochs[k], "G13"))].values[3].value = 1e300;
    base.epochs[k].sats[size_t(fz_sat(base.epochs[k], "G13"))].values[3].value = -1e300;
    rover.epochs[k].sats[size_t(fz_sat(rover.epochs[k], "G05"))].values[4].value = 1e300;
  }
  const FzResult r = fz_run(p, rover, base);
  EXPECT_EQ(fz_count(r.rows.skipped, "implausible_value"), 12);
  EXPECT_EQ(fz_count(r.run.counts, "filter_resets"), 0);
  EXPECT_EQ(fz_wrong_fixes(r.run), 0);
  EXPECT_GE(fz_fixed(r.run), 15);
}

/// fuzz_rtk finding (fuzz/crashes/rtk_config-pls-without-pl-config.yaml): a run file whose
/// pls names pseudolites, run without a PL configuration, failed in the LS with a message
/// naming neither the file nor plnav rtk's options ("--pls ... --pl-config"); check_rtk_pls
/// (plnav rtk calls it first) names the run file and the key.
TEST(RtkFuzz, PlsWithoutPlConfigNamesTheRunFile) {
  const std::string path = test::source_path("fuzz/crashes/rtk_config-pls-without-pl-config.yaml");
  const RtkConfig c = read_rtk_config(path);
  EXPECT_NE(c.pls, "all");
  try {
    check_rtk_pls(c, false, "options (with " + path + ")");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pls:"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_rtk_pls(c, true, "x"));
  RtkConfig all;
  EXPECT_NO_THROW(check_rtk_pls(all, false, "x"));  // "all" without PLs: none to use
}

/// Hand check: the base observed 50 ms after the rover (within the 0.1 s pairing tolerance):
/// the base's time tags and, consistently, its codes and phases moved on by their own Doppler
/// (Φ − D·Δt cycles, P − λD·Δt m; the satellites' acceleration makes that < 0.1 mm wrong).
/// The carrier rows evaluate the base's own transmit time, so every epoch pairs and the run
/// fixes as the clean one, never wrongly.
TEST(RtkFuzz, BaseObservedLateWithinTheToleranceFixes) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::EngPair& p = fz_pair(dir);
  constexpr double kDt_s = 0.05;
  RinexObs base = p.base;
  for (ObsEpoch& e : base.epochs) {
    e.time = e.time + kDt_s;
    for (SatObservations& s : e.sats) {
      // The slice's columns per system: C L D of band 1, then of band 2 (fuzz/corpus/rtk).
      const bool gal = s.sat.sys == GnssSystem::kGalileo;
      const double lambda_m[2] = {kSpeedOfLight_m_s / kFreqL1_Hz,
                                  kSpeedOfLight_m_s / (gal ? 1207.140e6 : 1227.60e6)};
      for (size_t b = 0; b < 2; ++b) {
        const double d_hz = s.values[3 * b + 2].value;
        if (std::isnan(d_hz)) continue;
        s.values[3 * b].value -= lambda_m[b] * d_hz * kDt_s;
        s.values[3 * b + 1].value -= d_hz * kDt_s;
      }
    }
  }
  const FzResult clean = fz_run(p, p.rover, p.base);
  const FzResult r = fz_run(p, p.rover, base);
  EXPECT_EQ(fz_count(r.rows.skipped, "no_base_epoch"), 0);
  ASSERT_EQ(r.run.epochs.size(), 20u);
  EXPECT_EQ(fz_wrong_fixes(r.run), 0);
  EXPECT_EQ(fz_fixed(r.run), fz_fixed(clean.run));  // 20 of 20, measured
  // Only the tags moved (a receiver that mislabels its epochs by 50 ms): the base ranges are
  // then off by range rate × 50 ms (tens of metres, per satellite): no fix (0 of 20, measured),
  // and above all no wrong one.
  RinexObs tags = p.base;
  for (ObsEpoch& e : tags.epochs)
    e.time = e.time + kDt_s;
  const FzResult t = fz_run(p, p.rover, tags);
  EXPECT_EQ(fz_wrong_fixes(t.run), 0);
  EXPECT_LE(fz_fixed(t.run), 2);
}

}  // namespace
}  // namespace plnav::rtk
