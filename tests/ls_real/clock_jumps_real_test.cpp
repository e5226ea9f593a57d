// The clock-jump detector on the real pairs of tests/data: no jump on the recordings as they
// are (the LS clock series of `plnav ls` and the TC measurement path), and exactly the one
// injected (+c·1 ms on every rover C1C from the middle epoch on), repaired to the original
// single differences.
#include <sstream>

#include <gtest/gtest.h>

#include "common/clock_jump_inject.hpp"
#include "common/test_data.hpp"
#include "ls_real_common.hpp"
#include "plnav/exp/tc_inputs.hpp"
#include "plnav/gnss/ls_output.hpp"

namespace plnav {
namespace {

struct RealPair {
  RinexObs rover, base;
  NavData nav;
  Eigen::Vector3d base_ecef_m;
};

std::vector<ClockJumpEvent> ls_series_jumps(const LsRun& run) {
  std::vector<double> t, c;
  for (const LsEpochResult& e : run.epochs)
    if (has_position(e.status)) {
      t.push_back(e.time.seconds());
      c.push_back(e.solution.clock_m);
    }
  return clock_jumps_in_series(t, c);
}

/// Clean: no jump anywhere; injected at the middle epoch: exactly that one, and the repaired
/// single differences equal the clean ones.
void check_pair(const std::string& name, RealPair p) {
  const EphemerisStore store(p.nav);
  auto run = [&](const RinexObs& rover, std::vector<GnssEpoch>& epochs,
                 exp::TcInputCounts& counts) {
    LsInputs in;
    in.rover = &rover;
    in.base = &p.base;
    in.base_ecef_m = p.base_ecef_m;
    in.ephemeris = &store;
    in.klobuchar = p.nav.klobuchar;
    LsRunOptions opt;
    opt.keep_rows = true;
    const LsRun ls = run_least_squares(in, opt);
    epochs = exp::tc_epochs(ls, in, opt, fgo::TightOptions{}, &counts);
    return ls;
  };
  std::vector<GnssEpoch> clean, jumped;
  exp::TcInputCounts cc, cj;
  const LsRun ls_clean = run(p.rover, clean, cc);
  EXPECT_TRUE(ls_series_jumps(ls_clean).empty())
      << name << ": " << describe_clock_jumps(ls_series_jumps(ls_clean));
  EXPECT_TRUE(cc.clock_jumps.empty()) << name << ": " << describe_clock_jumps(cc.clock_jumps);
  const GpsTime at = p.rover.epochs[p.rover.epochs.size() / 2].time;
  ASSERT_GT(test::inject_clock_jump(p.rover, at, 1), 0);
  const LsRun ls_jump = run(p.rover, jumped, cj);
  const std::vector<ClockJumpEvent> ls_j = ls_series_jumps(ls_jump);
  ASSERT_EQ(ls_j.size(), 1u) << name << ": " << describe_clock_jumps(ls_j);
  EXPECT_EQ(ls_j[0].step_ms, 1);
  // plnav ls's summary counts it (and says 0 on the clean run).
  std::ostringstream with, without;
  write_ls_summary(with, ls_jump, {});
  write_ls_summary(without, ls_clean, {});
  EXPECT_NE(with.str().find("receiver clock jumps (1 ms steps of the LS clock) 1 (t = " +
                            at.to_string(1) + " +1 ms)"),
            std::string::npos)
      << with.str();
  EXPECT_NE(without.str().find("receiver clock jumps (1 ms steps of the LS clock) 0\n"),
            std::string::npos)
      << without.str();
  ASSERT_EQ(cj.clock_jumps.size(), 1u) << name << ": " << describe_clock_jumps(cj.clock_jumps);
  EXPECT_NEAR(cj.clock_jumps[0].t_s, at.seconds(), 1e-3);
  EXPECT_EQ(cj.clock_jumps[0].step_ms, 1);
  // Repaired: the same single differences as the clean run (rounding of 3e5 m sums: < 1 um).
  ASSERT_EQ(clean.size(), jumped.size());
  // What does differ: the satellite position, computed at the transmit time from the stepped
  // pseudorange with the time tag unchanged, 1 ms off: the modelled range moves by |range rate|
  // x 1 ms (< 0.9 m for a GPS satellite's ~800 m/s at most).
  long compared = 0;
  double model_shift_m = 0.0;
  for (size_t k = 0; k < clean.size(); ++k) {
    ASSERT_EQ(clean[k].pseudoranges.size(), jumped[k].pseudoranges.size()) << name << " " << k;
    for (size_t i = 0; i < clean[k].pseudoranges.size(); ++i, ++compared) {
      const PseudorangeRow &a = clean[k].pseudoranges[i], &b = jumped[k].pseudoranges[i];
      EXPECT_NEAR(b.observed_m, a.observed_m, 1e-6);
      if (!clean[k].has_fix) continue;
      const Eigen::Vector3d& p = clean[k].fix_p_ant_ecef_m;
      model_shift_m = std::max(model_shift_m, std::abs((b.constant_m + (b.tx_ecef_m - p).norm()) -
                                                       (a.constant_m + (a.tx_ecef_m - p).norm())));
    }
  }
  std::printf(
      "[ clock jumps ] %s: modelled ranges after the injected jump differ by up to %.3f m\n",
      name.c_str(), model_shift_m);
  EXPECT_LT(model_shift_m, 0.9);
  EXPECT_GT(compared, 100);
  std::printf(
      "[ clock jumps ] %s: none on the recording; the injected one found at epoch %zu of "
      "%zu, %ld single differences repaired\n",
      name.c_str(), p.rover.epochs.size() / 2, p.rover.epochs.size(), compared);
}

TEST(ClockJumpsReal, MosaicPair) {
  PLNAV_DATA_OR_SKIP(dir, "matrtklib_static_mosaic");
  const test::MosaicPair& m = test::mosaic_pair(dir);
  check_pair("matrtklib mosaic pair (1 Hz)", {m.rover, m.base, m.nav, m.base_truth});
}

TEST(ClockJumpsReal, GsiPair) {
  PLNAV_DATA_OR_SKIP(dir, "rtklib_gsi_0759_3040");
  RealPair p{read_rinex_obs((dir / "07590920.05o").string()),
             read_rinex_obs((dir / "30400920.05o").string()),
             read_rinex_nav((dir / "07590920.05n").string()), Eigen::Vector3d::Zero()};
  p.base_ecef_m = p.base.header.approx_position_ecef_m;
  check_pair("GSI 0759-3040 (30 s, 3.3 km)", std::move(p));
}

}  // namespace
}  // namespace plnav
