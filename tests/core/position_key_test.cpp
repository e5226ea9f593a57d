// yaml::read_position: each form against a closed-form WGS84 conversion (not GeographicLib,
// which the reader uses), exactly-one-form errors naming both keys and lines, and every range
// check refused at the key's file:line.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "plnav/core/error.hpp"
#include "plnav/core/position_key.hpp"

namespace plnav::yaml {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Geodetic to ECEF on WGS84 in closed form (Hofmann-Wellenhof et al., GNSS, eq. 5.28):
/// N = a / sqrt(1 - e^2 sin^2 lat), x = (N + h) cos lat cos lon, y = (N + h) cos lat sin lon,
/// z = (N (1 - e^2) + h) sin lat.
Eigen::Vector3d closed_form_ecef(double lat_deg, double lon_deg, double h_m) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double sl = std::sin(lat_deg * kDeg), cl = std::cos(lat_deg * kDeg);
  const double n = a / std::sqrt(1.0 - e2 * sl * sl);
  return {(n + h_m) * cl * std::cos(lon_deg * kDeg), (n + h_m) * cl * std::sin(lon_deg * kDeg),
          (n * (1.0 - e2) + h_m) * sl};
}

/// ECEF of an ENU offset about a geodetic origin: origin + [e n u] columns of the local axes.
Eigen::Vector3d closed_form_enu(double lat_deg, double lon_deg, double h_m,
                                const Eigen::Vector3d& enu) {
  const double sl = std::sin(lat_deg * kDeg), cl = std::cos(lat_deg * kDeg);
  const double so = std::sin(lon_deg * kDeg), co = std::cos(lon_deg * kDeg);
  const Eigen::Vector3d east(-so, co, 0.0), north(-sl * co, -sl * so, cl), up(cl * co, cl * so, sl);
  return closed_form_ecef(lat_deg, lon_deg, h_m) + enu.x() * east + enu.y() * north + enu.z() * up;
}

// The origin of the examples (parking lot near Munich).
constexpr double kLat = 48.08, kLon = 11.638, kH = 603.0;

const PositionKeys kKeys = PositionKeys::stem("position_", true);

PositionRules with_origin() {
  PositionRules r;
  r.origin_ecef_m = closed_form_ecef(kLat, kLon, kH);
  return r;
}

Position read(const std::string& text, const PositionKeys& keys = kKeys,
              const PositionRules& rules = with_origin(), const std::string& prefix = "site") {
  return read_position(Reader("pos.yaml", prefix), load_text(text, "pos.yaml"), keys, rules);
}

InputError error_of(const std::string& text, const PositionKeys& keys = kKeys,
                    const PositionRules& rules = with_origin()) {
  try {
    (void)read(text, keys, rules);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return InputError("none", 0, "");
}

// Tolerance 1e-6 m: both sides are double-precision evaluations of exact formulas at ~6.4e6 m
// (rounding ~1e-9 m); a wrong axis, sign or ellipsoid constant is off by metres or more.
constexpr double kTol_m = 1e-6;

TEST(PositionKey, EachFormEqualsTheClosedForm) {
  const Position l = read("id: A\nposition_llh_deg_m: [48.1, 11.7, 650.5]\n");
  EXPECT_EQ(l.form, PositionForm::kLlh);
  EXPECT_EQ(l.key, "position_llh_deg_m");
  EXPECT_EQ(l.line, 2);
  EXPECT_LT((l.ecef_m - closed_form_ecef(48.1, 11.7, 650.5)).norm(), kTol_m);
  EXPECT_DOUBLE_EQ(l.llh.lat_deg, 48.1);
  EXPECT_DOUBLE_EQ(l.llh_deg_m().z(), 650.5);

  // ECEF given: its geodetic coordinates are those it was built from (1e-9 deg ~ 0.1 mm).
  const Eigen::Vector3d x = closed_form_ecef(-33.9, 151.2, 45.25);
  const Position e =
      read(fmt::format("position_ecef_m: [{:.6f}, {:.6f}, {:.6f}]\n", x.x(), x.y(), x.z()),
           PositionKeys::stem("position_", false),
           PositionRules{});  // no origin needed without an ENU form
  EXPECT_EQ(e.form, PositionForm::kEcef);
  EXPECT_EQ(e.line, 1);
  EXPECT_NEAR(e.llh.lat_deg, -33.9, 1e-9);
  EXPECT_NEAR(e.llh.lon_deg, 151.2, 1e-9);
  EXPECT_NEAR(e.llh.h_m, 45.25, kTol_m);

  const Position u = read("id: B\nsigma_m: 1\nposition_enu_m: [-60.0, 85.0, 12.0]\n");
  EXPECT_EQ(u.form, PositionForm::kEnu);
  EXPECT_EQ(u.line, 3);
  EXPECT_LT((u.ecef_m - closed_form_enu(kLat, kLon, kH, {-60.0, 85.0, 12.0})).norm(), kTol_m);
}

TEST(PositionKey, BlockListReportsTheKeyLine) {
  // A block list's node starts one line below its key; messages must point at the key.
  const Position l = read("id: A\nposition_llh_deg_m:\n  - 48.1\n  - 11.7\n  - 650.5\n");
  EXPECT_EQ(l.line, 2);
  const InputError e = error_of("id: A\nposition_llh_deg_m:\n  - 98.1\n  - 11.7\n  - 650.5\n");
  EXPECT_EQ(e.line(), 2) << e.what();
}

TEST(PositionKey, TwoFormsNameBothKeysAndLines) {
  const InputError e = error_of(
      "id: A\nposition_enu_m: [1, 2, 3]\nsigma_m: 1\nposition_llh_deg_m: [48.1, 11.7, 600]\n",
      kKeys, [] {
        PositionRules r = with_origin();
        r.what = "candidate site A";
        return r;
      }());
  EXPECT_EQ(e.file(), "pos.yaml");
  EXPECT_EQ(e.line(), 4) << e.what();  // the later of the two
  const std::string m = e.what();
  EXPECT_NE(m.find("candidate site A: give exactly one of"), std::string::npos) << m;
  EXPECT_NE(m.find("site.position_enu_m (line 2)"), std::string::npos) << m;
  EXPECT_NE(m.find("site.position_llh_deg_m (line 4)"), std::string::npos) << m;
}

TEST(PositionKey, NoneGivenIsAnErrorUnlessOptional) {
  const InputError e = error_of("id: A\nsigma_m: 1\n");
  EXPECT_EQ(e.line(), 1);  // the map (yaml-cpp marks it at its first key)
  EXPECT_NE(std::string(e.what()).find("site needs exactly one of site.position_llh_deg_m, "
                                       "site.position_ecef_m or site.position_enu_m"),
            std::string::npos)
      << e.what();
  PositionRules optional = with_origin();
  optional.required = false;
  const Position p = read("id: A\n", kKeys, optional);
  EXPECT_FALSE(p.given());
  EXPECT_EQ(p.line, 0);
}

TEST(PositionKey, OutOfRangeRefusedAtFileAndLine) {
  struct Case {
    std::string text;
    long line;
    std::string message;
  };
  // A point at the pole 6.41e6 m from the centre passes the radius check (<= 6428137 m) but
  // lies 53 km above the ellipsoid (polar radius 6356752 m): the height check refuses it.
  const std::vector<Case> cases = {
      {"id: A\nposition_llh_deg_m: [90.5, 11.7, 600]\n", 2,
       "site.position_llh_deg_m: latitude 90.5 deg is outside [-90, 90] deg"},
      {"id: A\nposition_llh_deg_m: [48.1, 361, 600]\n", 2, "longitude 361 deg is outside"},
      {"id: A\nposition_llh_deg_m: [48.1, 11.7, 6e4]\n", 2,
       "height 60000 m above the ellipsoid is outside [-1000, 50000] m"},
      {"id: A\nposition_llh_deg_m: [48.1, 11.7, -1500]\n", 2, "not near the ground"},
      {"id: A\n\nposition_ecef_m: [4177.3, 860.9, 4727.4]\n", 3,
       "from the Earth's centre is not near the ground"},
      {"position_ecef_m: [0, 0, 0]\n", 1, "0 m from the Earth's centre"},
      {"position_ecef_m: [0, 0, 6410000]\n", 1, "above the ellipsoid"},
      {"id: A\nposition_enu_m: [30000, 0, 10]\n", 2,
       "30 km east/north and 0.01 km up of the origin: outside the local ENU datum"},
      {"id: A\nposition_enu_m: [10, 0, 5100]\n", 2, "and 5.1 km up"},
      // Swapped lat/lon in the LLH form: ~4000 km from the origin, refused by the extent.
      {"id: A\nposition_llh_deg_m: [11.638, 48.08, 610]\n", 2, "outside the local ENU datum"},
      {"id: A\nposition_llh_deg_m: [48.1, nan, 600]\n", 2, "finite"},
      {"id: A\nposition_enu_m: [1, 2]\n", 2, "list of 3"},
  };
  for (const Case& c : cases) {
    const InputError e = error_of(c.text);
    EXPECT_EQ(e.file(), "pos.yaml") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
}

TEST(PositionKey, CallerRulesTightenTheLimits) {
  // The scenario's origin: latitude within 89 deg, height within 10 km (limits.hpp).
  PositionRules origin;
  origin.max_abs_latitude_deg = limits::kMaxAbsSimOriginLatitude_deg;
  origin.max_height_m = limits::kMaxSiteOriginHeight_m;
  const PositionKeys llh_only{"origin_llh_deg_m", "", ""};
  EXPECT_DOUBLE_EQ(read("origin_llh_deg_m: [-89, 0, 9999]\n", llh_only, origin).llh.h_m, 9999.0);
  EXPECT_EQ(error_of("name: x\norigin_llh_deg_m: [89.5, 0, 0]\n", llh_only, origin).line(), 2);
  EXPECT_EQ(error_of("origin_llh_deg_m: [45, 0, 10001]\n", llh_only, origin).line(), 1);
  // A form not accepted is simply not one of the keys (check_keys refuses it as unknown).
  const InputError e = error_of("position_ecef_m: [1, 2, 3]\n", llh_only, origin);
  EXPECT_NE(std::string(e.what()).find("needs exactly one of site.origin_llh_deg_m"),
            std::string::npos)
      << e.what();
  // The extent may be widened (the scenario allows a pseudolite's range, 100 km).
  PositionRules wide = with_origin();
  wide.max_horizontal_m = limits::kMaxPseudoliteRange_m;
  EXPECT_EQ(read("position_enu_m: [30000, 0, 10]\n", kKeys, wide).form, PositionForm::kEnu);
}

TEST(PositionKey, StemNamesAndEnuNeedsAnOrigin) {
  const PositionKeys k = PositionKeys::stem("", false);
  EXPECT_EQ(k.names(), (std::vector<std::string>{"llh_deg_m", "ecef_m"}));
  EXPECT_EQ(PositionKeys::stem("base_", true).names(),
            (std::vector<std::string>{"base_llh_deg_m", "base_ecef_m", "base_enu_m"}));
  EXPECT_THROW((void)read("position_enu_m: [1, 2, 3]\n", kKeys, PositionRules{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace plnav::yaml
