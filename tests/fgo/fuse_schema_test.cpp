// The run-file schema (fuse_schema, issue 19): the printed resolved configuration is complete
// YAML that parses back to the same options (LC and TC), every key has a doc line, and the
// docs/fgo.md key tables are the ones generated from the schema.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/docs_table.hpp"
#include "common/fgo_options_same.hpp"
#include "plnav/core/constants.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/imu/imu_data.hpp"

namespace plnav::fgo {
namespace {

FuseConfig parse_text(const std::string& text) {
  return parse_fuse_config(YAML::Load(text), "run.yaml", documented_fuse_defaults());
}

/// Every field a run-file key sets, compared one by one (not through describe: a key the
/// writer forgot, or wrote in the wrong unit, shows here as the field it failed to carry).
void expect_same(const FuseConfig& a, const FuseConfig& b) {
  EXPECT_EQ(a.imu_file, b.imu_file);
  EXPECT_EQ(a.imu_format, b.imu_format);
  const ImuTableOptions &ia = a.imu_read, &ib = b.imu_read;
  EXPECT_EQ(ia.separator, ib.separator);
  EXPECT_EQ(ia.kind, ib.kind);
  EXPECT_EQ(ia.column_count, ib.column_count);
  EXPECT_EQ(ia.time_column, ib.time_column);
  EXPECT_EQ(ia.gyro_columns, ib.gyro_columns);
  EXPECT_EQ(ia.accel_columns, ib.accel_columns);
  EXPECT_EQ(ia.time_offset_s, ib.time_offset_s);
  EXPECT_EQ(ia.accel_unit, ib.accel_unit);
  EXPECT_EQ(ia.gyro_unit, ib.gyro_unit);
  EXPECT_EQ(ia.R_body_sensor, ib.R_body_sensor);
  EXPECT_EQ(a.imu_time_utc, b.imu_time_utc);
  EXPECT_EQ(a.imu_mounting_rpy_deg, b.imu_mounting_rpy_deg);
  const PositionReadOptions &pa = a.positions_read, &pb = b.positions_read;
  EXPECT_EQ(pa.format, pb.format);
  EXPECT_EQ(pa.keep_quality, pb.keep_quality);
  EXPECT_EQ(pa.skip_quality, pb.skip_quality);
  EXPECT_EQ(pa.sigma_override_h_m, pb.sigma_override_h_m);
  EXPECT_EQ(pa.sigma_override_u_m, pb.sigma_override_u_m);
  EXPECT_EQ(pa.chi2_flagged, pb.chi2_flagged);
  EXPECT_EQ(pa.layout.frame, pb.layout.frame);
  EXPECT_EQ(pa.layout.time, pb.layout.time);
  EXPECT_EQ(pa.layout.time_offset_s, pb.layout.time_offset_s);
  EXPECT_EQ(pa.layout.separator, pb.layout.separator);
  EXPECT_EQ(pa.layout.header, pb.layout.header);
  ASSERT_EQ(pa.layout.columns.has_value(), pb.layout.columns.has_value());
  if (pa.layout.columns) {
    EXPECT_EQ(pa.layout.columns->time, pb.layout.columns->time);
    EXPECT_EQ(pa.layout.columns->week, pb.layout.columns->week);
    EXPECT_EQ(pa.layout.columns->position, pb.layout.columns->position);
    EXPECT_EQ(pa.layout.columns->sigma, pb.layout.columns->sigma);
  }
  EXPECT_EQ(pa.max_pdop, pb.max_pdop);
  ASSERT_EQ(pa.local_origin.has_value(), pb.local_origin.has_value());
  if (pa.local_origin) {
    EXPECT_EQ(pa.local_origin->lat_deg, pb.local_origin->lat_deg);
    EXPECT_EQ(pa.local_origin->lon_deg, pb.local_origin->lon_deg);
    EXPECT_EQ(pa.local_origin->h_m, pb.local_origin->h_m);
  }
  ASSERT_EQ(a.withhold.size(), b.withhold.size());
  for (size_t i = 0; i < a.withhold.size(); ++i) {
    EXPECT_EQ(a.withhold[i].start_s, b.withhold[i].start_s);
    EXPECT_EQ(a.withhold[i].duration_s, b.withhold[i].duration_s);
  }
  EXPECT_EQ(a.positions_start_s, b.positions_start_s);
  EXPECT_EQ(a.positions_end_s, b.positions_end_s);
  EXPECT_EQ(a.output_at, b.output_at);
  EXPECT_EQ(a.output_at_file, b.output_at_file);
  EXPECT_EQ(a.output_fixed_lag, b.output_fixed_lag);
  EXPECT_EQ(a.positions_file, b.positions_file);
  EXPECT_EQ(a.positions_sigma_h_m, b.positions_sigma_h_m);
  EXPECT_EQ(a.positions_sigma_u_m, b.positions_sigma_u_m);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.mode_both, b.mode_both);
  EXPECT_EQ(a.init_llh_given, b.init_llh_given);
  EXPECT_EQ(std::isnan(a.auto_init.heading_deg), std::isnan(b.auto_init.heading_deg));
  if (!std::isnan(a.auto_init.heading_deg)) {
    EXPECT_EQ(a.auto_init.heading_deg, b.auto_init.heading_deg);
  }
  EXPECT_EQ(a.coupling, b.coupling);
  const GnssInputs &ga = a.gnss, &gb = b.gnss;
  EXPECT_EQ(ga.rover_file, gb.rover_file);
  EXPECT_EQ(ga.base_file, gb.base_file);
  EXPECT_EQ(ga.pl_config_file, gb.pl_config_file);
  EXPECT_EQ(ga.nav_files, gb.nav_files);
  EXPECT_EQ(ga.has_base_llh, gb.has_base_llh);
  EXPECT_EQ(ga.base_llh_deg_m, gb.base_llh_deg_m);
  EXPECT_EQ(ga.has_base_xyz, gb.has_base_xyz);
  EXPECT_EQ(ga.base_xyz_m, gb.base_xyz_m);
  EXPECT_EQ(ga.ls.code, gb.ls.code);
  EXPECT_EQ(ga.ls.max_gps, gb.ls.max_gps);
  EXPECT_EQ(ga.ls.elevation_mask_deg, gb.ls.elevation_mask_deg);
  EXPECT_EQ(ga.pls, gb.pls);
  EXPECT_EQ(ga.all_pls, gb.all_pls);
  EXPECT_EQ(ga.receiver_class, gb.receiver_class);
  EXPECT_EQ(ga.base_receiver_class, gb.base_receiver_class);
  EXPECT_EQ(ga.ls.sat_sigma_a_m, gb.ls.sat_sigma_a_m);
  EXPECT_EQ(ga.ls.sat_sigma_b_m, gb.ls.sat_sigma_b_m);
  EXPECT_EQ(ga.ls.pl_sigma_m, gb.ls.pl_sigma_m);
  const TightOptions &ta = a.tight, &tb = b.tight;
  EXPECT_EQ(ta.clock_white_frequency_m_sqrt_s, tb.clock_white_frequency_m_sqrt_s);
  EXPECT_EQ(ta.clock_random_walk_frequency_m_s_sqrt_s, tb.clock_random_walk_frequency_m_s_sqrt_s);
  EXPECT_EQ(ta.prior_clock_m, tb.prior_clock_m);
  EXPECT_EQ(ta.prior_clock_drift_m_s, tb.prior_clock_drift_m_s);
  EXPECT_EQ(ta.estimate_pl_bias, tb.estimate_pl_bias);
  EXPECT_EQ(ta.pl_bias_rw_m_sqrt_s, tb.pl_bias_rw_m_sqrt_s);
  EXPECT_EQ(ta.prior_pl_bias_m, tb.prior_pl_bias_m);
  EXPECT_EQ(ta.loss, tb.loss);
  EXPECT_EQ(ta.loss_scale, tb.loss_scale);
  EXPECT_EQ(ta.pseudorange_sigma_scale, tb.pseudorange_sigma_scale);
  EXPECT_EQ(ta.use_doppler, tb.use_doppler);
  EXPECT_EQ(ta.doppler_sigma_m_s, tb.doppler_sigma_m_s);
  EXPECT_EQ(ta.clock_jumps, tb.clock_jumps);
  EXPECT_EQ(a.init_mode, b.init_mode);
  EXPECT_EQ(a.init_llh, b.init_llh);
  EXPECT_EQ(a.init_vel_ned_m_s, b.init_vel_ned_m_s);
  EXPECT_EQ(a.init_rpy_deg, b.init_rpy_deg);
  EXPECT_EQ(a.reference_file, b.reference_file);
  const AutoInitOptions &aa = a.auto_init, &ab = b.auto_init;
  EXPECT_EQ(aa.static_window_s, ab.static_window_s);
  EXPECT_EQ(aa.standstill_accel_std_m_s2, ab.standstill_accel_std_m_s2);
  EXPECT_EQ(aa.standstill_gyro_std_rad_s, ab.standstill_gyro_std_rad_s);
  EXPECT_EQ(aa.fit_window_s, ab.fit_window_s);
  EXPECT_EQ(aa.min_displacement_m, ab.min_displacement_m);
  EXPECT_EQ(aa.max_tilt_deg, ab.max_tilt_deg);
  EXPECT_EQ(a.output_imu_rate, b.output_imu_rate);
  ::plnav::test::expect_same_fgo_options(a.fgo, b.fgo);
}

/// A loose run with a non-default value in (nearly) every key: an increments file, tab
/// separated, deg/s, UTC (the layout the issue's log misreported), values whose SI form is not
/// a short decimal (0.37 deg/sqrt(h), 3.3 deg).
const char* kLooseRun = R"(imu:
  file: /data/walk/imu.txt
  format: kf_gins
  mounting_rpy_deg: [180, 0, 90.5]
  kind: increments
  separator: tab
  column_count: 8
  columns: {time: 1, gyro: [2, 3, 4], accel: [5, 6, 7]}
  gyro_unit: deg_s
  accel_unit: g
  time: utc
  time_offset_s: 1234.5
noise:
  gyro_arw_deg_sqrt_h: 0.37
  accel_vrw_m_s_sqrt_h: 0.07
  gyro_bias_rw_deg_h_sqrt_h: 13.1
  accel_bias_rw_mg_sqrt_h: 0.33
lever_arm_frd_m: [0.1, -0.2, -0.3]
positions:
  file: /data/walk/rtk.pos
  format: rtklib_pos
  keep_quality: [1, 2]
  skip_quality: [2]
  origin_llh: [48.1, 11.6, 512.25]
  chi2_flagged: skip
  max_pdop: 7.5
  withhold: [{start_s: 10, duration_s: 5.5}, {start_s: 60, duration_s: 30}]
  start_s: 2.5
  end_s: 900
  sigma_h_m: 0.03
  sigma_u_m: 0.07
prior:
  position_m: 2.5
  velocity_m_s: 0.7
  roll_pitch_deg: 3.3
  yaw_deg: 17.7
  gyro_bias_deg_h: 33.3
  accel_bias_mg: 7.7
init:
  mode: config
  llh_deg_m: [48.1234567, 11.7654321, 601.5]
  velocity_ned_m_s: [1.5, -2, 0.25]
  rpy_deg: [1, -2, 93.7]
  reference_file: /data/walk/ref.csv
  static_window_s: 2.5
  min_displacement_m: 0.7
  standstill_accel_std_m_s2: 0.2
  standstill_gyro_std_rad_s: 0.03
  fit_window_s: 4.5
  max_tilt_deg: 45
solver:
  gate_sigma: 0
  gate_accel_sigma_m_s2: 2.5
  mode: fixed-lag
  robust_loss: cauchy
  loss_scale: 2.5
  position_whitening: {tau_s: 15, interval_s: 1}
  window_nodes: 25
  window_iterations: 6
  max_node_interval_s: 0.5
  max_imu_gap_s: 0.07
  max_imu_gap_error_s: 3
  earth_rotation: false
  max_iterations: 44
  compute_covariance: true
  warm_start_chunk_s: 120
  warm_start_max_iterations: 3
  keep_imu_samples: true
  build_threads: 2
output:
  imu_rate: false
  at: /data/walk/times.txt
  fixed_lag: both
)";

const char* kTightRun = R"(imu: {file: imu.csv}
coupling: tight
positions: {chi2_flagged: use}
gnss:
  receiver_class: sdr
  base_receiver_class: geodetic
  rover: /d/rover.obs
  base: /d/base.obs
  pl_config: /d/pl.yaml
  nav: [/d/a.nav, /d/b.nav]
  base_xyz_m: [4177000.125, 856000.5, 4728000.75]
  code: C1C,C1X
  max_gps: 7
  elevation_mask_deg: 12.5
  pls: [PL01, PL03]
  sat_sigma_a_m: 0.31
  sat_sigma_b_m: 0
  pl_sigma_m: 2.2
tight:
  clock_white_frequency_m_sqrt_s: 0.9
  clock_random_walk_frequency_m_s_sqrt_s: 0.35
  prior_clock_m: 500
  prior_clock_drift_m_s: 50
  estimate_pl_bias: true
  pl_bias_rw_m_sqrt_s: 0.02
  prior_pl_bias_m: 30
  robust_loss: cauchy
  loss_scale: 3.5
  doppler: false
  doppler_sigma_m_s: 0.25
  pseudorange_sigma_scale: 2.75
  clock_jumps: off
)";

/// describe(c) parses back to c (every field), and prints itself again identically.
void expect_round_trip(const FuseConfig& c) {
  const std::string text = describe(c);
  FuseConfig back;
  try {
    back = parse_text(text);
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << text;
  }
  SCOPED_TRACE(text);
  expect_same(c, back);
  EXPECT_EQ(describe(back), text);
}

TEST(FuseSchema, LooseConfigurationPrintsAndParsesBack) {
  const FuseConfig c = parse_text(kLooseRun);
  // The fixture is not the defaults (else the test could not fail): spot checks.
  EXPECT_EQ(c.imu_read.kind, ImuDataKind::kIncrements);
  EXPECT_EQ(c.imu_read.separator, Separator::kTab);
  EXPECT_EQ(c.fgo.prior.roll_pitch_rad, 3.3 * kDegToRad);
  EXPECT_EQ(c.fgo.position_cov_scale, position_whitening_scale(15.0, 1.0));
  EXPECT_EQ(c.output_at, OutputAt::kFile);
  EXPECT_EQ(c.withhold.size(), 2u);
  expect_round_trip(c);
  const std::string text = describe(c);
  // Item 5: the IMU layout as it is read, and no TC section in a loose run.
  for (const char* want :
       {"format: kf_gins", "kind: increments", "separator: tab", "gyro_unit: deg_s",
        "accel_unit: g", "time: utc", "columns: {time: 1, gyro: [2, 3, 4], accel: [5, 6, 7]}",
        "roll_pitch_deg: 3.3\n", "gyro_arw_deg_sqrt_h: 0.37\n", "coupling: loose"})
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
  for (const char* absent : {"gnss:", "tight:", "pseudorange_sigma_scale"})
    EXPECT_EQ(text.find(absent), std::string::npos) << absent << "\n" << text;
  // The documented defaults print and parse back too.
  expect_round_trip(documented_fuse_defaults());
}

TEST(FuseSchema, PositionLayoutPrintsAndParsesBack) {
  // Issue 19: a headerless local-frame table (unix UTC, x north, y east, z down) and its map.
  const FuseConfig c = parse_text(R"(imu: {file: /data/imu.csv}
positions:
  file: /data/vlp.txt
  format: ned
  columns: {time: 0, week: 4, position: [3, 1, 2], sigma: [5, 6, 7]}
  time: week_tow
  time_offset_s: -18.5
  separator: space
  header: none
  origin_llh: [48.1, 11.6, 512.25]
solver: {mode: [batch, fixed-lag]}
init: {mode: auto, heading_deg: 93.5}
)");
  EXPECT_TRUE(c.mode_both);
  EXPECT_EQ(c.positions_read.format, PositionFormat::kPlainCsv);
  EXPECT_EQ(c.positions_read.layout.frame, PositionFrame::kNed);
  ASSERT_TRUE(c.positions_read.layout.columns.has_value());
  EXPECT_EQ(c.positions_read.layout.columns->week, 4);
  expect_round_trip(c);
  const std::string text = describe(c);
  for (const char* want : {"format: ned", "mode: [batch, fixed-lag]", "heading_deg: 93.5",
                           "time: week_tow", "time_offset_s: -18.5",
                           "columns: {time: 0, week: 4, position: [3, 1, 2], sigma: [5, 6, 7]}"})
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
}

TEST(FuseSchema, TightConfigurationPrintsAndParsesBack) {
  const FuseConfig c = parse_text(kTightRun);
  EXPECT_EQ(c.gnss.receiver_class, "sdr");
  EXPECT_TRUE(c.gnss.has_base_xyz);
  EXPECT_EQ(c.gnss.nav_files.size(), 2u);
  EXPECT_EQ(c.tight.pseudorange_sigma_scale, 2.75);
  expect_round_trip(c);
  const std::string text = describe(c);
  // Item 5: the TC keys the log left out, and no LC-only position keys.
  for (const char* want :
       {"pls: [PL01, PL03]", "nav: [/d/a.nav, /d/b.nav]", "base: \"/d/base.obs\"", "C1C,C1X",
        "sat_sigma_a_m: 0.31", "pseudorange_sigma_scale: 2.75", "prior_clock_m: 500",
        "prior_clock_drift_m_s: 50",
        "base_xyz_m: [4177000.125, 856000.5, "
        "4728000.75]",
        "receiver_class: sdr", "base_receiver_class: geodetic", "chi2_flagged: use"})
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
  for (const char* absent : {"max_pdop", "withhold", "sigma_h_m", "base_llh_deg_m"})
    EXPECT_EQ(text.find(absent), std::string::npos) << absent << "\n" << text;
  // pls all / none and a base by LLH print and parse back as well.
  for (const char* gnss :
       {"  pls: none\n  base_llh_deg_m: [48.1, 11.6, 600]\n", "  pls: all\n", "  pls: []\n"}) {
    const FuseConfig g = parse_text(std::string("coupling: tight\ngnss:\n") + gnss);
    expect_round_trip(g);
  }
}

TEST(FuseSchema, PlsNoneIsTheEmptyList) {
  const FuseConfig none = parse_text("coupling: tight\ngnss:\n  pls: none\n");
  EXPECT_FALSE(none.gnss.all_pls);
  EXPECT_TRUE(none.gnss.pls.empty());
  const FuseConfig empty = parse_text("coupling: tight\ngnss:\n  pls: []\n");
  EXPECT_EQ(none.gnss.all_pls, empty.gnss.all_pls);
  EXPECT_TRUE(parse_text("gnss:\n  pls: all\n").gnss.all_pls);
  EXPECT_THROW(parse_text("gnss:\n  pls: some\n"), InputError);
}

TEST(FuseSchema, BaseXyzIsTheAlternativeToBaseLlh) {
  const FuseConfig c = parse_text("gnss:\n  base_xyz_m: [4177000, 856000, 4728000]\n");
  EXPECT_TRUE(c.gnss.has_base_xyz);
  EXPECT_FALSE(c.gnss.has_base_llh);
  EXPECT_EQ(c.gnss.base_xyz_m, Eigen::Vector3d(4177000, 856000, 4728000));
  EXPECT_EQ(c.gnss.base_xyz_line, 2);
  for (const auto& [text, line, what] :
       {std::tuple{"gnss:\n  base_llh_deg_m: [48, 11, 600]\n  base_xyz_m: [4177000, 856000, "
                   "4728000]\n",
                   3L, "not both"},
        // The origin of the Earth (a forgotten position) and a geodetic position given as XYZ.
        {"gnss:\n  base_xyz_m: [0, 0, 0]\n", 2L, "gnss.base_xyz_m"},
        {"gnss:\n  base_xyz_m: [48.1, 11.6, 600]\n", 2L, "above the ellipsoid"},
        {"gnss:\n  base_xyz_m: [1, 2]\n", 2L, "gnss.base_xyz_m"}}) {
    try {
      parse_text(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(FuseSchema, EveryKeyHasADocLineAndOnePath) {
  FuseConfig d = documented_fuse_defaults();
  schema::Catalogue cat;
  ASSERT_NO_THROW(fuse_schema(cat, d));  // throws for a key without a doc line or twice
  std::set<std::string> paths;
  for (const schema::KeyRow& r : cat.rows()) {
    EXPECT_FALSE(r.doc.empty()) << r.path;
    EXPECT_TRUE(paths.insert(r.path).second) << r.path;
  }
  for (const char* p :
       {"imu.columns", "gnss.pls", "gnss.nav", "gnss.base_xyz_m", "tight.clock_jumps",
        "solver.position_whitening", "positions.withhold", "lever_arm_frd_m"})
    EXPECT_EQ(paths.count(p), 1u) << p;
  EXPECT_GE(cat.rows().size(), 95u);
  // The printed configuration of a loose and of a tight run together hold every catalogued
  // key, but those that print only when given (a base position, an ENU origin, Klobuchar
  // coefficients, withhold windows) and the whitening model (printed as the position_cov_scale it
  // sets).
  FuseConfig tight = documented_fuse_defaults();
  tight.coupling = Coupling::kTight;
  const YAML::Node printed[] = {YAML::Load(describe(d)), YAML::Load(describe(tight))};
  const std::set<std::string> only_when_given = {
      "gnss.base_llh_deg_m", "gnss.base_xyz_m",  "positions.origin_llh",      "positions.columns",
      "init.llh_deg_m",      "init.heading_deg", "solver.position_whitening", "gnss.iono_coeffs",
      "positions.withhold",  "gnss.withhold"};
  for (const schema::KeyRow& r : cat.rows()) {
    if (only_when_given.count(r.path)) continue;
    const size_t dot = r.path.find('.');
    bool found = false;
    for (const YAML::Node& n : printed) {
      const YAML::Node& cn = n;
      found =
          found || (dot == std::string::npos
                        ? static_cast<bool>(cn[r.path])
                        : cn[r.path.substr(0, dot)] &&
                              static_cast<bool>(cn[r.path.substr(0, dot)][r.path.substr(dot + 1)]));
    }
    EXPECT_TRUE(found) << r.path << " is never printed";
  }
}

TEST(FuseSchema, DocsTablesAreTheGeneratedOnes) {
  // Regenerate with: PLNAV_UPDATE_DOCS=1 build/tests/test_fgo --gtest_filter='FuseSchema.Docs*'
  // (scripts/update-docs-keys.sh).
  ::plnav::test::expect_docs_table("fgo.md", "fuse keys", fuse_keys_markdown(false));
  ::plnav::test::expect_docs_table("fgo.md", "fuse tight keys", fuse_keys_markdown(true));
}

}  // namespace
}  // namespace plnav::fgo
