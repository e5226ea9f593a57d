// pl.yaml's keys are one table (src/gnss/pl_config.cpp): its printed form parses back to the
// same entries, and docs/models.md's key table is the generated one.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/docs_table.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/schema.hpp"
#include "plnav/gnss/pl_config.hpp"

namespace plnav {
namespace {

// Both position forms, an optional sigma given and absent, a non-default troposphere and
// clock bias; ECEF and geodetic values with more digits than a double's shortest text needs.
constexpr const char* kFile = R"(pseudolites:
  - id: PL01
    sat: E51
    llh_deg_m: [48.080123456789, 11.640212345678, 560.123]
    troposphere: false
    sigma_m: 0.37
    clock_bias_m: -12.5
  - id: PL02
    sat: E52
    ecef_m: [4181625.6931, 861414.8602, 4723287.2403]
)";

TEST(PlConfigSchema, PrintedFormParsesBackToTheSameEntries) {
  const PlConfig a = parse_pl_config(kFile, "pl.yaml");
  ASSERT_EQ(a.pseudolites.size(), 2u);
  const std::string text = pl_config_yaml(a);
  SCOPED_TRACE(text);
  const PlConfig b = parse_pl_config(text, "printed.yaml");
  ASSERT_EQ(b.pseudolites.size(), a.pseudolites.size());
  for (size_t i = 0; i < a.pseudolites.size(); ++i) {
    const PseudoliteConfig &x = a.pseudolites[i], &y = b.pseudolites[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.sat, y.sat);
    // Exact: the position is printed in the form it was read in, as shortest round-trip text.
    EXPECT_EQ(x.position_ecef_m, y.position_ecef_m);
    EXPECT_EQ(x.position_llh.lat_deg, y.position_llh.lat_deg);
    EXPECT_EQ(x.position_llh.lon_deg, y.position_llh.lon_deg);
    EXPECT_EQ(x.position_llh.h_m, y.position_llh.h_m);
    EXPECT_EQ(x.position_given_as_ecef, y.position_given_as_ecef);
    EXPECT_EQ(x.troposphere, y.troposphere);
    EXPECT_EQ(x.sigma_m, y.sigma_m);
    EXPECT_EQ(x.clock_bias_m, y.clock_bias_m);
    EXPECT_EQ(x.clock_bias_given, y.clock_bias_given);
  }
  // The values are the file's: an independent check of the reading, not only of the round trip.
  EXPECT_EQ(a.pseudolites[0].position_llh.lat_deg, 48.080123456789);
  EXPECT_EQ(a.pseudolites[1].position_ecef_m.x(), 4181625.6931);
  EXPECT_FALSE(a.pseudolites[0].troposphere);
  EXPECT_EQ(a.pseudolites[0].sigma_m, 0.37);
  EXPECT_FALSE(a.pseudolites[1].sigma_m.has_value());
  EXPECT_TRUE(a.pseudolites[0].clock_bias_given);
  EXPECT_FALSE(a.pseudolites[1].clock_bias_given);
  EXPECT_EQ(text.find("sigma_m", text.find("PL02")), std::string::npos);
}

TEST(PlConfigSchema, MessagesNameFileLineAndKey) {
  const auto line_of = [](const std::string& text) {
    try {
      parse_pl_config(text, "pl.yaml");
    } catch (const InputError& e) {
      return std::pair<long, std::string>(e.line(), e.what());
    }
    return std::pair<long, std::string>(0, "accepted");
  };
  auto [l1, m1] = line_of("pseudolites:\n  - id: PL01\n    sat: E51\n    llh: [48, 11, 500]\n");
  EXPECT_EQ(l1, 4);
  EXPECT_NE(m1.find("unknown key 'llh' in a pseudolite"), std::string::npos) << m1;
  auto [l2, m2] = line_of(
      "pseudolites:\n  - id: PL01\n    sat: E51\n    llh_deg_m: [48, 11, 500]\n"
      "    ecef_m: [4181625, 861414, 4723287]\n");
  EXPECT_EQ(l2, 5);
  EXPECT_NE(m2.find("not both"), std::string::npos) << m2;
  auto [l3, m3] = line_of("pseudolites:\n  - id: PL01\n    sat: E51\n");
  EXPECT_EQ(l3, 2);
  EXPECT_NE(m3.find("pseudolite PL01 needs exactly one of"), std::string::npos) << m3;
  auto [l4, m4] = line_of("pseudolites:\n  - id: PL01\n    sat: X51\n    ecef_m: [1, 2, 3]\n");
  EXPECT_EQ(l4, 3);
  EXPECT_NE(m4.find("pseudolites[PL01].sat"), std::string::npos) << m4;
}

TEST(PlConfigSchema, DocsTableIsTheGeneratedOne) {
  // Regenerate with scripts/update-docs-keys.sh.
  ::plnav::test::expect_docs_table("models.md", "pl.yaml keys", pl_config_keys_markdown());
}

}  // namespace
}  // namespace plnav
