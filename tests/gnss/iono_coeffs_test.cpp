// Klobuchar coefficients given by the user (`plnav ls --iono-coeffs`, experiment ls.iono_coeffs)
// for a nav file without ION ALPHA/BETA: on the GSI RINEX 2 station 0759 (SPP), the nav file with
// its header lines removed plus the same eight numbers as an override gives the header run's
// positions exactly; without the override every epoch is counted as solved without the
// ionosphere correction (never silent). Parsing: count, numbers, unit plausibility.

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "plnav/core/error.hpp"
#include "plnav/gnss/atmosphere.hpp"
#include "plnav/gnss/ls_epoch.hpp"
#include "plnav/rinex/rinex_nav.hpp"
#include "plnav/rinex/rinex_obs.hpp"

namespace plnav {
namespace {

namespace fs = std::filesystem;

// The ION ALPHA / ION BETA lines of 07590920.05n, as a user would copy them.
const char* kHeaderCoeffs =
    "1.1180e-08,1.4900e-08,-5.9600e-08,-5.9600e-08,8.8060e+04,1.6380e+04,-1.9660e+05,-1.3110e+05";

LsRun spp(const RinexObs& rover, const NavData& nav, const LsRunOptions& opt) {
  const EphemerisStore store(nav);
  LsInputs in;
  in.rover = &rover;
  in.ephemeris = &store;
  in.klobuchar = nav.klobuchar;
  return run_least_squares(in, opt);
}

TEST(IonoCoeffs, OverrideOnANavFileWithoutThemEqualsTheHeaderRun) {
  PLNAV_DATA_OR_SKIP(dir, "rtklib_gsi_0759_3040");
  const RinexObs rover = read_rinex_obs((dir / "07590920.05o").string());
  const std::string nav_path = (dir / "07590920.05n").string();
  const NavData with = read_rinex_nav(std::vector<std::string>{nav_path});
  ASSERT_TRUE(with.klobuchar.valid);
  // The same nav file without its ION ALPHA / ION BETA lines.
  const fs::path stripped = test::temp_dir("iono_coeffs") / "no_iono.05n";
  {
    std::ifstream in(nav_path);
    std::ofstream out(stripped);
    std::string line;
    while (std::getline(in, line))
      if (line.find("ION ALPHA") == std::string::npos && line.find("ION BETA") == std::string::npos)
        out << line << "\n";
  }
  const NavData without = read_rinex_nav(std::vector<std::string>{stripped.string()});
  ASSERT_FALSE(without.klobuchar.valid);

  LsRunOptions opt;
  const LsRun ref = spp(rover, with, opt);
  EXPECT_EQ(ref.iono_source, "nav");
  EXPECT_EQ(ref.epochs_without_iono, 0);

  const LsRun none = spp(rover, without, opt);
  EXPECT_EQ(none.iono_source, "none");

  opt.klobuchar_override = parse_klobuchar(kHeaderCoeffs, "--iono-coeffs");
  const LsRun given = spp(rover, without, opt);
  EXPECT_EQ(given.iono_source, "option");
  EXPECT_EQ(given.epochs_without_iono, 0);

  ASSERT_EQ(ref.epochs.size(), given.epochs.size());
  ASSERT_EQ(ref.epochs.size(), none.epochs.size());
  long with_position = 0;
  double shift_sum_m = 0.0;
  for (size_t i = 0; i < ref.epochs.size(); ++i) {
    ASSERT_EQ(ref.epochs[i].status, given.epochs[i].status);
    if (!has_position(ref.epochs[i].status)) continue;
    ++with_position;
    // Same coefficients, same arithmetic: the same solution to rounding.
    EXPECT_LT((ref.epochs[i].solution.p_ecef_m - given.epochs[i].solution.p_ecef_m).norm(), 1e-6);
    if (has_position(none.epochs[i].status))
      shift_sum_m += (ref.epochs[i].solution.p_ecef_m - none.epochs[i].solution.p_ecef_m).norm();
  }
  ASSERT_GT(with_position, 100);
  // Every epoch with a position solved uncorrected is counted.
  long none_with_position = 0;
  for (const LsEpochResult& e : none.epochs)
    none_with_position += has_position(e.status);
  EXPECT_EQ(none.epochs_without_iono, none_with_position);
  // And the missing correction matters: the Klobuchar vertical delay with these alphas is
  // ~3-10 m by day (a0 = 1.1e-8 s = 3.4 m at night level 5e-9 s + amplitude), so the positions
  // move by metres; 1 m is a floor far above the 1e-6 m agreement above.
  const double mean_shift_m = shift_sum_m / static_cast<double>(with_position);
  std::printf("[ iono ] mean SPP shift without the Klobuchar correction: %.2f m\n", mean_shift_m);
  EXPECT_GT(mean_shift_m, 1.0);

  // Single differences model no ionosphere (unless sd_model_atmosphere): nothing to warn about.
  LsRunOptions sd;
  const EphemerisStore store(without);
  LsInputs in;
  in.rover = &rover;
  in.base = &rover;  // a zero baseline is enough to take the single-difference path
  in.base_ecef_m = rover.header.approx_position_ecef_m;
  in.ephemeris = &store;
  const LsRun sd_run = run_least_squares(in, sd);
  EXPECT_EQ(sd_run.iono_source, "not_used");
  EXPECT_EQ(sd_run.epochs_without_iono, 0);
}

TEST(IonoCoeffs, ParseRefusesWrongCountNonNumbersAndUnitErrors) {
  const KlobucharCoefficients k = parse_klobuchar(kHeaderCoeffs, "--iono-coeffs");
  EXPECT_TRUE(k.valid);
  EXPECT_DOUBLE_EQ(k.alpha[0], 1.118e-8);
  EXPECT_DOUBLE_EQ(k.beta[3], -1.311e5);
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      (void)parse_klobuchar(text, "--iono-coeffs");
      ADD_FAILURE() << text << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("1e-8,0,0,0,9e4,0,0", "expected 8 numbers");
  expect_error("1e-8,0,0,x,9e4,0,0,0", "'x' is not a number");
  expect_error("1e-8,0,0,nan,9e4,0,0,0", "is not a number");
  expect_error("12,0,0,0,9e4,0,0,0", "a0 = 12");         // broadcast integer, unscaled
  expect_error("1e-8,0,0,0,9e4,0,0,3e9", "b3 = 3e+09");  // beta out of range
}

}  // namespace
}  // namespace plnav
