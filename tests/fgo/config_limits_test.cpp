// The fuse run file through the strict reader: limits (docs/limits.md) checked at the key with
// file:line and the key path, duplicate keys refused, the documented defaults exact.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/limits.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo {
namespace {

FuseConfig parse(const std::string& text) {
  return parse_fuse_config(YAML::Load(text), "run.yaml", documented_fuse_defaults());
}

/// The InputError text must raise; checks its file, line and that it names key.
void expect_error(const std::string& text, long line, const std::string& key) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "run.yaml") << e.what();
    EXPECT_EQ(e.line(), line) << text << "\n" << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

// Issue 19: the run file's positions go through the one position reader (yaml::read_position),
// with its messages: the key path, the line of the key and the limit.
TEST(FuseConfigLimits, PositionKeysGoThroughTheOnePositionReader) {
  expect_error("init:\n  mode: config\n  llh_deg_m: [48, 361, 600]\n", 3,
               "init.llh_deg_m: longitude 361 deg is outside [-360, 360] deg");
  expect_error("positions:\n  origin_llh: [91, 11, 600]\n", 2,
               "positions.origin_llh: latitude 91 deg is outside [-90, 90] deg");
  expect_error("positions:\n  origin_llh: [48, 11, 60000]\n", 2,
               "positions.origin_llh: height 60000 m above the ellipsoid");
  // Two base forms: refused at the later key, naming both keys and lines.
  expect_error(
      "gnss:\n  base_xyz_m: [4177000, 856000, 4728000]\n  base_llh_deg_m: [48, 11, "
      "600]\n",
      3, "not both gnss.base_xyz_m (line 2) and gnss.base_llh_deg_m (line 3)");
  // km written as m: 6378 m from the Earth's centre (the ECEF radius check of read_position).
  expect_error("gnss:\n  base_xyz_m: [4177, 856, 4728]\n", 2,
               "gnss.base_xyz_m: 6366.64 m from the Earth's centre");
  // The values read are the file's, in both forms.
  const FuseConfig c = parse("gnss:\n  base_llh_deg_m: [48.1, 11.6, 600.5]\n");
  EXPECT_EQ(c.gnss.base_llh_deg_m, Eigen::Vector3d(48.1, 11.6, 600.5));
  EXPECT_EQ(c.gnss.base_llh_line, 2);
  EXPECT_FALSE(c.gnss.has_base_xyz);
}

TEST(FuseConfigLimits, OutOfRangeKeysNameLineAndPath) {
  // 1e-9 s asked for ~1e9 nodes per second of data (GBs); limits::kMinNodeInterval_s = 1 ms.
  expect_error("solver:\n  mode: batch\n  max_node_interval_s: 1e-9\n", 3,
               "solver.max_node_interval_s");
  // Latitude beyond 90 deg used to reach Ceres and abort.
  expect_error("init:\n  mode: config\n  llh_deg_m: [91, 11, 600]\n  rpy_deg: [0, 0, 0]\n", 3,
               "init.llh_deg_m");
  // A config position 1e9 m above the ellipsoid.
  expect_error("init:\n  mode: config\n  llh_deg_m: [48, 11, 1e9]\n  rpy_deg: [0, 0, 0]\n", 3,
               "height");
  expect_error("init:\n  velocity_ned_m_s: [1e9, 0, 0]\n", 2, "init.velocity_ned_m_s[0]");
  expect_error("lever_arm_frd_m: [0, 0, 1e10]\n", 1, "lever_arm_frd_m[2]");
  expect_error("noise:\n  gyro_bias_rw_deg_h_sqrt_h: 1e300\n", 2,
               "noise.gyro_bias_rw_deg_h_sqrt_h");
  expect_error("noise:\n  gyro_arw_deg_sqrt_h: 1e300\n", 2, "noise.gyro_arw_deg_sqrt_h");
  expect_error("tight:\n  clock_random_walk_frequency_m_s_sqrt_s: 1e300\n", 2,
               "tight.clock_random_walk_frequency_m_s_sqrt_s");
  expect_error("gnss:\n  pl_sigma_m: 1e9\n", 2, "gnss.pl_sigma_m");
}

TEST(FuseConfigLimits, StrictTypesAndDuplicates) {
  expect_error("solver:\n  window_nodes: 2.7\n", 2, "solver.window_nodes");
  expect_error("solver:\n  max_iterations: 1e30\n", 2, "integer");
  expect_error("solver:\n  earth_rotation: yes\n", 2, "true or false");
  expect_error("solver:\n  loss_scale: .nan\n", 2, "finite");
  // yaml-cpp keeps both entries of a repeated key; map[key] would silently take the first.
  expect_error("positions:\n  file: a.pos\npositions:\n  file: b.pos\n", 3, "duplicate key");
  expect_error("prior:\n  yaw_deg: 5\n  yaw_deg: 6\n", 3, "duplicate key 'yaw_deg' in prior");
  expect_error("solver:\n  max_node_intervals: 1\n", 2, "allowed:");
}

TEST(FuseConfigLimits, PositionSigmaZeroMeansFromTheFileForBoth) {
  // sigma_h_m 0 takes both sigmas from the file, so a lone sigma_u_m is refused with the
  // reason (before: refused later as "a zero sigma").
  expect_error("positions:\n  file: a.pos\n  sigma_h_m: 0\n  sigma_u_m: 4\n", 4,
               "sigma_h_m 0 takes both sigmas from the file");
  const FuseConfig both = parse("positions:\n  file: a.pos\n  sigma_h_m: 0\n  sigma_u_m: 0\n");
  EXPECT_EQ(both.positions_sigma_h_m, 0.0);
  const FuseConfig h = parse("positions:\n  file: a.pos\n  sigma_h_m: 0.5\n");
  EXPECT_EQ(h.positions_sigma_h_m, 0.5);
  EXPECT_EQ(h.positions_sigma_u_m, 0.0);  // 0 = same as sigma_h_m (docs/fgo.md)
  expect_error("positions:\n  sigma_h_m: 1e-9\n", 2, "positions.sigma_h_m");
}

TEST(FuseConfigLimits, LimitsThemselvesAreAccepted) {
  // The bounds are inclusive: the smallest node interval and the largest lever arm load.
  const FuseConfig c =
      parse("solver:\n  max_node_interval_s: 0.001\nlever_arm_frd_m: [50, -50, 0]\n");
  EXPECT_EQ(c.fgo.max_node_interval_s, limits::kMinNodeInterval_s);
  EXPECT_EQ(c.fgo.lever_arm_frd_m.x(), limits::kMaxLeverArm_m);
}

TEST(FuseConfigDefaults, DocumentedValuesAreExactWithOrWithoutASection) {
  // The defaults are written once in documented units (FuseDefaults); a present prior section
  // without roll_pitch_deg used to fall back to 2 deg, an absent one to 0.0349 rad (1.99962).
  const double expect_rp = 2.0 * kDegToRad, expect_yaw = 10.0 * kDegToRad;
  for (const char* text : {"coupling: loose\n", "prior:\n  position_m: 1.0\n"}) {
    const FuseConfig c = parse(text);
    EXPECT_EQ(c.fgo.prior.roll_pitch_rad, expect_rp) << text;
    EXPECT_EQ(c.fgo.prior.yaw_rad, expect_yaw) << text;
    EXPECT_NEAR(c.fgo.prior.gyro_bias_rad_s, 50.0 * kDegToRad / 3600.0, 1e-18) << text;
    EXPECT_NEAR(c.fgo.prior.accel_bias_m_s2, 5.0e-3 * 9.80665, 1e-15) << text;
  }
  // The run log prints the documented value, not a rounded conversion.
  const std::string d = describe(parse("coupling: loose\n"));
  EXPECT_NE(d.find("roll_pitch_deg: 2\n"), std::string::npos) << d;
  EXPECT_NE(d.find("yaw_deg: 10\n"), std::string::npos) << d;
  EXPECT_NE(d.find("gyro_bias_deg_h: 50\n"), std::string::npos) << d;
  EXPECT_NE(d.find("accel_bias_mg: 5\n"), std::string::npos) << d;
  // Noise: 0.3 deg/sqrt(h) = 0.3 * pi/180 / 60 rad/s/sqrt(Hz).
  EXPECT_NEAR(parse("coupling: loose\n").fgo.noise.gyro_noise_rad_s_sqrt_hz, 0.3 * kDegToRad / 60.0,
              1e-18);
}

TEST(FuseConfigBatchScale, KeysReadWithFgoOptionsDefaults) {
  // Absent keys keep FgoOptions' defaults (the one copy): compare with a default FgoOptions.
  const FgoOptions def;
  const FuseConfig d = parse("solver:\n  mode: batch\n");
  EXPECT_EQ(d.fgo.warm_start_chunk_s, def.warm_start_chunk_s);
  EXPECT_EQ(d.fgo.keep_imu_samples, def.keep_imu_samples);
  EXPECT_EQ(d.fgo.build_threads, def.build_threads);
  EXPECT_EQ(d.fgo.warm_start_max_iterations, def.warm_start_max_iterations);
  EXPECT_EQ(parse("solver:\n  warm_start_max_iterations: 7\n").fgo.warm_start_max_iterations, 7);
  const FuseConfig c =
      parse("solver:\n  warm_start_chunk_s: 120.5\n  keep_imu_samples: true\n  build_threads: 2\n");
  EXPECT_EQ(c.fgo.warm_start_chunk_s, 120.5);
  EXPECT_TRUE(c.fgo.keep_imu_samples);
  EXPECT_EQ(c.fgo.build_threads, 2);
  // 0 is documented: warm start off, build threads = the hardware's; the caps are inclusive.
  const FuseConfig z = parse("solver:\n  warm_start_chunk_s: 0\n  build_threads: 0\n");
  EXPECT_EQ(z.fgo.warm_start_chunk_s, 0.0);
  EXPECT_EQ(z.fgo.build_threads, 0);
  const FuseConfig m = parse("solver:\n  warm_start_chunk_s: 604800\n  build_threads: 1024\n");
  EXPECT_EQ(m.fgo.warm_start_chunk_s, limits::kMaxDuration_s);
  EXPECT_EQ(m.fgo.build_threads, FgoOptions::kMaxBuildThreads);
  // The resolved configuration prints them.
  const std::string text = describe(c);
  EXPECT_NE(text.find("  warm_start_chunk_s: 120.5\n  warm_start_max_iterations: 2\n  "
                      "keep_imu_samples: true\n  build_threads: 2\n"),
            std::string::npos)
      << text;
}

TEST(FuseConfigBatchScale, BadValuesNameLineAndKey) {
  expect_error("solver:\n  mode: batch\n  build_threads: 2.7\n", 3, "solver.build_threads");
  expect_error("solver:\n  build_threads: -1\n", 2, "solver.build_threads");
  expect_error("solver:\n  build_threads: 1025\n", 2, "solver.build_threads");
  expect_error("solver:\n  warm_start_chunk_s: -60\n", 2, "solver.warm_start_chunk_s");
  expect_error("solver:\n  warm_start_chunk_s: .inf\n", 2, "solver.warm_start_chunk_s");
  expect_error("solver:\n  warm_start_chunk_s: 1e9\n", 2, "solver.warm_start_chunk_s");
  expect_error("solver:\n  warm_start_chunk_s: ten\n", 2, "solver.warm_start_chunk_s");
  expect_error("solver:\n  keep_imu_samples: 1\n", 2, "true or false");
  expect_error("solver:\n  warm_start_max_iterations: 0\n", 2, "solver.warm_start_max_iterations");
  expect_error("solver:\n  warm_start_max_iterations: 1.5\n", 2,
               "solver.warm_start_max_iterations");
  expect_error("solver:\n  keep_imu_sample: true\n", 2, "allowed:");
  // An experiment's fgo.solver section is read by the same function.
  try {
    parse_fuse_config(YAML::Load("solver:\n  build_threads: 2.7\n"), "exp.yaml",
                      documented_fuse_defaults(), "fgo");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("fgo.solver.build_threads"), std::string::npos)
        << e.what();
  }
}

TEST(FuseConfigLimits, ExperimentPrefixNamesTheFullPath) {
  try {
    parse_fuse_config(YAML::Load("solver:\n  max_node_interval_s: 0\n"), "exp.yaml",
                      documented_fuse_defaults(), "fgo");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("fgo.solver.max_node_interval_s"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plnav::fgo
