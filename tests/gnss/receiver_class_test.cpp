// The estimator's receiver-class table (plnav/gnss/receiver_class.hpp, issue 18 item 2): every
// value lies in its row's range, the derived figures follow the rules the docs state (checked
// against closed forms written differently), unknown names are errors with the valid names,
// and docs/ls.md holds the generated table verbatim.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/text_file.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/yaml_reader.hpp"
#include "plnav/gnss/receiver_class.hpp"

namespace plnav {
namespace {

TEST(ReceiverClass, EveryValueIsInItsRowsRangeAndEveryFieldIsSet) {
  for (const ReceiverClassField& f : receiver_class_fields()) {
    ASSERT_FALSE(f.source.empty()) << f.name;
    ASSERT_FALSE(f.meaning.empty()) << f.name;
    for (size_t k = 0; k < kReceiverClassNames.size(); ++k) {
      EXPECT_GT(f.value[k], f.min) << f.name << " " << kReceiverClassNames[k];
      EXPECT_LE(f.value[k], f.max) << f.name << " " << kReceiverClassNames[k];
      EXPECT_EQ(receiver_class(kReceiverClassNames[k]).*f.member, f.value[k]) << f.name;
    }
  }
  // Every ReceiverClass number has a row: 8 doubles after the name.
  EXPECT_EQ(receiver_class_fields().size(), 8u);
  EXPECT_EQ(kDefaultReceiverClass, "ublox");
}

TEST(ReceiverClass, RulesOfTheTable) {
  for (const std::string_view name : kReceiverClassNames) {
    const ReceiverClass c = receiver_class(name);
    EXPECT_EQ(c.sat_sigma_b_m, c.sat_sigma_a_m) << name;
    // PL sigma = the satellite sigma at the 5 deg clamp, rounded to 1 cm in the table.
    const double s5 = std::sin(5.0 * std::numbers::pi / 180.0);
    EXPECT_NEAR(c.pl_sigma_m, std::hypot(c.sat_sigma_a_m, c.sat_sigma_b_m / s5), 0.005) << name;
    // A moving antenna's Doppler is never better than a static one's.
    EXPECT_GE(c.doppler_moving_m_s, c.doppler_static_m_s) << name;
  }
}

TEST(ReceiverClass, PairAddsVariancesAndWhitensWithTheRoversTau) {
  const ReceiverClass u = receiver_class("ublox"), g = receiver_class("geodetic");
  const ReceiverPairDefaults d = receiver_pair_defaults(u, g);
  EXPECT_EQ(d.rover_class, "ublox");
  EXPECT_EQ(d.base_class, "geodetic");
  // sqrt(2) * sigma_undifferenced^2 = rover^2 + base^2.
  EXPECT_NEAR(2.0 * d.sat_sigma_a_m * d.sat_sigma_a_m,
              u.sat_sigma_a_m * u.sat_sigma_a_m + g.sat_sigma_a_m * g.sat_sigma_a_m, 1e-15);
  EXPECT_NEAR(2.0 * d.pl_sigma_m * d.pl_sigma_m,
              u.pl_sigma_m * u.pl_sigma_m + g.pl_sigma_m * g.pl_sigma_m, 1e-12);
  EXPECT_NEAR(
      d.sd_doppler_sigma_m_s * d.sd_doppler_sigma_m_s,
      u.doppler_moving_m_s * u.doppler_moving_m_s + g.doppler_static_m_s * g.doppler_static_m_s,
      1e-15);
  EXPECT_NEAR(d.sd_clock_random_walk_frequency_m_s_sqrt_s, std::sqrt(0.3 * 0.3 + 0.2 * 0.2), 1e-15);
  EXPECT_EQ(d.multipath_tau_s, u.multipath_tau_s);
  // coth(dt / (2 tau)) written as cosh/sinh: an independent form of the AR(1) factor.
  const double x = kReceiverClassEpochInterval_s / (2.0 * u.multipath_tau_s);
  EXPECT_NEAR(d.position_cov_scale, std::cosh(x) / std::sinh(x), 1e-12 * d.position_cov_scale);
  EXPECT_NEAR(d.pseudorange_sigma_scale * d.pseudorange_sigma_scale, d.position_cov_scale, 1e-12);
  // A pair of equal classes keeps the class's own code sigmas.
  const ReceiverPairDefaults uu = receiver_pair_defaults(u, u);
  EXPECT_NEAR(uu.sat_sigma_a_m, u.sat_sigma_a_m, 1e-16);
  EXPECT_EQ(default_receiver_pair().sd_doppler_sigma_m_s, uu.sd_doppler_sigma_m_s);
  // The default's figures (docs/fgo.md quotes them): SD Doppler sqrt(0.17^2 + 0.02^2),
  // tau 15 s at 1 Hz: coth(1/30) = 30.01, inflation 5.48.
  EXPECT_NEAR(uu.sd_doppler_sigma_m_s, 0.1712, 5e-5);
  EXPECT_NEAR(uu.position_cov_scale, 30.011, 1e-3);
  EXPECT_NEAR(uu.pseudorange_sigma_scale, 5.478, 1e-3);
}

TEST(ReceiverClass, UnknownNameNamesTheValidOnes) {
  try {
    receiver_class("novatel");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'novatel' (valid: ublox, sdr, geodetic)"),
              std::string::npos)
        << e.what();
  }
  const YAML::Node n = yaml::load_text("a: 1\nreceiver_class: mosaic\n", "run.yaml");
  try {
    receiver_class_key(yaml::Reader("run.yaml", "gnss"), n, "receiver_class", "ublox");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "run.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("gnss.receiver_class: unknown receiver class 'mosaic' "
                                         "(valid: ublox, sdr, geodetic)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(receiver_class_key(yaml::Reader("run.yaml"), n, "absent", "sdr"), "sdr");
}

TEST(ReceiverClass, DocsHoldTheGeneratedTable) {
  EXPECT_NE(test::read_file(std::filesystem::path(PLNAV_SOURCE_DIR) / "docs" / "ls.md")
                .find(receiver_class_markdown()),
            std::string::npos)
      << "docs/ls.md \"Receiver classes\" must hold this table verbatim:\n"
      << receiver_class_markdown();
}

}  // namespace
}  // namespace plnav
