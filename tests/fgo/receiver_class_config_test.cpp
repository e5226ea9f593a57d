// gnss.receiver_class / gnss.base_receiver_class of the fuse run file (issue 18 item 2): the
// class pair sets the defaults of the GNSS weighting and of the tight options, explicit keys
// override them in any order, the resolved configuration names the class and each value, and
// an unknown class is an error at file:line naming the valid classes.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "plnav/core/error.hpp"
#include "plnav/fgo/config.hpp"
#include "plnav/gnss/receiver_class.hpp"

namespace plnav::fgo {
namespace {

FuseConfig parse_run(const std::string& text) {
  return parse_fuse_config(YAML::Load(text), "run.yaml", documented_fuse_defaults());
}

TEST(FuseReceiverClass, DefaultsAreTheUbloxPair) {
  const ReceiverPairDefaults& d = default_receiver_pair();
  EXPECT_EQ(d.rover_class, "ublox");
  for (const FuseConfig& c :
       {documented_fuse_defaults(), parse_run("coupling: tight\ngnss:\n  base: base.obs\n")}) {
    EXPECT_EQ(c.gnss.receiver_class, "ublox");
    EXPECT_EQ(c.gnss.base_receiver_class, "ublox");
    EXPECT_EQ(c.gnss.ls.sat_sigma_a_m, d.sat_sigma_a_m);
    EXPECT_EQ(c.gnss.ls.pl_sigma_m, d.pl_sigma_m);
    EXPECT_EQ(c.tight.doppler_sigma_m_s, d.sd_doppler_sigma_m_s);
    EXPECT_EQ(c.tight.clock_white_frequency_m_sqrt_s, d.sd_clock_white_frequency_m_sqrt_s);
    EXPECT_EQ(c.tight.pseudorange_sigma_scale, d.pseudorange_sigma_scale);
  }
  // The fuse run file's loose position weighting stays 1 (positions may come from anywhere).
  EXPECT_EQ(documented_fuse_defaults().fgo.position_cov_scale, 1.0);
  // TightOptions{} (library users) holds the same defaults.
  EXPECT_EQ(TightOptions{}.doppler_sigma_m_s, d.sd_doppler_sigma_m_s);
}

TEST(FuseReceiverClass, ClassPairSetsDefaultsAndExplicitKeysWin) {
  const ReceiverClass geo = receiver_class("geodetic"), sdr = receiver_class("sdr");
  // tight before gnss in the file: the explicit key still wins over the class.
  const FuseConfig c = parse_run(
      "tight:\n  doppler_sigma_m_s: 0.5\n"
      "gnss:\n  receiver_class: sdr\n  base_receiver_class: geodetic\n  pl_sigma_m: 3\n");
  EXPECT_EQ(c.gnss.receiver_class, "sdr");
  EXPECT_EQ(c.gnss.base_receiver_class, "geodetic");
  EXPECT_EQ(c.tight.doppler_sigma_m_s, 0.5);
  EXPECT_EQ(c.gnss.ls.pl_sigma_m, 3.0);
  EXPECT_NEAR(c.gnss.ls.sat_sigma_a_m,
              std::sqrt(0.5 * (sdr.sat_sigma_a_m * sdr.sat_sigma_a_m +
                               geo.sat_sigma_a_m * geo.sat_sigma_a_m)),
              1e-15);
  EXPECT_NEAR(c.tight.clock_random_walk_frequency_m_s_sqrt_s,
              std::hypot(sdr.clock_random_walk_frequency_m_s_sqrt_s,
                         geo.clock_random_walk_frequency_m_s_sqrt_s),
              1e-15);
  // sdr's tau (15 s) at 1 Hz: sqrt(coth(1/30)).
  EXPECT_NEAR(c.tight.pseudorange_sigma_scale, std::sqrt(1.0 / std::tanh(1.0 / 30.0)), 1e-12);
  // The base defaults to the rover's class.
  const FuseConfig g = parse_run("gnss:\n  receiver_class: geodetic\n");
  EXPECT_EQ(g.gnss.base_receiver_class, "geodetic");
  EXPECT_NEAR(g.tight.doppler_sigma_m_s, std::hypot(geo.doppler_moving_m_s, geo.doppler_static_m_s),
              1e-15);
  EXPECT_NEAR(g.tight.pseudorange_sigma_scale, std::sqrt(1.0 / std::tanh(0.1)), 1e-12);
  const FuseConfig scale = parse_run(
      "gnss: {receiver_class: geodetic}\ntight: {pseudorange_sigma_scale: 1.5, "
      "clock_white_frequency_m_sqrt_s: 7}\n");
  EXPECT_EQ(scale.tight.pseudorange_sigma_scale, 1.5);
  EXPECT_EQ(scale.tight.clock_white_frequency_m_sqrt_s, 7.0);
}

TEST(FuseReceiverClass, DescribeNamesClassAndValues) {
  const std::string s =
      describe(parse_run("coupling: tight\ngnss:\n  receiver_class: geodetic\n  base: base.obs\n"));
  for (const char* want : {"receiver_class: geodetic", "base_receiver_class: geodetic",
                           "sat_sigma_a_m: 0.12", "pl_sigma_m: 1.38", "pseudorange_sigma_scale:",
                           "doppler_sigma_m_s: 0.0514", "clock_random_walk_frequency_m_s_sqrt_s:"})
    EXPECT_NE(s.find(want), std::string::npos) << want << "\n" << s;
}

// Without gnss.base (undifferenced, docs/fgo.md "Undifferenced"): the rover class alone, not the
// rover + base pair; explicit tight keys still win; the resolved file parses back the same.
TEST(FuseReceiverClass, UndifferencedDefaultsAreTheRoverClassAlone) {
  const ReceiverClass geo = receiver_class("geodetic"), ub = receiver_class("ublox");
  const FuseConfig g = parse_run("coupling: tight\ngnss:\n  receiver_class: geodetic\n");
  EXPECT_EQ(g.tight.doppler_sigma_m_s, geo.doppler_moving_m_s);
  EXPECT_EQ(g.tight.clock_white_frequency_m_sqrt_s, geo.clock_white_frequency_m_sqrt_s);
  EXPECT_EQ(g.tight.clock_random_walk_frequency_m_s_sqrt_s,
            geo.clock_random_walk_frequency_m_s_sqrt_s);
  EXPECT_NEAR(g.tight.pseudorange_sigma_scale, std::sqrt(1.0 / std::tanh(0.1)), 1e-12);
  EXPECT_EQ(g.tight.prior_clock_drift_m_s, kUdPriorClockDrift_m_s);
  const FuseConfig u =
      parse_run("coupling: tight\ntight:\n  doppler_sigma_m_s: 0.4\n  prior_clock_drift_m_s: 50\n");
  EXPECT_EQ(u.tight.doppler_sigma_m_s, 0.4);
  EXPECT_EQ(u.tight.prior_clock_drift_m_s, 50.0);
  EXPECT_EQ(u.tight.clock_white_frequency_m_sqrt_s, ub.clock_white_frequency_m_sqrt_s);
  // The pair value differs (sqrt(2) times for two ublox clocks): the test can fail.
  EXPECT_GT(default_receiver_pair().sd_clock_white_frequency_m_sqrt_s,
            1.3 * u.tight.clock_white_frequency_m_sqrt_s);
  const FuseConfig back =
      parse_fuse_config(YAML::Load(describe(g)), "run.yaml", documented_fuse_defaults());
  EXPECT_EQ(back.tight.doppler_sigma_m_s, g.tight.doppler_sigma_m_s);
  EXPECT_EQ(back.tight.prior_clock_drift_m_s, g.tight.prior_clock_drift_m_s);
}

TEST(FuseReceiverClass, UnknownClassIsAnErrorAtItsLine) {
  for (const auto& [text, line, key] :
       {std::tuple{"coupling: tight\ngnss:\n  receiver_class: f9p\n", 3L, "gnss.receiver_class"},
        {"gnss:\n  rover: r.obs\n  base_receiver_class: [ublox]\n", 3L,
         "gnss.base_receiver_class"}}) {
    try {
      parse_run(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "run.yaml");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  try {
    parse_run("gnss:\n  receiver_class: f9p\n");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("valid: ublox, sdr, geodetic"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plnav::fgo
