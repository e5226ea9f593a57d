// plnav/core/text.hpp under the readers' load: parse_double's fast path (no copy when the field
// has no Fortran exponent) and its copy path (D/d exponents) must give the same values and the
// same refusals as before, trim() the same set of blanks, and split() must keep every field.

#include "plnav/core/text.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace plnav {
namespace {

TEST(TextFields, ShortestRoundTripNumbersReadBackBitForBit) {
  // Independent truth: fmt's shortest round-trip form of x reads back as exactly x under
  // correct rounding, so any difference is a parser error (tolerance 0 ULP). Random bit
  // patterns cover subnormals and every exponent; the sensor-like values cover IMU CSV rows.
  std::mt19937_64 rng(20261222);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    for (const std::string& text : {fmt::format("{}", x), fmt::format(" {} ", x)}) {
      double v = -1.0;
      ASSERT_EQ(parse_double(text, v), FieldStatus::kOk) << text;
      ASSERT_EQ(v, x) << text;
    }
    // 7 significant digits do not round-trip: glibc's correctly rounded strtod is the truth.
    const std::string short_e = fmt::format("{:.6e}", x);
    double v = -1.0;
    ASSERT_EQ(parse_double(short_e, v), FieldStatus::kOk) << short_e;
    ASSERT_EQ(v, std::strtod(short_e.c_str(), nullptr)) << short_e;
    ++checked;
  }
  EXPECT_GT(checked, 19000);  // NaN/Inf patterns are ~0.05 % of the draws
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = 1325096880.0 + 0.005 * i + rate(rng) * 1e-4;
    double v = 0.0;
    ASSERT_EQ(parse_double(fmt::format("{}", x), v), FieldStatus::kOk);
    EXPECT_EQ(v, x);
  }
}

TEST(TextFields, FortranExponentsTakeTheCopyPathWithTheSameValue) {
  // 1.5D-03 is the number 1.5E-03; the literal is its correctly rounded double.
  const std::pair<const char*, double> cases[] = {
      {"1.5D-03", 1.5e-3}, {"1.5d-03", 1.5e-3}, {"-2.25D+02", -225.0},
      {" +7.0D0 ", 7.0},   {"6.0D+05", 6.0e5},  {"0.469126738608D-03", 0.469126738608e-3},
      {"+1.25E+01", 12.5}, {"+3", 3.0},         {"-0.0", -0.0},
      {".5", 0.5},         {"5.", 5.0}};
  for (const auto& [text, want] : cases) {
    double v = 0.0;
    ASSERT_EQ(parse_double(text, v), FieldStatus::kOk) << text;
    EXPECT_EQ(v, want) << text;
  }
}

TEST(TextFields, RefusalsAreUnchangedAndLeaveTheOutputAlone) {
  for (const char* text : {"12.3x",  "1D",        "D5",   "1.0DD3", "1.0D3x",   "nan",   "NaN",
                           "nan(d)", "nan(123d)", "inf",  "-inf",   "infinity", "1e400", "-1D400",
                           "0x1p3",  "1,5",       "1 5",  "++1",    "+",        "-",     ".",
                           "e5",     "1e",        "1.5D", "1.5E+",  "--1",      "+-1",   "+-1D2"}) {
    double v = 42.0;
    EXPECT_EQ(parse_double(text, v), FieldStatus::kInvalid) << text;
    EXPECT_EQ(v, 42.0) << text;  // a refused field never writes
  }
  double v = 42.0;
  EXPECT_EQ(parse_double(" \t\r\n", v), FieldStatus::kBlank);
  EXPECT_EQ(v, 42.0);
  // The 64-character limit holds for both paths: 64 digits read, 65 do not.
  EXPECT_EQ(parse_double(std::string(64, '1'), v), FieldStatus::kOk);
  EXPECT_EQ(parse_double(std::string(65, '1'), v), FieldStatus::kInvalid);
  EXPECT_EQ(parse_double(fmt::format("{}D-3", std::string(61, '1')), v), FieldStatus::kOk);
  EXPECT_EQ(parse_double(fmt::format("{}D-3", std::string(62, '1')), v), FieldStatus::kInvalid);
}

TEST(TextFields, TrimRemovesExactlySpacesTabsCrLf) {
  EXPECT_EQ(trim("  \t a b \r\n"), "a b");
  EXPECT_TRUE(trim(" \t\r\n").empty());
  EXPECT_TRUE(trim("").empty());
  EXPECT_EQ(trim("x"), "x");
  EXPECT_EQ(trim("\v1\f"), "\v1\f");  // vertical tab and form feed are not trimmed
}

TEST(TextFields, SplitKeepsEveryFieldOfAnImuRow) {
  const std::string row =
      "1325096880.005,-0.0004806007646864494,0.0016752031572292321,0.00031058023227160334,"
      "0.040150987108414124,0.034943630217461656,-9.733780215259426";
  const auto f = split(row, ",", false);
  ASSERT_EQ(f.size(), 7u);
  EXPECT_EQ(f[0], "1325096880.005");
  EXPECT_EQ(f[6], "-9.733780215259426");
  EXPECT_EQ(split(",,", ",", false).size(), 3u);  // empty fields kept
  EXPECT_EQ(split("", ",", false).size(), 1u);
  const auto w = split("  1 \t 2\t\t3  ", " \t", true);  // runs merged
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[2], "3");
  EXPECT_TRUE(split("   ", " ", true).empty());
}

}  // namespace
}  // namespace plnav
