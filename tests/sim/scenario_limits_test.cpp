// Scenario keys outside the plausibility limits of plnav/core/limits.hpp (docs/limits.md) are
// refused at load time with the file, the line of the key and its path; before, a 2^31 s drive
// hung, a 1e9 m turn radius or a 1e9 s speed change made the generator integrate for hours, and
// a 1e300 clock random walk or a 1e9 m code sigma made the simulator write inf.
#include <chrono>
#include <fstream>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/example_scenario.hpp"
#include "common/test_data.hpp"
#include "common/text_lines.hpp"
#include "plnav/core/error.hpp"
#include "plnav/core/geodesy.hpp"
#include "plnav/sim/scenario.hpp"

namespace plnav::sim {
namespace {

using test::line_of;

struct Case {
  std::string from, to;     ///< regex on the example, replacement
  std::string line_needle;  ///< text on the line the error must name
  std::string message;      ///< part of the message (the key path or the reason)
};

TEST(ScenarioLimits, OutOfRangeKeysNameFileLineAndKey) {
  const std::vector<Case> cases = {
      {"duration_s: 80", "duration_s: 2147483648", "duration_s: 2147483648", "duration_s"},
      {"duration_s: 80", "duration_s: 1e300", "duration_s: 1e300", "duration_s"},
      {"settling_s: 30", "settling_s: 2147483648", "settling_s: 2147483648", "settling_s"},
      {"settling_s: 30", "settling_s: 1e300", "settling_s: 1e300", "settling_s"},
      {"turn_deg: 90, radius_m: 8\\}     # right, to the south", "turn_deg: 90, radius_m: 1e9}",
       "radius_m: 1e9", "trajectory.turn.radius_m"},
      {"speed_change: \\{speed_m_s: 3.0, duration_s: 6\\}",
       "speed_change: {speed_m_s: 3.0, duration_s: 1e9}", "duration_s: 1e9",
       "trajectory.speed_change.duration_s"},
      {"speed_change: \\{speed_m_s: 3.0, duration_s: 6\\}",
       "speed_change: {speed_m_s: 1e9, duration_s: 6}", "speed_m_s: 1e9", "speed_m_s"},
      {"bias_m: 1.5, drift_m_s: 0.01, bias_rw_m_sqrt_s: 0.02",
       "bias_m: 1.5, drift_m_s: 0.01, bias_rw_m_sqrt_s: 1e300", "bias_rw_m_sqrt_s: 1e300",
       "bias_rw_m_sqrt_s"},
      {"pseudolite_multipath: \\{sigma_m: 1.5, tau_s: 10\\}",
       "pseudolite_multipath: {sigma_m: 1.5, tau_s: 10}\n    thermal: {code_sigma_at_ref_m: 1e9}",
       "code_sigma_at_ref_m: 1e9", "errors.rover.thermal.code_sigma_at_ref_m"},
      {"lever_arm_frd_m: \\[0.0, 0.0, -0.1249\\]", "lever_arm_frd_m: [0.0, 0.0, 1e10]",
       "lever_arm_frd_m: [0.0, 0.0, 1e10]", "lever_arm_frd_m[2]"},
      {"position_enu_m: \\[-60.0, 85.0, 12.0\\]", "position_enu_m: [-60.0, 85.0, 1e9]",
       "position_enu_m: [-60.0, 85.0, 1e9]", "above the ellipsoid"},
      // Positions (yaml::read_position): two forms name both keys; extent and origin limits.
      {"position_enu_m: \\[-60.0, 85.0, 12.0\\]",
       "position_enu_m: [-60.0, 85.0, 12.0]\n  position_ecef_m: [4177320, 860957, 4727466]",
       "position_ecef_m: [4177320", "not both base.position_enu_m (line "},
      {"elevation_mask_deg: 10", "elevation_mask_deg: 89.5", "elevation_mask_deg: 89.5",
       "elevation_mask_deg: must be in [0, 89] deg"},
      {"position_enu_m: \\[-66.0, -24.0, 3.0\\]", "position_enu_m: [150000.0, -24.0, 3.0]",
       "position_enu_m: [150000.0", "pseudolites[PL01].position_enu_m: the point is 150"},
      {"origin_llh_deg_m: \\[48.0800, 11.6380, 603.0\\]", "origin_llh_deg_m: [89.5, 11.638, 603]",
       "origin_llh_deg_m: [89.5", "latitude 89.5 deg is outside [-89, 89] deg"},
      {"origin_llh_deg_m: \\[48.0800, 11.6380, 603.0\\]",
       "origin_llh_deg_m: [48.08, 11.638, 12000]", "origin_llh_deg_m: [48.08",
       "outside [-1000, 10000] m"},
      {"seed: 1\n", "seed: 2.7\n", "seed: 2.7", "integer"},
      {"max_gps: 4", "max_gps: 1e30", "max_gps: 1e30", "integer"},
      {"pseudolite_multipath: \\{sigma_m: 1.5, tau_s: 10\\}",
       "pseudolite_multipath: {sigma_m: 1.5, tau_s: 10}\n    clock: {drift_m_s: 1e300}",
       "drift_m_s: 1e300", "errors.rover.clock.drift_m_s"},
  };
  for (const Case& c : cases) {
    const std::string t = std::regex_replace(test::parking_lot_scenario_text(), std::regex(c.from),
                                             c.to, std::regex_constants::format_first_only);
    ASSERT_NE(t, test::parking_lot_scenario_text()) << c.from;
    const auto dir = test::temp_dir("scenario_limits");
    const std::string p = (dir / "scenario.yaml").string();
    std::ofstream(p) << t;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      load_scenario(p);
      ADD_FAILURE() << c.to << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p) << e.what();
      EXPECT_EQ(e.line(), line_of(t, c.line_needle)) << c.to << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
    // Refused at the key, before any sizing or integration: well under a second (it hung).
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0)
        << c.to;
  }
}

TEST(ScenarioLimits, ValuesInsideTheLimitsStillLoad) {
  // The limits are inclusive: the example with its lever arm at the 50 m limit loads.
  std::string t = std::regex_replace(test::parking_lot_scenario_text(),
                                     std::regex("\\[0.0, 0.0, -0.1249\\]"), "[0.0, 0.0, -50.0]");
  const auto dir = test::temp_dir("scenario_limits_ok");
  const std::string p = (dir / "scenario.yaml").string();
  std::ofstream(p) << t;
  EXPECT_DOUBLE_EQ(load_scenario(p).lever_arm_frd_m.z(), -50.0);
}

TEST(ScenarioLimits, EveryPositionFormGivesTheSamePoint) {
  // PL01 written in ECEF and in LLH instead of its ENU offset: the same point to the printed
  // digits (ECEF to 1e-6 m, LLH to 1e-10 deg ~ 1e-5 m), so within 2e-5 m.
  const auto dir = test::temp_dir("scenario_forms");
  const std::string p = (dir / "scenario.yaml").string();
  std::ofstream(p) << test::parking_lot_scenario_text();
  const Scenario enu = load_scenario(p);
  const Eigen::Vector3d x = enu.pseudolites[0].position_ecef_m;
  const Llh l = llh_from_ecef(x);
  for (const std::string& form :
       {fmt::format("position_ecef_m: [{:.6f}, {:.6f}, {:.6f}]", x.x(), x.y(), x.z()),
        fmt::format("position_llh_deg_m: [{:.10f}, {:.10f}, {:.6f}]", l.lat_deg, l.lon_deg,
                    l.h_m)}) {
    const std::string t =
        std::regex_replace(test::parking_lot_scenario_text(),
                           std::regex("position_enu_m: \\[-66.0, -24.0, 3.0\\]"), form);
    ASSERT_NE(t, test::parking_lot_scenario_text());  // PL01's ENU line was replaced
    std::ofstream(p) << t;
    EXPECT_LT((load_scenario(p).pseudolites[0].position_ecef_m - x).norm(), 2e-5) << form;
  }
}

}  // namespace
}  // namespace plnav::sim
