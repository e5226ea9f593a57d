// Issue 19: one LS-options schema (plnav/gnss/ls_schema.hpp) serves plnav fuse's `gnss:`
// section, the experiment's `ls:` section and plnav ls's command line: the same defaults
// through all three readers, and a key out of range refused by each with its place.
#include <filesystem>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include "../../apps/plnav/schema_cli.hpp"
#include "common/docs_table.hpp"
#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/ls_schema.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

/// plnav ls's reading of its LS options (cmd_ls.cpp run_options): the default class's sigmas,
/// then the options given in args.
LsRunOptions ls_cli(std::vector<std::string> args) {
  CLI::App app("ls");
  cli::SchemaCli options(&ls_cli_name);
  LsKeys shown;
  options.add(app, [&](schema::Visitor& v) { ls_schema(v, shown); });
  args.insert(args.begin(), "plnav-ls");
  std::vector<const char*> argv;
  for (const std::string& a : args)
    argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  LsKeys k;
  set_class_defaults(k, default_receiver_pair());
  options.apply([&](schema::Visitor& v) { ls_schema(v, k); });
  LsRunOptions o;
  apply_ls_keys(k, o, "--code");
  return o;
}

/// fuse's TC LS options (cmd_fuse.cpp) from a run file's text.
LsRunOptions fuse_ls(const std::string& text) {
  const fgo::FuseConfig c =
      fgo::parse_fuse_config(YAML::Load(text), "run.yaml", fgo::documented_fuse_defaults());
  LsRunOptions o;
  apply_ls_keys(c.gnss.ls, o, "gnss.code");
  return o;
}

exp::Experiment experiment(const std::string& name, const std::string& ls_section) {
  const fs::path p = test::simulated_default() / name;
  test::write_file(p,
                   "name: lsschema\ninputs: {rover_obs: rover.obs, base_obs: base.obs, nav: "
                   "brdc0010.22n, pl_config: pl.yaml, truth: truth.csv}\n" +
                       ls_section);
  return exp::load_experiment(p.string());
}

void expect_same(const LsRunOptions& a, const LsRunOptions& b, const std::string& who) {
  SCOPED_TRACE(who);
  ASSERT_EQ(a.codes.size(), b.codes.size());
  for (size_t i = 0; i < a.codes.size(); ++i)
    EXPECT_EQ(a.codes[i], b.codes[i]);
  EXPECT_EQ(a.selection.max_gps, b.selection.max_gps);
  EXPECT_EQ(a.selection.elev_mask_rad, b.selection.elev_mask_rad);
  EXPECT_EQ(a.selection.systems, b.selection.systems);
  EXPECT_EQ(a.ls.sat_sigma_a_m, b.ls.sat_sigma_a_m);
  EXPECT_EQ(a.ls.sat_sigma_b_m, b.ls.sat_sigma_b_m);
  EXPECT_EQ(a.ls.pl_sigma_m, b.ls.pl_sigma_m);
  EXPECT_EQ(a.ls.chi2_mode, b.ls.chi2_mode);
  EXPECT_EQ(a.ls.chi2_false_alarm, b.ls.chi2_false_alarm);
  EXPECT_EQ(a.estimate_pl_bias, b.estimate_pl_bias);
  EXPECT_EQ(a.smoothing_epochs, b.smoothing_epochs);
}

TEST(LsSchema, OneDeclarationGivesTheSameDefaultsThroughAllThreeReaders) {
  const LsRunOptions ls = ls_cli({});
  // The documented defaults (docs/ls.md "LS options"), independently of the schema: C1C,
  // every GPS satellite above rnx2rtkp's 15 deg, GPS only, the default class's (u-blox)
  // weighting, chi2 flag at 1e-3, no PL bias, no smoothing.
  ASSERT_EQ(ls.codes.size(), 1u);
  EXPECT_EQ(ls.codes[0], obs_code("C1C"));
  EXPECT_EQ(ls.selection.max_gps, 0);
  EXPECT_DOUBLE_EQ(ls.selection.elev_mask_rad * kRadToDeg, 15.0);
  EXPECT_EQ(ls.selection.systems, "G");
  EXPECT_EQ(ls.ls.sat_sigma_a_m, receiver_class("ublox").sat_sigma_a_m);
  EXPECT_EQ(ls.ls.sat_sigma_b_m, receiver_class("ublox").sat_sigma_b_m);
  EXPECT_EQ(ls.ls.pl_sigma_m, receiver_class("ublox").pl_sigma_m);
  EXPECT_EQ(ls.ls.chi2_mode, Chi2Mode::kFlag);
  EXPECT_EQ(ls.ls.chi2_false_alarm, 1e-3);
  EXPECT_FALSE(ls.estimate_pl_bias);
  EXPECT_EQ(ls.smoothing_epochs, 0);
  expect_same(fuse_ls("gnss: {}\n"), ls, "fuse gnss: {}");
  expect_same(experiment("ls_schema_none.yaml", "").ls, ls, "experiment without ls:");
  expect_same(experiment("ls_schema_empty.yaml", "ls: {}\n").ls, ls, "experiment ls: {}");
}

TEST(LsSchema, AGivenKeyReadsTheSameInAllThree) {
  const LsRunOptions ls = ls_cli({"--code", "C1C,C1X", "--max-gps", "6", "--elev-mask", "12.5",
                                  "--sigma-a", "0.4", "--sigma-b", "0", "--pl-sigma", "2"});
  EXPECT_EQ(ls.selection.max_gps, 6);
  EXPECT_EQ(ls.ls.sat_sigma_b_m, 0.0);
  const std::string keys =
      "  code: C1C,C1X\n  max_gps: 6\n  elevation_mask_deg: 12.5\n  sat_sigma_a_m: 0.4\n"
      "  sat_sigma_b_m: 0\n  pl_sigma_m: 2\n";
  expect_same(fuse_ls("gnss:\n" + keys), ls, "fuse");
  expect_same(experiment("ls_schema_given.yaml", "ls:\n" + keys).ls, ls, "experiment");
}

TEST(LsSchema, AKeyOutOfRangeIsRefusedByEachReaderWithItsPlace) {
  // 95 deg: above the mask limit (limits::kMaxElevationMask_deg = 89 deg).
  try {
    (void)fuse_ls("gnss:\n  max_gps: 4\n  elevation_mask_deg: 95\n");
    ADD_FAILURE() << "fuse: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "run.yaml");
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnss.elevation_mask_deg"), std::string::npos) << e.what();
  }
  try {
    (void)experiment("ls_schema_bad.yaml", "ls:\n  max_gps: 4\n  elevation_mask_deg: 95\n");
    ADD_FAILURE() << "experiment: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (test::simulated_default() / "ls_schema_bad.yaml").string());
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(std::string(e.what()).find("ls.elevation_mask_deg"), std::string::npos) << e.what();
  }
  try {
    (void)ls_cli({"--elev-mask", "95"});
    ADD_FAILURE() << "ls: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--elev-mask: 95 is not in [-5, 89] deg");
  }
  try {
    (void)ls_cli({"--chi2", "maybe"});
    ADD_FAILURE() << "ls: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--chi2: expected off, flag or reject, got 'maybe'");
  }
  try {
    (void)ls_cli({"--code", "C1"});
    ADD_FAILURE() << "ls: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--code 'C1': ", 0), 0u) << e.what();
  }
}

TEST(LsSchema, DocsTableIsTheGeneratedOne) {
  // Regenerate with: PLNAV_UPDATE_DOCS=1 build/tests/test_exp --gtest_filter='LsSchema.Docs*'
  // (scripts/update-docs-keys.sh).
  ::plnav::test::expect_docs_table("ls.md", "ls keys", ls_keys_markdown());
}

}  // namespace
}  // namespace plnav
