// LC-SPP on the real rtklibexplorer walk, through the CLI as a user runs it: `plnav ls` SPP of the
// rover RINEX (no base), then `plnav fuse` loosely coupled (examples/walk/lc_spp.yaml and
// lc_spp_withhold.yaml), scored against the walk's RTK reference (all 536 epochs, Q 1 and 2;
// gnss_1730_sf_ellh.pos, its heights ellipsoidal: DATA.md). These figures are the comparison base
// of the undifferenced tight coupling (issue 21, examples/walk/tc_ud.yaml); examples/walk/README.md
// states them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/run_plnav.hpp"
#include "common/test_data.hpp"
#include "common/text_file.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/io/trajectory.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

const fs::path kWalkExamples = fs::path(PLNAV_SOURCE_DIR) / "examples" / "walk";
/// RTKLIB's fallback Klobuchar set (DATA.md "Ionosphere coefficients"), as in lc_spp.yaml's
/// `plnav ls` command line.
const char* const kIonoCoeffs =
    "1.118e-08,-7.451e-09,-5.961e-08,1.192e-07,1.167e+05,-2.294e+05,-1.311e+05,1.049e+06";

/// A copy of an example run file in dir with its relative paths made absolute (every file of
/// tests/data, and the positions file `spp_csv` of the LC run files).
fs::path example_copy(const std::string& name, const fs::path& data, const fs::path& spp_csv,
                      const fs::path& dir) {
  std::string t = test::read_file(kWalkExamples / name);
  const std::string prefix = "../../tests/data/rtklibexplorer_gnss_imu/walk_0827/";
  EXPECT_NE(t.find(prefix), std::string::npos) << name;
  for (size_t at = t.find(prefix); at != std::string::npos; at = t.find(prefix, at))
    t.replace(at, prefix.size(), data.string() + "/");
  if (const size_t at = t.find("../../out/walk_spp.csv"); at != std::string::npos)
    t.replace(at, std::string("../../out/walk_spp.csv").size(), spp_csv.string());
  const fs::path out = dir / name;
  std::ofstream(out) << t;
  return out;
}

struct Score {
  long n = 0;
  double mean3_m = 0.0, max3_m = 0.0, mean2_m = 0.0, max2_m = 0.0;
  /// Horizontal velocity error RMS against the reference's vn, ve; -1 when est has no velocity.
  double vh_rms_m_s = -1.0;
};

/// Scores est against ref at the epochs both have (within 5 ms: the estimate at the receiver's
/// .748 s tags, the reference at .749 s; 1 ms is 2 mm at walking speed), keeping those with
/// from_s <= t - t0_s < to_s.
Score score(const std::vector<TrajectoryPoint>& est, const std::vector<TrajectoryPoint>& ref,
            double t0_s, double from_s, double to_s) {
  Score s;
  double sum_v2 = 0.0;
  size_t j = 0;
  for (const auto& e : est) {
    const double t = e.time.seconds() - t0_s;
    if (t < from_s || t >= to_s) continue;
    while (j < ref.size() && ref[j].time - e.time < -0.005)
      ++j;
    if (j == ref.size() || std::abs(ref[j].time - e.time) > 0.005) continue;
    const Eigen::Matrix3d r = rot_enu_from_ecef(llh_from_ecef(ref[j].p_ecef_m));
    const Eigen::Vector3d d = r * (e.p_ecef_m - ref[j].p_ecef_m);
    const Eigen::Vector3d dv = r * (e.v_ecef_m_s - ref[j].v_ecef_m_s);
    s.mean3_m += d.norm();
    s.mean2_m += d.head<2>().norm();
    s.max3_m = std::max(s.max3_m, d.norm());
    s.max2_m = std::max(s.max2_m, d.head<2>().norm());
    if (e.has_velocity) sum_v2 += dv.head<2>().squaredNorm();
    ++s.n;
  }
  if (s.n > 0) {
    s.mean3_m /= s.n;
    s.mean2_m /= s.n;
    if (est.front().has_velocity) s.vh_rms_m_s = std::sqrt(sum_v2 / s.n);
  }
  return s;
}

void log_score(const char* what, const Score& s) {
  std::printf("[ LC figure ] %-28s %3ld epochs: 3D mean %.3f max %.3f, 2D mean %.3f max %.3f m",
              what, s.n, s.mean3_m, s.max3_m, s.mean2_m, s.max2_m);
  if (s.vh_rms_m_s >= 0.0) std::printf(", horizontal velocity RMS %.3f m/s", s.vh_rms_m_s);
  std::printf("\n");
}

TEST(WalkLcSpp, LooselyCoupledSppAgainstTheRtkReference) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("walk_lc_spp");
  const fs::path spp = dir / "walk_spp.csv";
  ASSERT_EQ(test::run_plnav_logged(
                fmt::format("ls --rover {} --nav {} --iono-coeffs {} --out {}",
                            (data / "gnss_1730.obs").string(), (data / "gnss_1730.nav").string(),
                            kIonoCoeffs, spp.string()),
                dir / "ls.log"),
            0)
      << test::read_file(dir / "ls.log");
  for (const char* name : {"lc_spp.yaml", "lc_spp_withhold.yaml"}) {
    const fs::path cfg = example_copy(name, data, spp, dir);
    ASSERT_EQ(test::run_plnav_logged(fmt::format("fuse --config {} --out {}", cfg.string(),
                                                 (dir / (std::string(name) + ".csv")).string()),
                                     dir / "fuse.log"),
              0)
        << test::read_file(dir / "fuse.log");
  }
  const auto ls = read_trajectory(spp.string());
  const auto lc = read_trajectory((dir / "lc_spp.yaml.csv").string());
  const auto held = read_trajectory((dir / "lc_spp_withhold.yaml.csv").string());
  const auto ref = read_trajectory((data / "gnss_1730_sf_ellh.pos").string());
  ASSERT_EQ(ref.size(), 536u);
  ASSERT_TRUE(lc.front().has_velocity && ref.front().has_velocity);
  // The withhold windows count from the positions file's first epoch (plnav fuse's origin).
  const double t0 = ls.front().time.seconds();
  const Score s_ls = score(ls, ref, t0, 0.0, 1e9);
  const Score s_lc = score(lc, ref, t0, 0.0, 1e9);
  log_score("SPP (plnav ls)", s_ls);
  log_score("LC-SPP, all epochs", s_lc);
  Score in_win[3], lc_win[3];
  const double win_start_s[3] = {50.0, 80.0, 110.0};  // lc_spp_withhold.yaml, 10 s each
  for (int k = 0; k < 3; ++k) {
    in_win[k] = score(held, ref, t0, win_start_s[k], win_start_s[k] + 10.0);
    lc_win[k] = score(lc, ref, t0, win_start_s[k], win_start_s[k] + 10.0);
    log_score(fmt::format("LC-SPP withheld, window {}", k + 1).c_str(), in_win[k]);
    log_score(fmt::format("LC-SPP all fixes, window {}", k + 1).c_str(), lc_win[k]);
  }

  // 528 SPP epochs; the IMU starts 1.2 s after the GNSS, so the fusion has 523 (DATA.md).
  EXPECT_EQ(s_ls.n, 528);
  EXPECT_EQ(s_lc.n, 523);
  // Measured 2026-12-23 (README): LC-SPP 3D mean 8.92 m, max 10.78 m; 2D mean 8.55 m, max
  // 10.08 m; horizontal velocity RMS 0.335 m/s (the antenna velocity; SPP: 9.00 / 11.89, 8.49
  // / 10.95 m). The SPP error is a bias of metres (4 satellites, exactly determined; DATA.md),
  // which no fusion can see; the IMU removes the noise about it (SPP std 0.7 m horizontal, 1.9 m
  // up). So: the fused mean stays within 5 % of the SPP mean (the bias), the fused maxima fall
  // below SPP's (3D by more than 0.5 m, measured 1.1 m), and the figures stay within 10 % of the
  // measured ones (fixed files; the bound of every README figure), so that the tight coupling's
  // acceptance ("TC-UD 3D mean <= LC-SPP's, 2D max <= LC-SPP's, velocity RMS <= 0.5x") compares
  // with what is stated.
  EXPECT_NEAR(s_lc.mean3_m, s_ls.mean3_m, 0.05 * s_ls.mean3_m);
  EXPECT_LT(s_lc.max3_m, s_ls.max3_m - 0.5);
  EXPECT_LT(s_lc.max2_m, s_ls.max2_m);
  EXPECT_LE(s_lc.mean3_m, 9.8);
  EXPECT_LE(s_lc.max2_m, 11.1);
  EXPECT_LE(s_lc.vh_rms_m_s, 0.35);
  // Withheld 10 s every 30 s: IMU-only across 10 s at walking speed moves the window means by
  // decimetres about the bias (measured 3D means 9.77, 8.21, 8.63 m against 9.35, 8.41, 8.98 m
  // with the fixes): each window within 1 m of the run with all fixes, and within 10 % of its
  // figure.
  const double measured_win_3d_m[3] = {9.77, 8.21, 8.63};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(in_win[k].n, 40) << k;
    EXPECT_NEAR(in_win[k].mean3_m, lc_win[k].mean3_m, 1.0) << k;
    EXPECT_LE(in_win[k].mean3_m, 1.1 * measured_win_3d_m[k]) << k;
  }
}

/// Runs plnav ls (SPP) and plnav fuse on the example run files into dir; returns the SPP CSV.
fs::path run_walk(const fs::path& data, const fs::path& dir,
                  std::initializer_list<const char*> runs) {
  const fs::path spp = dir / "walk_spp.csv";
  EXPECT_EQ(test::run_plnav_logged(
                fmt::format("ls --rover {} --nav {} --iono-coeffs {} --out {}",
                            (data / "gnss_1730.obs").string(), (data / "gnss_1730.nav").string(),
                            kIonoCoeffs, spp.string()),
                dir / "ls.log"),
            0)
      << test::read_file(dir / "ls.log");
  for (const char* name : runs) {
    const fs::path cfg = example_copy(name, data, spp, dir);
    EXPECT_EQ(test::run_plnav_logged(fmt::format("fuse --config {} --out {}", cfg.string(),
                                                 (dir / (std::string(name) + ".csv")).string()),
                                     dir / "fuse.log"),
              0)
        << test::read_file(dir / "fuse.log");
  }
  return spp;
}

// Issue 21's acceptance on the real walk: the undifferenced tight coupling (rover pseudoranges
// and Doppler, no base; examples/walk/tc_ud.yaml) against LC-SPP (the same IMU set-up on plnav's
// SPP fixes), both scored against the RTK reference at the same epochs.
TEST(WalkTcUd, UndifferencedTightCouplingAgainstLcSpp) {
  PLNAV_DATA_OR_SKIP(data, "rtklibexplorer_gnss_imu/walk_0827");
  const fs::path dir = test::temp_dir("walk_tc_ud");
  const fs::path spp = run_walk(
      data, dir, {"lc_spp.yaml", "lc_spp_withhold.yaml", "tc_ud.yaml", "tc_ud_withhold.yaml"});
  if (HasFailure()) return;
  const auto t0 = read_trajectory(spp.string()).front().time.seconds();
  const auto ref = read_trajectory((data / "gnss_1730_sf_ellh.pos").string());
  const auto traj = [&](const char* name) {
    return read_trajectory((dir / (std::string(name) + ".csv")).string());
  };
  const auto lc = traj("lc_spp.yaml"), tc = traj("tc_ud.yaml");
  const auto lc_held = traj("lc_spp_withhold.yaml"), tc_held = traj("tc_ud_withhold.yaml");
  const Score s_lc = score(lc, ref, t0, 0.0, 1e9), s_tc = score(tc, ref, t0, 0.0, 1e9);
  log_score("LC-SPP, all epochs", s_lc);
  log_score("TC-UD, all epochs", s_tc);
  // Both write the 523 epochs with an SPP fix inside the IMU span (output.at positions).
  EXPECT_EQ(s_tc.n, s_lc.n);
  EXPECT_EQ(s_tc.n, 523);
  // Measured 2026-12-23: TC-UD 3D mean 8.84 m against LC-SPP 8.92 m; 2D max 9.07 against
  // 10.08 m; horizontal velocity RMS 0.155 against 0.335 m/s (0.46x). The position figures share
  // the SPP bias of 4 exactly determined satellites (examples/walk/README.md): the acceptance is
  // "not worse" (<=), which a TC that lost an epoch's geometry or its clock would break by
  // metres. The velocity is where the Doppler acts: <= 0.5x, the bound; the RTK
  // reference's own velocity noise while walking is ~0.14 m/s (docs/evaluate.md), so no
  // estimate scores far below it.
  EXPECT_LE(s_tc.mean3_m, s_lc.mean3_m);
  EXPECT_LE(s_tc.max2_m, s_lc.max2_m);
  EXPECT_LE(s_tc.vh_rms_m_s, 0.5 * s_lc.vh_rms_m_s);
  // All GNSS withheld 10 s every 30 s (gnss.withhold; LC-SPP: positions.withhold): the IMU bridges
  // each window. Measured 3D means in the windows: TC-UD 8.96 / 8.23 / 9.04 m against LC-SPP
  // 9.77 / 8.21 / 8.63 m, together 8.74 against 8.87 m (0.985x). Bound: the 1.05x over
  // the windows; per window 1.10x (measured up to 1.047x: a window's mean moves by decimetres
  // with the start of its IMU-only drift about a bias of metres).
  double tc_sum = 0.0, lc_sum = 0.0;
  const double win_start_s[3] = {50.0, 80.0, 110.0};
  for (int k = 0; k < 3; ++k) {
    const Score a = score(tc_held, ref, t0, win_start_s[k], win_start_s[k] + 10.0);
    const Score b = score(lc_held, ref, t0, win_start_s[k], win_start_s[k] + 10.0);
    log_score(fmt::format("TC-UD withheld, window {}", k + 1).c_str(), a);
    log_score(fmt::format("LC-SPP withheld, window {}", k + 1).c_str(), b);
    EXPECT_EQ(a.n, 40) << k;
    EXPECT_EQ(b.n, 40) << k;
    EXPECT_LE(a.mean3_m, 1.10 * b.mean3_m) << k;
    tc_sum += a.mean3_m;
    lc_sum += b.mean3_m;
  }
  EXPECT_LE(tc_sum, 1.05 * lc_sum);
}

}  // namespace
}  // namespace plnav
