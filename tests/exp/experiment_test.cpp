// Experiment files: the simulator's emitted file loads with the documented values, omitted keys
// take the documented defaults, and every kind of bad file gives an InputError naming the file
// and the line of the offending key.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/text_lines.hpp"
#include "exp_fixture.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/exp/experiment.hpp"
#include "plnav/exp/runner.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::replace_once;
using test::simulated_default;
using test::write_file;

using test::line_of;

/// Writes text as name into the simulated folder (relative inputs resolve there), loads it and
/// expects an InputError at file:line whose message contains `what`.
void expect_load_error(const std::string& name, const std::string& text, long line,
                       const std::string& what) {
  const fs::path p = simulated_default() / name;
  write_file(p, text);
  try {
    exp::load_experiment(p.string());
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

using test::emitted;

TEST(Experiment, EmittedBySimulatorLoadsWithItsValues) {
  const exp::Experiment e =
      exp::load_experiment((simulated_default() / "experiment.yaml").string());
  EXPECT_EQ(e.name, "parking_lot");
  EXPECT_EQ(e.inputs.rover_obs, (simulated_default() / "rover.obs").lexically_normal().string());
  ASSERT_EQ(e.inputs.nav.size(), 1u);
  EXPECT_TRUE(fs::is_regular_file(e.inputs.nav[0]));
  EXPECT_EQ(e.ls.selection.max_gps, 4);
  EXPECT_NEAR(e.ls.selection.elev_mask_rad, 10.0 * kDegToRad, 1e-12);
  EXPECT_DOUBLE_EQ(e.evaluation.start_s, 30.0);  // scenario settling_s
  ASSERT_TRUE(e.evaluation.duration_s.has_value());
  EXPECT_DOUBLE_EQ(*e.evaluation.duration_s, 80.0);
  ASSERT_TRUE(e.base_ecef_m.has_value());
  // The scenario puts the base 60 m W, 85 m N, 12 m up of the origin: ~105 m away.
  const double d = (*e.base_ecef_m - ecef_from_llh({48.08, 11.638, 603.0})).norm();
  EXPECT_NEAR(d, std::sqrt(60.0 * 60 + 85 * 85 + 12 * 12), 0.5);
  ASSERT_EQ(e.configurations.size(), 4u);
  EXPECT_EQ(e.configurations[0].name, "GPS");
  EXPECT_TRUE(e.configurations[0].pls.empty());
  EXPECT_EQ(e.configurations[1].name, "GPS+2PL");
  EXPECT_EQ(e.configurations[1].pls, (std::vector<std::string>{"PL01", "PL02"}));
  EXPECT_FALSE(e.scenario.empty());
}

TEST(Experiment, OmittedKeysTakeTheDocumentedDefaults) {
  const fs::path p = simulated_default() / "minimal.yaml";
  write_file(p,
             "name: minimal\ninputs: {rover_obs: rover.obs, base_obs: base.obs, nav: "
             "brdc0010.22n, pl_config: pl.yaml, truth: truth.csv}\n");
  const exp::Experiment e = exp::load_experiment(p.string());
  // Every GPS satellite above the mask: the one LS schema's default of plnav ls, fuse and
  // experiments (docs/ls.md "LS options"; experiments defaulted to 4 before).
  EXPECT_EQ(e.ls.selection.max_gps, 0);
  // The one estimator default of plnav ls, fuse and experiments, rnx2rtkp's 15 deg (issue 19
  // item 12; issue 8 item 7 had set 10 deg for experiments only).
  EXPECT_NEAR(e.ls.selection.elev_mask_rad, 15.0 * kDegToRad, 1e-12);
  EXPECT_FALSE(e.ls.selection.all_pls);
  EXPECT_EQ(e.evaluation.start_s, 0.0);
  EXPECT_FALSE(e.evaluation.duration_s.has_value());
  EXPECT_EQ(e.evaluation.reference, exp::TruthReference::kAntenna);
  EXPECT_FALSE(e.base_ecef_m.has_value());
  EXPECT_TRUE(e.inputs.imu.empty());
  ASSERT_EQ(e.configurations.size(), 4u);
  EXPECT_EQ(e.configurations[3].name, "GPS+PL02");
  EXPECT_EQ(e.configurations[3].pls, std::vector<std::string>{"PL02"});
}

TEST(Experiment, FgoSettings) {
  const fs::path p = simulated_default() / "fgo_auto.yaml";
  write_file(p, emitted() + "fgo: {init: truth}\n");
  const exp::Experiment a = exp::load_experiment(p.string());
  EXPECT_TRUE(a.fgo.enabled);
  EXPECT_TRUE(a.fgo.init_from_truth);
  write_file(p, emitted() + "fgo: false\n");
  EXPECT_FALSE(exp::load_experiment(p.string()).fgo.enabled);
  const exp::Experiment d =
      exp::load_experiment((simulated_default() / "experiment.yaml").string());
  EXPECT_TRUE(d.fgo.enabled);
  EXPECT_FALSE(d.fgo.init_from_truth);  // issue 8: experiments initialise from the data
}

TEST(Experiment, UnknownKeysAreErrors) {
  const std::string top = emitted() + "colour: red\n";
  expect_load_error("bad_top_key.yaml", top, line_of(top, "colour:"), "unknown key 'colour'");
  const std::string nested =
      replace_once(emitted(), "  max_gps: 4\n", "  max_gps: 4\n  max_glo: 3\n");
  expect_load_error("bad_ls_key.yaml", nested, line_of(nested, "max_glo"), "unknown key 'max_glo'");
  const std::string cfg = replace_once(emitted(), "{name: GPS, pls: []}", "{name: GPS, plz: []}");
  expect_load_error("bad_cfg_key.yaml", cfg, line_of(cfg, "plz"), "unknown key 'plz'");
}

TEST(Experiment, MissingFilesAreErrors) {
  const std::string t = replace_once(emitted(), "rover_obs: rover.obs", "rover_obs: nothere.obs");
  expect_load_error("bad_missing.yaml", t, line_of(t, "nothere.obs"), "does not exist");
  const std::string s = replace_once(emitted(), "truth: truth.csv", "truth: truth_missing.csv");
  expect_load_error("bad_missing_truth.yaml", s, line_of(s, "truth_missing"), "does not exist");
  // A name the file system refuses (longer than NAME_MAX) is the same file:line error, not a
  // bare std::filesystem exception.
  const std::string l =
      replace_once(emitted(), "imu: imu.csv", "imu: " + std::string(300, 'a') + ".csv");
  expect_load_error("bad_long_name.yaml", l, line_of(l, "aaaa"), "does not exist");
}

TEST(Experiment, BadValuesAreErrors) {
  const std::string a = replace_once(emitted(), "max_gps: 4", "max_gps: -1");
  expect_load_error("bad_maxgps.yaml", a, line_of(a, "max_gps"), "max_gps");
  const std::string b = replace_once(emitted(), "reference: antenna", "reference: wheel");
  expect_load_error("bad_ref.yaml", b, line_of(b, "reference"), "antenna or imu");
  const std::string c = replace_once(emitted(), "duration_s: 80", "duration_s: eighty");
  expect_load_error("bad_duration.yaml", c, line_of(c, "duration_s"), "number");
  const std::string f = emitted() + "fgo: {init: guess}\n";
  expect_load_error("bad_fgo_init.yaml", f, line_of(f, "guess"), "truth or auto");
  const std::string g = emitted() + "fgo: maybe\n";
  expect_load_error("bad_fgo.yaml", g, line_of(g, "maybe"), "true or false");
  const std::string d = emitted() + "  - {name: GPS, pls: []}\n";
  const long last_line = static_cast<long>(std::count(d.begin(), d.end(), '\n'));
  expect_load_error("bad_twice.yaml", d, last_line, "twice");
}

TEST(Experiment, YamlSyntaxErrorNamesTheLine) {
  const std::string t = emitted() + "ls: [unclosed\n";
  const fs::path p = simulated_default() / "bad_syntax.yaml";
  write_file(p, t);
  try {
    exp::load_experiment(p.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_GE(e.line(), line_of(t, "[unclosed"));  // yaml-cpp marks where it gave up
    EXPECT_NE(std::string(e.what()).find("syntax"), std::string::npos) << e.what();
  }
}

TEST(Experiment, PseudoliteIdNotInThePlConfig) {
  const std::string t = emitted() + "  - {name: GPS+PL07, pls: [PL07]}\n";
  expect_load_error("bad_pl_id.yaml", t, line_of(t, "PL07"), "'PL07' is not in");
}

TEST(Experiment, PseudoliteSatelliteAbsentFromTheRinex) {
  // PL03 exists in the PL config (as E53) but no receiver recorded it.
  std::string pl = read_file(simulated_default() / "pl.yaml");
  pl += "  - id: PL03\n    sat: E53\n    llh_deg_m: [48.0801, 11.6385, 606.0]\n";
  write_file(simulated_default() / "pl_with_pl03.yaml", pl);
  std::string t = replace_once(emitted(), "pl_config: pl.yaml", "pl_config: pl_with_pl03.yaml");
  t += "  - {name: GPS+PL03, pls: [PL03]}\n";
  const fs::path p = simulated_default() / "bad_pl_sat.yaml";
  write_file(p, t);
  const exp::Experiment e = exp::load_experiment(p.string());
  try {
    exp::load_recording(e);
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.file(), p.string());
    EXPECT_EQ(ex.line(), line_of(t, "GPS+PL03"));
    EXPECT_NE(std::string(ex.what()).find("E53"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("rover"), std::string::npos) << ex.what();
  }
}

/// The nav file restricted to the records of the first hours of the day: the 18:28 recording is
/// then hours beyond every record's 2 h validity.
void write_early_nav(const fs::path& from, const fs::path& to) {
  std::istringstream is(read_file(from));
  std::string out, line;
  bool header = true;
  int in_record = 0;
  bool keep = false;
  while (std::getline(is, line)) {
    if (header) {
      out += line + "\n";
      header = line.find("END OF HEADER") == std::string::npos;
      continue;
    }
    if (in_record == 0) keep = std::stoi(line.substr(12, 3)) < 3;  // epoch hour field
    if (keep) out += line + "\n";
    in_record = (in_record + 1) % 8;
  }
  write_file(to, out);
}

TEST(Experiment, RecordingOutsideTheNavValidity) {
  write_early_nav(simulated_default() / "brdc0010.22n", simulated_default() / "early.22n");
  const std::string t = replace_once(emitted(), "nav: brdc0010.22n", "nav: early.22n");
  const fs::path p = simulated_default() / "bad_nav_time.yaml";
  write_file(p, t);
  const exp::Experiment e = exp::load_experiment(p.string());
  try {
    exp::load_recording(e);
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.file(), p.string());
    EXPECT_EQ(ex.line(), line_of(t, "inputs:"));
    EXPECT_NE(std::string(ex.what()).find("outside the nav validity"), std::string::npos)
        << ex.what();
    EXPECT_NE(std::string(ex.what()).find("early.22n"), std::string::npos) << ex.what();
  }
}

TEST(Experiment, EvaluationWindowOutsideTheData) {
  const std::string t = replace_once(emitted(), "duration_s: 80", "duration_s: 200");
  const fs::path p = simulated_default() / "bad_window.yaml";
  write_file(p, t);
  const exp::Experiment e = exp::load_experiment(p.string());
  try {
    exp::load_recording(e);
    ADD_FAILURE() << "no error";
  } catch (const InputError& ex) {
    EXPECT_EQ(ex.line(), line_of(t, "evaluation:"));
    EXPECT_NE(std::string(ex.what()).find("outside the rover data"), std::string::npos)
        << ex.what();
  }
}

}  // namespace
}  // namespace plnav
