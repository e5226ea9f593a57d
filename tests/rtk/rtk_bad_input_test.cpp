// The RTK filter on damaged copies of the real MatRTKLIB pair: no phase, loss of lock at every
// epoch, a half-cycle flag, a 1e6-cycle phase jump. Never a wrong fix (an epoch labelled fixed
// more than 0.05 m from rover_position.txt, RTKLIB's mean fix: a wrong integer moves the 1 m
// baseline solution by a good fraction of a wavelength, 19-25 cm, while the correct fixes scatter
// by < 1 cm), and every damage counted.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/rtk/rtk.hpp"
#include "rtk/eng_real.hpp"
#include "rtk/eng_synthetic.hpp"

namespace plnav::rtk {
namespace {

constexpr double kEngWrongFix_m = 0.05;

long eng_count(const RtkRun& run, const std::string& key) {
  auto it = run.counts.find(key);
  return it == run.counts.end() ? 0 : it->second;
}

/// Epochs labelled fixed that are farther than kEngWrongFix_m from the truth.
long eng_wrong_fixes(const RtkRun& run, const Eigen::Vector3d& truth) {
  long n = 0;
  for (const auto& e : run.epochs) {
    if (e.quality == Quality::kFixed && (e.p_ecef_m - truth).norm() > kEngWrongFix_m) ++n;
  }
  return n;
}

long eng_fixed(const RtkRun& run) {
  long n = 0;
  for (const auto& e : run.epochs)
    n += e.quality == Quality::kFixed ? 1 : 0;
  return n;
}

TEST(RtkBad, NoPhaseFallsBackToCode) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  auto epochs = test::eng_matrtklib_cached(dir, "G", 2).epochs;
  const Eigen::Vector3d base = test::eng_matrtklib_cached(dir, "G", 2).base_ecef_m;
  for (auto& e : epochs) {
    for (auto& s : e.sats) {
      for (auto& g : s.signals) {
        g.rover.phase_cyc = std::nan("");
        g.base.phase_cyc = std::nan("");
      }
    }
  }
  const RtkRun run = run_rtk(epochs, base, RtkOptions{});
  ASSERT_EQ(run.epochs.size(), epochs.size());
  long with_fix = 0;
  for (size_t i = 0; i < epochs.size(); ++i) {
    with_fix += epochs[i].has_fix ? 1 : 0;
    // The rows' code fix, labelled Q = 4, where it exists; Q = 0 otherwise.
    EXPECT_EQ(run.epochs[i].quality, epochs[i].has_fix ? Quality::kCode : Quality::kNone);
    if (epochs[i].has_fix) {
      EXPECT_EQ(run.epochs[i].p_ecef_m, epochs[i].fix_p_ecef_m);
    }
  }
  EXPECT_GT(with_fix, 290);
  EXPECT_EQ(eng_count(run, "epochs_no_phase"), static_cast<long>(epochs.size()));
  EXPECT_EQ(eng_count(run, "epochs_code"), with_fix);
  EXPECT_EQ(run.first_fix_epoch, -1);
}

TEST(RtkBad, CodeOnlySatelliteAmongPhaseSignalsIsNotFixed) {
  // Two satellites keep their code but lose the phase at both receivers in every epoch: they
  // have no ambiguity state, and the integer fix must skip them before it looks at their arc
  // (the review's finding: it indexed the arcs with state -1). The rest fixes as before.
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto& p = test::eng_matrtklib_cached(dir, "G", 1);
  auto epochs = p.epochs;
  for (auto& e : epochs) {
    for (size_t i = 0; i < e.sats.size() && i < 2; ++i) {
      for (auto& g : e.sats[i].signals) {
        g.rover.phase_cyc = std::nan("");
        g.base.phase_cyc = std::nan("");
      }
    }
  }
  const RtkRun run = run_rtk(epochs, p.base_ecef_m, RtkOptions{});
  ASSERT_EQ(run.epochs.size(), epochs.size());
  EXPECT_EQ(eng_wrong_fixes(run, test::eng_matrtklib_rover()), 0);
  // The other GPS L1 satellites still fix nearly every epoch (301/301 with all of them;
  // measured 296 with two left code-only; bound 280 leaves room for a changed AR rule).
  EXPECT_GT(eng_fixed(run), 280);
  std::printf("[ RTK figure ] two code-only satellites: %ld/%zu fixed\n", eng_fixed(run),
              run.epochs.size());
}

TEST(RtkBad, LossOfLockEveryEpochNeverWrong) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto& p = test::eng_matrtklib_cached(dir, "G", 2);
  auto epochs = p.epochs;
  for (auto& e : epochs) {
    for (auto& s : e.sats) {
      for (auto& g : s.signals)
        g.rover.lli |= 1;
    }
  }
  const RtkRun run = run_rtk(epochs, p.base_ecef_m, RtkOptions{});
  EXPECT_EQ(eng_wrong_fixes(run, test::eng_matrtklib_rover()), 0);
  EXPECT_GT(eng_count(run, "slip_lli"), 1000);  // ~14 signals × 300 epochs restarted
  std::printf("[ RTK figure ] LLI every epoch: %ld/%zu fixed (all within %.2f m)\n", eng_fixed(run),
              run.epochs.size(), kEngWrongFix_m);
}

TEST(RtkBad, HalfCycleSignalIsNotFixed) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto& p = test::eng_matrtklib_cached(dir, "G", 1);
  const RtkRun clean = run_rtk(p.epochs, p.base_ecef_m, RtkOptions{});
  // The highest GPS satellite of the first epoch (the reference a clean run picks) gets the
  // half-cycle flag at both receivers in every epoch.
  auto epochs = p.epochs;
  const CarrierSat* top = nullptr;
  for (const auto& s : epochs[0].sats) {
    if (top == nullptr || s.elevation_rad > top->elevation_rad) top = &s;
  }
  ASSERT_NE(top, nullptr);
  const SatId flagged = top->id;
  for (auto& e : epochs) {
    for (auto& s : e.sats) {
      if (s.id != flagged) continue;
      for (auto& g : s.signals) {
        g.rover.lli |= 2;
        g.base.lli |= 2;
      }
    }
  }
  const RtkRun run = run_rtk(epochs, p.base_ecef_m, RtkOptions{});
  EXPECT_EQ(eng_wrong_fixes(run, test::eng_matrtklib_rover()), 0);
  EXPECT_GT(eng_count(run, "half_cycle_signals"), 250);
  // The flagged satellite's ambiguity never enters a fix: one fixed DD fewer than the clean
  // run wherever both fixed the full set.
  long compared = 0;
  for (size_t i = 0; i < run.epochs.size(); ++i) {
    if (run.epochs[i].quality != Quality::kFixed || clean.epochs[i].quality != Quality::kFixed) {
      continue;
    }
    ++compared;
    EXPECT_LT(run.epochs[i].n_fixed, clean.epochs[i].n_fixed) << i;
  }
  EXPECT_GT(compared, 250);
}

TEST(RtkBad, PhaseJumpOfMillionCyclesNeverWrong) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const auto& p = test::eng_matrtklib_cached(dir, "G", 2);
  auto epochs = p.epochs;
  // A low satellite (not the reference) jumps by 1e6 cycles at the rover from epoch 150 on.
  const CarrierSat* low = nullptr;
  for (const auto& s : epochs[150].sats) {
    if (low == nullptr || s.elevation_rad < low->elevation_rad) low = &s;
  }
  ASSERT_NE(low, nullptr);
  const SatId jumped = low->id;
  for (size_t k = 150; k < epochs.size(); ++k) {
    for (auto& s : epochs[k].sats) {
      if (s.id != jumped) continue;
      for (auto& g : s.signals)
        g.rover.phase_cyc += 1e6;
    }
  }
  const RtkRun run = run_rtk(epochs, p.base_ecef_m, RtkOptions{});
  EXPECT_EQ(eng_wrong_fixes(run, test::eng_matrtklib_rover()), 0);
  // Detected (code − phase jump) or rejected by the gate: either restarts the arc.
  EXPECT_GE(eng_count(run, "slip_code_phase") + eng_count(run, "innovation_rejected"), 1);
  // The other satellites carry on: the run stays fixed through the jump.
  EXPECT_GE(eng_fixed(run), 295);
}

TEST(RtkBad, NonFiniteRowIsLeftOut) {
  test::EngSynthOptions so;
  so.epochs = 20;
  so.phase_sigma_m = 0.001;
  so.code_sigma_m = 0.1;
  so.nfreq = 2;
  auto syn = test::eng_make_synth(so);
  // One satellite's transmit position is NaN from epoch 5 on, another's clock term at epoch 8.
  for (size_t k = 5; k < syn.epochs.size(); ++k)
    syn.epochs[k].sats[3].tx_rover_ecef_m.x() = std::nan("");
  syn.epochs[8].sats[5].tx_clock_sd_m = std::numeric_limits<double>::infinity();
  const RtkRun run = run_rtk(syn.epochs, syn.base_ecef_m, RtkOptions{});
  EXPECT_EQ(eng_count(run, "transmitters_bad_geometry"), 16);
  EXPECT_EQ(eng_count(run, "filter_resets"), 0);
  for (const auto& e : run.epochs) {
    EXPECT_TRUE(e.p_ecef_m.allFinite());
    // 1 mm phase: fixed epochs within 1 cm of the truth (a poisoned state would not be).
    if (e.quality == Quality::kFixed) {
      EXPECT_LT((e.p_ecef_m - syn.rover_ecef_m).norm(), 0.01);
    }
  }
  EXPECT_GE(eng_fixed(run), 15);
}

}  // namespace
}  // namespace plnav::rtk
