// One meaning of a χ²-flagged LS epoch (plnav/io/flagged_epochs.hpp): the same LS run gives the
// same kept / used / skipped / down-weighted counts and the same covariances through the three
// consumers —
//   plnav fuse     : read_positions on the run's `plnav ls` CSV (positions.chi2_flagged),
//   plnav run      : exp::ls_fixes (FGO input) and exp::ls_trajectory (LS evaluation) on the
//                    in-memory run (ls.chi2_flagged),
//   plnav evaluate : read_trajectory on the same CSV (--chi2-flagged),
// for each of use, skip and downweight; and the two YAML keys parse through the strict reader.

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/fgo_stage.hpp"
#include "plnav/exp/runner.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/ls_output.hpp"
#include "plnav/io/positions.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// Epoch statuses of the synthetic run: 2 ok, 3 flagged, 2 without a position.
const LsEpochStatus kStatus[] = {
    LsEpochStatus::kOk,          LsEpochStatus::kChi2Flagged, LsEpochStatus::kTooFewSignals,
    LsEpochStatus::kChi2Flagged, LsEpochStatus::kOk,          LsEpochStatus::kNotConverged,
    LsEpochStatus::kChi2Flagged};

/// The a-priori position covariance (ECEF, m^2) of epoch i: a full SPD matrix, different per
/// epoch, so a covariance taken from the wrong epoch or scaled wrongly shows.
Eigen::Matrix3d cov_of(int i) {
  Eigen::Matrix3d c;
  c << 1.0 + 0.25 * i, 0.3, -0.2, 0.3, 2.0, 0.1 * i, -0.2, 0.1 * i, 4.0;
  return c;
}

LsRun synthetic_run() {
  LsRun run;
  run.single_difference = true;
  const Eigen::Vector3d p0 = ecef_from_llh(Llh{48.08, 11.638, 540.0});
  for (int i = 0; i < static_cast<int>(std::size(kStatus)); ++i) {
    LsEpochResult r;
    r.time = GpsTime::from_week_tow(2190, 1000.0 + i);
    r.status = kStatus[i];
    if (has_position(r.status)) {
      LsSolution& s = r.solution;
      s.status = r.status == LsEpochStatus::kOk ? LsStatus::kOk : LsStatus::kChi2Flagged;
      s.p_ecef_m = p0 + Eigen::Vector3d(2.0 * i, -1.0 * i, 0.5 * i);
      s.covariance = Eigen::MatrixXd::Identity(4, 4);
      s.covariance.topLeftCorner<3, 3>() = cov_of(i);
      s.clock_m = 3.0;
      s.dop.gdop = 3.0, s.dop.pdop = 2.5, s.dop.hdop = 1.5, s.dop.vdop = 2.0;
      s.n_sat = 6, s.redundancy = 2, s.chi2 = r.status == LsEpochStatus::kOk ? 1.0 : 30.0;
    }
    ++run.epochs_by_status[to_string(r.status)];
    run.epochs.push_back(r);
  }
  return run;
}

/// What a mode must do with the 3 flagged epochs (the independent truth of the counts).
FlaggedEpochCounts expected(FlaggedEpochs m) {
  return {3, m == FlaggedEpochs::kUse ? 3 : 0, m == FlaggedEpochs::kSkip ? 3 : 0,
          m == FlaggedEpochs::kDownweight ? 3 : 0};
}

TEST(FlaggedEpochs, SameCountsAndCovariancesThroughFuseRunAndEvaluate) {
  const LsRun run = synthetic_run();
  const fs::path dir = test::temp_dir("flagged_epochs");
  const std::string csv = (dir / "ls.csv").string();
  {
    std::ofstream os(csv);
    write_ls_csv(os, run);
  }
  for (FlaggedEpochs m : {FlaggedEpochs::kUse, FlaggedEpochs::kSkip, FlaggedEpochs::kDownweight}) {
    SCOPED_TRACE(to_string(m));
    const long kept = m == FlaggedEpochs::kSkip ? 2 : 5;
    const double scale = m == FlaggedEpochs::kDownweight ? kFlaggedCovScale : 1.0;

    PositionReadOptions po;  // plnav fuse
    po.chi2_flagged = m;
    PositionReadReport pr;
    const std::vector<PositionMeasurement> fuse = read_positions(csv, po, &pr);
    EXPECT_EQ(pr.flagged, expected(m));
    EXPECT_EQ(pr.skipped_status, 2);

    FlaggedEpochCounts fixes_n, traj_n;  // plnav run: the FGO input and the LS evaluation
    const std::vector<fgo::PositionFix> fixes = exp::ls_fixes(run, m, &fixes_n);
    const std::vector<TrajectoryPoint> ls_traj = exp::ls_trajectory(run, m, &traj_n);
    EXPECT_EQ(fixes_n, expected(m));
    EXPECT_EQ(traj_n, expected(m));

    TrajectoryReadReport tr;  // plnav evaluate
    const std::vector<TrajectoryPoint> eval = read_trajectory(csv, &tr, m);
    EXPECT_EQ(tr.flagged, expected(m));

    ASSERT_EQ(static_cast<long>(fuse.size()), kept);
    ASSERT_EQ(static_cast<long>(fixes.size()), kept);
    ASSERT_EQ(static_cast<long>(ls_traj.size()), kept);
    ASSERT_EQ(static_cast<long>(eval.size()), kept);
    size_t k = 0;
    for (int i = 0; i < static_cast<int>(std::size(kStatus)); ++i) {
      const bool flagged = kStatus[i] == LsEpochStatus::kChi2Flagged;
      if (!has_position(kStatus[i]) || (flagged && m == FlaggedEpochs::kSkip)) continue;
      const Eigen::Matrix3d want = (flagged ? scale : 1.0) * cov_of(i);
      // The CSV prints covariances with 7 significant digits ({:.6e}): 1e-6 relative.
      EXPECT_LT((fuse[k].cov_ecef_m2 - want).norm(), 1e-6 * want.norm()) << "epoch " << i;
      EXPECT_LT((fixes[k].cov_ecef_m2 - want).norm(), 1e-12 * want.norm()) << "epoch " << i;
      const Eigen::Vector3d std_enu =
          cov_enu_from_ecef(want, fixes[k].p_ant_ecef_m).diagonal().cwiseSqrt();
      EXPECT_LT((ls_traj[k].p_std_m - std_enu).norm(), 1e-9) << "epoch " << i;
      EXPECT_LT((eval[k].p_std_m - std_enu).norm(), 1e-6) << "epoch " << i;
      EXPECT_NEAR(fuse[k].time.seconds(), fixes[k].t_s, 1e-6);
      EXPECT_NEAR(eval[k].time.seconds(), ls_traj[k].time.seconds(), 1e-6);
      ++k;
    }
  }
}

// The default of all three (downweight) is the default of each reader and key.
TEST(FlaggedEpochs, OneDefaultEverywhere) {
  EXPECT_EQ(kDefaultFlaggedEpochs, FlaggedEpochs::kDownweight);
  EXPECT_EQ(PositionReadOptions{}.chi2_flagged, kDefaultFlaggedEpochs);
  EXPECT_EQ(TrajectoryReadOptions{}.chi2_flagged, kDefaultFlaggedEpochs);
  EXPECT_EQ(exp::Experiment{}.chi2_flagged, kDefaultFlaggedEpochs);
  EXPECT_EQ(fgo::documented_fuse_defaults().positions_read.chi2_flagged, kDefaultFlaggedEpochs);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// positions.chi2_flagged / positions.max_pdop (fuse) and ls.chi2_flagged / ls.iono_coeffs
// (experiments): a good value is taken, a bad one is a file:line error naming the key.
TEST(FlaggedEpochs, RunFileAndExperimentKeys) {
  const fs::path dir = test::temp_dir("flagged_keys");
  const fs::path fuse = dir / "fuse.yaml";
  write(fuse,
        "imu: {file: imu.csv}\npositions:\n  file: ls.csv\n  chi2_flagged: skip\n"
        "  max_pdop: 6\n");
  const fgo::FuseConfig c = fgo::load_fuse_config(fuse.string());
  EXPECT_EQ(c.positions_read.chi2_flagged, FlaggedEpochs::kSkip);
  EXPECT_DOUBLE_EQ(c.positions_read.max_pdop, 6.0);
  EXPECT_DOUBLE_EQ(fgo::documented_fuse_defaults().positions_read.max_pdop, 0.0);  // off
  write(fuse, "imu: {file: imu.csv}\npositions:\n  file: ls.csv\n  chi2_flagged: drop\n");
  try {
    (void)fgo::load_fuse_config(fuse.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("positions.chi2_flagged"), std::string::npos) << e.what();
  }
  write(fuse, "imu: {file: imu.csv}\npositions:\n  file: ls.csv\n  max_pdop: -1\n");
  EXPECT_THROW((void)fgo::load_fuse_config(fuse.string()), InputError);

  const fs::path ex = dir / "exp.yaml";
  const std::string head =
      "name: x\ninputs: {rover_obs: r.obs, base_obs: b.obs, nav: n.nav, truth: t.csv}\n"
      "configurations: [{name: GPS, pls: []}]\n";
  write(ex, head +
                "ls:\n  chi2_flagged: use\n  iono_coeffs: [1.1e-8, 1.5e-8, -6e-8, -1.2e-7, "
                "9.2e4, 1.3e5, -6.6e4, -5.2e5]\n");
  const exp::Experiment e = exp::load_experiment_unchecked_files(ex.string());
  EXPECT_EQ(e.chi2_flagged, FlaggedEpochs::kUse);
  ASSERT_TRUE(e.ls.klobuchar_override.valid);
  EXPECT_DOUBLE_EQ(e.ls.klobuchar_override.alpha[3], -1.2e-7);
  EXPECT_DOUBLE_EQ(e.ls.klobuchar_override.beta[0], 9.2e4);
  EXPECT_EQ(exp::load_experiment_unchecked_files([&] {
              write(ex, head);
              return ex.string();
            }())
                .chi2_flagged,
            kDefaultFlaggedEpochs);
  // alpha0 given without the 2^-30 scaling (a raw broadcast integer): a unit error.
  write(ex, head + "ls:\n  iono_coeffs: [10, 0, 0, 0, 9e4, 0, 0, 0]\n");
  try {
    (void)exp::load_experiment_unchecked_files(ex.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& err) {
    EXPECT_EQ(err.line(), 5) << err.what();
    EXPECT_NE(std::string(err.what()).find("a0"), std::string::npos) << err.what();
  }
  write(ex, head + "ls:\n  chi2_flagged: [use]\n");
  EXPECT_THROW((void)exp::load_experiment_unchecked_files(ex.string()), InputError);
}

}  // namespace
}  // namespace plnav
